"""Haptic and force/torque logs: the wrench on a hand-held tool over time.

A haptic recording is what Lin & Sun measure to build a task wrench space
(ISRR 2013, Sec. 2.2, Eq. 6): a user manipulates a tool through a PHANTOM Omni
in a CHAI3D scene (100 Hz) and the contact wrench on the tool is logged. The
same columns hold a force/torque sensor mounted on a real tool.

Recording columns (SI): ``time_s``; the tool pose where the log has one,
``tool.x_m``, ``tool.y_m``, ``tool.z_m`` (m) and ``tool.qx``, ``tool.qy``,
``tool.qz``, ``tool.qw`` (scalar-last unit quaternion, tool to world);
the wrench ``fx_n``, ``fy_n``, ``fz_n`` (N), ``tx_nm``, ``ty_nm``, ``tz_nm``
(N·m); and ``contact`` (0 or 1, unit ``"1"``) where the log has a contact flag.
No gaps are allowed. ``extra`` holds:

- ``wrench_frame``: ``"world"`` or ``"tool"``, the axes the wrench is expressed in;
- ``wrench_point_m``: the point of the tool the torques are taken about, in tool
  coordinates (m): the tool origin ``0 0 0``, its centre of mass, a sensor's
  origin, whichever the log used;
- ``tool``: ``{"name", "mass_kg", "com_m"}``, the tool's geometry name, mass and
  centre of mass in tool coordinates (``None`` where unknown), needed for the
  gravity compensation of Lin & Sun (Sec. 2.2).

Formats
-------
``haptic-csv``
    The workbench's PHANTOM / CHAI3D-style log (written by :func:`write_haptic_csv`)::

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

``ft-csv``
    An ATI-style force/torque sensor log: title and ``Key:,Value`` lines
    (``Serial Number``, ``Calibration``, ``Force Units``, ``Torque Units``,
    ``Sample Rate (Hz)``, others kept in ``extra["sensor_header"]``), then a
    header row with ``Fx, Fy, Fz, Tx, Ty, Tz`` (a unit may follow each in
    parentheses or brackets, ``Fx (lbf)``) and optionally a ``Time`` column
    (``Time (s)``, ``Time (ms)``); other columns must be numeric and are
    dropped (listed in ``extra["ignored_columns"]``). Forces in N or lbf and
    torques in N·m, N·mm or lbf-in are converted to SI. Without a time
    column, times are ``sample / rate`` from ``Sample Rate`` (or the
    ``rate_hz`` option). The wrench is in the sensor frame, taken as the tool
    frame (``wrench_frame`` ``"tool"``, about ``wrench_point_m`` 0 0 0 unless
    the options say otherwise); tool metadata comes from the options
    ``tool_name``, ``tool_mass_kg``, ``tool_com_m``.

``haptic-columns`` (not detectable: name it with ``--format``)
    Any delimited log with a header row, described by options: ``columns``
    (recording column = source header name, e.g.
    ``time_s=t,fx_n=Force X,...``), ``units`` (recording column = source unit,
    e.g. ``time_s=ms,fx_n=lbf``; default SI), ``skip_lines`` (lines before the
    header row), ``delimiter``, and the wrench-frame and tool options above.

Checks beyond the data model: every tool quaternion of unit norm (within
1e-3), ``contact`` only 0 or 1, a tool mass that is not negative.

References
----------
Lin, Y. and Sun, Y. (2013). Task-oriented grasp planning based on disturbance
distribution. ISRR 2013, Sec. 2.2.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any, Final

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.csv as pacsv
from numpy.typing import ArrayLike

from workbench.data import Recording
from workbench.data.units import to_si
from workbench.errors import FormatError, IngestError, UsageError
from workbench.io.pose_columns import first_bad_quaternion
from workbench.io.registry import Format, register_format
from workbench.io.text import (
    build_recording,
    data_row_line,
    key_value,
    read_header_lines,
    read_numeric_table,
    split_fields,
)

MAGIC: Final = "# grasp-workbench haptic log v1"
POSE: Final[tuple[str, ...]] = (
    "tool.x_m",
    "tool.y_m",
    "tool.z_m",
    "tool.qx",
    "tool.qy",
    "tool.qz",
    "tool.qw",
)
FORCE: Final[tuple[str, ...]] = ("fx_n", "fy_n", "fz_n")
TORQUE: Final[tuple[str, ...]] = ("tx_nm", "ty_nm", "tz_nm")
WRENCH: Final[tuple[str, ...]] = FORCE + TORQUE
#: Every recording column in the order readers return them.
COLUMNS: Final[tuple[str, ...]] = ("time_s", *POSE, *WRENCH, "contact")
#: SI unit of every column.
UNITS: Final[dict[str, str]] = {
    "time_s": "s",
    **{c: "m" for c in POSE[:3]},
    **{c: "1" for c in POSE[3:]},
    **{c: "N" for c in FORCE},
    **{c: "N*m" for c in TORQUE},
    "contact": "1",
}
WRENCH_FRAMES: Final[tuple[str, ...]] = ("world", "tool")
_REQUIRED_KEYS: Final = frozenset(
    {"wrench_frame", "wrench_point_m", "tool_name", "tool_mass_kg", "tool_com_m"}
)
#: How many lines the readers search for the end of a header.
MAX_HEADER_LINES: Final = 64
_ATI_AXES: Final = ("Fx", "Fy", "Fz", "Tx", "Ty", "Tz")
_CELL_UNIT = re.compile(r"^(?P<name>[^()\[\]]*?)\s*(?:[(\[](?P<unit>[^()\[\]]*)[)\]])?$")


# --- shared parsing and checks -------------------------------------------------------------------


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


def _tool(name: str | None, mass_kg: float | None, com_m: ArrayLike | None) -> dict[str, Any]:
    """The ``extra["tool"]`` entry, checked; raises ValueError for a bad mass or COM."""
    if mass_kg is not None and not (np.isfinite(mass_kg) and mass_kg >= 0):
        raise ValueError(f"tool mass must be a non-negative number of kg, got {mass_kg!r}")
    com = None
    if com_m is not None:
        com = np.asarray(com_m, dtype=float)
        if com.shape != (3,) or not np.all(np.isfinite(com)):
            raise ValueError(f"tool centre of mass must be three finite numbers, got {com_m!r}")
    return {
        "name": name,
        "mass_kg": None if mass_kg is None else float(mass_kg),
        "com_m": None if com is None else com.tolist(),
    }


def _wrench_frame(text: str) -> str:
    if text not in WRENCH_FRAMES:
        raise ValueError(f"wrench frame must be one of {', '.join(WRENCH_FRAMES)}, got {text!r}")
    return text


def _frame_and_point(wrench_frame: str, wrench_point_m: ArrayLike) -> tuple[str, list[float]]:
    """The checked wrench frame and torque reference point; raises ValueError."""
    _wrench_frame(wrench_frame)
    point = np.asarray(wrench_point_m, dtype=float)
    if point.shape != (3,) or not np.all(np.isfinite(point)):
        raise ValueError(f"wrench point must be three finite numbers, got {wrench_point_m!r}")
    return wrench_frame, point.tolist()


def _column_problem(present: Sequence[str]) -> tuple[str, str] | None:
    """``(message, column)`` unless the names are known, each once, time and wrench complete, pose all or none."""
    seen = set()
    for name in present:
        if name not in UNITS:
            return f"unknown column; expected some of {', '.join(COLUMNS)}", name
        if name in seen:
            return "column appears twice", name
        seen.add(name)
    missing = [c for c in ("time_s", *WRENCH) if c not in seen]
    if any(c in seen for c in POSE):
        missing += [c for c in POSE if c not in seen]
    return ("required column missing", missing[0]) if missing else None


def _finish(
    samples: pd.DataFrame,
    path: Path,
    *,
    format_id: str,
    meta: Mapping[str, Any] | None,
    device: str | None,
    rate_hz: float | None,
    extra: Mapping[str, Any],
    row_line: Callable[[int], int],
    file_fields: Mapping[str, str] | None = None,
) -> Recording:
    """Order the columns, check the tool pose and contact flag, and build the Recording.

    ``file_fields`` maps recording columns to the file's names for them, for
    the errors of Recording validation.
    """
    samples = samples[[c for c in COLUMNS if c in samples.columns]]
    if "tool.qw" in samples:
        bad = first_bad_quaternion(samples[list(POSE[3:])].to_numpy())
        if bad is not None:
            row, reason = bad
            raise IngestError(reason, path=path, line=row_line(row), field="tool.qw")
    if "contact" in samples:
        flag = samples["contact"].to_numpy()
        wrong = ~np.isin(flag, (0.0, 1.0))
        if wrong.any():
            row = int(np.argmax(wrong))
            raise IngestError(
                f"contact flag must be 0 or 1, got {flag[row]!r}",
                path=path,
                line=row_line(row),
                field="contact",
            )
    return build_recording(
        samples.reset_index(drop=True),
        modality="haptic",
        units={c: UNITS[c] for c in samples.columns},
        path=path,
        format=format_id,
        labels=meta,
        device=device,
        sample_rate_hz=rate_hz,
        extra=dict(extra),
        row_line=row_line,
        file_fields=file_fields,
    )


def _positive_float(value: Any) -> float:
    """A finite positive number (a rate); raises ValueError otherwise."""
    number = float(value)
    if not (np.isfinite(number) and number > 0):
        raise ValueError(f"must be a positive number, got {value!r}")
    return number


def _mass(text: str) -> float:
    return _tool(None, float(text), None)["mass_kg"]


#: How each ``haptic-csv`` header value is parsed (each raises ValueError on bad text).
_HEADER_PARSERS: Final = {
    "device": str,
    "rate_hz": _positive_float,
    "wrench_frame": _wrench_frame,
    "wrench_point_m": parse_vector,
    "tool_name": str,
    "tool_mass_kg": _mass,
    "tool_com_m": parse_vector,
}


def _header_lines(path: Path, n: int) -> list[str]:
    """Up to ``n`` header lines; a carriage return inside a line is refused (the csv module cannot split it)."""
    lines = read_header_lines(path, n)
    for number, line in enumerate(lines, start=1):
        if "\r" in line:
            raise IngestError("carriage return inside a line", path=path, line=number)
    return lines


def _distinct(names: list[str], path: Path, line: int) -> list[str]:
    """The header row's names, refused when one appears twice."""
    seen: set[str] = set()
    for name in names:
        if name in seen:
            raise IngestError("column name appears twice", path=path, line=line, field=name)
        seen.add(name)
    return names


