"""BLUE's exact routes: the continuous game's answer, handed out as the plan.

*At segments.* On a polygon map entered at the source segment and left at the sink segment,
Theorem III.2 solves the continuous game
(:func:`~ambush_planner.continuous.game.solve_continuous`): RED's ``l_R`` points on an
ambush-minimal cut, BLUE's ``l_R`` routes pairwise more than ``2R`` apart. With ``k <= l_R``
ambushes (the value is RED's expected reward: the sum of the ambushes' takes) both sides give
``k / l_R``:

- BLUE takes each route with probability ``1 / l_R``; a closed disc of radius R meets at most
  one of them, so each of ``k`` ambushes anywhere takes at most ``1 / l_R``: ``<= k / l_R``.
- RED ambushes ``k`` of the cut's points, chosen uniformly: every route crosses the cut, where
  one of the ``l_R`` discs meets it, so the discs' takes sum to at least 1 against any routes,
  and ``k`` of them chosen uniformly take at least ``k / l_R`` on average.

*Between poses.* With a start and a goal pose, RED's blocking chain of ``n`` discs
(:mod:`~ambush_planner.continuous.chains`) plays the cut's part, and BLUE's routes are
Section III's greedy separated through RED's region
(:mod:`~ambush_planner.continuous.point_routes`; a terminal inside the free space is joined
to the outer walls by a slit), ``n`` of them, no two caught by one ambush. Here the proof of
BLUE's side is the exposure evaluator's measurement: ``1 / n`` measured against the chain's
``1 / n``. This works on any map, occupancy grids included (the free cells as a polygon,
obstacles inflated by the vehicle radius; grids up to :data:`MAX_GRID_CELLS`), and the routes
must pass the map's own segment test.

With ``k`` above the discs the routes still give ``k / n``, but nothing proves it optimal.

The sampled LP only approaches these routes (its graph and sites are finite), so where the
continuous game is solved and its checks pass, :func:`exact_routes` returns its routes for
the plan. The plan measures them with the exposure evaluator, like every other plan. They
are *proven* optimal when the measurement reaches what RED's points guarantee
(:attr:`ExactRoutes.lower_bound`: ``k / n`` where RED's reward is 1 at every disc's centre,
weighed by the rewards elsewhere, so a uniform reward layer scales both sides): then
nothing does better and the plan solves no LP; otherwise they are handed out when their
guarantee is no higher than the LP's routes'.

They apply with no length budget (the routes are not the shortest) and a road graph (the
maneuver lattice bounds curvature, these routes do not); at segments, with the vehicle radius
0 (the continuous game is on the map as drawn).
"""
from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
import shapely
from shapely.errors import GEOSException
from shapely.geometry import LineString, Point

from ..continuous.chains import BlockingChain, blocking_chain
from ..continuous.cut import closed_gaps, critical_graph
from ..continuous.game import solve_continuous
from ..continuous.point_routes import (point_routes, reach, red_outside, slit_terminals,
                                       terminal_radius)
from ..continuous.separation import ROUTE_TOLERANCE, RouteSpace, check_routes
from ..errors import AmbushPlannerError
from ..free_space import GridFreeSpace
from ..polygon import PolygonEnvironment
from .chain_bound import free_polygon
from .settings import SampledGameSettings
from .sites import RewardField
from .smoothing import AreaCheck, SeparationCheck, smooth_route
from .world import World


#: Routes between poses keep this fraction of R off the free space's edge (a grid's free
#: cells' outline is also its occupied cells'; the grid's own segment test must pass them).
CLEARANCE = 1e-6

#: Grids of more cells are planned by the LP alone: making one a polygon, and the greedy on
#: it, take seconds (a 2 x 2 km district at 0.5 m: 16M cells, about 5 s).
MAX_GRID_CELLS = 4_000_000

#: Most routes built between poses (RED's chain is searched up to as many discs).
MAX_POINT_ROUTES = 32

#: The slits' turn (rad) from directly away from the other terminal, tried both ways (from
#: Top and from Bottom) while the routes fall short of RED's chain: a slit that cuts across
#: where the best routes would run costs one of them.
SLIT_TURN = math.pi / 4

