"""The workbench's PHANTOM / CHAI3D-style haptic log: format ``haptic-csv``, read and written.

Layout (written by :func:`write_haptic_csv`)::

    # grasp-workbench haptic log v1
    # device: PHANTOM Omni
    # rate_hz: 100
    # wrench_frame: world
    # wrench_point_m: 0 0 0
    # tool_name: hammer
    # tool_mass_kg: 0.45
    # tool_com_m: 0 0 0.12
    time_s,tool.x_m,...,tool.qw,fx_n,fy_n,fz_n,tx_nm,ty_nm,tz_nm,contact
    0,0.1,...

Line 1 identifies the format. ``# key: value`` lines follow in any order:
``wrench_frame``, ``wrench_point_m``, ``tool_name``, ``tool_mass_kg``
and ``tool_com_m`` are required, ``device`` and ``rate_hz`` optional;
vectors are three numbers separated by blanks or commas. Then one header
row with the recording's column names (any order; pose columns all or
none; ``contact`` optional) and one comma-separated row per sample.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Final

import numpy as np
import pyarrow as pa
import pyarrow.csv as pacsv
from numpy.typing import ArrayLike

from workbench.data import Recording
from workbench.docstrings import fill_doc
from workbench.errors import FormatError, IngestError
from workbench.io.haptic.wrench_log import (
    COLUMNS,
    MAX_HEADER_LINES,
    POSE,
    WRENCH,
    check_wrench_frame,
    column_problem,
    finish_recording,
    frame_and_point,
    tool_entry,
)
from workbench.io.options import parse_positive_float, parse_vector
from workbench.io.text import (
    data_row_line,
    key_value,
    read_header_lines_checked,
    read_numeric_table,
    split_fields,
)

__all__ = ["MAGIC", "read_haptic_csv", "sniff_haptic_csv", "write_haptic_csv"]
MAGIC: Final = "# grasp-workbench haptic log v1"
_REQUIRED_KEYS: Final = frozenset(
    {"wrench_frame", "wrench_point_m", "tool_name", "tool_mass_kg", "tool_com_m"}
)


def _mass(text: str) -> float:
    return tool_entry(None, float(text), None)["mass_kg"]


#: How each ``haptic-csv`` header value is parsed (each raises ValueError on bad text).
_HEADER_PARSERS: Final = {
    "device": str,
    "rate_hz": parse_positive_float,
    "wrench_frame": check_wrench_frame,
    "wrench_point_m": parse_vector,
    "tool_name": str,
    "tool_mass_kg": _mass,
    "tool_com_m": parse_vector,
}


def sniff_haptic_csv(head: bytes, path: Path) -> bool:
    """True when line 1 is the workbench's haptic-log signature (any version)."""
    return head.removeprefix(b"\xef\xbb\xbf").startswith(MAGIC[:-1].encode())


def _haptic_header(path: Path) -> tuple[dict[str, str], list[str], int]:
    """The ``key: value`` pairs, the column names and the number of header lines."""
    lines = read_header_lines_checked(path, MAX_HEADER_LINES)
    if not lines:
        raise FormatError("file is empty", path=path)
    if lines[0].strip() != MAGIC:
        raise FormatError(f"line 1 must be {MAGIC!r}", path=path, line=1)
    pairs: dict[str, str] = {}
    for number, line in enumerate(lines[1:], start=2):
        if not line.startswith("#"):
            if not line.strip():
                raise IngestError(
                    "blank line where the column header row belongs", path=path, line=number
                )
            names = split_fields(line)
            missing = sorted(_REQUIRED_KEYS - set(pairs))
            if missing:
                raise IngestError("header line missing", path=path, line=number, field=missing[0])
            problem = column_problem(names)
            if problem is not None:
                raise IngestError(problem[0], path=path, line=number, field=problem[1])
            return pairs, names, number
        parsed = key_value(line)
        if parsed is None or parsed[0] not in _HEADER_PARSERS:
            raise IngestError(
                f"expected '# key: value' with a key among {', '.join(_HEADER_PARSERS)}",
                path=path,
                line=number,
                field=parsed[0] if parsed else None,
            )
        key, value = parsed
        if key in pairs:
            raise IngestError("header key appears twice", path=path, line=number, field=key)
        pairs[key] = value
    raise IngestError(
        f"no column header row in the first {MAX_HEADER_LINES} lines", path=path, line=len(lines)
    )


