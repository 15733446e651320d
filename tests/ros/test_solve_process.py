"""The solver child process: results and exceptions come back, deadlines kill it (no DDS)."""
import math
import operator
import os
import threading
import time

import pytest

from ambush_planner.errors import SolveCancelled, SolverTimeout
from ambush_planner.ros.solve_process import RECYCLE_FACTOR, SOLVER_NICENESS, SolverProcess


@pytest.fixture
def solver():
    s = SolverProcess()
    yield s
    s.close()


def test_calls_run_in_a_spawned_child(solver):
    assert solver.call(math.sqrt, 16.0) == 4.0
    child = solver.call(os.getpid)
    assert child != os.getpid() and child == solver.pid
    # spawned, not forked: the child has none of this process's imports
    assert solver.call(eval, "'pytest' in __import__('sys').modules") is False


def test_the_child_runs_nicer_than_the_node(solver):
    assert solver.call(os.nice, 0) == min(os.nice(0) + SOLVER_NICENESS, 19)


def test_exceptions_are_raised_here(solver):
    with pytest.raises(ZeroDivisionError):
        solver.call(operator.truediv, 1, 0)
    assert solver.call(operator.add, 2, 3) == 5


def test_a_call_past_its_deadline_kills_the_child_and_the_next_call_gets_a_new_one(solver):
    first = solver.call(os.getpid)
    started = time.monotonic()
    with pytest.raises(SolverTimeout, match='0.5 s'):
        solver.call(time.sleep, 30, timeout=0.5)
    assert time.monotonic() - started < 10
    second = solver.call(os.getpid)
    assert second != first
    assert solver.call(math.sqrt, 9.0) == 3.0


def counting(n: int, progress) -> int:
    """Reports 1..n, then returns n (runs in the child)."""
    for i in range(1, n + 1):
        progress(i)
    return n


def test_progress_reports_arrive_before_the_result(solver):
    seen = []
    assert solver.call(counting, 5, progress=seen.append) == 5
    assert seen == [1, 2, 3, 4, 5]


def test_stop_kills_a_running_call_which_raises_cancelled(solver):
    solver.call(os.getpid)                          # the child is up
    child = solver.pid
    outcome = []
    thread = threading.Thread(target=lambda: outcome.append(_run(solver)))
    thread.start()
    while not solver.stop():                        # until the call is running
        time.sleep(0.01)
    thread.join(10)
    assert outcome and isinstance(outcome[0], SolveCancelled)
    assert not os.path.exists(f'/proc/{child}')     # killed and reaped
    assert solver.call(math.sqrt, 4.0) == 2.0       # a new child serves the next call
    assert solver.pid != child


def test_a_stop_as_a_call_ends_reaches_no_later_call(solver, monkeypatch):
    child = solver.call(os.getpid)
    recycle = solver._recycle_if_large

    def stopped_as_it_ends():                        # another thread's stop() lands here
        assert solver.stop()
        recycle()

    monkeypatch.setattr(solver, '_recycle_if_large', stopped_as_it_ends)
    assert solver.call(math.sqrt, 9.0) == 3.0        # the call ends as it would have
    monkeypatch.undo()
    assert solver.call(os.getpid) != child           # on a new child: the stopped one is gone
    assert solver.call(math.sqrt, 4.0) == 2.0


def test_stop_without_a_running_call_does_nothing(solver):
    child = solver.call(os.getpid)
    assert solver.stop() is False
    assert solver.call(os.getpid) == child


def test_the_child_is_named(solver):
    named = SolverProcess(name='ap-test-lane')
    try:
        pid = named.call(os.getpid)
        assert open(f'/proc/{pid}/comm').read().strip() == 'ap-test-lane'
    finally:
        named.close()


def _run(solver):
    try:
        return solver.call(time.sleep, 30)
    except SolveCancelled as exc:
        return exc


_held: list[bytearray] = []


def hold(size: int) -> int:
    """In the child: keep ``size`` bytes (touched) after returning, as a large solve's heap."""
    _held.append(bytearray(b'\1' * size))
    return os.getpid()


def test_a_call_that_leaves_the_child_large_replaces_it_with_a_fresh_one(solver):
    solver.call(os.getpid)
    baseline = solver.baseline
    assert baseline and solver.resident_bytes() <= RECYCLE_FACTOR * baseline
    grown = solver.call(hold, baseline)               # doubles the child's resident size
    assert solver.recycled == 1
    assert solver.pid != grown and not os.path.exists(f'/proc/{grown}')
    assert solver.call(operator.add, 2, 3) == 5       # the fresh child serves
    assert solver.resident_bytes() <= RECYCLE_FACTOR * baseline
    small = solver.call(hold, baseline // 100)        # below the factor: kept
    assert solver.pid == small and solver.recycled == 1


def churn(size: int) -> int:
    """In the child: touch ``size`` bytes in 64 kB blocks (below glibc's mmap threshold: they
    come from the heap), keep a 100 kB block allocated above them (too large for the holes
    the blocks' temporaries left) and free the rest, as a solve's temporary arrays leave the
    heap: free, but not at its top, where glibc would give it back by itself."""
    blocks = [bytearray(b'\1' * 65_536) for _ in range(size // 65_536)]
    _held.append(bytearray(b'\1' * 100_000))
    del blocks
    return os.getpid()


def test_a_call_s_freed_heap_goes_back_to_the_system_and_the_child_is_kept(solver):
    first = solver.call(os.getpid)
    assert solver.call(churn, 2 * solver.baseline) == first
    assert solver.recycled == 0 and solver.resident_bytes() <= RECYCLE_FACTOR * solver.baseline


def test_close_during_a_call_cancels_it_and_leaves_the_pipe_to_its_thread(solver):
    solver.call(os.getpid)
    outcome = []
    thread = threading.Thread(target=lambda: outcome.append(_run(solver)))
    thread.start()
    while not solver._lock.locked():                  # the call is running
        time.sleep(0.01)
    solver.close()
    thread.join(10)
    assert outcome and isinstance(outcome[0], SolveCancelled)
    with pytest.raises(SolveCancelled):
        solver.call(os.getpid)                        # closed for good
