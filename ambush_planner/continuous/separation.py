"""Geometric checks of the continuous game's strategies (metres, map frame).

- :func:`discs_separate` checks RED's side: the closed discs of radius ``R`` around the ambush
  points cut every source -> sink path of the free space; :func:`discs_separate_points` the
  same between a point start and goal (:mod:`.chains`).
- :func:`check_routes` checks BLUE's side: routes joining source to sink inside the free space,
  pairwise more than ``2R`` apart (so one ambush can catch at most one of them).

Discs are polygons. :func:`disc` returns a regular polygon inscribed in the circle of radius
``R (1 + DISC_TOLERANCE)`` that contains the disc of radius ``R (1 + DISC_TOLERANCE / 2)``.
A separation found with these polygons is therefore a proof that closed discs of radius
``R (1 + DISC_TOLERANCE)`` separate (exact up to floating point), and it still succeeds when
neighbouring discs of radius ``R`` merely touch (segments that are exact multiples of ``2R``).
"""
from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import LineString, Point, Polygon
from shapely.ops import unary_union

from ..polygon import ON_BOUNDARY_TOLERANCE, PolygonEnvironment
from .cut import TOUCH_TOLERANCE

#: Relative enlargement of RED's discs in :func:`discs_separate` (see the module docstring).
DISC_TOLERANCE = 1e-6
#: Distance (metres) within which a point counts as lying on the source or sink, measured to
#: the exact piece of the boundary ring they cover (``PolygonEnvironment.boundary_piece``).
CONTACT_TOLERANCE = 1e-9
#: Distance (metres) within which BLUE's routes count as starting on the source (as given in
#: the map, up to ON_BOUNDARY_TOLERANCE off the ring), ending on the sink, staying in free space.
ROUTE_TOLERANCE = 2 * ON_BOUNDARY_TOLERANCE

XY = tuple[float, float]


def disc(center: XY, radius: float, tolerance: float = DISC_TOLERANCE) -> Polygon:
    """Polygon P with disc(R (1 + tolerance / 2)) <= P <= disc(R (1 + tolerance))."""
    outer = radius * (1.0 + tolerance)
    half_step = math.acos((1.0 + tolerance / 2) / (1.0 + tolerance))   # cos(pi/N) >= ratio
    quad_segs = max(8, math.ceil(math.pi / half_step / 4))
    return Point(center).buffer(outer, quad_segs=quad_segs)


def gap_barrier(gaps: Sequence[Point]) -> list[Polygon]:
    """Discs of radius TOUCH_TOLERANCE closing the touching gaps at ``gaps`` (midpoints from
    :func:`~ambush_planner.continuous.cut.closed_gaps`)."""
    return [g.buffer(TOUCH_TOLERANCE, quad_segs=4) for g in gaps]


def components(geometry: shapely.Geometry) -> list[Polygon]:
    """The polygons of a Polygon / MultiPolygon / GeometryCollection (empty ones dropped)."""
    parts = getattr(geometry, 'geoms', [geometry])
    return [p for p in parts if isinstance(p, Polygon) and not p.is_empty]


def touches(region: Polygon, piece: LineString) -> bool:
    """Whether ``region``'s boundary runs along ``piece`` (of the boundary ring) over more than
    a point: a contact longer than ``4 CONTACT_TOLERANCE`` within ``CONTACT_TOLERANCE``."""
    contact = region.boundary.intersection(piece.buffer(CONTACT_TOLERANCE))
    return contact.length > 4 * CONTACT_TOLERANCE


def crossing_components(env: PolygonEnvironment, region: shapely.Geometry) -> list[Polygon]:
    """The connected components of ``region`` touching both the source and the sink."""
    source, sink = env.boundary_piece(env.source), env.boundary_piece(env.sink)
    return [c for c in components(region) if touches(c, source) and touches(c, sink)]


@dataclass(frozen=True)
class SeparationReport:
    """Outcome of :func:`discs_separate`: ``crossing`` components of the free space minus the
    discs still join source to sink (``separated`` iff there are none)."""

    separated: bool
    num_components: int
    crossing: int


def discs_separate(env: PolygonEnvironment, centers: Sequence[XY], radius: float,
                   barriers: Iterable[shapely.Geometry] = (),
                   tolerance: float = DISC_TOLERANCE) -> SeparationReport:
    """Whether discs of radius ``radius`` at ``centers`` (plus ``barriers``, e.g. tiny discs
    closing touching gaps) separate source from sink in ``env``'s free space.

    Holes are not free space, so a cut's holes belong to the barrier without being listed.
    """
    blocked = unary_union([disc(c, radius, tolerance) for c in centers] + list(barriers))
    rest = env.free_space.difference(blocked) if not blocked.is_empty else env.free_space
    crossing = crossing_components(env, rest)
    return SeparationReport(separated=not crossing, num_components=len(components(rest)),
                            crossing=len(crossing))