@fill_doc
def read_haptic_csv(path: str | Path, *, meta: Mapping[str, Any] | None = None) -> Recording:
    """Read a ``haptic-csv`` log (the workbench's PHANTOM / CHAI3D-style format).

    Parameters
    ----------
    path
        The log.
    %(meta)s

    Returns
    -------
    Recording
        Modality ``haptic``; columns and ``extra`` as in :mod:`workbench.io.haptic`.

    Raises
    ------
    IngestError
        Naming the line and field of the first problem.
    """
    path = Path(path)
    pairs, names, header_line = _haptic_header(path)
    values = {}
    for number, (key, text) in enumerate(pairs.items(), start=2):
        try:
            values[key] = _HEADER_PARSERS[key](text)
        except ValueError as exc:
            raise IngestError(str(exc), path=path, line=number, field=key) from None
    samples = read_numeric_table(path, skip_lines=header_line, names=names)
    return finish_recording(
        samples,
        path,
        format_id="haptic-csv",
        meta=meta,
        device=values.get("device") or None,
        rate_hz=values.get("rate_hz"),
        extra={
            "wrench_frame": values["wrench_frame"],
            "wrench_point_m": list(values["wrench_point_m"]),
            "tool": tool_entry(
                values["tool_name"] or None, values["tool_mass_kg"], values["tool_com_m"]
            ),
        },
        row_line=lambda row: data_row_line(path, header_line + 1, row),
    )


@fill_doc
def write_haptic_csv(
    data: Recording | Mapping[str, ArrayLike],
    path: str | Path,
    *,
    device: str | None = None,
    rate_hz: float | None = None,
    wrench_frame: str | None = None,
    wrench_point_m: ArrayLike | None = None,
    tool: Mapping[str, Any] | None = None,
) -> Path:
    """Write a haptic recording, or columns of arrays, as a ``haptic-csv`` log.

    Parameters
    ----------
    data
        A haptic Recording, or a mapping (e.g. a DataFrame) from the
        recording's column names to equal-length arrays in SI units.
    %(destination)s
    device, rate_hz
        Written when known; default: the Recording's ``device`` and ``sample_rate_hz``.
    wrench_frame, wrench_point_m, tool
        ``"world"`` or ``"tool"``; the torque reference point in tool coordinates; ``{"name",
        "mass_kg", "com_m"}``. Default: the Recording's ``extra``; required
        for arrays.

    Returns
    -------
    Path
        ``path``. The same input gives the same bytes; reading it back gives
        the same samples and ``extra``.

    Raises
    ------
    ValueError
        For unknown or missing columns, arrays of different lengths, or missing
        or malformed wrench-frame and tool metadata.
    """
    if isinstance(data, Recording):
        extra = data.meta.extra
        columns = {c: data.samples[c].to_numpy() for c in data.samples.columns}
        device = device or data.meta.device
        rate_hz = rate_hz or data.meta.sample_rate_hz
        wrench_frame = wrench_frame or extra.get("wrench_frame")
        wrench_point_m = extra.get("wrench_point_m") if wrench_point_m is None else wrench_point_m
        tool = tool or extra.get("tool")
    else:
        columns = {c: np.asarray(data[c]) for c in data}
    if wrench_frame is None or wrench_point_m is None or tool is None:
        raise ValueError("wrench_frame, wrench_point_m and tool are required")
    frame, point = frame_and_point(wrench_frame, wrench_point_m)
    checked = tool_entry(tool.get("name"), tool.get("mass_kg"), tool.get("com_m"))
    unknown = sorted(set(columns) - set(COLUMNS))
    if unknown:
        raise ValueError(f"unknown column {unknown[0]!r}; columns are {', '.join(COLUMNS)}")
    order = [c for c in COLUMNS if c in columns]
    missing = [c for c in ("time_s", *WRENCH) if c not in columns] + (
        [c for c in POSE if c not in columns] if any(c in columns for c in POSE) else []
    )
    if missing:
        raise ValueError(f"column {missing[0]!r} is missing")
    if len({len(columns[c]) for c in order}) != 1:
        raise ValueError("columns have different lengths")
    if checked["mass_kg"] is None or checked["com_m"] is None:
        raise ValueError("tool mass_kg and com_m are required")

    def vector(values: Sequence[float]) -> str:
        return " ".join(repr(float(v)) for v in values)

    header = [MAGIC]
    if device:
        header.append(f"# device: {device}")
    if rate_hz:
        header.append(f"# rate_hz: {float(rate_hz)!r}")
    header += [
        f"# wrench_frame: {frame}",
        f"# wrench_point_m: {vector(point)}",
        f"# tool_name: {checked['name'] or ''}",
        f"# tool_mass_kg: {checked['mass_kg']!r}",
        f"# tool_com_m: {vector(checked['com_m'])}",
        ",".join(order),
    ]
    table = pa.table(
        {
            c: pa.array(np.asarray(columns[c], dtype=np.int64 if c == "contact" else float))
            for c in order
        }
    )
    path = Path(path)
    with open(path, "wb") as handle:
        handle.write(("\n".join(header) + "\n").encode("utf-8"))
        pacsv.write_csv(
            table,
            handle,
            write_options=pacsv.WriteOptions(include_header=False, quoting_style="none"),
        )
    return path
