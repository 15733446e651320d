"""``ambush_planner_node``: plans randomized routes on the maps it receives.

Subscribes (reliable, transient local): ``map`` (nav_msgs/OccupancyGrid), ``polygon_map``
(ambush_planner_msgs/PolygonMap), ``reward_map`` (nav_msgs/OccupancyGrid, 0..100 -> alpha).
The latest map received, of either kind, is the one planned on.

Services: ``~/plan_route`` (PlanRoute), ``~/dispatch`` (DispatchRoute), ``~/get_plan``
(nav_msgs/GetPlan). Publishes ``~/route_distribution`` (transient local), ``~/dispatched_path``
and ``~/markers``.

Solves run on one worker thread; service callbacks are coroutines that wait for it without
holding an executor thread, so dispatches, map updates and parameter changes are served while
a solve runs. Equal requests share one solve; map-update bursts coalesce into one replan.
"""
from __future__ import annotations

import math
import secrets
import threading
import time
import traceback
import uuid
from collections import OrderedDict
from concurrent.futures import Future as ThreadFuture
from dataclasses import dataclass, field

import numpy as np
import rclpy
from ambush_planner_msgs.msg import PolygonMap, RouteDistribution
from ambush_planner_msgs.srv import DispatchRoute, PlanRoute
from nav_msgs.msg import OccupancyGrid as OccupancyGridMsg
from nav_msgs.msg import Path
from nav_msgs.srv import GetPlan
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from visualization_msgs.msg import MarkerArray

from ..errors import (AmbushPlannerError, GoalOccupiedError, GoalOutsideMapError,
                      InvalidMapError, InvalidSettingsError, NoPathError, SolverTimeout,
                      StartOccupiedError, StartOutsideMapError)
from ..occupancy import OccupancyGrid
from ..polygon import PolygonEnvironment
from ..sampled import SampledPlan, plan
from . import conversions
from .parameters import MAX_AMBUSHES, NodeParameters
from .solve_worker import SolveWorker

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
RELIABLE = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
#: Plans kept for ``~/dispatch`` by id (the oldest are forgotten first).
MAX_STORED_PLANS = 100
#: Map updates within this many seconds are coalesced into one replan.
REPLAN_DELAY = 0.25
#: Extra seconds a request waits beyond ``solver_time_limit`` (graph building, decomposition).
TIMEOUT_SLACK = 5.0

E = PlanRoute.Response
ERROR_CODES: list[tuple[type[Exception], int]] = [
    (StartOutsideMapError, E.START_OUTSIDE_MAP), (GoalOutsideMapError, E.GOAL_OUTSIDE_MAP),
    (StartOccupiedError, E.START_OCCUPIED), (GoalOccupiedError, E.GOAL_OCCUPIED),
    (SolverTimeout, E.TIMEOUT), (NoPathError, E.NO_VALID_PATH),
    (InvalidSettingsError, E.INVALID_REQUEST), (InvalidMapError, E.INVALID_REQUEST),
]


class RequestError(Exception):
    """A request the node answers with ``code`` and a message instead of a plan."""

    def __init__(self, code: int, message: str) -> None:
        super().__init__(message)
        self.code = code


@dataclass(frozen=True, eq=False)
class World:
    """A map the node plans on: ``version`` changes on every accepted update; ``seed`` seeds
    the graph sampling of every plan on it (drawn from OS entropy unless the parameter is set)."""

    map: OccupancyGrid | PolygonEnvironment
    version: int
    seed: int
    message: object


@dataclass(frozen=True)
class PlanInputs:
    """Everything a plan depends on; equal inputs share one solve (the maps compare by version)."""

    world_version: int
    reward_version: int
    start: tuple[float, float]
    goal: tuple[float, float]
    settings: object
    time_limit: float
    world: World = field(compare=False, repr=False)
    rewards: OccupancyGrid | None = field(compare=False, repr=False)


@dataclass(frozen=True)
class StoredPlan:
    plan_id: str
    inputs: PlanInputs
    plan: SampledPlan
    message: RouteDistribution


def error_code_of(exc: BaseException) -> int:
    for kind, code in ERROR_CODES:
        if isinstance(exc, kind):
            return code
    return E.UNKNOWN


