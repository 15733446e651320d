"""``ambush_planner_node``: plans randomized routes on the maps it receives, and drives missions.

Subscribes: ``map`` (nav_msgs/OccupancyGrid), ``polygon_map`` (ambush_planner_msgs/PolygonMap),
``reward_map`` (nav_msgs/OccupancyGrid, 0..100 -> alpha), all reliable and transient local;
``vehicle_pose`` (geometry_msgs/PoseWithCovarianceStamped, the ``vehicle_pose_topic``
parameter) and ``goal_pose`` (geometry_msgs/PoseStamped: a goal starts a mission). The latest
map received, of either kind, is the one planned on; a map whose content did not change is
ignored.

Missions (:mod:`~ambush_planner.ros.mission_control`, their rules in
:mod:`~ambush_planner.ros.mission`) are the only thing that publishes on ``~/dispatched_path``
(the route the vehicle's controller follows), ``~/route_distribution`` and ``~/markers`` (the
plan it was drawn from) and ``~/mission_state``; ``~/cancel_mission`` cancels one. Queries —
``~/plan_route``, ``~/get_plan``, ``~/dispatch`` by ``plan_id`` and the ``~/compute_route``
action (:mod:`~ambush_planner.ros.compute_route`) — store plans and return what they drew to
their caller, never to the vehicle.

Solves run in child processes, one lane per kind of work (mission, queries, action); callbacks
are coroutines that wait without holding an executor thread, so the node serves everything
else while a solve runs. Equal query requests share one solve.

Run log (parameter ``log_dir``; see :mod:`ambush_planner.runlog.layout`): every plan is logged
before it is published or returned, every realized route before it is published or returned,
every ``~/plan_route`` call before it is answered, every mission step; the services and the
action answer only once their records are on disk. SIGINT and SIGTERM close the log cleanly.
"""
from __future__ import annotations

import dataclasses
import math
import secrets
import sys
import threading
import time
import traceback
from collections.abc import Callable, Hashable
from concurrent.futures import Future as ThreadFuture

import numpy as np
import rclpy
from ambush_planner_msgs.msg import PolygonMap, RouteDistribution
from ambush_planner_msgs.srv import CancelMission, DispatchRoute, PlanRoute
from geometry_msgs.msg import PoseStamped, PoseWithCovarianceStamped
from nav_msgs.msg import OccupancyGrid as OccupancyGridMsg
from nav_msgs.msg import Path
from nav_msgs.srv import GetPlan
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor
from rclpy.lifecycle import LifecycleNode, LifecycleState, TransitionCallbackReturn
from rclpy.qos import qos_profile_sensor_data
from rclpy.service import Service
from rclpy.signals import SignalHandlerOptions
from rclpy.subscription import RCLError, Subscription
from rclpy.timer import Timer
from visualization_msgs.msg import MarkerArray

from ..errors import AmbushPlannerError, InvalidSettingsError, SolveCancelled, SolverTimeout
from ..memory import release_memory
from ..occupancy import OccupancyGrid
from ..progress import ProgressCallback
from ..runlog.errors import LogWriteError, RunLogError
from ..runlog.messages import map_digest
from ..sampled import SampledPlan
from ..sampled.world import relaxed_goal
from . import conversions, validation
from .compute_route import NO_VEHICLE_POSE, ComputeRouteServer
from .diagnostics import Diagnostics
from .health import Health
from .mission_control import MissionControl
from .parameters import NodeParameters
from .plan_store import (MAX_STORED_PLANS, MAX_STORED_POINTS, PlanInputs, PlanStore,
                         ReceivedMap, StoredPlan)
from .qos import LATCHED, RELIABLE, SERVICES
from .request_error import (E, RequestError, check_game, check_length_ratio, check_pose,
                            error_code_of, log_failed_message)
from .recorder import NullRecorder, Recorder
from .solve_worker import SolveLane

#: Waiting coroutines are re-polled, and due replans started, at least this often (s).
POLL_PERIOD = 0.05
#: Threads of the node's executor.
EXECUTOR_THREADS = 8
#: Longest wait (s) of the main thread in the executor: a signal is acted on within it.
SPIN_PERIOD = 0.2
#: Extra seconds a request waits beyond ``solver_time_limit`` (queueing, building the game,
#: finishing the routes of a solve the limit stopped: the solver process has
#: :data:`~ambush_planner.ros.plan_store.FINISH_SLACK` of them, returning the result).
TIMEOUT_SLACK = 5.0

