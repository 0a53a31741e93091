"""Task wrenches from demonstrations: the disturbance a tool meets, as a weighted sample (paper 000 Sec. 2.2).

A haptic or force/torque log measures the load the tool puts on the hand: the
contact wrench the environment applies to the tool, plus the tool's weight,
minus what it takes to accelerate it (paper 000, Eq. 6, ``w = w_c + w_n``).
The disturbance a grasp must resist is the contact part alone, expressed in
the tool frame about the tool's centre of mass:

    w_c = w_logged + [m (a - g); I α + ω × I ω]       (world axes, about the COM),

the bracket being the Newton-Euler wrench of the tool's own motion
(:func:`workbench.geometry.rigid_motion.inertial_wrench`). Gravity is always
removed; the inertial terms are optional, since differentiating measured
poses twice amplifies their noise.

The task wrench distribution is non-parametric: every contact sample is one
observation with weight 1/N (Eq. 7-8 integrate over this empirical measure),
and a seeded subsample keeps the computation bounded.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from workbench.geometry.rigid_motion import inertial_wrench


def contact_wrenches(
    time_s: np.ndarray,
    positions: np.ndarray,
    quaternions: np.ndarray,
    wrenches: np.ndarray,
    *,
    wrench_frame: str,
    wrench_point_m: np.ndarray,
    mass_kg: float,
    center_of_mass_m: np.ndarray,
    inertia_kgm2: np.ndarray | None = None,
    include_inertia: bool = False,
    window: int = 9,
) -> np.ndarray:
    """Gravity- (and optionally inertia-) compensated contact wrenches, tool frame, about the COM.

    Parameters
    ----------
    time_s, positions, quaternions
        Sample times and the tool frame's pose in the world, (T,), (T, 3), (T, 4).
    wrenches
        Logged load of the tool on the hand, ``[F, N]`` (T, 6), in N and N·m.
    wrench_frame
        ``"tool"`` or ``"world"``: the axes ``wrenches`` are expressed in.
    wrench_point_m
        The point (tool coordinates) the logged torques are taken about.
    mass_kg, center_of_mass_m, inertia_kgm2
        The tool's mass properties (tool frame); inertia only for ``include_inertia``.
    include_inertia
        Also remove ``m a`` and ``I α + ω × I ω`` (from smoothed pose derivatives).
    window
        Savitzky-Golay window for the derivatives.

    Returns
    -------
    numpy.ndarray
        ``[F, N]`` (T, 6) the environment applies to the tool, tool axes, about its centre of mass.

    References
    ----------
    Paper 000, Sec. 2.2 and Eq. 6.
    """
    if wrench_frame not in ("tool", "world"):
        raise ValueError(f"wrench_frame must be 'tool' or 'world', got {wrench_frame!r}")
    rotation = Rotation.from_quat(quaternions)
    logged = np.asarray(wrenches, dtype=float)
    force, torque = logged[:, :3], logged[:, 3:]
    if wrench_frame == "world":
        force, torque = rotation.inv().apply(force), rotation.inv().apply(torque)
    lever = np.asarray(wrench_point_m, dtype=float) - np.asarray(center_of_mass_m, dtype=float)
    torque = torque + np.cross(lever, force)  # about the centre of mass
    inertia = np.zeros((3, 3)) if inertia_kgm2 is None else inertia_kgm2
    if include_inertia and inertia_kgm2 is None:
        raise ValueError("include_inertia needs the tool's inertia tensor")
    _, body = inertial_wrench(
        time_s,
        positions,
        quaternions,
        mass_kg,
        center_of_mass_m,
        inertia,
        window=window,
        include_inertia=include_inertia,
    )
    return np.hstack(
        [force + rotation.inv().apply(body[:, :3]), torque + rotation.inv().apply(body[:, 3:])]
    )


def disturbance_sample(
    wrenches: np.ndarray,
    *,
    max_samples: int | None = None,
    mask: np.ndarray | None = None,
    seed: int = 0,
) -> tuple[np.ndarray, np.ndarray]:
    """The task wrench distribution: observations and their weights, optionally subsampled.

    Parameters
    ----------
    wrenches
        Task wrenches (T, 6), e.g. from :func:`contact_wrenches`.
    max_samples
        Keep at most this many observations, drawn without replacement (seeded).
    mask
        Observations to use (e.g. the samples in contact).
    seed
        Seed of the subsample.

    Returns
    -------
    observations, weights
        (n, 6) and (n,) with weights summing to 1 (each ``1/n``, the empirical measure).
    """
    observations = np.asarray(wrenches, dtype=float)
    if mask is not None:
        observations = observations[np.asarray(mask, dtype=bool)]
    if max_samples is not None and len(observations) > max_samples:
        keep = np.sort(
            np.random.default_rng(seed).choice(len(observations), max_samples, replace=False)
        )
        observations = observations[keep]
    weights = (
        np.full(len(observations), 1.0 / len(observations)) if len(observations) else np.empty(0)
    )
    return observations, weights
