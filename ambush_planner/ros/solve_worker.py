"""One background solver thread for the node: equal requests share one solve, bursts coalesce.

Pure Python (no rclpy), so it is tested on its own. Jobs are ``(key, function)`` pairs:

- :meth:`SolveWorker.submit` returns a :class:`concurrent.futures.Future`; a job whose key equals
  a pending or running job's shares that job's future (requests during a solve for the same
  inputs share its result).
- :meth:`SolveWorker.submit_latest` puts a job in a named *slot* that holds at most one pending
  job: a newer submission replaces the older one (bursts of map updates cause one replan).

Jobs run one at a time, in submission order, so at most one solve runs at a time.
"""
from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable, Hashable
from concurrent.futures import Future
from typing import Any


class SolveWorker:
    """A single worker thread running submitted jobs in order (see the module docstring)."""

    def __init__(self, on_done: Callable[[], None] | None = None, name: str = 'solve-worker') -> None:
        self._on_done = on_done
        self._lock = threading.Condition()
        self._pending: OrderedDict[Hashable, tuple[Callable[[], Any], Future]] = OrderedDict()
        self._slots: dict[str, Hashable] = {}
        self._running: tuple[Hashable, Future] | None = None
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
        if self._running is not None and self._running[0] == key:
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
                self._running = None
            if self._on_done is not None:
                self._on_done()