#: Cells or vertices of a map message past which its memory is given back after handling.
LARGE_MESSAGE = 100_000
#: Health reports (1 Hz) after a large message that give memory back.
RELEASE_REPORTS = 3
#: Longest wait (s) of ``~/dispatch`` for its record; past it the route is not handed out.
DISPATCH_RECORD_TIMEOUT = 10.0

NO_MAP_MESSAGE = ('no map received yet: publish a nav_msgs/OccupancyGrid on "map" or an '
                  'ambush_planner_msgs/PolygonMap on "polygon_map"')

class AmbushPlannerNode(LifecycleNode):
    """The route-planning node (see the module docstring): a lifecycle node.

    - *configure*: check the parameters, open the run log, start the solver processes, create
      the publishers and ``/diagnostics``;
    - *activate*: subscribe to the maps, the vehicle's pose and goals; serve the services and
      the action;
    - *deactivate*: stop serving (a running mission is cancelled and the vehicle told to stop;
      stored plans are kept);
    - *cleanup*: stop the solver processes, close the run log, forget plans and maps;
    - *shutdown*: whatever of the above is needed from the current state.

    A transition that cannot be completed fails with a message in the node's log and leaves
    the node as it was. With the ``autostart`` parameter (default true) :func:`main` configures
    and activates the node itself, as Nav2's lifecycle manager does for a stack.
    """

    def __init__(self, **kwargs) -> None:
        super().__init__('ambush_planner', **kwargs)
        self.params = NodeParameters(self)              # declared now, checked at configure
        self.health = Health()
        self._configured = False
        self._serving: list = []                        # subscriptions, services, timer
        self._action: ComputeRouteServer | None = None
        self._diagnostics: Diagnostics | None = None

    # --- lifecycle -----------------------------------------------------------------------------
    def on_configure(self, state: LifecycleState) -> TransitionCallbackReturn:
        problems = self.params.problems()
        if problems:
            self.get_logger().error('cannot configure: ' + '; '.join(problems))
            return TransitionCallbackReturn.FAILURE
        try:
            self._configure()
        except RunLogError as exc:
            self.get_logger().error(f'cannot configure: {exc}')
            self._teardown()
            return TransitionCallbackReturn.FAILURE
        self.get_logger().info('configured')
        return TransitionCallbackReturn.SUCCESS

    def on_activate(self, state: LifecycleState) -> TransitionCallbackReturn:
        self._serve()
        result = super().on_activate(state)             # the lifecycle publishers
        self.missions.idle()
        self.get_logger().info('active: waiting for a map on "map" or "polygon_map"')
        return result

    def on_deactivate(self, state: LifecycleState) -> TransitionCallbackReturn:
        self._stop_serving()
        self.get_logger().info('inactive: not serving (plans are kept)')
        return super().on_deactivate(state)

    def on_cleanup(self, state: LifecycleState) -> TransitionCallbackReturn:
        self._teardown()
        self.get_logger().info('cleaned up')
        return TransitionCallbackReturn.SUCCESS

    def on_shutdown(self, state: LifecycleState) -> TransitionCallbackReturn:
        self._stop_serving()
        self._teardown()
        return TransitionCallbackReturn.SUCCESS

    def on_error(self, state: LifecycleState) -> TransitionCallbackReturn:
        self.get_logger().error('a transition failed: cleaning up')
        self._stop_serving()
        self._teardown()
        return TransitionCallbackReturn.SUCCESS

    @property
    def active(self) -> bool:
        return bool(self._serving)

    def _configure(self) -> None:
        """State, solver lanes, run log, plan store, publishers and diagnostics."""
        self.map_frame: str = self.params['map_frame']
        seed = self.params['seed']
        self._lock = threading.RLock()
        self._draw_seed = seed
        self._draw_rng = np.random.default_rng(seed) if seed >= 0 else None
        self._world: ReceivedMap | None = None
        self._rewards: OccupancyGrid | None = None
        self._reward_message: tuple[object, int] | None = None
        self._reward_digest = ''
        self._reward_version = 0
        self._versions = 0
        self._release_due = 0                      # reports left that give memory back
        #: Requests waiting for each (lane, key) solve: the last to leave stops it.
        self._waiters: dict[tuple[int, Hashable], int] = {}
        self.health = Health(log_enabled=bool(self.params['log_dir']), seed=seed)
        self._reseed(seed)
        self.add_post_set_parameters_callback(self._parameters_set)
        self._group = ReentrantCallbackGroup()
        self._wake = self.create_guard_condition(lambda: None, callback_group=self._group)
        log_dir = self.params['log_dir']
        self._recorder = Recorder.open(
            self, log_dir, dispatch_seed=seed if seed >= 0 else None,
            parameters=self.params.snapshot(), on_written=self._wake.trigger,
            on_error=self.get_logger().error) if log_dir else NullRecorder()
        self._queries = SolveLane('queries', on_done=self._wake.trigger)
        self._action_lane = SolveLane('action', on_done=self._wake.trigger, start=False)
        self._plans = PlanStore(on_added=lambda stored: self._recorder.plan(
            stored, self.params.snapshot()))           # queued before anyone sees the plan
        self._distribution_pub = self.create_lifecycle_publisher(
            RouteDistribution, '~/route_distribution', LATCHED)
        self._markers_pub = self.create_lifecycle_publisher(MarkerArray, '~/markers', LATCHED)
        self.missions = MissionControl(self, self._lock,
                                       SolveLane('mission', on_done=self._wake.trigger),
                                       self._recorder)
        self._diagnostics = Diagnostics(self, self.health, lambda: self.active,
                                        self._refresh_health, self._group)
        self._configured = True

    def _serve(self) -> None:
        """Subscriptions, services, the action and the tick: what *activate* starts."""
        group = self._group
        # Maps are validated one at a time: a stream of heavy maps holds one executor thread,
        # never all of them (the latest map wins anyway).
        maps = MutuallyExclusiveCallbackGroup()
        serving = [self.create_subscription(msg_type, topic, callback, LATCHED,
                                            callback_group=maps)
                   for msg_type, topic, callback in (
                       (OccupancyGridMsg, 'map', self._on_map),
                       (PolygonMap, 'polygon_map', self._on_polygon_map),
                       (OccupancyGridMsg, 'reward_map', self._on_reward_map))]
        # Best effort, volatile: matches amcl's (reliable, transient local) and any odometry-
        # style publisher; only the latest pose matters.
        serving.append(self.create_subscription(
            PoseWithCovarianceStamped, self.params['vehicle_pose_topic'],
            self.missions.on_vehicle_pose, qos_profile_sensor_data, callback_group=group))
        serving.append(self.create_subscription(PoseStamped, 'goal_pose',
                                                self.missions.on_goal_pose, RELIABLE,
                                                callback_group=group))
        serving += [self.create_service(srv_type, name, callback, qos_profile=SERVICES,
                                        callback_group=group)
                    for srv_type, name, callback in (
                        (PlanRoute, '~/plan_route', self._on_plan_route),
                        (DispatchRoute, '~/dispatch', self._on_dispatch),
                        (GetPlan, '~/get_plan', self._on_get_plan),
                        (CancelMission, '~/cancel_mission', self.missions.on_cancel))]
        # Waiting coroutines are polled whenever the executor wakes; a wake-up that arrives while
        # one runs in another thread polls nothing, so a steady tick bounds that race to one
        # period. The tick also starts the replans the throttle held back.
        serving.append(self.create_timer(POLL_PERIOD, self.missions.replan_if_due,
                                         callback_group=group))
        self._action = ComputeRouteServer(self, self._action_lane, group)
        self._serving = serving

    def _stop_serving(self) -> None:
        """What *deactivate* stops: a running mission is cancelled (the vehicle is sent an empty
        path while the publishers still publish), then nothing is served."""
        if not self._serving:
            return
        self.missions.cancel('the planner was deactivated', timeout=5.0)
        if self._action is not None:
            self._action.destroy()
            self._action = None
        for entity in self._serving:
            destroy = {Subscription: self.destroy_subscription, Service: self.destroy_service,
                       Timer: self.destroy_timer}[type(entity)]
            destroy(entity)
        self._serving = []

    def _parameters_set(self, parameters: list) -> None:
        """A ``seed`` set at run time takes effect at once: a new stream of draws (graphs are
        seeded per map: the next map uses it)."""
        for parameter in parameters:
            if parameter.name == 'seed':
                self._reseed(int(parameter.value))

    def _reseed(self, seed: int) -> None:
        with self._lock:
            changed = seed != self._draw_seed
            self._draw_seed = seed
            if changed:
                self._draw_rng = np.random.default_rng(seed) if seed >= 0 else None
        self.health.seed = seed
        if seed >= 0:
            self.get_logger().warning(f'route draws are seeded ({seed}): they are predictable; '
                                      'set seed to -1 (OS entropy) for deployment')
        elif changed:
            self.get_logger().info('route draws come from OS entropy again')

    def _teardown(self) -> None:
        """What *cleanup* undoes: solver processes, run log, plans, maps, publishers."""
        if not getattr(self, '_configured', False):
            return
        self._configured = False
        self.remove_post_set_parameters_callback(self._parameters_set)
        for lane in (self._queries, self.missions.lane, self._action_lane):
            lane.close(timeout=5.0)     # a running solve is abandoned, its request unanswered
        self._recorder.close()
        if self._diagnostics is not None:
            self._diagnostics.destroy()
            self._diagnostics = None
        self.missions.destroy()
        for publisher in (self._distribution_pub, self._markers_pub):
            self.destroy_lifecycle_publisher(publisher)
        self.destroy_guard_condition(self._wake)
        self._plans = PlanStore()
        self._world = None

    def _refresh_health(self) -> None:
        """What the health record reads just before a report: queues, the run log's state."""
        self.health.queued = {'queries': self._queries.queued,
                              'mission': self.missions.lane.queued,
                              'action': self._action_lane.queued}
        if self._release_due:
            self._release_due -= 1
            release_memory()
        self._recorder.probe()                      # while failing: has room come back?
        self.health.note_log(self._recorder.error, self._recorder.free_space())

    # --- maps --------------------------------------------------------------------------------
    def _on_map(self, msg: OccupancyGridMsg) -> None:
        self._accept_map('map', msg, lambda: self._grid_from(msg, 'map'))

    def _on_polygon_map(self, msg: PolygonMap) -> None:
        self._accept_map('polygon_map', msg, lambda: validation.polygon_environment_from_msg(
            msg, map_frame=self.map_frame))

    def _on_reward_map(self, msg: OccupancyGridMsg) -> None:
        self._accept_map('reward_map', msg, lambda: self._grid_from(msg, 'reward_map'))

    def _grid_from(self, msg: OccupancyGridMsg, what: str) -> OccupancyGrid:
        return validation.occupancy_grid_from_msg(msg, map_frame=self.map_frame,
                                                  max_cells=self.params['max_map_cells'], what=what)

    def _accept_map(self, topic: str, msg, convert: Callable[[], object]) -> None:
        """Validate a map or reward map; a new content replaces the current one (a new
        version), a republished one is ignored. After a large message the memory it took is
        given back to the OS at the next health reports, once the executor has let go of the
        message (a stream of big maps must not ratchet the node's size up)."""
        try:
            self._accept(topic, msg, convert)
        finally:
            if _message_size(msg) > LARGE_MESSAGE:
                self._release_due = RELEASE_REPORTS

    def _accept(self, topic: str, msg, convert: Callable[[], object]) -> None:
        received = self._now_ns()
        try:
            content = convert()
        except AmbushPlannerError as exc:
            self.get_logger().error(f'rejected {topic}: {exc}; keeping the last good one')
            self.health.note_rejected(f'{topic}: {exc}')
            return
        digest, seed = map_digest(content), self.params['seed']
        with self._lock:
            if topic == 'reward_map':
                if digest == self._reward_digest:
                    return                              # republished, unchanged: nothing to do
                self._rewards, self._reward_message = content, (msg, received)
                self._reward_digest, self._reward_version = digest, self._reward_version + 1
                version = self._reward_version
            else:
                if self._world is not None and self._world.digest == digest:
                    return
                self._versions += 1
                self._world = ReceivedMap(map=content, version=self._versions, message=msg,
                                    seed=seed if seed >= 0 else secrets.randbits(31),
                                    received_ns=received, digest=digest)
                version = self._versions
        self.get_logger().info(f'{topic} accepted (version {version})')
        if topic == 'reward_map':
            all_zero = bool((content.data == 0).all())
            self.health.note_rewards(all_zero)
            if all_zero:
                self.get_logger().warning('the reward map is zero everywhere: RED gains nothing '
                                          'anywhere, so every plan has value 0 and one route')
        else:
            self.health.note_map(topic, _size_of(content), time.monotonic())
        self.missions.changed()

    # --- planning ----------------------------------------------------------------------------
    def latest_map(self) -> ReceivedMap | None:
        """The map plans are made on now (None before the first)."""
        with self._lock:
            return self._world

    def plan_inputs(self, start: tuple[float, float], goal: tuple[float, float], radius: float,
                    k: int, *, start_zones=None, mission_id: str = '',
                    length_ratio: float | None = None,
                    start_heading: float | None = None) -> PlanInputs:
        """What a plan from ``start`` to ``goal`` (m) with R = ``radius``, k ambushes and the
        length budget ``length_ratio`` (None: the parameter's) depends on, on the latest maps;
        the vehicle's ``start_heading`` (rad) counts on the maneuver lattice only. Raises
        RequestError (no map, bad settings)."""
        with self._lock:
            world, rewards, rewards_version = self._world, self._rewards, self._reward_version
            reward_message = self._reward_message
        if world is None:
            raise RequestError(E.NO_MAP, NO_MAP_MESSAGE)
        try:
            settings = self.params.settings(ambush_radius=radius, num_ambushes=k, seed=world.seed,
                                            max_length_ratio=length_ratio)
        except InvalidSettingsError as exc:
            raise RequestError(E.INVALID_REQUEST, str(exc)) from None
        return PlanInputs(world_version=world.version, reward_version=rewards_version,
                          start=start, goal=goal, settings=settings,
                          time_limit=float(self.params['solver_time_limit']),
                          start_zones=start_zones, mission_id=mission_id,
                          start_heading=start_heading if settings.uses_start_heading else None,
                          world=world, rewards=rewards, reward_message=reward_message)

    def query_inputs(self, start, goal_pose, radius: float, k: int,
                     length_ratio: float = 0.0) -> PlanInputs:
        """Check a query (before any solve) and resolve its defaults; raises RequestError.
        ``start`` is a PoseStamped, or None for the vehicle's latest pose."""
        with self._lock:
            world = self._world
            vehicle, heading = self.missions.vehicle, self.missions.vehicle_heading
        if world is None:
            raise RequestError(E.NO_MAP, NO_MAP_MESSAGE)
        goal = check_pose(goal_pose, 'goal', self.map_frame)
        if start is not None:
            vehicle = check_pose(start, 'start', self.map_frame)
            heading = conversions.pose_yaw(start)
        start_xy = vehicle
        if start_xy is None:
            raise RequestError(NO_VEHICLE_POSE, 'no vehicle pose received yet on '
                                                f'{self.params["vehicle_pose_topic"]!r}')
        radius, k = check_game(radius, k, (float(self.params['ambush_radius']),
                                           int(self.params['num_ambushes'])), world.map.bounds)
        return self.plan_inputs(start_xy, goal, radius, k,
                                length_ratio=check_length_ratio(length_ratio),
                                start_heading=heading)

    async def solve(self, inputs: PlanInputs, lane: SolveLane | None = None,
                    key: Hashable | None = None, progress: ProgressCallback | None = None,
                    stop: Callable[[], bool] = lambda: False) -> StoredPlan:
        """The stored plan for ``inputs`` if there is one (plans are deterministic given their
        inputs), else submit (or join) its solve on ``lane`` (default: the queries') under
        ``key`` (default: the inputs) and wait without blocking a thread. When ``stop()``
        becomes true the job is withdrawn or its process stopped (raises SolveCancelled)."""
        stored = self._plans.planned(inputs)
        if stored is not None:
            return await self._recorded(stored)
        lane = lane or self._queries
        key = inputs if key is None else key
        function, kwargs = inputs.job(progress)
        waiting = (id(lane), key)
        with self._lock:
            thread_future = lane.submit(key, *function, **kwargs)
            self._waiters[waiting] = self._waiters.get(waiting, 0) + 1
        deadline = time.monotonic() + inputs.time_limit + TIMEOUT_SLACK
        try:
            while not thread_future.done():
                if stop():
                    lane.cancel(key)
                    stop = lambda: False                # noqa: E731 - once; then wait for it
                if time.monotonic() > deadline:
                    raise RequestError(E.TIMEOUT, f'no plan within solver_time_limit = '
                                                  f'{inputs.time_limit:g} s')
                await self.next_wakeup()
        finally:
            with self._lock:
                self._waiters[waiting] -= 1
                abandoned = not self._waiters[waiting]
                if abandoned:
                    del self._waiters[waiting]
                    if not thread_future.done():
                        lane.cancel(key)                # nobody waits for it any more
        if thread_future.cancelled():
            raise SolveCancelled('the solve was cancelled before it started')
        try:
            sampled = thread_future.result()
        except SolveCancelled:
            raise
        except AmbushPlannerError as exc:
            self.health.note_solve_failed(isinstance(exc, SolverTimeout), str(exc))
            message = f'no plan within solver_time_limit = {inputs.time_limit:g} s: {exc}' \
                if isinstance(exc, SolverTimeout) else str(exc)
            raise RequestError(error_code_of(exc), message) from None
        if sampled.stopped_after is not None:
            stopped = "left no time to solve the LP and finish its routes" \
                if sampled.stopped_after == 0 \
                else f'stopped the solver after {sampled.stopped_after} rounds'
            where = 'against an ambush anywhere' if sampled.exact is not None else 'on the sites'
            self.get_logger().warning(
                f'solver_time_limit = {inputs.time_limit:g} s {stopped}: handing out the best '
                f'routes found, guaranteed {sampled.value:.6g} against an ambush anywhere (the '
                f'optimum lies in [{sampled.certificate.lower:.6g}, '
                f'{sampled.certificate.upper:.6g}] {where})')
        return await self._recorded(self.store(inputs, sampled))

    async def _relax_goal(self, inputs: PlanInputs, tolerance: float) -> PlanInputs:
        """``inputs`` with the goal moved to the nearest free point within ``tolerance`` m
        (computed in the queries' solver process: it builds the map's free space)."""
        job = self._queries.submit(('relaxed goal', inputs, tolerance), relaxed_goal,
                                   inputs.world.map, inputs.settings, inputs.goal, tolerance,
                                   timeout=inputs.time_limit)
        while not job.done():
            await self.next_wakeup()
        try:
            goal = job.result()
        except AmbushPlannerError as exc:
            raise RequestError(error_code_of(exc), f'{exc} (and no free point within the '
                                                   f'tolerance of {tolerance:g} m)') from None
        return dataclasses.replace(inputs, goal=goal)

    async def _recorded(self, stored: StoredPlan) -> StoredPlan:
        """``stored`` once its record is on disk; a plan whose record could not be written is
        forgotten and refused (``LOG_FAILED``)."""
        await self.until_logged(stored.logged)
        error = stored.logged.exception()
        if error is not None:
            self._plans.forget(stored.plan_id)
            raise RequestError(E.LOG_FAILED, log_failed_message('plan', error))
        return stored

    def store(self, inputs: PlanInputs, sampled: SampledPlan) -> StoredPlan:
        """Store a new plan (requests that shared one solve share one plan); a mission's plan
        is also published. The message is built once per solve, outside any lock."""
        shared = self._plans.solved_from(sampled)
        if shared is not None:
            return shared
        stamp = self.get_clock().now().to_msg()
        message = conversions.route_distribution_msg(sampled, '', self.map_frame, stamp)
        stored, new = self._plans.add(inputs, sampled, message)
        if new:
            self.health.note_plan(sampled.build_seconds + sampled.solve_seconds
                                  + sampled.rounds_seconds, sampled.stopped_after is not None)
        if new and inputs.mission_id:
            self._distribution_pub.publish(message)
            self._markers_pub.publish(conversions.markers_msg(sampled, self.map_frame, stamp))
        return stored

    async def _on_plan_route(self, request: PlanRoute.Request, response: PlanRoute.Response):
        received = self._now_ns()
        try:
            stored = await self.solve(self.query_inputs(
                request.start, request.goal, request.ambush_radius, int(request.num_ambushes),
                request.max_length_ratio))
            response.error_code, response.distribution = E.NONE, stored.message
            self.get_logger().info(f'plan {stored.plan_id}: value {stored.value:.6g}, '
                                   f'{len(stored.routes)} routes')
        except RequestError as exc:
            response.error_code, response.error_msg = exc.code, str(exc)
            self.get_logger().warning(f'plan_route: {exc}')
        except Exception as exc:  # noqa: BLE001 - never let a request crash the node
            self.log_failure('plan_route')
            response.error_code, response.error_msg = E.UNKNOWN, f'internal error: {exc}'
        record = self._recorder.plan_route(request, response, received)
        await self.until_logged(record)
        if record.exception() is not None and response.error_code == E.NONE:
            response.error_code = E.LOG_FAILED
            response.error_msg = log_failed_message('answer', record.exception())
            response.distribution = RouteDistribution()
        return response

    def forget(self, plan_id: str) -> None:
        """Forget a stored plan (its record could not be written: it is not handed out)."""
        self._plans.forget(plan_id)

    def log_failure(self, what: str) -> None:
        """Log the exception being handled in ``what`` with its traceback; during shutdown
        (the context is gone, so publishing fails) only one line: that is not a bug."""
        if self.context.ok():
            self.get_logger().error(f'{what} failed: {traceback.format_exc()}')
        else:
            self.get_logger().info(f'{what} abandoned: the node is shutting down')

    # --- drawing realizations --------------------------------------------------------------------
    def draw(self, stored: StoredPlan, requested: str, service: str,
              mission_id: str = '') -> tuple[int, Path, ThreadFuture]:
        """Draw one route of ``stored`` and queue its record (the run log numbers draws in draw
        order): the route's index, its path and the record's future."""
        with self._lock:
            index = stored.sample_index(self._draw_rng)
            template = stored.path_template(index, self.map_frame)
            stamp = self.get_clock().now().to_msg()
            record = self._recorder.dispatched(stored, index, template.serialized(stamp),
                                              requested, service, mission_id, self._draw_seed)
        return index, template.message(stamp), record

    async def draw_for_caller(self, stored: StoredPlan, service: str) -> Path:
        """A realization of ``stored`` for the caller of ``service`` (never published), once
        its record is on disk (``LOG_FAILED`` if it cannot be written)."""
        _, path, record = self.draw(stored, stored.plan_id, service)
        await self.until_logged(record)
        if record.exception() is not None:
            raise RequestError(E.LOG_FAILED, log_failed_message('route', record.exception()))
        return path

    def _on_dispatch(self, request: DispatchRoute.Request,
                     response: DispatchRoute.Response):
        """A plain callback: it holds one executor thread for the few milliseconds its record
        takes (a waiting coroutine would be polled on every wake-up of the executor)."""
        stored = self._plans.get(request.plan_id)
        if stored is None:
            response.error_code = DispatchRoute.Response.NO_PLAN if not len(self._plans) \
                else DispatchRoute.Response.UNKNOWN_PLAN
            response.error_msg = (
                'an empty plan_id names no plan: give the plan_id of a ~/plan_route or '
                '~/compute_route answer (the vehicle of a mission follows ~/dispatched_path)'
                if not request.plan_id else
                f'unknown plan_id {request.plan_id!r} (kept: the last {MAX_STORED_PLANS}, at '
                f'most {MAX_STORED_POINTS} route points in all)')
            return response
        try:
            index, path, record = self.draw(stored, request.plan_id, 'dispatch')
        except Exception as exc:  # noqa: BLE001 - never let a request crash the node
            self.log_failure('dispatch')
            response.error_code = DispatchRoute.Response.UNKNOWN
            response.error_msg = f'internal error: {exc}'
            return response
        try:
            # The plan's record was queued before the draw's: both are done now.
            error = record.exception(timeout=DISPATCH_RECORD_TIMEOUT) or stored.logged.exception()
        except TimeoutError:
            error = LogWriteError(f'not written within {DISPATCH_RECORD_TIMEOUT:g} s')
        if error is not None:
            response.error_code = DispatchRoute.Response.LOG_FAILED
            response.error_msg = log_failed_message('route', error)
            return response
        response.path = path
        response.error_code = DispatchRoute.Response.NONE
        response.probability = float(stored.routes[index].probability)
        response.plan_id = stored.plan_id
        return response

    async def _on_get_plan(self, request: GetPlan.Request, response: GetPlan.Response):
        """Nav2-style: plan if needed (node parameters), return one realization. An obstructed
        goal is moved to the nearest free point within ``tolerance`` (m), as Nav2 planners do.
        Errors are answered with an empty path, their reason in the node's log."""
        try:
            inputs = self.query_inputs(request.start, request.goal, 0.0, 0)
            if not math.isfinite(request.tolerance) or request.tolerance < 0:
                raise RequestError(E.INVALID_REQUEST, f'tolerance must be >= 0 m, got '
                                                      f'{request.tolerance}')
            if request.tolerance > 0:
                inputs = await self._relax_goal(inputs, float(request.tolerance))
            stored = await self.solve(inputs)
            response.plan = await self.draw_for_caller(stored, 'get_plan')
        except RequestError as exc:
            self.get_logger().warning(f'get_plan: {exc}')
            response.plan = Path()
            response.plan.header.frame_id = self.map_frame
        except Exception:  # noqa: BLE001
            self.log_failure('get_plan')
            response.plan = Path()
        return response

    # --- waiting -----------------------------------------------------------------------------
    def _now_ns(self) -> int:
        return self.get_clock().now().nanoseconds

    async def until_logged(self, future: ThreadFuture) -> None:
        """Wait, without holding an executor thread, until the run log has written a record
        (every group of written files triggers ``_wake``); a failed write was reported by the
        log."""
        while not future.done():
            await self.next_wakeup()

    def wake(self) -> None:
        """Wake the waiting coroutines (from any thread)."""
        self._wake.trigger()

    @staticmethod
    async def next_wakeup() -> None:
        """Yield to the executor once; the coroutine resumes at its next wake-up."""
        await _Yield()

    def destroy_node(self) -> None:
        self._stop_serving()
        self._teardown()
        super().destroy_node()


