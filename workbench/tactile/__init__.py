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
from workbench.tactile.grasp_types import IOBJECT_GRASP_TYPES, IObjectGraspType, iobject_grasp_type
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
    "FRAME_QUALITY_COLUMNS",
    "MEASURE_COLUMNS",
    "PUNCTUAL_MEASURES",
    "REGION_MEASURES",
    "ContactExtraction",
    "FrameContacts",
    "IOBJECT_GRASP_TYPES",
    "IObjectGraspType",
    "MovementQuality",
    "column_measure",
    "iobject_grasp_type",
    "measures_by_type",
    "pressure_frames",
    "rating_correlations",
    "recording_means",
    "rise_times",
    "SurfaceMap",
    "TactileQuality",
    "extract_contacts",
    "held_frames",
    "normalise_observations",
    "region_contacts",
    "rise_time",
    "unwrap",
]
