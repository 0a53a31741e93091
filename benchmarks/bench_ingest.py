"""Ingestion speed and memory of tactile CSV files against pandas' pyarrow reader.

Builds an ``iobject-csv`` file of 30,000 frames (100 s at 300 frames/s, 220
tactels) in a temporary folder, then times, side by side on the same file:

- baseline: ``pandas.read_csv(path, engine="pyarrow", skiprows=5)`` (the
  numbers only, no checks, no calibration);
- workbench: ``read_recording(path, "tactile")`` (header checks, parsing,
  range checks, counts -> kPa, validation, SHA-256 of the file).

and prints the best of ``--repeat`` runs of each and their ratio (target:
at most 2), and the peak memory of one ingest (Python allocations seen by
``tracemalloc`` plus the peak of pyarrow's memory pool) against the size of
the resulting DataFrame (target: at most 3).

Run: ``python benchmarks/bench_ingest.py [--frames 30000] [--repeat 5]``.
"""

from __future__ import annotations

import argparse
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa

from workbench.data.layout import load_builtin_layout
from workbench.io import read_recording
from workbench.io.tactile import IOBJECT_SAMPLE_RATE_HZ, write_iobject_csv
from workbench.io.tactile.calibration import DEFAULT_CALIBRATION


def build_file(path: Path, n_frames: int, seed: int = 0) -> Path:
    """Write frames of a moving contact patch plus sensor noise, in counts."""
    layout = load_builtin_layout("iobject")
    rng = np.random.default_rng(seed)
    time_s = np.arange(n_frames) / IOBJECT_SAMPLE_RATE_HZ
    rows, cols = layout.table["row"].to_numpy(), layout.table["col"].to_numpy()
    centre_col = (np.arange(n_frames) / 50.0) % layout.n_cols
    distance = np.abs(cols[None, :] - centre_col[:, None])
    distance = np.minimum(distance, layout.n_cols - distance)
    pressure = 25.0 * np.exp(-(distance**2 + (rows[None, :] - 5.0) ** 2) / 4.0)
    pressure += rng.exponential(0.2, pressure.shape)
    counts = DEFAULT_CALIBRATION.to_counts(pressure, layout.tactels)
    return write_iobject_csv(time_s, layout.to_grid(counts), path)


def best_times(functions, repeat: int) -> list[float]:
    """Best of ``repeat`` runs of each function, the functions taking turns (fair under load)."""
    best = [np.inf] * len(functions)
    for _ in range(repeat):
        for i, function in enumerate(functions):
            start = time.perf_counter()
            function()
            best[i] = min(best[i], time.perf_counter() - start)
    return best


_POOLS: list[pa.MemoryPool] = []


def peak_memory(function) -> tuple[int, int, object]:
    """Peak bytes of one call: tracemalloc's peak (Python and NumPy) and pyarrow's.

    pyarrow allocates outside tracemalloc's view; a proxy pool with its own
    statistics, made the default for the call, gives pyarrow's peak.
    """
    parent = pa.default_memory_pool()
    pool = pa.proxy_memory_pool(parent)
    _POOLS.append(pool)  # buffers allocated from it may outlive this call
    pa.set_memory_pool(pool)
    tracemalloc.start()
    try:
        result = function()
        _, python_peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
        pa.set_memory_pool(parent)
    return python_peak, pool.max_memory(), result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=30_000)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        path = build_file(Path(folder) / "frames.csv", args.frames)
        size_mb = path.stat().st_size / 1e6

        def baseline() -> pd.DataFrame:
            return pd.read_csv(path, engine="pyarrow", skiprows=5)

        def workbench():
            return read_recording(path, "tactile")

        baseline()  # warm the page cache and imports
        t_base, t_ours = best_times([baseline, workbench], args.repeat)
        py_base, arrow_base, _ = peak_memory(baseline)
        py_ours, arrow_ours, recording = peak_memory(workbench)
        frame_bytes = int(recording.samples.memory_usage(index=False, deep=True).sum())

    print(f"tactile CSV: {args.frames} frames x 220 tactels, {size_mb:.1f} MB")
    print(f"{'':28s}{'time (s)':>10s}{'python peak (MB)':>18s}{'arrow peak (MB)':>17s}")
    for name, seconds, python_peak, arrow_peak in (
        ("pandas.read_csv(pyarrow)", t_base, py_base, arrow_base),
        ("read_recording(tactile)", t_ours, py_ours, arrow_ours),
    ):
        print(f"{name:28s}{seconds:10.3f}{python_peak / 1e6:18.1f}{arrow_peak / 1e6:17.1f}")
    print(f"time ratio (target <= 2): {t_ours / t_base:.2f}")
    peak = py_ours + arrow_ours  # an upper bound: the two peaks need not coincide
    print(
        f"DataFrame size: {frame_bytes / 1e6:.1f} MB; "
        f"peak (python + arrow) / DataFrame (target <= 3): {peak / frame_bytes:.2f}"
    )


if __name__ == "__main__":
    main()
