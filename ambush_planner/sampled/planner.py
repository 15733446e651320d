"""``plan``: the sampled continuous ambush game (Section IV) on a map, end to end.

Map -> free space -> graph (grid / PRM* / RRG) -> terminals -> ambush sites and rewards ->
capture matrix (6) -> :class:`~ambush_planner.game.AmbushGame` -> the shared solvers ->
routes as polylines in map metres -> the continuous guarantee. Pure: no ROS.
"""
from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import shapely
from shapely.geometry import Point
from shapely.ops import nearest_points

from ..builders import RoadGraph, add_vertices, build_graph
from ..certificate import shortest_path_costs
from ..checks import finite_float
from ..errors import InvalidMapError, InvalidSettingsError, SolverTimeout
from ..exposure import TOLERANCE as EXPOSURE_TOLERANCE
from ..game import AmbushGame
from ..geometry import polyline_length
from ..occupancy import OccupancyGrid
from ..progress import GRAPH_BUILT, SITE_ROUND, SOLVED, Progress, ProgressCallback
from ..result import Certificate, GameResult
from ..routes import sample_index
from ..solvers import solve
from .capture import capture_matrix
from .gaps import gap_sites, world_gaps
from .guarantee import Guarantee, continuous_guarantee, route_exposure
from .exact import ExactRoutes, StepBudget, exact_routes
from .lattice import lattice_game_graph
from .offsets import offset_points
from .rounds import add_sites, exposed_points
from .settings import DEFAULT_TIME_LIMIT, SampledGameSettings
from .smoothing import ZoneCheck, smooth_route
from .sites import RewardField, SafeZone, ambush_sites
from .terminals import GameGraph, attach_terminals
from .world import Map, World, make_world

#: Offset vertices join each other within this many offset spacings.
OFFSET_LINK = 1.5
#: Sites whose RED probability is at most this are left out of :attr:`SampledPlan.red`.
RED_TOLERANCE = 1e-9
#: Site rounds run within this share of ``time_limit`` (from the start of the plan), so that
#: the last round's plan is finished, not cut off, when the caller stops waiting at the limit.
ROUNDS_SHARE = 0.5
#: The routes between poses begin their steps within this share of ``time_limit`` (from the
#: start of the solve); the LP has what they leave of it.
EXACT_SHARE = 0.5
#: :attr:`SampledPlan.method` of a plan of the continuous game's routes solved without an LP.
EXACT_METHOD = 'continuous'


class PlannedRoute(NamedTuple):
    """One route of BLUE's distribution: its probability and its polyline (``(N, 2)``, metres,
    map frame, start -> goal)."""

    probability: float
    points: np.ndarray


class AmbushSite(NamedTuple):
    """A site RED uses: position (m, map frame), probability of an ambush there, reward alpha."""

    x: float
    y: float
    probability: float
    reward: float


