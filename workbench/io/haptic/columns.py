"""Any delimited haptic log with a header row, described by a column map: format ``haptic-columns``.

The options say how to read it: ``columns`` (recording column = source header
name, e.g. ``time_s=t,fx_n=Force X,...``), ``units`` (recording column = source
unit, e.g. ``time_s=ms,fx_n=lbf``; default SI), ``skip_lines`` (lines before the
header row), ``delimiter``, and the wrench-frame and tool options of ``ft-csv``.
The format cannot be detected from the content: name it with ``--format``.
The table is read by :func:`workbench.io.column_map.read_mapped_columns`.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any, Final

from numpy.typing import ArrayLike

from workbench.data import Recording
from workbench.data.units import to_si
from workbench.docstrings import fill_doc
from workbench.errors import UsageError
from workbench.io.column_map import read_mapped_columns
from workbench.io.haptic.wrench_log import (
    TOOL_OPTIONS,
    UNITS,
    column_problem,
    finish_recording,
    frame_and_point,
    tool_entry,
)
from workbench.io.options import parse_delimiter, parse_mapping, parse_positive_float

__all__ = ["OPTIONS", "read_haptic_columns", "sniff_text"]


def sniff_text(head: bytes, path: Path) -> bool:
    """True for text (no NUL bytes): a column map can describe any delimited log."""
    return b"\x00" not in head


@fill_doc
def read_haptic_columns(
    path: str | Path,
    *,
    meta: Mapping[str, Any] | None = None,
    columns: Mapping[str, str] | None = None,
    units: Mapping[str, str] | None = None,
    skip_lines: int = 0,
    delimiter: str = ",",
    rate_hz: float | None = None,
    device: str | None = None,
    wrench_frame: str = "world",
    wrench_point_m: ArrayLike = (0.0, 0.0, 0.0),
    tool_name: str | None = None,
    tool_mass_kg: float | None = None,
    tool_com_m: ArrayLike | None = None,
) -> Recording:
    """Read a delimited haptic log described by a column map (``haptic-columns``).

    Parameters
    ----------
    path
        The log: ``skip_lines`` lines, a header row, one row per sample.
    %(meta)s
    columns
        Recording column -> source header name; must cover ``time_s`` and the
        six wrench columns, the pose all or none, ``contact`` optionally.
    units
        Recording column -> source unit (``ms``, ``mm``, ``lbf``, ``lbf-in``,
        ``N*mm``, ...); unlisted columns are SI already.
    skip_lines, delimiter
        Lines before the header row; the cell separator.
    rate_hz, device
        The instrument's nominal rate and name.
    %(wrench_frame_options)s
    %(tool_options)s

    Returns
    -------
    Recording
        Modality ``haptic``, format ``haptic-columns``; ``extra`` also holds
        ``columns`` and ``source_units``.

    Raises
    ------
    UsageError
        For a missing or malformed column map, units or options.
    IngestError
        For a source column the header row does not have, or bad data.
    """
    path = Path(path)
    if not columns:
        raise UsageError(
            "format haptic-columns needs the option columns=<column>=<source name>,..."
        )
    units = dict(units or {})
    try:
        frame, point = frame_and_point(wrench_frame, wrench_point_m)
        tool = tool_entry(tool_name, tool_mass_kg, tool_com_m)
    except ValueError as exc:
        raise UsageError(f"haptic-columns option: {exc}") from None
    if skip_lines < 0:
        raise UsageError(f"skip_lines must not be negative, got {skip_lines}")
    if len(delimiter) != 1 or delimiter in '"\r\n':
        raise UsageError(
            f"delimiter must be one character other than a quote or line end, got {delimiter!r}"
        )
    targets = list(columns)
    problem = column_problem(targets)
    if problem is not None:
        raise UsageError(f"column map: {problem[0]}", field=problem[1])
    factors = {}
    for target, unit in units.items():
        if target not in columns:
            raise UsageError("a unit is given for a column the map does not name", field=target)
        try:
            si, factor = to_si(unit)
        except KeyError:
            si, factor = "", 0.0
        if si != UNITS[target]:
            raise UsageError(f"unit {unit!r} cannot be converted to {UNITS[target]}", field=target)
        factors[target] = factor
    mapped = read_mapped_columns(path, columns, skip_lines=skip_lines, delimiter=delimiter)
    samples = mapped.samples
    for target, factor in factors.items():
        samples[target] *= factor
    try:
        rate = None if rate_hz is None else parse_positive_float(rate_hz)
    except ValueError as exc:
        raise UsageError(f"rate_hz {exc}") from None
    return finish_recording(
        samples,
        path,
        format_id="haptic-columns",
        meta=meta,
        device=device,
        rate_hz=rate,
        extra={
            "wrench_frame": frame,
            "wrench_point_m": point,
            "tool": tool,
            "columns": dict(columns),
            "source_units": units,
        },
        row_line=mapped.row_line,
        file_fields=mapped.sources,
    )


#: Command-line options of ``haptic-columns`` (``-o name=value``) and their converters.
OPTIONS: Final = {
    **TOOL_OPTIONS,
    "columns": parse_mapping,
    "units": parse_mapping,
    "skip_lines": int,
    "delimiter": parse_delimiter,
    "device": str,
}
