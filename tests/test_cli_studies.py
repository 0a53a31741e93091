"""The study commands (run, reproduce, view, report): exit codes, checks before any work, and what they touch."""

from __future__ import annotations

import contextlib
import json
import os
import re
import signal
import socket
import stat
import subprocess
import sys
import textwrap
import time
import urllib.request
from pathlib import Path

import psutil
import pytest
from conftest import local_dask_scheduler, marked_pids, survivors_of_kill
from test_cli import invoke, run_cli

from workbench.data import Dataset
from workbench.synth import generators
from workbench.viz.rerun import log_markdown, study_recording

ROOT = Path(__file__).resolve().parents[1]

#: A study that records that it started (so a test can tell that no work was done) and writes one table.
STUDY = textwrap.dedent(
    '''
    """A study for the command-line tests."""
    from pathlib import Path

    import pandas as pd

    from workbench.report import Parameter

    PARAMETERS = {"n": Parameter(3, ge=1), "kind": Parameter("a", choices=("a", "b")), "mu": 0.5, "fail": False}


    def run(ctx):
        params = ctx.parameters(PARAMETERS)
        (Path(ctx.root) / f"started_{ctx.name}").touch()
        ctx.title(f"Study {ctx.name}")
        if params["fail"]:
            raise RuntimeError("the solver diverged\\nat iteration 3")
        ctx.table("values", pd.DataFrame({"n": [params["n"]], "mu": [params["mu"]]}), "values")
    '''
)


def make_root(folder: Path, studies: dict[str, str]) -> Path:
    """A project root with these study scripts, the bundled datasets present (empty) and nothing else."""
    (folder / "analyses").mkdir(parents=True)
    for name, text in studies.items():
        (folder / "analyses" / f"{name}.py").write_text(text)
    for name in generators():
        Dataset.create(folder / "datasets" / name)
    return folder


UNSET = ("WORKBENCH_SCHEDULER", "DISPLAY", "WAYLAND_DISPLAY")


def run_in_process(root: Path, *args: str, **env: str) -> subprocess.CompletedProcess:
    """The ``workbench`` command in a new process, with ``root`` as the project and no scheduler or display."""
    environment = {k: v for k, v in os.environ.items() if k not in UNSET}
    environment.update(WORKBENCH_ROOT=str(root), **env)
    return run_cli(*args, env=environment)


@pytest.fixture
def cli(monkeypatch, capsys):
    """The ``workbench`` command in this process (faster), with the environment of :func:`run_in_process`."""

    def call(root: Path, *args: str, **env: str) -> subprocess.CompletedProcess:
        with monkeypatch.context() as patch:
            for name in UNSET:
                patch.delenv(name, raising=False)
            for name, value in {"WORKBENCH_ROOT": str(root), **env}.items():
                patch.setenv(name, value)
            code, out, err = invoke(capsys, *args)
        return subprocess.CompletedProcess(args, code, out, err)

    return call


def one_line(result) -> str:
    assert result.stderr.count("\n") == 1 and result.stderr.startswith("workbench: error: "), (
        result.stderr
    )
    return result.stderr


def closed_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


