"""The folder of generated files the engine reads (URDFs, convex mesh pieces).

Each file is named by a hash of what it holds, so a name, once written, never
changes meaning and any process may reuse it. Any number of processes (the
workers of one run, or several runs) may build the same file at once: each
writes its own temporary file in the cache folder and renames it onto the
name with :func:`os.replace`, which is atomic, so a reader sees either no file
or a whole one, and the last writer's identical bytes win.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path

from workbench.data import write_atomic

__all__ = ["CACHE_ENV", "cache_dir", "cached_file"]

#: Environment variable naming the cache folder of generated files.
CACHE_ENV = "WORKBENCH_SIM_CACHE"


def cache_dir() -> Path:
    """Folder for generated URDF and mesh files (``$WORKBENCH_SIM_CACHE`` or a temp folder)."""
    path = Path(os.environ.get(CACHE_ENV) or Path(tempfile.gettempdir()) / "workbench_sim")
    path.mkdir(parents=True, exist_ok=True)
    return path


def cached_file(name: str, write: Callable[[str], None]) -> Path:
    """Path of the cache file ``name``, made by ``write`` if it is missing.

    Parameters
    ----------
    name
        File name in :func:`cache_dir`; it should carry a hash of the content.
    write
        Writes the whole content to the path it is given (a unique temporary
        file in the cache folder, renamed onto ``name`` once ``write``
        returns; removed if it raises).

    Returns
    -------
    pathlib.Path
        ``cache_dir() / name``.
    """
    path = cache_dir() / name
    if not path.exists():
        write_atomic(path, write)
    return path
