"""Tactile frames of the iObject and other tactile arrays: ``iobject-csv``, ``iobject-npz``, ``iobject-npy``.

The iObject carries 220 resistive tactels on its decagonal shell, 20 around by
11 along the height when rolled out, and is read at 300 frames/s (paper 004,
Sec. IV-B). The device logs raw ADC counts; the readers turn them into
pressure in kPa with a :class:`~workbench.io.tactile_calibration.TactileCalibration`
(the documented default, or a calibration file given with the reader option
``calibration``) and zero the readings below its noise floor. Which tactel is
where is data, not code: a :class:`~workbench.data.layout.TactileLayout`
(built-in ``iobject``, or a layout file) gives each tactel its grid cell,
position, normal and area, and the same readers ingest any other array with
its own layout.

A Recording of the tactile modality has ``time_s`` and one column per tactel
of the layout, ``t_<row>_<col>`` in layout order, in kPa. ``extra`` holds
``layout`` (name, source: ``builtin`` or the layout file's path, sha256),
``calibration`` (the parameters used, ``None`` for files that hold kPa),
``values`` (``counts`` or ``kPa``, what the file held), ``time_origin_s``
(times are shifted to start at 0), ``first_frame`` and ``dropped_frames``
(gaps in the frame counter).

Format ``iobject-csv``
----------------------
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

Format ``iobject-npz``
----------------------
A NumPy ``.npz`` archive with the members ``time_s`` (float seconds, shape
``(T,)``) and ``counts`` (shape ``(T, n_rows, n_cols)`` of the layout's grid,
integer ADC readings) or ``pressure_kpa`` (same shape, kPa); optional
``frame`` (``(T,)`` integers), ``layout`` (a string as in the CSV header),
``sample_rate_hz`` and ``device`` (scalars). Grid cells without a tactel are
ignored. Members are stored or deflated, as NumPy writes them, and together
take at most :data:`MAX_RECORDING_BYTES` as float64 (reader option
``max_bytes``), checked from their headers before they are decompressed.

Format ``iobject-npy``
----------------------
A NumPy ``.npy`` array of shape ``(T, n_rows, n_cols)`` of counts, frame
``k`` at ``k / sample_rate_hz`` (reader options ``sample_rate_hz``, default
300, ``layout``, default ``iobject``, ``values``, default ``counts``, and
``max_bytes``, default :data:`MAX_RECORDING_BYTES`, checked from the header).
"""

from __future__ import annotations

import functools
import io
import struct
import tokenize
import warnings
import zipfile
import zlib
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Final

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.csv as pacsv

from workbench.data import Recording, file_sha256, to_si
from workbench.data.layout import (
    TactileLayout,
    builtin_layout_names,
    load_builtin_layout,
    read_layout,
)
from workbench.errors import IngestError
from workbench.io.file_references import referenced_file
from workbench.io.registry import Format, register_format
from workbench.io.tactile_calibration import (
    DEFAULT_CALIBRATION,
    TactileCalibration,
    read_tactile_calibration,
)
from workbench.io.text import (
    build_recording,
    data_row_line,
    key_value,
    read_header_lines,
    read_numeric_arrow,
    shift_to_start,
    split_fields,
)

__all__ = [
    "IOBJECT_SAMPLE_RATE_HZ",
    "MAX_RECORDING_BYTES",
    "read_iobject_csv",
    "read_iobject_npy",
    "read_iobject_npz",
    "resolve_layout",
    "write_iobject_csv",
    "write_iobject_npy",
    "write_iobject_npz",
]

#: Frame rate of the iObject in the grasp-quality study (paper 004, Sec. IV-C).
IOBJECT_SAMPLE_RATE_HZ: Final[float] = 300.0

#: Most bytes the arrays of one ``.npz``/``.npy`` recording may take as float64 (1 GiB: 34 minutes of
#: the 220 iObject tactels at 300 frames/s; a demonstration lasts seconds). Checked from the array
#: headers before anything is decompressed or read; the reader option ``max_bytes`` raises it.
MAX_RECORDING_BYTES: Final[int] = 1 << 30

