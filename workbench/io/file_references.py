"""Files named inside other files: a header's layout, a column map's calibration.

A recording or a column-map (spec) file may name another file it needs. Such a
name comes from the file's content, not from the person running the reader,
so it may only reach files in the folder of the file that names it (or below):
a relative path that, with every ``..`` and symbolic link resolved, stays
inside that folder. Absolute paths, ``..`` that climbs out, and links that
point out are refused, so a file cannot make a reader open ``/etc/passwd`` or
a neighbour's data. Paths the user gives as reader options are not confined.
"""

from __future__ import annotations

import os
import re
from pathlib import Path, PurePosixPath, PureWindowsPath

from workbench.errors import IngestError

__all__ = ["key_line", "referenced_file"]


def referenced_file(
    name: str,
    base: str | Path,
    *,
    field: str,
    path: str | Path | None = None,
    line: int | None = None,
) -> Path:
    """The file that ``name``, read from a file in folder ``base``, refers to.

    Parameters
    ----------
    name
        The path as the file writes it, relative to ``base``.
    base
        Folder of the file that holds the reference.
    field
        The header key or field the name was read from (for errors).
    path, line
        The file holding the reference and the 1-based line of the reference,
        where known (for errors).

    Returns
    -------
    pathlib.Path
        ``base / name``, an existing regular file inside ``base`` once links
        are resolved.

    Raises
    ------
    IngestError
        Naming ``path``, ``line`` and ``field``: ``name`` is empty or absolute,
        leaves ``base`` (through ``..`` or a symbolic link), or is not a file.
    """
    where = {"path": path, "line": line, "field": field}
    text = str(name)
    if not text.strip():
        raise IngestError("names no file", **where)
    if "\x00" in text:
        raise IngestError(f"{text!r} holds a NUL character, which no file name can", **where)
    if PurePosixPath(text).is_absolute() or PureWindowsPath(text).anchor:
        raise IngestError(
            f"{text!r} is an absolute path; a file may only name files in its own folder", **where
        )
    folder = Path(base).resolve()
    target = Path(base) / text
    try:
        resolved = target.resolve()
    except (OSError, RuntimeError) as exc:  # a loop of links
        raise IngestError(f"{text!r} cannot be resolved: {exc}", **where) from None
    if not resolved.is_relative_to(folder):
        raise IngestError(
            f"{text!r} leads outside the folder of the file that names it ({folder})", **where
        )
    try:  # the file the system opens by that name must be the one checked: Path.resolve applies
        # ``..`` after following a link, the system does not (``link_to_a_file/../x`` names no file)
        opened = target.is_file() and os.path.samefile(target, resolved)
    except OSError:
        opened = False
    if not opened:
        raise IngestError(
            f"{text!r} is not a file in the folder of the file that names it", **where
        )
    return target


def key_line(text: str, key: str) -> int | None:
    """The 1-based line of ``text`` (a TOML or JSON document) where ``key`` is set first; ``None`` if none is."""
    pattern = re.compile(
        rf"""^\s*["']?{re.escape(key)}["']?\s*[=:]|[{{,]\s*["']{re.escape(key)}["']\s*:"""
    )
    for number, line in enumerate(text.splitlines(), start=1):
        if pattern.search(line):
            return number
    return None
