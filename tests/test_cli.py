"""The workbench command: help, version, one-line errors and exit codes."""

from __future__ import annotations

import subprocess
import sys

import pytest
from conftest import make_glove_recording

from workbench import __version__
from workbench.cli import main
from workbench.data import Dataset


def run_cli(*args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "workbench", *args], capture_output=True, text=True, env=env
    )


def invoke(capsys, *args: str) -> tuple[int, str, str]:
    try:
        code = main(list(args))
    except SystemExit as exc:
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def test_help_and_version(capsys):
    code, out, _ = invoke(capsys, "--help")
    assert code == 0
    for command in ("datasets", "ingest", "run", "reproduce", "view", "report"):
        assert command in out
    code, out, _ = invoke(capsys, "--version")
    assert code == 0 and __version__ in out
    code, out, _ = invoke(capsys, "ingest", "--help")
    assert code == 0 and "--dataset" in out and "--quiet" in out and "--debug" in out


def test_usage_errors_are_one_line_with_status_2(capsys):
    for args in (
        ("datasets", "show"),
        ("nonsense",),
        ("ingest", "eeg", "x.csv", "--dataset", "d"),
        ("run",),
    ):
        code, out, err = invoke(capsys, *args)
        assert code == 2, args
        assert err.count("\n") == 1 and err.startswith("workbench: error: "), err


def test_bad_data_is_one_line_with_status_1_and_debug_shows_the_traceback(tmp_path):
    (tmp_path / "dataset.json").write_text("{broken")
    result = run_cli("datasets", "show", str(tmp_path))
    assert result.returncode == 1
    assert result.stderr.count("\n") == 1
    assert "dataset.json, line 1: invalid JSON" in result.stderr
    assert "Traceback" not in result.stderr
    debug = run_cli("datasets", "show", str(tmp_path), "--debug")
    assert debug.returncode == 1 and "Traceback" in debug.stderr


def test_datasets_show_and_list(tmp_path, capsys):
    ds = Dataset.create(tmp_path / "demo", description="two trials")
    ds.add([make_glove_recording(trial=1), make_glove_recording(trial=2)])
    code, out, _ = invoke(
        capsys, "datasets", "show", str(tmp_path / "demo"), "--quiet", "-q", "trial == 2"
    )
    assert code == 0
    assert "glove-s01-mug-medium_wrap-t02" in out and "t01" not in out and "1 of 2" in out
    code, out, _ = invoke(capsys, "datasets", "list", str(tmp_path))
    assert code == 0 and "demo" in out and "two trials" in out
    code, _, err = invoke(capsys, "datasets", "show", str(tmp_path / "demo"), "-c", "nope")
    assert code == 2 and "no catalog column 'nope'" in err


@pytest.mark.parametrize("command", ["run", "view"])
def test_unknown_study(tmp_path, command, monkeypatch, capsys):
    (tmp_path / "analyses").mkdir()
    monkeypatch.setenv("WORKBENCH_ROOT", str(tmp_path))
    code, _, err = invoke(capsys, command, "missing_study")
    assert code == 2 and err.count("\n") == 1 and "known studies: none" in err