@dataclass(frozen=True, eq=False)
class SampledPlan:
    """The solved sampled game.

    ``value`` = ``guaranteed_value``: what RED gets against BLUE's routes with ambushes
    anywhere on the map, a sound bound from the exposure evaluator (see
    :mod:`~ambush_planner.exposure`; ``guarantee.attained`` is an actual ambush point's take,
    within its tolerance of it when ``guarantee.settled``). ``lp_value``: the LP optimum (RED's
    expected reward on the sampled sites only). ``settings``: as resolved for the map.
    ``routes``: BLUE's distribution, most probable first, probabilities summing to 1 (the order
    of ``result.routes``), or the continuous game's routes when ``exact`` is set
    (:mod:`~ambush_planner.sampled.exact`; ``proven_optimal``: ``value`` is the optimum, and
    no LP was solved: ``result`` is None, ``method`` :data:`EXACT_METHOD`).
    ``red``: RED's sites with positive probability, most probable first (the cut's or the
    blocking chain's points when the exact routes are proven optimal). ``graph``: the road
    graph, start and goal included; ``game_graph`` the LP's directed graph; ``game`` the LP
    data (with the sites the site rounds added; ``site_rounds`` of them ran, taking
    ``rounds_seconds``).
    ``stopped_after``: set when the time limit stopped the fast solver after that many rounds:
    the routes are then the best flow found (``lp_value`` its worst site, above the optimum;
    the certificate brackets the optimum, not closed) and ``value`` their guarantee, sound as
    always; None: solved to optimality; 0: the routes are the continuous game's, unproven, and
    the LP's were not used: the time limit ran out before they were solved and finished.
    ``exact_steps``: the steps the routes between poses ran when the time limit cut them short
    (None: they ran to their end). ``smoothed_routes``: how many of the LP's routes, the most
    probable, were smoothed when the time limit cut smoothing short (the others are driven as
    the graph gives them; None: smoothing, where on, ran to its end).
    """

    settings: SampledGameSettings
    result: GameResult | None
    game: AmbushGame
    game_graph: GameGraph
    routes: list[PlannedRoute]
    red: list[AmbushSite]
    guarantee: Guarantee
    frame_id: str
    build_seconds: float
    guarantee_seconds: float
    site_rounds: int = 0             # rounds of site generation that added sites
    rounds_seconds: float = 0.0      # time spent in them (s)
    shortest_length: float = 0.0     # m
    smoothed: bool = False           # routes smoothed (their guarantee no higher than the graph's)
    stopped_after: int | None = None  # the fast solver's rounds when the time limit stopped it
    exact: ExactRoutes | None = None  # the routes are the continuous game's (see exact_routes)
    exact_steps: int | None = None   # the routes between poses' steps when the limit cut them
    smoothed_routes: int | None = None  # the LP's routes smoothed when the limit cut smoothing

    @property
    def graph(self) -> RoadGraph:
        return self.game_graph.graph

    @property
    def expected_length(self) -> float:
        """BLUE's expected route length (m): the routes' lengths weighted by probability."""
        return float(sum(route.probability * polyline_length(route.points)
                         for route in self.routes))

    @property
    def value(self) -> float:
        """The probability of being ambushed that holds against an ambush anywhere."""
        return self.guarantee.value

    @property
    def lp_value(self) -> float:
        """The LP optimum: RED's best on the sampled sites only (NaN: no LP was solved)."""
        return math.nan if self.result is None else self.result.value

    @property
    def method(self) -> str:
        """The solver that gave the routes: :data:`EXACT_METHOD` for the continuous game's."""
        return EXACT_METHOD if self.result is None else self.result.method

    @property
    def guaranteed_value(self) -> float:
        return self.guarantee.value

    @property
    def certificate(self) -> Certificate:
        """Bounds on the optimum: the LP's on the sampled sites, or, when the routes are the
        continuous game's, the game against an ambush anywhere: the routes' guarantee above,
        what RED's cut or blocking chain guarantees below (``k / n``; 0 where no chain was
        found)."""
        if self.exact is not None:
            return Certificate(upper=self.guarantee.value, lower=self.exact.lower_bound)
        assert self.result is not None
        return self.result.certificate

    @property
    def num_vertices(self) -> int:
        return self.graph.num_vertices

    @property
    def num_edges(self) -> int:
        return self.graph.num_edges

    @property
    def num_ambush_sites(self) -> int:
        return self.game.num_sites

    @property
    def solve_seconds(self) -> float:
        return 0.0 if self.result is None else self.result.solve_seconds

    @property
    def proven_optimal(self) -> bool:
        """Whether ``value`` is proven to be the optimum against an ambush anywhere (the
        continuous game's routes measured at what RED's cut or chain guarantees)."""
        return self.exact is not None and self.exact.proven

    def sample(self, rng: np.random.Generator | None = None) -> PlannedRoute:
        """One route drawn with its probability (``rng=None``: OS entropy, for deployment)."""
        return self.routes[sample_index(np.array([r.probability for r in self.routes]), rng)]


