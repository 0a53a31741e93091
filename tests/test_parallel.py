"""The parallel map: same results locally, in processes, and on a Dask cluster."""

from __future__ import annotations

import contextlib
import subprocess
import sys
import textwrap

import numpy as np
import psutil
import pytest
from conftest import local_dask_scheduler, marked_pids, survivors_of_kill

from workbench.parallel import parallel_map


def seeded_work(item: tuple[int, int]) -> float:
    index, seed = item
    return float(np.random.default_rng(seed).normal(size=100).sum() + index)


ITEMS = [(i, 1000 + i) for i in range(12)]


def test_serial_and_process_runs_agree():
    serial = parallel_map(seeded_work, ITEMS, n_jobs=1)
    assert serial == [seeded_work(item) for item in ITEMS]
    assert parallel_map(seeded_work, ITEMS, n_jobs=2) == serial


def test_empty_and_single_item():
    assert parallel_map(seeded_work, [], n_jobs=2) == []
    assert parallel_map(seeded_work, ITEMS[:1], n_jobs=2) == [seeded_work(ITEMS[0])]


def test_costliest_items_start_first_and_results_stay_in_item_order():
    started = []

    def work(item):
        started.append(item[0])
        return seeded_work(item)

    costs = [5, 1, 9, 1, 3, 9, 0, 2, 7, 1, 4, 6]
    found = parallel_map(work, ITEMS, n_jobs=1, costs=costs)
    assert found == [seeded_work(item) for item in ITEMS]
    # by cost, largest first; equal costs in item order
    assert started == [2, 5, 8, 11, 0, 10, 4, 7, 1, 3, 9, 6]
    assert parallel_map(seeded_work, ITEMS, n_jobs=2, costs=costs) == found
    with pytest.raises(ValueError, match="one value per item"):
        parallel_map(seeded_work, ITEMS, n_jobs=1, costs=costs[:-1])


def test_local_cluster_gives_the_local_results(monkeypatch):
    local = parallel_map(seeded_work, ITEMS, n_jobs=1)
    with local_dask_scheduler(2) as address:
        assert parallel_map(seeded_work, ITEMS, scheduler=address) == local
        monkeypatch.setenv("WORKBENCH_SCHEDULER", address)
        assert parallel_map(seeded_work, ITEMS) == local


def test_workers_exit_soon_after_their_parent_is_killed(tmp_path):
    """kill -9 of a run with two busy workers: every process it started is gone within 30 s."""
    script = textwrap.dedent(f"""
        import os, pathlib, time
        from workbench.parallel import parallel_map

        def slow(item):
            pathlib.Path({str(tmp_path)!r}, f"busy_{{os.getpid()}}").touch()
            time.sleep(600)
            return item

        parallel_map(slow, range(4), n_jobs=2)
    """)
    main = subprocess.Popen([sys.executable, "-c", script])
    descendants = []
    try:
        workers = set(marked_pids(main, tmp_path, "busy_", 2))
        descendants = psutil.Process(main.pid).children(recursive=True)
        assert workers <= {p.pid for p in descendants}
        survivors = survivors_of_kill(main, descendants)
        assert not survivors, (
            f"{len(survivors)} of {len(descendants)} processes outlived their parent by 30 s"
        )
    finally:
        main.kill()
        for process in descendants:
            with contextlib.suppress(psutil.NoSuchProcess):
                process.kill()


_CACHING_MAP = """
import sys
sys.path.insert(0, {folder!r})
from caching_worker import keep
from workbench.parallel import parallel_map
print(parallel_map(keep, list(range(6)), n_jobs=2, batch_size=1))
"""

_CACHING_WORKER = """
import time
import numpy as np
_CACHE = []


def keep(i):
    _CACHE.append(np.ones(45_000_000))  # 360 MB the worker keeps, as a cache would
    time.sleep(1.0)
    return i
"""


def test_workers_that_keep_large_caches_are_restarted_without_a_leak_warning(tmp_path):
    (tmp_path / "caching_worker.py").write_text(_CACHING_WORKER)
    run = subprocess.run(
        [sys.executable, "-c", _CACHING_MAP.format(folder=str(tmp_path))],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == "[0, 1, 2, 3, 4, 5]"
    assert "worker stopped" not in run.stderr and "memory leak" not in run.stderr