#: RED's candidate lattice for the chain that proves the routes, coarse first (x R; None: the
#: chain search's own): any chain of as many discs as routes is a proof, and coarse is fast.
CHAIN_SPACINGS = (0.5, None)

#: Where no chain of at most one disc more than the routes is found, RED's chain that bounds
#: them from below is searched with up to this many times as many discs (the search's time
#: grows with its discs; a bound ``k / n`` for ``n`` beyond that says little).
BOUND_DISCS = 2

#: Sweeps of smoothing over the routes, alternating in direction, the first from the last.
SMOOTHING_SWEEPS = 3


@dataclass(frozen=True, eq=False)
class ExactRoutes:
    """The continuous game's BLUE routes (``(N, 2)`` polylines, metres, start -> goal, each
    taken with probability ``1 / num_routes``) and their value ``k / num_routes``; RED's
    points (``(n, 2)``, m: on the cut, ``n = l_R``, or the blocking chain's, none where no
    chain was found) with their rewards, ambushed with :attr:`red_probabilities`; the
    ``seconds`` they took; ``proven``: the exposure evaluator measured the routes at
    :attr:`lower_bound`, so nothing does better (set by the planner once it has measured them,
    False as built)."""

    polylines: tuple[np.ndarray, ...]
    num_routes: int
    value: Fraction
    red_points: np.ndarray
    red_rewards: np.ndarray
    seconds: float = 0.0             # solving the continuous game and smoothing its routes
    proven: bool = False

    @property
    def lower_bound(self) -> float:
        """What RED's points guarantee against any routes. Every route meets one of the ``n``
        discs, so RED ambushing point ``i`` with probability ``p_i = c / alpha_i`` takes at
        least ``c`` from every route, with ``k`` ambushes in all (``sum p_i <= k``) and each
        ``p_i <= 1``: ``c = min(k / sum(1 / alpha_i), min alpha_i)``; ``k / n`` (at most 1)
        where every reward is 1; 0 with no points or a point of reward 0."""
        alpha = self.red_rewards
        if len(alpha) == 0 or float(np.min(alpha)) <= 0.0:
            return 0.0
        k = float(self.value * self.num_routes)
        return min(k / float(np.sum(1.0 / alpha)), float(np.min(alpha)))

    @property
    def red_probabilities(self) -> np.ndarray:
        """RED's probability at each of its points: ``lower_bound / alpha_i`` (see there;
        ``k / n`` each where every reward is 1)."""
        bound = self.lower_bound
        if bound == 0.0:
            return np.zeros(len(self.red_points))
        return bound / self.red_rewards


@dataclass
class StepBudget:
    """The steps the routes between poses may take (each greedy run, each chain search): all
    they need, those begun before ``deadline`` (a ``time.perf_counter()`` instant; the first
    always runs), or exactly ``steps`` of them where given (a replay of a construction the
    deadline cut: the deadline is then ignored). ``taken``: the steps run."""

    deadline: float | None = None
    steps: int | None = None
    taken: int = 0
    cut: bool = False

    def take(self) -> bool:
        """Whether one more step runs (it is counted); False once the budget is spent."""
        if self.steps is not None:
            more = self.taken < self.steps
        else:
            more = self.taken == 0 or self.deadline is None or time.perf_counter() < self.deadline
        if more:
            self.taken += 1
        else:
            self.cut = True
        return more

    @property
    def cut_after(self) -> int | None:
        """The steps run when the budget stopped the construction (None: it ran to its end)."""
        return self.taken if self.cut else None


def exact_routes(world: World, settings: SampledGameSettings, rewards: RewardField,
                 start: np.ndarray | None = None, goal: np.ndarray | None = None,
                 budget: StepBudget | None = None) -> ExactRoutes | None:
    """The continuous game's routes on ``world`` under ``settings``, or None where they do not
    apply (see the module docstring) or the continuous game's checks fail. ``start`` and
    ``goal`` (m): BLUE's start and goal poses, both None where it enters and leaves at the
    source and sink segments. ``budget``: the steps the routes between poses may take (default:
    all they need)."""
    if not (settings.exact_routes and not settings.max_length_ratio
            and settings.graph_type != 'lattice'):
        return None
    if start is None and goal is None:
        return _segment_routes(world, settings, rewards)
    if start is not None and goal is not None:
        return _point_routes(world, settings, rewards, start, goal, budget or StepBudget())
    return None