# --- haptic-csv ----------------------------------------------------------------------------------


def sniff_haptic_csv(head: bytes, path: Path) -> bool:
    """True when line 1 is the workbench's haptic-log signature (any version)."""
    return head.removeprefix(b"\xef\xbb\xbf").startswith(MAGIC[:-1].encode())


def _haptic_header(path: Path) -> tuple[dict[str, str], list[str], int]:
    """The ``key: value`` pairs, the column names and the number of header lines."""
    lines = _header_lines(path, MAX_HEADER_LINES)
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
            problem = _column_problem(names)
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


def read_haptic_csv(path: str | Path, *, meta: Mapping[str, Any] | None = None) -> Recording:
    """Read a ``haptic-csv`` log (the workbench's PHANTOM / CHAI3D-style format).

    Parameters
    ----------
    path
        The log.
    meta
        Labels to attach (subject, object, grasp_type, trial, task, device).

    Returns
    -------
    Recording
        Modality ``haptic``; see the module docstring for columns and ``extra``.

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
    return _finish(
        samples,
        path,
        format_id="haptic-csv",
        meta=meta,
        device=values.get("device") or None,
        rate_hz=values.get("rate_hz"),
        extra={
            "wrench_frame": values["wrench_frame"],
            "wrench_point_m": list(values["wrench_point_m"]),
            "tool": _tool(
                values["tool_name"] or None, values["tool_mass_kg"], values["tool_com_m"]
            ),
        },
        row_line=lambda row: data_row_line(path, header_line + 1, row),
    )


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
    path
        Where to write.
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
    frame, point = _frame_and_point(wrench_frame, wrench_point_m)
    checked = _tool(tool.get("name"), tool.get("mass_kg"), tool.get("com_m"))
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


# --- ft-csv --------------------------------------------------------------------------------------


def _split_unit(cell: str) -> tuple[str, str | None]:
    match = _CELL_UNIT.match(cell.strip())
    if match is None:
        return cell.strip(), None
    unit = match.group("unit")
    return match.group("name").strip(), None if unit is None else unit.strip()


def _ati_header_row(lines: list[str]) -> int | None:
    """Index of the first line whose cells name Fx .. Tz, or None."""
    for k, line in enumerate(lines):
        names = {_split_unit(cell)[0] for cell in split_fields(line)}
        if set(_ATI_AXES) <= names:
            return k
    return None


def sniff_ft_csv(head: bytes, path: Path) -> bool:
    """True when a header row names Fx .. Tz and the units are stated (header lines or column units)."""
    text = head.decode("utf-8", errors="replace")
    lines = text.splitlines()[:MAX_HEADER_LINES]
    row = _ati_header_row(lines)
    if row is None:
        return False
    stated = any(_split_unit(cell)[1] for cell in split_fields(lines[row]))
    return stated or "force units" in text.lower()


def _si_factor(unit: str, quantity: str, **where: Any) -> float:
    try:
        si, factor = to_si(unit)
    except KeyError:
        si, factor = "", 0.0
    if si != quantity:
        raise IngestError(f"unit {unit!r} is not a unit of {quantity}", **where)
    return factor


def _ati_key_values(lines: list[str]) -> tuple[dict[str, str], dict[str, tuple[str, str, int]]]:
    """The ``Key:,Value`` lines: as written, and by lower-case key -> (key, value, line)."""
    sensor: dict[str, str] = {}
    keys: dict[str, tuple[str, str, int]] = {}
    for number, line in enumerate(lines, start=1):
        cells = split_fields(line)
        if not any(cells):
            continue
        key = cells[0].rstrip(":").strip()
        sensor[key] = ",".join(cells[1:]).strip()
        keys[key.lower()] = (key, sensor[key], number)
    return sensor, keys


def _ati_columns(
    raw: list[str], path: Path, line: int
) -> tuple[dict[str, str], dict[str, str | None]]:
    """Header cell -> Recording column for Fx .. Tz and Time, and each column's stated unit."""
    targets: dict[str, str] = {}
    units: dict[str, str | None] = {}
    for cell in raw:
        name, unit = _split_unit(cell)
        if name in _ATI_AXES:
            target = WRENCH[_ATI_AXES.index(name)]
        elif name.lower() == "time" and "time_s" not in units:
            target = "time_s"
        else:
            continue
        if target in units:
            raise IngestError("column appears twice", path=path, line=line, field=cell)
        targets[cell], units[target] = target, unit
    return targets, units


