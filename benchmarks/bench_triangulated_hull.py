"""The compiled triangulating Quickhull against Qhull on tactile-region wrench sets.

Run from the repository root::

    python benchmarks/bench_triangulated_hull.py [--regions N] [--seed S]

Q2 of a contact region needs the whole 6-D hull of its wrenches; after the
shared-normal reduction (:mod:`workbench.grasp.reduction`) a 150-tactel region
leaves about 224 wrenches, every one a vertex, with about 17,000 distinct facet
hyperplanes (28,000 simplices). :class:`~workbench.grasp.hull.WrenchHull`
builds such hulls with :func:`workbench.grasp.quickhull.quickhull` and falls
back on Qhull (``scipy.spatial.ConvexHull``) when its checks refuse a set. This
script times both on the same sets, in one process, and prints the largest
differences in volume and in Q1 (distance from the origin of wrench space to
the nearest facet), the number of distinct facet hyperplanes of each, and the number of
sets that were refused.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from scipy.spatial import ConvexHull

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_grasp_quality import MU, shell_region, timed  # noqa: E402

from workbench.grasp import ContactModel, primitive_wrenches  # noqa: E402
from workbench.grasp.quickhull import quickhull  # noqa: E402
from workbench.grasp.reduction import hull_contacts  # noqa: E402


def distinct_planes(normals, offsets):
    """Number of distinct facet hyperplanes (rows rounded to 12 digits)."""
    return len(np.unique(np.round(np.column_stack([normals, offsets]), 12), axis=0))


def region_sets(rng, count):
    """(label, distinct wrenches) of tactile regions of 50-200 tactels, with and without reduction.

    The first region has 150 tactels, the case timed against 50 ms in bench_grasp_quality.py.
    """
    sets = []
    for i in range(count):
        p, n = shell_region(rng, int(rng.integers(50, 201)) if i else 150)
        for reduce in (True, False):
            keep = hull_contacts(p, n) if reduce else np.arange(len(p))
            w = np.unique(
                primitive_wrenches(p[keep], n[keep], ContactModel(MU), center_of_mass=np.zeros(3)),
                axis=0,
            )
            sets.append((f"{len(p)} tactels{' reduced' if reduce else ''}", w))
    return sets


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--regions", type=int, default=6)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    sets = region_sets(np.random.default_rng(args.seed), args.regions)
    start = time.perf_counter()
    quickhull(sets[0][1] - sets[0][1].mean(axis=0))
    print(f"compilation (or loading the cached compilation) {time.perf_counter() - start:.1f} s")
    print(
        f"{'set':>22} {'wrenches':>8} {'simplices':>9} {'facets':>13} {'ours ms':>8} "
        f"{'Qhull ms':>9} {'ratio':>6} {'|dV|/V':>8} {'|dQ1|/Q1':>9}"
    )
    refused = 0
    for label, w in sets:
        centred = w - w.mean(axis=0)
        ours_t, ours = timed(quickhull, centred, repeat=3)
        qhull_t, reference = timed(ConvexHull, centred, repeat=3)
        if ours is None:
            refused += 1
            print(f"{label:>22} {len(w):>8} refused by the checks; Qhull {1e3 * qhull_t:.1f} ms")
            continue
        q1 = np.min(ours.offsets + ours.normals @ w.mean(axis=0))
        q1_ref = np.min(-reference.equations[:, -1] + reference.equations[:, :-1] @ w.mean(axis=0))
        facets = (
            f"{distinct_planes(ours.normals, ours.offsets)}/"
            f"{distinct_planes(reference.equations[:, :-1], reference.equations[:, -1])}"
        )
        print(
            f"{label:>22} {len(w):>8} {len(ours.simplices):>9} {facets:>13} {1e3 * ours_t:>8.1f} "
            f"{1e3 * qhull_t:>9.1f} {qhull_t / ours_t:>6.1f} "
            f"{abs(ours.volume - reference.volume) / reference.volume:>8.1e} "
            f"{abs(q1 - q1_ref) / abs(q1_ref):>9.1e}"
        )
    print(f"refused: {refused} of {len(sets)} (facets: ours/Qhull's)")


if __name__ == "__main__":
    main()
