"""Tactile array layouts as data: one row per tactel, plus the grid it lives on.

A :class:`TactileLayout` says where every tactel of a tactile array is: its grid
cell (``row``, ``col``), its position on the rolled-out sensor sheet (``u_m``,
``v_m``), its 3-D position and inward unit normal in the object frame, its area
and the flat face of the object it lies on. Readers turn tactile recordings into
``t_<row>_<col>`` columns; the layout maps those columns to grids, positions and
normals for contact extraction and grasp analysis.

File format
-----------
A layout is stored as a UTF-8 CSV file preceded by ``#`` comment lines that hold
the metadata, one ``# key: value`` pair per line::

    # tactile layout
    # name: iobject
    # n_rows: 11
    # n_cols: 20
    # wrap_u_m: 0.2
    tactel,row,col,u_m,v_m,x_m,y_m,z_m,nx,ny,nz,area_m2,face
    t_0_0,0,0,0.005,0.0075,...

``name`` is free text on one line (no surrounding spaces), ``n_rows`` and ``n_cols`` are
integers and ``wrap_u_m`` is a float or ``none`` (a sheet that does not wrap
around). Comment lines without a colon are ignored. The columns are those of
:data:`LAYOUT_COLUMNS`, in any order; floats are written with the shortest
representation that reads back to the same double, so
``read_layout(write_layout(layout, path))`` equals ``layout`` exactly.

The built-in layouts (:func:`load_builtin_layout`) are shipped in
``workbench/data/layouts/``; ``iobject.csv`` is generated from
:func:`workbench.geometry.iobject.iobject_layout` (see the README there).
"""

from __future__ import annotations

import io
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from workbench.errors import IngestError

__all__ = [
    "LAYOUT_COLUMNS",
    "TactileLayout",
    "builtin_layout_names",
    "load_builtin_layout",
    "read_layout",
    "tactel_name",
    "write_layout",
]

#: Columns of :attr:`TactileLayout.table`, in this order.
LAYOUT_COLUMNS: tuple[str, ...] = (
    "tactel",
    "row",
    "col",
    "u_m",
    "v_m",
    "x_m",
    "y_m",
    "z_m",
    "nx",
    "ny",
    "nz",
    "area_m2",
    "face",
)
_INT_COLUMNS = ("row", "col", "face")
_FLOAT_COLUMNS = tuple(c for c in LAYOUT_COLUMNS if c not in _INT_COLUMNS + ("tactel",))
_NORMAL_TOLERANCE = 1e-6
_BUILTIN_DIR = Path(__file__).parent / "layouts"
_HEADER_TITLE = "tactile layout"
_HEADER_LINE = re.compile(r"^#\s*([A-Za-z_][A-Za-z0-9_]*)\s*:\s*(.*?)\s*$")


def tactel_name(row: int, col: int) -> str:
    """Return the canonical tactel name ``t_<row>_<col>``.

    Parameters
    ----------
    row, col
        Grid cell of the tactel (0-based).

    Returns
    -------
    str
        The name used for the tactel's column in tactile recordings.
    """
    return f"t_{int(row)}_{int(col)}"