# -- reproduce ----------------------------------------------------------------------
def test_reproduce_runs_every_study_and_reports_the_failed_one(tmp_path, cli):
    broken = STUDY.replace('"fail": False', '"fail": True')
    root = make_root(tmp_path, {"a_first": STUDY, "b_broken": broken, "c_last": STUDY})
    result = cli(root, "reproduce", "--quiet", "--jobs", "1")
    assert result.returncode == 1
    assert "1 of 3 studies failed (b_broken)" in one_line(result)
    assert "b_broken: failed: RuntimeError: the solver diverged" in result.stdout
    for study in ("a_first", "c_last"):  # the study after the failed one ran too
        assert (root / "reports" / study / "values.csv").read_text().splitlines() == [
            "n,mu",
            "3,0.5",
        ]
    assert not (root / "reports" / "b_broken").exists()
    page = (root / "reports" / "index.html").read_text()
    section = page[page.index('<section id="b_broken">') :]
    section = section[: section.index("</section>")]
    assert "Study b_broken" in section and "The last run failed" in section
    assert "RuntimeError: the solver diverged" in section and "iteration 3" not in section
    assert (
        '<a href="#b_broken">Study b_broken (failed)</a>' in page
        and '<section id="c_last">' in page
    )
    record = json.loads((root / "reports" / "b_broken.failed.json").read_text())
    assert record["error"] == "RuntimeError: the solver diverged"

    # the mark stays until the study runs through, and leaves with the failure record
    assert cli(root, "report").returncode == 0
    assert "The last run failed" in (root / "reports" / "index.html").read_text()
    (root / "analyses" / "b_broken.py").write_text(STUDY)
    assert cli(root, "run", "b_broken", "--quiet").returncode == 0
    assert not (root / "reports" / "b_broken.failed.json").exists()
    assert cli(root, "report").returncode == 0
    page = (root / "reports" / "index.html").read_text()
    assert "The last run failed" not in page and "(failed)" not in page


def test_reproduce_side_by_side_writes_what_one_by_one_writes_and_reports_the_failed_one(
    tmp_path, cli
):
    broken = STUDY.replace('"fail": False', '"fail": True')
    studies = {"a_first": STUDY, "b_broken": broken, "c_last": STUDY.replace("3, ge=1", "4, ge=1")}
    one_by_one = make_root(tmp_path / "one", studies)
    side_by_side = make_root(tmp_path / "two", studies)
    assert cli(one_by_one, "reproduce", "--quiet", "--jobs", "1").returncode == 1
    result = cli(side_by_side, "reproduce", "--quiet", "--jobs", "1", "--studies-at-once", "2")
    assert result.returncode == 1
    assert "1 of 3 studies failed (b_broken)" in one_line(result)
    assert "b_broken: failed: RuntimeError: the solver diverged" in result.stdout
    assert sorted(line.split(":")[0] for line in result.stdout.splitlines()[:3]) == [
        "a_first",
        "b_broken",
        "c_last",
    ]
    for study in ("a_first", "c_last"):
        assert (side_by_side / "reports" / study / "values.csv").read_bytes() == (
            one_by_one / "reports" / study / "values.csv"
        ).read_bytes()
    assert (side_by_side / "reports" / "c_last" / "values.csv").read_text() == "n,mu\n4,0.5\n"
    record = json.loads((side_by_side / "reports" / "b_broken.failed.json").read_text())
    assert record["error"] == "RuntimeError: the solver diverged"
    assert "The last run failed" in (side_by_side / "reports" / "index.html").read_text()


def test_studies_side_by_side_end_soon_after_reproduce_is_killed(tmp_path):
    """kill -9 of reproduce running two studies at once: both study processes are gone within 30 s."""
    sleeper = textwrap.dedent(
        """
        import os
        import time
        from pathlib import Path


        def run(ctx):
            (Path(ctx.root) / f"pid_{os.getpid()}").touch()
            time.sleep(600)
        """
    )
    root = make_root(tmp_path, {"a_sleeps": sleeper, "b_sleeps": sleeper})
    environment = {k: v for k, v in os.environ.items() if k not in UNSET}
    environment.update(WORKBENCH_ROOT=str(root))
    command = [sys.executable, "-m", "workbench", "reproduce", "--quiet", "--studies-at-once", "2"]
    main = subprocess.Popen(command, env=environment, stdout=subprocess.DEVNULL)
    studies = []
    try:
        studies = [psutil.Process(pid) for pid in marked_pids(main, root, "pid_", 2)]
        assert {p.ppid() for p in studies} == {main.pid}
        assert not survivors_of_kill(main, studies), "a study outlived reproduce by 30 s"
    finally:
        main.kill()
        for process in studies:
            with contextlib.suppress(psutil.NoSuchProcess):
                process.kill()


