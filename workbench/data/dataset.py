"""A dataset: a folder of recordings with a catalog.

Layout on disk::

    <dataset>/
      dataset.json                        a JSON object: name, schema version, description, provenance
      catalog.parquet                     one row per recording (see :mod:`workbench.data.catalog`)
      recordings/<recording_id>.parquet   the samples, with a time_s column
      .lock                               the writer lock (see :mod:`workbench.data.writer_lock`)

Each recording file also carries the full metadata as JSON in its Parquet schema
metadata (key ``workbench.meta``), so a file copied out of a dataset is still
self-describing. A source file that lies inside the dataset folder (``raw/``)
is recorded by its path relative to the folder, so a dataset can be moved or
copied whole.

Writes are transactions, and a dataset has one writer at a time. A writer first
takes the folder's lock, waiting for the writer before it up to a bound, and
then reads the catalog again, so what it adds lands on top of what that writer
committed. New recording files are written to a staging folder unique to the
transaction (``.staging-<random>``, on the same file system), then moved into
``recordings/``, and the catalog is replaced last with :func:`os.replace`,
which is atomic. The catalog is the commit point: an error at any step before
it removes what the transaction wrote, so the folder is exactly as it was. That
holds for a folder that was not a dataset yet, too: the first transaction
writes ``dataset.json``, the empty catalog and ``recordings/`` only when it
commits, and removes them again (and the lock file and any folder it made) if
the commit fails.

What a writer removes as stale. Every write happens under the lock, so while a
writer holds it no other writer runs, and anything a writer left behind is from
one that ended without finishing (a crash, ``kill -9``). At the start of each
transaction the lock holder removes exactly these: staging folders
``.staging-*``; regular files ``recordings/*.parquet`` that the catalog does not
name (moved in by a commit that never reached the catalog); the temporary
``.dataset.json.*`` and ``.catalog.parquet.*`` files of an interrupted atomic
write. Nothing else is touched and no symlink is followed or removed: a dataset
whose ``dataset.json``, ``catalog.parquet`` or ``recordings/`` is a symlink is
refused with a :class:`~workbench.errors.DatasetError`, and a symlink among the
candidates above is left alone.

Replacing. A transaction opened with ``replace=True`` reads a source file that
is already in the dataset again instead of skipping it: "the same source file"
means the same bytes (the ``sha256`` column, the identity the catalog keeps),
so a file read again with a fixed column map or calibration replaces its
recording, while a file whose bytes changed is a new source. The new reading
keeps the old id when the id rules give the same one, else it takes its new id
and the old recording is removed. Its catalog row is listed after the others.
The commit keeps the all-or-nothing rule: an old recording file that a new one
overwrites is first linked into the staging folder and put back if the commit
fails, and an old file under an id that is not used any more is deleted only
after the catalog names the new one (if that is interrupted, it is an unnamed
file that the next writer removes). One window stays open: a writer killed
(``kill -9``) after overwriting a file under its id and before the catalog
commit leaves the new reading (which carries its own metadata) under the old
catalog row; ingesting the file again with ``replace`` makes them agree.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import shutil
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Final

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from workbench.data.catalog import (
    CATALOG_COLUMNS,
    catalog_table,
    empty_catalog,
    read_catalog,
    write_catalog,
)
from workbench.data.files import unique_folder, write_atomic
from workbench.data.recording import METADATA_FIELDS, Recording, RecordingMeta
from workbench.data.recording_id import check_recording_id, make_recording_id
from workbench.data.writer_lock import DEFAULT_WAIT_S, LOCK_NAME, writer_lock
from workbench.errors import DatasetError

#: Version of the on-disk layout written by this code.
SCHEMA_VERSION: Final[int] = 1

_META_KEY: Final[bytes] = b"workbench.meta"
_INFO: Final[str] = "dataset.json"
_CATALOG: Final[str] = "catalog.parquet"
_RECORDINGS: Final[str] = "recordings"
_STAGING_PREFIX: Final[str] = ".staging-"
_JSON_KINDS: Final[dict[type, str]] = {
    list: "an array",
    str: "a string",
    int: "a number",
    float: "a number",
    bool: "a boolean",
}


def file_sha256(path: str | Path) -> str:
    """SHA-256 of a file's bytes, as lower-case hex."""
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


