"""The distributed engine: tasks on Dask distributed, here or on a cluster.

:func:`cluster` gives a :class:`distributed.Client`: on an existing scheduler when an
address is given (``tcp://HOST:PORT``, or ``$DASK_SCHEDULER_ADDRESS``), else on a
``LocalCluster`` of worker processes on this machine, one per core with one thread each,
so the workers' MuJoCo batches (one thread each) do not oversubscribe the cores.

:func:`run_tasks` submits every task (longest first), hands each result to a callback as it
arrives (in this process: the caller writes its tables there), and returns the tasks that
failed for a reason outside the simulation (a worker lost more often than Dask retries, an
exception in the task). A lost worker's task is rerun by Dask on another worker; since
results are taken only from the futures, none is lost or taken twice. On an interrupt
the futures are cancelled before the exception goes on.
"""

from __future__ import annotations

import contextlib
import logging
import os
import signal
import threading
import uuid
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass

ADDRESS_ENV = "DASK_SCHEDULER_ADDRESS"
#: Dask settings for the workers: no statistical profiler (it samples the task's stack every
#: 10 ms, GIL time taken from a Python-bound simulation loop) and no GIL monitor. Set in the
#: environment, so a local cluster's worker processes inherit them; for `dask worker`s on
#: other machines, export the same variables there.
WORKER_ENV = {
    "DASK_DISTRIBUTED__WORKER__PROFILE__ENABLED": "False",
    "DASK_DISTRIBUTED__ADMIN__SYSTEM_MONITOR__GIL__ENABLED": "False",
}
#: A sweep's local workers: glibc's mmap threshold at 4 MiB. Dask's nanny sets
#: ``MALLOC_TRIM_THRESHOLD_`` in every worker, which also fixes the mmap threshold at
#: 128 KiB, so every array of a run's trace and KPIs (a 60 km/h run's columns are 88–350 kB)
#: is mapped fresh and page-faults on first touch: 426 000 faults and 1.9 s for a 20-car
#: sweep batch's traces and KPIs, against 0.8 s without the variable. At 4 MiB they come
#: from the heap, which the trim threshold still returns to the system (1.0 s). Not for the
#: comparison's workers: there the heap's fragments raised the largest worker's own peak
#: from about 500 to 527–538 MB (its recordings and figures), for no time measured.
SWEEP_WORKER_ENV = {"MALLOC_MMAP_THRESHOLD_": str(4 * 1024 * 1024)}


#: The Dask event topic's prefix that tasks report their progress on (each study its own
#: topic, :func:`progress_topic`, so two studies on one scheduler do not hear each other).
PROGRESS_TOPIC = "unsprung-progress"


def progress_topic() -> str:
    """A topic of a study's own for its tasks' progress (:func:`progress_events`)."""
    return f"{PROGRESS_TOPIC}-{uuid.uuid4().hex}"


@dataclass(frozen=True)
class Task:
    """A unit of work: ``fn(*args)``, a label for progress and a relative cost."""

    fn: Callable
    args: tuple
    label: str
    cost: float = 1.0


@contextlib.contextmanager
def cluster(
    scheduler: str | None = None, workers: int | None = None, worker_env: dict | None = None
) -> Iterator:
    """A Dask client on ``scheduler`` (or ``$DASK_SCHEDULER_ADDRESS``), else a local cluster.

    Parameters
    ----------
    scheduler : str, optional
        ``tcp://HOST:PORT`` of a running ``dask scheduler``.
    workers : int, optional
        Worker processes of the local cluster (default: one per CPU).
    worker_env : dict, optional
        Environment variables of the local cluster's worker processes (e.g.
        :data:`SWEEP_WORKER_ENV`); a running scheduler's workers keep their own.

    Raises
    ------
    InputError
        A scheduler that cannot be reached (within 10 s).
    """
    from distributed import Client, LocalCluster

    from unsprung.errors import InputError

    address = scheduler or os.environ.get(ADDRESS_ENV) or None
    if address:
        try:
            client = Client(address, timeout="10s")
        except (OSError, TimeoutError) as exc:
            raise InputError(f"cannot reach the Dask scheduler at {address}: {exc}") from None
        try:
            yield client
        finally:
            client.close()
        return
    n = max(1, workers or os.cpu_count() or 1)
    for key, value in WORKER_ENV.items():
        os.environ.setdefault(key, value)
    # a Ctrl-C while the cluster starts would leave it half-built, and distributed's own exit
    # hook then fails on it with a traceback; so SIGINT waits until the cluster is up and is
    # delivered inside the with, which closes it (the worker processes, started meanwhile,
    # inherit the mask: the main process stops them)
    mask = _block_sigint()
    try:
        local = LocalCluster(
            n_workers=n,
            threads_per_worker=1,
            processes=True,
            dashboard_address=":0",  # any free port: no clash with another cluster
            silence_logs=logging.CRITICAL,  # task errors come back through the futures
            env=dict(worker_env or {}),
        )
    except BaseException:
        _restore_mask(mask)
        raise
    with local, Client(local) as client:
        _restore_mask(mask)
        yield client


