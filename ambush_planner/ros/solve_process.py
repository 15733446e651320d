"""Run solves in a child process, so that they never hold the node's GIL.

Building a large graph spends long stretches inside numpy and scipy calls that keep the GIL
(a sort of a few million pairs: 0.7 s), which would stall the node's dispatch and map
callbacks if the solve ran on a thread. :class:`SolverProcess` keeps one child process,
*spawned* (it inherits no rclpy or DDS state, and never forks a threaded process), runs one
picklable call at a time there, and returns its result or re-raises its exception. The child
runs :data:`SOLVER_NICENESS` steps nicer than the node, so that on a busy vehicle computer
the node's dispatches and map callbacks get the CPU before a background solve does. A call
past its deadline kills the child (it cannot be interrupted otherwise) and raises
:class:`~ambush_planner.errors.SolverTimeout`; a fresh child is started at once for the next
call (the limit counts from the call's start: a child's start-up does not count).
:meth:`SolverProcess.stop`, from any thread, kills the child of a running call, which raises
:class:`~ambush_planner.errors.SolveCancelled`. A call may pass a ``progress`` callback: the
function then runs with ``progress=`` a callable that sends each report back over the pipe,
and the callback gets them in the caller's thread before the result.
The child's thread name (``/proc/PID/comm``) is the process's ``name``.

Memory: a child imports the planner before its first call and reports ready; its resident size
then is its baseline. After each call the child hands the heap the call freed back to the
system (glibc's ``malloc_trim``), and a call that still leaves it more than
:data:`RECYCLE_FACTOR` times its baseline (Python keeps what it holds, and fragments) replaces
the child with a fresh one, started at once. One owner for the pipe: only the thread running a
call touches it; :meth:`close` from another thread kills the child and leaves closing the pipe
to that thread.

Pure Python, no rclpy: the node's :class:`~ambush_planner.ros.solve_worker.SolveWorker`
thread calls :meth:`SolverProcess.call` and waits on the pipe without the GIL.
"""
from __future__ import annotations

import ctypes
import importlib
import multiprocessing
import os
import signal
import threading
import time
from collections.abc import Callable
from multiprocessing.connection import Connection
from typing import Any

from ..errors import SolveCancelled, SolverError, SolverTimeout
from ..memory import resident_bytes

PR_SET_PDEATHSIG, PR_SET_NAME = 1, 15
#: Tags of the child's messages: a progress report, the call's value, its exception.
PROGRESS, RETURNED, RAISED = 'progress', 'returned', 'raised'
#: The child's first message: it has imported the planner (what every call needs).
READY = 'ready'
#: A child whose resident size exceeds its baseline by this factor after a call is replaced.
RECYCLE_FACTOR = 1.2
#: Longest wait (s) for a new child to be ready (its imports; seconds on a busy computer).
START_TIMEOUT = 120.0
#: What the child imports before its first call.
PRELOAD = 'ambush_planner.sampled'
#: How much lower the solver process's CPU priority is than the node's (``nice`` steps).
SOLVER_NICENESS = 5


def _no_trim(pad: int) -> int:
    """Where there is no glibc: nothing to hand back."""
    return 0