_TITLE = "# iObject tactile frames"
_HEADER_KEYS = ("layout", "sample_rate_hz", "time_unit", "values")
_N_HEADER = 1 + len(_HEADER_KEYS)
_VALUES = ("counts", "kPa")
_DEVICE = "iObject"
_CHUNK_VALUES = 1 << 17
_FLOAT_BYTES = np.dtype(np.float64).itemsize
_MAX_EXACT_INTEGER = 2.0**53
_ZIP_DATE = (1980, 1, 1, 0, 0, 0)
#: Zip compression methods of NumPy's archives (``savez``, ``savez_compressed``).
_NPZ_COMPRESSIONS = frozenset({zipfile.ZIP_STORED, zipfile.ZIP_DEFLATED})
#: What NumPy's and zipfile's readers raise on damaged archives and headers.
_NPZ_ERRORS = (
    OSError,
    ValueError,
    EOFError,
    KeyError,
    SyntaxError,
    tokenize.TokenError,
    zipfile.BadZipFile,
    zlib.error,
    struct.error,
    NotImplementedError,
)


def resolve_layout(
    layout: str | Path | TactileLayout, base: Path | None = None
) -> tuple[TactileLayout, dict[str, Any]]:
    """The layout a file or an option names, and how to record it.

    Parameters
    ----------
    layout
        A :class:`TactileLayout`, a built-in layout name, or a layout file.
    base
        Folder of the file that names ``layout``: the name is then a
        reference read from that file, and a layout file must lie in that
        folder (:func:`~workbench.io.file_references.referenced_file`: no
        absolute path, no ``..`` or link leading out). ``None`` for a layout
        the user names (a reader option), which may be anywhere.

    Returns
    -------
    layout, description
        ``description`` (for ``extra["layout"]``): ``name``, ``source``
        (``"builtin"``, ``"object"`` or the file path) and ``sha256`` of the file.

    Raises
    ------
    IngestError
        If the named file is not allowed, does not exist, or cannot be read as a layout.
    """
    if isinstance(layout, TactileLayout):
        return layout, {"name": layout.name, "source": "object", "sha256": None}
    if isinstance(layout, str) and layout in builtin_layout_names():
        found = _builtin_layout(layout)
        return found, {"name": found.name, "source": "builtin", "sha256": None}
    if base is not None:
        try:
            path = referenced_file(str(layout), base, field="layout")
        except IngestError as exc:
            builtin = ", ".join(builtin_layout_names())
            raise IngestError(
                f"not a built-in layout ({builtin}) and {exc.message}", field="layout"
            ) from None
    else:
        path = Path(layout)
        if not path.is_file():
            raise IngestError(
                f"layout {str(layout)!r} is neither a built-in layout ({', '.join(builtin_layout_names())}) nor a file",
                field="layout",
            )
    found = read_layout(path)
    return found, {"name": found.name, "source": str(path), "sha256": file_sha256(path)}


@functools.lru_cache(maxsize=8)
def _builtin_layout(name: str) -> TactileLayout:
    return load_builtin_layout(name)


def _layout_for(
    path: Path, named: str, option: str | Path | TactileLayout | None, line: int | None = None
) -> tuple[TactileLayout, dict[str, Any]]:
    """The layout a file names (on ``line``, relative to its folder) unless the reader option gives one."""
    try:
        return resolve_layout(named, path.parent) if option is None else resolve_layout(option)
    except IngestError as exc:
        raise exc.located(path=path, line=line if option is None else None) from None


def _calibration(calibration: str | Path | TactileCalibration | None) -> TactileCalibration:
    if calibration is None:
        return DEFAULT_CALIBRATION
    if isinstance(calibration, TactileCalibration):
        return calibration
    return read_tactile_calibration(calibration)


def sniff_iobject_csv(head: bytes, path: Path) -> bool:
    """True when the file starts with the title line ``# iObject tactile frames``."""
    return head.removeprefix(b"\xef\xbb\xbf").startswith(_TITLE.encode())


def sniff_iobject_npz(head: bytes, path: Path) -> bool:
    """True for a zip archive with the members ``time_s.npy`` and ``counts.npy`` (or ``pressure_kpa.npy``)."""
    if not head.startswith(b"PK\x03\x04"):
        return False
    try:
        with zipfile.ZipFile(path) as archive:
            names = set(archive.namelist())
    except _NPZ_ERRORS:
        return False
    return "time_s.npy" in names and bool({"counts.npy", "pressure_kpa.npy"} & names)