def _ati_rate(
    rate_hz: float | None, keys: Mapping[str, tuple[str, str, int]], path: Path
) -> float | None:
    """The sample rate: the option, else the ``Sample Rate`` header line, else None."""
    if rate_hz is not None:
        try:
            return _positive_float(rate_hz)
        except ValueError as exc:
            raise UsageError(f"rate_hz {exc}") from None
    key, text, line = keys.get("sample rate (hz)", keys.get("sample rate", ("", "", 0)))
    if not text:
        return None
    try:
        return _positive_float(text)
    except ValueError as exc:
        raise IngestError(f"sample rate {exc}", path=path, line=line, field=key) from None


def read_ft_csv(
    path: str | Path,
    *,
    meta: Mapping[str, Any] | None = None,
    rate_hz: float | None = None,
    wrench_frame: str = "tool",
    wrench_point_m: ArrayLike = (0.0, 0.0, 0.0),
    tool_name: str | None = None,
    tool_mass_kg: float | None = None,
    tool_com_m: ArrayLike | None = None,
) -> Recording:
    """Read an ATI-style force/torque sensor CSV (``ft-csv``), converting to N and N·m.

    Parameters
    ----------
    path
        The log.
    meta
        Labels to attach (subject, object, grasp_type, trial, task, device).
    rate_hz
        Sample rate, used for the times when the log has no time column;
        overrides the header's ``Sample Rate``.
    wrench_frame, wrench_point_m
        Where the sensor's wrench is expressed (default: the tool frame, about its origin).
    tool_name, tool_mass_kg, tool_com_m
        The tool the sensor is mounted on.

    Returns
    -------
    Recording
        Modality ``haptic``, format ``ft-csv``; see the module docstring.

    Raises
    ------
    IngestError
        Naming the line and field of the first problem (no Fx .. Tz row,
        unknown or contradictory units, no time column and no rate, ...).
    UsageError
        For malformed options.
    """
    path = Path(path)
    try:
        frame, point = _frame_and_point(wrench_frame, wrench_point_m)
        tool = _tool(tool_name, tool_mass_kg, tool_com_m)
    except ValueError as exc:
        raise UsageError(f"ft-csv option: {exc}") from None
    lines = _header_lines(path, MAX_HEADER_LINES)
    if not lines:
        raise FormatError("file is empty", path=path)
    row = _ati_header_row(lines)
    if row is None:
        raise FormatError(
            f"no header row with Fx, Fy, Fz, Tx, Ty, Tz in the first {MAX_HEADER_LINES} lines",
            path=path,
        )
    header_line = row + 1
    sensor, keys = _ati_key_values(lines[:row])
    raw = _distinct(split_fields(lines[row]), path, header_line)
    targets, units = _ati_columns(raw, path, header_line)
    source_of = {target: cell for cell, target in targets.items()}
    factors = {}
    for quantity, columns, key in (("N", FORCE, "force units"), ("N*m", TORQUE, "torque units")):
        name, header_unit, line = keys.get(key, (key.title(), None, header_line))
        stated = {units[c] for c in columns if units[c]} | ({header_unit} if header_unit else set())
        if len(stated) != 1:
            problem = "not stated" if not stated else f"contradictory ({', '.join(sorted(stated))})"
            raise IngestError(f"{quantity} unit {problem}", path=path, line=line, field=name)
        field = name if header_unit else source_of[columns[0]]
        factors[quantity] = _si_factor(stated.pop(), quantity, path=path, line=line, field=field)
    rate = _ati_rate(rate_hz, keys, path)
    if "time_s" not in units and rate is None:
        raise IngestError(
            "no Time column and no sample rate", path=path, line=header_line, field="Time"
        )
    ignored = [cell for cell in raw if cell not in targets]
    samples = (
        read_numeric_table(path, skip_lines=header_line, names=raw)
        .drop(columns=ignored)
        .rename(columns=targets)
    )
    for quantity, columns in (("N", FORCE), ("N*m", TORQUE)):
        samples[list(columns)] *= factors[quantity]
    if "time_s" in units:
        unit = units["time_s"] or "s"
        samples["time_s"] *= _si_factor(
            unit, "s", path=path, line=header_line, field=source_of["time_s"]
        )
    else:
        samples["time_s"] = np.arange(len(samples)) / rate
    serial = keys.get("serial number", keys.get("serial", (None, None, None)))[1]
    return _finish(
        samples,
        path,
        format_id="ft-csv",
        meta=meta,
        device=f"ATI F/T {serial}" if serial else "ATI F/T",
        rate_hz=rate,
        extra={
            "wrench_frame": frame,
            "wrench_point_m": point,
            "tool": tool,
            "sensor_header": sensor,
            "ignored_columns": ignored,
        },
        row_line=lambda r: data_row_line(path, header_line + 1, r),
        file_fields=source_of,
    )


