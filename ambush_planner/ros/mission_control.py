"""The node's side of missions; their rules, without ROS, are :mod:`~ambush_planner.ros.mission`.

A goal on ``goal_pose`` starts a mission from the vehicle's latest pose (``vehicle_pose``). Its
plan runs on the mission's own solver lane; the route is published on ``~/dispatched_path``
once the plan and the draw are in the run log, and every step on ``~/mission_state`` (and in
the log). A change of the map or the reward map replans from the vehicle's pose (throttled,
never debounced); arrival, a new goal, ``~/cancel_mission``, deactivation or a plan that fails
end the mission, and every end but arrival sends the vehicle an empty path. Nothing else
publishes on these two topics.
"""
from __future__ import annotations

import math
import threading
import time
from concurrent.futures import Future
from typing import TYPE_CHECKING

import numpy as np
from ambush_planner_msgs.msg import MissionState as MissionStateMsg
from ambush_planner_msgs.srv import CancelMission
from geometry_msgs.msg import PoseStamped, PoseWithCovarianceStamped
from nav_msgs.msg import Path
from rclpy.publisher import Publisher
from rclpy.subscription import RCLError

from ..errors import SolverTimeout
from . import conversions
from .mission import Mission, MissionState, route_blocked
from .plan_store import PlanInputs, StoredPlan
from .qos import LATCHED, RELIABLE
from .recorder import NullRecorder
from .request_error import E, RequestError, check_pose, error_code_of, log_failed_message
from .solve_worker import SolveLane

if TYPE_CHECKING:
    from .node import AmbushPlannerNode


