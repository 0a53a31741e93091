"""Tactile frames as CSV: format ``iobject-csv``.

UTF-8, comma-separated: five header lines in this order, a column header row,
one row per frame::

    # iObject tactile frames
    # layout: iobject
    # sample_rate_hz: 300
    # time_unit: s
    # values: counts
    frame,time,t_0_0,t_0_1,...,t_10_19
    0,0,0,0,...

- ``layout`` is a built-in layout name or a layout file in the data file's
  folder, relative to it (:mod:`workbench.io.file_references`: absolute paths
  and paths leading out of the folder are refused); the reader option
  ``layout`` overrides it and may name any file;
- ``sample_rate_hz`` is the frame rate the device was set to;
- ``time_unit`` is ``s`` or ``ms`` for the ``time`` column, or ``none`` when
  there is no time column and frame ``f`` was taken at ``f / sample_rate_hz``;
- ``values`` is ``counts`` (ADC readings, integers from 0 to the
  calibration's ``adc_max_count``) or ``kPa`` (already calibrated, >= 0);
- ``frame`` is the device's frame counter (strictly increasing integers; gaps
  are dropped frames); the tactel columns are the layout's, in any order.

The Recording is described in :mod:`workbench.io.tactile.frames`.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.csv as pacsv

from workbench.data import Recording, to_si
from workbench.data.layout import TactileLayout
from workbench.docstrings import fill_doc
from workbench.errors import IngestError
from workbench.io.tactile.calibration import TactileCalibration
from workbench.io.tactile.frames import (
    DEVICE,
    IOBJECT_SAMPLE_RATE_HZ,
    VALUES,
    calibration_for,
    layout_for,
    tactile_recording,
    writer_inputs,
)
from workbench.io.text import (
    data_row_line,
    key_value,
    read_header_lines,
    read_numeric_arrow,
    split_fields,
)

__all__ = ["OPTIONS", "read_iobject_csv", "sniff_iobject_csv", "write_iobject_csv"]
_TITLE = "# iObject tactile frames"
_HEADER_KEYS = ("layout", "sample_rate_hz", "time_unit", "values")
_N_HEADER = 1 + len(_HEADER_KEYS)


def sniff_iobject_csv(head: bytes, path: Path) -> bool:
    """True when the file starts with the title line ``# iObject tactile frames``."""
    return head.removeprefix(b"\xef\xbb\xbf").startswith(_TITLE.encode())


def _parse_csv_header(path: Path) -> dict[str, Any]:
    lines = read_header_lines(path, _N_HEADER + 1)
    if not lines or lines[0].strip() != _TITLE:
        raise IngestError(f"first line must be '{_TITLE}'", path=path, line=1)
    header: dict[str, Any] = {}
    for number, key in enumerate(_HEADER_KEYS, start=2):
        pair = key_value(lines[number - 1]) if len(lines) >= number else None
        if pair is None or pair[0] != key:
            raise IngestError(
                f"expected the header line '# {key}: ...'", path=path, line=number, field=key
            )
        header[key] = pair[1]
    try:
        header["sample_rate_hz"] = float(header["sample_rate_hz"])
    except ValueError:
        header["sample_rate_hz"] = float("nan")
    if not (np.isfinite(header["sample_rate_hz"]) and header["sample_rate_hz"] > 0):
        raise IngestError(
            "sample rate must be a positive number of Hz", path=path, line=3, field="sample_rate_hz"
        )
    if header["time_unit"] not in ("s", "ms", "none"):
        raise IngestError(
            f"{header['time_unit']!r} is not one of s, ms, none",
            path=path,
            line=4,
            field="time_unit",
        )
    if header["values"] not in VALUES:
        raise IngestError(
            f"{header['values']!r} is not one of {', '.join(VALUES)}",
            path=path,
            line=5,
            field="values",
        )
    if len(lines) <= _N_HEADER:
        raise IngestError("missing column header row", path=path, line=_N_HEADER + 1)
    header["columns"] = split_fields(lines[_N_HEADER])
    return header


def _tactel_count_error(
    path: Path, layout: TactileLayout, present: list[str], **where: Any
) -> IngestError:
    missing = [t for t in layout.tactels if t not in present]
    return IngestError(
        f"wrong number of tactels for the layout: the file has {len(present)}, "
        f"layout {layout.name!r} has {layout.n_tactels}",
        path=path,
        field=missing[0] if missing else None,
        **where,
    )


