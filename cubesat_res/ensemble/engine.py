"""The ensemble engine: many small independent tasks, evaluated on local cores or a Dask cluster.

``run_ensemble(tasks, evaluate, context)`` evaluates ``evaluate(context, task)`` for every task and
yields :class:`Batch` es as they finish (each with the position of its first task, so a caller can
put the outcomes back in task order). It knows nothing about scenarios: ``evaluate`` is any
top-level (picklable) function, ``context`` anything picklable that every task shares (sent to
each worker once), ``tasks`` small picklable descriptions. The outcome of a task must depend only
on (context, task) — then the results do not depend on the worker count, the batching or the
scheduler.

Executors (:data:`EXECUTORS`, chosen by :func:`executor_name`):

- ``"serial"``: in this process (``workers=1``). SIGINT and SIGTERM are held while a batch runs
  and delivered between batches (:func:`cubesat_res.interrupts.deferred`), so a batch is never cut
  short.
- ``"processes"`` (default for ``workers > 1``): the first batches run in this process until a task after the
  first (which loads the compiled code) is timed; when what a pool would save on the rest is less than starting
  it (:data:`POOL_START_S`) the rest runs here too, else a
  ``concurrent.futures`` process pool takes it. The pool forks on Linux (:func:`start_method`: the workers
  inherit the modules and the compiled code the first batch loaded, and start in milliseconds), else spawns
  (each worker loads the numba disk cache, ≈ 1–2 s). Workers ignore SIGINT; on an interrupt they are terminated.
  Measured against numba ``nogil`` threads in ``benchmarks/bench_montecarlo.py``: a task is
  ≈ 2/3 compiled integration and ≈ 1/3 numpy post-processing that holds the GIL, so threads
  cannot scale as well as processes.
- ``"dask"``: ``scheduler="local"`` starts a ``dask.distributed.LocalCluster`` with ``workers``
  single-threaded worker processes; ``scheduler="tcp://HOST:PORT"`` (or any address a
  ``distributed.Client`` accepts) uses an existing cluster. The context is scattered to every
  worker once; each batch is one Dask task.

At most ``2 × workers`` batches are in flight, so memory stays flat in the number of tasks.
"""

from __future__ import annotations

import math
import os
import signal
from dataclasses import dataclass
from typing import Any, Callable, Iterator, Optional, Sequence

from cubesat_res.errors import ParameterError, param
from cubesat_res.interrupts import deferred

#: Seconds between checks for finished batches (the main thread stays responsive to signals).
_POLL_S = 0.2


@dataclass(frozen=True)
class Batch:
    """Finished tasks ``tasks[start : start + len(outcomes)]`` and their outcomes, in task order."""

    start: int
    outcomes: tuple


def default_workers() -> int:
    """All local cores (``os.cpu_count()``)."""
    return max(1, os.cpu_count() or 1)


def default_batch_size(n_tasks: int, workers: int) -> int:
    """Tasks per batch: about eight batches per worker, at most 32 tasks, so that scheduling
    overhead stays small while the progress and the interrupt latency stay short."""
    return max(1, min(32, math.ceil(n_tasks / (8 * max(1, workers)))))


def executor_name(workers: int, scheduler: Optional[str]) -> str:
    """``"dask"`` when a scheduler is given, else ``"serial"`` for one worker, ``"processes"`` otherwise."""
    if scheduler:
        return "dask"
    return "serial" if workers <= 1 else "processes"


def check_scheduler(address: Optional[str], timeout_s: float = 3.0) -> None:
    """Fail fast when nothing listens at a TCP scheduler address (before any output is made).

    ``"local"``, None and transports other than tcp/tls are left to the Dask client.

    Raises
    ------
    ParameterError
        One line naming ``--scheduler``, the address and the reason.
    """
    if address is None or address == "local":
        return
    import socket
    from urllib.parse import urlsplit

    parts = urlsplit(address if "://" in address else f"tcp://{address}")
    if parts.scheme not in ("tcp", "tls"):
        return
    try:
        host, port = parts.hostname, parts.port
    except ValueError:
        host, port = None, None
    if not host or port is None:
        raise ParameterError(f"{param('scheduler')}: expected 'local' or tcp://HOST:PORT, got {address!r}")
    try:
        socket.create_connection((host, port), timeout=timeout_s).close()
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        raise ParameterError(
            f"{param('scheduler')}: no Dask scheduler answers at {address} ({reason}); start one "
            f"(`dask scheduler`) or use {param('scheduler')} local"
        ) from None


def run_batch(evaluate: Callable, context: Any, start: int, tasks: Sequence) -> Batch:
    """Evaluate one batch (runs on a worker)."""
    return Batch(start=start, outcomes=tuple(evaluate(context, t) for t in tasks))