@dataclass(frozen=True, eq=False)
class SampledGame:
    """A built, unsolved sampled game: the LP data ``game`` (with the arcs' lengths, and the
    length budget when the settings ask for one), its directed graph, the world and the reward
    field (for the guarantee), the shortest start-goal path (m) and how long building took (s)."""

    settings: SampledGameSettings
    world: World
    game_graph: GameGraph
    game: AmbushGame
    rewards: RewardField
    build_seconds: float
    shortest_length: float

    @property
    def terminals(self) -> tuple[np.ndarray | None, np.ndarray | None]:
        """The start and goal poses' positions (m), None where BLUE enters at the source
        segment or leaves at the sink's."""
        xy = self.game_graph.graph.xy
        gg = self.game_graph
        return (None if gg.start_vertex is None else xy[gg.start_vertex],
                None if gg.goal_vertex is None else xy[gg.goal_vertex])


def build(world: Map, settings: SampledGameSettings, *,
          start: tuple[float, float] | None = None, goal: tuple[float, float] | None = None,
          rewards: OccupancyGrid | None = None,
          start_zones: Sequence[SafeZone] | None = None,
          start_heading: float | None = None) -> SampledGame:
    """Everything of :func:`plan` up to the LP: graph, terminals, sites, capture matrix."""
    started = time.perf_counter()
    if not isinstance(settings, SampledGameSettings):
        raise InvalidSettingsError('settings must be a SampledGameSettings')
    if rewards is not None and not isinstance(rewards, OccupancyGrid):
        raise InvalidMapError('the reward layer must be an OccupancyGrid')
    w = make_world(world, settings)
    settings = settings.resolved(polygon_map=w.source is not None)
    if w.space.area <= 0:
        raise InvalidMapError('the map has no free space (after inflating obstacles by the '
                              f'vehicle radius {settings.vehicle_radius:g} m)')
    if w.source is None and (start is None or goal is None):
        raise InvalidSettingsError('an occupancy grid has no source or sink segment: give both '
                                   'start and goal')
    start_xy, goal_xy = w.locate(start, 'start'), w.locate(goal, 'goal')
    rng = np.random.default_rng(settings.seed)
    margin = settings.site_margin_m
    radius = settings.reach_m                     # the reach zones the LP uses
    polygon_map = w.source is not None
    with_sites, with_offsets = (settings.gap_sites_on(polygon_map),
                                settings.offset_vertices_on(polygon_map))
    # Polygon maps' offsets need the cut's l_R, which comes with the gaps.
    gaps = world_gaps(w, radius, settings.vehicle_radius) \
        if with_sites or (with_offsets and polygon_map) else None
    gg = _game_graph(w, settings, rng, start_xy, goal_xy,
                     None if gaps is None else gaps.cut_count,
                     None if start_heading is None or start_xy is None else
                     finite_float(start_heading, 'start_heading (rad)', InvalidSettingsError))
    field = _reward_field(w, settings, rewards, start_xy, goal_xy, start_zones)
    sites = ambush_sites(w.region, settings.ambush_spacing_m, settings.ambush_sampling, rng,
                         margin)
    if with_sites:
        assert gaps is not None
        sites = np.vstack([sites, gap_sites(gaps, radius)])
    alpha = field.site_rewards(sites, margin)
    capture = capture_matrix(gg, sites, alpha, radius, settings.capture)
    # Sites that can catch nothing stay out of the LP; keep at least k (zero rows) for RED.
    used = (alpha > 0) & (capture.getnnz(axis=1) > 0)
    spare = np.flatnonzero(~used)[:max(settings.num_ambushes - int(used.sum()), 0)]
    used[spare] = True
    game = AmbushGame(num_vertices=gg.num_vertices, tails=gg.tails, heads=gg.heads,
                      source=gg.source, sink=gg.sink, capture=capture[used],
                      num_ambushes=settings.num_ambushes, vertex_xy=gg.vertex_xy(),
                      site_xy=sites[used], arc_lengths=gg.arc_lengths())
    shortest = float(shortest_path_costs(game, game.arc_lengths)[game.sink])
    if settings.max_length_ratio:
        game = dataclasses.replace(game, max_length=settings.max_length_ratio * shortest)
    return SampledGame(settings=settings, world=w, game_graph=gg, game=game, rewards=field,
                       build_seconds=time.perf_counter() - started, shortest_length=shortest)


