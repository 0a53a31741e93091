"""Hausdorff distance matrices against a loop of scipy's directed_hausdorff and against the arithmetic floor.

Run from the repository root::

    python benchmarks/bench_hausdorff.py                       # every data kind, 3 repeats
    python benchmarks/bench_hausdorff.py --glove PATH          # glove-default made elsewhere
    python benchmarks/bench_hausdorff.py --neighbors 10000     # also 10,000 against 10,000 neighbours

For every kind of data it prints the data, the number of pairs of sets, and the median over the
repeats of three computations run side by side on one BLAS thread: the loop of
``scipy.spatial.distance.directed_hausdorff`` (both directions, every distinct pair), our
``pairwise_hausdorff``, and the floor of a BLAS-blocked computation, which needs every point-to-point
squared distance: for all pairs of blocks of about 1024 points of whole sets,
``‖x‖² + ‖y‖² - 2 X Yᵀ`` as one matrix product of the augmented points
``[x, ‖x‖², 1] · [-2y, 1, ‖y‖²]ᵀ`` (cheaper than the product and two broadcast additions), with no
reduction. ``pairwise_hausdorff`` scans with early breaks instead, so it may take less than the
floor. The kinds:

(a) the recognition study's trajectories of ``glove-default`` (read by the study's own
    ``_trajectory``), raw (14 sensors) and in the study's LPP embedding (3-D, which the classifier
    gives the Hausdorff distance), all against all and held-out against the rest;
(b) 270 short multivariate trajectories of 7-29 samples of 12 values (random smooth curves, the
    shape of the UEA JapaneseVowels recordings);
(c) 120 random 3-D point sets of 150-250 points, uniform in a cube and in four clusters;
(d) another lab's layout: 150 CyberGlove-like trajectories of 22 joint angles (rad), 80-200 samples.

``--neighbors N`` times ``hausdorff_neighbors`` (k = 5, two threads) for N synthetic glove-like
trajectories of 50-150 samples of 14 sensors (``bench_recognition.synthetic_glove``) against N
others, and prints the share of pairs scanned (exactly, or until they exceed a k-th distance).
"""

from __future__ import annotations

import argparse
import os
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from bench_recognition import synthetic_glove
from scipy.spatial.distance import directed_hausdorff as scipy_directed_hausdorff
from threadpoolctl import threadpool_limits

import workbench.recognition.hausdorff as hausdorff
from workbench.data.dataset import Dataset
from workbench.recognition import hausdorff_neighbors, pairwise_hausdorff, pool_trajectories
from workbench.report.study import load_study_module

REPEATS = 3
# points per block of the floor's products: one product of two blocks stays within a core's cache
BLOCK_POINTS = 1024


def scipy_loop(xs: list[np.ndarray], ys: list[np.ndarray] | None) -> np.ndarray:
    """The symmetric Hausdorff matrix from scipy's directed distance, each distinct pair once."""
    same = ys is None
    ys = xs if same else ys
    out = np.zeros((len(xs), len(ys)))
    for i, a in enumerate(xs):
        for j in range(i + 1 if same else 0, len(ys)):
            b = ys[j]
            out[i, j] = max(scipy_directed_hausdorff(a, b)[0], scipy_directed_hausdorff(b, a)[0])
            if same:
                out[j, i] = out[i, j]
    return out


def augmented_blocks(points: np.ndarray, starts: np.ndarray, origin: np.ndarray) -> list:
    """``[x, ‖x‖², 1]`` and ``[-2x, 1, ‖x‖²]`` of the centred points, in blocks of whole sets of
    about ``BLOCK_POINTS`` points."""
    centred = points - origin
    squares = np.einsum("ij,ij->i", centred, centred)[:, None]
    ones = np.ones_like(squares)
    left = np.hstack([centred, squares, ones])
    right = np.hstack([-2.0 * centred, ones, squares])
    boundaries = np.arange(0, len(points), BLOCK_POINTS)
    cuts = np.unique(starts[np.searchsorted(starts, boundaries, side="right") - 1])
    edges = np.append(cuts, len(points))
    return [(left[a:b], right[a:b]) for a, b in zip(edges[:-1], edges[1:])]


def products_floor(xs: list[np.ndarray], ys: list[np.ndarray] | None) -> None:
    """The squared-distance products of all pairs of blocks (each unordered pair once for a set
    against itself), without any reduction: what a BLAS-blocked computation cannot do without."""
    same = ys is None
    pool_x = pool_trajectories(xs)
    pool_y = pool_x if same else pool_trajectories(ys)
    origin = np.concatenate([pool_x.points, pool_y.points]).mean(axis=0)
    x = augmented_blocks(pool_x.points, pool_x.starts, origin)
    y = x if same else augmented_blocks(pool_y.points, pool_y.starts, origin)
    for row, (left, _) in enumerate(x):
        for _, right in y[row if same else 0 :]:
            left @ right.T