@dataclass
class AddResult:
    """What :meth:`Dataset.add` did: ids written, ids already present, ids read again.

    ``replaced`` holds the ids under which recordings of a source file already
    in the dataset were written again (``replace=True``); they are not in
    ``added``.
    """

    added: list[str] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)
    replaced: list[str] = field(default_factory=list)

    def summary(self) -> str:
        """One line for the command line."""
        text = f"added {len(self.added)} recording(s)"
        if self.replaced:
            text += f", replaced {len(self.replaced)} (same source file, read again)"
        if self.skipped:
            text += f", {len(self.skipped)} already present (same source file), left as they were"
        return text


class Dataset:
    """A dataset folder; use :meth:`create`, :meth:`open` or :meth:`open_or_new`, not the constructor.

    Examples
    --------
    >>> ds = Dataset.create(tmp_path / "demo", description="two glove trials")  # doctest: +SKIP
    >>> ds.add([recording])                                                      # doctest: +SKIP
    >>> ds.filter("modality == 'glove' and subject == 's01'")                   # doctest: +SKIP
    """

    def __init__(
        self,
        path: Path,
        info: dict[str, Any],
        *,
        on_disk: bool,
        catalog: pd.DataFrame | None = None,
    ) -> None:
        self.path = path
        self.info = info
        self._on_disk = on_disk
        self._catalog = catalog

    # -- opening -----------------------------------------------------------------
    @classmethod
    def create(
        cls,
        path: str | Path,
        *,
        name: str | None = None,
        description: str = "",
        provenance: dict[str, Any] | None = None,
        exist_ok: bool = False,
        wait_s: float = DEFAULT_WAIT_S,
    ) -> Dataset:
        """Create an empty dataset folder (or open it if it exists and ``exist_ok``).

        The folder may exist already, but must not hold a ``catalog.parquet``
        or a non-empty ``recordings/`` of something that is not a dataset.
        ``wait_s`` bounds the wait for another writer (see :meth:`transaction`).
        """
        dataset = cls.open_or_new(path, name=name, description=description, provenance=provenance)
        if dataset._on_disk and not exist_ok:
            raise DatasetError("a dataset already exists here", path=dataset.path)
        with dataset.transaction(wait_s=wait_s) as tx:
            if tx.existed and not exist_ok:  # made by another writer while this one waited
                raise DatasetError("a dataset already exists here", path=dataset.path)
        return dataset

    @classmethod
    def open(cls, path: str | Path) -> Dataset:
        """Open an existing dataset folder, checking ``dataset.json`` and the catalog.

        Raises
        ------
        DatasetError
            Naming the file at fault: no or malformed ``dataset.json``, another
            schema version, a damaged catalog (see
            :func:`~workbench.data.catalog.read_catalog`), a symlinked
            ``dataset.json``, ``catalog.parquet`` or ``recordings/``.
        """
        path = Path(path)
        info = _read_info(path)
        return cls(path, info, on_disk=True, catalog=read_catalog(path / _CATALOG))

    @classmethod
    def open_or_new(
        cls,
        path: str | Path,
        *,
        name: str | None = None,
        description: str = "",
        provenance: dict[str, Any] | None = None,
    ) -> Dataset:
        """The dataset in ``path`` if there is one, else a new one that nothing is written for yet.

        A new dataset is written by its first :meth:`transaction` when it
        commits; if that fails, the folder is left as it was.
        """
        path = Path(path)
        if os.path.lexists(path / _INFO):
            return cls.open(path)
        info = {
            "name": name or path.name,
            "schema_version": SCHEMA_VERSION,
            "description": description,
            "provenance": provenance or {},
        }
        return cls(path, info, on_disk=False)

    # -- reading -----------------------------------------------------------------
    @property
    def name(self) -> str:
        """The dataset's name from ``dataset.json``."""
        return str(self.info.get("name", self.path.name))

    @property
    def catalog(self) -> pd.DataFrame:
        """One row per recording, columns :data:`CATALOG_COLUMNS`."""
        if self._catalog is None:
            self._catalog = read_catalog(self.path / _CATALOG) if self._on_disk else empty_catalog()
        return self._catalog

    def __len__(self) -> int:
        return len(self.catalog)

    def __contains__(self, recording_id: object) -> bool:
        return recording_id in set(self.catalog["recording_id"])

    def ids(self) -> list[str]:
        """Recording ids in catalog order."""
        return self.catalog["recording_id"].tolist()

    def filter(self, query: str | None = None, **equals: Any) -> pd.DataFrame:
        """Catalog rows matching a :meth:`pandas.DataFrame.query` string and/or column equalities."""
        rows = self.catalog
        if query:
            try:
                rows = rows.query(query)
            except Exception as exc:  # pandas raises many kinds for a bad expression
                raise DatasetError(
                    f"invalid catalog query {query!r}: {exc}", path=self.path
                ) from None
        for column, value in equals.items():
            if column not in rows.columns:
                raise DatasetError("no such catalog column", path=self.path, field=column)
            rows = rows[rows[column] == value]
        return rows

    def read(self, recording_id: str) -> Recording:
        """Read one recording by id (one the catalog names; a symlinked file is refused)."""
        if recording_id not in self:
            raise DatasetError(f"no recording {recording_id!r}", path=self.path)
        file = self._recording_file(recording_id)
        if file.is_symlink():
            raise DatasetError(
                "recording file is a symlink; a dataset's files must lie in its folder", path=file
            )
        return read_recording_file(file)

    def read_many(
        self, ids: Iterable[str] | None = None, query: str | None = None
    ) -> Iterator[Recording]:
        """Read recordings by id, by catalog query, or all of them, lazily in catalog order."""
        if ids is None:
            ids = self.filter(query)["recording_id"].tolist()
        for recording_id in ids:
            yield self.read(recording_id)

    # -- writing -----------------------------------------------------------------
    def add(
        self,
        recordings: Iterable[Recording],
        *,
        replace: bool = False,
        wait_s: float = DEFAULT_WAIT_S,
    ) -> AddResult:
        """Add recordings in one transaction (all or nothing).

        Re-adding a recording from the same source file (same SHA-256) under the
        same id is skipped and reported in :attr:`AddResult.skipped`; with
        ``replace``, it replaces the recording of that source file instead (see
        the module docstring) and is reported in :attr:`AddResult.replaced`. The
        iterable is consumed lazily, inside the transaction, so a reader failing
        on its fifth file leaves the dataset unchanged.

        Parameters
        ----------
        recordings
            The recordings to add.
        replace
            Replace the recording of a source file that is already in the
            dataset (a file read again after its column map or calibration was
            fixed) instead of skipping it.
        wait_s
            Seconds to wait for another writer to finish (see :meth:`transaction`).

        Raises
        ------
        DatasetError
            If an id is taken by a different source file, or the same source file
            was already added under another id (different metadata) and
            ``replace`` is not set.
        DatasetBusyError
            If another writer holds the dataset for longer than ``wait_s``.
        """
        with self.transaction(replace=replace, wait_s=wait_s) as tx:
            for recording in recordings:
                tx.add(recording)
        return tx.result

    @contextlib.contextmanager
    def transaction(
        self, *, replace: bool = False, wait_s: float = DEFAULT_WAIT_S
    ) -> Iterator[_Transaction]:
        """Context manager that holds the writer lock and commits the added recordings on a clean exit.

        Waits up to ``wait_s`` seconds for another writer, then reads the
        dataset again, removes what an ended writer left behind (see the module
        docstring) and stages the recordings added through the yielded
        transaction; with ``replace``, a recording of a source file already in
        the dataset replaces that file's recording (see :meth:`add`). On an
        error, nothing it wrote remains.

        Raises
        ------
        DatasetBusyError
            If another writer holds the dataset for longer than ``wait_s``.
        """
        made = _make_folders(self.path)
        try:
            lock_was_there = os.path.lexists(self.path / LOCK_NAME)
            with writer_lock(self.path, wait_s):
                created: list[Path] = []
                try:
                    existed = self._reload()
                    if existed:
                        self._remove_stale()
                    staging = unique_folder(self.path, _STAGING_PREFIX, "")
                    try:
                        tx = _Transaction(
                            self, staging, existed=existed, created=created, replace=replace
                        )
                        yield tx
                        tx.commit()
                    finally:
                        shutil.rmtree(staging, ignore_errors=True)
                        self._catalog = None
                except BaseException:
                    # Still under the lock: a lock file removed after its release could be another writer's.
                    self._on_disk = self._on_disk and not created
                    _remove_made(
                        created[::-1] + ([] if lock_was_there else [self.path / LOCK_NAME])
                    )
                    raise
        except BaseException:
            _remove_made(made)
            raise

    def _reload(self) -> bool:
        """Read the dataset again (under the lock); whether it exists on disk."""
        if os.path.lexists(self.path / _INFO):
            fresh = Dataset.open(self.path)
            self.info, self._catalog, self._on_disk = fresh.info, fresh._catalog, True
            return True
        if self._on_disk:
            raise DatasetError("not a dataset folder any more (no dataset.json)", path=self.path)
        recordings = self.path / _RECORDINGS
        for target in (self.path / _CATALOG, recordings):
            empty_folder = target == recordings and _is_empty_folder(target)
            if os.path.lexists(target) and not empty_folder:
                raise DatasetError(
                    f"the folder has no {_INFO} but has {target.name}: it is not a dataset, "
                    "and a new one would mix with it; choose another folder",
                    path=target,
                )
        self._catalog = empty_catalog()
        return False

    def _write_skeleton(self, created: list[Path]) -> None:
        """Write ``recordings/``, an empty catalog and ``dataset.json`` (last), noting each in ``created``."""
        recordings = self.path / _RECORDINGS
        if not recordings.is_dir():
            created.append(recordings)
            recordings.mkdir()
        for name, write in (
            (_CATALOG, lambda f: write_catalog(empty_catalog(), f)),
            (
                _INFO,
                lambda f: Path(f).write_text(
                    json.dumps(self.info, indent=2, sort_keys=True) + "\n"
                ),
            ),
        ):
            created.append(self.path / name)
            write_atomic(self.path / name, write)
        self._on_disk = True

    def _recording_file(self, recording_id: str) -> Path:
        return (
            self.path
            / _RECORDINGS
            / f"{check_recording_id(recording_id, path=self.path / _CATALOG)}.parquet"
        )

    def _remove_stale(self) -> None:
        """Delete what an ended writer left behind (under the lock; see the module docstring)."""
        atomic_leftovers = tuple(f".{name}." for name in (_INFO, _CATALOG))
        with os.scandir(self.path) as entries:
            for entry in entries:
                if entry.name.startswith(_STAGING_PREFIX) and entry.is_dir(follow_symlinks=False):
                    shutil.rmtree(entry.path, ignore_errors=True)
                elif entry.name.startswith(atomic_leftovers) and entry.is_file(
                    follow_symlinks=False
                ):
                    os.unlink(entry.path)
        named = set(self.catalog["recording_id"])
        with os.scandir(self.path / _RECORDINGS) as entries:
            for entry in entries:
                stem, suffix = os.path.splitext(entry.name)
                if (
                    suffix == ".parquet"
                    and stem not in named
                    and entry.is_file(follow_symlinks=False)
                ):
                    os.unlink(entry.path)

    def __repr__(self) -> str:
        return f"<Dataset {self.name!r} at {self.path}: {len(self)} recordings>"


