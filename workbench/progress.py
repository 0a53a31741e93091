"""Progress reporting for long work, silenced by ``--quiet``.

Progress goes to standard error through :mod:`rich`, so standard output stays
clean for tables, and only when standard error is a terminal (a log file gets
no bars). Whether bars are shown is one process-wide switch,
:func:`set_quiet`, which the command line sets from ``--quiet``; the
environment variable ``WORKBENCH_QUIET=1`` sets it for child processes and
scripts run on their own.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

_state = {"quiet": os.environ.get("WORKBENCH_QUIET", "") not in ("", "0")}


def set_quiet(quiet: bool) -> None:
    """Switch progress output off (``True``) or on for this process and its children."""
    _state["quiet"] = bool(quiet)
    os.environ["WORKBENCH_QUIET"] = "1" if quiet else "0"


def is_quiet() -> bool:
    """Whether progress output is switched off."""
    return _state["quiet"]


class _Bar:
    def __init__(self, progress: Progress | None, task: int | None) -> None:
        self._progress = progress
        self._task = task

    def advance(self, steps: int = 1) -> None:
        """Mark ``steps`` more items done."""
        if self._progress is not None:
            self._progress.advance(self._task, steps)


@contextlib.contextmanager
def progress_bar(total: int | None, desc: str) -> Iterator[_Bar]:
    """A progress bar on standard error for ``total`` items; nothing when quiet or off a terminal."""
    console = Console(stderr=True)
    if is_quiet() or not console.is_terminal:
        yield _Bar(None, None)
        return
    progress = Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        console=console,
        transient=True,
    )
    with progress:
        yield _Bar(progress, progress.add_task(desc, total=total))