def _game_graph(world: World, settings: SampledGameSettings, rng: np.random.Generator,
                start: np.ndarray | None, goal: np.ndarray | None,
                offset_levels: int | None, start_heading: float | None) -> GameGraph:
    """BLUE's graph with its terminals: the maneuver lattice (leaving the start along
    ``start_heading`` if given), or a road graph (with the offset vertices when the settings
    ask for them, at ``offset_levels`` levels; a road graph ignores the heading)."""
    if settings.graph_type == 'lattice':
        return lattice_game_graph(world, settings.graph_spacing_m, settings.min_turning_radius_m,
                                  start, goal, start_heading)
    graph = build_graph(world.space, settings.graph_spec(), rng, root=_root(world, start))
    if settings.offset_vertices:
        spacing = settings.offset_spacing_m
        points = offset_points(world, settings.reach_m, spacing,
                               vehicle_radius=settings.vehicle_radius, levels=offset_levels)
        graph = add_vertices(graph, world.space, points, new_radius=OFFSET_LINK * spacing,
                             link_radius=max(graph.spacing, OFFSET_LINK * spacing))
    return attach_terminals(world, graph, start, goal)


def plan(world: Map, settings: SampledGameSettings, *,
         start: tuple[float, float] | None = None, goal: tuple[float, float] | None = None,
         rewards: OccupancyGrid | None = None, method: str = 'auto',
         time_limit: float | None = DEFAULT_TIME_LIMIT,
         start_zones: Sequence[SafeZone] | None = None,
         progress: ProgressCallback | None = None,
         start_heading: float | None = None, stop_after: int | None = None,
         exact_steps: int | None = None, smoothed_routes: int | None = None) -> SampledPlan:
    """Solve the sampled ambush game on ``world`` (a polygon environment or occupancy grid).

    ``start``/``goal`` are map-frame positions (m); for a polygon environment ``None`` means
    its source/sink segment. ``rewards`` is an optional reward layer (0..100 -> alpha 0..1).
    ``method`` and ``time_limit`` (s; default :data:`DEFAULT_TIME_LIMIT`, None: none) go to
    :func:`~ambush_planner.solvers.solve`.
    ``start_zones``: where RED has no reward instead of the start's safe zone (the disc of
    ``safe_radius`` around the start, or the source segment); a plan from mid-route passes
    the driven path with radius R. The goal keeps its zone. ``progress`` receives a
    :class:`~ambush_planner.progress.Progress` per stage (graph built, each fast-solver
    round, each solved game, each site round). ``start_heading`` (rad, counter-clockwise from
    +x, map frame): the direction the vehicle faces at ``start``; the maneuver lattice leaves
    the start along it (None: any direction); other graphs ignore it. ``stop_after``: the fast
    solver stops after this many rounds as its time limit would (replay of a stopped plan; 0:
    no LP where the routes between poses apply); ``exact_steps``: the routes between poses take
    this many steps (replay of a plan whose time limit cut them); ``smoothed_routes``: only
    this many of the LP's routes are smoothed (replay of a plan whose time limit cut
    smoothing: no route's smoothing begins past ``time_limit``).

    The continuous game's routes (:func:`~ambush_planner.sampled.exact.exact_routes`) are
    built first, their steps begun within :data:`EXACT_SHARE` of ``time_limit``; the LP has
    the rest of it. Routes proven optimal are the plan, without an LP; so are they when the
    time limit runs out before the LP's routes are solved and finished (smoothing and
    measuring hundreds of routes takes seconds): ``stopped_after = 0``.

    With site rounds (``settings.site_rounds``; on by default for polygon maps) the LP is
    solved again with RED's sites where BLUE's routes were exposed (:func:`refine_sites`);
    the rounds' solves must end within :data:`ROUNDS_SHARE` of ``time_limit``; a round that
    would not is skipped (the last solved plan is returned), leaving the rest of the time to
    finish that plan.

    When ``time_limit`` stops the first solve after the fast solver finished a round, the plan
    of the best flow found is returned (``stopped_after`` set; no site rounds, no smoothing).
    The LP's routes are smoothed most probable first, none begun past ``time_limit``: the
    others keep their graph routes (``smoothed_routes`` says how many were smoothed).

    Raises StartOutsideMapError, GoalOutsideMapError, StartOccupiedError, GoalOccupiedError,
    NoPathError (start and goal not connected), InvalidMapError, InvalidSettingsError and
    SolverTimeout (when the first solve exceeds ``time_limit`` with no round finished).
    """
    deadline = None if time_limit is None else time.perf_counter() + ROUNDS_SHARE * time_limit
    built = build(world, settings, start=start, goal=goal, rewards=rewards,
                  start_zones=start_zones, start_heading=start_heading)
    return plan_built(built, method=method, time_limit=time_limit, progress=progress,
                      rounds_deadline=deadline, stop_after=stop_after, exact_steps=exact_steps,
                      smoothed_routes=smoothed_routes)


