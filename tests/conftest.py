"""Shared fixtures."""

from __future__ import annotations

import contextlib
import subprocess
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pandas as pd
import psutil
import pytest

from workbench.data import Recording, RecordingMeta


def make_glove_recording(
    trial: int = 1, n: int = 50, subject: str = "s01", sha256: str | None = None
) -> Recording:
    """A small valid glove recording with two sensors."""
    t = np.arange(n) / 100.0
    samples = pd.DataFrame(
        {"time_s": t, "thumb_mcp": np.linspace(0.0, 0.8, n), "index_mcp": np.linspace(0.0, 0.9, n)}
    )
    meta = RecordingMeta(
        modality="glove",
        units={"time_s": "s", "thumb_mcp": "1", "index_mcp": "1"},
        subject=subject,
        object="mug",
        grasp_type="medium_wrap",
        trial=trial,
        sample_rate_hz=100.0,
        format="test",
        source_path=f"{subject}_mug_t{trial}.csv",
        sha256=sha256 or f"{subject}-{trial:04d}".ljust(64, "0"),
    )
    return Recording(samples, meta)


@pytest.fixture
def glove_recording() -> Recording:
    return make_glove_recording()


@contextlib.contextmanager
def local_dask_scheduler(n_workers: int = 2) -> Iterator[str]:
    """The address of a Dask cluster of ``n_workers`` one-thread workers in this process (tests skip without Dask)."""
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=n_workers,
        threads_per_worker=1,
        processes=False,
        protocol="tcp",
        host="127.0.0.1",
        dashboard_address=None,
    ) as cluster:
        yield cluster.scheduler_address


def process_alive(process: psutil.Process) -> bool:
    """Whether a process still runs (a zombie whose parent died may never be reaped: it does not run)."""
    try:
        return process.status() != psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return False


def marked_pids(
    main: subprocess.Popen, folder: Path, prefix: str, count: int, timeout_s: float = 120.0
) -> list[int]:
    """Wait while ``main`` runs until ``count`` processes have left a file ``<prefix><pid>`` in ``folder``."""
    deadline = time.monotonic() + timeout_s
    while len(list(folder.glob(f"{prefix}*"))) < count:
        assert main.poll() is None and time.monotonic() < deadline, f"no {count} {prefix}* files"
        time.sleep(0.2)
    return [int(f.name.removeprefix(prefix)) for f in folder.glob(f"{prefix}*")]


def survivors_of_kill(
    main: subprocess.Popen, processes: list[psutil.Process], timeout_s: float = 30.0
) -> list[int]:
    """``kill -9`` of ``main``; the pids of ``processes`` still running ``timeout_s`` later."""
    main.kill()
    main.wait()
    deadline = time.monotonic() + timeout_s
    while any(process_alive(p) for p in processes) and time.monotonic() < deadline:
        time.sleep(0.2)
    return [p.pid for p in processes if process_alive(p)]
