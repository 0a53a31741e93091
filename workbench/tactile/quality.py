"""Grasp quality of tactile frames: the contact region against its punctual approximation.

Paper 004, Sec. V: for every frame, the measures read from the grasp wrench
space (Q1 and Q2) of the contact region (every active tactel a contact at its
position, with the inward normal of its face) and of the punctual
approximation (one contact per k-means region, see
:func:`~workbench.tactile.contacts.extract_contacts`), and the other measures
(Q3-Q6) of the punctual contacts, all with the friction of one
:class:`~workbench.grasp.ContactModel` (the paper: point contacts with
friction, μ = 0.4, 8-edge cones). The measures and their order come from the
registry :data:`~workbench.grasp.measures.QUALITY_MEASURES`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from workbench.data.layout import TactileLayout
from workbench.grasp import (
    QUALITY_MEASURES,
    ContactModel,
    QualityMeasure,
    QualityMeasures,
    grasp_epsilon_quality,
    quality_measure,
    quality_measures,
)
from workbench.tactile.contacts import (
    ContactExtraction,
    FrameContacts,
    SurfaceMap,
    region_contacts,
)
from workbench.tactile.phases import held_frames

#: Measures computed for the contact region and for its punctual approximation (Q1, Q2).
REGION_MEASURES = tuple(m.name for m in QUALITY_MEASURES if m.wrench_space)
#: Measures computed for the punctual contacts only (Q3-Q6).
PUNCTUAL_MEASURES = tuple(m.name for m in QUALITY_MEASURES if not m.wrench_space)

#: Columns of :meth:`TactileQuality.frame` rows, in order: counts, the wrench-space
#: measures of the region then of the punctual contacts, the other measures of
#: the punctual contacts, and force closure of both.
FRAME_QUALITY_COLUMNS = (
    "n_active",
    "n_contacts",
    "total_force_n",
    *(f"{name}_region" for name in REGION_MEASURES),
    *(f"{name}_punctual" for name in REGION_MEASURES),
    *PUNCTUAL_MEASURES,
    "force_closure_region",
    "force_closure_punctual",
)

#: The columns of :data:`FRAME_QUALITY_COLUMNS` that hold a quality measure, by
#: measure: ``q1_region, q1_punctual, q2_region, q2_punctual, q3, ..., q6``.
MEASURE_COLUMNS = tuple(
    column
    for m in QUALITY_MEASURES
    for column in ((f"{m.name}_region", f"{m.name}_punctual") if m.wrench_space else (m.name,))
)


def column_measure(column: str) -> QualityMeasure:
    """The registered measure a column of :data:`MEASURE_COLUMNS` holds (``q1_region`` -> Q1)."""
    if column not in MEASURE_COLUMNS:
        raise ValueError(f"{column!r} is not one of {MEASURE_COLUMNS}")
    return quality_measure(column.split("_")[0])


def _q1_measures(
    points: np.ndarray, normals: np.ndarray, contact: ContactModel, *, center_of_mass: np.ndarray
) -> QualityMeasures:
    """Q1 and force closure alone, the other measures NaN."""
    epsilon = grasp_epsilon_quality(points, normals, contact, center_of_mass=center_of_mass)
    values = {m.name: float("nan") for m in QUALITY_MEASURES}
    values["q1"] = epsilon.q1
    return QualityMeasures(
        **values,
        force_closure=epsilon.force_closure,
        n_contacts=len(points),
        torque_scale=contact.torque_scale_for(center_of_mass, np.asarray(points)),
    )


@dataclass(frozen=True)
class MovementQuality:
    """Measures of some frames of a movement (one table row per frame) and their contacts."""

    table: pd.DataFrame
    contacts: list[FrameContacts]

    @classmethod
    def concat(cls, pieces: Sequence[MovementQuality]) -> MovementQuality:
        """The pieces (e.g. chunks of one movement's frames) as one, tables and contacts in order."""
        return cls(
            pd.concat([p.table for p in pieces], ignore_index=True),
            [c for p in pieces for c in p.contacts],
        )


@dataclass(frozen=True)
class TactileQuality:
    """Region and punctual quality measures of the tactile frames of one grasp.

    Parameters
    ----------
    layout, n_contacts, surface
        The tactile layout, ``k`` of the k-means extraction (the number of
        fingers of the grasp type) and the map from sheet coordinates to the
        surface; see :func:`~workbench.tactile.contacts.extract_contacts`.
    contact
        Friction coefficient, cone edges and torque scale ``lambda`` of the
        primitive wrenches (paper 004: μ = 0.4; its magnitudes correspond to
        λ = 1 m⁻¹). Without a fixed torque scale, region and punctual contacts
        would each get the default of their own points.
    center_of_mass
        The object's centre of mass in the layout's frame.
    extraction
        Noise floor and k-means settings of the punctual contacts.
    """

    layout: TactileLayout
    n_contacts: int
    surface: SurfaceMap
    contact: ContactModel
    center_of_mass: np.ndarray
    extraction: ContactExtraction = ContactExtraction()

    def frame(
        self, pressure_kpa: np.ndarray, *, q1_only: bool = False
    ) -> tuple[dict[str, Any], FrameContacts]:
        """The measures of one frame.

        Parameters
        ----------
        pressure_kpa
            Pressures in the layout's tactel order.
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
        measure = _q1_measures if q1_only else quality_measures
        com = self.center_of_mass
        points, normals = region_contacts(
            pressure_kpa, self.layout, noise_floor_kpa=self.extraction.noise_floor_kpa
        )
        region = measure(points, normals, self.contact, center_of_mass=com)
        contacts = self.extraction.extract(pressure_kpa, self.layout, self.n_contacts, self.surface)
        punctual = measure(contacts.points, contacts.normals, self.contact, center_of_mass=com)
        row = {
            "n_active": len(points),
            "n_contacts": contacts.n_contacts,
            "total_force_n": float(contacts.forces_n.sum()),
            **{f"{name}_region": getattr(region, name) for name in REGION_MEASURES},
            **{f"{name}_punctual": getattr(punctual, name) for name in REGION_MEASURES},
            **{name: getattr(punctual, name) for name in PUNCTUAL_MEASURES},
            "force_closure_region": region.force_closure,
            "force_closure_punctual": punctual.force_closure,
        }
        return row, contacts

    def movement(
        self,
        pressure_kpa: np.ndarray,
        time_s: np.ndarray,
        frames: np.ndarray,
        *,
        q1_only: bool = False,
    ) -> MovementQuality:
        """:meth:`frame` of the chosen frames of one movement.

        Parameters
        ----------
        pressure_kpa
            All frames, shape ``(T, n_tactels)``.
        time_s
            Frame times, shape ``(T,)``.
        frames
            Indices of the frames to evaluate.
        q1_only
            See :meth:`frame`.

        Returns
        -------
        MovementQuality
            ``table`` has one row per evaluated frame: ``frame``, ``time_s`` and
            :data:`FRAME_QUALITY_COLUMNS`; ``contacts`` the frames' contacts in that order.
        """
        results = [self.frame(pressure_kpa[i], q1_only=q1_only) for i in frames]
        table = pd.DataFrame([row for row, _ in results], columns=list(FRAME_QUALITY_COLUMNS))
        table.insert(0, "time_s", np.asarray(time_s)[frames])
        table.insert(0, "frame", np.asarray(frames, dtype=int))
        return MovementQuality(table, [contacts for _, contacts in results])

    def hold(
        self,
        pressure_kpa: np.ndarray,
        time_s: np.ndarray,
        *,
        held_fraction: float = 0.8,
        n_frames: int = 15,
    ) -> MovementQuality:
        """:meth:`movement` of ``n_frames`` frames evenly spread over the hold.

        The hold is :func:`~workbench.tactile.phases.held_frames` of the frames'
        total pressure with ``held_fraction``; an empty hold gives an empty table.
        """
        held = held_frames(pressure_kpa.sum(axis=1), held_fraction)
        if held.size > n_frames:
            held = held[np.linspace(0, held.size - 1, n_frames).round().astype(int)]
        return self.movement(pressure_kpa, time_s, held)
