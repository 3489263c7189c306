"""The ensemble engine (cubesat_res.ensemble.engine) on a toy task: order, batching, executors, errors."""

from __future__ import annotations

import pytest

from cubesat_res.ensemble.engine import default_batch_size, executor_name, run_ensemble


def square_plus(context, task):
    """A toy evaluate: depends only on (context, task)."""
    return (task, task * task + context["offset"])


def fail_on_three(context, task):
    if task == 3:
        raise RuntimeError("task 3 is broken")
    return task


def die_on_two(context, task):
    if task == 2:
        import os

        os._exit(3)  # a worker killed mid-batch (e.g. by the OOM killer)
    return task


def pid_of(context, task):
    import os

    return (task, os.getpid())


@pytest.fixture()
def always_pool(monkeypatch):
    """Starting a pool costs nothing: every run of more than one batch uses it (the toy tasks take microseconds,
    so by the measured rule they would all run in this process)."""
    from cubesat_res.ensemble import engine

    monkeypatch.setattr(engine, "POOL_START_S", {"fork": 0.0, "spawn": 0.0})


def _collect(batches):
    out = {}
    for b in batches:
        for k, o in enumerate(b.outcomes):
            out[b.start + k] = o
    return [out[i] for i in sorted(out)]


def test_serial_results_in_task_order_and_complete():
    tasks = list(range(23))
    got = _collect(run_ensemble(tasks, square_plus, {"offset": 1}, workers=1, batch_size=4))
    assert got == [(t, t * t + 1) for t in tasks]


def test_batch_start_says_where_a_batch_belongs():
    batches = list(run_ensemble(list(range(10)), square_plus, {"offset": 0}, workers=1, batch_size=3))
    assert [b.start for b in batches] == [0, 3, 6, 9]
    assert [len(b.outcomes) for b in batches] == [3, 3, 3, 1]


@pytest.mark.parametrize("batch_size", [1, 5])
def test_process_pool_matches_serial(batch_size, always_pool):
    tasks = list(range(17))
    ref = _collect(run_ensemble(tasks, square_plus, {"offset": 2}, workers=1))
    got = _collect(run_ensemble(tasks, square_plus, {"offset": 2}, workers=2, batch_size=batch_size))
    assert got == ref


def test_worker_error_propagates_and_stops(always_pool):
    with pytest.raises(RuntimeError, match="task 3 is broken"):
        _collect(run_ensemble(list(range(8)), fail_on_three, None, workers=2, batch_size=2))
    with pytest.raises(RuntimeError, match="task 3 is broken"):
        _collect(run_ensemble(list(range(8)), fail_on_three, None, workers=1, batch_size=2))


def test_dead_worker_stops_the_ensemble_instead_of_hanging(always_pool):
    from concurrent.futures.process import BrokenProcessPool

    with pytest.raises(BrokenProcessPool):
        _collect(run_ensemble(list(range(6)), die_on_two, None, workers=2, batch_size=1))


@pytest.mark.slow  # > 2 s (a subprocess, a Dask cluster or a long run); CI runs it
def test_dask_local_cluster_matches_serial():
    pytest.importorskip("distributed")
    tasks = list(range(13))
    ref = _collect(run_ensemble(tasks, square_plus, {"offset": 5}, workers=1))
    got = _collect(run_ensemble(tasks, square_plus, {"offset": 5}, workers=2, scheduler="local", batch_size=3))
    assert got == ref


def test_empty_and_bad_arguments():
    assert list(run_ensemble([], square_plus, None, workers=2)) == []
    with pytest.raises(ValueError):
        run_ensemble([1], square_plus, None, workers=0)


def test_executor_choice_and_batch_size():
    assert executor_name(1, None) == "serial"
    assert executor_name(4, None) == "processes"
    assert executor_name(1, "local") == "dask"
    assert executor_name(2, "tcp://127.0.0.1:8786") == "dask"
    # about eight batches per worker, at most 32 tasks, at least 1
    assert default_batch_size(10_000, 2) == 32
    assert default_batch_size(160, 2) == 10
    assert default_batch_size(3, 8) == 1


def test_a_small_run_stays_in_this_process_and_a_large_one_uses_the_pool(monkeypatch):
    """The first batch always runs here; the rest too when it would take less than starting the pool."""
    import os

    from cubesat_res.ensemble import engine

    here = os.getpid()
    got = _collect(run_ensemble(list(range(12)), pid_of, None, workers=2, batch_size=2))
    assert {p for _, p in got} == {here}  # microseconds of work: no pool
    monkeypatch.setattr(engine, "POOL_START_S", {"fork": 0.0, "spawn": 0.0})
    got = _collect(run_ensemble(list(range(12)), pid_of, None, workers=2, batch_size=2))
    assert [t for t, _ in got] == list(range(12))
    assert {p for t, p in got if t < 2} == {here}  # the first batch, here
    assert here not in {p for t, p in got if t >= 2}  # the rest in the pool's workers


def test_the_pool_forks_on_linux_from_one_thread():
    import sys
    import threading

    from cubesat_res.ensemble.engine import start_method

    if not sys.platform.startswith("linux"):
        assert start_method() == "spawn"
        return
    import subprocess

    code = "from cubesat_res.ensemble.engine import start_method; print(start_method())"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "fork"  # a fresh process (as the command line) has one thread
    stop = threading.Event()
    t = threading.Thread(target=stop.wait)
    t.start()
    try:
        assert start_method() == "spawn"  # forking a threaded process is unsafe
    finally:
        stop.set()
        t.join()
