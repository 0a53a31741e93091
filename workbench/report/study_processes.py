"""Running a project's studies: one after another in this process, or side by side, each in a process of its own.

A study's results depend only on its parameters, its seed and the datasets
(every work item carries its own seed, :mod:`workbench.parallel`), so studies
that run at once write what they write one after another; only when each
finishes changes. Side by side they fill the time a study spends in serial
parts (fitting one model, drawing figures) with another study's work.

Each study process watches the process that started it, as local workers do
(:func:`workbench.parallel.watch_parent`, started by :func:`watch_starter`
from the environment variable :data:`PARENT_ENV`), so ending the parent in
any way, ``kill -9`` included, ends its studies within a second; ended by an
exception or a signal it can handle, the parent stops them itself. A study
that fails leaves its one-line error in ``reports/<study>.failed.json``
(:func:`~workbench.report.run_study`), which is what its outcome reports.
"""

from __future__ import annotations

import os
import subprocess
import sys
import threading
import time
from collections.abc import Iterator, Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path

from workbench.errors import error_line
from workbench.parallel import watch_parent
from workbench.report.page import read_record
from workbench.report.study import run_study

__all__ = ["PARENT_ENV", "StudyOutcome", "run_studies", "watch_starter"]

#: Environment variable through which a study process learns the process id to watch.
PARENT_ENV = "WORKBENCH_STUDY_PARENT"


@dataclass(frozen=True)
class StudyOutcome:
    """How one study run in its own process ended.

    Attributes
    ----------
    study
        Study name.
    folder
        ``reports/<study>`` (also when the study failed: its previous results stay there).
    error
        The study's one-line error, None when it ran through.
    """

    study: str
    folder: Path
    error: str | None


def watch_starter() -> None:
    """In a study process started by :func:`run_studies_at_once`: end this process soon after its starter.

    The variable is removed, so processes this one starts do not watch a
    process that is not their parent.
    """
    parent = os.environ.pop(PARENT_ENV, None)
    if parent:
        watch_parent(int(parent))


def _command(
    study: str,
    *,
    seed: int,
    jobs: int | None,
    scheduler: str | None,
    replicates: int,
    ablations: bool,
) -> list[str]:
    command = [sys.executable, "-m", "workbench", "run", study, "--quiet", "--seed", str(seed)]
    command += ["--replicates", str(replicates)]
    if jobs is not None:
        command += ["--jobs", str(jobs)]
    if scheduler:
        command += ["--scheduler", scheduler]
    if ablations:
        command.append("--ablations")
    return command


def _error(study: str, root: Path, started: float, result: subprocess.CompletedProcess) -> str:
    """The failed study's one-line error: its failure record, else the command's own last line."""
    record = root / "reports" / f"{study}.failed.json"
    if record.is_file() and record.stat().st_mtime >= started:
        return str(read_record(record).get("error", ""))
    lines = result.stderr.strip().splitlines()
    if lines:
        return lines[-1].removeprefix("workbench: error: ")
    return f"its process ended with status {result.returncode}"


def run_studies(
    studies: Sequence[str],
    *,
    root: Path,
    at_once: int,
    seed: int = 0,
    jobs: int | None = None,
    scheduler: str | None = None,
    replicates: int = 1,
    ablations: Mapping[str, bool] | None = None,
) -> Iterator[StudyOutcome]:
    """Run ``studies`` of the project at ``root``, ``at_once`` at a time; yield each outcome as it ends.

    Studies start in the order given, the next whenever one ends. With
    ``at_once`` 1 they run in this process (:func:`~workbench.report.run_study`),
    otherwise each in a ``workbench run`` process (module docstring).

    Parameters
    ----------
    studies
        Study names (scripts in ``root/analyses``).
    root
        Project root.
    at_once
        Studies running at the same time, at least 1.
    seed, jobs, scheduler, replicates
        As for ``workbench run``; ``jobs`` workers for each study.
    ablations
        Per study, whether to run its ablations (missing: no).

    Yields
    ------
    StudyOutcome
    """
    if at_once < 1:
        raise ValueError(f"at_once must be at least 1, got {at_once!r}")
    root = Path(root).resolve()
    if at_once == 1:
        for study in studies:
            try:
                folder = run_study(
                    study,
                    root=root,
                    seed=seed,
                    n_jobs=jobs,
                    scheduler=scheduler,
                    replicates=replicates,
                    ablations=bool((ablations or {}).get(study)),
                )
            except Exception as error:  # recorded by run_study; the next study still runs
                yield StudyOutcome(study, root / "reports" / study, error_line(error))
            else:
                yield StudyOutcome(study, folder, None)
        return
    environment = {**os.environ, "WORKBENCH_ROOT": str(root), PARENT_ENV: str(os.getpid())}
    running: set[subprocess.Popen] = set()
    lock = threading.Lock()

    def one(study: str) -> StudyOutcome:
        command = _command(
            study,
            seed=seed,
            jobs=jobs,
            scheduler=scheduler,
            replicates=replicates,
            ablations=bool((ablations or {}).get(study)),
        )
        started = time.time()
        with subprocess.Popen(
            command,
            cwd=root,
            env=environment,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            text=True,
        ) as process:
            with lock:
                running.add(process)
            _, stderr = process.communicate()
            with lock:
                running.discard(process)
        result = subprocess.CompletedProcess(command, process.returncode, "", stderr)
        error = None if result.returncode == 0 else _error(study, root, started, result)
        return StudyOutcome(study, root / "reports" / study, error)

    pool = ThreadPoolExecutor(at_once)
    try:
        for future in as_completed([pool.submit(one, study) for study in studies]):
            yield future.result()
    finally:
        pool.shutdown(wait=False, cancel_futures=True)
        with lock:
            for process in running:
                process.terminate()
        pool.shutdown(wait=True)