def side_by_side(label: str, xs: list[np.ndarray], ys: list[np.ndarray] | None = None) -> None:
    """Print the median times of the scipy loop, ours and the floor, run in turn ``REPEATS`` times."""
    lengths = np.array([len(x) for x in xs + (ys or [])])
    n_pairs = len(xs) * (len(xs) - 1) // 2 if ys is None else len(xs) * len(ys)
    runs: dict[str, list[float]] = {"scipy": [], "ours": [], "floor": []}
    steps: dict[str, Callable[[], object]] = {
        "scipy": lambda: scipy_loop(xs, ys),
        "ours": lambda: pairwise_hausdorff(xs, ys),
        "floor": lambda: products_floor(xs, ys),
    }
    results = {}
    with threadpool_limits(1):
        for _ in range(REPEATS):
            for name, step in steps.items():
                start = time.perf_counter()
                results[name] = step()
                runs[name].append(time.perf_counter() - start)
    scipy_s, ours_s, floor_s = (float(np.median(runs[name])) for name in steps)
    shape = f"{len(xs)}" if ys is None else f"{len(xs)} x {len(ys)}"
    print(
        f"{label}: {shape} sets of {lengths.min()}-{lengths.max()} x {xs[0].shape[1]}, "
        f"{n_pairs} pairs\n"
        f"  scipy loop {scipy_s:8.3f} s  ours {ours_s:7.3f} s  ratio {scipy_s / ours_s:6.1f}x  "
        f"floor {floor_s:7.3f} s  ours/floor {ours_s / floor_s:5.2f}  "
        f"identical: {np.array_equal(results['scipy'], results['ours'])}"
    )


def glove_trajectories(path: Path, n: int) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """``n`` trajectories of the glove dataset at ``path`` as the study reads them, raw and embedded
    by the study's trajectory classifier (fitted on all of them)."""
    study = load_study_module("grasp_recognition", Path(__file__).resolve().parents[1])
    dataset = Dataset.open(path)
    catalog = dataset.catalog.reset_index(drop=True)
    rows = np.linspace(0, len(catalog) - 1, min(n, len(catalog))).astype(int)
    raw = [study._trajectory(dataset.read(catalog.recording_id[i]))[0] for i in rows]
    params = {name: parameter.default for name, parameter in study.PARAMETERS.items()}
    model = study.estimators(params, 0)["trajectory"].fit(raw, catalog.grasp_type[rows])
    return raw, model.embed(raw)


def short_multivariate(rng: np.random.Generator, n: int = 270) -> list[np.ndarray]:
    """Smooth random curves of 7-29 samples of 12 values (cumulated normal steps, smoothed)."""
    out = []
    for _ in range(n):
        steps = rng.normal(0.0, 0.3, size=(int(rng.integers(7, 30)), 12))
        out.append(np.cumsum(steps, axis=0) + rng.normal(0.0, 1.0, size=12))
    return out


def point_sets(rng: np.random.Generator, clustered: bool, n: int = 120) -> list[np.ndarray]:
    """3-D point sets of 150-250 points: uniform in the unit cube, or in four Gaussian clusters."""
    out = []
    for _ in range(n):
        size = int(rng.integers(150, 251))
        if clustered:
            centres = rng.uniform(0.0, 1.0, size=(4, 3))
            out.append(centres[rng.integers(4, size=size)] + rng.normal(0.0, 0.05, size=(size, 3)))
        else:
            out.append(rng.uniform(0.0, 1.0, size=(size, 3)))
    return out


def cyberglove(rng: np.random.Generator, n: int = 150) -> list[np.ndarray]:
    """22 joint angles (rad) closing from a flat hand to one of 8 grasp postures, 80-200 samples."""
    finals = rng.uniform(0.1, 1.4, size=(8, 22))
    out = []
    for grasp in rng.integers(8, size=n):
        tau = np.linspace(0.0, 1.0, int(rng.integers(80, 201)))[:, None]
        closing = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
        final = finals[grasp] + rng.normal(0.0, 0.05, size=22)
        out.append(closing * final + rng.normal(0.0, 0.01, size=(len(tau), 22)))
    return out


def bench_neighbors(n: int, n_jobs: int) -> None:
    """``hausdorff_neighbors`` of ``n`` glove-like trajectories against ``n`` others."""
    trajectories = synthetic_glove(2 * n, seed=3, lengths=(50, 150))[0]
    queries, references = trajectories[:n], trajectories[n:]
    measured = [0]
    exact = hausdorff.pair_squares

    def counting(*args, **kwargs):
        out = exact(*args, **kwargs)
        measured[0] += out.size
        return out

    hausdorff.pair_squares = counting
    try:
        with threadpool_limits(1):
            start = time.perf_counter()
            hausdorff_neighbors(queries, references, 5, n_jobs=n_jobs)
            elapsed = time.perf_counter() - start
    finally:
        hausdorff.pair_squares = exact
    print(
        f"hausdorff_neighbors: {n} x {n} glove-like trajectories (50-150 samples x 14 sensors), "
        f"k = 5, n_jobs={n_jobs}: {elapsed:.1f} s, pairs scanned "
        f"{measured[0]} ({measured[0] / n / n:.2%})"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--glove", type=Path, default=Path("datasets/glove-default"))
    parser.add_argument("--glove-trajectories", type=int, default=150)
    parser.add_argument("--neighbors", type=int, default=0, help="N of the N x N neighbour search")
    parser.add_argument("--n-jobs", type=int, default=2)
    args = parser.parse_args()
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores; medians of {REPEATS}")
    rng = np.random.default_rng(0)
    raw, embedded = glove_trajectories(args.glove, args.glove_trajectories)
    held_out = len(raw) // 5
    side_by_side(f"(a) {args.glove.name}, raw sensors", raw)
    side_by_side(f"(a) {args.glove.name}, LPP embedding", embedded)
    side_by_side(
        f"(a) {args.glove.name}, LPP, held-out against the rest",
        embedded[:held_out],
        embedded[held_out:],
    )
    side_by_side("(b) short multivariate trajectories", short_multivariate(rng))
    side_by_side("(c) uniform 3-D point sets", point_sets(rng, clustered=False))
    side_by_side("(c) clustered 3-D point sets", point_sets(rng, clustered=True))
    side_by_side("(d) CyberGlove-like, 22 joint angles", cyberglove(rng))
    if args.neighbors:
        bench_neighbors(args.neighbors, args.n_jobs)
    print(f"load average {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
