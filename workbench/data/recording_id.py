"""Recording ids: readable, unique, and safe as file names.

An id is the modality followed by the labels that are known, joined by ``-``:
``glove-s01-mug-medium_wrap-t03``. Each label becomes one part of lower-case
``[a-z0-9_]``:

- accents are taken off (Unicode NFKD: ``é`` -> ``e``), other characters are
  folded to ``_`` (``"Take 12"`` -> ``take_12``);
- a label with characters that have no ASCII form (``日本``), that folds to
  nothing, or that is longer than :data:`MAX_PART_LENGTH` keeps what it can
  (cut to fit) and ends in ``_`` plus the first 8 hex digits of the SHA-256 of
  the label, so two such labels still give two ids;
- the trial is ``t`` and at least two digits; it must lie in
  ``0..``:data:`MAX_TRIAL`, what the catalog's 64-bit column can hold.

:func:`check_recording_id` is the rule every id obeys, new or read from a
catalog, so an id never names a path outside ``recordings/``.
"""

from __future__ import annotations

import hashlib
import re
import unicodedata
from pathlib import Path
from typing import Final

from workbench.data.recording import RecordingMeta
from workbench.errors import DatasetError

#: Largest trial number the catalog can store (a signed 64-bit integer).
MAX_TRIAL: Final[int] = 2**63 - 1

#: Longest part of an id made from one label, hash suffix included.
MAX_PART_LENGTH: Final[int] = 48

#: Longest id; ``<id>.parquet`` then fits the 255-byte file-name limit of common file systems.
MAX_ID_LENGTH: Final[int] = 200

_SLUG = re.compile(r"[^a-z0-9]+")
_ID = re.compile(r"[a-z0-9_]+(?:-[a-z0-9_]+)*")
_HASH_DIGITS: Final[int] = 8


def slug(text: str) -> str:
    """Lower-case, ``[a-z0-9_]`` only, runs of other characters folded to ``_``."""
    return _SLUG.sub("_", str(text).lower()).strip("_")


def id_part(label: str) -> str:
    """One part of a recording id made from a label (see the module docstring).

    Examples
    --------
    >>> id_part("Medium wrap"), id_part("Café")
    ('medium_wrap', 'cafe')
    >>> id_part("日本")
    'cf2abf0c'
    """
    text = str(label)
    decomposed = unicodedata.normalize("NFKD", text)
    lost = any(not ch.isascii() and not unicodedata.combining(ch) for ch in decomposed)
    part = slug("".join(ch for ch in decomposed if ch.isascii()))
    if lost or not part or len(part) > MAX_PART_LENGTH:
        digest = hashlib.sha256(text.encode("utf-8")).hexdigest()[:_HASH_DIGITS]
        kept = part[: MAX_PART_LENGTH - _HASH_DIGITS - 1].rstrip("_")
        part = f"{kept}_{digest}" if kept else digest
    return part


def check_trial(trial: int, *, path: str | Path | None = None) -> int:
    """``trial`` if the catalog can store it, else a :class:`DatasetError` naming the field."""
    if not 0 <= trial <= MAX_TRIAL:
        raise DatasetError(f"trial {trial} is outside 0..{MAX_TRIAL}", path=path, field="trial")
    return trial


def make_recording_id(meta: RecordingMeta) -> str:
    """A stable, readable id such as ``glove-s01-mug-medium_wrap-t03``.

    Built from the modality, subject, object, grasp type or task and trial,
    whichever are known. When none of them is known the source file's stem
    stands in, so ids stay unique for unlabelled files.

    Raises
    ------
    DatasetError
        For a trial the catalog cannot store, or an unlabelled recording
        without a source path.
    """
    parts = [meta.modality]
    labels = [meta.subject, meta.object, meta.grasp_type or meta.task]
    parts += [id_part(x) for x in labels if x not in (None, "")]
    if meta.trial is not None:
        parts.append(f"t{check_trial(int(meta.trial), path=meta.source_path):02d}")
    if len(parts) == 1:
        if not meta.source_path:
            raise DatasetError("a recording without labels needs a source path to be named")
        parts.append(id_part(Path(meta.source_path).stem))
    return check_recording_id("-".join(parts), path=meta.source_path)


def check_recording_id(recording_id: object, *, path: str | Path | None = None) -> str:
    """``recording_id`` if it is a valid id, else a :class:`DatasetError` naming ``path`` and the id.

    A valid id is at most :data:`MAX_ID_LENGTH` characters of ``[a-z0-9_]``
    in parts joined by single ``-``: no separator, no dot, nothing that
    could lead out of ``recordings/``.
    """
    if (
        not isinstance(recording_id, str)
        or len(recording_id) > MAX_ID_LENGTH
        or not _ID.fullmatch(recording_id)
    ):
        raise DatasetError(
            f"invalid recording id {recording_id!r}: ids are at most {MAX_ID_LENGTH} characters of "
            "[a-z0-9_] in parts joined by '-'",
            path=path,
            field="recording_id",
        )
    return recording_id
