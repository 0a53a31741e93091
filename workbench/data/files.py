"""Files and folders that any number of processes may write at once.

Both helpers name what they create with a random suffix, in the folder of
the final target, so two writers never share a temporary name and the final
:func:`os.replace` (atomic on one file system) is the only step that touches
the target. What they create has the usual permissions (the process's umask
applies), unlike :func:`tempfile.mkstemp` and :func:`tempfile.mkdtemp`, whose
owner-only files would end up as results other users cannot read.
"""

from __future__ import annotations

import os
import uuid
from collections.abc import Callable
from pathlib import Path

__all__ = ["unique_folder", "write_atomic"]


def write_atomic(target: Path, write: Callable[[str], object]) -> None:
    """Write ``target`` through a temporary file of a unique name in the same folder, then :func:`os.replace`.

    Readers see either no file or a whole one. ``write`` is called with the
    temporary file's path (``.<name>.<random hex>.tmp``); on an error the
    temporary file is removed and the target is left as it was.
    """
    tmp = target.with_name(f".{target.name}.{uuid.uuid4().hex}.tmp")
    try:
        write(str(tmp))
        os.replace(tmp, target)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def unique_folder(parent: Path, prefix: str, suffix: str) -> Path:
    """Make and return the new, empty folder ``parent/<prefix><random hex><suffix>``."""
    while True:
        folder = parent / f"{prefix}{uuid.uuid4().hex[:12]}{suffix}"
        try:
            folder.mkdir()
        except FileExistsError:
            continue
        return folder