def run_ensemble(
    tasks: Sequence,
    evaluate: Callable,
    context: Any = None,
    *,
    workers: Optional[int] = None,
    scheduler: Optional[str] = None,
    batch_size: Optional[int] = None,
) -> Iterator[Batch]:
    """Evaluate ``evaluate(context, task)`` for every task; yield batches as they finish.

    Parameters
    ----------
    tasks : sequence
        Picklable task descriptions (``len`` and slicing are all that is used: a lazy sequence
        that makes its items on slicing keeps memory flat; only batches of them are sent out).
    evaluate : callable
        A module-level function ``(context, task) -> outcome`` (picklable by reference). It should
        turn expected failures into outcomes; an exception stops the ensemble and is re-raised.
    context : object
        Shared by all tasks, sent to each worker once.
    workers : int, optional
        Local worker processes (default :func:`default_workers`); for ``scheduler="local"`` the
        LocalCluster's worker count.
    scheduler : str, optional
        ``"local"`` or the address of a dask.distributed scheduler.
    batch_size : int, optional
        Tasks per batch (default :func:`default_batch_size`).

    Yields
    ------
    Batch
        In completion order; ``Batch.start`` says where it belongs. On KeyboardInterrupt (Ctrl-C,
        or :class:`~cubesat_res.errors.Terminated` for SIGTERM) the workers are stopped and the
        interrupt is re-raised; batches already yielded are complete.
    """
    n_workers = default_workers() if workers is None else int(workers)
    if n_workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    n = len(tasks)
    if n == 0:
        return iter(())
    size = batch_size or default_batch_size(n, n_workers)
    # batches are sliced from ``tasks`` only when they are sent (a lazy sequence stays lazy)
    batches = _Batches(tasks, size)
    return EXECUTORS[executor_name(n_workers, scheduler)](batches, evaluate, context, n_workers, scheduler)


def run_collected(
    tasks: Sequence,
    evaluate: Callable,
    context: Any,
    *,
    workers: Optional[int] = None,
    scheduler: Optional[str] = None,
    batch_size: Optional[int] = None,
    on_batch: Optional[Callable[[Sequence[Any]], None]] = None,
) -> list:
    """:func:`run_ensemble` of ``tasks``, each finished batch passed to ``on_batch(outcomes)`` (in completion
    order, e.g. to append it to the run's table); returns the outcomes sorted by their ``index``.

    KeyboardInterrupt propagates after the workers are stopped; every batch passed to ``on_batch`` before it
    is complete.
    """
    out: list = []
    for batch in run_ensemble(tasks, evaluate, context, workers=workers, scheduler=scheduler, batch_size=batch_size):
        out.extend(batch.outcomes)
        if on_batch is not None:
            on_batch(batch.outcomes)
    return sorted(out, key=lambda o: o.index)


class _Batches:
    """``(start, tasks[start:start + size])`` for start = 0, size, 2 size, …, made on iteration."""

    def __init__(self, tasks: Sequence, size: int):
        self.tasks, self.size = tasks, size

    def __len__(self) -> int:
        return math.ceil(len(self.tasks) / self.size)

    def __iter__(self):
        for i in range(0, len(self.tasks), self.size):
            yield i, tuple(self.tasks[i : i + self.size])


def _serial(batches, evaluate, context, workers, scheduler) -> Iterator[Batch]:
    # While a batch runs, SIGINT/SIGTERM only record themselves (cubesat_res.interrupts.deferred); the
    # previous handler (KeyboardInterrupt, or Terminated for SIGTERM) is called once the batch is complete
    # and yielded.

    for start, tasks in batches:
        with deferred(deliver=False) as held:
            batch = run_batch(evaluate, context, start, tasks)
        yield batch
        held.deliver()


def _timed_batch(evaluate: Callable, context: Any, start: int, tasks: Sequence) -> tuple[Batch, float]:
    """:func:`run_batch`, and the wall time of its last task [s]."""
    import time

    outcomes, last_s = [], 0.0
    for t in tasks:
        t0 = time.perf_counter()
        outcomes.append(evaluate(context, t))
        last_s = time.perf_counter() - t0
    return Batch(start=start, outcomes=tuple(outcomes)), last_s


_WORKER: dict = {}


def _init_process_worker(evaluate, context) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent decides; it terminates the pool
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # a forked worker must not inherit the parent's handler
    _WORKER["evaluate"] = evaluate
    _WORKER["context"] = context


def _process_batch(start, tasks) -> Batch:
    return run_batch(_WORKER["evaluate"], _WORKER["context"], start, tasks)


