"""Grasps under planar object pose uncertainty, by sampling dynamic simulations (paper 002).

A grasp is described as in paper 002 Sec. 4: grasp type (here: which fingers
close), preshape (spread and initial motor values), the grasp pose in the
object frame and the approach direction (the palm normal, the wrist's ``z``
axis); the start pose lies ``approach_distance_m`` behind the grasp pose.
Pose errors ``(x, y, phi)`` of the object on the table are drawn from a
:class:`~workbench.geometry.PlanarPoseDistribution` (planar dual quaternions,
Sec. 3.2); for each sample the hand, planned for the nominal pose, approaches,
closes and lifts while the object is where the sample puts it. Per sample:

* ``q1`` and ``force_closure`` of the contacts after closing (Eq. 9),
* ``skewness`` of the palm normal against the object's principal axis of
  least inertia (Eq. 10), NaN where that axis is not unique
  (:func:`least_inertia_axis`: the sphere, or a body whose two smallest
  moments are equal),
* the pose deviation of the object in the hand between the end of the
  approach and the end of the lift and its scores (Eq. 11-12),
* ``lifted``: the object rose with the hand.

A sample succeeds when all three measures meet their thresholds
(:class:`Thresholds`; the paper leaves them to experiment); an undefined
skewness does not fail a sample. :meth:`UncertaintyResult.summary` gives the
rates with Wilson score intervals (:func:`workbench.stats.wilson_rate`). Samples run
through :func:`workbench.parallel.parallel_map`, one pybullet client per
sample, and are repeatable for a seed.

References
----------
.. [1] Paper 002, Sec. 3.2 (pose uncertainty), 3.3 (Eq. 9-12), 4 (simulation).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import partial
from typing import Any

import numpy as np
import pandas as pd
from scipy.spatial.transform import Rotation

from workbench.geometry import PlanarPoseDistribution, dq_to_planar
from workbench.grasp import pose_deviation, pose_deviation_score, skewness
from workbench.parallel import parallel_map
from workbench.sim.dynamics import DynamicsSettings, DynamicWorld
from workbench.sim.hand_spec import BARRETT_BH8, HandSpec
from workbench.sim.scoring import QualitySettings, grasp_quality
from workbench.sim.trace import SimulationTrace
from workbench.sim.world import SimObject
from workbench.stats import wilson_rate

__all__ = [
    "DynamicGrasp",
    "Thresholds",
    "UncertaintyResult",
    "least_inertia_axis",
    "object_skewness",
    "planar_pose",
    "pose_uncertainty",
    "pose_uncertainty_sweep",
    "simulate_grasp",
]


@dataclass(frozen=True)
class DynamicGrasp:
    """A grasp to execute (paper 002 Sec. 4 descriptors).

    Parameters
    ----------
    wrist
        ``(4, 4)`` grasp pose of the wrist in the object frame; its ``z``
        axis is the approach direction.
    spread
        Spread preshape, rad.
    preshape
        Initial motor value per finger, rad (missing: open).
    closing
        Fingers closed during execution (default: all).
    """

    wrist: np.ndarray
    spread: float = 0.0
    preshape: Mapping[str, float] = field(default_factory=dict)
    closing: tuple[str, ...] | None = None

    def fingers(self, hand: HandSpec) -> tuple[str, ...]:
        """The fingers that close."""
        return self.closing if self.closing is not None else hand.finger_names


@dataclass(frozen=True)
class Thresholds:
    """Success thresholds of a sample (all must hold).

    Paper 002 leaves the values to experiment; the defaults accept Q1 of at
    least 0.05, a hand within 22.5 degrees of the object's axes, and an object
    that moved less than 25 mm and 22.5 degrees in the hand.

    Parameters
    ----------
    q1_min
        Smallest acceptable Q1 (epsilon) after closing (``varrho`` of paper 002 Sec. 3.3).
    skewness_max
        Largest acceptable skewness, rad; an undefined (NaN) skewness is accepted.
    moment_rtol
        Principal moments closer than this fraction of the largest one count as
        equal (:func:`least_inertia_axis`). The meshed primitives here give
        equal moments to about 1e-15 and distinct ones at least 20 % apart, so
        1 % separates them with room for coarser meshes; a body within 1 % of
        isotropy has an axis that mesh or density errors of that size could turn
        anywhere.
    score_min
        Smallest acceptable position and orientation scores (Eq. 11).
    position_limit_m, orientation_limit
        ``Delta`` of Eq. 11 for position (m) and orientation (rad).
    """

    q1_min: float = 0.05
    skewness_max: float = np.pi / 8
    moment_rtol: float = 0.01
    score_min: float = 0.5
    position_limit_m: float = 0.05
    orientation_limit: float = np.pi / 4

    def skewness_ok(self, value: float) -> bool:
        """Whether a skewness meets :attr:`skewness_max`; an undefined (NaN) skewness does not fail."""
        return bool(np.isnan(value) or value <= self.skewness_max)


def least_inertia_axis(obj: SimObject, rtol: float = Thresholds.moment_rtol) -> np.ndarray | None:
    """The principal axis of least inertia, the ``u`` of paper 002 Eq. 10, where it is unique.

    The axis is unique when the smallest principal moment lies more than
    ``rtol`` times the largest below the middle one. It is not for an isotropic
    body (a sphere: any axis is principal) nor for a body whose two smallest
    moments are equal (a flat disc, or a box ``a x b x b`` with ``a < b``:
    any axis in a plane). A body whose two largest moments are equal (a
    cylinder or a box ``a x a x b`` with ``a < b``: axially symmetric and
    elongated) has its symmetry axis as the unique axis of least inertia.

    Parameters
    ----------
    obj
        The object (its ``principal_inertia`` and ``principal_axes``).
    rtol
        Relative tolerance on the moments (:attr:`Thresholds.moment_rtol`).

    Returns
    -------
    numpy.ndarray or None
        Unit axis in the object frame (sign arbitrary), None where not unique.
    """
    order = np.argsort(obj.principal_inertia)
    smallest, middle, largest = np.asarray(obj.principal_inertia)[order]
    if middle - smallest <= rtol * largest:
        return None
    return np.asarray(obj.principal_axes)[order[0]]


def object_skewness(obj: SimObject, palm_normal, rtol: float = Thresholds.moment_rtol) -> float:
    """Skewness (paper 002 Eq. 10) of a palm normal given in the object frame; NaN where undefined.

    Parameters
    ----------
    obj
        The object.
    palm_normal
        ``(3,)`` palm normal in the object frame.
    rtol
        As for :func:`least_inertia_axis`.

    Returns
    -------
    float
        Radians in ``[0, pi/4]``, NaN when the object has no unique axis of least
        inertia (:func:`least_inertia_axis`).
    """
    axis = least_inertia_axis(obj, rtol)
    return float("nan") if axis is None else float(skewness(palm_normal, axis))


def planar_pose(x: float, y: float, phi: float) -> np.ndarray:
    """4 x 4 transform of the planar motion: rotation ``phi`` about ``z``, then translation ``(x, y, 0)``."""
    out = np.eye(4)
    out[:3, :3] = Rotation.from_euler("z", phi).as_matrix()
    out[:2, 3] = (x, y)
    return out


def _linear_path(start: np.ndarray, displacement: np.ndarray, steps: int):
    """Hand targets moving ``start`` by ``displacement`` in ``steps`` equal steps (orientation kept)."""

    def pose(k: int) -> np.ndarray:
        out = start.copy()
        out[:3, 3] = start[:3, 3] + (k + 1) / steps * displacement
        return out

    return pose


def _relative(world: DynamicWorld) -> tuple[np.ndarray, np.ndarray]:
    hand_object = np.linalg.inv(world.hand.pose()) @ world.object.pose()
    return hand_object[:3, 3].copy(), Rotation.from_matrix(hand_object[:3, :3]).as_quat()


def simulate_grasp(
    error,
    *,
    hand: HandSpec,
    obj: SimObject,
    grasp: DynamicGrasp,
    settings: DynamicsSettings = DynamicsSettings(),
    quality: QualitySettings = QualitySettings(),
    thresholds: Thresholds = Thresholds(),
    recorder: Callable[[float, DynamicWorld], None] | None = None,
) -> dict:
    """One dynamic simulation of a grasp with the object displaced by a planar pose error.

    Parameters
    ----------
    error
        ``(x, y, phi)`` pose error of the object on the table (m, m, rad).
    hand, obj, grasp
        Hand, object and grasp (planned for the nominal pose).
    settings, quality, thresholds
        Simulation, quality and success parameters; hand, object and table
        share the friction coefficient ``quality.contact.mu``.
    recorder
        Optional ``recorder(time_s, world)`` called every few steps
        (:class:`~workbench.sim.dynamics.DynamicWorld`).

    Returns
    -------
    dict
        ``x_m, y_m, phi_rad, q1, force_closure, n_contacts, skewness,
        delta_p_m, delta_o_rad, score_p, score_o, lifted, success``; ``skewness``
        is NaN where the object has no unique axis of least inertia (:func:`object_skewness`).
    """
    x, y, phi = map(float, error)
    with DynamicWorld(hand, obj, settings, friction=quality.contact.mu, recorder=recorder) as world:
        nominal = world.resting_pose()
        world.object.set_pose(planar_pose(x, y, phi) @ nominal)
        grasp_pose = nominal @ grasp.wrist
        approach = grasp_pose[:3, 2]
        start = grasp_pose.copy()
        start[:3, 3] -= settings.approach_distance_m * approach
        fingers = grasp.fingers(hand)
        lo = hand.theta_limits[0]
        driver = world.driver(
            {f: grasp.preshape.get(f, lo) for f in hand.finger_names}, grasp.spread
        )
        world.place_hand(start)
        world.run(settings.steps(0.05), driver)

        n = settings.steps(settings.approach_distance_m / settings.approach_speed_m_s)
        world.run(n, driver, _linear_path(start, settings.approach_distance_m * approach, n))
        reference = _relative(world)

        driver.goal.update({f: hand.theta_limits[1] for f in fingers})
        world.run(world.closing_steps(grasp.preshape, fingers), driver)
        points, normals = world.contacts_in_object()
        q1, _, closure = grasp_quality(points, normals, obj, quality)
        world_object = world.object.pose()
        palm = world_object[:3, :3].T @ world.hand.pose()[:3, 2]
        skew = object_skewness(obj, palm, thresholds.moment_rtol)
        height = world_object[2, 3]

        m = settings.steps(settings.lift_height_m / settings.lift_speed_m_s)
        world.run(
            m,
            driver,
            _linear_path(world.hand.pose(), np.array([0.0, 0.0, settings.lift_height_m]), m),
        )
        world.run(settings.steps(settings.hold_s), driver)
        final = _relative(world)
        lifted = bool(world.object.pose()[2, 3] - height > 0.5 * settings.lift_height_m)

    delta_p, delta_o = pose_deviation(final[0], final[1], reference[0], reference[1])
    score_p, score_o = pose_deviation_score(
        final[0],
        final[1],
        reference[0],
        reference[1],
        position_limit=thresholds.position_limit_m,
        orientation_limit=thresholds.orientation_limit,
    )
    score_p, score_o = float(score_p[0]), float(score_o[0])
    success = bool(
        closure
        and q1 >= thresholds.q1_min
        and thresholds.skewness_ok(skew)
        and min(score_p, score_o) >= thresholds.score_min
        and lifted
    )
    return {
        "x_m": x,
        "y_m": y,
        "phi_rad": phi,
        "q1": q1,
        "force_closure": closure,
        "n_contacts": len(points),
        "skewness": skew,
        "delta_p_m": float(delta_p[0]),
        "delta_o_rad": float(delta_o[0]),
        "score_p": score_p,
        "score_o": score_o,
        "lifted": lifted,
        "success": success,
    }


@dataclass(frozen=True)
class UncertaintyResult:
    """Samples of one grasp under pose uncertainty.

    Attributes
    ----------
    samples
        One row per sample (:func:`simulate_grasp` columns).
    traces
        Traces of the first samples, in sample order (``n_traced`` of
        :func:`pose_uncertainty_sweep`; empty by default).
    """

    samples: pd.DataFrame
    traces: tuple[SimulationTrace, ...] = ()

    def summary(self, confidence: float = 0.95) -> pd.Series:
        """Probability of force closure, mean Q1, mean skewness, mean scores, lift and success rates.

        The probability of force closure and the lift and success rates come
        with their Wilson score intervals (``<rate>_low``, ``<rate>_high``,
        :func:`~workbench.stats.wilson_rate`); the mean skewness is over the samples where it is
        defined (NaN for an object without a unique axis of least inertia).
        """
        s = self.samples

        def rate(column: str, name: str) -> dict[str, float]:
            value, low, high = wilson_rate(s[column], confidence)
            return {name: value, f"{name}_low": low, f"{name}_high": high}

        return pd.Series(
            {
                "n_samples": len(s),
                **rate("force_closure", "p_force_closure"),
                "mean_q1": s["q1"].mean(),
                "mean_skewness": s["skewness"].mean(),
                "mean_score_p": s["score_p"].mean(),
                "mean_score_o": s["score_o"].mean(),
                **rate("lifted", "lift_rate"),
                **rate("success", "success_rate"),
            }
        )


#: Columns of the sample table, in the order of :func:`simulate_grasp`'s record.
SAMPLE_COLUMNS = (
    "x_m",
    "y_m",
    "phi_rad",
    "q1",
    "force_closure",
    "n_contacts",
    "skewness",
    "delta_p_m",
    "delta_o_rad",
    "score_p",
    "score_o",
    "lifted",
    "success",
)


def _simulate_item(
    item: tuple[SimObject, DynamicGrasp, tuple[float, float, float], bool], **kwargs: Any
) -> tuple[dict, SimulationTrace | None]:
    obj, grasp, error, traced = item
    trace = SimulationTrace() if traced else None
    return simulate_grasp(error, obj=obj, grasp=grasp, recorder=trace, **kwargs), trace


def pose_uncertainty_sweep(
    trials: Sequence[tuple[SimObject, DynamicGrasp]],
    distribution: PlanarPoseDistribution,
    n_samples: int,
    *,
    seeds: Sequence[int | np.random.Generator | None],
    hand: HandSpec = BARRETT_BH8,
    settings: DynamicsSettings = DynamicsSettings(),
    quality: QualitySettings = QualitySettings(),
    thresholds: Thresholds = Thresholds(),
    costs: Sequence[float] | None = None,
    n_traced: int = 0,
    n_jobs: int | None = 1,
    scheduler: str | None = None,
) -> list[UncertaintyResult]:
    """Simulate several grasps, each under ``n_samples`` pose errors, in one parallel map.

    Every sample of every grasp is one work item, so no worker waits for the
    last samples of one grasp before the next grasp starts; each grasp's
    samples are those :func:`pose_uncertainty` draws from its own seed.

    Parameters
    ----------
    trials
        ``(object, grasp)`` pairs, each grasp planned for its object's nominal pose.
    distribution, n_samples
        Planar pose error distribution (paper 002 Sec. 3.2) and samples per grasp.
    seeds
        One seed or generator of the pose errors per trial.
    hand, settings, quality, thresholds
        As for :func:`simulate_grasp`.
    costs
        Estimated cost of one sample of each trial (e.g. the object's faces), passed to
        :func:`~workbench.parallel.parallel_map`; the results do not depend on it.
    n_traced
        Samples of each trial (the first ones, at most ``n_samples``) simulated with a
        :class:`~workbench.sim.trace.SimulationTrace`, kept in
        :attr:`UncertaintyResult.traces`, to be drawn without simulating them again.
    n_jobs, scheduler
        Passed to :func:`~workbench.parallel.parallel_map` (one item per sample).

    Returns
    -------
    list of UncertaintyResult
        One per trial, in trial order.
    """
    n = int(n_samples)
    if n != n_samples or n < 1:
        raise ValueError(f"n_samples must be a positive integer, got {n_samples!r}")
    if int(n_traced) != n_traced or n_traced < 0:
        raise ValueError(f"n_traced must be a non-negative integer, got {n_traced!r}")
    if len(seeds) != len(trials):
        raise ValueError(
            f"seeds must give one seed per trial: {len(seeds)} for {len(trials)} trials"
        )
    if costs is not None and len(costs) != len(trials):
        raise ValueError(
            f"costs must give one value per trial: {len(costs)} for {len(trials)} trials"
        )
    items, item_costs = [], []
    for k, ((obj, grasp), seed) in enumerate(zip(trials, seeds)):
        x, y, phi = dq_to_planar(distribution.sample(n, seed))
        errors = list(zip(x.tolist(), y.tolist(), phi.tolist()))
        items += [(obj, grasp, error, i < n_traced) for i, error in enumerate(errors)]
        item_costs += [1.0 if costs is None else costs[k]] * len(errors)
    work = partial(
        _simulate_item, hand=hand, settings=settings, quality=quality, thresholds=thresholds
    )
    done = parallel_map(
        work,
        items,
        n_jobs=n_jobs,
        scheduler=scheduler,
        desc="pose uncertainty",
        costs=item_costs,
    )
    out = []
    for k in range(len(trials)):
        rows = [row for row, _ in done[k * n : (k + 1) * n]]
        traces = tuple(trace for _, trace in done[k * n : (k + 1) * n] if trace is not None)
        frame = pd.DataFrame(rows, columns=list(SAMPLE_COLUMNS))
        frame.index.name = "sample"
        out.append(UncertaintyResult(frame, traces))
    return out


def pose_uncertainty(
    obj: SimObject,
    grasp: DynamicGrasp,
    distribution: PlanarPoseDistribution,
    n_samples: int,
    *,
    seed: int | np.random.Generator | None,
    hand: HandSpec = BARRETT_BH8,
    settings: DynamicsSettings = DynamicsSettings(),
    quality: QualitySettings = QualitySettings(),
    thresholds: Thresholds = Thresholds(),
    n_jobs: int | None = 1,
    scheduler: str | None = None,
) -> UncertaintyResult:
    """Simulate a grasp under ``n_samples`` pose errors drawn from ``distribution``.

    Parameters
    ----------
    obj, grasp
        The object and the grasp planned for its nominal pose.
    distribution
        Planar pose error distribution (dual quaternions, paper 002 Sec. 3.2).
    n_samples
        Number of samples.
    seed
        Seed or generator of the pose errors; the same seed gives the same table.
    hand, settings, quality, thresholds
        As for :func:`simulate_grasp`.
    n_jobs, scheduler
        Passed to :func:`~workbench.parallel.parallel_map` (one item per sample).

    Returns
    -------
    UncertaintyResult
    """
    (result,) = pose_uncertainty_sweep(
        [(obj, grasp)],
        distribution,
        n_samples,
        seeds=[seed],
        hand=hand,
        settings=settings,
        quality=quality,
        thresholds=thresholds,
        n_jobs=n_jobs,
        scheduler=scheduler,
    )
    return result
