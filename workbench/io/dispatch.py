"""Reading a file with the right reader: formats found by id or by content.

The formats are the rows of :data:`~workbench.io.format_table.FORMATS`.

:func:`read_recording` is the one entry point the command line and the
synthetic-data pipeline use: it detects the format when none is given, refuses a
file that is not what ``format`` says, and adds the caller's metadata labels.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from workbench.data import MODALITIES, Recording
from workbench.errors import FormatError, UsageError
from workbench.io.format_table import FORMATS, Format

#: How many bytes of a file ``sniff`` functions see.
SNIFF_BYTES = 4096


def formats(modality: str | None = None) -> list[Format]:
    """The formats of :data:`~workbench.io.format_table.FORMATS`, optionally of one modality, in table order."""
    return [f for f in FORMATS.values() if modality is None or f.modality == modality]


def get_format(format_id: str, modality: str | None = None) -> Format:
    """The format with this id; a :class:`UsageError` lists the valid ids otherwise."""
    fmt = FORMATS.get(format_id)
    if fmt is None or (modality is not None and fmt.modality != modality):
        valid = ", ".join(f.id for f in formats(modality))
        raise UsageError(
            f"unknown {modality or ''} format {format_id!r}; valid formats: {valid}".replace(
                "  ", " "
            )
        )
    return fmt


def detect_format(path: str | Path, modality: str | None = None) -> Format:
    """The format whose ``sniff`` recognises the file's content.

    Raises
    ------
    FormatError
        If no format (of ``modality``) recognises the file, or the
        file is empty or unreadable.
    """
    path = Path(path)
    head = _head(path)
    matches = [f for f in formats(modality) if f.detectable and f.sniff(head, path)]
    if not matches:
        kinds = f"{modality} " if modality else ""
        raise FormatError(
            f"content does not identify a known {kinds}format; name one with --format "
            f"({', '.join(f.id for f in formats(modality))})",
            path=path,
        )
    return matches[0]


def common_format(paths: Sequence[str | Path], modality: str | None = None) -> Format:
    """The one format every file of ``paths`` is detected as.

    Reader options given without a format id are for this format's reader.

    Raises
    ------
    FormatError
        For a file no format recognises, naming the file.
    UsageError
        If the files are detected as different formats, naming each with its
        number of files.
    """
    found: dict[str, int] = {}
    for path in paths:
        format_id = detect_format(path, modality).id
        found[format_id] = found.get(format_id, 0) + 1
    if len(found) > 1:
        kinds = ", ".join(
            f"{format_id} ({n} file{'s' if n > 1 else ''})"
            for format_id, n in sorted(found.items())
        )
        raise UsageError(
            f"the files are detected as different formats, {kinds}, and reader options (-o) "
            "are for one reader; pass --format to name it, and ingest the others separately"
        )
    return FORMATS[next(iter(found))]


def read_recording(
    path: str | Path,
    modality: str,
    *,
    format: str | None = None,
    meta: Mapping[str, Any] | None = None,
    **options: Any,
) -> Recording:
    """Read one file of ``modality`` into a Recording.

    Parameters
    ----------
    path
        The source file.
    modality
        ``glove``, ``tactile``, ``haptic`` or ``mocap``.
    format
        A format id; detected from the content when ``None``. When given, the
        file's content must not contradict it.
    meta
        Labels to attach (subject, object, grasp_type, trial, task, device, ...).
    **options
        Reader options (see the format's ``options``).
    """
    if modality not in MODALITIES:
        raise UsageError(f"unknown modality {modality!r}; expected one of {', '.join(MODALITIES)}")
    path = Path(path)
    if format is None:
        fmt = detect_format(path, modality)
    else:
        fmt = get_format(format, modality)
        head = _head(path)
        if not fmt.sniff(head, path):
            others = [
                f.id for f in formats() if f is not fmt and f.detectable and f.sniff(head, path)
            ]
            hint = f" (it looks like {others[0]})" if others else ""
            raise FormatError(f"file is not {fmt.id}{hint}", path=path)
    unknown = set(options) - set(fmt.options)
    if unknown:
        raise UsageError(
            f"format {fmt.id} has no option {sorted(unknown)[0]!r}; options: {', '.join(fmt.options) or 'none'}"
        )
    return fmt.read(path, meta=dict(meta or {}), **options)


def parse_options(fmt: Format, pairs: Mapping[str, str]) -> dict[str, Any]:
    """Convert command-line ``key=value`` texts with the format's converters."""
    parsed = {}
    for key, text in pairs.items():
        if key not in fmt.options:
            raise UsageError(
                f"format {fmt.id} has no option {key!r}; options: {', '.join(fmt.options) or 'none'}"
            )
        try:
            parsed[key] = fmt.options[key](text)
        except ValueError as exc:
            raise UsageError(f"option {key}={text!r} for format {fmt.id}: {exc}") from None
    return parsed


def _head(path: Path) -> bytes:
    try:
        with open(path, "rb") as handle:
            head = handle.read(SNIFF_BYTES)
    except OSError as exc:
        raise FormatError(f"cannot read file: {exc.strerror}", path=path) from None
    if not head:
        raise FormatError("file is empty", path=path)
    return head
