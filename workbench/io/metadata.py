"""Labels for recordings: from a manifest, a file-name pattern or ``key=value`` pairs.

A recording's labels are the :data:`~workbench.data.METADATA_FIELDS`
(``subject``, ``object``, ``grasp_type``, ``trial``, ``task``, ``device``).
They come from three sources, merged by :func:`merge_meta` with this
precedence (later wins):

1. a **file-name pattern** such as ``'{subject}_{object}_{grasp_type}_t{trial}'``,
   matched against the file stem (:func:`parse_name_pattern`); a name that
   splits in more than one way is refused unless known label values (the grasp
   taxonomy) leave one split;
2. a **manifest**, a CSV file with a ``file`` column and one column per label
   (:func:`read_manifest`), matched to the files by name or relative path
   (:func:`match_manifest`);
3. explicit **key=value pairs** (:func:`parse_meta_pairs`), e.g. from the
   command line's ``--meta subject=s01``.

A label that is missing or empty in a source leaves the value of a source of
lower precedence in place. ``trial`` is always an integer from 0 to
:data:`~workbench.data.MAX_TRIAL`; every other label is text.
:func:`recording_labels` checks and types one label mapping.
"""

from __future__ import annotations

import csv
import functools
import numbers
import os
import re
from collections.abc import Callable, Collection, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from workbench.data import MAX_TRIAL, METADATA_FIELDS
from workbench.errors import IngestError, UsageError

#: Labels whose values are integers; all others are text.
INTEGER_FIELDS = frozenset({"trial"})

_PLACEHOLDER = re.compile(r"\{([^{}]*)\}")
_DIGITS = re.compile(r"[0-9]+")


def _typed(key: str, text: str, **where: Any) -> str | int:
    """The value of label ``key`` given as ``text`` (``trial`` as an integer)."""
    if key not in INTEGER_FIELDS:
        return text
    try:
        value = int(text)
    except ValueError:
        raise UsageError(f"{key} must be an integer, got {text!r}", field=key, **where) from None
    if value < 0:
        raise UsageError(f"{key} must not be negative, got {value}", field=key, **where)
    if value > MAX_TRIAL:
        raise UsageError(f"{key} must be at most {MAX_TRIAL}, got {value}", field=key, **where)
    return value


def _check_key(key: str, error: type[Exception] = UsageError, **where: Any) -> None:
    if key not in METADATA_FIELDS:
        raise error(
            f"unknown label {key!r}; labels are {', '.join(METADATA_FIELDS)}", field=key, **where
        )


def recording_labels(meta: Mapping[str, Any] | None) -> dict[str, Any]:
    """Check a label mapping and return it with empty values dropped.

    Parameters
    ----------
    meta
        Label -> value, as a reader receives it from
        :func:`~workbench.io.read_recording`.

    Returns
    -------
    dict
        The non-empty labels; ``trial`` converted to ``int``, the others to ``str``.

    Raises
    ------
    UsageError
        For a key that is not one of :data:`~workbench.data.METADATA_FIELDS`,
        or a ``trial`` that is not a non-negative integer.
    """
    labels: dict[str, Any] = {}
    for key, value in (meta or {}).items():
        _check_key(key)
        if value is None or value == "":
            continue
        if key in INTEGER_FIELDS:
            if isinstance(value, bool) or not isinstance(value, (numbers.Integral, str)):
                raise UsageError(f"{key} must be an integer, got {value!r}", field=key)
            labels[key] = _typed(key, str(value))
        else:
            labels[key] = str(value)
    return labels


