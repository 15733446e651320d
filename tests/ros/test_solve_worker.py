"""The node's solve worker: one job at a time, shared results, coalesced bursts (no DDS)."""
import threading

import pytest

from ambush_planner.ros.solve_worker import SolveWorker


@pytest.fixture
def worker():
    done = threading.Semaphore(0)
    w = SolveWorker(on_done=done.release)
    w.done = done
    yield w
    w.close(timeout=5)


def blocking_job(gate: threading.Event, value, log: list, started: threading.Event | None = None):
    def job():
        log.append(('start', value))
        if started is not None:
            started.set()
        gate.wait(5)
        log.append(('end', value))
        return value
    return job


def test_equal_keys_share_one_solve(worker):
    gate, log = threading.Event(), []
    first = worker.submit('a', blocking_job(gate, 1, log))
    second = worker.submit('a', blocking_job(gate, 2, log))
    assert first is second
    gate.set()
    assert first.result(5) == 1
    assert log == [('start', 1), ('end', 1)]


def test_jobs_run_one_at_a_time_in_order(worker):
    gate, log, started = threading.Event(), [], threading.Event()
    futures = [worker.submit(i, blocking_job(gate, i, log, started if i == 0 else None))
               for i in range(3)]
    assert started.wait(5)
    # Job 0 holds the worker until the gate opens: the other two wait in the queue.
    assert worker.queued == 2 and log == [('start', 0)]
    gate.set()
    assert [f.result(5) for f in futures] == [0, 1, 2]
    assert log == [(e, i) for i in range(3) for e in ('start', 'end')]


def test_latest_slot_replaces_the_pending_job(worker):
    gate, log = threading.Event(), []
    running = worker.submit('busy', blocking_job(gate, 'busy', log))
    old = worker.submit_latest('replan', 'map-1', blocking_job(gate, 'map-1', log))
    new = worker.submit_latest('replan', 'map-2', blocking_job(gate, 'map-2', log))
    assert old.cancelled()
    gate.set()
    assert running.result(5) == 'busy' and new.result(5) == 'map-2'
    assert ('start', 'map-1') not in log


def test_exceptions_reach_the_caller_and_the_worker_goes_on(worker):
    def fail():
        raise ValueError('bad map')
    with pytest.raises(ValueError, match='bad map'):
        worker.submit('x', fail).result(5)
    assert worker.submit('y', lambda: 7).result(5) == 7


def test_a_job_submitted_while_its_key_is_stopped_runs_afresh(worker):
    """A request equal to one just abandoned must not join the solve being stopped (it would
    fail with it): it queues and runs after it."""
    gate, started, log = threading.Event(), threading.Event(), []
    first = worker.submit('k', blocking_job(gate, 1, log, started))
    assert started.wait(5)
    stopped = []
    assert worker.cancel('k', lambda: stopped.append(True))
    open_gate = threading.Event()
    open_gate.set()
    second = worker.submit('k', blocking_job(open_gate, 2, log))
    assert second is not first and stopped == [True]
    gate.set()                                   # the stopped job ends (here: returns 1)
    assert first.result(5) == 1
    worker.done.acquire(timeout=5)
    assert second.result(10) == 2                # its own run
    assert log == [('start', 1), ('end', 1), ('start', 2), ('end', 2)]


def test_on_done_is_called_after_each_job(worker):
    worker.submit('x', lambda: 1).result(5)
    assert worker.done.acquire(timeout=5)


def test_close_cancels_pending_jobs():
    gate, log, started = threading.Event(), [], threading.Event()
    w = SolveWorker()
    running = w.submit('a', blocking_job(gate, 'a', log, started))
    pending = w.submit('b', blocking_job(gate, 'b', log))
    assert started.wait(5)
    cancelled = threading.Event()
    pending.add_done_callback(lambda _: cancelled.set())
    closing = threading.Thread(target=w.close, kwargs={'timeout': 5})
    closing.start()                       # close() cancels 'b', then waits for 'a' to finish
    assert cancelled.wait(5) and pending.cancelled()
    gate.set()
    closing.join(5)
    assert running.result(1) == 'a' and ('start', 'b') not in log
    with pytest.raises(RuntimeError):
        w.submit('c', lambda: 1)