def plan_built(built: SampledGame, *, method: str = 'auto',
               time_limit: float | None = DEFAULT_TIME_LIMIT,
               progress: ProgressCallback | None = None,
               rounds_deadline: float | None = None,
               stop_after: int | None = None, exact_steps: int | None = None,
               smoothed_routes: int | None = None) -> SampledPlan:
    """:func:`plan` from the built game on: the solve and the site rounds. The rounds end by
    ``rounds_deadline`` (a ``time.perf_counter()`` instant; default :data:`ROUNDS_SHARE` of
    ``time_limit`` from now)."""
    deadline = rounds_deadline
    if deadline is None and time_limit is not None:
        deadline = time.perf_counter() + ROUNDS_SHARE * time_limit
    settings = built.settings
    report = progress or (lambda _: None)
    report(Progress(GRAPH_BUILT, detail=f'{built.game_graph.graph.num_vertices} vertices, '
                    f'{built.game_graph.graph.num_edges} edges, {built.game.num_sites} sites'))
    began = time.perf_counter()
    budget = StepBudget(None if time_limit is None else began + EXACT_SHARE * time_limit,
                        exact_steps)
    ends = None if time_limit is None else began + time_limit
    exact = exact_routes(built.world, settings, built.rewards, *built.terminals, budget=budget)
    measured = None if exact is None else _measured(built, exact)
    remaining = None if time_limit is None else max(
        time_limit - (time.perf_counter() - began), 0.0)
    alone = None if exact is None or measured is None \
        else exact_plan(built, exact, measured, budget.cut_after)
    if alone is not None and (alone.proven_optimal or stop_after == 0 or remaining == 0):
        return _handed_alone(alone, report)
    # Each round's plan is finished with its smoothed routes; the last one is compared with
    # its graph routes once, at the end.
    try:
        solved, stopped = solve(built.game, method, time_limit=remaining,
                                progress=progress, stop_after=stop_after), None
    except SolverTimeout as exc:
        if exc.best is None and alone is None:
            raise
        solved = exc.best
        stopped = None if solved is None else int(solved.stats['stopped_after'])
    past_limit = ends is not None and time.perf_counter() >= ends
    if alone is not None and (solved is None or past_limit):
        return _handed_alone(alone, report)      # no LP round, or no time to finish its routes
    planned = 0 if stopped else settings.site_rounds_for(built.world.source is not None)

    def cut(round_: int) -> int | None:
        # A replay's logged smoothing count is the last finish's (no round begins after a cut,
        # and a replay runs the rounds the plan ran).
        return smoothed_routes if round_ == planned else None
    # A plan the time limit stopped keeps its graph routes: smoothing many routes takes time.
    result = dataclasses.replace(finish_plan(built, solved, compare=False, deadline=ends,
                                             smooth=stopped is None, smoothed_routes=cut(0)),
                                 stopped_after=stopped)
    report(_solved(result, 0))
    started, rounds = time.perf_counter(), 0
    for _ in range(planned):
        if deadline is not None and time.perf_counter() >= deadline:
            break
        more = refine_sites(built, result, deadline)
        remaining = None if deadline is None else deadline - time.perf_counter()
        if more is None or (remaining is not None and remaining <= 0):
            break
        report(Progress(SITE_ROUND, rounds + 1, detail=f'{more.game.num_sites} sites'))
        try:
            solved = solve(more.game, method, time_limit=remaining, progress=progress)
        except SolverTimeout:
            break                    # the last round's plan stands: it is solved and valid
        built, result = more, finish_plan(more, solved, compare=False, deadline=ends,
                                          smoothed_routes=cut(rounds + 1))
        rounds += 1
        report(_solved(result, rounds))
    result = prefer_lower_guarantee(built, result)
    if rounds:
        result = dataclasses.replace(result, site_rounds=rounds,
                                     rounds_seconds=time.perf_counter() - started)
    if exact is None or measured is None:
        return result
    handed = dataclasses.replace(prefer_exact(result, exact, measured),
                                 exact_steps=budget.cut_after)
    if handed.exact is not None:
        report(_solved(handed, rounds))
    return handed


