"""Speed of Q1 + Q2 + force closure and of batched task coverage, against baselines.

Run from the repository root::

    python benchmarks/bench_grasp_quality.py [--quick]

Q1 + Q2 + force closure per grasp, for random grasps of 2-4, 5-7 and 8-11 contacts
on a sphere and for tactile contact regions of 50-200 tactels on the iObject's
decagonal shell. The baseline is the way older toolkits do it: the hull of all
primitive wrenches, force closure by a linear program, and Q1 as the smallest
distance from the origin to a facet, one quadratic program per facet
(scipy.optimize SLSQP). For the tactile regions the per-facet programs would take
minutes, so that baseline keeps its Qhull hull of all wrenches and reads Q1
from the facet offsets; the differences are the shared-normal reduction and the
hull builder (:mod:`workbench.grasp.quickhull`).

150-tactel regions: Q1 + Q2 + force closure and all of Q1-Q6 (median and
maximum over several regions), with the hull's time next to Qhull's for the
same wrenches, which shows how fast the machine is at the moment.

Q1 only: :func:`grasp_epsilon_quality` (cutting planes on a subset of the
wrenches) against Q1 read from the whole hull, for tactile regions of 50-200 tactels.

Coverage: 10^5 task wrenches (a smooth random walk, as a haptic recording at
100 Hz would give) for many grasps, at k0; baseline: every task wrench against
every facet (float64). Then 1000 grasps end to end with
:func:`task_coverage_batch`, in one process and split over two worker
processes (:func:`workbench.parallel.parallel_map`).

Run it with ``OPENBLAS_NUM_THREADS=1`` as well as without: the thin products
here gain little from BLAS threads on a shared machine.
"""

from __future__ import annotations

import argparse
import functools
import os
import time

import numpy as np
from scipy.optimize import linprog, minimize
from scipy.spatial import ConvexHull

from workbench.grasp import (
    ContactModel,
    TaskWrenchSet,
    grasp_epsilon_quality,
    grasp_wrench_space,
    k0,
    primitive_wrenches,
    quality_measures,
    task_coverage_batch,
)
from workbench.grasp.quickhull import quickhull
from workbench.grasp.reduction import hull_contacts
from workbench.parallel import parallel_map

MU = 0.4
RADIUS = 0.04


def sphere_grasp(rng, n):
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    tilt = rng.normal(size=(n, 3)) * 0.1
    normals = -u + tilt
    return RADIUS * u, normals / np.linalg.norm(normals, axis=1, keepdims=True)


def shell_region(rng, n_tactels):
    """Pressed tactels of the iObject: 10 faces x (2 columns x 11 rows), 10 mm pitch."""
    apothem = 0.020 / (2 * np.tan(np.pi / 10))
    faces = np.arange(10)
    angle = 2 * np.pi * faces / 10
    out = np.column_stack([np.cos(angle), np.sin(angle), np.zeros(10)])
    along = np.column_stack([-np.sin(angle), np.cos(angle), np.zeros(10)])
    face, row, col = np.meshgrid(faces, np.arange(11), np.arange(2), indexing="ij")
    face, row, col = face.ravel(), row.ravel(), col.ravel()
    points = (
        apothem * out[face]
        + ((col - 0.5) * 0.010)[:, None] * along[face]
        + np.column_stack([np.zeros((len(face), 2)), (row - 5) * 0.010])
    )
    normals = -out[face]
    # a power grasp: the palm and fingers press a contiguous band of faces
    start = rng.integers(10)
    band = np.flatnonzero(((face - start) % 10) < int(np.ceil(n_tactels / 22)))
    pressed = np.sort(rng.choice(band, size=min(n_tactels, len(band)), replace=False))
    return points[pressed], normals[pressed]


def baseline_q1_q2_fc(points, normals, per_facet_qp=True):
    w = primitive_wrenches(points, normals, ContactModel(MU), center_of_mass=np.zeros(3))
    if np.linalg.matrix_rank(w) < 6:
        return 0.0, 0.0, False
    hull = ConvexHull(w)
    lp = linprog(
        np.zeros(len(w)), A_eq=w.T, b_eq=np.zeros(6), bounds=[(1, None)] * len(w), method="highs"
    )
    closure = lp.status == 0
    if not closure:
        return 0.0, hull.volume, False
    if not per_facet_qp:
        return float(np.min(-hull.equations[:, -1])), hull.volume, True
    best = np.inf
    for simplex in hull.simplices:
        v = w[simplex]
        res = minimize(
            lambda b, v=v: np.sum((b @ v) ** 2),
            np.full(len(v), 1 / len(v)),
            jac=lambda b, v=v: 2 * v @ (b @ v),
            method="SLSQP",
            bounds=[(0, 1)] * len(v),
            constraints=[
                {"type": "eq", "fun": lambda b: b.sum() - 1, "jac": lambda b: np.ones_like(b)}
            ],
            options={"ftol": 1e-15, "maxiter": 200},
        )
        best = min(best, float(np.sqrt(res.fun)))
    return best, hull.volume, True


