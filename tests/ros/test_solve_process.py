"""The solver child process: results and exceptions come back, deadlines kill it (no DDS)."""
import math
import operator
import os
import time

import pytest

from ambush_planner.errors import SolverTimeout
from ambush_planner.ros.solve_process import SOLVER_NICENESS, SolverProcess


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