def _segment_routes(world: World, settings: SampledGameSettings,
                    rewards: RewardField) -> ExactRoutes | None:
    """Theorem III.2's routes on a polygon map entered at its source and left at its sink."""
    env = world.map
    if not (isinstance(env, PolygonEnvironment) and settings.vehicle_radius == 0):
        return None
    started = time.perf_counter()
    try:
        graph = critical_graph(env)
        solved = solve_continuous(env, settings.ambush_radius, graph=graph)
    except (AmbushPlannerError, GEOSException):
        return None
    if not solved.optimal or solved.routes_found != solved.l_R:
        return None
    polylines = tuple(np.asarray(route.coords, dtype=float) for route in solved.blue_routes)
    if settings.smoothing:
        polylines = _smoothed(polylines, world, solved.radius, closed_gaps(graph))
    cut = np.array(solved.ambush_points, dtype=float).reshape(-1, 2)
    return _exact(polylines, cut, settings, rewards, started)


def _point_routes(world: World, settings: SampledGameSettings, rewards: RewardField,
                  start: np.ndarray, goal: np.ndarray, budget: StepBudget) -> ExactRoutes | None:
    """Routes between a start and a goal pose (:mod:`~ambush_planner.continuous.point_routes`)
    on the map as the planner sees it, as many as fit; RED's points are those of a blocking
    chain of as many discs where one is found, else of the best chain found (the routes' lower
    bound: one disc more, else up to :data:`BOUND_DISCS` times as many), else none. Each
    greedy run and each chain search is a step of ``budget``; the greedy runs again (from
    Bottom, with the slits turned) only while the routes are unproven."""
    radius, safe = settings.ambush_radius, settings.safe_radius_m(at_pose=True)
    space = world.space
    if terminal_radius(radius, safe) <= 0 or not _safe_discs_at(rewards, (start, goal), safe) \
            or (isinstance(space, GridFreeSpace) and space.free.size > MAX_GRID_CELLS):
        return None
    started = time.perf_counter()
    free = free_polygon(world.space)
    chain = BlockingChain(np.zeros((0, 2)), radius, False)
    lines: list[np.ndarray] = []
    try:
        inner = shapely.buffer(free, -CLEARANCE * radius, join_style='mitre')
        attempts = [(False, 0.0), (True, 0.0)]           # from Top; from Bottom
        if slit_terminals(inner, start, goal, radius, safe):
            attempts += [(mirrored, turn) for mirrored in (False, True)
                         for turn in (SLIT_TURN, -SLIT_TURN)]
        for mirrored, turn in attempts:      # the next only while unproven
            if not budget.take():
                break
            more = point_routes(inner, start, goal, radius, safe, world.region,
                                MAX_POINT_ROUTES, mirrored, turn)
            if len(more) <= len(lines) or not all(
                    world.space.segments_free(p[:-1], p[1:]).all() for p in more):
                continue
            lines = more
            if not (chain.separated and len(chain.centres) <= len(lines)):
                found = _chain(free, start, goal, radius, safe, world, budget,
                               most=len(lines) + 1, least=len(lines))
                if found.separated and (not chain.separated
                                        or len(found.centres) < len(chain.centres)):
                    chain = found
            if chain.separated and len(chain.centres) == len(lines):
                break
        if lines and not chain.separated:                     # a bound, if a weak one
            chain = _chain(free, start, goal, radius, safe, world, budget,
                           most=BOUND_DISCS * len(lines), spacings=CHAIN_SPACINGS[:1])
    except (AmbushPlannerError, GEOSException):
        return None
    if not lines:
        return None
    if settings.smoothing:
        lines = _smoothed_between_poses(lines, world, radius,
                                        red_outside(world.region, start, goal, safe))
    red = chain.centres if chain.separated else np.zeros((0, 2))
    return _exact(tuple(lines), red, settings, rewards, started)


