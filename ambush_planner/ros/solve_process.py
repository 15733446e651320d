"""Run solves in a child process, so that they never hold the node's GIL.

Building a large graph spends long stretches inside numpy and scipy calls that keep the GIL
(a sort of a few million pairs: 0.7 s), which would stall the node's dispatch and map
callbacks if the solve ran on a thread. :class:`SolverProcess` keeps one child process,
*spawned* (it inherits no rclpy or DDS state, and never forks a threaded process), runs one
picklable call at a time there, and returns its result or re-raises its exception. The child
runs :data:`SOLVER_NICENESS` steps nicer than the node, so that on a busy vehicle computer
the node's dispatches and map callbacks get the CPU before a background solve does. A call
past its deadline kills the child (it cannot be interrupted otherwise) and raises
:class:`~ambush_planner.errors.SolverTimeout`; the next call starts a fresh child.

Pure Python, no rclpy: the node's :class:`~ambush_planner.ros.solve_worker.SolveWorker`
thread calls :meth:`SolverProcess.call` and waits on the pipe without the GIL.
"""
from __future__ import annotations

import ctypes
import multiprocessing
import os
import signal
import threading
from collections.abc import Callable
from multiprocessing.connection import Connection
from typing import Any

from ..errors import SolverError, SolverTimeout

PR_SET_PDEATHSIG = 1
#: How much lower the solver process's CPU priority is than the node's (``nice`` steps).
SOLVER_NICENESS = 5


def _serve(connection: Connection) -> None:
    """The child's loop: receive ``(function, args, kwargs)``, send ``(ok, value)``."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)          # the parent decides when to stop
    try:                                                  # die with the parent (Linux)
        ctypes.CDLL('libc.so.6', use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGTERM)
    except (OSError, AttributeError):
        pass
    try:
        os.nice(SOLVER_NICENESS)
    except OSError:
        pass
    while True:
        try:
            function, args, kwargs = connection.recv()
        except (EOFError, OSError):
            return
        try:
            reply = (True, function(*args, **kwargs))
        except BaseException as exc:  # noqa: BLE001 - handed back to the caller
            reply = (False, exc)
        try:
            connection.send(reply)
        except (BrokenPipeError, OSError):
            return
        except Exception as exc:  # noqa: BLE001 - e.g. an unpicklable result
            connection.send((False, SolverError(f'the solve result could not be returned: {exc}')))


class SolverProcess:
    """One spawned child process running calls one at a time (see the module docstring)."""

    def __init__(self, start: bool = True) -> None:
        self._context = multiprocessing.get_context('spawn')
        self._lock = threading.Lock()
        self._process: multiprocessing.process.BaseProcess | None = None
        self._connection: Connection | None = None
        if start:
            self._ensure()

    def _ensure(self) -> Connection:
        if self._process is None or not self._process.is_alive():
            parent, child = self._context.Pipe()
            self._process = self._context.Process(target=_serve, args=(child,),
                                                  name='ambush-planner-solver', daemon=True)
            self._process.start()
            child.close()
            self._connection = parent
        assert self._connection is not None
        return self._connection

    @property
    def pid(self) -> int | None:
        return self._process.pid if self._process is not None else None

    def call(self, function: Callable[..., Any], *args: Any, timeout: float | None = None,
             **kwargs: Any) -> Any:
        """``function(*args, **kwargs)`` in the child; its exception is re-raised here."""
        with self._lock:
            connection = self._ensure()
            connection.send((function, args, kwargs))
            if not connection.poll(timeout):
                self._kill()
                raise SolverTimeout(f'the solve did not finish within {timeout:g} s and was '
                                    'stopped')
            try:
                ok, value = connection.recv()
            except (EOFError, OSError):
                code = self._process.exitcode if self._process is not None else None
                self._kill()
                raise SolverError(f'the solver process died (exit code {code})') from None
        if ok:
            return value
        raise value

    def _kill(self) -> None:
        if self._process is not None:
            self._process.kill()
            self._process.join(5)
        if self._connection is not None:
            self._connection.close()
        self._process = self._connection = None

    def close(self) -> None:
        """Stop the child (a running call is abandoned)."""
        self._kill()