def parse_meta_pairs(pairs: Iterable[str]) -> dict[str, str | int]:
    """Labels from ``key=value`` texts such as ``["subject=s01", "trial=3"]``.

    Parameters
    ----------
    pairs
        Texts of the form ``key=value``; the value may contain ``=``.

    Returns
    -------
    dict
        Label -> value (``trial`` as ``int``).

    Raises
    ------
    UsageError
        For a text without ``=``, an unknown key, a key given twice, or a
        ``trial`` that is not an integer.
    """
    labels: dict[str, str | int] = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        key = key.strip()
        if not sep or not key:
            raise UsageError(f"metadata must be given as key=value, got {pair!r}")
        _check_key(key)
        if key in labels:
            raise UsageError("label given twice", field=key)
        labels[key] = _typed(key, value.strip())
    return labels


def parse_name_pattern(
    pattern: str, vocabularies: Mapping[str, Collection[str]] | None = None
) -> Callable[[str | Path], dict[str, str | int]]:
    """A function that reads labels from a file name, e.g. ``'{subject}_{object}_t{trial}'``.

    Each ``{label}`` matches one or more characters (``{trial}``: one or more
    digits); the rest of the pattern must appear literally. The whole file stem
    (the name without its last suffix) must match, in exactly one way: with
    ``'{subject}_{object}_{grasp_type}_t{trial}'`` the stem
    ``s01_bottle_cap_tripod_t1`` splits as object ``bottle``, grasp type
    ``cap_tripod`` or as object ``bottle_cap``, grasp type ``tripod``. When a
    stem splits in more than one way, the splits whose values all lie in
    ``vocabularies`` (for the labels it names) are kept; if exactly one is
    left it is taken, otherwise the file is refused.

    Parameters
    ----------
    pattern
        The pattern, with placeholders naming labels from
        :data:`~workbench.data.METADATA_FIELDS`, each at most once.
    vocabularies
        Known values of some labels, e.g. ``{"grasp_type": the taxonomy's ids}``,
        used only to choose between the splits of an ambiguous name.

    Returns
    -------
    callable
        ``labels(path) -> dict``; raises :class:`IngestError` naming the file
        when its stem does not match, or matches in more than one way that the
        vocabularies do not settle.

    Raises
    ------
    UsageError
        For an unknown or repeated placeholder, a pattern without any, or
        unbalanced braces.
    """
    keys = _PLACEHOLDER.findall(pattern)
    if not keys:
        raise UsageError(f"name pattern {pattern!r} has no {{label}} placeholder")
    literals = _PLACEHOLDER.split(pattern)[::2]
    if any("{" in part or "}" in part for part in literals):
        raise UsageError(f"name pattern {pattern!r} has unbalanced braces")
    for key in keys:
        _check_key(key)
    if len(set(keys)) != len(keys):
        raise UsageError(f"name pattern {pattern!r} names a label twice")
    known = {key: frozenset(values) for key, values in (vocabularies or {}).items() if key in keys}

    def labels(path: str | Path) -> dict[str, str | int]:
        stem = Path(path).stem
        splits = _splits(stem, tuple(literals), tuple(keys), {})
        if not splits:
            raise IngestError(
                f"file name {stem!r} does not match the pattern {pattern!r}", path=path
            )
        if len(splits) > 1 and known:
            splits = _splits(stem, tuple(literals), tuple(keys), known) or splits
        if len(splits) > 1:
            raise IngestError(_ambiguity(stem, pattern, splits, known), path=path)
        return {key: _typed(key, value, path=path) for key, value in splits[0].items()}

    return labels


def _splits(
    stem: str, literals: tuple[str, ...], keys: tuple[str, ...], known: Mapping[str, frozenset[str]]
) -> list[dict[str, str]]:
    """Up to two ways ``stem`` matches the pattern ``literals[0] {keys[0]} literals[1] ...``.

    Dynamic programming over (placeholder, position), so the cost stays
    quadratic in the stem's length however many splits exist.
    """

    @functools.cache
    def rest(index: int, start: int) -> tuple[tuple[str, ...], ...]:
        if index == len(keys):
            return ((),) if start == len(stem) else ()
        key, literal, found = keys[index], literals[index + 1], []
        for end in range(start + 1, len(stem) - len(literal) + 1):
            if not stem.startswith(literal, end):
                continue
            value = stem[start:end]
            if not _fits(key, value, known):
                continue
            for tail in rest(index + 1, end + len(literal)):
                found.append((value, *tail))
                if len(found) == 2:
                    return tuple(found)
        return tuple(found)

    if not stem.startswith(literals[0]):
        return []
    return [dict(zip(keys, values)) for values in rest(0, len(literals[0]))]


