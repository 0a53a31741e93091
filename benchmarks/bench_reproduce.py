"""Where ``workbench reproduce`` spends its time: every dataset, every study and the report.

Run from the repository root::

    python benchmarks/bench_reproduce.py [--small] [--jobs N] [--profile STUDY] [--studies-at-once N]

In a fresh project folder (a copy of ``analyses/`` and ``datasets/reference/``
in a temporary directory, so ``datasets/`` and ``reports/`` start empty) the
stages of ``workbench reproduce`` run one after another in this process, as the
command runs them: each bundled dataset is made by its generator and ingested,
each study runs, then the report is built. Prints the seconds and the share of
the total of every stage, the peak resident memory of this process and its
workers, and the load average before and after (the stages use every worker,
so anything else running on the machine inflates them). Beside the seconds,
each stage's CPU seconds (this process and every worker it started) and
the cores they kept busy on average (CPU seconds over wall seconds): a stage
near the number of cores is bound by computation, one near 1 by a serial
part (the bound on what more workers could gain). With ``--profile
STUDY`` that study also runs once more under :mod:`cProfile` in one process
(``--jobs 1``) and the functions with the largest cumulative time are printed.

With ``--studies-at-once N`` the studies then run once more, N at a time, each
in a process of its own (``workbench reproduce --studies-at-once N``), into a
second reports folder on the same datasets: the seconds of that phase beside
the one-after-another studies above, their ratio, and whether every table of
the two runs is identical (``workbench compare``, timing columns left out).
"""

from __future__ import annotations

import argparse
import cProfile
import os
import pstats
import resource
import shutil
import tempfile
import time
from pathlib import Path

import psutil
from fresh_project import fresh_project

from workbench.report import available_studies, build_report, compare_reports, run_study
from workbench.report.study_processes import run_studies
from workbench.synth import generators, make_datasets


def _cpu_seconds() -> float:
    """CPU seconds of this process, its live descendants and the children it has reaped."""
    me = psutil.Process()
    live = [me, *me.children(recursive=True)]
    seconds = 0.0
    for process in live:
        try:
            times = process.cpu_times()
        except psutil.NoSuchProcess:
            continue
        seconds += times.user + times.system
    reaped = resource.getrusage(resource.RUSAGE_CHILDREN)
    return seconds + reaped.ru_utime + reaped.ru_stime


def _timed(stages: list[tuple[str, float, float]], name: str, work) -> None:
    start, cpu = time.perf_counter(), _cpu_seconds()
    work()
    wall = time.perf_counter() - start
    stages.append((name, wall, _cpu_seconds() - cpu))
    print(f"  {name:<40} {wall:>8.1f} s {stages[-1][2] / wall:>5.2f} cores", flush=True)


def _peak_rss_gb() -> float:
    own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    children = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    return max(own, children) / 1024**2


#: Columns that time the run itself, left out when the two runs' tables are compared.
TIMING_COLUMNS = ("planner_s", "search_s", "baseline_s", "fit_predict_s")


def _side_by_side(root: Path, studies: list[str], at_once: int, jobs: int | None) -> float:
    """Run the studies ``at_once`` at a time, each in its own process; return the seconds."""
    start = time.perf_counter()
    for outcome in run_studies(studies, root=root, at_once=at_once, jobs=jobs):
        print(f"  {outcome.study:<40} done at {time.perf_counter() - start:>6.1f} s", flush=True)
        if outcome.error is not None:
            raise SystemExit(f"{outcome.study} failed: {outcome.error}")
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--small", action="store_true", help="the small datasets (--small)")
    parser.add_argument("--jobs", type=int, default=None, help="workers (default: CPUs)")
    parser.add_argument("--profile", metavar="STUDY", help="profile this study afterwards")
    parser.add_argument("--top", type=int, default=25, help="functions printed by --profile")
    parser.add_argument(
        "--studies-at-once",
        type=int,
        default=1,
        help="also run the studies this many at a time (workbench reproduce --studies-at-once)",
    )
    args = parser.parse_args()
    print(f"cores: {os.cpu_count()}, workers: {args.jobs or os.cpu_count()}")
    print(f"datasets: the bundled generators, seed 0, {'small' if args.small else 'full'} size")
    print(f"load average before: {os.getloadavg()}")
    stages: list[tuple[str, float, float]] = []
    with tempfile.TemporaryDirectory() as tmp:
        root = fresh_project(Path(tmp))
        for name in generators():
            _timed(
                stages,
                f"dataset {name}",
                lambda name=name: make_datasets(
                    root / "datasets", only=[name], small=args.small, n_jobs=args.jobs
                ),
            )
        for study in available_studies(root):
            _timed(
                stages,
                f"study {study}",
                lambda study=study: run_study(study, root=root, n_jobs=args.jobs),
            )
        _timed(stages, "report", lambda: build_report(root / "reports"))
        total = sum(wall for _, wall, _ in stages)
        cpu = sum(seconds for _, _, seconds in stages)
        print(f"\n{'stage':<42} {'s':>8} {'share':>7} {'cpu s':>8} {'cores':>6}")
        for name, wall, seconds in sorted(stages, key=lambda stage: -stage[1]):
            print(
                f"{name:<42} {wall:>8.1f} {wall / total:>7.1%} {seconds:>8.1f} {seconds / wall:>6.2f}"
            )
        print(f"{'all stages':<42} {total:>8.1f} {1:>7.1%} {cpu:>8.1f} {cpu / total:>6.2f}")
        cores = args.jobs or os.cpu_count() or 1
        print(
            f"at {cores} busy cores the stages' CPU seconds would take {cpu / cores:.1f} s "
            f"(the wall time if nothing ran serially)"
        )
        print(f"peak resident memory: {_peak_rss_gb():.2f} GB")
        print(f"load average after: {os.getloadavg()}")
        if args.studies_at_once > 1:
            one_by_one = sum(wall for name, wall, _ in stages if name.startswith("study "))
            shutil.move(root / "reports", root / "reports-one-by-one")
            print(f"\nthe studies again, {args.studies_at_once} at a time:")
            side_by_side = _side_by_side(
                root, available_studies(root), args.studies_at_once, args.jobs
            )
            changed = compare_reports(
                root / "reports-one-by-one", root / "reports", ignore=TIMING_COLUMNS
            )
            changed = changed[changed["status"] != "identical"]
            print(
                f"studies one after another {one_by_one:.1f} s, {args.studies_at_once} at a time "
                f"{side_by_side:.1f} s: {one_by_one / side_by_side:.2f}x; "
                + ("every table identical" if changed.empty else f"{len(changed)} tables differ")
            )
            if not changed.empty:
                print(changed.to_string(index=False))
        if args.profile:
            profile = cProfile.Profile()
            profile.runcall(run_study, args.profile, root=root, n_jobs=1)
            print(f"\n{args.profile} under cProfile, one process, by cumulative time:")
            pstats.Stats(profile).sort_stats("cumulative").print_stats(args.top)


if __name__ == "__main__":
    main()