def _safe_discs_at(rewards: RewardField, poses: Sequence[np.ndarray], radius: float) -> bool:
    """Whether RED's safe zones include the discs of ``radius`` (m) around each pose, as the
    routes between poses assume (a replan from mid-route has its driven path instead)."""
    discs = {(tuple(geometry.coords[0]), r) for geometry, r in rewards.safe
             if isinstance(geometry, Point)}
    return all((tuple(np.asarray(p, dtype=float)), radius) in discs for p in poses)


def _chain(free: shapely.Geometry, start: np.ndarray, goal: np.ndarray, radius: float,
           safe: float, world: World, budget: StepBudget, most: int, least: int = 1,
           spacings: Sequence[float | None] = CHAIN_SPACINGS) -> BlockingChain:
    """RED's cheapest blocking chain found of at most ``most`` discs, searched on each lattice
    of ``spacings`` (x R; see :data:`CHAIN_SPACINGS`) in turn for one disc fewer than the best
    so far while that is at least ``least``, each search a step of ``budget``; unseparated if
    none is found. For the routes' proof, ``most`` is one disc more than the routes (as many:
    the proof; one more: a bound) and ``least`` as many."""
    best = BlockingChain(np.zeros((0, 2)), radius, False)
    for spacing in spacings:
        limit = len(best.centres) - 1 if best.separated else most
        if limit < least or not budget.take():
            break
        chain = blocking_chain(free, tuple(start), tuple(goal), radius, safe,
                               red_region=world.region, max_discs=limit,
                               spacing=None if spacing is None else spacing * radius)
        if chain.separated:
            best = chain
    return best


def _smoothed_between_poses(lines: list[np.ndarray], world: World, radius: float,
                            red: shapely.Geometry) -> tuple[np.ndarray, ...]:
    """Each route between poses shortcut and chamfered in turn inside the map's free space,
    every new segment outside the other routes' reaches (:class:`~.smoothing.AreaCheck`), in
    :data:`SMOOTHING_SWEEPS` sweeps from the last route to the first and back, as
    :func:`_smoothed` does."""
    reaches = [reach(line, radius, red) for line in lines]
    order = list(range(len(lines)))[::-1]
    for _ in range(SMOOTHING_SWEEPS):
        for i in order:
            others = shapely.union_all(reaches[:i] + reaches[i + 1:])
            smoother = smooth_route(lines[i], world.space, AreaCheck(others), swing=True)
            if not np.array_equal(smoother, lines[i]):
                lines[i], reaches[i] = smoother, reach(smoother, radius, red)
        order.reverse()
    return tuple(lines)


def _exact(polylines: tuple[np.ndarray, ...], red: np.ndarray,
           settings: SampledGameSettings, rewards: RewardField, started: float) -> ExactRoutes:
    """The routes, each ``1 / len(polylines)``, against RED's points ``red`` that meet every
    route, with RED's rewards there."""
    count = len(polylines)
    return ExactRoutes(polylines=polylines, num_routes=count,
                       value=Fraction(settings.num_ambushes, count), red_points=red,
                       red_rewards=rewards.at(red), seconds=time.perf_counter() - started)


def _smoothed(polylines: tuple[np.ndarray, ...], world: World, radius: float,
              gaps: Sequence[Point]) -> tuple[np.ndarray, ...]:
    """Each route shortcut and chamfered in turn, every new segment farther than 2R from the
    other routes (:class:`~.smoothing.SeparationCheck`), in :data:`SMOOTHING_SWEEPS` sweeps
    from the last route to the first and back (each route is pressed against the one before
    it, the last one has room: smoothing it first makes room for the others); ``polylines``
    as they are unless the continuous game's route check passes on the result."""
    env = world.map
    assert isinstance(env, PolygonEnvironment)
    # Half the check's tolerance: the smoothed routes must pass check_routes again.
    space = RouteSpace(env, gaps, ROUTE_TOLERANCE / 2)
    lines = list(polylines)
    order = list(range(len(lines)))[::-1]
    for _ in range(SMOOTHING_SWEEPS):
        for i in order:
            lines[i] = smooth_route(lines[i], space,
                                    SeparationCheck(lines[:i] + lines[i + 1:], 2 * radius),
                                    swing=True)
        order.reverse()
    check = check_routes(env, [LineString(line) for line in lines], radius, gaps)
    return tuple(lines) if check.ok else polylines