def _size_of(world_map: OccupancyGrid | object) -> str:
    """A map's size for the health record: cells and resolution, or holes."""
    if isinstance(world_map, OccupancyGrid):
        return f'{world_map.width} x {world_map.height} cells of {world_map.resolution:g} m'
    return f'{len(getattr(world_map, "holes", ()))} holes'


def _message_size(msg: OccupancyGridMsg | PolygonMap) -> int:
    """Cells of a grid, or vertices of a polygon map."""
    if isinstance(msg, PolygonMap):
        return len(msg.boundary.points) + sum(len(hole.points) for hole in msg.holes)
    return len(msg.data)


class _Yield:
    def __await__(self):
        yield


def main(args: list[str] | None = None) -> None:
    # SIGINT and SIGTERM raise KeyboardInterrupt in this thread (ambush_planner.ros.start
    # installs the handlers; rclpy's, which shut the context down from a thread of their own
    # while this one would be tearing the node down, are off): spinning stops within
    # SPIN_PERIOD, the finally block tears the node down with the context still up (the run
    # log closed: queued files written, then metadata.yaml), then shuts the context down.
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    try:
        node = AmbushPlannerNode()
    except KeyboardInterrupt:
        rclpy.try_shutdown()                    # a signal while the node was being created
        return
    executor = MultiThreadedExecutor(num_threads=EXECUTOR_THREADS)
    executor.add_node(node)
    code = 0
    try:
        if node.params['autostart'] and not autostart(node):
            code = 1
        else:
            while node.context.ok():
                executor.spin_once(timeout_sec=SPIN_PERIOD)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RCLError:
        # A signal that shuts the context down while spin() is building its wait set makes
        # rcl report an invalid context instead of spin() returning: a shutdown all the same.
        if node.context.ok():
            raise
    finally:
        executor.shutdown()
        node.on_shutdown(None)                  # the context may be gone: no state machine
        node.destroy_node()
        rclpy.try_shutdown()
    if code:
        sys.exit(code)


def autostart(node: AmbushPlannerNode) -> bool:
    """Configure and activate ``node`` (the ``autostart`` parameter); False, with the reason in
    the node's log, when a transition fails (not when a signal stopped it: the node then shuts
    down as from spinning)."""
    for name, transition in (('configure', node.trigger_configure),
                             ('activate', node.trigger_activate)):
        if transition() != TransitionCallbackReturn.SUCCESS:
            if not node.context.ok():
                return True                     # a signal during start-up: a clean shutdown
            node.get_logger().fatal(f'autostart: {name} failed (see above); exiting')
            return False
    return True


if __name__ == '__main__':
    main()
