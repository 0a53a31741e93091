"""Tactile frames: contact extraction (paper 004 Sec. V-A), movement phases, region and punctual quality."""

from workbench.tactile.contacts import (
    ContactExtraction,
    FrameContacts,
    SurfaceMap,
    extract_contacts,
    normalise_observations,
    region_contacts,
)
from workbench.tactile.frames import pressure_frames
from workbench.tactile.phases import held_frames, rise_time
from workbench.tactile.quality import (
    FRAME_QUALITY_COLUMNS,
    MEASURE_COLUMNS,
    PUNCTUAL_MEASURES,
    REGION_MEASURES,
    MovementQuality,
    TactileQuality,
    column_measure,
)
from workbench.tactile.seam import unwrap
from workbench.tactile.type_comparison import (
    measures_by_type,
    rating_correlations,
    recording_means,
    rise_times,
)

__all__ = [
    "ContactExtraction",
    "FRAME_QUALITY_COLUMNS",
    "FrameContacts",
    "MEASURE_COLUMNS",
    "MovementQuality",
    "PUNCTUAL_MEASURES",
    "REGION_MEASURES",
    "SurfaceMap",
    "TactileQuality",
    "column_measure",
    "extract_contacts",
    "held_frames",
    "measures_by_type",
    "normalise_observations",
    "pressure_frames",
    "rating_correlations",
    "recording_means",
    "region_contacts",
    "rise_time",
    "rise_times",
    "unwrap",
]