# --- haptic-columns ------------------------------------------------------------------------------


def sniff_text(head: bytes, path: Path) -> bool:
    """True for text (no NUL bytes): a column map can describe any delimited log."""
    return b"\x00" not in head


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
    meta
        Labels to attach.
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
    wrench_frame, wrench_point_m, tool_name, tool_mass_kg, tool_com_m
        As for ``ft-csv``; the wrench frame defaults to ``"world"``.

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
        frame, point = _frame_and_point(wrench_frame, wrench_point_m)
        tool = _tool(tool_name, tool_mass_kg, tool_com_m)
    except ValueError as exc:
        raise UsageError(f"haptic-columns option: {exc}") from None
    if skip_lines < 0:
        raise UsageError(f"skip_lines must not be negative, got {skip_lines}")
    if len(delimiter) != 1 or delimiter in '"\r\n':
        raise UsageError(
            f"delimiter must be one character other than a quote or line end, got {delimiter!r}"
        )
    targets = list(columns)
    problem = _column_problem(targets)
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
    header_line = skip_lines + 1
    lines = _header_lines(path, header_line)
    if len(lines) < header_line or not lines[-1].strip():
        raise IngestError("missing column header row", path=path, line=header_line)
    source_names = _distinct(split_fields(lines[-1], delimiter), path, header_line)
    for target, source in columns.items():
        if source not in source_names:
            raise IngestError(
                f"no column {source!r} (for {target}) in the header row",
                path=path,
                line=header_line,
                field=source,
            )
    by_source = {source: target for target, source in columns.items()}
    samples = read_numeric_table(
        path, skip_lines=header_line, names=source_names, delimiter=delimiter
    )
    samples = samples.drop(columns=[s for s in source_names if s not in by_source]).rename(
        columns=by_source
    )
    for target, factor in factors.items():
        samples[target] *= factor
    try:
        rate = None if rate_hz is None else _positive_float(rate_hz)
    except ValueError as exc:
        raise UsageError(f"rate_hz {exc}") from None
    return _finish(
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
        row_line=lambda r: data_row_line(path, header_line + 1, r),
        file_fields=columns,
    )


