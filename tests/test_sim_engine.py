"""The engine is imported without its banner, in the main process and in every worker."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import pytest


def test_workers_importing_the_engine_print_nothing():
    script = textwrap.dedent("""
        from workbench.parallel import parallel_map

        def load(item):
            import workbench.sim  # noqa: F401
            return item

        assert parallel_map(load, range(4), n_jobs=2) == [0, 1, 2, 3]
        import workbench.sim  # noqa: F401
    """)
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, timeout=300)
    assert done.returncode == 0, done.stderr.decode()
    assert done.stdout == b""
    assert done.stderr == b""


@pytest.mark.skipif(os.name != "posix", reason="reaches the C library's buffer through ctypes")
def test_native_output_is_dropped_and_output_around_it_kept():
    script = textwrap.dedent("""
        import ctypes, os
        from workbench.sim.engine import native_output_silenced

        libc = ctypes.CDLL(None)
        libc.printf(b"before\\n")
        with native_output_silenced(1):
            os.write(1, b"written\\n")
            libc.printf(b"left in the C library's buffer\\n")
        libc.printf(b"after\\n")
    """)
    env = {
        k: v for k, v in os.environ.items() if k != "PYTHONUNBUFFERED"
    }  # the C library buffers a pipe
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, timeout=300, env=env)
    assert done.returncode == 0, done.stderr.decode()
    assert done.stdout == b"before\nafter\n"
