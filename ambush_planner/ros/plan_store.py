"""The node's plan store: what a plan depends on, and the plans kept for dispatch by id.

Pure Python (no rclpy): the node and the run log both use these types.

- :class:`ReceivedMap`: a map the node plans on, with its version and graph seed.
- :class:`PlanInputs`: everything a plan depends on; equal inputs share one solve and one plan.
- :class:`StoredPlan`: a kept plan — its routes, value and message, not the solve's graph and LP.
- :class:`PlanStore`: the kept plans by id, the oldest forgotten first (:func:`plans_to_forget`).
"""
from __future__ import annotations

import dataclasses
import threading
import uuid
import weakref
from collections import OrderedDict
from collections.abc import Callable, Mapping
from concurrent.futures import Future
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..occupancy import OccupancyGrid
from ..polygon import PolygonEnvironment
from ..routes import equal_point_counts, sample_index
from ..progress import ProgressCallback
from ..sampled import SafeZone, SampledPlan, plan
from ..sampled.planner import PlannedRoute
from .conversions import PathTemplate

#: Plans kept for ``~/dispatch`` by id (the oldest are forgotten first), and a bound on their
#: total route points: a stored plan holds its routes and its message, ~400 bytes per route
#: point (mostly the message's PoseStamped objects), so this keeps the store under ~200 MB.
MAX_STORED_PLANS = 100
MAX_STORED_POINTS = 500_000
#: The share of the time limit the solve gets: a solve it stops leaves the rest for its
#: routes' guarantee (on hundreds of routes, seconds).
SOLVE_SHARE = 0.75
#: Seconds the solver process has beyond the time limit for what the limit does not stop:
#: building the game before the solve, and finishing the routes of a solve that the limit
#: stopped (less than the node's ``TIMEOUT_SLACK``, which a request waits).
FINISH_SLACK = 4.0


@dataclass(frozen=True, eq=False)
class ReceivedMap:
    """A map the node plans on: ``version`` changes on every accepted update; ``seed`` seeds
    the graph sampling of every plan on it (drawn from OS entropy unless the parameter is set);
    ``received_ns``: when it arrived (node clock); ``digest``: its content's
    :func:`~ambush_planner.runlog.messages.map_digest`."""

    map: OccupancyGrid | PolygonEnvironment
    version: int
    seed: int
    message: object
    received_ns: int = 0
    digest: str = ''


@dataclass(frozen=True)
class PlanInputs:
    """Everything a plan depends on; equal inputs share one solve (the maps compare by version).
    ``start_zones``: the safe zones in place of the start's disc (a plan from mid-route), or
    None. ``mission_id``: the mission the plan is for (``''``: a query). ``start_heading``: the
    direction (rad) the vehicle faces at the start, for the maneuver lattice (None: free, and
    on every other graph)."""

    world_version: int
    reward_version: int
    start: tuple[float, float]
    goal: tuple[float, float]
    settings: object
    time_limit: float
    start_zones: tuple[SafeZone, ...] | None = None
    mission_id: str = ''
    start_heading: float | None = None
    world: ReceivedMap = field(default=None, compare=False, repr=False)   # type: ignore[assignment]
    rewards: OccupancyGrid | None = field(default=None, compare=False, repr=False)
    #: The reward map's message and when it arrived (ns), for the run log.
    reward_message: tuple[object, int] | None = field(default=None, compare=False, repr=False)

    def job(self, progress: ProgressCallback | None = None) -> tuple[tuple, dict[str, Any]]:
        """What a solver lane runs for these inputs: ``plan`` with its map and settings, and
        its keyword arguments (``progress``: its reports, in the node's process)."""
        return (plan, self.world.map, self.settings), dict(
            start=self.start, goal=self.goal, rewards=self.rewards,
            start_zones=self.start_zones, start_heading=self.start_heading,
            time_limit=SOLVE_SHARE * self.time_limit, timeout=self.time_limit + FINISH_SLACK,
            **({'progress': progress} if progress else {}))


