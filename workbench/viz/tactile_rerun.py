"""Rerun logging of tactile movements: the shell's tactels, contacts, forces and Q1 over time.

One entity tree per recording under ``/world/<recording>``:

- ``tactels``: the layout's tactels as 3-D points coloured by pressure, per frame;
- ``contacts``: the punctual contacts (k-means centroids on the shell);
- ``normals`` and ``forces``: arrows along the inward normals, scaled by the
  regions' normal forces;
- ``/series/<recording>/q1``: Q1 of the region and of the punctual contacts.

Everything is on the ``time`` timeline (seconds of the recording).
"""

from __future__ import annotations

import numpy as np
import rerun as rr

from workbench.data.layout import TactileLayout
from workbench.tactile import MovementQuality
from workbench.viz.rerun import log_arrows, log_points, log_time_series, pressure_colors

#: Arrow length per newton of contact force, m/N (a 10 N contact draws a 5 cm arrow).
FORCE_ARROW_M_PER_N = 0.005


def log_movement(
    stream: rr.RecordingStream,
    entity: str,
    pressure_kpa: np.ndarray,
    time_s: np.ndarray,
    quality: MovementQuality,
    layout: TactileLayout,
    *,
    vmax_kpa: float = 30.0,
    series: str | None = None,
) -> None:
    """Log the evaluated frames of one movement (see the module docstring).

    Parameters
    ----------
    pressure_kpa, time_s
        The recording's frames, ``(T, n_tactels)``, and their times.
    quality
        :meth:`~workbench.tactile.TactileQuality.movement` of some of its frames.
    layout
        The tactile layout (tactel positions).
    vmax_kpa
        Pressure at the top of the colour map.
    series
        Entity of the Q1 series (default ``/series/<last part of entity>/q1``).
    """
    positions = layout.positions()
    table = quality.table
    for frame, contacts in zip(table["frame"], quality.contacts):
        stream.set_time("time", duration=float(time_s[frame]))
        log_points(
            stream,
            f"{entity}/tactels",
            positions,
            colors=pressure_colors(pressure_kpa[frame], vmax_kpa),
            radii=0.002,
        )
        log_points(
            stream,
            f"{entity}/contacts",
            contacts.points,
            radii=0.004,
            colors=np.array([[230, 60, 40]], dtype=np.uint8),
        )
        log_arrows(
            stream,
            f"{entity}/forces",
            contacts.points - contacts.normals * FORCE_ARROW_M_PER_N * contacts.forces_n[:, None],
            contacts.normals * FORCE_ARROW_M_PER_N * contacts.forces_n[:, None],
        )
    log_time_series(
        stream,
        series or f"series/{entity.rsplit('/', 1)[-1]}/q1",
        table["time_s"].to_numpy(),
        table[["q1_region", "q1_punctual"]].to_numpy(),
        names=["Q1 region", "Q1 punctual"],
    )
