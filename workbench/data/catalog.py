"""The catalog of a dataset: one row per recording, stored as ``catalog.parquet``.

:func:`read_catalog` checks what it reads, so a damaged or tampered catalog
gives one :class:`~workbench.errors.DatasetError` naming the file (and the
column or id at fault), never an error of the Parquet library: the file must
be Parquet, hold every column of :data:`CATALOG_COLUMNS` in a type that casts
to the catalog's, and list unique, valid recording ids
(:func:`~workbench.data.recording_id.check_recording_id`). Extra columns are
ignored.
"""

from __future__ import annotations

from pathlib import Path
from typing import Final

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from workbench.data.recording import METADATA_FIELDS
from workbench.data.recording_id import check_recording_id
from workbench.errors import DatasetError

#: Catalog columns, in order.
CATALOG_COLUMNS: Final[tuple[str, ...]] = (
    "recording_id",
    "modality",
    "format",
    "source_path",
    "sha256",
    "n_samples",
    "sample_rate_hz",
    "duration_s",
    *METADATA_FIELDS,
    "meta_json",
)

_CATALOG_TYPES: Final[dict[str, pa.DataType]] = {
    "recording_id": pa.string(),
    "modality": pa.string(),
    "format": pa.string(),
    "source_path": pa.string(),
    "sha256": pa.string(),
    "n_samples": pa.int64(),
    "sample_rate_hz": pa.float64(),
    "duration_s": pa.float64(),
    "subject": pa.string(),
    "object": pa.string(),
    "grasp_type": pa.string(),
    "trial": pa.int64(),
    "task": pa.string(),
    "device": pa.string(),
    "meta_json": pa.string(),
}
CATALOG_SCHEMA: Final[pa.Schema] = pa.schema([(c, _CATALOG_TYPES[c]) for c in CATALOG_COLUMNS])


def empty_catalog() -> pd.DataFrame:
    """A catalog without rows, typed as :func:`read_catalog` returns it."""
    return _to_pandas(CATALOG_SCHEMA.empty_table())


def catalog_table(catalog: pd.DataFrame) -> pa.Table:
    """The catalog's columns as an Arrow table with the catalog schema."""
    return pa.Table.from_pandas(
        catalog[list(CATALOG_COLUMNS)], schema=CATALOG_SCHEMA, preserve_index=False
    )


def write_catalog(catalog: pd.DataFrame, file: str | Path) -> None:
    """Write ``catalog`` to ``file`` as Parquet (the caller makes it atomic)."""
    pq.write_table(catalog_table(catalog), file)


def read_catalog(file: Path) -> pd.DataFrame:
    """Read and check ``catalog.parquet``.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`CATALOG_COLUMNS`; ``trial`` as nullable ``Int64``.

    Raises
    ------
    DatasetError
        Naming ``file``: not readable as Parquet, a column missing or of a type
        that does not cast, an invalid, missing or repeated recording id.
    """
    try:
        table = pq.read_table(file)
    except (OSError, pa.ArrowException) as exc:
        raise DatasetError(f"cannot read the catalog: {exc}", path=file) from None
    missing = [c for c in CATALOG_COLUMNS if c not in table.column_names]
    if missing:
        raise DatasetError(
            f"the catalog lacks column(s) {', '.join(missing)}", path=file, field=missing[0]
        )
    columns = []
    for name in CATALOG_COLUMNS:
        column = table.column(name)
        try:
            columns.append(column.cast(_CATALOG_TYPES[name]))
        except (pa.ArrowInvalid, pa.ArrowNotImplementedError, pa.ArrowTypeError):
            raise DatasetError(
                f"catalog column has type {column.type}, not {_CATALOG_TYPES[name]}",
                path=file,
                field=name,
            ) from None
    catalog = _to_pandas(pa.Table.from_arrays(columns, schema=CATALOG_SCHEMA))
    seen: set[str] = set()
    for recording_id in catalog["recording_id"]:
        check_recording_id(recording_id, path=file)
        if recording_id in seen:
            raise DatasetError(
                f"recording id {recording_id!r} is listed twice", path=file, field="recording_id"
            )
        seen.add(recording_id)
    return catalog


def _to_pandas(table: pa.Table) -> pd.DataFrame:
    return table.to_pandas().astype({"trial": "Int64"})  # nullable: unlabelled files have no trial
