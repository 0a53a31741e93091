"""The data model: recordings, datasets, units and tactile layouts.

See :mod:`workbench.data.recording` and :mod:`workbench.data.dataset` for the
rules each enforces.
"""

from workbench.data.catalog import CATALOG_COLUMNS
from workbench.data.dataset import (
    SCHEMA_VERSION,
    AddResult,
    Dataset,
    file_sha256,
    read_recording_file,
)
from workbench.data.files import unique_folder, write_atomic
from workbench.data.layout import (
    LAYOUT_COLUMNS,
    TactileLayout,
    builtin_layout_names,
    load_builtin_layout,
    read_layout,
    tactel_name,
    write_layout,
)
from workbench.data.recording import (
    GAP_MODALITIES,
    METADATA_FIELDS,
    MODALITIES,
    Recording,
    RecordingMeta,
)
from workbench.data.recording_id import MAX_TRIAL, check_recording_id, make_recording_id, slug
from workbench.data.units import KNOWN_UNITS, to_si
from workbench.data.writer_lock import DEFAULT_WAIT_S

__all__ = [
    "AddResult",
    "CATALOG_COLUMNS",
    "DEFAULT_WAIT_S",
    "Dataset",
    "GAP_MODALITIES",
    "KNOWN_UNITS",
    "LAYOUT_COLUMNS",
    "METADATA_FIELDS",
    "MAX_TRIAL",
    "MODALITIES",
    "Recording",
    "RecordingMeta",
    "SCHEMA_VERSION",
    "TactileLayout",
    "builtin_layout_names",
    "check_recording_id",
    "file_sha256",
    "load_builtin_layout",
    "make_recording_id",
    "read_layout",
    "read_recording_file",
    "slug",
    "tactel_name",
    "to_si",
    "unique_folder",
    "write_atomic",
    "write_layout",
]