class _Transaction:
    """Recordings staged for one :meth:`Dataset.transaction`.

    ``existed`` says whether the dataset was on disk when the transaction took
    the lock; ``created`` collects what the commit writes for a new one;
    ``replace`` says whether a source file already in the dataset replaces its
    recording, whose id is then collected in ``removed``.
    """

    def __init__(
        self,
        dataset: Dataset,
        staging: Path,
        *,
        existed: bool,
        created: list[Path],
        replace: bool = False,
    ) -> None:
        self.dataset = dataset
        self.staging = staging
        self.existed = existed
        self.created = created
        self.replace = replace
        self.removed: list[str] = []
        self.rows: list[dict[str, Any]] = []
        self.result = AddResult()
        catalog = dataset.catalog
        self._by_id = dict(zip(catalog["recording_id"], catalog["sha256"]))
        self._by_sha: dict[str, list[str]] = {}
        for rid, sha in zip(catalog["recording_id"], catalog["sha256"]):
            if sha:
                self._by_sha.setdefault(sha, []).append(rid)

    def add(self, recording: Recording) -> str:
        """Stage one recording; return its id."""
        recording = self._relocatable(recording)
        meta = recording.meta
        rid = make_recording_id(meta)
        staged = {row["recording_id"] for row in self.rows}
        if rid in staged:
            raise DatasetError(
                f"two recordings in one ingest would both be named {rid!r}", path=meta.source_path
            )
        previous = self._by_sha.get(meta.sha256, []) if meta.sha256 else []
        replacing = self.replace and bool(previous)
        if replacing:
            self._remove_source(meta.sha256)
        if rid in self._by_id:
            if meta.sha256 and self._by_id[rid] == meta.sha256:
                self.result.skipped.append(rid)
                return rid
            raise DatasetError(
                f"recording id {rid!r} is already taken by another source file; give a distinct trial or label",
                path=meta.source_path,
            )
        if previous and not self.replace:
            raise DatasetError(
                f"this source file is already in the dataset as {previous[-1]!r} with other metadata",
                path=meta.source_path,
            )
        _write_recording(recording, self.staging / f"{rid}.parquet")
        self.rows.append(_catalog_row(rid, recording))
        (self.result.replaced if replacing else self.result.added).append(rid)
        return rid

    def _remove_source(self, sha256: str) -> None:
        """Take the recordings of one source file out of what this transaction sees; the commit drops them."""
        for rid in self._by_sha.pop(sha256):
            del self._by_id[rid]
            self.removed.append(rid)

    def _relocatable(self, recording: Recording) -> Recording:
        """Name a source file inside the dataset folder relative to it, so the folder can move."""
        source = recording.meta.source_path
        if not source:
            return recording
        root = self.dataset.path.resolve()
        path = Path(source).resolve()
        if not path.is_relative_to(root):
            return recording
        return recording.with_meta(source_path=path.relative_to(root).as_posix())

    def commit(self) -> None:
        """Move the staged files into ``recordings/`` and replace the catalog (for a new dataset, write it first)."""
        dataset = self.dataset
        if not self.existed:
            dataset._write_skeleton(self.created)
        if not self.rows:
            return
        new_rows = catalog_table(pd.DataFrame(self.rows, columns=list(CATALOG_COLUMNS)))
        kept = dataset.catalog[~dataset.catalog["recording_id"].isin(self.removed)]
        catalog = pa.concat_tables([catalog_table(kept), new_rows]).to_pandas()
        staged_catalog = self.staging / _CATALOG
        write_catalog(catalog, staged_catalog)
        new_ids = [row["recording_id"] for row in self.rows]
        kept_aside = self._keep_overwritten(set(self.removed) & set(new_ids))
        moved: list[Path] = []
        try:
            for rid in new_ids:
                target = dataset._recording_file(rid)
                os.replace(self.staging / target.name, target)
                moved.append(target)
            os.replace(staged_catalog, dataset.path / _CATALOG)
        except BaseException:
            for target in moved:
                if target in kept_aside:
                    os.replace(kept_aside[target], target)
                else:
                    target.unlink(missing_ok=True)
            raise
        for rid in set(self.removed) - set(new_ids):
            # Unnamed by the committed catalog: if this fails, the next writer removes it as stale.
            with contextlib.suppress(OSError):
                dataset._recording_file(rid).unlink()

    def _keep_overwritten(self, recording_ids: set[str]) -> dict[Path, Path]:
        """Link the files the commit will overwrite into the staging folder, to put back on failure."""
        aside = self.staging / "replaced"
        kept: dict[Path, Path] = {}
        if recording_ids:
            aside.mkdir()
        for rid in sorted(recording_ids):
            target = self.dataset._recording_file(rid)
            kept[target] = aside / target.name
            try:
                os.link(target, kept[target])
            except OSError:
                shutil.copy2(target, kept[target])
        return kept


