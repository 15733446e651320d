"""BLUE's exact routes on a polygon map: the continuous game's answer, handed out as the plan.

On a polygon map entered at the source segment and left at the sink segment, Theorem III.2
solves the continuous game (:func:`~ambush_planner.continuous.game.solve_continuous`): RED's
``l_R`` points on an ambush-minimal cut, BLUE's ``l_R`` routes pairwise more than ``2R`` apart.
With ``k <= l_R`` ambushes (the value is RED's expected reward: the sum of the ambushes'
takes) both sides give ``k / l_R``:

- BLUE takes each route with probability ``1 / l_R``; a closed disc of radius R meets at most
  one of them, so each of ``k`` ambushes anywhere takes at most ``1 / l_R``: ``<= k / l_R``.
- RED ambushes ``k`` of the cut's points, chosen uniformly: every route crosses the cut, where
  one of the ``l_R`` discs meets it, so the discs' takes sum to at least 1 against any routes,
  and ``k`` of them chosen uniformly take at least ``k / l_R`` on average.

With ``k > l_R`` the routes still give ``k / l_R``, but nothing proves it optimal.

The sampled LP only approaches these routes (its graph and sites are finite), so where the
continuous game is solved and its checks pass, :func:`exact_routes` returns its routes for
the plan. The plan still measures them with the exposure evaluator, like every other plan.
They are *proven* optimal when ``k <= l_R`` and RED's reward is 1 at every point of the cut
(no reward layer or safe zone lowers it there): then nothing does better than ``k / l_R``,
and the plan solves no LP; otherwise they are handed out when their guarantee is no higher
than the LP's routes'.

They apply with the vehicle radius 0 (the continuous game is on the map as drawn), no length
budget (the routes are not the shortest) and a road graph (the maneuver lattice bounds
curvature, these routes do not).
"""
from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
from shapely.errors import GEOSException
from shapely.geometry import LineString, Point

from ..continuous.cut import closed_gaps, critical_graph
from ..continuous.game import solve_continuous
from ..continuous.separation import ROUTE_TOLERANCE, RouteSpace, check_routes
from ..errors import AmbushPlannerError
from ..polygon import PolygonEnvironment
from .settings import SampledGameSettings
from .sites import RewardField
from .smoothing import SeparationCheck, smooth_route
from .world import World


#: Sweeps of smoothing over the routes, alternating in direction, the first from the last.
SMOOTHING_SWEEPS = 3


@dataclass(frozen=True, eq=False)
class ExactRoutes:
    """The continuous game's BLUE routes (``(N, 2)`` polylines, metres, source -> sink, each
    taken with probability ``1 / l_R``), their value ``k / l_R`` and whether it is ``proven``
    optimal (``k <= l_R``, RED's reward 1 on the whole cut); RED's ``l_R`` points on the cut
    (``(l_R, 2)``, m) with their rewards, each ambushed with probability ``value``; the
    ``seconds`` they took."""

    polylines: tuple[np.ndarray, ...]
    l_R: int
    value: Fraction
    proven: bool
    red_points: np.ndarray
    red_rewards: np.ndarray
    seconds: float = 0.0             # solving the continuous game and smoothing its routes


def exact_routes(world: World, settings: SampledGameSettings, rewards: RewardField,
                 at_segments: bool) -> ExactRoutes | None:
    """The continuous game's routes on ``world`` under ``settings``, or None where they do not
    apply (see the module docstring; ``at_segments``: BLUE enters and leaves at the source and
    sink segments, no start or goal pose) or the continuous game's checks fail."""
    env = world.map
    if not (settings.exact_routes and at_segments and isinstance(env, PolygonEnvironment)
            and settings.vehicle_radius == 0 and not settings.max_length_ratio
            and settings.graph_type != 'lattice'):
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
    alpha = rewards.at(cut)
    return ExactRoutes(polylines=polylines, l_R=solved.l_R,
                       value=Fraction(settings.num_ambushes, solved.l_R),
                       proven=settings.num_ambushes <= solved.l_R and bool(np.all(alpha >= 1.0)),
                       red_points=cut, red_rewards=alpha, seconds=time.perf_counter() - started)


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