@dataclass(frozen=True, eq=False)
class TactileLayout:
    """Layout of a tactile array: one table row per tactel and the grid shape.

    Parameters
    ----------
    table
        One row per tactel with the columns of :data:`LAYOUT_COLUMNS`:
        ``tactel`` (name ``t_<row>_<col>``), ``row``, ``col`` (grid cell),
        ``u_m``, ``v_m`` (position on the rolled-out sensor sheet, m),
        ``x_m``, ``y_m``, ``z_m`` (position in the object frame, m),
        ``nx``, ``ny``, ``nz`` (unit normal pointing into the object),
        ``area_m2`` (sensing area, m^2) and ``face`` (id of the flat face the
        tactel lies on, or -1 on a curved surface). The table is copied,
        given the column order of :data:`LAYOUT_COLUMNS` and a fresh
        ``RangeIndex``; the row order is kept and defines the tactel order
        of :meth:`positions`, :meth:`normals` and :meth:`from_grid`.
    name
        Name of the layout (e.g. ``"iobject"``).
    n_rows, n_cols
        Grid shape; every tactel's ``row`` is in ``[0, n_rows)`` and ``col`` in
        ``[0, n_cols)``. Grid cells without a tactel are allowed.
    wrap_u_m
        Length after which the sheet coordinate ``u`` wraps around (the
        circumference of a closed shell), or ``None`` for an open sheet. When
        given, every ``u_m`` lies in ``[0, wrap_u_m)``.

    Raises
    ------
    ValueError
        If a column is missing, a value is not finite, a name is duplicated or
        does not match its cell, a normal is not of unit length, an area is
        not positive, or a cell is outside the grid. The message names the
        column and the tactel.
    """

    table: pd.DataFrame
    name: str
    n_rows: int
    n_cols: int
    wrap_u_m: float | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.table, pd.DataFrame):
            raise ValueError("table must be a pandas DataFrame")
        if not isinstance(self.name, str) or self.name.splitlines() != [self.name.strip()]:
            raise ValueError(
                f"name must be one non-empty line without surrounding spaces, got {self.name!r}"
            )
        for field in ("n_rows", "n_cols"):
            value = getattr(self, field)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
                raise ValueError(f"{field} must be a positive integer, got {value!r}")
            object.__setattr__(self, field, int(value))
        if self.wrap_u_m is not None:
            wrap = float(self.wrap_u_m)
            if not np.isfinite(wrap) or wrap <= 0:
                raise ValueError(
                    f"wrap_u_m must be a positive length or None, got {self.wrap_u_m!r}"
                )
            object.__setattr__(self, "wrap_u_m", wrap)
        object.__setattr__(self, "table", self._validated(self.table))

    def _validated(self, table: pd.DataFrame) -> pd.DataFrame:
        missing = [c for c in LAYOUT_COLUMNS if c not in table.columns]
        if missing:
            raise ValueError(f"layout table lacks column(s) {missing}")
        out = pd.DataFrame(index=pd.RangeIndex(len(table)))
        names = table["tactel"].to_numpy()
        out["tactel"] = pd.Series([str(n) for n in names], dtype=object)

        def fail(column: str, mask: np.ndarray, problem: str) -> None:
            bad = np.flatnonzero(mask)
            if bad.size:
                raise ValueError(f"column '{column}': tactel '{out['tactel'][bad[0]]}' {problem}")

        for column in _INT_COLUMNS:
            values = pd.to_numeric(table[column], errors="coerce").to_numpy(dtype=float)
            fail(column, ~np.isfinite(values) | (values != np.round(values)), "is not an integer")
            out[column] = values.astype(np.int64)
        for column in _FLOAT_COLUMNS:
            values = pd.to_numeric(table[column], errors="coerce").to_numpy(dtype=float)
            fail(column, ~np.isfinite(values), "is not a finite number")
            out[column] = values

        rows, cols = out["row"].to_numpy(), out["col"].to_numpy()
        fail("row", (rows < 0) | (rows >= self.n_rows), f"has a row outside [0, {self.n_rows})")
        fail("col", (cols < 0) | (cols >= self.n_cols), f"has a col outside [0, {self.n_cols})")
        expected = np.array([tactel_name(r, c) for r, c in zip(rows, cols)], dtype=object)
        fail(
            "tactel",
            out["tactel"].to_numpy() != expected,
            "is not named t_<row>_<col> after its cell",
        )
        fail("tactel", out["tactel"].duplicated().to_numpy(), "appears more than once")
        length = np.linalg.norm(out[["nx", "ny", "nz"]].to_numpy(), axis=1)
        fail(
            "nx",
            np.abs(length - 1.0) > _NORMAL_TOLERANCE,
            "has a normal (nx, ny, nz) that is not of unit length",
        )
        fail("area_m2", out["area_m2"].to_numpy() <= 0, "has a non-positive area")
        fail("face", out["face"].to_numpy() < -1, "has a face id below -1")
        if self.wrap_u_m is not None:
            u = out["u_m"].to_numpy()
            fail(
                "u_m",
                (u < 0) | (u >= self.wrap_u_m),
                f"has u outside [0, wrap_u_m = {self.wrap_u_m})",
            )
        return out[list(LAYOUT_COLUMNS)]

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, TactileLayout):
            return NotImplemented
        return (
            self.name == other.name
            and self.grid_shape == other.grid_shape
            and self.wrap_u_m == other.wrap_u_m
            and self.table.equals(other.table)
        )

    __hash__ = None  # type: ignore[assignment]

    @property
    def n_tactels(self) -> int:
        """Number of tactels (table rows)."""
        return len(self.table)

    @property
    def grid_shape(self) -> tuple[int, int]:
        """Grid shape ``(n_rows, n_cols)``."""
        return (self.n_rows, self.n_cols)

    @property
    def tactels(self) -> list[str]:
        """Tactel names in table order."""
        return self.table["tactel"].tolist()

    def positions(self) -> np.ndarray:
        """Tactel positions in the object frame, shape ``(n_tactels, 3)``, m."""
        return self.table[["x_m", "y_m", "z_m"]].to_numpy(dtype=float)

    def normals(self) -> np.ndarray:
        """Inward unit normals in the object frame, shape ``(n_tactels, 3)``."""
        return self.table[["nx", "ny", "nz"]].to_numpy(dtype=float)

    def sheet_positions(self) -> np.ndarray:
        """Positions ``(u, v)`` on the rolled-out sheet, shape ``(n_tactels, 2)``, m."""
        return self.table[["u_m", "v_m"]].to_numpy(dtype=float)

    def _values(self, values: np.ndarray | pd.DataFrame | pd.Series) -> np.ndarray:
        """Per-tactel values as an array ``(..., n_tactels)`` in table order."""
        if isinstance(values, (pd.DataFrame, pd.Series)):
            labels = values.columns if isinstance(values, pd.DataFrame) else values.index
            missing = [t for t in self.tactels if t not in labels]
            if missing:
                raise ValueError(
                    f"values lack tactel(s) {missing[:5]}{' ...' if len(missing) > 5 else ''}"
                )
            return values[self.tactels].to_numpy(dtype=float)
        array = np.asarray(values, dtype=float)
        if array.ndim == 0 or array.shape[-1] != self.n_tactels:
            raise ValueError(
                f"values must have {self.n_tactels} entries along the last axis, got shape {array.shape}"
            )
        return array

    def to_grid(
        self, values: np.ndarray | pd.DataFrame | pd.Series, fill: float = np.nan
    ) -> np.ndarray:
        """Arrange per-tactel values on the grid.

        Parameters
        ----------
        values
            Array ``(..., n_tactels)`` in table order, or a DataFrame whose
            columns (a Series whose index) include the tactel names, e.g. a
            tactile recording with one ``t_<row>_<col>`` column per tactel.
        fill
            Value of grid cells that hold no tactel.

        Returns
        -------
        numpy.ndarray
            Shape ``(..., n_rows, n_cols)``; cell ``[..., row, col]`` holds
            the value of tactel ``t_<row>_<col>``.
        """
        array = self._values(values)
        grid = np.full(array.shape[:-1] + self.grid_shape, fill, dtype=float)
        grid[..., self.table["row"].to_numpy(), self.table["col"].to_numpy()] = array
        return grid

    def from_grid(self, grid: np.ndarray) -> np.ndarray:
        """Read per-tactel values off a grid (the inverse of :meth:`to_grid`).

        Parameters
        ----------
        grid
            Array ``(..., n_rows, n_cols)``.

        Returns
        -------
        numpy.ndarray
            Shape ``(..., n_tactels)`` in table order.
        """
        array = np.asarray(grid, dtype=float)
        if array.ndim < 2 or array.shape[-2:] != self.grid_shape:
            raise ValueError(f"grid must end in shape {self.grid_shape}, got {array.shape}")
        return array[..., self.table["row"].to_numpy(), self.table["col"].to_numpy()]


