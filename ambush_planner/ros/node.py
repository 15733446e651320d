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

Run log (parameter ``log_dir``; see :mod:`ambush_planner.runlog.layout`): every plan is logged
before it is published, every realized route before it is published, every ``~/plan_route``
call before it is answered; ``~/plan_route``, ``~/dispatch`` and ``~/get_plan`` answer only
once their records are on disk. SIGINT and SIGTERM close the log cleanly.
"""
from __future__ import annotations

import math
import secrets
import threading
import time
import traceback
import uuid
import weakref
from collections import OrderedDict
from collections.abc import Mapping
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
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from rclpy.subscription import RCLError
from visualization_msgs.msg import MarkerArray

from ..errors import (AmbushPlannerError, GoalOccupiedError, GoalOutsideMapError,
                      InvalidGameError, InvalidMapError, InvalidSettingsError, NoPathError,
                      SolverTimeout, StartOccupiedError, StartOutsideMapError)
from ..occupancy import OccupancyGrid
from ..polygon import PolygonEnvironment
from ..routes import sample_index
from ..sampled import SampledPlan, plan
from ..sampled.plan import PlannedRoute
from . import conversions, validation
from .parameters import MAX_AMBUSHES, NodeParameters
from .run_log import NullRunLog, RunLog
from .solve_process import SolverProcess
from .solve_worker import SolveWorker

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
RELIABLE = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
#: Services keep the last 1000 requests and responses: the default (10) drops requests and
#: responses when many clients call at once; keeping all blocks the response writer instead.
SERVICE_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000,
                         reliability=ReliabilityPolicy.RELIABLE)
#: Plans kept for ``~/dispatch`` by id (the oldest are forgotten first), and a bound on their
#: total route points: a stored plan holds its routes and its message, ~400 bytes per route
#: point (mostly the message's PoseStamped objects), so this keeps the store under ~200 MB.
MAX_STORED_PLANS = 100
MAX_STORED_POINTS = 500_000
#: Waiting service coroutines are re-polled at least this often (s).
POLL_PERIOD = 0.05
#: Map updates within this many seconds are coalesced into one replan.
REPLAN_DELAY = 0.25
#: Extra seconds a request waits beyond ``solver_time_limit`` (queueing, returning the result);
#: the plan itself (graph, LP, routes) is stopped at ``solver_time_limit``.
TIMEOUT_SLACK = 5.0

NO_MAP_MESSAGE = ('no map received yet: publish a nav_msgs/OccupancyGrid on "map" or an '
                  'ambush_planner_msgs/PolygonMap on "polygon_map"')

E = PlanRoute.Response
ERROR_CODES: list[tuple[type[Exception], int]] = [
    (StartOutsideMapError, E.START_OUTSIDE_MAP), (GoalOutsideMapError, E.GOAL_OUTSIDE_MAP),
    (StartOccupiedError, E.START_OCCUPIED), (GoalOccupiedError, E.GOAL_OCCUPIED),
    (SolverTimeout, E.TIMEOUT), (NoPathError, E.NO_VALID_PATH),
    (InvalidSettingsError, E.INVALID_REQUEST), (InvalidMapError, E.INVALID_REQUEST),
    (InvalidGameError, E.INVALID_REQUEST),
]


class RequestError(Exception):
    """A request the node answers with ``code`` and a message instead of a plan."""

    def __init__(self, code: int, message: str) -> None:
        super().__init__(message)
        self.code = code


@dataclass(frozen=True, eq=False)
class World:
    """A map the node plans on: ``version`` changes on every accepted update; ``seed`` seeds
    the graph sampling of every plan on it (drawn from OS entropy unless the parameter is set);
    ``received_ns``: when it arrived (node clock)."""

    map: OccupancyGrid | PolygonEnvironment
    version: int
    seed: int
    message: object
    received_ns: int = 0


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
    #: The reward map's message and when it arrived (ns), for the run log.
    reward_message: tuple[object, int] | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, eq=False)
class StoredPlan:
    """A plan kept for dispatch: what dispatch and the run log need — BLUE's routes, the value,
    the solver's name, the published message — not the solve's graph and LP, which go with the
    solve result once every request that shared it has its answer (a 50k-vertex plan pickles to
    ~50 MB, its routes to ~130 kB)."""

    plan_id: str
    inputs: PlanInputs
    message: RouteDistribution
    value: float
    method: str
    routes: tuple[PlannedRoute, ...]     # polylines and probabilities, most probable first
    solved: weakref.ref                  # the SampledPlan it was made from, while it lives

    @classmethod
    def of(cls, plan_id: str, inputs: PlanInputs, message: RouteDistribution,
           sampled: SampledPlan) -> StoredPlan:
        return cls(plan_id=plan_id, inputs=inputs, message=message, value=sampled.value,
                   method=sampled.result.method, routes=tuple(sampled.routes),
                   solved=weakref.ref(sampled))

    def sample_index(self, rng: np.random.Generator | None = None) -> int:
        """Index of a route drawn with its probability: for the same ``rng``, the same draw as
        the solve result's ``result.routes.sample_index``."""
        return sample_index(np.array([route.probability for route in self.routes]), rng)

    @property
    def num_points(self) -> int:
        """Route points held (the store's size bound)."""
        return sum(len(route.points) for route in self.routes)


