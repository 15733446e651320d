"""Making sure a new service client's responses reach it before its first real call.

A server sends a response only once it has matched the client's response reader, and
rmw_fastrtps waits just 100 ms for that match (ros2/rmw_fastrtps#390, #467): a new client's
first response can be dropped while discovery is still under way on a loaded machine, and
the call then never completes. :func:`warm_up` makes one call whose answer is an instant
refusal (a request the node rejects before doing anything), retried until it is answered.
Where such a call would be out of place (it would show in the node's run log),
:func:`settle` just gives discovery time to finish once the service is ready.
"""
from __future__ import annotations

import time
from typing import Any

from ambush_planner_msgs.srv import PlanRoute
from rclpy.client import Client
from rclpy.executors import Executor

from .parameters import MAX_AMBUSHES

#: Attempts, and the time each waits for its answer (s).
ATTEMPTS, ATTEMPT_TIMEOUT = 30, 2.0
#: How long :func:`settle` spins (s): discovery on localhost finishes well within it.
DISCOVERY_SETTLE = 1.0


def refused_plan_request() -> PlanRoute.Request:
    """A ``PlanRoute`` request the node refuses at once, without side effects
    (``num_ambushes`` above its cap; NO_MAP before any map)."""
    return PlanRoute.Request(num_ambushes=MAX_AMBUSHES + 1)


def warm_up(executor: Executor, client: Client, request: Any, *, attempts: int = ATTEMPTS,
            timeout: float = ATTEMPT_TIMEOUT) -> int:
    """Call ``client`` with ``request`` until it is answered; returns the retries it took.
    Raises TimeoutError after ``attempts`` unanswered calls."""
    for retries in range(attempts):
        future = client.call_async(request)
        executor.spin_until_future_complete(future, timeout_sec=timeout)
        if future.done():
            return retries
        client.remove_pending_request(future)
    raise TimeoutError(f'{client.srv_name}: no answer to {attempts} warm-up calls')


def settle(executor: Executor, seconds: float = DISCOVERY_SETTLE) -> None:
    """Spin ``executor`` for ``seconds`` (call once, after a new client's service is ready)."""
    end = time.monotonic() + seconds
    while (left := end - time.monotonic()) > 0:
        executor.spin_once(timeout_sec=min(0.05, left))