class MissionControl:
    """The vehicle's mission for ``node`` (see the module docstring): the vehicle's latest pose,
    the running mission, their two publishers. Its state is guarded by ``lock``, the node's;
    ``lane`` runs its plans; ``recorder`` logs every step."""

    def __init__(self, node: AmbushPlannerNode, lock: threading.RLock, lane: SolveLane,
                 recorder: NullRecorder) -> None:
        self._node, self._lock, self.lane, self._recorder = node, lock, lane, recorder
        self.vehicle: tuple[float, float] | None = None     # map-frame metres
        self.vehicle_heading: float | None = None            # rad, counter-clockwise from +x
        self._mission: Mission | None = None
        self._started = 0                                    # missions so far
        self._path_pub = node.create_lifecycle_publisher(Path, '~/dispatched_path', RELIABLE)
        self._state_pub = node.create_lifecycle_publisher(MissionStateMsg, '~/mission_state',
                                                          LATCHED)

    def destroy(self) -> None:
        for publisher in (self._path_pub, self._state_pub):
            self._node.destroy_lifecycle_publisher(publisher)
        self._mission = None

    def idle(self) -> None:
        """Publish that no mission runs (at activation)."""
        self._state_pub.publish(MissionStateMsg(state=MissionStateMsg.IDLE))

    # --- inputs --------------------------------------------------------------------------------
    def on_vehicle_pose(self, msg: PoseWithCovarianceStamped) -> None:
        node = self._node
        x, y = conversions.pose_xy(msg.pose)
        if msg.header.frame_id != node.map_frame or not (math.isfinite(x) and math.isfinite(y)):
            node.get_logger().warning(
                f'vehicle pose ignored: frame {msg.header.frame_id!r} (not {node.map_frame!r}: '
                'no tf in this stack) or not finite', throttle_duration_sec=5.0)
            return
        with self._lock:
            self.vehicle, self.vehicle_heading = (x, y), conversions.pose_yaw(msg.pose)
            mission = self._mission
            arrived = mission is not None and mission.active and mission.record((x, y))
            if arrived:
                mission.end(MissionState.SUCCEEDED, 'arrived')
        if arrived:
            self._report(mission)

    def on_goal_pose(self, msg: PoseStamped) -> None:
        node, params = self._node, self._node.params
        goal = conversions.pose_xy(msg)
        with self._lock:
            previous, vehicle = self._mission, self.vehicle
            self._started += 1
            radius = float(params['ambush_radius'])
            mission = Mission(
                mission_id=f'mission-{self._started:04d}', goal=goal,
                origin=vehicle if vehicle is not None else goal, ambush_radius=radius,
                num_ambushes=int(params['num_ambushes']),
                goal_tolerance=float(params['goal_tolerance']),
                depot_radius=params.settings(ambush_radius=radius, num_ambushes=1,
                                             seed=None).safe_radius_m(at_pose=True))
            self._mission = mission
        if previous is not None and previous.active:
            previous.end(MissionState.PREEMPTED, f'replaced by {mission.mission_id}')
            self._report(previous)
        try:
            check_pose(msg, 'goal', node.map_frame)
            if vehicle is None:
                raise RequestError(E.INVALID_REQUEST, 'no vehicle pose received yet on '
                                                      f'{params["vehicle_pose_topic"]!r}')
        except RequestError as exc:
            self._fail(mission, exc.code, str(exc))
            return
        node.get_logger().info(f'{mission.mission_id}: to {goal} from {vehicle}')
        self._report(mission)
        self._plan(mission, replan=False)

    async def on_cancel(self, request: CancelMission.Request,
                        response: CancelMission.Response) -> CancelMission.Response:
        mission, report = self._end(MissionState.CANCELED, 'cancelled')
        if report is not None:
            await self._node.until_logged(report)
        response.canceled = report is not None
        response.mission_id = mission.mission_id if mission is not None else ''
        return response

    def cancel(self, reason: str, timeout: float) -> None:
        """End a running mission as CANCELED (the vehicle is sent an empty path) and wait up
        to ``timeout`` s for its record."""
        _, report = self._end(MissionState.CANCELED, reason)
        if report is not None:
            report.result(timeout=timeout)

    def _end(self, state: MissionState, reason: str) -> tuple[Mission | None, Future | None]:
        """End the running mission, if any: the mission and its report's record, or None."""
        with self._lock:
            mission = self._mission
            running = mission is not None and mission.active
            if running:
                mission.end(state, reason)
        return mission, self._report(mission, stop=True) if running else None

    # --- replanning ----------------------------------------------------------------------------
    def changed(self) -> None:
        """A map or the reward map changed: the running mission replans (throttled)."""
        with self._lock:
            if self._mission is None or not self._mission.active:
                return
            if not self._node.params['replan_on_map_update']:
                return
            self._mission.throttle.changed(time.monotonic())
        self.replan_if_due()

    def replan_if_due(self) -> None:
        with self._lock:
            mission = self._mission
            if mission is None or not mission.active or \
                    not mission.throttle.due(time.monotonic()):
                return
        self._plan(mission, replan=True)

    def _plan(self, mission: Mission, replan: bool) -> None:
        """Plan from the vehicle's latest pose to the mission's goal; the route is published when
        the plan is done (:meth:`_planned`)."""
        with self._lock:
            if mission is not self._mission or not mission.active:
                return
            mission.throttle.started(time.monotonic())
            start, zones = mission.position, mission.start_zones() if replan else None
            heading = self.vehicle_heading
        try:
            inputs = self._node.plan_inputs(start, mission.goal, mission.ambush_radius,
                                            mission.num_ambushes, start_zones=zones,
                                            mission_id=mission.mission_id, start_heading=heading)
        except RequestError as exc:
            with self._lock:
                mission.throttle.finished()
            self._failed(mission, replan, exc.code, str(exc))
            return
        function, kwargs = inputs.job()
        future = self.lane.submit_latest('mission', inputs, *function, **kwargs)
        future.add_done_callback(lambda f: self._planned(mission, inputs, replan, f))

    def _planned(self, mission: Mission, inputs: PlanInputs, replan: bool,
                 future: Future) -> None:
        node = self._node
        with self._lock:
            mission.throttle.finished()
        if future.cancelled():
            return
        exc = future.exception()
        if exc is not None:
            node.health.note_solve_failed(isinstance(exc, SolverTimeout), str(exc))
            self._failed(mission, replan, error_code_of(exc), str(exc))
            return
        stored = node.store(inputs, future.result())
        with self._lock:
            if mission is not self._mission or not mission.active:
                return                                   # ended while planning
            index, path, record = node.draw(stored, stored.plan_id, 'mission',
                                            mission.mission_id)
        record.add_done_callback(
            lambda record: self._recorded(mission, stored, index, path, replan, record))

    def _recorded(self, mission: Mission, stored: StoredPlan, index: int, path: Path,
                  replan: bool, record: Future) -> None:
        """A mission's route is published once its plan and its draw are on disk; a route
        that could not be recorded is not sent (the mission fails, or a replan keeps the
        route already driven, as for any failed replan)."""
        node = self._node
        error = stored.logged.exception() or record.exception()
        if error is not None:
            node.forget(stored.plan_id)
            self._failed(mission, replan, E.LOG_FAILED, log_failed_message('route', error))
            return
        with self._lock:
            if mission is not self._mission or not mission.active:
                return                                   # ended while it was being recorded
            mission.drive(stored.plan_id, stored.routes[index].points, replan)
            self._path_pub.publish(path)
        node.get_logger().info(f'{mission.mission_id}: route of plan {stored.plan_id} '
                               f'(value {stored.value:.6g}) sent'
                               + (f', replan {mission.replans}' if replan else ''))
        self._report(mission)
        self.replan_if_due()                             # a change may have come meanwhile

    def _failed(self, mission: Mission, replan: bool, code: int, message: str) -> None:
        """A mission's plan failed. A replan's failure leaves the vehicle on its route unless
        the current map blocks what is left of it; otherwise the mission fails (and stops)."""
        node = self._node
        world = node.latest_map()
        with self._lock:
            if mission is not self._mission or not mission.active:
                return
            rest = mission.remaining_route()
        settings = node.params.settings(ambush_radius=mission.ambush_radius, num_ambushes=1,
                                        seed=None)
        keep = replan and rest is not None and world is not None and \
            not route_blocked(world.map, rest, settings)
        if keep:
            mission.error_code, mission.message = code, f'replan failed: {message}'
            node.get_logger().warning(f'{mission.mission_id}: replan failed, the route ahead is '
                                      f'still free: {message}')
            self._report(mission, event='REPLAN_FAILED')
        else:
            self._fail(mission, code, message)

    def _fail(self, mission: Mission, code: int, message: str) -> None:
        mission.end(MissionState.FAILED, message, code)
        self._node.get_logger().error(f'{mission.mission_id} failed: {message}')
        self._report(mission, stop=True)

    # --- output --------------------------------------------------------------------------------
    def _report(self, mission: Mission, stop: bool = False, event: str = '') -> Future:
        """Publish and log the mission's state; ``stop``: also publish an empty path."""
        node = self._node
        stamp = node.get_clock().now()
        node.health.note_mission(mission.mission_id, mission.state.name, mission.message,
                                 mission.replans)
        self._publish(self._state_pub, conversions.mission_state_msg(mission, node.map_frame,
                                                                     stamp.to_msg()))
        logged = self._recorder.mission(mission, event or mission.state.name, stop,
                                        stamp.nanoseconds)
        if stop:
            self._publish(self._path_pub, conversions.path_msg(np.zeros((0, 2)), node.map_frame,
                                                               stamp.to_msg()))
        return logged

    def _publish(self, publisher: Publisher, msg: object) -> None:
        """Publish, unless a signal has already shut the context down (the node is stopping:
        the run log still records what happened)."""
        try:
            publisher.publish(msg)
        except RCLError:
            if self._node.context.ok():
                raise
