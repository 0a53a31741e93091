"""One parallel map for every batch of independent work items.

Recordings to ingest, frames to score, grasp candidates and pose samples all go
through :func:`parallel_map`. It runs in local worker processes through
:mod:`joblib` by default and on a Dask cluster when a scheduler address is
given (argument, or the ``WORKBENCH_SCHEDULER`` environment variable), using
``dask.distributed``'s own futures. Results come back in the order of the
items whichever way they were computed, so a run is reproducible as long as
each item carries its own seed.

Local workers watch their parent: each runs a daemon thread (started by the
pool's initializer) that ends the worker within :data:`PARENT_POLL_S` seconds
once the process that started it is gone, so killing a run (even with
``kill -9``) leaves no worker computing on; idle workers wait up to
:data:`IDLE_WORKER_TIMEOUT_S` for the next map, so a run reuses them. A POSIX process whose parent dies
is adopted by another (``os.getppid()`` changes), which the thread polls for.
``prctl(PR_SET_PDEATHSIG)`` is not used: it fires when the *thread* that
started the worker ends, which need not be the end of the process.
"""

from __future__ import annotations

import asyncio
import os
import threading
import time
import warnings
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import Any, TypeVar

from joblib import Parallel, delayed

from workbench.errors import SchedulerError
from workbench.progress import progress_bar

T = TypeVar("T")
R = TypeVar("R")

#: Environment variable naming a Dask scheduler (``tcp://host:8786``).
SCHEDULER_ENV = "WORKBENCH_SCHEDULER"
#: Environment variable giving the default number of local workers.
JOBS_ENV = "WORKBENCH_JOBS"
#: Seconds between two checks by a local worker that its parent is alive.
PARENT_POLL_S = 1.0
# loky ends a local worker whose memory grew by 300 MB since it started (its leak guard) once it is
# between two items, starts another, and warns of a "memory leak". Workers here keep caches that
# large on purpose (meshes, simulator worlds, trajectory sets), no item is lost or computed twice, and
# the message would send a user looking for a leak: it is not shown.
warnings.filterwarnings(
    "ignore",
    message="A worker stopped while some jobs were given to the executor",
    category=UserWarning,
    module="joblib.externals.loky.process_executor",
)
#: Seconds a local worker waits idle between two maps before it ends. With loky's 300 s, a worker
#: idle through a long serial phase (a study's threaded cross-validation) could end just as the next
#: map sent it work, which loky repairs with a "worker stopped while some jobs were given" warning.
IDLE_WORKER_TIMEOUT_S = 3600.0


def default_n_jobs() -> int:
    """Local workers: ``WORKBENCH_JOBS`` if set, else the number of CPUs."""
    value = os.environ.get(JOBS_ENV)
    return int(value) if value else (os.cpu_count() or 1)


def parallel_map(
    func: Callable[[T], R],
    items: Iterable[T],
    *,
    n_jobs: int | None = None,
    scheduler: str | None = None,
    desc: str = "working",
    batch_size: int | str = "auto",
    costs: Sequence[float] | None = None,
) -> list[R]:
    """Apply ``func`` to every item, in parallel, with a progress bar.

    Parameters
    ----------
    func
        A picklable function of one item (a module-level function or a
        :func:`functools.partial` of one).
    items
        The work items; each should carry whatever seed it needs.
    n_jobs
        Local worker processes (default :func:`default_n_jobs`); 1 runs in this
        process, which is also what happens for fewer than two items.
    scheduler
        Address of a Dask scheduler; defaults to ``$WORKBENCH_SCHEDULER``.
        When given, the work runs on that cluster and ``n_jobs`` is ignored.
    desc
        Label of the progress bar.
    batch_size
        Items per task sent to a local worker (joblib's ``batch_size``).
    costs
        Estimated cost of every item, in any unit: the items are sent out costliest first (the
        longest-processing-time rule, whose finish time is within 4/3 of the best schedule's;
        Graham 1969), so that a long item does not start last while the other workers wait. Equal
        costs keep item order. The results do not depend on it.

    Returns
    -------
    list
        ``[func(item) for item in items]``, in item order.

    References
    ----------
    R. L. Graham, "Bounds on multiprocessing timing anomalies", SIAM J. Applied Mathematics 17(2), 1969.
    """
    items = list(items)
    order = list(range(len(items)))
    if costs is not None:
        if len(costs) != len(items):
            raise ValueError(
                f"costs must give one value per item: {len(costs)} for {len(items)} items"
            )
        order = sorted(order, key=lambda i: -costs[i])
    results = parallel_imap(
        func,
        [items[i] for i in order],
        n_jobs=n_jobs,
        scheduler=scheduler,
        desc=desc,
        batch_size=batch_size,
    )
    out: list = [None] * len(items)
    for i, result in zip(order, results):
        out[i] = result
    return out