def _fits(key: str, value: str, known: Mapping[str, frozenset[str]]) -> bool:
    if key in INTEGER_FIELDS and not _DIGITS.fullmatch(value):
        return False
    return key not in known or value in known[key]


def _ambiguity(
    stem: str, pattern: str, splits: list[dict[str, str]], known: Mapping[str, frozenset[str]]
) -> str:
    shown = " or ".join(
        "(" + ", ".join(f"{k}={v!r}" for k, v in split.items()) + ")" for split in splits
    )
    settled = f"; known {' and '.join(known)} values do not settle it" if known else ""
    return (
        f"file name {stem!r} matches the pattern {pattern!r} in more than one way: {shown}{settled}; "
        "use a separator no label contains, or give the labels in a --manifest"
    )


@dataclass(frozen=True)
class ManifestRow:
    """One row of a manifest: its 1-based line, the ``file`` cell and the labels."""

    line: int
    file: str
    labels: dict[str, str | int]


def read_manifest(path: str | Path) -> dict[str, dict[str, str | int]]:
    """Labels per file from a manifest CSV, keyed by the ``file`` cell.

    The manifest has a header row with a ``file`` column and any of the
    :data:`~workbench.data.METADATA_FIELDS` as further columns; each following
    row gives one file's labels. Files are keyed by their name as written in
    the ``file`` column (a bare name or a relative path); empty cells are
    labels left unknown. :func:`match_manifest` matches the rows to files.

    Parameters
    ----------
    path
        The manifest file (UTF-8, comma-delimited, a BOM is accepted).

    Returns
    -------
    dict
        File name -> labels (``trial`` as ``int``).

    Raises
    ------
    IngestError
        Naming the manifest and its 1-based line: no header or no ``file``
        column, an unknown column, a row with the wrong number of cells, an
        empty or repeated file name, a ``trial`` that is not an integer.
    """
    return {row.file: row.labels for row in manifest_rows(path)}


def manifest_rows(path: str | Path) -> list[ManifestRow]:
    """The rows of a manifest CSV, in file order; see :func:`read_manifest` for the format and errors."""
    try:
        text = Path(path).read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise IngestError(f"cannot read manifest: {exc}", path=path) from None
    rows = list(csv.reader(text.splitlines()))
    if not rows or not any(cell.strip() for cell in rows[0]):
        raise IngestError("manifest has no header row", path=path, line=1)
    header = [cell.strip() for cell in rows[0]]
    if "file" not in header:
        raise IngestError("manifest has no 'file' column", path=path, line=1, field="file")
    for column in header:
        if column != "file":
            _check_key(column, IngestError, path=path, line=1)
    if len(set(header)) != len(header):
        raise IngestError("manifest names a column twice", path=path, line=1)
    manifest: dict[str, ManifestRow] = {}
    for number, row in enumerate(rows[1:], start=2):
        if not any(cell.strip() for cell in row):
            continue
        if len(row) != len(header):
            raise IngestError(
                f"row has {len(row)} cells, the header has {len(header)}", path=path, line=number
            )
        cells = dict(zip(header, (cell.strip() for cell in row)))
        name = cells.pop("file")
        if not name:
            raise IngestError("empty file name", path=path, line=number, field="file")
        if name in manifest:
            raise IngestError(
                f"file {name!r} is listed twice", path=path, line=number, field="file"
            )
        try:
            manifest[name] = ManifestRow(
                number, name, {k: _typed(k, v) for k, v in cells.items() if v}
            )
        except UsageError as exc:
            raise IngestError(exc.message, path=path, line=number, field=exc.field) from None
    return list(manifest.values())