def _block_sigint():
    """Block SIGINT in this thread (the main thread, where Python handles it); the old mask,
    or None where signal masks are not available."""
    if not hasattr(signal, "pthread_sigmask"):
        return None
    if threading.current_thread() is not threading.main_thread():
        return None
    return signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})


def _restore_mask(mask) -> None:
    """Restore the signal mask :func:`_block_sigint` returned (a pending SIGINT is then
    delivered: KeyboardInterrupt at this point)."""
    if mask is not None:
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)


def run_tasks(
    client,
    tasks: Sequence[Task],
    on_result: Callable[[Task, object], None],
) -> list[tuple[Task, BaseException]]:
    """Run ``tasks`` on ``client``; ``on_result(task, result)`` as each completes.

    Returns the ``(task, exception)`` of the tasks that failed; the others all completed.
    """
    from distributed import as_completed

    futures = {}
    for i, task in enumerate(sorted(tasks, key=lambda t: -t.cost)):
        # priority: the longest first; pure=False: a rerun is a new task, not a cached one
        future = client.submit(task.fn, *task.args, pure=False, priority=len(tasks) - i)
        futures[future] = task
    failed = []
    try:
        for future in as_completed(list(futures)):
            task = futures[future]
            if future.status == "error":
                failed.append((task, future.exception()))
            else:
                on_result(task, future.result())
            future.release()
    except BaseException:
        client.cancel(list(futures))
        raise
    return failed


#: A worker plugin registered under this name with a ``sample()`` method is called at each
#: progress report of every batch the worker runs (about 50 a batch): the bench's clock of
#: the bare plane step (:class:`unsprung.study.bench.sweep.PlaneClock`), which so times the
#: host's speed all through a batch, not only at its ends.
SAMPLER_PLUGIN = "unsprung-plane-clock"


def _this_worker():
    """The Dask worker this code runs in, or None outside one."""
    from distributed import get_worker

    try:
        return get_worker()
    except ValueError:  # not in a worker
        return None


def worker_sampler() -> Callable[[], None] | None:
    """In a Dask worker that has a :data:`SAMPLER_PLUGIN`: its ``sample``; else None."""
    worker = _this_worker()
    plugin = None if worker is None else worker.plugins.get(SAMPLER_PLUGIN)
    return None if plugin is None else plugin.sample


def worker_reporter(topic: str, key) -> Callable[[float, int], None] | None:
    """In a Dask worker: ``progress(share, car_steps)`` that sends ``[key, share,
    car_steps]`` on ``topic`` to the clients listening (:func:`progress_events`); None
    outside a worker."""
    worker = _this_worker()
    if worker is None:
        return None

    def report(share: float, car_steps: int) -> None:
        worker.log_event(topic, [key, float(share), int(car_steps)])

    return report


@contextlib.contextmanager
def progress_events(client, topic: str, on_progress: Callable) -> Iterator[None]:
    """Call ``on_progress(key, share, car_steps)`` for each report on ``topic`` while inside
    (on the client's event-loop thread: ``on_progress`` must be thread-safe)."""
    client.subscribe_topic(topic, lambda event: on_progress(*event[1]))
    try:
        yield
    finally:
        with contextlib.suppress(Exception):  # the client may be closing
            client.unsubscribe_topic(topic)
