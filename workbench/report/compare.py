"""Comparing the tables of two report folders: which results changed between two runs.

Two runs of the same studies (before and after a change of code, on two
machines, with two numbers of workers) should write the same tables. Each
``reports/<study>/<table>.csv`` of one folder is compared with its namesake in
the other: byte for byte first, then, where the bytes differ, column by column,
with the largest absolute difference of each numeric column that changed.
Columns that measure the run itself rather than its results (wall-clock
seconds such as ``planner_s``) can be left out by name. Studies write their
floats with 6 significant digits (:meth:`~workbench.report.StudyContext.table`),
so identical tables mean results equal to that precision.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

import numpy as np
import pandas as pd

from workbench.errors import UsageError

__all__ = ["compare_reports"]

COLUMNS = ("table", "status", "columns", "max_abs_difference")
"""Columns of :func:`compare_reports`' result."""


def compare_reports(first: Path, second: Path, ignore: Iterable[str] = ()) -> pd.DataFrame:
    """The tables of two report folders, compared.

    Parameters
    ----------
    first, second : Path
        Two ``reports/`` folders (one sub-folder per study).
    ignore : iterable of str
        Column names left out of the comparison (in every table).

    Returns
    -------
    pandas.DataFrame
        One row per table (``<study>/<table>.csv``, sorted): ``status`` is
        ``identical``, ``differs``, ``only in first`` or ``only in second``;
        for a table that differs, ``columns`` names the columns that changed
        (or says that the shape or the column names did) and
        ``max_abs_difference`` is the largest absolute difference over its
        numeric columns (NaN when none is numeric).

    Raises
    ------
    UsageError
        When either folder does not exist, neither holds a study table (a
        ``reports/`` folder holds one folder per study), or a column of
        ``ignore`` is in no table.
    """
    for folder in (first, second):
        if not Path(folder).is_dir():
            raise UsageError(f"no report folder {str(folder)!r}")
    ignored = set(ignore)
    tables = {p.relative_to(first).as_posix() for p in Path(first).glob("*/*.csv")}
    others = {p.relative_to(second).as_posix() for p in Path(second).glob("*/*.csv")}
    if not tables | others:
        raise UsageError(
            f"no study tables (STUDY/TABLE.csv) in {str(first)!r} or {str(second)!r}; "
            "give two reports/ folders"
        )
    headers = {
        column
        for folder, names in ((first, tables), (second, others))
        for name in names
        for column in pd.read_csv(Path(folder, name), nrows=0).columns
    }
    unknown = sorted(ignored - headers)
    if unknown:
        raise UsageError(f"--ignore {unknown[0]!r} is a column of no table")
    rows = []
    for name in sorted(tables | others):
        if name not in others:
            rows.append((name, "only in first", "", np.nan))
        elif name not in tables:
            rows.append((name, "only in second", "", np.nan))
        else:
            rows.append((name, *_compare_table(Path(first, name), Path(second, name), ignored)))
    return pd.DataFrame(rows, columns=list(COLUMNS))


def _compare_table(first: Path, second: Path, ignored: set[str]) -> tuple[str, str, float]:
    """Status, changed columns and largest absolute difference of two versions of one table."""
    if first.read_bytes() == second.read_bytes():
        return "identical", "", np.nan
    a = pd.read_csv(first, keep_default_na=False)
    b = pd.read_csv(second, keep_default_na=False)
    a = a.drop(columns=[c for c in a.columns if c in ignored])
    b = b.drop(columns=[c for c in b.columns if c in ignored])
    if list(a.columns) != list(b.columns):
        return "differs", "column names", np.nan
    if a.shape != b.shape:
        return "differs", f"rows: {len(a)} against {len(b)}", np.nan
    changed, largest = [], np.nan
    for column in a.columns:
        if a[column].equals(b[column]):
            continue
        changed.append(column)
        x = pd.to_numeric(a[column], errors="coerce").to_numpy(dtype=float)
        y = pd.to_numeric(b[column], errors="coerce").to_numpy(dtype=float)
        both = np.isfinite(x) & np.isfinite(y)
        if both.any():
            largest = np.nanmax([largest, float(np.max(np.abs(x[both] - y[both])))])
    if not changed:
        return "identical", "", np.nan
    return "differs", ", ".join(changed), largest
