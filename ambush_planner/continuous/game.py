"""The continuous ambush game on a polygonal environment (Section III, Theorem III.2).

RED ambushes a point; BLUE, travelling from the source to the sink in the free space, is
caught when its path comes within distance ``R`` of it (closed discs: distance <= R). The
value (RED's capture probability) is ``1 / l_R`` with ``l_R`` the ambush cardinality of an
ambush-minimal cut (:mod:`ambush_planner.continuous.cut`).

- RED: on each cut segment ``A_i B_i`` with count ``n_i = ceil(|s_i| / 2R)``, the points
  ``C_ik = A_i + (2k - 1) / (2 n_i) (B_i - A_i)``, ``k = 1..n_i``, the midpoints of ``n_i``
  equal sub-segments no longer than ``2R``; each is ambushed with probability ``1 / l_R``.
  (The paper writes ``n_i = floor(|s_i| / 2R) + 1``; that is the same except when ``|s_i|`` is
  an exact multiple ``2R m``, where ``m`` closed discs already cover the segment.)
- BLUE: routes pairwise more than ``2R`` apart (:mod:`ambush_planner.continuous.routes`),
  each taken with probability ``1 / routes_found``. One ambush catches at most one of them,
  so they hold RED to ``1 / routes_found``; with ``l_R`` of them the game is solved.

Both strategies are checked geometrically (:mod:`ambush_planner.continuous.separation`).
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import networkx as nx
from shapely.geometry import LineString, Point

from ..polygon import PolygonEnvironment
from .cut import AmbushCut, ambush_cut, closed_gaps, critical_graph
from .routes import separated_routes
from .separation import (XY, RouteCheck, SeparationReport, check_routes, discs_separate,
                         gap_barrier)


def ambush_points(cut: AmbushCut) -> tuple[XY, ...]:
    """RED's optimal ambush points ``C_ik`` along the cut, Top to Bottom (metres)."""
    points: list[XY] = []
    for segment, n in zip(cut.segments, cut.counts):
        (ax, ay), (bx, by) = segment.coords[0], segment.coords[-1]
        for k in range(1, n + 1):
            t = (2 * k - 1) / (2 * n)
            points.append((ax + t * (bx - ax), ay + t * (by - ay)))
    return tuple(points)


def red_separation(env: PolygonEnvironment, cut: AmbushCut,
                   gaps: Sequence[Point] = ()) -> SeparationReport:
    """Check RED's strategy: the closed discs at :func:`ambush_points`, with the touching gaps
    at ``gaps`` closed (BLUE cannot pass a gap of width <= TOUCH_TOLERANCE), separate the
    source from the sink (see :func:`ambush_planner.continuous.separation.discs_separate`)."""
    return discs_separate(env, ambush_points(cut), cut.radius, gap_barrier(gaps))


@dataclass(frozen=True, eq=False)
class ContinuousGameResult:
    """The solved continuous game (metres, map frame).

    ``value = Fraction(1, l_R)``: the value of the game by Theorem III.2. RED ambushes each of
    ``ambush_points`` with probability ``value``; ``separation_ok`` says the geometric check
    of those discs passed. BLUE takes each of ``blue_routes`` (Top to Bottom) with probability
    ``blue_probability = 1 / routes_found``; ``routes.ok`` says they join source to sink in free
    space, pairwise more than ``2R`` apart (``routes.min_separation``). ``optimal`` holds when
    both checks pass and ``routes_found == l_R``; otherwise the value is only bracketed by
    ``[lower, upper]``.
    """

    env: PolygonEnvironment
    radius: float
    cut: AmbushCut
    ambush_points: tuple[XY, ...]
    separation: SeparationReport
    blue_routes: tuple[LineString, ...]
    routes: RouteCheck

    @property
    def l_R(self) -> int:
        return self.cut.l_R

    @property
    def value(self) -> Fraction:
        return self.cut.value

    @property
    def separation_ok(self) -> bool:
        return self.separation.separated

    @property
    def routes_found(self) -> int:
        return len(self.blue_routes)

    @property
    def blue_probability(self) -> Fraction | None:
        return Fraction(1, self.routes_found) if self.routes_found else None

    @property
    def lower(self) -> Fraction:
        """What RED's discs guarantee: ``1 / l_R`` if they separate, else 0."""
        return self.value if self.separation_ok else Fraction(0)

    @property
    def upper(self) -> Fraction:
        """What BLUE's routes guarantee: ``1 / routes_found`` if they check, else 1."""
        return Fraction(1, self.routes_found) if self.routes_found and self.routes.ok \
            else Fraction(1)

    @property
    def optimal(self) -> bool:
        return self.lower == self.upper


def solve_continuous(env: PolygonEnvironment, radius: float, *, routes: bool = True,
                     graph: nx.Graph | None = None) -> ContinuousGameResult:
    """Solve the continuous ambush game on ``env`` for ambush radius ``radius`` (metres).

    ``routes=False`` skips BLUE's route construction (the slowest part). Raises
    :class:`~ambush_planner.errors.InvalidGameError` for a bad radius and
    :class:`~ambush_planner.errors.NoPathError` when the free space is closed.
    """
    graph = critical_graph(env) if graph is None else graph
    cut = ambush_cut(env, radius, graph)
    gaps = closed_gaps(graph)
    blue = tuple(separated_routes(env, cut.radius, cut.l_R, gaps)) if routes else ()
    return ContinuousGameResult(
        env=env, radius=cut.radius, cut=cut, ambush_points=ambush_points(cut),
        separation=red_separation(env, cut, gaps), blue_routes=blue,
        routes=check_routes(env, blue, cut.radius, gaps))
