"""Pressure on the iObject's tactels from contact patches, and the counts the sensor reports.

Each contact presses with the Hertzian pressure distribution of an elastic
pad on a flat face (Johnson 1985, Sec. 4.2), over an ellipse of semi-axes
``(a_u, a_v)`` on the rolled-out sheet:

    p(u, v) = 3 f / (2 pi a_u a_v) * sqrt(1 - (du / a_u)^2 - (dv / a_v)^2)

so that the pressure integrates to the normal force ``f``; the semi-axes grow
with the force as a Hertzian contact's radius does, ``a = a_ref (f / f_ref)^(1/3)``.
Distances on the sheet are distances on the shell (the decagon is developable),
``du`` wrapping round the circumference. A tactel reads the mean pressure over
its 10 mm x 10 mm cell, integrated here on a :data:`CELL_SAMPLES` x
:data:`CELL_SAMPLES` grid of points.

The sensor (:func:`tactel_counts`): the foam's local sensitivity differs a
little from tactel to tactel (paper 004, Sec. IV-B: "minor variations in the
output between tactels"), so a tactel sees its pressure times its sensitivity;
the reading follows the hyperbolic curve of the tactile reader's calibration
(:class:`workbench.io.tactile.calibration.TactileCalibration`, by default the
documented one the reader inverts), plus white ADC noise, rounded and clipped
to the 12-bit range.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Final

import numpy as np

from workbench.data.layout import TactileLayout
from workbench.io.tactile.calibration import DEFAULT_CALIBRATION, TactileCalibration

__all__ = ["patch_pressure", "tactel_counts"]

#: Points per side of the grid on which a tactel's cell is averaged.
CELL_SAMPLES: Final[int] = 5
#: Standard deviation of the ADC noise, counts.
ADC_NOISE_COUNTS: Final[float] = 2.0


def _cell_points(layout: TactileLayout) -> np.ndarray:
    """(u, v) of the integration points of every tactel's cell, ``(n_tactels, CELL_SAMPLES**2, 2)``."""
    side = np.sqrt(layout.table["area_m2"].to_numpy())
    offsets = (np.arange(CELL_SAMPLES) + 0.5) / CELL_SAMPLES - 0.5
    du, dv = np.meshgrid(offsets, offsets, indexing="ij")
    grid = np.stack([du.ravel(), dv.ravel()], axis=-1)
    return layout.sheet_positions()[:, None, :] + side[:, None, None] * grid[None, :, :]


def patch_pressure(
    layout: TactileLayout,
    centres_m: np.ndarray,
    semi_axes_m: np.ndarray,
    forces_n: np.ndarray,
    reference_force_n: np.ndarray | float,
) -> np.ndarray:
    """Mean pressure on every tactel from Hertzian contact patches (module docstring).

    Parameters
    ----------
    layout
        The tactile layout (sheet positions and cell areas).
    centres_m
        Patch centres ``(n, 2)`` in sheet coordinates ``(u, v)``, m.
    semi_axes_m
        Semi-axes ``(n, 2)`` along ``u`` and ``v`` at ``reference_force_n``, m.
    forces_n
        Normal force of each patch in each frame, ``(T, n)``, N, non-negative.
    reference_force_n
        Force at which each patch has its ``semi_axes_m`` (one value, or one per patch), N.

    Returns
    -------
    numpy.ndarray
        ``(T, n_tactels)``, kPa, in layout order.

    Raises
    ------
    ValueError
        On shapes that do not match, negative forces or non-positive semi-axes.

    References
    ----------
    Johnson, K. L. (1985), *Contact Mechanics*, Sec. 4.2 (Hertz pressure, radius ``~ f^(1/3)``).
    """
    centres = np.asarray(centres_m, dtype=float)
    axes = np.asarray(semi_axes_m, dtype=float)
    forces = np.atleast_2d(np.asarray(forces_n, dtype=float))
    if (
        centres.ndim != 2
        or centres.shape[1] != 2
        or axes.shape != centres.shape
        or forces.shape[1] != len(centres)
    ):
        raise ValueError(
            f"centres (n, 2), semi-axes (n, 2) and forces (T, n) must agree, got "
            f"{centres.shape}, {axes.shape}, {forces.shape}"
        )
    if not np.isfinite(forces).all() or (forces < 0).any():
        raise ValueError("forces must be finite and non-negative")
    reference = np.broadcast_to(np.asarray(reference_force_n, dtype=float), (len(centres),))
    if not (axes > 0).all() or not (reference > 0).all():
        raise ValueError("semi-axes and the reference forces must be positive")
    points = _cell_points(layout)
    pressure = np.zeros((len(forces), layout.n_tactels))
    for i, (centre, axis, reference_force) in enumerate(zip(centres, axes, reference)):
        delta = points - centre
        if layout.wrap_u_m is not None:
            delta[..., 0] = (
                np.mod(delta[..., 0] + layout.wrap_u_m / 2.0, layout.wrap_u_m)
                - layout.wrap_u_m / 2.0
            )
        rho2 = np.sum((delta / axis) ** 2, axis=-1)
        near = np.flatnonzero(rho2.min(axis=1) < np.cbrt(forces[:, i].max() / reference_force) ** 2)
        levels, frames = np.unique(forces[:, i], return_inverse=True)
        pressed = levels > 0
        grow = np.cbrt(levels[pressed] / reference_force)[:, None, None]
        peak = 3.0 * levels[pressed] / (2.0 * np.pi * np.prod(axis)) / grow[:, 0, 0] ** 2 / 1000.0
        shape = np.sqrt(np.clip(1.0 - rho2[near][None] / grow**2, 0.0, None)).mean(axis=-1)
        table = np.zeros((len(levels), layout.n_tactels))
        table[np.ix_(np.flatnonzero(pressed), near)] = peak[:, None] * shape
        pressure += table[frames]
    return pressure


def tactel_counts(
    pressure_kpa: np.ndarray,
    sensitivity: np.ndarray,
    tactels: Sequence[str],
    rng: np.random.Generator,
    calibration: TactileCalibration = DEFAULT_CALIBRATION,
) -> np.ndarray:
    """ADC counts of tactels under pressure (module docstring).

    Parameters
    ----------
    pressure_kpa
        ``(T, n_tactels)``, kPa, non-negative.
    sensitivity
        Relative sensitivity of each tactel ``(n_tactels,)``, positive.
    tactels
        Tactel names (for a calibration with per-tactel parameters).
    rng
        Source of the ADC noise.
    calibration
        The forward curve from pressure to counts.

    Returns
    -------
    numpy.ndarray
        Integer counts ``(T, n_tactels)`` in ``[0, adc_max_count]`` (int64).
    """
    felt = np.asarray(pressure_kpa, dtype=float) * np.asarray(sensitivity, dtype=float)
    counts = calibration.to_counts(felt, tactels, exact=True)
    counts += rng.normal(0.0, ADC_NOISE_COUNTS, size=counts.shape)
    return np.clip(np.rint(counts), 0, calibration.adc_max_count).astype(np.int64)