def discs_separate_points(free: Polygon, centres: np.ndarray, radius: float, start: np.ndarray,
                          goal: np.ndarray, tolerance: float = DISC_TOLERANCE) -> bool:
    """RED's check with a point start and goal: whether ``free`` minus closed discs of radius
    ``radius (1 + tolerance)`` at ``centres`` leaves ``start`` and ``goal`` in different pieces
    (both outside the discs)."""
    blocked = shapely.union_all([disc(tuple(c), radius, tolerance) for c in centres])
    if blocked.intersects(Point(start)) or blocked.intersects(Point(goal)):
        return False
    for piece in components(free.difference(blocked)):
        if piece.intersects(Point(start)):
            return not piece.intersects(Point(goal))
    return False


@dataclass(frozen=True)
class RouteCheck:
    """Outcome of :func:`check_routes`.

    ``valid[i]``: route ``i`` starts on the source, ends on the sink and stays in the free space
    (within :data:`ROUTE_TOLERANCE`), away from the closed touching gaps (farther than
    ``TOUCH_TOLERANCE / 2`` from their midpoints); ``min_separation``: the least distance between two
    routes (metres; ``inf`` for fewer than two); ``ok``: all valid and ``min_separation > 2R``.
    """

    valid: tuple[bool, ...]
    min_separation: float
    ok: bool


def min_separation(routes: Sequence[LineString]) -> float:
    """The least distance between two of ``routes`` (exact; ``inf`` for fewer than two).

    Measures neighbours in the list, then only the other pairs that come closer (a fast,
    indexed ``dwithin`` test), so routes listed Top to Bottom cost about one distance each.
    """
    prepared = [LineString(r.coords) for r in routes]
    shapely.prepare(prepared)
    best = min((prepared[i].distance(prepared[i + 1]) for i in range(len(routes) - 1)),
               default=math.inf)
    for i in range(len(routes)):
        for j in range(i + 2, len(routes)):
            if shapely.dwithin(prepared[i], prepared[j], best):
                best = min(best, prepared[i].distance(prepared[j]))
    return float(best)


class RouteSpace:
    """Where BLUE's routes may run: the closed free space of ``env`` (grown by ``tolerance``
    m: routes run along walls and holes), farther than ``TOUCH_TOLERANCE / 2`` from the
    closed touching gaps at ``gaps``."""

    def __init__(self, env: PolygonEnvironment, gaps: Sequence[Point] = (),
                 tolerance: float = ROUTE_TOLERANCE) -> None:
        self._free = env.free_space.buffer(tolerance)
        shapely.prepare(self._free)
        self._gaps = shapely.multipoints([(g.x, g.y) for g in gaps]) if gaps else None

    def holds(self, lines: np.ndarray) -> np.ndarray:
        """Whether each of ``lines`` (shapely geometries) lies where a route may run."""
        inside = shapely.covers(self._free, lines)
        if self._gaps is not None:
            inside &= ~shapely.dwithin(lines, self._gaps, TOUCH_TOLERANCE / 2)
        return inside

    def segments_free(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Whether each segment ``a[i] -> b[i]`` (m) lies where a route may run."""
        a, b = np.reshape(a, (-1, 2)), np.reshape(b, (-1, 2))
        return self.holds(shapely.linestrings(np.stack([a, b], axis=1)))


def check_routes(env: PolygonEnvironment, routes: Sequence[LineString], radius: float,
                 gaps: Sequence[Point] = ()) -> RouteCheck:
    """Check BLUE's routes: each joins source to sink in free space without passing a closed
    gap (midpoints ``gaps``); pairwise more than ``2 radius`` apart."""
    inside = RouteSpace(env, gaps).holds(np.array(routes, dtype=object)) if routes else ()
    valid = tuple(
        len(r.coords) >= 2
        and env.source.distance(Point(r.coords[0])) <= ROUTE_TOLERANCE
        and env.sink.distance(Point(r.coords[-1])) <= ROUTE_TOLERANCE
        and bool(held)
        for r, held in zip(routes, inside))
    separation = min_separation(routes)
    return RouteCheck(valid=valid, min_separation=float(separation),
                      ok=all(valid) and separation > 2 * radius)