def _serve(connection: Connection, name: str) -> None:
    """The child's loop: import :data:`PRELOAD` and send ``(READY, None)``; then receive
    ``(function, args, kwargs, with_progress)``, send
    ``(PROGRESS, report)`` messages while it runs and then ``(RETURNED | RAISED, value)``."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)          # the parent decides when to stop
    trim: Callable[[int], int] = _no_trim
    try:                                                  # die with the parent (Linux)
        libc = ctypes.CDLL('libc.so.6', use_errno=True)
        libc.prctl(PR_SET_PDEATHSIG, signal.SIGTERM)
        libc.prctl(PR_SET_NAME, ctypes.c_char_p(name.encode()[:15]))
        trim = libc.malloc_trim
    except (OSError, AttributeError):
        pass
    try:
        os.nice(SOLVER_NICENESS)
    except OSError:
        pass
    importlib.import_module(PRELOAD)
    try:
        connection.send((READY, None))
    except OSError:
        return
    while True:
        try:
            function, args, kwargs, with_progress = connection.recv()
        except (EOFError, OSError):
            return
        if with_progress:
            kwargs = dict(kwargs, progress=lambda report: connection.send((PROGRESS, report)))
        try:
            reply = (RETURNED, function(*args, **kwargs))
        except BaseException as exc:  # noqa: BLE001 - handed back to the caller
            reply = (RAISED, exc)
        trim(0)        # freed heap back to the system before the parent measures the child
        try:
            connection.send(reply)
        except (BrokenPipeError, OSError):
            return
        except Exception as exc:  # noqa: BLE001 - e.g. an unpicklable result
            connection.send((RAISED, SolverError(f'the solve result could not be returned: {exc}')))


class SolverProcess:
    """One spawned child process running calls one at a time (see the module docstring).
    ``name``: the child's thread name (at most 15 bytes are kept)."""

    def __init__(self, start: bool = True, name: str = 'ap-solver') -> None:
        self._context = multiprocessing.get_context('spawn')
        self.name = name
        self._lock = threading.Lock()    # held by the running call
        self._state = threading.Lock()   # guards _calling and _stopped
        self._process: multiprocessing.process.BaseProcess | None = None
        self._connection: Connection | None = None
        self._calling = False            # a call is running
        self._stopped = False            # stop() was called during the running call
        self._closed = False
        self._ready = False              # the child sent READY
        #: The child's resident size (bytes) when ready, before any call; None until known.
        self.baseline: int | None = None
        #: Children replaced because a call left them too large.
        self.recycled = 0
        if start:
            self._ensure()

    def _ensure(self) -> Connection:
        if self._closed:
            raise SolveCancelled('the solver process is closed')
        if self._process is None or not self._process.is_alive():
            self._ready = False
            parent, child = self._context.Pipe()
            self._process = self._context.Process(target=_serve, args=(child, self.name),
                                                  name=self.name, daemon=True)
            self._process.start()
            child.close()
            self._connection = parent
        assert self._connection is not None
        return self._connection

    @property
    def pid(self) -> int | None:
        return self._process.pid if self._process is not None else None

    def resident_bytes(self) -> int | None:
        """The child's resident size in bytes (None: no child)."""
        pid = self.pid
        return resident_bytes(pid) if pid is not None else None

    def call(self, function: Callable[..., Any], *args: Any, timeout: float | None = None,
             progress: Callable[[Any], None] | None = None, **kwargs: Any) -> Any:
        """``function(*args, **kwargs)`` in the child; its exception is re-raised here. With
        ``progress``, the function gets ``progress=`` a callable whose reports reach
        ``progress`` here, in this thread, while the call runs."""
        with self._lock:
            with self._state:
                self._calling = True
            try:
                tag, value = self._run(function, args, kwargs, timeout, progress)
                self._recycle_if_large()
            finally:
                with self._state:
                    if self._stopped and self._process is not None:
                        self._kill()             # stopped as the call ended: its child is dying
                    self._calling = self._stopped = False
        if tag == RETURNED:
            return value
        raise value

    def _run(self, function: Callable[..., Any], args: tuple, kwargs: dict,
             timeout: float | None, progress: Callable[[Any], None] | None) -> tuple[str, Any]:
        """One call, with the lock held: ``(RETURNED | RAISED, value)``."""
        connection = self._ensure()
        if self._take_stop():                      # stopped while the child was starting
            self._kill()
            raise SolveCancelled('the solve was cancelled (its process was stopped)')
        try:
            if not self._ready:
                self._wait_ready(connection)
            # The limit is the call's: a child's start-up (imports) does not count.
            deadline = None if timeout is None else time.monotonic() + timeout
            connection.send((function, args, kwargs, progress is not None))
            while True:
                left = None if deadline is None else max(0.0, deadline - time.monotonic())
                if not connection.poll(left):
                    self._restart()
                    raise SolverTimeout(f'the solve did not finish within {timeout:g} s and '
                                        'was stopped')
                tag, value = connection.recv()
                if tag != PROGRESS:
                    return tag, value
                if progress is not None:
                    progress(value)
        except (EOFError, OSError):               # the child died, or stop() killed it
            code = self._process.exitcode if self._process is not None else None
            stopped = self._take_stop()
            self._restart()
            if stopped:
                raise SolveCancelled('the solve was cancelled (its process was stopped)') \
                    from None
            raise SolverError(f'the solver process died (exit code {code})') from None

    def _take_stop(self) -> bool:
        """Whether stop() was called during this call (then answered here, once)."""
        with self._state:
            stopped, self._stopped = self._stopped, False
            return stopped

    def _wait_ready(self, connection: Connection) -> None:
        if not connection.poll(START_TIMEOUT):
            self._kill()
            raise SolverError(f'the solver process did not start within {START_TIMEOUT:g} s')
        connection.recv()                          # (READY, None)
        self._ready = True
        if self.baseline is None:
            self.baseline = self.resident_bytes()

    def _recycle_if_large(self) -> None:
        """Replace the child if the call left it more than RECYCLE_FACTOR x its baseline."""
        size = self.resident_bytes()
        if self.baseline is None or size is None or size <= RECYCLE_FACTOR * self.baseline:
            return
        self._restart()
        self.recycled += 1

    def _restart(self) -> None:
        """Kill the child and start a fresh one at once (it imports while idle, ready for the
        next call), unless the process is closed."""
        self._kill()
        if not self._closed:
            self._ensure()

    def stop(self) -> bool:
        """Kill the child if a call is running (from any thread): that call raises
        :class:`~ambush_planner.errors.SolveCancelled` and the next call starts a new child.
        Returns whether a call was running. A call that ends as it is stopped ends as it
        would have; the stop reaches no later call."""
        with self._state:
            if not self._calling:
                return False
            self._stopped = True         # seen by the call if its child is still starting
            process = self._process
            if process is not None and process.pid is not None:
                process.kill()
            return True

    def _kill(self) -> None:
        if self._process is not None:
            self._process.kill()
            self._process.join(5)
        if self._connection is not None:
            self._connection.close()
        self._process = self._connection = None

    def close(self) -> None:
        """Stop the child; a running call is abandoned (it raises in its own thread, which
        closes the pipe). Later calls raise :class:`~ambush_planner.errors.SolveCancelled`."""
        self._closed = True
        while True:
            if self._lock.acquire(blocking=False):
                try:
                    self._kill()
                finally:
                    self._lock.release()
                return
            if self.stop():
                return