@dataclass(frozen=True, eq=False)
class StoredPlan:
    """A plan kept for dispatch: what dispatch and the run log need — BLUE's routes, the value,
    the solver's name, the published message — not the solve's graph and LP, which go with the
    solve result once every request that shared it has its answer (a 50k-vertex plan pickles to
    ~50 MB, its routes to ~130 kB)."""

    plan_id: str
    inputs: PlanInputs
    message: Any                         # its ambush_planner_msgs/RouteDistribution
    value: float
    method: str
    #: Polylines and probabilities, most probable first; every polyline has the same number of
    #: points (its dispatched paths serialize to one size: no side channel).
    routes: tuple[PlannedRoute, ...]
    solved: weakref.ref                  # the SampledPlan it was made from, while it lives
    #: Site rounds the plan ran (``SampledPlan.site_rounds``): the time limit may stop them
    #: early, so a replay needs the count to solve the same game.
    site_rounds: int = 0
    #: The fast solver's rounds when the time limit stopped it (``SampledPlan.stopped_after``;
    #: None: solved to optimality), for a replay to stop where it did.
    stopped_after: int | None = None
    #: The routes between poses' steps when the time limit cut them
    #: (``SampledPlan.exact_steps``; None: they ran to their end), for a replay to do as many.
    exact_steps: int | None = None
    #: The LP's routes smoothed when the time limit cut smoothing
    #: (``SampledPlan.smoothed_routes``; None: all that were), for a replay to smooth as many.
    smoothed_routes: int | None = None
    #: Done once the plan's run-log record is on disk (its exception: the record failed).
    logged: Future = field(default_factory=lambda: _done())
    #: The routes' dispatched paths, built once per map frame (see :meth:`path_template`).
    _paths: dict = field(default_factory=dict, repr=False)

    @classmethod
    def of(cls, plan_id: str, inputs: PlanInputs, message: Any,
           sampled: SampledPlan) -> StoredPlan:
        # Poses about a graph spacing apart, as dense as the graph routes before smoothing.
        padded = equal_point_counts([np.asarray(r.points) for r in sampled.routes],
                                    sampled.settings.graph_spacing_m)
        return cls(plan_id=plan_id, inputs=inputs, message=message, value=sampled.value,
                   method=sampled.method,
                   routes=tuple(r._replace(points=p) for r, p in zip(sampled.routes, padded)),
                   solved=weakref.ref(sampled), site_rounds=sampled.site_rounds,
                   stopped_after=sampled.stopped_after, exact_steps=sampled.exact_steps,
                   smoothed_routes=sampled.smoothed_routes)

    def path_template(self, index: int, frame_id: str) -> PathTemplate:
        """Route ``index``'s path in ``frame_id``, built on first use (callers hold the node's
        draw lock)."""
        templates = self._paths.get(frame_id)
        if templates is None:
            templates = self._paths[frame_id] = [None] * len(self.routes)
        if templates[index] is None:
            templates[index] = PathTemplate(np.asarray(self.routes[index].points), frame_id)
        return templates[index]

    def sample_index(self, rng: np.random.Generator | None = None) -> int:
        """Index of a route drawn with its probability: for the same ``rng``, the same draw as
        the plan's ``SampledPlan.sample``."""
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


def _done() -> Future:
    future: Future = Future()
    future.set_result(None)
    return future


class PlanStore:
    """The kept plans, by id and by inputs; thread-safe. ``on_added`` is called with every new
    plan while the store's lock is held, before anyone can find it, and returns the future of
    its run-log record (kept as :attr:`StoredPlan.logged`; queued there, no dispatch of a plan
    is ever logged before the plan)."""

    def __init__(self, on_added: Callable[[StoredPlan], Future] = lambda stored: _done(),
                 max_plans: int = MAX_STORED_PLANS, max_points: int = MAX_STORED_POINTS) -> None:
        self._on_added = on_added
        self._max_plans, self._max_points = max_plans, max_points
        self._lock = threading.Lock()
        self._plans: OrderedDict[str, StoredPlan] = OrderedDict()
        self._by_inputs: dict[PlanInputs, str] = {}
        self._counter = 0

    def __len__(self) -> int:
        with self._lock:
            return len(self._plans)

    def get(self, plan_id: str) -> StoredPlan | None:
        with self._lock:
            return self._plans.get(plan_id)

    def planned(self, inputs: PlanInputs) -> StoredPlan | None:
        """The kept plan for ``inputs``, if any (plans are deterministic given their inputs)."""
        with self._lock:
            return self._plans.get(self._by_inputs.get(inputs, ''))

    def solved_from(self, sampled: SampledPlan) -> StoredPlan | None:
        """The kept plan made from the solve result ``sampled`` (requests that shared one
        solve share one plan)."""
        with self._lock:
            return self._solved_from(sampled)

    def add(self, inputs: PlanInputs, sampled: SampledPlan,
            message: Any) -> tuple[StoredPlan, bool]:
        """Keep the plan of ``sampled`` under a new id (set in ``message.plan_id``), or return
        the one already kept for it; the flag says whether it is new."""
        with self._lock:
            shared = self._solved_from(sampled)
            if shared is not None:
                return shared, False
            self._counter += 1
            plan_id = f'{self._counter:04d}-{uuid.uuid4().hex[:8]}'
            message.plan_id = plan_id
            stored = StoredPlan.of(plan_id, inputs, message, sampled)
            stored = dataclasses.replace(stored, logged=self._on_added(stored))
            self._plans[plan_id] = stored
            self._by_inputs[inputs] = plan_id
            for old in plans_to_forget(self._plans, self._max_plans, self._max_points):
                del self._plans[old.plan_id]
                if self._by_inputs.get(old.inputs) == old.plan_id:
                    del self._by_inputs[old.inputs]
            return stored, True

    def forget(self, plan_id: str) -> None:
        """Forget a plan (one whose record could not be written: it is never handed out, and
        the next equal request solves again)."""
        with self._lock:
            stored = self._plans.pop(plan_id, None)
            if stored is not None and self._by_inputs.get(stored.inputs) == plan_id:
                del self._by_inputs[stored.inputs]

    def _solved_from(self, sampled: SampledPlan) -> StoredPlan | None:
        for stored in reversed(self._plans.values()):
            if stored.solved() is sampled:
                return stored
        return None
