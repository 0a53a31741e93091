"""Speed of the geometry hot paths against straightforward baselines, side by side.

Run: ``python benchmarks/bench_geometry.py [--quick]``

* ``relative_pose`` over a mocap-length series (vectorised, NaN-aware) versus a
  per-sample loop over scipy ``RigidTransform`` objects (timed on a tenth of
  the samples and scaled up, to keep the run short);
* ``TactileLayout.to_grid`` on a 300 frames/s tactile recording versus filling
  the grid tactel by tactel;
* ``Superquadric.inside_outside`` (overflow-safe scaling) versus evaluating
  Eq. 3 directly;
* ``dq_compose`` through scipy's dual quaternions versus the closed-form
  4-value product.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np
from scipy.spatial.transform import RigidTransform, Rotation

from workbench.geometry import (
    Superquadric,
    dq_compose,
    dq_from_planar,
    iobject_layout,
    relative_pose,
)


def best_of(function: Callable[[], object], repeats: int) -> float:
    """Best wall time of ``repeats`` calls, s."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def report(label: str, fast: float, baseline: float, n: int, unit: str) -> None:
    print(
        f"{label:<38} {n:>9} {unit:<8} workbench {fast * 1e3:9.2f} ms   baseline {baseline * 1e3:9.2f} ms"
        f"   speed-up x{baseline / fast:8.2f}"
    )


def bench_relative_pose(n: int, repeats: int) -> None:
    rng = np.random.default_rng(0)
    pa, pb = rng.normal(size=(2, n, 3))
    qa, qb = (Rotation.random(n, rng=rng).as_quat() for _ in range(2))
    pa[::50] = np.nan  # occluded samples

    n_loop = max(n // 10, 1)

    def loop() -> None:
        for i in range(n_loop):
            if np.isfinite(pa[i]).all():
                tb = RigidTransform.from_components(pb[i], Rotation.from_quat(qb[i]))
                ta = RigidTransform.from_components(pa[i], Rotation.from_quat(qa[i]))
                (tb.inv() * ta).as_components()

    baseline = best_of(loop, 1) * n / n_loop  # the loop runs on a tenth of the samples, scaled up
    report(
        "relative_pose (baseline x10 of n/10)",
        best_of(lambda: relative_pose(pa, qa, pb, qb), repeats),
        baseline,
        n,
        "samples",
    )


def bench_to_grid(n_frames: int, repeats: int) -> None:
    layout = iobject_layout()
    values = np.random.default_rng(1).random((n_frames, layout.n_tactels))
    rows, cols = layout.table["row"].to_numpy(), layout.table["col"].to_numpy()

    def loop() -> None:
        grid = np.full((n_frames,) + layout.grid_shape, np.nan)
        for k in range(layout.n_tactels):
            grid[:, rows[k], cols[k]] = values[:, k]

    report(
        "TactileLayout.to_grid",
        best_of(lambda: layout.to_grid(values), repeats),
        best_of(loop, repeats),
        n_frames,
        "frames",
    )


def bench_inside_outside(n: int, repeats: int) -> None:
    shape = Superquadric([0.03, 0.02, 0.05], 0.4, 0.8)
    points = np.random.default_rng(2).normal(scale=0.05, size=(n, 3))
    a, b1, b2 = shape.semi_axes, shape.beta1, shape.beta2

    def direct() -> np.ndarray:
        s = np.abs(points) / a
        return (s[:, 0] ** (2 / b2) + s[:, 1] ** (2 / b2)) ** (b2 / b1) + s[:, 2] ** (2 / b1)

    np.testing.assert_allclose(shape.inside_outside(points), direct(), rtol=1e-9)
    report(
        "Superquadric.inside_outside",
        best_of(lambda: shape.inside_outside(points), repeats),
        best_of(direct, repeats),
        n,
        "points",
    )


def bench_dq_compose(n: int, repeats: int) -> None:
    rng = np.random.default_rng(3)
    first = dq_from_planar(*rng.normal(size=(3, n)))
    second = dq_from_planar(*rng.normal(size=(3, n)))

    def closed_form() -> np.ndarray:
        a1, a2, a3, a4 = first.T
        b1, b2, b3, b4 = second.T
        return np.column_stack(
            [
                a1 * b1 - a2 * b2,
                a1 * b2 + a2 * b1,
                a1 * b3 - a2 * b4 + b1 * a3 + b2 * a4,
                a1 * b4 + a2 * b3 + b1 * a4 - b2 * a3,
            ]
        )

    expected = closed_form()
    expected *= np.where(expected[:, :1] < 0, -1.0, 1.0)
    np.testing.assert_allclose(dq_compose(first, second), expected, atol=1e-12)
    report(
        "dq_compose",
        best_of(lambda: dq_compose(first, second), repeats),
        best_of(closed_form, repeats),
        n,
        "poses",
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="smaller inputs")
    quick = parser.parse_args().quick
    scale, repeats = (0.1, 3) if quick else (1.0, 5)
    bench_relative_pose(int(20_000 * scale), repeats)
    bench_to_grid(int(30_000 * scale), repeats)  # 100 s of tactile frames at 300 frames/s
    bench_inside_outside(int(1_000_000 * scale), repeats)
    bench_dq_compose(int(100_000 * scale), repeats)


if __name__ == "__main__":
    main()