def _catalog_row(rid: str, recording: Recording) -> dict[str, Any]:
    meta = recording.meta
    row: dict[str, Any] = {
        "recording_id": rid,
        "modality": meta.modality,
        "format": meta.format,
        "source_path": meta.source_path,
        "sha256": meta.sha256,
        "n_samples": recording.n_samples,
        "sample_rate_hz": meta.sample_rate_hz,
        "duration_s": recording.duration_s,
        "meta_json": meta.to_json(),
    }
    row.update({name: getattr(meta, name) for name in METADATA_FIELDS})
    return row


def _write_recording(recording: Recording, file: Path) -> None:
    table = pa.Table.from_pandas(recording.samples, preserve_index=False)
    metadata = dict(table.schema.metadata or {})
    metadata[_META_KEY] = recording.meta.to_json().encode()
    pq.write_table(table.replace_schema_metadata(metadata), file)


def read_recording_file(file: str | Path) -> Recording:
    """Read one ``recordings/<id>.parquet`` file on its own, metadata included."""
    file = Path(file)
    try:
        table = pq.read_table(file)
    except (OSError, pa.ArrowException) as exc:
        raise DatasetError(f"cannot read recording: {exc}", path=file) from None
    raw = (table.schema.metadata or {}).get(_META_KEY)
    if raw is None:
        raise DatasetError(
            "Parquet file carries no workbench metadata", path=file, field="workbench.meta"
        )
    return Recording(table.to_pandas(), RecordingMeta.from_json(raw.decode()))