def sniff_iobject_npy(head: bytes, path: Path) -> bool:
    """True for a NumPy ``.npy`` file holding a 3-D numeric array (frames x rows x columns)."""
    if not head.startswith(b"\x93NUMPY"):
        return False
    try:
        with warnings.catch_warnings():  # a damaged header may look like a Python 2 one
            warnings.simplefilter("ignore", UserWarning)
            shape, dtype = _npy_header(io.BytesIO(head))
    except _NPZ_ERRORS:
        return False
    return len(shape) == 3 and dtype.kind in "iuf"


def _npy_header(handle) -> tuple[tuple[int, ...], np.dtype]:
    version = np.lib.format.read_magic(handle)
    read = (
        np.lib.format.read_array_header_1_0
        if version == (1, 0)
        else np.lib.format.read_array_header_2_0
    )
    shape, _, dtype = read(handle)
    return shape, dtype


def _load_npy(handle, size: int, path: Path, member: str, max_bytes: int) -> np.ndarray:
    """Read one ``.npy`` stream of ``size`` bytes; refuse a header that claims more data than there is or than fits.

    The header alone (shape and dtype) decides, before the array is read:
    its values as float64 (what the reader makes of them) may take at most
    ``max_bytes``.
    """
    with warnings.catch_warnings():  # a damaged header may look like a Python 2 one
        warnings.simplefilter("ignore", UserWarning)
        shape, dtype = _npy_header(handle)
        if dtype.hasobject:
            raise IngestError("array holds Python objects", path=path, field=member)
        count = int(np.prod(shape, dtype=object))
        claimed = dtype.itemsize * count
        if claimed > size:
            raise IngestError(
                f"array header claims {claimed} bytes, the file holds {size}",
                path=path,
                field=member,
            )
        if count * _FLOAT_BYTES > max_bytes:
            raise IngestError(
                f"array of shape {tuple(shape)} would take {count * _FLOAT_BYTES:,} bytes as float64, above the "
                f"limit of {max_bytes:,} bytes per recording (raise it with the reader option max_bytes)",
                path=path,
                field=member,
            )
        handle.seek(0)
        return np.lib.format.read_array(handle, allow_pickle=False)


def _load_npz(path: Path, max_bytes: int) -> dict[str, np.ndarray]:
    """The ``.npy`` members of an archive by name (without ``.npy``); other members are ignored.

    Together the members may take at most ``max_bytes`` as float64; each is
    checked from its header before it is decompressed. Members must be stored
    or deflated, as NumPy writes them: :mod:`zipfile` inflates those a little
    at a time, but decompresses a bzip2 or LZMA member whole at the first read.
    """
    members = {}
    left = max_bytes
    with zipfile.ZipFile(path) as archive:
        for info in archive.infolist():
            if info.filename.endswith(".npy"):
                name = info.filename[: -len(".npy")]
                if info.compress_type not in _NPZ_COMPRESSIONS:
                    raise IngestError(
                        f"member is compressed with zip method {info.compress_type}; "
                        "NumPy archives are stored (0) or deflated (8)",
                        path=path,
                        field=name,
                    )
                with archive.open(info) as handle:
                    members[name] = _load_npy(handle, info.file_size, path, name, left)
                left -= members[name].size * _FLOAT_BYTES
    return members


