"""Rigid-body motion from sampled poses: smoothed derivatives and the Newton-Euler wrench.

A tool's pose is sampled over time (a haptic device's log, a planned motion).
Its centre of mass accelerates and its body rotates, so holding it on that path
takes the wrench

    F = m (a - g),        N = I α + ω × I ω        (about the centre of mass),

with ``a`` the centre of mass's acceleration, ``ω`` and ``α`` the angular
velocity and acceleration, and ``I`` the inertia tensor in the world frame.
Derivatives are Savitzky-Golay (cubic) derivatives of the samples, which smooth
the differences of noisy positions; angular velocity is the derivative of the
accumulated step rotation vectors ``R[i+1] R[i]⁻¹``, exact for any axis to
first order in the step.
"""

from __future__ import annotations

import numpy as np
from scipy.signal import savgol_filter
from scipy.spatial.transform import Rotation

#: Gravitational acceleration in the world frame (z up), m/s².
GRAVITY = np.array([0.0, 0.0, -9.81])


def time_derivative(values: np.ndarray, dt: float, order: int = 1, window: int = 9) -> np.ndarray:
    """Savitzky-Golay derivative of uniformly sampled ``values`` along axis 0.

    The window shrinks for short series; below four samples plain central
    differences (:func:`numpy.gradient`) are used.
    """
    values = np.asarray(values, dtype=float)
    n = len(values)
    window = min(window, n if n % 2 else n - 1)
    if window <= 3:
        result = values
        for _ in range(order):
            result = np.gradient(result, dt, axis=0) if n > 1 else np.zeros_like(result)
        return result
    return savgol_filter(values, window, 3, deriv=order, delta=dt, axis=0, mode="interp")


def angular_velocity(rotation: Rotation, dt: float, window: int = 9) -> np.ndarray:
    """World-frame angular velocity (T, 3) of sampled orientations, rad/s."""
    if len(rotation) < 2:
        return np.zeros((len(rotation), 3))
    steps = (rotation[1:] * rotation[:-1].inv()).as_rotvec()
    accumulated = np.vstack([np.zeros(3), np.cumsum(steps, axis=0)])
    return time_derivative(accumulated, dt, 1, window)


def inertial_wrench(
    time_s: np.ndarray,
    positions: np.ndarray,
    quaternions: np.ndarray,
    mass_kg: float,
    center_of_mass_m: np.ndarray,
    inertia_kgm2: np.ndarray,
    *,
    window: int = 9,
    include_inertia: bool = True,
) -> tuple[np.ndarray, np.ndarray]:
    """The wrench that moves a rigid body along its sampled path, about its centre of mass.

    Parameters
    ----------
    time_s
        Uniformly spaced sample times, (T,).
    positions, quaternions
        Body-frame origin and scalar-last orientation in the world, (T, 3) and (T, 4).
    mass_kg, center_of_mass_m, inertia_kgm2
        Mass, centre of mass in the body frame, inertia about it in the body frame (3 x 3).
    window
        Savitzky-Golay window in samples.
    include_inertia
        False keeps only the weight ``-m g`` (a quasi-static body).

    Returns
    -------
    com_world, wrench
        Centre-of-mass positions (T, 3) and ``[F, N]`` in the world frame (T, 6).
    """
    time_s = np.asarray(time_s, dtype=float)
    rotation = Rotation.from_quat(quaternions)
    com = np.asarray(positions, dtype=float) + rotation.apply(
        np.asarray(center_of_mass_m, dtype=float)
    )
    force = np.tile(-mass_kg * GRAVITY, (len(time_s), 1))
    torque = np.zeros_like(force)
    if include_inertia and len(time_s) > 1:
        dt = float(np.mean(np.diff(time_s)))
        force = force + mass_kg * time_derivative(com, dt, 2, window)
        omega = angular_velocity(rotation, dt, window)
        alpha = time_derivative(omega, dt, 1, window)
        matrices = rotation.as_matrix()
        inertia_world = (
            matrices @ np.asarray(inertia_kgm2, dtype=float) @ matrices.transpose(0, 2, 1)
        )
        torque = np.einsum("tij,tj->ti", inertia_world, alpha) + np.cross(
            omega, np.einsum("tij,tj->ti", inertia_world, omega)
        )
    return com, np.hstack([force, torque])
