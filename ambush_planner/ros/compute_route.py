"""``~/compute_route`` (``ambush_planner_msgs/action/ComputeRoute``): a plan with feedback,
cancel and preemption, for Nav2-style clients of long plans.

A query like ``~/plan_route``: the plan is stored (``~/dispatch`` draws from it by
``plan_id``) and one realization is returned in the result, to the caller only; it never
changes a mission or what the vehicle drives. ``use_start = false`` plans from the vehicle's
latest pose.

Solves run in the action's own solver process (:class:`~ambush_planner.ros.solve_worker.SolveLane`),
so that stopping one stops nothing else. Feedback: every
:class:`~ambush_planner.progress.Progress` report of the solve (graph built, each solver round
with the bounds proved so far, each solved game, each site round). Cancel stops the solver
process at once (the goal ends CANCELED with error code CANCELED); a new goal preempts the
running one the same way (it is aborted with error code CANCELED).
"""
from __future__ import annotations

import threading
import time
from collections import deque
from typing import TYPE_CHECKING, Any

from ambush_planner_msgs.action import ComputeRoute
from builtin_interfaces.msg import Duration
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.action.server import ServerGoalHandle
from rclpy.callback_groups import CallbackGroup

from ..errors import SolveCancelled
from ..progress import Progress
from .request_error import RequestError
from .solve_worker import SolveLane

if TYPE_CHECKING:
    from .node import AmbushPlannerNode

R = ComputeRoute.Result
#: The result's error code when use_start is false and no vehicle pose was received.
NO_VEHICLE_POSE = R.NO_VEHICLE_POSE


def duration(seconds: float) -> Duration:
    whole = int(seconds)
    return Duration(sec=whole, nanosec=int((seconds - whole) * 1e9))


class ComputeRouteServer:
    """The action server of ``node`` (see the module docstring); ``lane`` runs its solves."""

    def __init__(self, node: AmbushPlannerNode, lane: SolveLane, group: CallbackGroup) -> None:
        self.lane = lane
        self._node = node
        self._lock = threading.Lock()
        self._current: ServerGoalHandle | None = None
        self._preempted: set[bytes] = set()
        self._executing = 0                     # goals whose execute coroutine runs
        self._idle = threading.Event()          # set while none does
        self._idle.set()
        self._server = ActionServer(
            node, ComputeRoute, '~/compute_route', execute_callback=self._execute,
            goal_callback=lambda goal: GoalResponse.ACCEPT,
            handle_accepted_callback=self._accepted,
            cancel_callback=lambda goal_handle: CancelResponse.ACCEPT, callback_group=group)

    def _accepted(self, goal_handle: ServerGoalHandle) -> None:
        """A new goal preempts the one running (its solve is stopped by its own coroutine)."""
        with self._lock:
            previous, self._current = self._current, goal_handle
            if previous is not None and previous.is_active:
                self._preempted.add(bytes(previous.goal_id.uuid))
        goal_handle.execute()
        self._node.wake()

    def destroy(self, timeout: float = 2.0) -> None:
        """Stop serving: the running goal's solve is stopped (the goal ends CANCELED), then the
        server is destroyed; waits up to ``timeout`` s for the goal to end."""
        with self._lock:
            current = self._current
            if current is not None and current.is_active:
                self._preempted.add(bytes(current.goal_id.uuid))   # its solve stops
        self._node.wake()
        self._idle.wait(timeout)
        self._server.destroy()

    def _stopping(self, goal_handle: ServerGoalHandle) -> bool:
        with self._lock:
            return goal_handle.is_cancel_requested or \
                bytes(goal_handle.goal_id.uuid) in self._preempted

    async def _execute(self, goal_handle: ServerGoalHandle) -> Any:
        with self._lock:
            self._executing += 1
            self._idle.clear()
        try:
            return await self._run(goal_handle, goal_handle.request)
        finally:
            with self._lock:
                self._executing -= 1
                if not self._executing:
                    self._idle.set()

    async def _run(self, goal_handle: ServerGoalHandle, goal: Any) -> Any:
        node = self._node
        started = time.monotonic()
        result = ComputeRoute.Result()
        reports: deque[Progress] = deque()

        def progress(report: Progress) -> None:        # in the lane's worker thread
            reports.append(report)
            node.wake()

        def publish_feedback() -> None:
            while reports:
                r = reports.popleft()
                goal_handle.publish_feedback(ComputeRoute.Feedback(
                    stage=r.stage, round=int(r.round), upper_bound=float(r.upper),
                    lower_bound=float(r.lower), detail=r.detail,
                    elapsed=duration(time.monotonic() - started)))

        def stop() -> bool:
            publish_feedback()
            return self._stopping(goal_handle)

        try:
            inputs = node.query_inputs(goal.start if goal.use_start else None, goal.goal,
                                       goal.ambush_radius, int(goal.num_ambushes),
                                       goal.max_length_ratio)
            stored = await node.solve(inputs, self.lane, key=bytes(goal_handle.goal_id.uuid),
                                      progress=progress, stop=stop)
            publish_feedback()
            if self._stopping(goal_handle):
                raise SolveCancelled('cancelled after the solve finished')
            result.path = await node.draw_for_caller(stored, 'compute_route')
            result.error_code, result.distribution = R.NONE, stored.message
        except SolveCancelled:
            result.error_code = R.CANCELED
        except RequestError as exc:
            result.error_code, result.error_msg = exc.code, str(exc)
        except Exception as exc:  # noqa: BLE001 - never let a goal crash the node
            node.log_failure('compute_route')
            result.error_code, result.error_msg = R.UNKNOWN, f'internal error: {exc}'
        result.planning_time = duration(time.monotonic() - started)
        with self._lock:
            preempted = bytes(goal_handle.goal_id.uuid) in self._preempted
            self._preempted.discard(bytes(goal_handle.goal_id.uuid))
        if result.error_code == R.CANCELED:
            result.error_msg = 'preempted by a newer goal' if preempted else 'cancelled'
        if result.error_code == R.NONE:
            goal_handle.succeed()
        elif goal_handle.is_cancel_requested and not preempted:
            goal_handle.canceled()
        else:
            goal_handle.abort()
        node.get_logger().info(f'compute_route: error code {result.error_code} after '
                               f'{time.monotonic() - started:.2f} s')
        return result
