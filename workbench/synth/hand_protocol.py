"""What the glove and iObject experiments share: four subjects, and choosing a part of a protocol.

Both studies recorded four subjects (paper 003, Sec. 5.1; paper 004, Sec. IV-A).
The generators can make a part of their protocol (some subjects, objects or
trials) for quick checks; :func:`select` validates such a choice.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Final

__all__ = ["SUBJECTS", "select"]

#: The four subjects of either study.
SUBJECTS: Final[tuple[str, ...]] = ("s01", "s02", "s03", "s04")


def select(wanted: Sequence[Any] | None, available: Sequence[Any], what: str) -> tuple[Any, ...]:
    """The members of ``available`` that are ``wanted``, in the order of ``available``.

    Parameters
    ----------
    wanted
        The choice; ``None`` chooses everything.
    available
        What the protocol holds.
    what
        Name of the kind of item, for the error message.

    Returns
    -------
    tuple

    Raises
    ------
    ValueError
        If ``wanted`` names something that is not available.
    """
    if wanted is None:
        return tuple(available)
    unknown = [w for w in wanted if w not in available]
    if unknown:
        raise ValueError(
            f"unknown {what} {unknown[0]!r}; expected one of {', '.join(map(str, available))}"
        )
    return tuple(a for a in available if a in wanted)
