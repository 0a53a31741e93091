"""Grasp quality of tactile frames: the contact region against its punctual approximation.

Paper 004, Sec. V: for every frame, Q1 and Q2 of the contact region (every
active tactel a contact at its position, with the inward normal of its face)
and of the punctual approximation (one contact per k-means region, see
:func:`~workbench.tactile.contacts.extract_contacts`), and Q3-Q6 of the
punctual contacts, all with point contacts with friction (μ = 0.4, 8-edge cones).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from workbench.data.layout import TactileLayout
from workbench.grasp import QualityMeasures, grasp_epsilon_quality, quality_measures
from workbench.tactile.contacts import FrameContacts, SurfaceMap, extract_contacts, region_contacts
from workbench.tactile.phases import held_frames

#: Columns of :func:`frame_quality` rows, in order.
FRAME_QUALITY_COLUMNS = (
    "n_active",
    "n_contacts",
    "total_force_n",
    "q1_region",
    "q2_region",
    "q1_punctual",
    "q2_punctual",
    "q3",
    "q4",
    "q5",
    "q6",
    "force_closure_region",
    "force_closure_punctual",
)


def frame_quality(
    pressure_kpa: np.ndarray,
    layout: TactileLayout,
    n_contacts: int,
    surface: SurfaceMap,
    *,
    center_of_mass: np.ndarray,
    torque_scale: float,
    mu: float = 0.4,
    n_edges: int = 8,
    noise_floor_kpa: float = 0.0,
    pressure_weight: float = 0.1,
    spatial: str = "joint",
    q1_only: bool = False,
    seed: int = 0,
) -> tuple[dict[str, Any], FrameContacts]:
    """Region and punctual quality measures of one tactile frame.

    Parameters
    ----------
    pressure_kpa
        Pressures in the layout's tactel order.
    layout, n_contacts, surface, noise_floor_kpa, pressure_weight, spatial, seed
        See :func:`~workbench.tactile.contacts.extract_contacts`.
    center_of_mass
        The object's centre of mass in the layout's frame.
    torque_scale
        λ of the primitive wrenches (paper 004's magnitudes correspond to 1 m⁻¹).
    mu, n_edges
        Friction coefficient and cone edges (paper 004: 0.4).
    q1_only
        Compute only Q1 and force closure (by cutting planes, without the
        whole wrench hull, :func:`workbench.grasp.grasp_epsilon_quality`);
        the other measures are NaN. For time series of Q1 over every frame.

    Returns
    -------
    row : dict
        The fields of :data:`FRAME_QUALITY_COLUMNS`.
    contacts : FrameContacts
        The regions and punctual contacts the measures were computed from.
    """
    options = dict(mu=mu, n_edges=n_edges, center_of_mass=center_of_mass, torque_scale=torque_scale)
    measure = _q1_measures if q1_only else quality_measures
    points, normals = region_contacts(pressure_kpa, layout, noise_floor_kpa=noise_floor_kpa)
    region = measure(points, normals, **options)
    contacts = extract_contacts(
        pressure_kpa,
        layout,
        n_contacts,
        surface,
        noise_floor_kpa=noise_floor_kpa,
        pressure_weight=pressure_weight,
        spatial=spatial,
        seed=seed,
    )
    punctual = measure(contacts.points, contacts.normals, **options)
    row = {
        "n_active": len(points),
        "n_contacts": contacts.n_contacts,
        "total_force_n": float(contacts.forces_n.sum()),
        "q1_region": region.q1,
        "q2_region": region.q2,
        "q1_punctual": punctual.q1,
        "q2_punctual": punctual.q2,
        "q3": punctual.q3,
        "q4": punctual.q4,
        "q5": punctual.q5,
        "q6": punctual.q6,
        "force_closure_region": region.force_closure,
        "force_closure_punctual": punctual.force_closure,
    }
    return row, contacts


def _q1_measures(points: np.ndarray, normals: np.ndarray, **options: Any) -> QualityMeasures:
    """Q1 and force closure alone, the other measures NaN."""
    epsilon = grasp_epsilon_quality(points, normals, **options)
    nan = float("nan")
    return QualityMeasures(
        q1=epsilon.q1,
        q2=nan,
        q3=nan,
        q4=nan,
        q5=nan,
        q6=nan,
        force_closure=epsilon.force_closure,
        n_contacts=len(points),
        torque_scale=options["torque_scale"],
    )


@dataclass(frozen=True)
class MovementQuality:
    """Measures of some frames of a movement (one table row per frame) and their contacts."""

    table: pd.DataFrame
    contacts: list[FrameContacts]


def movement_quality(
    pressure_kpa: np.ndarray,
    time_s: np.ndarray,
    frames: np.ndarray,
    layout: TactileLayout,
    n_contacts: int,
    surface: SurfaceMap,
    **options: Any,
) -> MovementQuality:
    """:func:`frame_quality` of the chosen frames of one movement.

    Parameters
    ----------
    pressure_kpa
        All frames, shape ``(T, n_tactels)``.
    time_s
        Frame times, shape ``(T,)``.
    frames
        Indices of the frames to evaluate.
    **options
        Passed to :func:`frame_quality`.

    Returns
    -------
    MovementQuality
        ``table`` has one row per evaluated frame: ``frame``, ``time_s`` and
        :data:`FRAME_QUALITY_COLUMNS`; ``contacts`` the frames' contacts in that order.
    """
    results = [
        frame_quality(pressure_kpa[i], layout, n_contacts, surface, **options) for i in frames
    ]
    table = pd.DataFrame([row for row, _ in results], columns=list(FRAME_QUALITY_COLUMNS))
    table.insert(0, "time_s", np.asarray(time_s)[frames])
    table.insert(0, "frame", np.asarray(frames, dtype=int))
    return MovementQuality(table, [contacts for _, contacts in results])


def hold_quality(
    pressure_kpa: np.ndarray,
    time_s: np.ndarray,
    layout: TactileLayout,
    n_contacts: int,
    surface: SurfaceMap,
    *,
    held_fraction: float = 0.8,
    n_frames: int = 15,
    **options: Any,
) -> MovementQuality:
    """:func:`movement_quality` of ``n_frames`` frames evenly spread over the hold.

    The hold is :func:`~workbench.tactile.phases.held_frames` of the frames'
    total pressure with ``held_fraction``; an empty hold gives an empty table.
    """
    held = held_frames(pressure_kpa.sum(axis=1), held_fraction)
    if held.size > n_frames:
        held = held[np.linspace(0, held.size - 1, n_frames).round().astype(int)]
    return movement_quality(pressure_kpa, time_s, held, layout, n_contacts, surface, **options)