def test_a_failed_rerun_keeps_its_previous_results_under_the_mark(tmp_path, cli):
    root = make_root(tmp_path, {"demo": STUDY})
    assert cli(root, "run", "demo", "--quiet").returncode == 0
    result = cli(root, "run", "demo", "--set", "fail=true", "--quiet")
    assert result.returncode == 1 and "the solver diverged" in one_line(result)
    assert (root / "reports" / "demo" / "values.csv").is_file()
    assert cli(root, "report").returncode == 0
    page = (root / "reports" / "index.html").read_text()
    assert (
        "The last run failed" in page
        and "last run that went through" in page
        and "<caption>values</caption>" in page
    )


def test_report_names_a_broken_manifest(tmp_path, cli):
    root = make_root(tmp_path, {"demo": STUDY})
    (root / "reports" / "demo").mkdir(parents=True)
    (root / "reports" / "demo" / "manifest.json").write_text("{not json")
    result = cli(root, "report")
    assert result.returncode == 1
    assert f"{root / 'reports' / 'demo' / 'manifest.json'}, line 1: invalid JSON" in one_line(
        result
    )


# -- exit codes and checks before any work ----------------------------------------
@pytest.mark.parametrize(
    ("setting", "expected"),
    [
        ("n=0", "parameter n of study demo must be an int >= 1, got 0"),
        ("n=many", "must be an int >= 1, got 'many'"),
        ("n=2.5", "must be an int >= 1, got 2.5"),
        ("kind=c", "must be a str, one of 'a', 'b', got 'c'"),
        ("mu=fast", "parameter mu of study demo must be a float, got 'fast'"),
        ("fail=1", "must be a bool (true or false), got 1"),
        ("nope=1", "study demo has no parameter 'nope'; parameters: n, kind, mu, fail"),
    ],
)
def test_bad_parameter_values_exit_2_before_any_work(tmp_path, setting, expected, cli):
    root = make_root(tmp_path, {"demo": STUDY})
    result = cli(root, "run", "demo", "--set", setting)
    assert result.returncode == 2
    assert expected in one_line(result)
    assert not (root / "started_demo").exists() and not (root / "reports").exists()


def test_a_bad_metric_for_grasp_recognition_is_refused_at_once(tmp_path, cli):
    (tmp_path / "analyses").symlink_to(ROOT / "analyses")  # the real studies, no datasets at all
    result = cli(tmp_path, "run", "grasp_recognition", "--set", "metric=euclid")
    assert result.returncode == 2
    assert (
        "parameter metric of study grasp_recognition must be a str, one of 'hausdorff'"
        in one_line(result)
    )
    result = cli(tmp_path, "run", "region_vs_punctual", "--set", "held_fraction=1.5")
    assert result.returncode == 2 and "must be a float > 0 and <= 1, got 1.5" in one_line(result)


@pytest.mark.parametrize("jobs", ["0", "-2"])
@pytest.mark.parametrize(
    "command",
    [
        ("run", "demo"),
        ("reproduce",),
        ("datasets", "make"),
        ("ingest", "glove", "x.csv", "--dataset", "d"),
    ],
)
def test_jobs_below_one_is_bad_usage(tmp_path, command, jobs, cli):
    root = make_root(tmp_path, {"demo": STUDY})
    (root / "x.csv").write_text("time,thumb_mcp\n0,0.1\n0.01,0.2\n")
    result = cli(root, *command, "--jobs", jobs)
    assert result.returncode == 2 and "--jobs" in one_line(result)
    assert not (root / "started_demo").exists() and not (root / "d").exists()