# --- registration --------------------------------------------------------------------------------

_TOOL_OPTIONS: Final = {
    "wrench_frame": str,
    "wrench_point_m": parse_vector,
    "tool_name": str,
    "tool_mass_kg": float,
    "tool_com_m": parse_vector,
    "rate_hz": _positive_float,
}

HAPTIC_CSV = register_format(
    Format(
        id="haptic-csv",
        modality="haptic",
        read=read_haptic_csv,
        sniff=sniff_haptic_csv,
        description="grasp-workbench haptic log v1 (PHANTOM Omni / CHAI3D style): tool pose, wrench, contact",
        extensions=(".csv",),
    )
)
FT_CSV = register_format(
    Format(
        id="ft-csv",
        modality="haptic",
        read=read_ft_csv,
        sniff=sniff_ft_csv,
        description="ATI-style force/torque sensor CSV (Fx..Tz in N/N*m or lbf/lbf-in)",
        options=_TOOL_OPTIONS,
        extensions=(".csv",),
    )
)
HAPTIC_COLUMNS = register_format(
    Format(
        id="haptic-columns",
        modality="haptic",
        read=read_haptic_columns,
        sniff=sniff_text,
        description="any delimited haptic log, described by a column map (-o columns=time_s=t,fx_n=Fx,...)",
        options={
            **_TOOL_OPTIONS,
            "columns": parse_mapping,
            "units": parse_mapping,
            "skip_lines": int,
            "delimiter": parse_delimiter,
            "device": str,
        },
        extensions=(".csv", ".txt", ".tsv"),
        detectable=False,
    )
)