def start_method() -> str:
    """The process pool's start method: ``fork`` on Linux while this process runs one thread (a worker then starts
    in milliseconds with the modules and the compiled code this process has loaded), else ``spawn`` (a fresh
    interpreter per worker that loads them itself, ≈ 1–2 s: macOS, Windows, a threaded host such as a notebook
    server)."""
    import sys
    import threading

    return "fork" if sys.platform.startswith("linux") and threading.active_count() == 1 else "spawn"


#: What starting the pool costs [s] against running on in this process (:func:`_processes`): a forked worker's
#: start, its first batch's hand-over and the pool's shut-down (measured ≈ 0.05–0.1 s on Linux); with ``spawn``
#: each worker also imports the package and loads the compiled code (≈ 1.5 s).
POOL_START_S = {"fork": 0.15, "spawn": 1.5}


def _processes(batches, evaluate, context, workers, scheduler) -> Iterator[Batch]:
    import multiprocessing
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    # The first batches run here until a task after the first has been timed (the first loads the compiled code
    # into this process, which forked workers inherit); when what the pool would save on the rest is less than its
    # start, the rest runs here too.
    pending = iter(batches)
    total, n_here, task_s = len(batches.tasks), 0, math.inf
    while n_here < min(2, total):
        first = next(pending)
        with deferred(deliver=False) as held:
            batch, last_s = _timed_batch(evaluate, context, *first)
        task_s = last_s if n_here + len(first[1]) >= 2 else task_s
        n_here += len(first[1])
        yield batch
        held.deliver()
    rest = total - n_here
    if rest == 0:
        return
    method = start_method()
    if rest * task_s * (1.0 - 1.0 / workers) <= POOL_START_S[method]:  # what the pool would save, against its start
        yield from _serial(pending, evaluate, context, 1, None)
        return
    rest_batches = len(batches) - math.ceil(n_here / batches.size)
    # concurrent.futures (not multiprocessing.Pool): a worker that dies (OOM kill, failed start)
    # raises BrokenProcessPool here instead of hanging the ensemble
    pool = ProcessPoolExecutor(
        min(workers, rest_batches),
        mp_context=multiprocessing.get_context(method),
        initializer=_init_process_worker,
        initargs=(evaluate, context),
    )
    ok = False
    try:
        live = {pool.submit(_process_batch, s, t) for _, (s, t) in zip(range(2 * workers), pending)}
        while live:
            done, live = wait(live, timeout=_POLL_S, return_when=FIRST_COMPLETED)
            for fut in done:
                batch = fut.result()  # re-raises a worker's exception
                nxt = next(pending, None)
                if nxt is not None:
                    live.add(pool.submit(_process_batch, *nxt))
                yield batch
        ok = True
    finally:
        if not ok:  # interrupted or failed: stop the workers now, do not wait for their batches
            for proc in list(getattr(pool, "_processes", {}).values()):
                proc.terminate()
        pool.shutdown(wait=True, cancel_futures=True)


def _dask(batches, evaluate, context, workers, scheduler) -> Iterator[Batch]:
    try:
        from distributed import Client, LocalCluster, as_completed
    except ImportError:
        from cubesat_res.errors import ParameterError, param

        raise ParameterError(
            f"{param('scheduler')}: needs dask.distributed (pip install 'cubesat-res[distributed]')"
        ) from None

    cluster = None
    if scheduler == "local":
        import logging

        cluster = LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=logging.ERROR
        )
        client = Client(cluster)
    else:
        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError) as exc:
            from cubesat_res.errors import ParameterError, param

            raise ParameterError(
                f"{param('scheduler')}: cannot connect to the Dask scheduler at {scheduler} "
                f"({' '.join(str(exc).split()) or type(exc).__name__})"
            ) from None
    live: set = set()  # in-flight futures only: a finished batch's result is released once yielded
    try:
        ctx = client.scatter(context, broadcast=True)
        pending = iter(batches)
        n_slots = 2 * max(1, len(client.scheduler_info().get("workers", {})) or workers)
        ac = as_completed()
        for _, (s, t) in zip(range(n_slots), pending):
            fut = client.submit(run_batch, evaluate, ctx, s, t, pure=False)
            live.add(fut)
            ac.add(fut)
        for fut in ac:
            batch = fut.result()
            live.discard(fut)
            del fut
            nxt = next(pending, None)
            if nxt is not None:
                new = client.submit(run_batch, evaluate, ctx, nxt[0], nxt[1], pure=False)
                live.add(new)
                ac.add(new)
            yield batch
    finally:
        try:
            if live:
                client.cancel(list(live))
        finally:
            client.close()
            if cluster is not None:
                cluster.close()


#: Executors by name (:func:`executor_name`).
EXECUTORS: dict[str, Callable[..., Iterator[Batch]]] = {"serial": _serial, "processes": _processes, "dask": _dask}