def _byte_count(text: str) -> int:
    """A positive number of bytes from an option's text (``2000000000`` or ``2e9``)."""
    value = float(text)
    if not (np.isfinite(value) and value >= 1):
        raise ValueError(f"must be a positive number of bytes, got {text!r}")
    return int(value)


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
    if header["values"] not in _VALUES:
        raise IngestError(
            f"{header['values']!r} is not one of {', '.join(_VALUES)}",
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
    meta
        The caller's labels (subject, object, grasp_type, trial, task, device).
    layout
        Layout to use instead of the one the header names.
    calibration
        Calibration file or object (default :data:`DEFAULT_CALIBRATION`).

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
    found, layout_info = _layout_for(path, header["layout"], layout, line=2)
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

    data = np.empty(
        (table.num_rows, 1 + found.n_tactels), order="F"
    )  # one contiguous run per column
    for j, name in enumerate(found.tactels, start=1):
        _copy_column(table.column(name), data[:, j])
    frame = table.column("frame").to_numpy()
    if timed:
        _copy_column(table.column("time"), data[:, 0])
        data[:, 0] *= to_si(header["time_unit"])[1]
    del table
    first_data_line = header_line + 1
    return _tactile_recording(
        path,
        data,
        frame,
        timed=timed,
        layout=found,
        layout_info=layout_info,
        values=header["values"],
        calibration=_calibration(calibration),
        sample_rate_hz=header["sample_rate_hz"],
        device=_DEVICE,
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


def _tactile_recording(
    path: Path,
    data: np.ndarray,
    frame: np.ndarray | None,
    *,
    timed: bool,
    layout: TactileLayout,
    layout_info: dict[str, Any],
    values: str,
    calibration: TactileCalibration,
    sample_rate_hz: float,
    device: str | None,
    format: str,
    labels: Mapping[str, Any] | None,
    row_line,
    file_fields: Mapping[str, str] | None = None,
) -> Recording:
    """Check, calibrate and package frames; ``data`` is ``(T, 1 + n_tactels)``: time (if ``timed``), readings.

    ``data`` is column-major (the layout of a DataFrame's block); the readings
    are checked and converted to kPa in place, in blocks of columns that stay
    in the cache and keep every temporary small.
    """

    def where(row: int) -> dict[str, int]:
        return {"line": row_line(row)} if row_line is not None else {"frame": row}

    if len(data) == 0:
        raise IngestError("no frames", path=path)
    readings = data[:, 1:]
    limit = calibration.adc_max_count if values == "counts" else np.inf
    step = max(1, _CHUNK_VALUES // len(data))
    for start in range(0, layout.n_tactels, step):
        block = readings[:, start : start + step]
        bad = ~(block >= 0) | (block > limit)
        if bad.any():
            row, col = np.argwhere(bad)[0]
            value = block[row, col]
            if not np.isfinite(value):
                message = "reading is not finite; the tactile modality allows no gaps"
            elif value < 0:
                message = f"negative {'count' if values == 'counts' else 'pressure'} {value:g}"
            else:
                message = f"count {value:g} is above the ADC maximum {limit:g}"
            raise IngestError(
                message, path=path, field=layout.tactels[start + col], **where(int(row))
            )
        if values == "counts":
            calibration.to_pressure(block, layout.tactels[start : start + step], out=block)
    dropped = 0
    first_frame = None
    if frame is not None:
        bad = ~(np.abs(frame) <= _MAX_EXACT_INTEGER) | (frame != np.round(frame))
        if bad.any():
            raise IngestError(
                "frame number is not an integer (within +-2**53)",
                path=path,
                field="frame",
                **where(int(np.argmax(bad))),
            )
        steps = np.diff(frame)  # exact: the frame numbers are integers within +-2**53
        if (steps <= 0).any():
            raise IngestError(
                "frame number does not increase",
                path=path,
                field="frame",
                **where(int(np.argmax(steps <= 0)) + 1),
            )
        first_frame = int(frame[0])
        dropped = int((steps - 1).sum())
        if not timed:
            data[:, 0] = (frame - frame[0]) / sample_rate_hz
    elif not timed:
        data[:, 0] = np.arange(len(data)) / sample_rate_hz
    origin = shift_to_start(data[:, 0])
    samples = pd.DataFrame(data, columns=["time_s", *layout.tactels], copy=False)
    return build_recording(
        samples,
        modality="tactile",
        units={"time_s": "s", **{t: "kPa" for t in layout.tactels}},
        path=path,
        format=format,
        labels=labels,
        device=device,
        sample_rate_hz=sample_rate_hz,
        extra={
            "layout": layout_info,
            "calibration": calibration.to_dict() if values == "counts" else None,
            "values": values,
            "time_origin_s": origin,
            "first_frame": first_frame,
            "dropped_frames": dropped,
        },
        row_line=row_line,
        file_fields=file_fields,
    )


def _grid_readings(path: Path, grid: np.ndarray, layout: TactileLayout, member: str) -> np.ndarray:
    if grid.ndim != 3 or grid.shape[1:] != layout.grid_shape:
        raise IngestError(
            f"wrong number of tactels for the layout: {member} has shape {grid.shape}, "
            f"layout {layout.name!r} needs (frames, {layout.n_rows}, {layout.n_cols})",
            path=path,
            field=member,
        )
    if grid.dtype.kind not in "iuf":
        raise IngestError(f"{member} is not numeric (dtype {grid.dtype})", path=path, field=member)
    data = np.empty((len(grid), 1 + layout.n_tactels), order="F")
    data[:, 1:] = grid[:, layout.table["row"].to_numpy(), layout.table["col"].to_numpy()]
    return data


def _scalar(value: np.ndarray, kind: str, path: Path, member: str) -> Any:
    if (
        value.shape != ()
        or (kind == "str" and value.dtype.kind != "U")
        or (kind == "float" and value.dtype.kind not in "iuf")
    ):
        raise IngestError(
            f"{member} must be a single {'string' if kind == 'str' else 'number'}",
            path=path,
            field=member,
        )
    return str(value) if kind == "str" else float(value)


def read_iobject_npz(
    path: str | Path,
    *,
    meta: Mapping[str, Any] | None = None,
    layout: str | Path | TactileLayout | None = None,
    calibration: str | Path | TactileCalibration | None = None,
    max_bytes: int = MAX_RECORDING_BYTES,
) -> Recording:
    """Read tactile frames from a NumPy archive (format ``iobject-npz``, see the module docstring).

    Parameters
    ----------
    path
        The ``.npz`` file.
    meta
        The caller's labels.
    layout
        Layout to use instead of the archive's ``layout`` (default ``iobject``).
    calibration
        Calibration file or object (default :data:`DEFAULT_CALIBRATION`).
    max_bytes
        Most bytes the members may take as float64 (:data:`MAX_RECORDING_BYTES`),
        checked from their headers before they are decompressed.

    Returns
    -------
    Recording

    Raises
    ------
    IngestError
        Naming the member (field) and frame: a missing or malformed member,
        a member larger than ``max_bytes``, a grid that does not match the
        layout, a negative or out-of-range reading, times that repeat or go back.
    """
    path = Path(path)
    try:
        members = _load_npz(path, max_bytes)
    except _NPZ_ERRORS as exc:
        raise IngestError(f"cannot read the archive: {exc}", path=path) from None
    values = "counts" if "counts" in members else "kPa"
    grid_name = "counts" if values == "counts" else "pressure_kpa"
    for name in ("time_s", grid_name):
        if name not in members:
            raise IngestError("archive member is missing", path=path, field=name)
    layout_name = (
        _scalar(members["layout"], "str", path, "layout") if "layout" in members else "iobject"
    )
    found, layout_info = _layout_for(path, layout_name, layout)
    rate = (
        _scalar(members["sample_rate_hz"], "float", path, "sample_rate_hz")
        if "sample_rate_hz" in members
        else IOBJECT_SAMPLE_RATE_HZ
    )
    device = _scalar(members["device"], "str", path, "device") if "device" in members else _DEVICE
    if not (np.isfinite(rate) and rate > 0):
        raise IngestError("sample rate must be positive", path=path, field="sample_rate_hz")
    data = _grid_readings(path, members.pop(grid_name), found, grid_name)
    for name in ("time_s", "frame"):
        if name in members and (
            members[name].shape != (len(data),) or members[name].dtype.kind not in "iuf"
        ):
            raise IngestError(
                f"{name} must be a numeric array of {len(data)} entries", path=path, field=name
            )
    data[:, 0] = members["time_s"]
    return _tactile_recording(
        path,
        data,
        members["frame"].astype(float) if "frame" in members else None,
        timed=True,
        layout=found,
        layout_info=layout_info,
        values=values,
        calibration=_calibration(calibration),
        sample_rate_hz=rate,
        device=device,
        format="iobject-npz",
        labels=meta,
        row_line=None,
    )


def read_iobject_npy(
    path: str | Path,
    *,
    meta: Mapping[str, Any] | None = None,
    layout: str | Path | TactileLayout = "iobject",
    calibration: str | Path | TactileCalibration | None = None,
    sample_rate_hz: float = IOBJECT_SAMPLE_RATE_HZ,
    values: str = "counts",
    max_bytes: int = MAX_RECORDING_BYTES,
) -> Recording:
    """Read tactile frames from a ``.npy`` array (format ``iobject-npy``, see the module docstring).

    Parameters
    ----------
    path
        The ``.npy`` file, shape ``(T, n_rows, n_cols)``.
    meta
        The caller's labels.
    layout
        The layout (default ``iobject``).
    calibration
        Calibration file or object (default :data:`DEFAULT_CALIBRATION`).
    sample_rate_hz
        Frame rate; frame ``k`` is at ``k / sample_rate_hz``.
    values
        ``"counts"`` or ``"kPa"``: what the array holds.
    max_bytes
        Most bytes the array may take as float64 (:data:`MAX_RECORDING_BYTES`),
        checked from its header before it is read.

    Returns
    -------
    Recording

    Raises
    ------
    IngestError
        Naming the frame and field: a damaged array, one larger than
        ``max_bytes``, a grid that does not match the layout, a negative or
        out-of-range reading.
    """
    if not (np.isfinite(sample_rate_hz) and sample_rate_hz > 0):
        raise ValueError(f"sample_rate_hz must be positive, got {sample_rate_hz!r}")
    if values not in _VALUES:
        raise ValueError(f"values must be one of {', '.join(_VALUES)}, got {values!r}")
    path = Path(path)
    try:
        with open(path, "rb") as handle:
            grid = _load_npy(handle, path.stat().st_size, path, "array", max_bytes)
    except _NPZ_ERRORS as exc:
        raise IngestError(f"cannot read the array: {exc}", path=path) from None
    found, layout_info = _layout_for(path, "iobject", layout)
    data = _grid_readings(path, grid, found, "array")
    return _tactile_recording(
        path,
        data,
        None,
        timed=False,
        layout=found,
        layout_info=layout_info,
        values=values,
        calibration=_calibration(calibration),
        sample_rate_hz=sample_rate_hz,
        device=_DEVICE,
        format="iobject-npy",
        labels=meta,
        row_line=None,
    )


def _writer_inputs(
    time_s: np.ndarray | None,
    grid: np.ndarray,
    frame: np.ndarray | None,
    layout: str | Path,
    values: str,
    sample_rate_hz: float,
    path: Path,
) -> tuple[np.ndarray | None, np.ndarray, np.ndarray, TactileLayout]:
    if values not in _VALUES:
        raise ValueError(f"values must be one of {', '.join(_VALUES)}, got {values!r}")
    if not (np.isfinite(sample_rate_hz) and sample_rate_hz > 0):
        raise ValueError(f"sample_rate_hz must be positive, got {sample_rate_hz!r}")
    try:
        found, _ = resolve_layout(layout, path.parent)
    except IngestError as exc:
        raise ValueError(str(exc)) from None
    grid = np.asarray(grid)
    if grid.ndim != 3 or grid.shape[1:] != found.grid_shape:
        raise ValueError(
            f"frames must have shape (T, {found.n_rows}, {found.n_cols}), got {grid.shape}"
        )
    if grid.dtype.kind not in "iuf" or not np.isfinite(grid).all() or (grid < 0).any():
        raise ValueError("frames must be finite and non-negative")
    if values == "counts" and (grid != np.round(grid)).any():
        raise ValueError("counts must be integers")
    n = len(grid)
    frame = np.arange(n, dtype=np.int64) if frame is None else np.asarray(frame)
    if frame.shape != (n,) or (frame != np.round(frame)).any():
        raise ValueError(f"frame must hold {n} integers")
    if time_s is not None:
        time_s = np.asarray(time_s, dtype=float)
        if time_s.shape != (n,):
            raise ValueError(f"time_s must have {n} entries, got shape {time_s.shape}")
    return time_s, grid, frame.astype(np.int64), found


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
    path
        Destination; overwritten.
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
    time_s, grid, frame, found = _writer_inputs(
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


def write_iobject_npz(
    time_s: np.ndarray,
    counts: np.ndarray,
    path: str | Path,
    *,
    frame: np.ndarray | None = None,
    layout: str | Path = "iobject",
    sample_rate_hz: float = IOBJECT_SAMPLE_RATE_HZ,
    device: str = _DEVICE,
    values: str = "counts",
) -> Path:
    """Write tactile frames as ``iobject-npz`` (module docstring), deterministically.

    Parameters
    ----------
    time_s
        Frame times in seconds, shape ``(T,)``.
    counts
        Readings, shape ``(T, n_rows, n_cols)``: integer counts (stored as
        uint16 when they fit) or kPa (``values="kPa"``, stored as
        ``pressure_kpa``).
    path
        Destination; overwritten.
    frame, layout, sample_rate_hz, device
        Stored as the archive's optional members.
    values
        ``"counts"`` or ``"kPa"``.

    Returns
    -------
    pathlib.Path
    """
    if time_s is None:
        raise ValueError("time_s is required in an iobject-npz archive")
    path = Path(path)
    time_s, grid, frame, _ = _writer_inputs(
        time_s, counts, frame, layout, values, sample_rate_hz, path
    )
    if values == "counts":
        grid = grid.astype(
            np.uint16 if grid.max(initial=0) <= np.iinfo(np.uint16).max else np.int64
        )
    members = {
        "counts" if values == "counts" else "pressure_kpa": grid,
        "time_s": time_s,
        "frame": frame,
        "layout": np.array(str(layout)),
        "sample_rate_hz": np.array(float(sample_rate_hz)),
        "device": np.array(device),
    }
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as archive:
        for name, array in members.items():
            info = zipfile.ZipInfo(f"{name}.npy", date_time=_ZIP_DATE)
            info.compress_type = zipfile.ZIP_DEFLATED
            with archive.open(info, "w") as handle:
                np.lib.format.write_array(handle, np.asarray(array), allow_pickle=False)
    return path


def write_iobject_npy(
    counts: np.ndarray, path: str | Path, *, layout: str | Path = "iobject"
) -> Path:
    """Write tactile frames as ``iobject-npy``: the ``(T, n_rows, n_cols)`` integer counts (uint16).

    Parameters
    ----------
    counts
        Integer ADC counts, shape ``(T, n_rows, n_cols)`` of the layout's grid.
    path
        Destination; overwritten.
    layout
        The layout the grid must fit.

    Returns
    -------
    pathlib.Path
    """
    path = Path(path)
    _, grid, _, _ = _writer_inputs(
        None, counts, None, layout, "counts", IOBJECT_SAMPLE_RATE_HZ, path
    )
    if grid.max(initial=0) > np.iinfo(np.uint16).max:
        raise ValueError("counts above 65535 do not fit a uint16 .npy array")
    with open(path, "wb") as handle:
        np.lib.format.write_array(handle, grid.astype(np.uint16), allow_pickle=False)
    return path


register_format(
    Format(
        id="iobject-csv",
        modality="tactile",
        read=read_iobject_csv,
        sniff=sniff_iobject_csv,
        description="iObject tactile frames as CSV: five '#' header lines, frame, time and one column per tactel",
        options={"layout": str, "calibration": str},
        extensions=(".csv",),
    )
)

register_format(
    Format(
        id="iobject-npz",
        modality="tactile",
        read=read_iobject_npz,
        sniff=sniff_iobject_npz,
        description="iObject tactile frames as a NumPy archive: time_s and counts (frames x rows x columns)",
        options={"layout": str, "calibration": str, "max_bytes": _byte_count},
        extensions=(".npz",),
    )
)

register_format(
    Format(
        id="iobject-npy",
        modality="tactile",
        read=read_iobject_npy,
        sniff=sniff_iobject_npy,
        description="iObject tactile frames as a .npy array of counts (frames x rows x columns) at a stated rate",
        options={
            "layout": str,
            "calibration": str,
            "sample_rate_hz": float,
            "values": str,
            "max_bytes": _byte_count,
        },
        extensions=(".npy",),
    )
)
