"""Time to the first Q1-Q6 of a fresh process on an empty numba cache.

Run from the repository root::

    python benchmarks/bench_first_call.py [--runs N]

Each run starts a new Python process with ``NUMBA_CACHE_DIR`` set to a new
empty folder, imports :mod:`workbench.grasp` and calls
:func:`~workbench.grasp.quality_measures` on a 4-contact grasp, which compiles
the hull kernels (:mod:`workbench.grasp.kernels`: the build and the check of
:mod:`workbench.grasp.quickhull`). Then the same again on the filled cache.
Prints wall-clock and CPU seconds of the import and of the first call (target:
first call within 10 s on an empty cache), the CPU seconds of each kernel's
compilation (with the helpers it compiles; numba's own start-up goes to the
first), and the load average: compilation is single-threaded, so on a shared
machine its CPU time is the steadier figure.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

FIRST_CALL = """
import json, time
wall, cpu = time.perf_counter(), time.process_time()
import numpy as np
from numba.core import event
from workbench.grasp import ContactModel, quality_measures
imported = time.perf_counter() - wall, time.process_time() - cpu

class Compilations(event.Listener):  # CPU seconds of each outermost compilation
    def __init__(self):
        self.open, self.seconds = [], {}
    def on_start(self, e):
        self.open.append(time.process_time())
    def on_end(self, e):
        spent = time.process_time() - self.open.pop()
        if not self.open:
            name = e.data["dispatcher"].py_func.__name__
            self.seconds[name] = self.seconds.get(name, 0.0) + spent

u = np.random.default_rng(0).normal(size=(4, 3))
u /= np.linalg.norm(u, axis=1, keepdims=True)
compilations = Compilations()
with event.install_listener("numba:compile", compilations):
    wall, cpu = time.perf_counter(), time.process_time()
    q = quality_measures(0.04 * u, -u, ContactModel(0.4), center_of_mass=np.zeros(3))
    call = time.perf_counter() - wall, time.process_time() - cpu
print(json.dumps({"import": imported, "call": call, "q1": q.q1,
                  "compiled": compilations.seconds}))
"""


def first_call(cache: str) -> dict:
    """Import and first-call times of a new process using the numba cache folder ``cache``."""
    root = Path(__file__).resolve().parent.parent
    env = dict(
        os.environ,
        NUMBA_CACHE_DIR=cache,
        PYTHONPATH=os.pathsep.join([str(root), os.environ.get("PYTHONPATH", "")]),
    )
    run = subprocess.run(
        [sys.executable, "-c", FIRST_CALL], env=env, capture_output=True, text=True, check=True
    )
    return json.loads(run.stdout.splitlines()[-1])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=1, help="empty-cache runs")
    args = parser.parse_args()
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    for run in range(args.runs):
        with tempfile.TemporaryDirectory() as cache:
            for state in ("empty cache", "filled cache"):
                t = first_call(cache)
                print(
                    f"  run {run + 1}, {state:<12}: import {t['import'][0]:5.2f} s "
                    f"(CPU {t['import'][1]:5.2f}), first quality_measures {t['call'][0]:6.2f} s "
                    f"(CPU {t['call'][1]:5.2f}); Q1 {t['q1']:.6f}"
                )
                if t["compiled"]:
                    spent = ", ".join(f"{k} {v:.2f}" for k, v in t["compiled"].items())
                    print(f"      CPU s compiling {spent}")
    print(f"  load average {os.getloadavg()[0]:.1f} at the end (target: first call within 10 s)")


if __name__ == "__main__":
    main()
