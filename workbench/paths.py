"""Where the project's folders are: the root holding ``analyses/``, ``datasets/`` and ``reports/``."""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["ROOT_ENV", "project_root"]

#: Environment variable naming the project root.
ROOT_ENV = "WORKBENCH_ROOT"


def project_root() -> Path:
    """The folder holding ``analyses/``, ``datasets/`` and ``reports/``.

    ``$WORKBENCH_ROOT`` if set; else the nearest folder at or above the current
    one that has ``analyses/``; else the source tree the package was installed
    from (an editable install).
    """
    if os.environ.get(ROOT_ENV):
        return Path(os.environ[ROOT_ENV]).resolve()
    here = Path.cwd().resolve()
    for folder in (here, *here.parents):
        if (folder / "analyses").is_dir() and (folder / "pyproject.toml").is_file():
            return folder
    return Path(__file__).resolve().parents[1]
