"""Tactile frames: contact extraction (paper 004 Sec. V-A), movement phases, region and punctual quality."""

from workbench.tactile.contacts import (
    FrameContacts,
    SurfaceMap,
    extract_contacts,
    normalise_observations,
    region_contacts,
)
from workbench.tactile.phases import held_frames, rise_time
from workbench.tactile.quality import (
    FRAME_QUALITY_COLUMNS,
    MovementQuality,
    frame_quality,
    hold_quality,
    movement_quality,
)
from workbench.tactile.seam import unwrap

__all__ = [
    "FRAME_QUALITY_COLUMNS",
    "FrameContacts",
    "MovementQuality",
    "frame_quality",
    "hold_quality",
    "movement_quality",
    "SurfaceMap",
    "extract_contacts",
    "held_frames",
    "normalise_observations",
    "region_contacts",
    "rise_time",
    "unwrap",
]
