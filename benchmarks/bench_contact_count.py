"""Q1 and force closure of 50 to 10,000 contacts, and the budget of Q2.

Run from the repository root::

    python benchmarks/bench_contact_count.py [--counts 50 200 1000 10000]

Random contacts on a sphere (:func:`bench_grasp_quality.sphere_grasp`, mu = 0.4,
8 cone edges). For each count: Q1-Q6 with ``volume=False`` (Q1 and force
closure by cutting planes, targets: 1,000 contacts within 1 s, 10,000 within
10 s), then the default call, which builds the whole hull for Q2 when the
grasp has at most ``VOLUME_BUDGET`` wrenches and otherwise raises
:class:`~workbench.grasp.VolumeBudgetError` (target: within a second). Up to
200 contacts Q1 is compared with the whole hull's.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np
from bench_grasp_quality import MU, sphere_grasp

from workbench.grasp import VOLUME_BUDGET, ContactModel, VolumeBudgetError, quality_measures


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--counts", type=int, nargs="+", default=[50, 200, 1000, 10000])
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    quality_measures(
        *sphere_grasp(rng, 12), ContactModel(MU), center_of_mass=np.zeros(3)
    )  # kernels
    print(
        f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; "
        f"VOLUME_BUDGET = {VOLUME_BUDGET} wrenches"
    )
    print(f"{'contacts':>9} {'Q1+FC s':>8} {'Q1':>9} {'FC':>5} {'with Q2 s':>10}  Q2 or error")
    for count in args.counts:
        p, n = sphere_grasp(rng, count)
        start = time.perf_counter()
        fast = quality_measures(p, n, ContactModel(MU), center_of_mass=np.zeros(3), volume=False)
        fast_s = time.perf_counter() - start
        start = time.perf_counter()
        try:
            full = quality_measures(p, n, ContactModel(MU), center_of_mass=np.zeros(3))
            outcome = f"Q2 = {full.q2:.4g}, |dQ1| vs whole hull {abs(full.q1 - fast.q1):.1e}"
        except VolumeBudgetError as error:
            outcome = f"{type(error).__name__}: {error}"
        full_s = time.perf_counter() - start
        print(
            f"{count:>9} {fast_s:>8.3f} {fast.q1:>9.5f} {str(fast.force_closure):>5} "
            f"{full_s:>10.3f}  {outcome}"
        )
    print(f"load average {os.getloadavg()[0]:.1f} at the end")


if __name__ == "__main__":
    main()
