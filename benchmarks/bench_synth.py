"""Time and disk use of ``workbench datasets make``: every bundled dataset, generated and ingested.

Runs :func:`workbench.synth.make_datasets` for each registered generator into a
temporary folder and prints, per dataset, the wall time and the disk use (raw
files and ingested store), then the totals against the budget of the whole
build: 3 minutes and 1 GB on the 2-core reference machine. Side by side, the
baseline: the same build with one worker (``n_jobs=1``), and the speed-up of
the parallel build over it.

Usage::

    python benchmarks/bench_synth.py [--jobs N] [--seed S] [--only NAME ...] [--no-baseline]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from workbench.synth import generators, make_datasets

BUDGET_S = 180.0
BUDGET_BYTES = 1_000_000_000


def _size(folder: Path) -> int:
    return sum(p.stat().st_size for p in folder.rglob("*") if p.is_file())


def _build(names: list[str], seed: int, n_jobs: int | None) -> dict[str, tuple[float, int, int]]:
    """Per dataset: seconds, raw bytes, ingested bytes."""
    figures = {}
    with tempfile.TemporaryDirectory(prefix="bench-synth-") as out:
        for name in names:
            start = time.perf_counter()
            folder = make_datasets(out, seed=seed, only=[name], force=True, n_jobs=n_jobs)[name]
            seconds = time.perf_counter() - start
            raw = _size(folder / "raw")
            figures[name] = (seconds, raw, _size(folder) - raw)
    return figures


def _report(label: str, figures: dict[str, tuple[float, int, int]]) -> tuple[float, int]:
    print(f"\n{label}")
    print(f"{'dataset':<18}{'time s':>9}{'raw MB':>10}{'store MB':>10}{'total MB':>10}")
    for name, (seconds, raw, store) in figures.items():
        print(
            f"{name:<18}{seconds:>9.1f}{raw / 1e6:>10.1f}{store / 1e6:>10.1f}{(raw + store) / 1e6:>10.1f}"
        )
    seconds = sum(f[0] for f in figures.values())
    size = sum(f[1] + f[2] for f in figures.values())
    print(f"{'all':<18}{seconds:>9.1f}{'':>10}{'':>10}{size / 1e6:>10.1f}")
    print(
        f"budget: time {seconds / BUDGET_S:.2f} x of {BUDGET_S:.0f} s, disk {size / BUDGET_BYTES:.2f} x of 1 GB"
    )
    return seconds, size


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--jobs", type=int, default=None, help="workers of the parallel build (default: all CPUs)"
    )
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--only", nargs="*", default=None, help="datasets to build (default: all)")
    parser.add_argument("--no-baseline", action="store_true", help="skip the one-worker baseline")
    args = parser.parse_args()
    names = args.only or list(generators())
    parallel, _ = _report(
        f"parallel build (n_jobs={args.jobs or 'all CPUs'})", _build(names, args.seed, args.jobs)
    )
    if not args.no_baseline:
        serial, _ = _report("baseline: one worker (n_jobs=1)", _build(names, args.seed, 1))
        print(f"\nspeed-up of the parallel build over one worker: {serial / parallel:.2f} x")


if __name__ == "__main__":
    main()
