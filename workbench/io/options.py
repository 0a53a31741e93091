"""Converters of reader options from the text of the command line (``-o key=value``).

Each takes the option's text and returns its value, raising :class:`ValueError`
with a message that says what was expected; :func:`workbench.io.parse_options`
turns that into a one-line usage error naming the option.
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np

__all__ = [
    "parse_boolean",
    "parse_byte_count",
    "parse_delimiter",
    "parse_mapping",
    "parse_positive_float",
    "parse_vector",
]


def parse_vector(text: str) -> tuple[float, float, float]:
    """Three numbers separated by blanks or commas (``"0 0 0.1"``, ``"0,0,0.1"``).

    Raises
    ------
    ValueError
        Unless the text holds exactly three finite numbers.
    """
    parts = [p for p in re.split(r"[\s,]+", text.strip()) if p]
    try:
        values = tuple(float(p) for p in parts)
    except ValueError:
        raise ValueError(f"expected three numbers, got {text!r}") from None
    if len(values) != 3 or not all(np.isfinite(values)):
        raise ValueError(f"expected three finite numbers, got {text!r}")
    return values  # type: ignore[return-value]


def parse_delimiter(text: str) -> str:
    """One delimiter character; ``tab`` or ``\\t`` for a tab (for the ``delimiter`` option)."""
    delimiter = "\t" if text in ("tab", "\\t") else text
    if len(delimiter) != 1:
        raise ValueError(f"expected one character (or 'tab'), got {text!r}")
    return delimiter


def parse_mapping(text: str) -> dict[str, str]:
    """``"a=x,b=y"`` -> ``{"a": "x", "b": "y"}`` (for the ``columns`` and ``units`` options)."""
    mapping = {}
    for item in (part.strip() for part in text.split(",")):
        key, sep, value = item.partition("=")
        if not sep or not key.strip() or not value.strip():
            raise ValueError(f"expected key=value pairs separated by commas, got {item!r}")
        if key.strip() in mapping:
            raise ValueError(f"{key.strip()!r} is given twice")
        mapping[key.strip()] = value.strip()
    return mapping


def parse_positive_float(value: Any) -> float:
    """A finite positive number (a rate); raises ValueError otherwise."""
    number = float(value)
    if not (np.isfinite(number) and number > 0):
        raise ValueError(f"must be a positive number, got {value!r}")
    return number


def parse_boolean(text: str) -> bool:
    """``true``, ``yes``, ``1`` or ``false``, ``no``, ``0`` (any case, blanks around ignored)."""
    value = text.strip().lower()
    if value in ("true", "yes", "1"):
        return True
    if value in ("false", "no", "0"):
        return False
    raise ValueError(f"expected true or false, got {text!r}")


def parse_byte_count(text: str) -> int:
    """A positive number of bytes from an option's text (``2000000000`` or ``2e9``)."""
    value = float(text)
    if not (np.isfinite(value) and value >= 1):
        raise ValueError(f"must be a positive number of bytes, got {text!r}")
    return int(value)