def plans_to_forget(plans: Mapping[str, StoredPlan], max_plans: int = MAX_STORED_PLANS,
                    max_points: int = MAX_STORED_POINTS) -> list[StoredPlan]:
    """The oldest of ``plans`` (oldest first) to forget so that at most ``max_plans`` remain
    with at most ``max_points`` route points in all; the newest plan is always kept."""
    stored = list(plans.values())
    total = sum(p.num_points for p in stored)
    forget = []
    for p in stored[:-1]:
        if len(stored) - len(forget) <= max_plans and total <= max_points:
            break
        forget.append(p)
        total -= p.num_points
    return forget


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
        self._reward_message: tuple[object, int] | None = None
        self._reward_version = 0
        self._versions = 0
        self._plans: OrderedDict[str, StoredPlan] = OrderedDict()
        self._by_inputs: dict[PlanInputs, str] = {}
        self._latest: str | None = None
        self._active: tuple[tuple[float, float], tuple[float, float], float, int] | None = None
        self._plan_counter = 0

        group = ReentrantCallbackGroup()
        self._wake = self.create_guard_condition(lambda: None, callback_group=group)
        self._solver = SolverProcess()
        self._worker = SolveWorker(on_done=self._wake.trigger)
        log_dir = self.params['log_dir']
        self._run_log = RunLog.open(
            self, log_dir, dispatch_seed=seed if seed >= 0 else None,
            parameters=self.params.snapshot(), on_written=self._wake.trigger,
            on_error=self.get_logger().error) if log_dir else NullRunLog()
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
        self.create_service(PlanRoute, '~/plan_route', self._on_plan_route, qos_profile=SERVICE_QOS,
                            callback_group=group)
        self.create_service(DispatchRoute, '~/dispatch', self._on_dispatch, qos_profile=SERVICE_QOS,
                            callback_group=group)
        self.create_service(GetPlan, '~/get_plan', self._on_get_plan, qos_profile=SERVICE_QOS,
                            callback_group=group)
        self._replan_timer = self.create_timer(REPLAN_DELAY, self._on_replan_timer,
                                               callback_group=group)
        self._replan_timer.cancel()
        # Waiting coroutines are polled whenever the executor wakes. A wake-up that arrives while
        # the coroutine is still running in another executor thread (between its check and its
        # yield) polls nothing, so a steady tick bounds that race to one period.
        self._tick = self.create_timer(POLL_PERIOD, lambda: None, callback_group=group)
        self.get_logger().info('ambush_planner ready: waiting for a map on "map" or "polygon_map"')

    # --- maps --------------------------------------------------------------------------------
    def _on_map(self, msg: OccupancyGridMsg) -> None:
        self._accept_map('map', msg, lambda: self._grid_from(msg, 'map'))

    def _on_polygon_map(self, msg: PolygonMap) -> None:
        self._accept_map('polygon_map', msg, lambda: validation.polygon_environment_from_msg(
            msg, map_frame=self.map_frame))

    def _on_reward_map(self, msg: OccupancyGridMsg) -> None:
        received = self._now_ns()
        try:
            rewards = self._grid_from(msg, 'reward_map')
        except AmbushPlannerError as exc:
            self.get_logger().error(f'rejected reward_map: {exc}; keeping the previous one')
            return
        with self._lock:
            self._rewards = rewards
            self._reward_message = (msg, received)
            self._reward_version += 1
        self.get_logger().info(f'reward map {rewards.width}x{rewards.height} accepted')
        self._schedule_replan()

    def _grid_from(self, msg: OccupancyGridMsg, what: str) -> OccupancyGrid:
        return validation.occupancy_grid_from_msg(msg, map_frame=self.map_frame,
                                                  max_cells=self.params['max_map_cells'], what=what)

    def _accept_map(self, topic: str, msg, convert) -> None:
        received = self._now_ns()
        try:
            world_map = convert()
        except AmbushPlannerError as exc:
            self.get_logger().error(f'rejected {topic}: {exc}; keeping the last good map')
            return
        seed = self.params['seed']
        with self._lock:
            self._versions += 1
            self._world = World(map=world_map, version=self._versions, message=msg,
                                seed=seed if seed >= 0 else secrets.randbits(31),
                                received_ns=received)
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
        if self._planned(inputs) is not None:
            # Already planned on these maps: the update raced with the request that set the
            # active one (a map callback and a request run on different threads).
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
                               f'value {stored.value:.6g}')

    # --- planning ----------------------------------------------------------------------------
    def _inputs(self, start: tuple[float, float], goal: tuple[float, float], radius: float,
                k: int) -> PlanInputs:
        with self._lock:
            world, rewards, rewards_version = self._world, self._rewards, self._reward_version
            reward_message = self._reward_message
        if world is None:
            raise RequestError(E.NO_MAP, NO_MAP_MESSAGE)
        try:
            settings = self.params.settings(ambush_radius=radius, num_ambushes=k, seed=world.seed)
        except InvalidSettingsError as exc:
            raise RequestError(E.INVALID_REQUEST, str(exc)) from None
        return PlanInputs(world_version=world.version, reward_version=rewards_version,
                          start=start, goal=goal, settings=settings,
                          time_limit=float(self.params['solver_time_limit']),
                          world=world, rewards=rewards, reward_message=reward_message)

    def _job(self, inputs: PlanInputs):
        """The solve of ``inputs``, run in the solver process (it never holds our GIL)."""
        def run() -> SampledPlan:
            return self._solver.call(plan, inputs.world.map, inputs.settings, start=inputs.start,
                                     goal=inputs.goal, rewards=inputs.rewards,
                                     time_limit=inputs.time_limit, timeout=inputs.time_limit)
        return run

    def _request_inputs(self, start_pose, goal_pose, radius: float, k: int) -> PlanInputs:
        """Check a request (before any solve) and resolve its defaults; raises RequestError."""
        with self._lock:
            world = self._world
        if world is None:
            raise RequestError(E.NO_MAP, NO_MAP_MESSAGE)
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
        x0, y0, x1, y1 = world.map.bounds
        if radius > max(x1 - x0, y1 - y0):
            raise RequestError(E.INVALID_REQUEST, f'ambush_radius {radius} m is larger than '
                                                  f'the map ({x1 - x0:.3g} x {y1 - y0:.3g} m)')
        start, goal = conversions.pose_xy(start_pose), conversions.pose_xy(goal_pose)
        inputs = self._inputs(start, goal, radius, k)
        with self._lock:
            self._active = (start, goal, radius, k)
        return inputs

    async def _solve(self, inputs: PlanInputs) -> StoredPlan:
        """The stored plan for ``inputs`` if there is one (plans are deterministic given their
        inputs), else submit (or join) its solve and wait without blocking a thread."""
        stored = self._planned(inputs)
        if stored is not None:
            return stored
        thread_future = self._worker.submit(inputs, self._job(inputs))
        deadline = time.monotonic() + inputs.time_limit + TIMEOUT_SLACK
        while not thread_future.done():
            if time.monotonic() > deadline:
                raise RequestError(E.TIMEOUT, f'no plan within solver_time_limit = '
                                              f'{inputs.time_limit:g} s')
            await _next_wakeup()
        try:
            sampled = thread_future.result()
        except AmbushPlannerError as exc:
            raise RequestError(error_code_of(exc), str(exc)) from None
        return self._store(inputs, sampled)

    def _planned(self, inputs: PlanInputs) -> StoredPlan | None:
        """The stored plan for ``inputs``, if one is kept."""
        with self._lock:
            return self._plans.get(self._by_inputs.get(inputs, ''))

    def _store(self, inputs: PlanInputs, sampled: SampledPlan) -> StoredPlan:
        """Store and publish a new plan; requests that shared one solve share one plan. The
        message is built before taking the lock, which dispatches wait on, once per solve."""
        with self._lock:
            shared = self._stored_for(sampled)
        if shared is not None:
            return shared
        stamp = self.get_clock().now().to_msg()
        message = conversions.route_distribution_msg(sampled, '', self.map_frame, stamp)
        with self._lock:
            shared = self._stored_for(sampled)
            if shared is not None:
                return shared
            self._plan_counter += 1
            plan_id = f'{self._plan_counter:04d}-{uuid.uuid4().hex[:8]}'
            message.plan_id = plan_id
            stored = StoredPlan.of(plan_id, inputs, message, sampled)
            self._run_log.plan(stored, self.params.snapshot())    # queued before anyone sees it
            self._plans[plan_id] = stored
            self._by_inputs[inputs] = plan_id
            for old in plans_to_forget(self._plans):
                del self._plans[old.plan_id]
                if self._by_inputs.get(old.inputs) == old.plan_id:
                    del self._by_inputs[old.inputs]
            self._latest = plan_id
        self._distribution_pub.publish(message)
        self._markers_pub.publish(conversions.markers_msg(sampled, self.map_frame, stamp))
        return stored

    def _stored_for(self, sampled: SampledPlan) -> StoredPlan | None:
        """The stored plan of the solve result ``sampled``, if any (call with the lock held)."""
        for stored in reversed(self._plans.values()):
            if stored.solved() is sampled:
                return stored
        return None

    async def _on_plan_route(self, request: PlanRoute.Request, response: PlanRoute.Response):
        received = self._now_ns()
        await self._plan_route(request, response)
        await self._until_logged(self._run_log.plan_route(request, response, received))
        return response

    async def _plan_route(self, request: PlanRoute.Request, response: PlanRoute.Response) -> None:
        try:
            inputs = self._request_inputs(request.start, request.goal, request.ambush_radius,
                                          int(request.num_ambushes))
            stored = await self._solve(inputs)
        except RequestError as exc:
            response.error_code, response.error_msg = exc.code, str(exc)
            self.get_logger().warning(f'plan_route: {exc}')
            return
        except Exception as exc:  # noqa: BLE001 - never let a request crash the node
            self._log_failure('plan_route')
            response.error_code, response.error_msg = E.UNKNOWN, f'internal error: {exc}'
            return
        response.error_code = E.NONE
        response.distribution = stored.message
        self.get_logger().info(f'plan {stored.plan_id}: value {stored.value:.6g}, '
                               f'{len(stored.routes)} routes')

    def _log_failure(self, what: str) -> None:
        """Log the exception being handled in ``what`` with its traceback; during shutdown
        (the context is gone, so publishing fails) only one line: that is not a bug."""
        if self.context.ok():
            self.get_logger().error(f'{what} failed: {traceback.format_exc()}')
        else:
            self.get_logger().info(f'{what} abandoned: the node is shutting down')

    # --- dispatch ------------------------------------------------------------------------------
    def _draw(self, stored: StoredPlan) -> int:
        with self._lock:
            return stored.sample_index(self._draw_rng)

    def _dispatch(self, plan_id: str, service: str = 'dispatch') -> tuple[StoredPlan, int, Path]:
        with self._lock:
            if not self._plans:
                raise RequestError(DispatchRoute.Response.NO_PLAN,
                                   'no plan yet: call ~/plan_route first')
            key = plan_id or self._latest
            stored = self._plans.get(key)
        if stored is None:
            raise RequestError(DispatchRoute.Response.UNKNOWN_PLAN,
                               f'unknown plan_id {plan_id!r} (kept: the last {MAX_STORED_PLANS}, '
                               f'at most {MAX_STORED_POINTS} route points in all)')
        with self._lock:                          # the run log numbers the draws in draw order
            index = self._draw(stored)
            path = conversions.path_msg(stored.routes[index].points, self.map_frame,
                                        self.get_clock().now().to_msg())
            self._run_log.dispatched(stored, index, path, plan_id, service)
        self._path_pub.publish(path)
        return stored, index, path

    async def _on_dispatch(self, request: DispatchRoute.Request,
                           response: DispatchRoute.Response):
        try:
            stored, index, path = self._dispatch(request.plan_id)
        except RequestError as exc:
            response.error_code, response.error_msg = exc.code, str(exc)
            return response
        except Exception as exc:  # noqa: BLE001 - never let a request crash the node
            self._log_failure('dispatch')
            response.error_code = DispatchRoute.Response.UNKNOWN
            response.error_msg = f'internal error: {exc}'
            return response
        await self._until_logged(self._run_log.flushed())
        response.error_code = DispatchRoute.Response.NONE
        response.path = path
        response.probability = float(stored.routes[index].probability)
        response.plan_id = stored.plan_id
        return response

    async def _on_get_plan(self, request: GetPlan.Request, response: GetPlan.Response):
        """Nav2-style: plan if needed (node parameters), return one realization."""
        try:
            inputs = self._request_inputs(request.start, request.goal, 0.0, 0)
            stored = await self._solve(inputs)
            _, _, response.plan = self._dispatch(stored.plan_id, 'get_plan')
            await self._until_logged(self._run_log.flushed())
        except RequestError as exc:
            self.get_logger().warning(f'get_plan: {exc}')
            response.plan = Path()
            response.plan.header.frame_id = self.map_frame
        except Exception:  # noqa: BLE001
            self._log_failure('get_plan')
            response.plan = Path()
        return response

    # --- run log -----------------------------------------------------------------------------
    def _now_ns(self) -> int:
        return self.get_clock().now().nanoseconds

    async def _until_logged(self, future: ThreadFuture) -> None:
        """Wait, without holding an executor thread, until the run log has written a record
        (every written file triggers ``_wake``); a failed write was reported by the log."""
        while not future.done():
            await _next_wakeup()

    def destroy_node(self) -> None:
        self._solver.close()                # a running solve is abandoned, its request unanswered
        self._worker.close(timeout=5.0)
        self._run_log.close()
        super().destroy_node()


async def _next_wakeup() -> None:
    """Yield to the executor once; the coroutine resumes at its next wake-up."""
    await _Yield()


class _Yield:
    def __await__(self):
        yield


def main(args: list[str] | None = None) -> None:
    # SIGINT and SIGTERM both shut the context down: spin() ends, and the finally block closes
    # the run log (queued files written, then metadata.yaml).
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.ALL)
    node = AmbushPlannerNode()
    executor = MultiThreadedExecutor(num_threads=4)
    executor.add_node(node)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RCLError:
        # A signal that shuts the context down while spin() is building its wait set makes
        # rcl report an invalid context instead of spin() returning: a shutdown all the same.
        if node.context.ok():
            raise
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
