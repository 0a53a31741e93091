"""Study parameters: their defaults, the values each accepts, and the check of a run's overrides.

A study lists its parameters in ``PARAMETERS``, a dict from name to default value. A default
may be wrapped in :class:`Parameter` to declare what else the parameter accepts (bounds,
choices, a type other than the default's). :func:`resolve_parameters` merges a run's overrides
into the defaults and refuses, before any work starts, a name the study does not have or a
value of the wrong type, out of bounds or not among the choices, naming the expected type.
"""

from __future__ import annotations

import operator
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from workbench.errors import StudyUsageError

#: How an expected type is named in messages (``--set`` values are read as JSON).
_TYPE_NAMES = {
    bool: "a bool (true or false)",
    int: "an int",
    float: "a float",
    str: "a str",
    list: "a list",
    tuple: "a list",
    dict: "a dict (a JSON object)",
}


@dataclass(frozen=True)
class Parameter:
    """A study parameter's default and the values it accepts.

    Parameters
    ----------
    default
        The value used unless a run overrides it.
    kind
        The accepted type; defaults to the type of ``default``. An integer stands for a
        ``float`` and a list for a ``tuple`` (and is converted); a ``float`` is never NaN.
    ge, gt, le, lt
        Bounds of a number: greater or equal, greater, less or equal, less.
    choices
        The only values accepted.
    """

    default: Any
    kind: type | None = None
    ge: float | None = None
    gt: float | None = None
    le: float | None = None
    lt: float | None = None
    choices: tuple[Any, ...] | None = None

    @property
    def expected_type(self) -> type:
        return self.kind or type(self.default)

    def describe(self) -> str:
        """What the parameter accepts, e.g. ``an int >= 1`` or ``a str, one of 'a', 'b'``."""
        name = _TYPE_NAMES.get(self.expected_type, self.expected_type.__name__)
        if self.choices is not None:
            return f"{name}, one of " + ", ".join(repr(c) for c in self.choices)
        bounds = [f"{sign} {bound:g}" for sign, bound in self._bounds() if bound is not None]
        return " ".join([name, " and ".join(bounds)]).strip()

    def accept(self, value: Any) -> Any:
        """``value`` converted to the parameter's type.

        Raises
        ------
        ValueError
            The parameter does not accept ``value``.
        """
        expected = self.expected_type
        if expected is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        elif expected is tuple and isinstance(value, list):
            value = tuple(value)
        typed = isinstance(value, expected) and (expected is bool or not isinstance(value, bool))
        chosen = self.choices is None or (typed and value in self.choices)
        bounded = (
            not typed
            or expected not in (int, float)
            or (
                value == value
                and all(  # NaN is never accepted
                    bound is None or compare(value, bound)
                    for (_, bound), compare in zip(self._bounds(), _COMPARE)
                )
            )
        )
        if not (typed and chosen and bounded):
            raise ValueError(f"{value!r} is not {self.describe()}")
        return value

    def _bounds(self) -> tuple[tuple[str, float | None], ...]:
        return ((">=", self.ge), (">", self.gt), ("<=", self.le), ("<", self.lt))


_COMPARE = (operator.ge, operator.gt, operator.le, operator.lt)


def parameter_defaults(declared: Mapping[str, Any]) -> dict[str, Any]:
    """The default value of every declared parameter (plain values and :class:`Parameter`)."""
    return {key: _spec(value).default for key, value in declared.items()}


def resolve_parameters(
    study: str, declared: Mapping[str, Any], overrides: Mapping[str, Any]
) -> dict[str, Any]:
    """The parameters of one run: the declared defaults with the overrides, each checked.

    Parameters
    ----------
    study
        The study's name (for messages).
    declared
        The study's ``PARAMETERS``: name to default value or :class:`Parameter`.
    overrides
        Values that replace defaults for this run.

    Returns
    -------
    dict
        Every parameter's value, plain (no :class:`Parameter`).

    Raises
    ------
    StudyUsageError
        An override names no parameter, or its value is not one the parameter accepts.
    """
    merged = parameter_defaults(declared)
    for key, value in overrides.items():
        if key not in declared:
            raise StudyUsageError(
                f"study {study} has no parameter {key!r}; parameters: {', '.join(declared) or 'none'}"
            )
        spec = _spec(declared[key])
        try:
            merged[key] = spec.accept(value)
        except ValueError:
            raise StudyUsageError(
                f"parameter {key} of study {study} must be {spec.describe()}, got {value!r}"
            ) from None
    return merged


def _spec(value: Any) -> Parameter:
    return value if isinstance(value, Parameter) else Parameter(value)