def _handed_alone(alone: SampledPlan, report: ProgressCallback) -> SampledPlan:
    """The continuous game's routes as the plan: proven optimal, or (``stopped_after = 0``)
    because the time limit left no time to solve the LP and finish its routes."""
    if not alone.proven_optimal:
        alone = dataclasses.replace(alone, stopped_after=0)
    report(_solved(alone, 0))
    return alone


class MeasuredRoutes(NamedTuple):
    """Routes with their guarantee and the seconds the evaluator took."""

    routes: list[PlannedRoute]
    guarantee: Guarantee
    seconds: float


def _measured(built: SampledGame, exact: ExactRoutes) -> MeasuredRoutes:
    """The continuous game's routes (each ``1 / n``) and their guarantee on ``built``."""
    started = time.perf_counter()
    routes = [PlannedRoute(1.0 / exact.num_routes, points) for points in exact.polylines]
    return MeasuredRoutes(routes, _guarantee(built, routes), time.perf_counter() - started)


def exact_plan(built: SampledGame, exact: ExactRoutes, measured: MeasuredRoutes,
               exact_steps: int | None = None) -> SampledPlan:
    """The plan of the continuous game's routes ``exact`` alone, without an LP: its routes
    each ``1 / n`` as ``measured``, RED's points (the cut's or the chain's); proven optimal
    only if measured at RED's bound (see :func:`_as_measured`)."""
    exact = _as_measured(exact, measured)
    return SampledPlan(settings=built.settings, result=None, game=built.game,
                       game_graph=built.game_graph, routes=measured.routes,
                       red=_red_sites(exact), guarantee=measured.guarantee,
                       frame_id=built.world.frame_id, build_seconds=built.build_seconds,
                       guarantee_seconds=measured.seconds,
                       shortest_length=built.shortest_length, exact=exact,
                       exact_steps=exact_steps)


def _as_measured(exact: ExactRoutes, measured: MeasuredRoutes) -> ExactRoutes:
    """``exact``, proven optimal exactly when the exposure evaluator measured its routes at
    RED's lower bound (within the evaluator's tolerance): the certificate closes, whatever
    the rewards (above it, RED's bound is not reached)."""
    proven = measured.guarantee.value <= exact.lower_bound + EXPOSURE_TOLERANCE
    return exact if proven == exact.proven else dataclasses.replace(exact, proven=proven)


def _red_sites(exact: ExactRoutes) -> list[AmbushSite]:
    """RED's points (the cut's or the blocking chain's), each ambushed with its probability
    (``k / n`` where every reward is 1; see :attr:`ExactRoutes.lower_bound`)."""
    return [AmbushSite(float(x), float(y), float(p), float(alpha))
            for (x, y), p, alpha in zip(exact.red_points, exact.red_probabilities,
                                         exact.red_rewards)]


def prefer_exact(finished: SampledPlan, exact: ExactRoutes,
                 measured: MeasuredRoutes) -> SampledPlan:
    """``finished`` with the continuous game's routes ``exact`` (each ``1 / n``, as
    ``measured``) and RED's points (each ``k / n'`` on a chain of ``n'`` discs where every
    reward is 1: what holds against these routes) if the routes' guarantee is no higher than
    ``finished``'s (within the exposure evaluator's tolerance; RED's points where a chain was
    found; proven only when measured at RED's bound), else ``finished`` as it is."""
    seconds = finished.guarantee_seconds + measured.seconds
    if measured.guarantee.value > finished.guarantee.value + EXPOSURE_TOLERANCE:
        return dataclasses.replace(finished, guarantee_seconds=seconds)
    exact = _as_measured(exact, measured)
    return dataclasses.replace(finished, routes=measured.routes, guarantee=measured.guarantee,
                               smoothed=False, guarantee_seconds=seconds, exact=exact,
                               red=_red_sites(exact) if len(exact.red_points) else finished.red)