# -- the scheduler --------------------------------------------------------------------
@pytest.mark.parametrize(
    "command",
    [
        ("run", "demo"),
        ("reproduce",),
        ("datasets", "make"),
        ("ingest", "glove", "x.csv", "--dataset", "d"),
    ],
)
def test_a_scheduler_that_does_not_answer_is_one_line_at_once(tmp_path, command):
    root = make_root(tmp_path, {"demo": STUDY})
    (tmp_path / "x.csv").write_text("time,thumb_mcp\n0,0.1\n0.01,0.2\n")
    address = f"tcp://127.0.0.1:{closed_port()}"
    start = time.perf_counter()
    result = run_in_process(root, *command, WORKBENCH_SCHEDULER=address)
    elapsed = time.perf_counter() - start
    assert result.returncode == 2
    assert f"no Dask scheduler answers at {address} within 2 s" in one_line(result)
    assert elapsed < 15  # the default connect timeout of dask.distributed is 30 s
    assert not (root / "started_demo").exists() and not (root / "d").exists()


def test_the_scheduler_option_is_checked_even_for_a_study_that_never_maps(tmp_path, cli):
    root = make_root(tmp_path, {"demo": STUDY})  # the demo study does no parallel work
    result = cli(root, "run", "demo", "--scheduler", "nonsense")
    assert result.returncode == 2 and "cannot use 'nonsense' as a Dask scheduler" in one_line(
        result
    )
    assert not (root / "started_demo").exists()


def test_a_peer_that_never_answers_is_not_a_scheduler(tmp_path):
    from workbench.errors import SchedulerError
    from workbench.parallel import check_scheduler

    with socket.socket() as silent:
        silent.bind(("127.0.0.1", 0))
        silent.listen()
        address = f"tcp://127.0.0.1:{silent.getsockname()[1]}"
        start = time.perf_counter()
        with pytest.raises(SchedulerError, match="no Dask scheduler answers"):
            check_scheduler(address, timeout=0.5)
        assert time.perf_counter() - start < 5


def test_a_live_scheduler_passes_the_check_and_runs_the_study(tmp_path, cli):
    from workbench.parallel import check_scheduler

    root = make_root(tmp_path, {"demo": STUDY})
    with local_dask_scheduler(1) as address:
        assert check_scheduler(address) == address
        result = cli(root, "run", "demo", "--quiet", "--scheduler", address)
    assert result.returncode == 0, result.stderr
    assert (root / "reports" / "demo" / "values.csv").is_file()


# -- study names and the folders a run may replace ----------------------------------------
def test_run_takes_only_the_name_of_a_study_in_analyses(tmp_path, cli):
    root = make_root(tmp_path / "project", {"demo": STUDY})
    (tmp_path / "victim.py").write_text(STUDY)  # a script outside the project ...
    (tmp_path / "victim").mkdir()  # ... and a folder of its name that the run would replace
    (tmp_path / "victim" / "thesis.tex").write_text("years of work")
    for name in ("../../victim", str(tmp_path / "victim"), "demo.py", "de mo", "other"):
        result = cli(root, "run", name)
        assert result.returncode == 2, name
        assert "(known studies: demo)" in one_line(result)
    assert (tmp_path / "victim" / "thesis.tex").read_text() == "years of work"
    assert not list(tmp_path.glob("started_*")) and not list(root.glob("started_*"))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["project", "victim", "victim.py"]