@fill_doc
def read_iobject_csv(
    path: str | Path,
    *,
    meta: Mapping[str, Any] | None = None,
    layout: str | Path | TactileLayout | None = None,
    calibration: str | Path | TactileCalibration | None = None,
) -> Recording:
    """Read tactile frames from a CSV file (format ``iobject-csv``, see the module docstring).

    Parameters
    ----------
    path
        The file.
    %(meta)s
    layout
        Layout to use instead of the one the header names.
    %(tactile_calibration)s

    Returns
    -------
    Recording
        ``time_s`` and one kPa column per tactel, in layout order.

    Raises
    ------
    IngestError
        Naming the line and field: a missing or reordered header line, a
        tactel column missing or not in the layout, a cell that is not a
        number, a negative or out-of-range reading, a frame counter that does
        not increase, a time that repeats or goes back.

    References
    ----------
    Paper 004 (iObject), Sec. IV-B/C: 220 tactels, 20 x 11 on the rolled-out
    shell, 300 frames/s.
    """
    path = Path(path)
    header = _parse_csv_header(path)
    found, layout_info = layout_for(path, header["layout"], layout, line=2)
    columns = header["columns"]
    timed = header["time_unit"] != "none"
    expected = {"frame", *(["time"] if timed else []), *found.tactels}
    header_line = _N_HEADER + 1
    for column in columns:
        if column not in expected:
            if column.startswith("t_"):
                raise _tactel_count_error(
                    path, found, [c for c in columns if c.startswith("t_")], line=header_line
                )
            raise IngestError("unknown column", path=path, line=header_line, field=column)
    for column in ("frame", "time") if timed else ("frame",):
        if column not in columns:
            raise IngestError("column is missing", path=path, line=header_line, field=column)
    tactels = [c for c in columns if c.startswith("t_")]
    if len(set(tactels)) == len(tactels) and len(tactels) != found.n_tactels:
        raise _tactel_count_error(path, found, tactels, line=header_line)
    table = read_numeric_arrow(path, skip_lines=_N_HEADER)

    # one contiguous run per column
    data = np.empty((table.num_rows, 1 + found.n_tactels), order="F")
    for j, name in enumerate(found.tactels, start=1):
        _copy_column(table.column(name), data[:, j])
    frame = table.column("frame").to_numpy()
    if timed:
        _copy_column(table.column("time"), data[:, 0])
        data[:, 0] *= to_si(header["time_unit"])[1]
    del table
    first_data_line = header_line + 1
    return tactile_recording(
        path,
        data,
        frame,
        timed=timed,
        layout=found,
        layout_info=layout_info,
        values=header["values"],
        calibration=calibration_for(calibration),
        sample_rate_hz=header["sample_rate_hz"],
        device=DEVICE,
        format="iobject-csv",
        labels=meta,
        row_line=lambda row: data_row_line(path, first_data_line, row),
        file_fields={"time_s": "time"},
    )


def _copy_column(column: pa.ChunkedArray, out: np.ndarray) -> None:
    """Copy a float64 column into ``out`` chunk by chunk (each chunk's buffer is viewed, not copied)."""
    start = 0
    for chunk in column.chunks:
        out[start : start + len(chunk)] = chunk.to_numpy(zero_copy_only=False)
        start += len(chunk)


@fill_doc
def write_iobject_csv(
    time_s: np.ndarray | None,
    counts: np.ndarray,
    path: str | Path,
    *,
    frame: np.ndarray | None = None,
    layout: str | Path = "iobject",
    sample_rate_hz: float = IOBJECT_SAMPLE_RATE_HZ,
    values: str = "counts",
) -> Path:
    """Write tactile frames as ``iobject-csv`` (module docstring), deterministically.

    Parameters
    ----------
    time_s
        Frame times in seconds, shape ``(T,)``, written exactly; ``None``
        writes no time column (``time_unit: none``: times follow from the
        frame counter and the rate).
    counts
        Readings, shape ``(T, n_rows, n_cols)`` of the layout's grid: integer
        ADC counts (``values="counts"``, what the device logs) or kPa.
    %(destination)s
    frame
        Frame counter (default ``0 .. T-1``).
    layout
        Built-in layout name or layout file (relative to the destination's
        folder), written into the header as given.
    sample_rate_hz
        Frame rate written into the header.
    values
        ``"counts"`` or ``"kPa"``.

    Returns
    -------
    pathlib.Path
    """
    path = Path(path)
    time_s, grid, frame, found = writer_inputs(
        time_s, counts, frame, layout, values, sample_rate_hz, path
    )
    readings = found.from_grid(grid)
    if values == "counts":
        readings = readings.astype(np.int64)
    columns = {"frame": pa.array(frame)}
    if time_s is not None:
        columns["time"] = pa.array(time_s)
    columns.update({t: pa.array(readings[:, j]) for j, t in enumerate(found.tactels)})
    header = [
        _TITLE,
        f"# layout: {layout}",
        f"# sample_rate_hz: {float(sample_rate_hz)!r}",
        f"# time_unit: {'s' if time_s is not None else 'none'}",
        f"# values: {values}",
        ",".join(columns),
    ]
    with open(path, "wb") as handle:
        handle.write(("\n".join(header) + "\n").encode("utf-8"))
        pacsv.write_csv(
            pa.table(columns), handle, write_options=pacsv.WriteOptions(include_header=False)
        )
    return path


#: Command-line options of ``iobject-csv`` (``-o name=value``) and their converters.
OPTIONS: dict[str, Any] = {"layout": str, "calibration": str}
