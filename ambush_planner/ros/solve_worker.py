"""One background solver thread for the node: equal requests share one solve, bursts coalesce.

Pure Python (no rclpy), so it is tested on its own. Jobs are ``(key, function)`` pairs:

- :meth:`SolveWorker.submit` returns a :class:`concurrent.futures.Future`; a job whose key equals
  a pending or running job's shares that job's future (requests during a solve for the same
  inputs share its result).
- :meth:`SolveWorker.submit_latest` puts a job in a named *slot* that holds at most one pending
  job: a newer submission replaces the older one (bursts of map updates cause one replan).

Jobs run one at a time, in submission order, so at most one solve runs at a time.
:meth:`SolveWorker.cancel` withdraws a pending job or stops the running one; a job submitted
while a job of its key is being stopped does not share the stopped one's fate: it queues.

A :class:`SolveLane` is one worker thread feeding one
:class:`~ambush_planner.ros.solve_process.SolverProcess`: the node runs one lane per kind of
work (the mission, queries, the action), so that an operator's long query never delays the
vehicle's replan, and stopping an action's solve stops nothing else.
"""
from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable, Hashable
from concurrent.futures import Future
from typing import Any

from ..progress import STARTED, Progress
from .solve_process import SolverProcess


class SolveWorker:
    """A single worker thread running submitted jobs in order (see the module docstring)."""

    def __init__(self, on_done: Callable[[], None] | None = None, name: str = 'solve-worker') -> None:
        self._on_done = on_done
        self._lock = threading.Condition()
        self._pending: OrderedDict[Hashable, tuple[Callable[[], Any], Future]] = OrderedDict()
        self._slots: dict[str, Hashable] = {}
        self._running: tuple[Hashable, Future] | None = None
        self._stopping = False           # cancel() stopped the running job
        self._closed = False
        self._thread = threading.Thread(target=self._loop, name=name, daemon=True)
        self._thread.start()

    def submit(self, key: Hashable, job: Callable[[], Any]) -> Future:
        """Run ``job`` unless a job with ``key`` is pending or running; return its future."""
        with self._lock:
            shared = self._find(key)
            if shared is not None:
                return shared
            return self._enqueue(key, job)

    def submit_latest(self, slot: str, key: Hashable, job: Callable[[], Any]) -> Future:
        """Like :meth:`submit`, but a pending job in ``slot`` is replaced (its future cancelled)."""
        with self._lock:
            shared = self._find(key)
            if shared is not None:
                return shared
            old = self._slots.pop(slot, None)
            if old is not None and old in self._pending:
                _, old_future = self._pending.pop(old)
                old_future.cancel()
            self._slots[slot] = key
            return self._enqueue(key, job)

    def cancel(self, key: Hashable, stop_running: Callable[[], object]) -> bool:
        """Withdraw the pending job ``key`` (its future is cancelled), or call ``stop_running``
        if it is the running one (which makes it fail); returns whether it was found."""
        with self._lock:
            if key in self._pending:
                _, future = self._pending.pop(key)
                future.cancel()
                return True
            if self._running is not None and self._running[0] == key:
                stop_running()
                self._stopping = True       # later submits of this key must not join it
                return True
            return False

    @property
    def queued(self) -> int:
        """Jobs waiting to run (the running one not included)."""
        with self._lock:
            return len(self._pending)

    @property
    def busy(self) -> bool:
        with self._lock:
            return self._running is not None or bool(self._pending)

    def close(self, timeout: float | None = None) -> None:
        """Cancel pending jobs, let the running one finish (up to ``timeout``), stop the thread."""
        with self._lock:
            self._closed = True
            for _, future in self._pending.values():
                future.cancel()
            self._pending.clear()
            self._lock.notify_all()
        self._thread.join(timeout)

    # --- internals ----------------------------------------------------------------------------
    def _find(self, key: Hashable) -> Future | None:
        if self._running is not None and self._running[0] == key and not self._stopping:
            return self._running[1]
        if key in self._pending:
            return self._pending[key][1]
        return None

    def _enqueue(self, key: Hashable, job: Callable[[], Any]) -> Future:
        if self._closed:
            raise RuntimeError('the solve worker is closed')
        future: Future = Future()
        self._pending[key] = (job, future)
        self._lock.notify_all()
        return future

    def _loop(self) -> None:
        while True:
            with self._lock:
                while not self._pending and not self._closed:
                    self._lock.wait()
                if self._closed:
                    return
                key, (job, future) = self._pending.popitem(last=False)
                for slot, slot_key in list(self._slots.items()):
                    if slot_key == key:
                        del self._slots[slot]
                self._running = (key, future)
            if future.set_running_or_notify_cancel():
                try:
                    future.set_result(job())
                except BaseException as exc:  # noqa: BLE001 - handed to the waiting caller
                    future.set_exception(exc)
            with self._lock:
                self._running, self._stopping = None, False
            if self._on_done is not None:
                self._on_done()


class SolveLane:
    """One solve worker and its solver process (see the module docstring): ``submit`` and
    ``submit_latest`` take the key and then what :meth:`SolverProcess.call` takes; a
    ``progress`` callback also gets :data:`~ambush_planner.progress.STARTED` when the job
    leaves the queue. ``start``: spawn the process now (else at the first job)."""

    def __init__(self, name: str, on_done: Callable[[], None] | None = None,
                 start: bool = True) -> None:
        self.process = SolverProcess(start=start, name=f'ap-{name}')
        self.worker = SolveWorker(on_done=on_done, name=f'solve-{name}')

    def submit(self, key: Hashable, function: Callable[..., Any], *args: Any,
               **kwargs: Any) -> Future:
        return self.worker.submit(key, self._job(function, args, kwargs))

    def submit_latest(self, slot: str, key: Hashable, function: Callable[..., Any], *args: Any,
                      **kwargs: Any) -> Future:
        return self.worker.submit_latest(slot, key, self._job(function, args, kwargs))

    def _job(self, function: Callable[..., Any], args: tuple, kwargs: dict) -> Callable[[], Any]:
        def run() -> Any:
            if kwargs.get('progress') is not None:
                kwargs['progress'](Progress(STARTED))
            return self.process.call(function, *args, **kwargs)
        return run

    @property
    def queued(self) -> int:
        """Jobs waiting in this lane (the running one not included)."""
        return self.worker.queued

    def cancel(self, key: Hashable) -> bool:
        """Withdraw job ``key``, or stop its process if it is running (it raises
        :class:`~ambush_planner.errors.SolveCancelled`; the next job gets a new process)."""
        return self.worker.cancel(key, self.process.stop)

    def close(self, timeout: float | None = None) -> None:
        """Stop the process (a running solve is abandoned) and the worker thread."""
        self.process.close()
        self.worker.close(timeout)