def test_run_never_replaces_or_deletes_a_folder_it_did_not_write(tmp_path, cli):
    root = make_root(tmp_path, {"demo": STUDY})
    mine = root / "reports" / "demo"
    mine.mkdir(parents=True)
    (mine / "notes.txt").write_text("keep me")
    lookalike = root / "reports" / ".demo.partial"  # the name a fixed staging folder would have had
    lookalike.mkdir()
    (lookalike / "draft.txt").write_text("keep me too")
    result = cli(root, "run", "demo", "--quiet")
    assert result.returncode == 1
    assert f"{mine}: not replacing it" in one_line(result) and "no manifest.json" in result.stderr
    assert (mine / "notes.txt").read_text() == "keep me" and (
        lookalike / "draft.txt"
    ).read_text() == "keep me too"
    assert not (root / "started_demo").exists()
    assert sorted(p.name for p in (root / "reports").iterdir()) == [
        ".demo.partial",
        "demo",
        "demo.failed.json",
    ]
    assert (
        "not replacing it"
        in json.loads((root / "reports" / "demo.failed.json").read_text())["error"]
    )

    (mine / "manifest.json").write_text(
        json.dumps({"study": "other"})
    )  # the results of another study
    assert cli(root, "run", "demo", "--quiet").returncode == 1 and (mine / "notes.txt").exists()

    (mine / "notes.txt").unlink()
    (mine / "manifest.json").unlink()
    mine.rmdir()
    assert (
        cli(root, "run", "demo", "--quiet").returncode == 0
    )  # its own folder is replaced, run after run
    assert cli(root, "run", "demo", "--quiet", "--set", "n=4").returncode == 0
    assert (mine / "values.csv").read_text().splitlines()[1] == "4,0.5"
    assert sorted(p.name for p in (root / "reports").iterdir()) == [".demo.partial", "demo"]


# -- view -------------------------------------------------------------------------
@pytest.mark.skipif(sys.platform in ("darwin", "win32"), reason="these always have a display")
def test_view_without_a_display_says_so_and_names_the_alternatives(tmp_path, cli):
    root = make_root(tmp_path, {"demo": STUDY})
    recording = root / "reports" / "demo" / "demo.rrd"
    recording.parent.mkdir(parents=True)
    recording.write_bytes(b"RRF2")
    result = cli(root, "view", "demo")
    assert result.returncode == 2
    line = one_line(result)
    assert "no display" in line and "DISPLAY" in line and "WAYLAND_DISPLAY" in line
    assert f"rerun rrd stats {recording}" in line and f"rerun rrd print {recording}" in line
    assert "copy it to a machine with a display" in line
    assert "`workbench view demo --web`" in line
    result = cli(root, "view", "../demo")
    assert result.returncode == 2 and "is not a study name" in one_line(result)


def test_view_web_serves_the_recording_on_localhost_and_prints_the_url(tmp_path):
    root = make_root(tmp_path, {"demo": STUDY})
    with study_recording("demo", root / "reports" / "demo" / "demo.rrd") as stream:
        log_markdown(stream, "notes", "# Demo")
    environment = {k: v for k, v in os.environ.items() if k not in UNSET}
    process = subprocess.Popen(
        [sys.executable, "-m", "workbench", "view", "demo", "--web"],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
        env={**environment, "WORKBENCH_ROOT": str(root)},
        start_new_session=True,  # the viewer server runs in its group, stopped with it
    )
    try:
        line = process.stdout.readline()
        found = re.search(
            r"http://127\.0\.0\.1:(\d+)/\?url=rerun%2Bhttp%3A%2F%2F127\.0\.0\.1%3A\d+", line
        )
        assert found, line
        page, deadline = None, time.monotonic() + 30
        while page is None and time.monotonic() < deadline:
            try:
                with urllib.request.urlopen(found.group(0), timeout=2) as response:
                    page = (response.status, response.read().decode(errors="replace"))
            except OSError:
                time.sleep(0.2)
        assert page is not None and page[0] == 200 and "<html" in page[1].lower()
    finally:
        os.killpg(process.pid, signal.SIGTERM)
        process.wait(timeout=10)


def test_results_have_the_permissions_of_any_new_folder(tmp_path, cli):
    """Results are staged in a folder of a unique name, made like any other (not owner-only)."""
    root = make_root(tmp_path, {"demo": STUDY})
    assert cli(root, "run", "demo", "--quiet").returncode == 0
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE((root / "reports" / "demo").stat().st_mode) == 0o777 & ~umask
