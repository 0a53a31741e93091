"""The physics engine module, :mod:`pybullet`, imported without its banner.

pybullet's C extension writes ``pybullet build time: ...`` straight to the
process's standard error when it is imported, in every worker process of a
parallel run and whatever ``--quiet`` says. Every module of the workbench
imports the engine from here (``from workbench.sim.engine import pybullet as p``),
which imports it with that descriptor sent to the null device.
:func:`native_output_silenced` does the same for other chatty engine calls
(V-HACD prints its progress on the standard output).
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import sys
from collections.abc import Iterator

__all__ = ["native_output_silenced", "pybullet"]


def _flush_all() -> None:
    """Flush Python's and the C library's buffered output streams."""
    for stream in (sys.stdout, sys.stderr):
        if stream is not None:
            stream.flush()
    if os.name == "posix":
        ctypes.CDLL(None).fflush(None)


@contextlib.contextmanager
def native_output_silenced(fd: int) -> Iterator[None]:
    """Send what is written to the file descriptor ``fd`` (native code included) to the null device.

    Buffered output is flushed on entry (so nothing written before is lost)
    and before ``fd`` is restored (so what native code left in the C
    library's buffer is dropped rather than printed later).

    Parameters
    ----------
    fd
        1 for the standard output, 2 for the standard error.
    """
    _flush_all()
    saved = os.dup(fd)
    try:
        with open(os.devnull, "wb") as null:
            os.dup2(null.fileno(), fd)
        yield
    finally:
        _flush_all()
        os.dup2(saved, fd)
        os.close(saved)


with native_output_silenced(2):
    import pybullet
