"""One writer at a time: the exclusive lock on a dataset folder.

Every write to a dataset (making it, a transaction, removing what an ended
writer left behind) happens while the writer holds the lock on
``<dataset>/.lock``. The lock is a :class:`filelock.FileLock`, an ``flock`` on
Unix: the kernel releases it when its process ends, however it ends, so a
killed writer never leaves a dataset locked. The lock file itself is empty and
stays in place; it is never a symlink (it is opened with ``O_NOFOLLOW``).

A second writer waits for the lock, up to a bound, and then raises
:class:`~workbench.errors.DatasetBusyError`. Readers take no lock: the catalog
is replaced atomically, so a reader sees either the old or the new catalog,
and every file either catalog names exists.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator
from pathlib import Path
from typing import Final

import filelock

from workbench.errors import DatasetBusyError, DatasetError, UsageError

#: Name of the lock file inside a dataset folder.
LOCK_NAME: Final[str] = ".lock"

#: Seconds a writer waits for another writer to finish, unless told otherwise.
DEFAULT_WAIT_S: Final[float] = 300.0


@contextlib.contextmanager
def writer_lock(folder: Path, wait_s: float = DEFAULT_WAIT_S) -> Iterator[None]:
    """Hold the exclusive writer lock of the dataset in ``folder``.

    Parameters
    ----------
    folder
        The dataset folder; it must exist.
    wait_s
        Seconds to wait for another writer to release the lock (0: try once).

    Raises
    ------
    DatasetBusyError
        If another process still holds the lock after ``wait_s`` seconds.
    DatasetError
        If the lock file cannot be opened (a symlink, no permission).
    UsageError
        If ``wait_s`` is negative or not a number.
    """
    if not isinstance(wait_s, (int, float)) or math.isnan(wait_s) or wait_s < 0:
        raise UsageError(
            f"the wait for the dataset lock must be 0 or more seconds, got {wait_s!r}", field="wait"
        )
    lock_file = folder / LOCK_NAME
    lock = filelock.FileLock(lock_file, timeout=wait_s, thread_local=False)
    try:
        lock.acquire()
    except filelock.Timeout:
        raise DatasetBusyError(
            f"another process is writing to this dataset; gave up after waiting {wait_s:g} s (wait longer with --wait)",
            path=folder,
        ) from None
    except OSError as exc:
        raise DatasetError(
            f"cannot take the writer lock: {exc.strerror or exc}", path=lock_file
        ) from None
    try:
        yield
    finally:
        lock.release()