def parallel_imap(
    func: Callable[[T], R],
    items: Iterable[T],
    *,
    n_jobs: int | None = None,
    scheduler: str | None = None,
    desc: str = "working",
    batch_size: int | str = "auto",
) -> Iterator[R]:
    """Like :func:`parallel_map`, but yield results in item order as they are ready.

    Locally only a few items are in flight at a time (joblib's ``pre_dispatch``),
    so a consumer that writes each result away keeps memory bounded.
    """
    items = list(items)
    scheduler = scheduler_address(scheduler)
    with progress_bar(len(items), desc) as bar:
        if scheduler:
            results: Iterable[R] = _dask_imap(func, items, scheduler)
        else:
            n_jobs = default_n_jobs() if n_jobs is None else n_jobs
            if n_jobs == 1 or len(items) < 2:
                results = map(func, items)
            else:
                runner = Parallel(
                    n_jobs=n_jobs,
                    backend="loky",
                    return_as="generator",
                    batch_size=batch_size,
                    initializer=watch_parent,
                    initargs=(os.getpid(),),
                    idle_worker_timeout=IDLE_WORKER_TIMEOUT_S,
                )
                results = runner(delayed(func)(item) for item in items)
        for result in results:
            yield result
            bar.advance()


def watch_parent(parent_pid: int, poll_s: float = PARENT_POLL_S) -> threading.Thread | None:
    """End this process soon after the process ``parent_pid`` that started it is gone.

    Starts a daemon thread that checks every ``poll_s`` seconds whether this
    process's parent is still ``parent_pid`` and, when it is not, exits at once
    with status 1 (:func:`os._exit`: the work in progress belongs to nobody).
    It is the initializer of :func:`parallel_imap`'s local workers.

    Parameters
    ----------
    parent_pid
        Process id of the parent, read in the parent (``os.getpid()``).
    poll_s
        Seconds between two checks.

    Returns
    -------
    threading.Thread or None
        The watching thread, or None where a dead parent cannot be told from
        the process id (Windows keeps reporting the old parent id).
    """
    if os.name != "posix":
        return None

    def watch() -> None:
        while os.getppid() == parent_pid:
            time.sleep(poll_s)
        os._exit(1)

    thread = threading.Thread(target=watch, name="workbench-parent-watch", daemon=True)
    thread.start()
    return thread


def _dask_imap(func: Callable[[Any], Any], items: Sequence[Any], scheduler: str) -> Iterator[Any]:
    check_scheduler(scheduler)
    from distributed import Client

    with Client(scheduler, set_as_default=False, timeout=CONNECT_TIMEOUT_S) as client:
        futures = client.map(func, items, pure=False)
        for future in futures:
            yield future.result()


#: Seconds a scheduler has to answer before it is reported unreachable.
CONNECT_TIMEOUT_S = 2.0


def scheduler_address(scheduler: str | None = None) -> str | None:
    """The scheduler :func:`parallel_map` uses: ``scheduler``, else ``$WORKBENCH_SCHEDULER``, else ``None``."""
    return scheduler or os.environ.get(SCHEDULER_ENV) or None


def check_scheduler(
    scheduler: str | None = None, *, timeout: float = CONNECT_TIMEOUT_S
) -> str | None:
    """Make sure the Dask scheduler :func:`parallel_map` would use answers, within ``timeout`` seconds.

    Parameters
    ----------
    scheduler
        Address such as ``tcp://host:8786``; defaults to ``$WORKBENCH_SCHEDULER``.
    timeout
        Seconds allowed for connecting and for the scheduler's reply.

    Returns
    -------
    str or None
        The checked address, or ``None`` when no scheduler is named (work runs locally).

    Raises
    ------
    SchedulerError
        The address is malformed, nothing answers there in time, or what answers is not a Dask scheduler.
    """
    address = scheduler_address(scheduler)
    if address is None:
        return None
    try:
        from distributed.comm import connect
    except ImportError as exc:  # the optional extra is missing
        raise SchedulerError(
            "a Dask scheduler was named but dask.distributed is not installed: pip install 'grasp-workbench[dask]'"
        ) from exc

    async def identity() -> Any:
        comm = await connect(address, timeout=timeout)
        try:
            await comm.write({"op": "identity"})
            return await comm.read()
        finally:
            await comm.close()

    try:  # in a thread of its own, so that a caller's running event loop (a notebook) is no obstacle
        with ThreadPoolExecutor(max_workers=1) as thread:
            reply = thread.submit(asyncio.run, asyncio.wait_for(identity(), timeout)).result()
    except (TimeoutError, OSError) as exc:
        raise SchedulerError(
            f"no Dask scheduler answers at {address} within {timeout:g} s"
        ) from exc
    except Exception as exc:  # a malformed address, or a peer that does not speak the protocol
        raise SchedulerError(f"cannot use {address!r} as a Dask scheduler: {exc}") from exc
    if not (isinstance(reply, dict) and reply.get("type") == "Scheduler"):
        raise SchedulerError(f"what answers at {address} is not a Dask scheduler")
    return address