def _header_value(key: str, text: str, path: Path, line: int) -> object:
    try:
        if key in ("n_rows", "n_cols"):
            return int(text)
        if key == "wrap_u_m":
            return None if text.lower() == "none" else float(text)
    except ValueError:
        raise IngestError(
            f"cannot read {key} from {text!r}", path=path, line=line, field=key
        ) from None
    return text


def read_layout(path: str | Path) -> TactileLayout:
    """Read a layout from the CSV format described in the module docstring.

    Parameters
    ----------
    path
        The ``.csv`` file.

    Returns
    -------
    TactileLayout

    Raises
    ------
    IngestError
        If the file cannot be parsed or its content is not a valid layout;
        the message names the file and, where known, the line and field.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise IngestError(f"cannot read layout file: {error.strerror}", path=path) from None
    except UnicodeDecodeError as error:
        raise IngestError(
            f"layout file is not UTF-8 text (byte {error.start})", path=path
        ) from None
    lines = text.splitlines(keepends=True)
    meta: dict[str, object] = {}
    n_header = 0
    for number, line in enumerate(lines, start=1):
        if not line.startswith("#"):
            break
        n_header = number
        match = _HEADER_LINE.match(line.rstrip("\r\n"))
        if match:
            meta[match.group(1)] = _header_value(match.group(1), match.group(2), path, number)
    for key in ("name", "n_rows", "n_cols"):
        if key not in meta:
            raise IngestError(f"header lacks '# {key}: ...'", path=path, field=key)
    try:
        table = pd.read_csv(
            io.StringIO("".join(lines[n_header:])),
            dtype={"tactel": str},
        )
    except (pd.errors.ParserError, pd.errors.EmptyDataError) as error:
        raise IngestError(
            f"cannot parse the tactel table: {error}", path=path, line=n_header + 1
        ) from None
    try:
        return TactileLayout(
            table=table,
            name=str(meta["name"]),
            n_rows=meta["n_rows"],  # type: ignore[arg-type]
            n_cols=meta["n_cols"],  # type: ignore[arg-type]
            wrap_u_m=meta.get("wrap_u_m"),  # type: ignore[arg-type]
        )
    except ValueError as error:
        column = re.match(r"column '(\w+)'", str(error))
        raise IngestError(
            str(error), path=path, field=column.group(1) if column else None
        ) from None


def write_layout(layout: TactileLayout, path: str | Path) -> Path:
    """Write a layout in the CSV format described in the module docstring.

    Parameters
    ----------
    layout
        The layout to write.
    path
        Destination file; overwritten if it exists.

    Returns
    -------
    pathlib.Path
        The path written.
    """
    path = Path(path)
    wrap = "none" if layout.wrap_u_m is None else repr(layout.wrap_u_m)
    header = (
        f"# {_HEADER_TITLE}\n# name: {layout.name}\n# n_rows: {layout.n_rows}\n"
        f"# n_cols: {layout.n_cols}\n# wrap_u_m: {wrap}\n"
    )
    body = layout.table.to_csv(index=False, lineterminator="\n")
    path.write_text(header + body, encoding="utf-8")
    return path


def builtin_layout_names() -> list[str]:
    """Names of the layouts shipped with the workbench (``load_builtin_layout`` accepts them)."""
    return sorted(p.stem for p in _BUILTIN_DIR.glob("*.csv"))


def load_builtin_layout(name: str) -> TactileLayout:
    """Load a layout shipped in ``workbench/data/layouts/<name>.csv``.

    Parameters
    ----------
    name
        Layout name, one of :func:`builtin_layout_names` (e.g. ``"iobject"``).

    Returns
    -------
    TactileLayout

    Raises
    ------
    ValueError
        If no built-in layout has that name.
    """
    names = builtin_layout_names()
    if name not in names:
        raise ValueError(f"unknown built-in layout {name!r}; available: {names}")
    return read_layout(_BUILTIN_DIR / f"{name}.csv")
