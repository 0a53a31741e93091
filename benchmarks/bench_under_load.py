"""Q1-Q6 on an idle machine and with two busy processes, side by side in one run.

Run from the repository root::

    python benchmarks/bench_under_load.py [--quick]

Times :func:`~workbench.grasp.quality_measures` (Q1-Q6 and force closure) of
the 36-grasp mix (12 random grasps each of 2-4, 5-7 and 8-11 contacts on a
sphere, :func:`bench_grasp_quality.sphere_grasp`) and of 150-tactel regions of
the iObject (:func:`bench_grasp_quality.shell_region`), first as the machine
is, then while two ``while True: pass`` processes started by this script hold
two cores, and prints the ratio (target: at most 3). Before compiled kernels
ran serially, the threads of a parallel loop spin-waited for busy cores and a
2-contact grasp took 100 times longer under load.

The machine may be shared: the load average is printed with the figures, and
only the ratio measured here side by side means something.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time

import numpy as np
from bench_grasp_quality import MU, shell_region, sphere_grasp, timed

from workbench.grasp import ContactModel, quality_measures

BUSY = "while True: pass"


def grasp_mix(rng, per_group: int):
    """``per_group`` random sphere grasps each of 2-4, 5-7 and 8-11 contacts."""
    return [
        sphere_grasp(rng, int(rng.integers(lo, hi)))
        for lo, hi in ((2, 5), (5, 8), (8, 12))
        for _ in range(per_group)
    ]


def time_all(grasps, repeat: int) -> np.ndarray:
    """Best-of-``repeat`` time of Q1-Q6 of each grasp, in seconds."""
    return np.array(
        [
            timed(
                quality_measures, p, n, ContactModel(MU), center_of_mass=np.zeros(3), repeat=repeat
            )[0]
            for p, n in grasps
        ]
    )


def report(label: str, idle: np.ndarray, busy: np.ndarray) -> float:
    """Print the medians and totals of both conditions; returns the ratio of the totals."""
    ratio = busy.sum() / idle.sum()
    print(
        f"  {label:<28} idle: median {1e3 * np.median(idle):7.2f} ms, total "
        f"{1e3 * idle.sum():8.1f} ms | busy: median {1e3 * np.median(busy):7.2f} ms, total "
        f"{1e3 * busy.sum():8.1f} ms | ratio {ratio:5.2f} (worst grasp "
        f"{np.max(busy / idle):5.2f})"
    )
    return ratio


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer grasps")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    mix = grasp_mix(rng, 4 if args.quick else 12)
    regions = [shell_region(rng, 150) for _ in range(3 if args.quick else 8)]
    time_all(mix[:3] + regions[:1], 1)  # compile or load the kernels
    print(
        f"{len(mix)} sphere grasps of 2-11 contacts, {len(regions)} 150-tactel regions, "
        f"best of 3; {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}"
    )
    idle = time_all(mix, 3), time_all(regions, 3)
    busy = [subprocess.Popen([sys.executable, "-c", BUSY]) for _ in range(2)]
    try:
        time.sleep(0.5)
        loaded = time_all(mix, 3), time_all(regions, 3)
        load = os.getloadavg()[0]
    finally:
        for process in busy:
            process.kill()
            process.wait()
    print(f"with two busy processes (load average {load:.1f} at the end):")
    ratios = [
        report("36-grasp mix" if not args.quick else "grasp mix", idle[0], loaded[0]),
        report("150-tactel regions", idle[1], loaded[1]),
    ]
    print(f"largest ratio {max(ratios):.2f} (target: at most 3)")


if __name__ == "__main__":
    main()