def timed(function, *args, repeat=1, **kwargs):
    """Best of ``repeat`` wall-clock times (the machine is shared) and the result."""
    best = np.inf
    for _ in range(repeat):
        start = time.perf_counter()
        result = function(*args, **kwargs)
        best = min(best, time.perf_counter() - start)
    return best, result


def bench_measures(rng, quick):
    print("Q1 + Q2 + force closure per grasp (mu = 0.4, 8 edges)")
    print(
        f"{'contacts':>10} {'grasps':>6} {'wrenches':>9} {'ours ms':>9} {'baseline ms':>12} "
        f"{'ratio':>7} {'max |dQ1|':>10} {'max |dQ2|/Q2':>13} {'FC agree':>9}"
    )
    groups = [
        ("2-4", (2, 5), 6, True),
        ("5-7", (5, 8), 4, True),
        ("8-11", (8, 12), 3, True),
        ("50-200", (50, 201), 4, False),
    ]
    for label, (lo, hi), count, per_facet in groups:
        count = max(2, count // 2) if quick else count
        ours_t, base_t, dq1, dq2, agree, sizes = [], [], [0.0], [0.0], 0, []
        for _ in range(count):
            n = int(rng.integers(lo, hi))
            p, nrm = shell_region(rng, n) if label == "50-200" else sphere_grasp(rng, n)
            t, hull = timed(
                grasp_wrench_space, p, nrm, ContactModel(MU), center_of_mass=np.zeros(3), repeat=3
            )
            ours = (hull.q1, hull.volume, hull.force_closure)
            b_t, base = timed(baseline_q1_q2_fc, p, nrm, per_facet)
            ours_t.append(t)
            base_t.append(b_t)
            sizes.append(len(hull.points))
            dq1.append(abs(ours[0] - base[0]))
            dq2.append(abs(ours[1] - base[1]) / max(base[1], 1e-300))
            agree += ours[2] == base[2]
        ours_ms, base_ms = 1e3 * np.mean(ours_t), 1e3 * np.mean(base_t)
        print(
            f"{label:>10} {count:>6} {int(np.mean(sizes)):>9} {ours_ms:>9.2f} {base_ms:>12.1f} "
            f"{base_ms / ours_ms:>7.0f} {max(dq1):>10.1e} {max(dq2):>13.1e} "
            f"{agree:>4}/{count}"
        )
    print(
        "  (50-200: baseline = hull of all wrenches without the shared-normal reduction, "
        "Q1 from its facet offsets)"
    )


def bench_region_150(rng, quick):
    """Q1 + Q2 + force closure (target: under 50 ms) and Q1-Q6 of 150-tactel regions."""
    count = 3 if quick else 8
    print(f"150-tactel regions (7 faces), {count} regions, best of 3 runs each:")
    measures, wrench_space, hulls, qhulls = [], [], [], []
    for _ in range(count):
        p, n = shell_region(rng, 150)
        t, q = timed(quality_measures, p, n, ContactModel(MU), center_of_mass=np.zeros(3), repeat=3)
        g_t, space = timed(
            grasp_wrench_space, p, n, ContactModel(MU), center_of_mass=np.zeros(3), repeat=3
        )
        keep = hull_contacts(p, n)
        reduced = primitive_wrenches(p[keep], n[keep], ContactModel(MU), center_of_mass=np.zeros(3))
        centred = reduced - reduced.mean(axis=0)
        h_t, ours = timed(quickhull, centred, repeat=3)
        q_t, hull = timed(ConvexHull, centred, repeat=3)
        assert abs(ours.volume / hull.volume - 1) < 1e-12 and space.q1 == q.q1
        measures.append(t)
        wrench_space.append(g_t)
        hulls.append(h_t)
        qhulls.append(q_t)
    for label, times in [
        ("Q1 + Q2 + force closure (grasp_wrench_space)", wrench_space),
        ("all of Q1-Q6 (quality_measures)", measures),
        ("  of which the hull of the reduced wrenches", hulls),
        ("  the same hull by Qhull", qhulls),
    ]:
        ms = 1e3 * np.array(times)
        print(f"  {label:<46} median {np.median(ms):6.1f} ms, max {np.max(ms):6.1f} ms")
    print(
        f"  hull speed-up over Qhull: median {np.median(np.array(qhulls) / hulls):.1f}; "
        f"{len(keep)} contacts left by the shared-normal reduction ({len(reduced)} wrenches, "
        f"{len(ours.simplices)} simplices); last region Q1 = {q.q1:.4f}, Q2 = {q.q2:.4g}, "
        f"force closure {q.force_closure}"
    )


def bench_region_q1(rng, quick):
    count = 6 if quick else 16
    print(f"Q1 + force closure only, tactile regions of 50-200 tactels ({count} regions)")
    ours_t, base_t, dq1, agree, subset, sizes = [], [], [0.0], 0, [], []
    for _ in range(count):
        p, nrm = shell_region(rng, int(rng.integers(50, 201)))
        b_t, hull = timed(
            grasp_wrench_space, p, nrm, ContactModel(MU), center_of_mass=np.zeros(3), repeat=2
        )
        t, fast = timed(
            grasp_epsilon_quality, p, nrm, ContactModel(MU), center_of_mass=np.zeros(3), repeat=2
        )
        ours_t.append(t)
        base_t.append(b_t)
        dq1.append(abs(fast.q1 - hull.q1))
        agree += fast.force_closure == hull.force_closure
        subset.append(len(fast.subset))
        sizes.append(len(hull.points))
    ours_ms, base_ms = 1e3 * np.mean(ours_t), 1e3 * np.mean(base_t)
    print(
        f"  cutting planes {ours_ms:.1f} ms (max {1e3 * np.max(ours_t):.1f}), whole hull "
        f"{base_ms:.1f} ms, ratio {base_ms / ours_ms:.1f}; {np.mean(subset):.0f} of "
        f"{np.mean(sizes):.0f} wrenches hulled; max |dQ1| {max(dq1):.1e}; FC agree "
        f"{agree}/{count}; 1300 frames: {1.3 * ours_ms:.1f} s"
    )


def task_walk(rng, count):
    steps = rng.normal(size=(count, 6)) * 0.1
    walk = np.empty((count, 6))
    state = np.zeros(6)
    for i in range(count):
        state = 0.995 * state + steps[i]
        walk[i] = state
    return walk


def force_closure_hulls(rng, count):
    hulls = []
    while len(hulls) < count:
        p, nrm = sphere_grasp(rng, int(rng.integers(3, 5)))
        hull = grasp_wrench_space(p, nrm, ContactModel(1.0), center_of_mass=np.zeros(3))
        if hull.force_closure:
            hulls.append(hull)
    return hulls


def coverage_of(hulls, tasks, scale):
    """Worker: coverage of ``tasks`` for some grasps."""
    return task_coverage_batch(hulls, tasks, scale)


def bench_coverage(rng, quick):
    count = 100_000
    tasks = task_walk(rng, count)
    hulls = force_closure_hulls(rng, 10 if quick else 40)
    for h in hulls:
        _ = h.normals  # facets are shared by every query; not part of the coverage time
    scale = k0(tasks)
    build, shared = timed(TaskWrenchSet, tasks)
    ours_t, base_t, gaps = [], [], []
    for h in hulls:  # interleaved, best of two, so that load on the machine hits both alike
        t, ours = timed(shared.coverage, h, scale, repeat=2)
        b_t, inside = timed(h.contains, tasks, scale, repeat=2)
        base = float(np.mean(inside))
        ours_t.append(t)
        base_t.append(b_t)
        gaps.append(abs(ours - base))
    ours_ms, base_ms = 1e3 * np.mean(ours_t), 1e3 * np.mean(base_t)
    facets = np.mean([len(h.normals) for h in hulls])
    print(
        f"Coverage of {count} task wrenches at k0 = {scale:.2f} ({len(hulls)} Barrett-like "
        f"grasps, 3-4 contacts, mu = 1, {facets:.0f} facets on average)"
    )
    print(
        f"  ours {ours_ms:.1f} ms/grasp (+ {1e3 * build:.0f} ms once), baseline "
        f"{base_ms:.1f} ms/grasp, ratio {base_ms / ours_ms:.1f}, max |dQ| {max(gaps):.1e}"
    )
    grasps = force_closure_hulls(rng, 200 if quick else 1000)
    start, cpu = time.perf_counter(), time.process_time()
    single = task_coverage_batch(grasps, shared, scale)
    one, cpu = time.perf_counter() - start, time.process_time() - cpu
    halves = [grasps[0::2], grasps[1::2]]
    start = time.perf_counter()
    split = parallel_map(
        functools.partial(coverage_of, tasks=shared, scale=scale), halves, n_jobs=2, desc="coverage"
    )
    two = time.perf_counter() - start
    same = np.array_equal(np.concatenate(split), np.concatenate([single[0::2], single[1::2]]))
    print(
        f"  {len(grasps)} grasps x {count} task wrenches (hulls built beforehand): "
        f"{one:.1f} s in one process ({cpu:.1f} s CPU), {two:.1f} s in two worker processes "
        f"(including their start and the transfer of hulls and task set), identical {same}"
    )


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer grasps")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    print(f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}")
    bench_measures(rng, args.quick)
    bench_region_150(rng, args.quick)
    bench_region_q1(rng, args.quick)
    bench_coverage(rng, args.quick)


if __name__ == "__main__":
    main()
