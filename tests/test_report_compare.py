"""Comparing the tables of two report folders (``workbench compare``)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from workbench.cli import main
from workbench.errors import UsageError
from workbench.report import compare_reports


def write(folder, name, table: pd.DataFrame) -> None:
    path = folder / name
    path.parent.mkdir(parents=True, exist_ok=True)
    table.to_csv(path, index=False)


@pytest.fixture
def two_runs(tmp_path):
    first, second = tmp_path / "a", tmp_path / "b"
    same = pd.DataFrame({"grasp": ["g1", "g2"], "q1": [0.1, 0.2]})
    for folder in (first, second):
        write(folder, "study/same.csv", same)
    write(first, "study/changed.csv", pd.DataFrame({"q1": [0.1, 0.2], "planner_s": [1.0, 2.0]}))
    write(second, "study/changed.csv", pd.DataFrame({"q1": [0.1, 0.25], "planner_s": [3.0, 2.0]}))
    write(first, "study/timing.csv", pd.DataFrame({"q2": [1.5], "planner_s": [1.0]}))
    write(second, "study/timing.csv", pd.DataFrame({"q2": [1.5], "planner_s": [9.0]}))
    write(first, "other/gone.csv", same)
    write(second, "other/rows.csv", same)
    write(first, "other/rows.csv", same.iloc[:1])
    return first, second


def test_tables_are_compared_by_bytes_then_by_column(two_runs):
    result = compare_reports(*two_runs).set_index("table")
    assert list(result.index) == [
        "other/gone.csv",
        "other/rows.csv",
        "study/changed.csv",
        "study/same.csv",
        "study/timing.csv",
    ]
    assert result.loc["study/same.csv", "status"] == "identical"
    assert result.loc["other/gone.csv", "status"] == "only in first"
    assert result.loc["other/rows.csv", "columns"] == "rows: 1 against 2"
    changed = result.loc["study/changed.csv"]
    assert changed.status == "differs" and changed["columns"] == "q1, planner_s"
    assert changed.max_abs_difference == pytest.approx(2.0)
    assert result.loc["study/timing.csv", "columns"] == "planner_s"


def test_ignored_columns_leave_only_the_results(two_runs):
    result = compare_reports(*two_runs, ignore=["planner_s"]).set_index("table")
    assert result.loc["study/timing.csv", "status"] == "identical"
    changed = result.loc["study/changed.csv"]
    assert changed["columns"] == "q1" and changed.max_abs_difference == pytest.approx(0.05)
    # swapping the folders swaps "only in" and nothing else
    swapped = compare_reports(*reversed(two_runs), ignore=["planner_s"]).set_index("table")
    assert swapped.loc["other/gone.csv", "status"] == "only in second"
    assert np.isnan(swapped.loc["study/same.csv", "max_abs_difference"])


def test_a_missing_folder_is_a_usage_error(tmp_path):
    with pytest.raises(UsageError, match="no report folder"):
        compare_reports(tmp_path / "missing", tmp_path)


def test_folders_without_tables_and_unknown_columns_are_usage_errors(two_runs):
    study = two_runs[0] / "study"  # a study's folder, not a reports/ folder
    with pytest.raises(UsageError, match="no study tables"):
        compare_reports(study, study)
    with pytest.raises(UsageError, match="'planer_s' is a column of no table"):
        compare_reports(*two_runs, ignore=["planer_s"])


def exit_code(*args: str) -> int:
    try:
        return main(["compare", *args])
    except SystemExit as exit:
        return exit.code


def test_command_exits_1_when_a_table_differs_and_0_when_none_does(two_runs, capsys, tmp_path):
    assert exit_code(*map(str, two_runs), "--ignore", "planner_s") == 1
    assert "3 of 5 tables are not identical" in capsys.readouterr().err
    same = tmp_path / "c"
    write(same, "study/same.csv", pd.DataFrame({"q1": [0.1]}))
    assert exit_code(str(same), str(same)) == 0
    assert exit_code(str(tmp_path / "missing"), str(same)) == 2