def _solved(result: SampledPlan, site_round: int) -> Progress:
    certificate = result.certificate
    solved = "the continuous game's routes" if result.result is None \
        else f'value {result.lp_value:.6g} ({result.method})'
    return Progress(SOLVED, site_round, certificate.upper, certificate.lower,
                    f'{solved}, against an ambush anywhere {result.value:.6g}')


def refine_sites(built: SampledGame, result: SampledPlan,
                 deadline: float | None = None) -> SampledGame | None:
    """One round of RED's site generation (:mod:`~ambush_planner.sampled.rounds`): ``built``
    with sites where ``result``'s routes are exposed beyond its value, or None if nowhere;
    the search for them ends at ``deadline`` (a ``time.perf_counter()`` instant)."""
    settings = built.settings
    margin, radius = settings.site_margin_m, settings.reach_m

    def rewards_at(xy: np.ndarray) -> np.ndarray:
        return built.rewards.site_rewards(xy, margin)

    points = exposed_points(result.routes, result.guarantee.worst, result.lp_value,
                            settings.num_ambushes, radius, rewards_at, built.world.region,
                            deadline)
    if points.shape[0] == 0:
        return None
    game = add_sites(built.game, built.game_graph, points, rewards_at(points), radius,
                     settings.capture)
    if game.num_sites == built.game.num_sites:
        return None
    return dataclasses.replace(built, game=game)


def finish_plan(built: SampledGame, result: GameResult, *, compare: bool = True,
                smooth: bool = True, deadline: float | None = None,
                smoothed_routes: int | None = None) -> SampledPlan:
    """A :class:`SampledPlan` from a built game and its solution: polylines (smoothed if the
    settings say so and ``smooth``), RED's sites and the continuous guarantee. ``compare``:
    hand out the smoothed routes only if their guarantee is no higher than the graph routes'
    (False: the smoothed ones, compared later by :func:`prefer_lower_guarantee`).
    Routes are smoothed most probable first; none is begun at or past ``deadline`` (a
    ``time.perf_counter()`` instant), or only the first ``smoothed_routes`` are (a replay of
    a plan whose limit cut smoothing); the plan's ``smoothed_routes`` says how many were when
    either cut it short."""
    game, gg, settings = built.game, built.game_graph, built.settings
    routes = _graph_routes(built, result)
    order = np.argsort(-result.red, kind='stable')
    red = [AmbushSite(float(game.site_xy[j, 0]), float(game.site_xy[j, 1]), float(result.red[j]),
                      float(game.site_rewards[j])) for j in order if result.red[j] > RED_TOLERANCE]
    started = time.perf_counter()
    smoothing = bool(smooth and settings.smoothing_on and routes)
    done: int | None = None
    if smoothing:
        zones = ZoneCheck(game.site_xy, settings.reach_m, settings.capture)
        for i, route in enumerate(routes):
            if (smoothed_routes is not None and i >= smoothed_routes) or (
                    smoothed_routes is None and deadline is not None
                    and time.perf_counter() >= deadline):
                done = i
                break
            routes[i] = PlannedRoute(route.probability,
                                     smooth_route(route.points, built.world.space, zones))
    smoothed = smoothing and done != 0
    finished = SampledPlan(settings=settings, result=result, game=game, game_graph=gg,
                           routes=routes, red=red, guarantee=_guarantee(built, routes),
                           frame_id=built.world.frame_id, build_seconds=built.build_seconds,
                           guarantee_seconds=time.perf_counter() - started,
                           shortest_length=built.shortest_length, smoothed=smoothed,
                           smoothed_routes=done)
    return prefer_lower_guarantee(built, finished) if compare else finished