class AmbushPlannerNode(Node):
    """The route-planning service node (see the module docstring)."""

    def __init__(self, **kwargs) -> None:
        super().__init__('ambush_planner', **kwargs)
        self.params = NodeParameters(self)
        self.map_frame: str = self.params['map_frame']
        seed = self.params['seed']
        self._draw_rng = np.random.default_rng(seed) if seed >= 0 else None
        self._lock = threading.RLock()
        self._world: World | None = None
        self._rewards: OccupancyGrid | None = None
        self._reward_version = 0
        self._versions = 0
        self._plans: OrderedDict[str, StoredPlan] = OrderedDict()
        self._latest: str | None = None
        self._active: tuple[tuple[float, float], tuple[float, float], float, int] | None = None
        self._plan_counter = 0

        group = ReentrantCallbackGroup()
        self._wake = self.create_guard_condition(lambda: None, callback_group=group)
        self._worker = SolveWorker(on_done=self._wake.trigger)
        self._distribution_pub = self.create_publisher(RouteDistribution, '~/route_distribution',
                                                       LATCHED)
        self._path_pub = self.create_publisher(Path, '~/dispatched_path', RELIABLE)
        self._markers_pub = self.create_publisher(MarkerArray, '~/markers', LATCHED)
        self.create_subscription(OccupancyGridMsg, 'map', self._on_map, LATCHED,
                                 callback_group=group)
        self.create_subscription(PolygonMap, 'polygon_map', self._on_polygon_map, LATCHED,
                                 callback_group=group)
        self.create_subscription(OccupancyGridMsg, 'reward_map', self._on_reward_map, LATCHED,
                                 callback_group=group)
        self.create_service(PlanRoute, '~/plan_route', self._on_plan_route, callback_group=group)
        self.create_service(DispatchRoute, '~/dispatch', self._on_dispatch, callback_group=group)
        self.create_service(GetPlan, '~/get_plan', self._on_get_plan, callback_group=group)
        self._replan_timer = self.create_timer(REPLAN_DELAY, self._on_replan_timer,
                                               callback_group=group)
        self._replan_timer.cancel()
        self.get_logger().info('ambush_planner ready: waiting for a map on "map" or "polygon_map"')

    # --- maps --------------------------------------------------------------------------------
    def _on_map(self, msg: OccupancyGridMsg) -> None:
        self._accept_map('map', msg, lambda: self._grid_from(msg))

    def _on_polygon_map(self, msg: PolygonMap) -> None:
        self._accept_map('polygon_map', msg, lambda: conversions.polygon_environment_from_msg(msg))

    def _on_reward_map(self, msg: OccupancyGridMsg) -> None:
        try:
            rewards = self._grid_from(msg)
        except AmbushPlannerError as exc:
            self.get_logger().error(f'rejected reward_map: {exc}; keeping the previous one')
            return
        with self._lock:
            self._rewards = rewards
            self._reward_version += 1
        self.get_logger().info(f'reward map {rewards.width}x{rewards.height} accepted')
        self._schedule_replan()

    def _grid_from(self, msg: OccupancyGridMsg) -> OccupancyGrid:
        cells = int(msg.info.width) * int(msg.info.height)
        if cells > self.params['max_map_cells']:
            raise InvalidMapError(f'{msg.info.width} x {msg.info.height} = {cells} cells is more '
                                  f'than max_map_cells = {self.params["max_map_cells"]}')
        self._check_frame(msg.header.frame_id, 'map')
        return conversions.occupancy_grid_from_msg(msg)

    def _check_frame(self, frame_id: str, what: str) -> None:
        if frame_id != self.map_frame:
            raise InvalidMapError(f'{what} is in frame {frame_id!r}, not map_frame '
                                  f'{self.map_frame!r} (no tf in this stack)')

    def _accept_map(self, topic: str, msg, convert) -> None:
        try:
            if topic == 'polygon_map':
                self._check_frame(msg.header.frame_id, 'polygon_map')
            world_map = convert()
        except AmbushPlannerError as exc:
            self.get_logger().error(f'rejected {topic}: {exc}; keeping the last good map')
            return
        seed = self.params['seed']
        with self._lock:
            self._versions += 1
            self._world = World(map=world_map, version=self._versions, message=msg,
                                seed=seed if seed >= 0 else secrets.randbits(31))
        self.get_logger().info(f'{topic} accepted (version {self._versions})')
        self._schedule_replan()

    def _schedule_replan(self) -> None:
        with self._lock:
            active = self._active is not None
        if active and self.params['replan_on_map_update']:
            self._replan_timer.reset()

    def _on_replan_timer(self) -> None:
        self._replan_timer.cancel()
        with self._lock:
            if self._active is None or self._world is None:
                return
            start, goal, radius, k = self._active
        try:
            inputs = self._inputs(start, goal, radius, k)
        except RequestError as exc:
            self.get_logger().warning(f'replan skipped: {exc}')
            return
        future = self._worker.submit_latest('replan', inputs, self._job(inputs))
        future.add_done_callback(lambda f: self._on_replan_done(inputs, f))

    def _on_replan_done(self, inputs: PlanInputs, future: ThreadFuture) -> None:
        if future.cancelled():
            return
        exc = future.exception()
        if exc is not None:
            self.get_logger().warning(f'replan after a map update failed: {exc}')
            return
        stored = self._store(inputs, future.result())
        self.get_logger().info(f'replanned after a map update: plan {stored.plan_id}, '
                               f'value {stored.plan.value:.6g}')

    # --- planning ----------------------------------------------------------------------------
    def _inputs(self, start: tuple[float, float], goal: tuple[float, float], radius: float,
                k: int) -> PlanInputs:
        with self._lock:
            world, rewards, rewards_version = self._world, self._rewards, self._reward_version
        if world is None:
            raise RequestError(E.NO_MAP, 'no map received yet: publish a nav_msgs/OccupancyGrid '
                                         'on "map" or an ambush_planner_msgs/PolygonMap on '
                                         '"polygon_map"')
        try:
            settings = self.params.settings(ambush_radius=radius, num_ambushes=k, seed=world.seed)
        except InvalidSettingsError as exc:
            raise RequestError(E.INVALID_REQUEST, str(exc)) from None
        return PlanInputs(world_version=world.version, reward_version=rewards_version,
                          start=start, goal=goal, settings=settings,
                          time_limit=float(self.params['solver_time_limit']),
                          world=world, rewards=rewards)

    @staticmethod
    def _job(inputs: PlanInputs):
        def run() -> SampledPlan:
            return plan(inputs.world.map, inputs.settings, start=inputs.start, goal=inputs.goal,
                        rewards=inputs.rewards, time_limit=inputs.time_limit)
        return run

    def _request_inputs(self, start_pose, goal_pose, radius: float, k: int) -> PlanInputs:
        for name, pose in (('start', start_pose), ('goal', goal_pose)):
            frame = pose.header.frame_id
            if frame != self.map_frame:
                raise RequestError(E.TF_ERROR, f'{name} is in frame {frame!r} but the map is in '
                                               f'{self.map_frame!r}; transform it first (no tf '
                                               'in this stack)')
            x, y = conversions.pose_xy(pose)
            if not (math.isfinite(x) and math.isfinite(y)):
                raise RequestError(E.INVALID_REQUEST, f'{name} position is not finite')
        if not math.isfinite(radius) or radius < 0:
            raise RequestError(E.INVALID_REQUEST, f'ambush_radius must be > 0 m (0 = the node '
                                                  f'parameter), got {radius}')
        radius = radius or float(self.params['ambush_radius'])
        k = k or int(self.params['num_ambushes'])
        if k > MAX_AMBUSHES:
            raise RequestError(E.INVALID_REQUEST, f'num_ambushes = {k} is more than {MAX_AMBUSHES}')
        with self._lock:
            world = self._world
        if world is not None:
            x0, y0, x1, y1 = _bounds(world.map)
            if radius > max(x1 - x0, y1 - y0):
                raise RequestError(E.INVALID_REQUEST, f'ambush_radius {radius} m is larger than '
                                                      f'the map ({x1 - x0:.3g} x {y1 - y0:.3g} m)')
        start, goal = conversions.pose_xy(start_pose), conversions.pose_xy(goal_pose)
        inputs = self._inputs(start, goal, radius, k)
        with self._lock:
            self._active = (start, goal, radius, k)
        return inputs

    async def _solve(self, inputs: PlanInputs) -> StoredPlan:
        """Submit (or join) the solve for ``inputs`` and wait for it without blocking a thread."""
        thread_future = self._worker.submit(inputs, self._job(inputs))
        deadline = time.monotonic() + inputs.time_limit + TIMEOUT_SLACK
        timer = self.create_timer(0.5, self._wake.trigger)    # re-check the deadline
        try:
            while not thread_future.done():
                if time.monotonic() > deadline:
                    raise RequestError(E.TIMEOUT, f'no plan within solver_time_limit = '
                                                  f'{inputs.time_limit:g} s')
                await _next_wakeup()
        finally:
            self.destroy_timer(timer)
        try:
            sampled = thread_future.result()
        except AmbushPlannerError as exc:
            raise RequestError(error_code_of(exc), str(exc)) from None
        return self._store(inputs, sampled)

    def _store(self, inputs: PlanInputs, sampled: SampledPlan) -> StoredPlan:
        """Store and publish a new plan; requests that shared one solve share one plan."""
        with self._lock:
            for stored in reversed(self._plans.values()):
                if stored.plan is sampled:
                    return stored
            self._plan_counter += 1
            plan_id = f'{self._plan_counter:04d}-{uuid.uuid4().hex[:8]}'
            stamp = self.get_clock().now().to_msg()
            message = conversions.route_distribution_msg(sampled, plan_id, self.map_frame, stamp)
            stored = StoredPlan(plan_id=plan_id, inputs=inputs, plan=sampled, message=message)
            self._plans[plan_id] = stored
            while len(self._plans) > MAX_STORED_PLANS:
                self._plans.popitem(last=False)
            self._latest = plan_id
        self._distribution_pub.publish(message)
        self._markers_pub.publish(conversions.markers_msg(sampled, self.map_frame, stamp))
        return stored

    async def _on_plan_route(self, request: PlanRoute.Request, response: PlanRoute.Response):
        try:
            inputs = self._request_inputs(request.start, request.goal, request.ambush_radius,
                                          int(request.num_ambushes))
            stored = await self._solve(inputs)
        except RequestError as exc:
            response.error_code, response.error_msg = exc.code, str(exc)
            self.get_logger().warning(f'plan_route: {exc}')
            return response
        except Exception as exc:  # noqa: BLE001 - never let a request crash the node
            self.get_logger().error(f'plan_route failed: {traceback.format_exc()}')
            response.error_code, response.error_msg = E.UNKNOWN, f'internal error: {exc}'
            return response
        response.error_code = E.NONE
        response.distribution = stored.message
        self.get_logger().info(f'plan {stored.plan_id}: value {stored.plan.value:.6g}, '
                               f'{len(stored.plan.routes)} routes')
        return response

    # --- dispatch ------------------------------------------------------------------------------
    def _draw(self, stored: StoredPlan) -> int:
        with self._lock:
            return stored.plan.result.routes.sample_index(self._draw_rng)

    def _dispatch(self, plan_id: str) -> tuple[StoredPlan, int, Path]:
        with self._lock:
            if not self._plans:
                raise RequestError(DispatchRoute.Response.NO_PLAN,
                                   'no plan yet: call ~/plan_route first')
            key = plan_id or self._latest
            stored = self._plans.get(key)
        if stored is None:
            raise RequestError(DispatchRoute.Response.UNKNOWN_PLAN,
                               f'unknown plan_id {plan_id!r} (kept: the last {MAX_STORED_PLANS})')
        index = self._draw(stored)
        path = conversions.path_msg(stored.plan.routes[index].points, self.map_frame,
                                    self.get_clock().now().to_msg())
        self._path_pub.publish(path)
        return stored, index, path

    def _on_dispatch(self, request: DispatchRoute.Request, response: DispatchRoute.Response):
        try:
            stored, index, path = self._dispatch(request.plan_id)
        except RequestError as exc:
            response.error_code, response.error_msg = exc.code, str(exc)
            return response
        response.error_code = DispatchRoute.Response.NONE
        response.path = path
        response.probability = float(stored.plan.routes[index].probability)
        response.plan_id = stored.plan_id
        return response

    async def _on_get_plan(self, request: GetPlan.Request, response: GetPlan.Response):
        """Nav2-style: plan if needed (node parameters), return one realization."""
        try:
            inputs = self._request_inputs(request.start, request.goal, 0.0, 0)
            stored = await self._solve(inputs)
            _, _, response.plan = self._dispatch(stored.plan_id)
        except RequestError as exc:
            self.get_logger().warning(f'get_plan: {exc}')
            response.plan = Path()
            response.plan.header.frame_id = self.map_frame
        except Exception:  # noqa: BLE001
            self.get_logger().error(f'get_plan failed: {traceback.format_exc()}')
            response.plan = Path()
        return response

    def destroy_node(self) -> None:
        self._worker.close(timeout=0.1)
        super().destroy_node()


def _bounds(world_map) -> tuple[float, float, float, float]:
    return world_map.bounds


async def _next_wakeup() -> None:
    """Yield to the executor once; the coroutine resumes at its next wake-up."""
    await _Yield()


class _Yield:
    def __await__(self):
        yield


def main(args: list[str] | None = None) -> None:
    rclpy.init(args=args)
    node = AmbushPlannerNode()
    executor = MultiThreadedExecutor(num_threads=4)
    executor.add_node(node)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
