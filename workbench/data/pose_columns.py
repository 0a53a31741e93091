"""Column names of poses: rigid bodies and markers (mocap), the tool (haptic).

Every mocap reader produces, and every mocap writer expects, these columns
after ``time_s`` (a haptic recording's tool pose uses the same body fields
under the prefix ``tool``):

- a **rigid body** ``<body>`` has ``<body>.qx``, ``.qy``, ``.qz``, ``.qw``
  (orientation, scalar-last unit quaternion, unit ``"1"``), ``<body>.x_m``,
  ``.y_m``, ``.z_m`` (position of the body's pivot, m) and optionally
  ``<body>.marker_error_m`` (mean distance of its markers from where the body
  model expects them, m);
- a **marker** ``<marker>`` has ``<marker>.x_m``, ``.y_m``, ``.z_m`` (m) and
  optionally ``<marker>.marker_quality`` (0 to 1, unit ``"1"``).

Prefixes are the source names slugified (lower case, ``[a-z0-9_]``): Motive's
``Thumb:Marker1`` becomes ``thumb_marker1``. Two sources that slugify to the
same prefix get ``_2``, ``_3``, ... appended in file order; the readers record
the original names in ``extra["names"]``.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Final

import numpy as np

from workbench.data.recording_id import slug

QUATERNION: Final[tuple[str, ...]] = ("qx", "qy", "qz", "qw")
POSITION: Final[tuple[str, ...]] = ("x_m", "y_m", "z_m")
BODY_FIELDS: Final[tuple[str, ...]] = QUATERNION + POSITION
MARKER_FIELDS: Final[tuple[str, ...]] = POSITION
#: Optional fields and the kind of entity that may carry them.
OPTIONAL_FIELDS: Final[dict[str, str]] = {"marker_error_m": "body", "marker_quality": "marker"}
#: How far a tracked quaternion's norm may be from 1 before a reader refuses it.
QUATERNION_NORM_TOLERANCE: Final = 1e-3
#: Unit of every field.
FIELD_UNITS: Final[dict[str, str]] = {
    **{q: "1" for q in QUATERNION},
    **{p: "m" for p in POSITION},
    "marker_error_m": "m",
    "marker_quality": "1",
}


def column_units(columns: Iterable[str]) -> dict[str, str]:
    """Unit of each pose column (``time_s`` and ``<entity>.<field>`` names), for a Recording.

    Parameters
    ----------
    columns
        Column names: ``time_s`` and names whose field is in :data:`FIELD_UNITS`.

    Returns
    -------
    dict
        ``{column: unit}``.
    """
    return {c: "s" if c == "time_s" else FIELD_UNITS[c.rpartition(".")[2]] for c in columns}


def unique_prefixes(names: Sequence[str], fallback: str = "entity") -> list[str]:
    """Column prefixes for source names: slugified, made unique in order.

    Parameters
    ----------
    names
        Source names in file order.
    fallback
        Stem for a name that slugifies to nothing (``fallback1``, ...).

    Returns
    -------
    list of str
        One prefix per name; a repeated prefix gets ``_2``, ``_3``, ...
    """
    used: set[str] = set()
    prefixes = []
    for number, name in enumerate(names, start=1):
        base = slug(name) or f"{fallback}{number}"
        prefix, count = base, 1
        while prefix in used:
            count += 1
            prefix = f"{base}_{count}"
        used.add(prefix)
        prefixes.append(prefix)
    return prefixes


def entities(columns: Iterable[str]) -> tuple[list[str], list[str]]:
    """The rigid bodies and markers that a recording's columns describe.

    Parameters
    ----------
    columns
        Sample columns (``time_s`` is ignored).

    Returns
    -------
    bodies, markers
        Prefixes in order of first appearance.

    Raises
    ------
    ValueError
        For a column outside the naming scheme, or a prefix whose fields are
        neither a complete body nor a complete marker.
    """
    fields: dict[str, set[str]] = {}
    for column in columns:
        if column == "time_s":
            continue
        prefix, _, field = column.rpartition(".")
        if not prefix or field not in FIELD_UNITS:
            raise ValueError(
                f"column {column!r} is not <body or marker>.<field> with a known field"
            )
        fields.setdefault(prefix, set()).add(field)
    bodies, markers = [], []
    for prefix, present in fields.items():
        kind = (
            "body"
            if present >= set(BODY_FIELDS)
            else "marker"
            if present >= set(MARKER_FIELDS)
            else None
        )
        required = set(BODY_FIELDS if kind == "body" else MARKER_FIELDS)
        extra = present - required
        if kind is None or any(OPTIONAL_FIELDS.get(f) != kind for f in extra):
            raise ValueError(
                f"columns of {prefix!r} ({', '.join(sorted(present))}) are neither a rigid body nor a marker"
            )
        (bodies if kind == "body" else markers).append(prefix)
    return bodies, markers


def first_bad_quaternion(
    quaternions: np.ndarray, tolerance: float = QUATERNION_NORM_TOLERANCE
) -> tuple[int, str] | None:
    """The first row of ``(T, 4)`` quaternions that is not a unit quaternion or fully missing.

    Parameters
    ----------
    quaternions
        ``(T, 4)`` scalar-last quaternions; a row of four NaN is a missing sample.
    tolerance
        Largest accepted ``| |q| - 1 |``.

    Returns
    -------
    (row, reason) or None
        ``None`` when every row is a unit quaternion or missing.
    """
    finite = np.isfinite(quaternions)
    partial = finite.any(axis=1) & ~finite.all(axis=1)
    components = np.where(finite, quaternions, 0.0)
    # the norm scaled by the largest component, so that squaring a huge component cannot overflow
    scale = np.abs(components).max(axis=1, initial=0.0)
    scale[scale == 0.0] = 1.0
    with np.errstate(over="ignore"):  # a norm beyond the largest double is infinite, and refused
        norm = scale * np.linalg.norm(components / scale[:, None], axis=1)
    bad = partial | (finite.all(axis=1) & (np.abs(norm - 1.0) > tolerance))
    if not bad.any():
        return None
    row = int(np.argmax(bad))
    return row, "rotation partly missing" if partial[
        row
    ] else f"rotation quaternion has norm {norm[row]:.6g}, not 1"