def prefer_lower_guarantee(built: SampledGame, finished: SampledPlan) -> SampledPlan:
    """``finished`` if its routes are not smoothed or their guarantee is no higher than the
    graph routes' (within the exposure evaluator's tolerance), else the same plan with the
    graph routes (the smoothing check's last step)."""
    if not finished.smoothed:
        return finished
    started = time.perf_counter()
    routes = _graph_routes(built, finished.result)
    # What ambushes at the game's sites and at the smoothed routes' worst point get against
    # the graph routes bounds the graph routes' guarantee from below: when it reaches the
    # smoothed routes' guarantee (within the evaluator's tolerance), no full one is needed.
    lower = _graph_exposure_lower_bound(built, finished, routes)
    if lower >= finished.guarantee.value - EXPOSURE_TOLERANCE:
        return dataclasses.replace(finished, guarantee_seconds=finished.guarantee_seconds
                                   + time.perf_counter() - started)
    guarantee = _guarantee(built, routes)
    seconds = finished.guarantee_seconds + time.perf_counter() - started
    if finished.guarantee.value <= guarantee.value:
        return dataclasses.replace(finished, guarantee_seconds=seconds)
    return dataclasses.replace(finished, routes=routes, guarantee=guarantee, smoothed=False,
                               guarantee_seconds=seconds)


def _graph_exposure_lower_bound(built: SampledGame, finished: SampledPlan,
                     routes: list[PlannedRoute]) -> float:
    """``k`` times the most that one ambush gets against ``routes`` at RED's sites, at the
    worst point of ``finished``'s guarantee and at the game's sites (those in the map): a lower
    bound on the guarantee of ``routes``."""
    points = [(site.x, site.y) for site in finished.red]
    if finished.guarantee.worst is not None:
        points.append(finished.guarantee.worst)
    xy = np.vstack([np.array(points, dtype=float).reshape(-1, 2),
                    finished.game.site_xy.reshape(-1, 2)])
    region = built.world.region
    xy = xy[shapely.intersects_xy(region, xy[:, 0], xy[:, 1])]
    if xy.shape[0] == 0:
        return 0.0
    taken = built.rewards.at(xy) * route_exposure(routes, xy, finished.settings.ambush_radius)
    return float(finished.settings.num_ambushes * taken.max())


def _graph_routes(built: SampledGame, result: GameResult) -> list[PlannedRoute]:
    """BLUE's routes as the graph drives them (polylines, m)."""
    return [PlannedRoute(float(r.probability), built.game_graph.route_points(r.arcs))
            for r in result.routes]


def _guarantee(built: SampledGame, routes: list[PlannedRoute]) -> Guarantee:
    """The exposure of ``routes`` to an ambush anywhere, with the plan's rewards and zones."""
    settings = built.settings
    return continuous_guarantee(routes, built.rewards, built.world.region,
                                settings.ambush_radius, settings.guarantee_spacing_m,
                                settings.num_ambushes)


def _root(world: World, start: np.ndarray | None) -> np.ndarray | None:
    """Where RRG grows from: the start, else the free point nearest the source's middle."""
    if start is not None or world.source is None:
        return start
    middle = world.source.interpolate(0.5, normalized=True)
    inner = world.space.region.buffer(-1e-6 * max(world.source.length, 1e-9))  # type: ignore[attr-defined]
    target = inner if not inner.is_empty else world.space.region  # type: ignore[attr-defined]
    point = nearest_points(target, middle)[0]
    return np.array([point.x, point.y])


def _reward_field(world: World, settings: SampledGameSettings, layer: OccupancyGrid | None,
                  start: np.ndarray | None, goal: np.ndarray | None,
                  start_zones: Sequence[SafeZone] | None = None) -> RewardField:
    """Rewards with the safe zones: around the start/goal poses, or the source/sink segments;
    ``start_zones`` replace the start's."""
    safe = []
    for pose, segment, zones in ((start, world.source, start_zones), (goal, world.sink, None)):
        if zones is not None:
            safe += [(zone.geometry(), zone.radius) for zone in zones]
        elif pose is not None:
            safe.append((Point(pose), settings.safe_radius_m(at_pose=True)))
        elif segment is not None:
            safe.append((segment, settings.safe_radius_m(at_pose=False)))
    return RewardField(layer=layer, safe=tuple(safe), region=world.region)
