"""Ingest speed and memory of a large Motive CSV export against plain pandas + pyarrow.

Writes (with :func:`workbench.io.mocap.write_motive_csv`) a take of 100,000 frames
with 10 rigid bodies and 20 markers in millimetres, with occlusions, then

- times ``read_recording(path, "mocap")`` against
  ``pandas.read_csv(path, engine="pyarrow", skiprows=7, header=None)`` of the same
  file (best of ``--repeat`` runs each, the two alternating so that a change in
  the machine's load hits both);
- measures, each in a fresh process, the peak anonymous resident memory that each
  read adds (``RssAnon`` of ``/proc/self/status`` sampled every 2 ms, Linux; the
  page cache of the memory-mapped file is not counted), against the size of the
  resulting DataFrame; ``--memory-repeat`` fresh processes each, reporting the
  median and the largest ratio.

Targets: time at most 2x the baseline, peak memory at most 3x the DataFrame.

Run: ``python benchmarks/bench_ingest_mocap.py [--frames N] [--repeat R] [--memory-repeat M]``.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.spatial.transform import Rotation

from workbench.io import read_recording
from workbench.io.mocap import write_motive_csv

_MEMORY_PROBE = """
import sys, threading
import pandas as pd
from workbench.io import read_recording

def anonymous():
    with open("/proc/self/status") as handle:
        return next(int(line.split()[1]) * 1024 for line in handle if line.startswith("RssAnon:"))

peak, done = [anonymous()], threading.Event()
def sample():
    while not done.wait(0.002):
        peak.append(max(peak[-1], anonymous()))
before = peak[0]
sampler = threading.Thread(target=sample)
sampler.start()
if sys.argv[2] == "workbench":
    frame = read_recording(sys.argv[1], "mocap").samples
else:
    frame = pd.read_csv(sys.argv[1], engine="pyarrow", skiprows=7, header=None)
done.set()
sampler.join()
print(max(peak[-1], anonymous()) - before, int(frame.memory_usage(deep=True).sum()))
"""


def make_take(n_frames: int, n_bodies: int, n_markers: int, seed: int) -> pd.DataFrame:
    """A synthetic take: moving bodies and markers, 2 % of the samples occluded."""
    rng = np.random.default_rng(seed)
    columns: dict[str, np.ndarray] = {"time_s": np.arange(n_frames) / 120.0}
    for b in range(n_bodies):
        quat = Rotation.random(n_frames, rng=rng).as_quat()
        position = rng.uniform(-1.0, 1.0, (n_frames, 3))
        hidden = rng.random(n_frames) < 0.02
        values = np.column_stack([quat, position, rng.uniform(1e-4, 5e-4, n_frames)])
        values[hidden] = np.nan
        for k, field in enumerate(("qx", "qy", "qz", "qw", "x_m", "y_m", "z_m", "marker_error_m")):
            columns[f"body{b}.{field}"] = values[:, k]
    for m in range(n_markers):
        values = rng.uniform(-1.0, 1.0, (n_frames, 3))
        values[rng.random(n_frames) < 0.02] = np.nan
        for k, field in enumerate(("x_m", "y_m", "z_m")):
            columns[f"marker{m}.{field}"] = values[:, k]
    return pd.DataFrame(columns)


def best_times(functions, repeat: int) -> list[float]:
    """Best of ``repeat`` runs of each function, the functions taking turns."""
    times = [[] for _ in functions]
    for _ in range(repeat):
        for function, runs in zip(functions, times):
            start = time.perf_counter()
            function()
            runs.append(time.perf_counter() - start)
    return [min(runs) for runs in times]


def peak_memory(path: Path, reader: str) -> tuple[int, int]:
    output = subprocess.run(
        [sys.executable, "-c", _MEMORY_PROBE, str(path), reader],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.split()
    return int(output[0]), int(output[1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=100_000)
    parser.add_argument("--bodies", type=int, default=10)
    parser.add_argument("--markers", type=int, default=20)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--memory-repeat", type=int, default=3)
    args = parser.parse_args()

    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "take.csv"
        take = make_take(args.frames, args.bodies, args.markers, seed=0)
        start = time.perf_counter()
        write_motive_csv(take, path, length_units="Millimeters", frame_rate_hz=120.0)
        written = time.perf_counter() - start
        size_mb = path.stat().st_size / 1e6
        print(
            f"take: {args.frames} frames, {args.bodies} rigid bodies, {args.markers} markers, "
            f"{take.shape[1] - 1} channels, {size_mb:.1f} MB (written in {written:.2f} s)"
        )

        recording = read_recording(path, "mocap")
        assert recording.n_samples == args.frames
        baseline, ours = best_times(
            [
                lambda: pd.read_csv(path, engine="pyarrow", skiprows=7, header=None),
                lambda: read_recording(path, "mocap"),
            ],
            args.repeat,
        )
        print(f"{'':28s}{'time (s)':>10s}{'MB/s':>9s}")
        print(f"{'pandas.read_csv(pyarrow)':28s}{baseline:10.3f}{size_mb / baseline:9.1f}")
        print(f"{'read_recording motive-csv':28s}{ours:10.3f}{size_mb / ours:9.1f}")
        print(f"time ratio: {ours / baseline:.2f}x the baseline (target <= 2x)")

        probes = {"pandas": [], "workbench": []}
        for _ in range(args.memory_repeat):  # alternating, one fresh process per probe
            for reader, runs in probes.items():
                runs.append(peak_memory(path, reader))
        print(
            f"{'':28s}{'max peak added (MB)':>20s}{'DataFrame (MB)':>16s}{'median ratio':>14s}{'max ratio':>11s}"
        )
        ratios = {}
        for label, reader in (
            ("pandas.read_csv(pyarrow)", "pandas"),
            ("read_recording motive-csv", "workbench"),
        ):
            ratios[reader] = sorted(peak / size for peak, size in probes[reader])
            peak = max(peak for peak, _ in probes[reader])
            size = probes[reader][0][1]
            print(
                f"{label:28s}{peak / 1e6:20.1f}{size / 1e6:16.1f}"
                f"{float(np.median(ratios[reader])):14.2f}{ratios[reader][-1]:11.2f}"
            )
        print(
            f"memory ratio: {float(np.median(ratios['workbench'])):.2f}x the DataFrame (median of "
            f"{args.memory_repeat} runs), at most {ratios['workbench'][-1]:.2f}x (target <= 3x)"
        )


if __name__ == "__main__":
    main()