@dataclass(frozen=True)
class ManifestMatch:
    """The labels a manifest gives each file, and the rows that named no file given."""

    labels: dict[Path, dict[str, str | int]]
    unmatched: tuple[ManifestRow, ...]

    def warning(self, manifest: str | Path) -> str | None:
        """One line about the rows that matched no file, or ``None`` if every row matched."""
        if not self.unmatched:
            return None
        shown = ", ".join(f"{row.file!r} (line {row.line})" for row in self.unmatched[:3])
        more = f" and {len(self.unmatched) - 3} more" if len(self.unmatched) > 3 else ""
        return f"{manifest}: {len(self.unmatched)} row(s) matched no file given: {shown}{more}"


def match_manifest(path: str | Path, files: Sequence[str | Path]) -> ManifestMatch:
    """Match the rows of a manifest to the files given.

    A row names a file by its bare name (matching a file of that name in any
    folder) or by a path, absolute or relative to the manifest's folder or to
    the current folder (``raw/a.csv``). Paths are compared after resolving
    ``..`` and symlinks.

    Parameters
    ----------
    path
        The manifest.
    files
        The files being ingested.

    Returns
    -------
    ManifestMatch
        Labels per file (keyed by the paths as given) and the rows that
        matched none of them; such rows are not an error, since one manifest
        often describes more files than one ingest reads.

    Raises
    ------
    IngestError
        Naming the manifest: a file that no row names (it would be ingested
        without its labels), a row that matches several files, a file that
        several rows match.
    """
    path = Path(path)
    rows = manifest_rows(path)
    resolved = {Path(file): _resolved(Path(file)) for file in files}
    labels: dict[Path, dict[str, str | int]] = {}
    line_of: dict[Path, int] = {}
    unmatched = []
    for row in rows:
        key = Path(row.file)
        places = (
            {_resolved(key)}
            if key.is_absolute()
            else {_resolved(path.parent / key), _resolved(Path.cwd() / key)}
        )
        bare = len(key.parts) == 1
        matched = [
            file
            for file, real in resolved.items()
            if real in places or (bare and file.name == row.file)
        ]
        if len(matched) > 1:
            raise IngestError(
                f"row {row.file!r} matches {len(matched)} of the files given ({matched[0]}, {matched[1]}); "
                "name the file by its path relative to the manifest",
                path=path,
                line=row.line,
                field="file",
            )
        if not matched:
            unmatched.append(row)
            continue
        file = matched[0]
        if file in labels:
            raise IngestError(
                f"the file {file} is also matched by the row on line {line_of[file]}",
                path=path,
                line=row.line,
                field="file",
            )
        labels[file], line_of[file] = row.labels, row.line
    missing = [file for file in resolved if file not in labels]
    if missing:
        shown = ", ".join(str(file) for file in missing[:3]) + (
            f" and {len(missing) - 3} more" if len(missing) > 3 else ""
        )
        raise IngestError(
            f"no row names {len(missing)} of the files given: {shown} (a row names a file by its name, or by its "
            "path relative to the manifest's folder or the current folder)",
            path=path,
            field="file",
        )
    return ManifestMatch(labels, tuple(unmatched))


def _resolved(path: Path) -> Path:
    return Path(os.path.realpath(path))


def merge_meta(*sources: Mapping[str, Any] | None) -> dict[str, Any]:
    """Merge label sources; later sources win, empty values never override.

    Call as ``merge_meta(from_pattern, from_manifest, from_pairs)`` for the
    workbench's precedence: explicit ``key=value`` > manifest > name pattern.

    Parameters
    ----------
    *sources
        Label mappings in increasing precedence; ``None`` entries are skipped.

    Returns
    -------
    dict
        The merged, checked labels (see :func:`recording_labels`).
    """
    merged: dict[str, Any] = {}
    for source in sources:
        merged.update(recording_labels(source))
    return merged