def _read_info(path: Path) -> dict[str, Any]:
    """The checked content of ``dataset.json`` in a dataset folder."""
    for name in (_INFO, _CATALOG, _RECORDINGS):
        if (path / name).is_symlink():
            raise DatasetError(
                "is a symlink; a dataset's own files must lie in its folder", path=path / name
            )
    info_file = path / _INFO
    if not info_file.is_file():
        raise DatasetError(f"not a dataset folder (no {_INFO})", path=path)
    try:
        info = json.loads(info_file.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise DatasetError(f"invalid JSON: {exc.msg}", path=info_file, line=exc.lineno) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise DatasetError(f"cannot read: {exc}", path=info_file) from None
    if not isinstance(info, dict):
        raise DatasetError(
            f"must hold a JSON object, not {_JSON_KINDS.get(type(info), 'null')}", path=info_file
        )
    version = info.get("schema_version")
    if version != SCHEMA_VERSION:
        raise DatasetError(
            f"schema version {version!r} is not {SCHEMA_VERSION}",
            path=info_file,
            field="schema_version",
        )
    if not (path / _CATALOG).is_file():
        raise DatasetError(f"dataset has no {_CATALOG}", path=path)
    if not (path / _RECORDINGS).is_dir():
        raise DatasetError(f"dataset has no {_RECORDINGS}/ folder", path=path)
    return info


def _make_folders(path: Path) -> list[Path]:
    """Make ``path`` and its missing parents; return the folders made, deepest first."""
    missing = []
    folder = path
    while not os.path.lexists(folder):
        missing.append(folder)
        folder = folder.parent
    if not path.is_dir():
        if not missing:
            raise DatasetError("not a folder", path=path)
        path.mkdir(parents=True, exist_ok=True)
    return missing


def _is_empty_folder(path: Path) -> bool:
    return path.is_dir() and not path.is_symlink() and not any(path.iterdir())


def _remove_made(paths: list[Path]) -> None:
    """Remove files and empty folders a failed transaction made, in the order given; never a folder's content."""
    for path in paths:
        with contextlib.suppress(OSError):
            if path.is_dir() and not path.is_symlink():
                path.rmdir()
            else:
                path.unlink(missing_ok=True)
