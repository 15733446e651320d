"""BLUE's routes in the continuous game: source -> sink paths pairwise more than ``2R`` apart.

Greedy *uppermost paths*, in the spirit of Polishchuk's algorithm and of the paper's grass-fire
picture (Theorem III.1): the first route hugs the upper side of the free space (Top, and the
holes bulging from it); the closed ``2R (1 + SEPARATION_MARGIN)``-neighbourhood of the route is
removed from the free space, and the next route hugs the upper side of what is left, until no
connected piece of the free space joins source to sink any more.

Each route runs along the boundary of the remaining region, so it lies in the closed free
space (it may run along walls and holes). Neighbourhoods are buffer polygons whose boundary
is measured to be at least the separation away from the route (:func:`neighbourhood`
enlarges the buffer until it is: GEOS approximates arcs by chords), so every route is at
least the separation away from all earlier ones; :func:`check_routes` measures it again.

The greedy is not proven here to reach ``l_R`` routes: the result reports how many it found,
and the tests compare the count with ``l_R``. Where GEOS fails (a topology exception) the
construction stops and reports the routes found so far.
"""
from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import shapely
from shapely.geometry import LineString, Point, Polygon
from shapely.errors import GEOSException
from shapely.geometry.polygon import orient

from ..polygon import PolygonEnvironment
from .cut import check_radius, closed_gaps, critical_graph
from .separation import CONTACT_TOLERANCE, crossing_components, gap_barrier

#: Relative margin over ``2R`` kept between BLUE's routes (WSP separation is strict: > 2R).
SEPARATION_MARGIN = 1e-9
#: Segments per quarter circle of the removed neighbourhoods.
QUAD_SEGS = 64


def _on(piece: LineString, xy: np.ndarray) -> np.ndarray:
    """Which of the points ``xy`` (n x 2) lie within CONTACT_TOLERANCE of ``piece``."""
    return shapely.distance(shapely.points(xy), piece) <= CONTACT_TOLERANCE


def upper_chain(env: PolygonEnvironment, region: Polygon) -> LineString | None:
    """The source -> sink arc of ``region``'s outer ring on its Top side, or None.

    Walking the ring clockwise, the arc leaves the source and reaches the sink with no source
    or sink vertex in between; of several such arcs the one leaving the source nearest to its
    Top end is returned.
    """
    xy = np.asarray(orient(region, -1.0).exterior.coords)[:-1]
    ring = [tuple(p) for p in xy]
    n = len(ring)
    on_source = _on(env.boundary_piece(env.source), xy).tolist()
    on_sink = _on(env.boundary_piece(env.sink), xy).tolist()
    source_top = Point(env.top.coords[-1])
    best: tuple[float, list] | None = None
    for i in range(n):
        if not on_source[i] or on_source[(i + 1) % n]:
            continue
        arc = [ring[i]]
        for step in range(1, n):
            j = (i + step) % n
            if on_source[j]:
                break
            arc.append(ring[j])
            if on_sink[j]:
                rank = source_top.distance(Point(ring[i]))
                if best is None or rank < best[0]:
                    best = (rank, arc)
                break
    return LineString(best[1]) if best is not None else None


def uppermost_route(env: PolygonEnvironment, region: shapely.Geometry) -> LineString | None:
    """Upper chain of the crossing component of ``region`` nearest to the source's Top end."""
    source_top = Point(env.top.coords[-1])
    chains = [c for c in (upper_chain(env, p) for p in crossing_components(env, region)) if c]
    return min(chains, key=lambda c: source_top.distance(Point(c.coords[0])), default=None)


def _clears(route: LineString, area: Polygon, within: shapely.Geometry, distance: float) -> float:
    """The least distance from ``route`` (prepared) to ``area``'s boundary inside ``within``,
    or ``inf`` when it is at least ``distance`` (a fast indexed test decides)."""
    inside = area.boundary.intersection(within)
    if inside.is_empty or not shapely.dwithin(route, inside, distance):
        return math.inf
    return float(route.distance(inside))


def _capsules(route: LineString, distance: float, quad_segs: int) -> Polygon:
    """Union of the round buffers of the route's single segments (GEOS buffers two-point lines
    reliably; long, dense lines it may simplify and cut by a few per cent)."""
    xy = np.asarray(route.coords)
    segments = shapely.linestrings(np.stack([xy[:-1], xy[1:]], axis=1))
    return shapely.union_all(shapely.buffer(segments, distance, quad_segs=quad_segs))


def neighbourhood(route: LineString, distance: float, within: shapely.Geometry,
                  quad_segs: int = QUAD_SEGS, max_tries: int = 4) -> Polygon | None:
    """A buffer polygon of ``route`` containing every point of ``within`` closer than
    ``distance`` to it, or None if none could be made.

    Its boundary inside ``within`` is measured to be at least ``distance`` from the route (up
    to a relative 1e-12; arcs outside ``within``, e.g. end caps beyond the source, do not
    count). First try: a mitred, square-capped buffer (exact along straight parts, outside the
    true arcs at joins) intersected with a round buffer enlarged by ``1 / cos(pi / 4q)`` so
    that its chords clear the arcs; it exceeds the true neighbourhood only at arcs, by a
    relative ``1 / cos(pi / 4q) - 1`` (7.5e-5 for q = 64). Chord-sized shortfalls (GEOS spaces
    arc vertices a little unevenly) are made up by growing both buffers; should GEOS cut a
    corner by more (it simplifies long, dense lines), the union of per-segment buffers is used.
    """
    route = LineString(route.coords)        # a copy, prepared for fast dwithin tests
    shapely.prepare(route)
    target = distance * (1.0 - 1e-12)
    chord = 1.0 / math.cos(math.pi / (4 * quad_segs))     # arc vertices out, chords on

    def fast(scale: float) -> Polygon:
        return route.buffer(distance * scale * chord, quad_segs=quad_segs).intersection(
            route.buffer(distance * scale, quad_segs=quad_segs, join_style='mitre',
                         cap_style='square', mitre_limit=100.0))

    def capsules(scale: float) -> Polygon:
        return _capsules(route, distance * scale * chord, quad_segs)

    for build in (fast, capsules):
        scale = 1.0
        for _ in range(max_tries):
            try:
                area = build(scale)
            except GEOSException:
                break
            clearance = _clears(route, area, within, target)
            if clearance >= target:
                return area
            if clearance < 0.999 * distance:    # more than a chord error: try the next build
                break
            scale *= (distance / clearance) * (1.0 + 1e-12)
    return None


def separated_routes(env: PolygonEnvironment, radius: float, max_routes: int,
                     gaps: Sequence[Point] | None = None, margin: float = SEPARATION_MARGIN,
                     quad_segs: int = QUAD_SEGS) -> list[LineString]:
    """Up to ``max_routes`` source -> sink routes pairwise at least ``2R (1 + margin)`` apart,
    ordered from Top to Bottom (see the module docstring). The touching gaps at ``gaps``
    (default: all of ``env``'s, :func:`~.cut.closed_gaps`) are closed."""
    radius = check_radius(radius)
    separation = 2.0 * radius * (1.0 + margin)
    if gaps is None:
        gaps = closed_gaps(critical_graph(env))
    region: shapely.Geometry = env.free_space.difference(shapely.union_all(gap_barrier(gaps))) \
        if gaps else env.free_space
    routes: list[LineString] = []
    while len(routes) < max_routes:
        route = uppermost_route(env, region)
        if route is None:
            break
        routes.append(route)
        area = neighbourhood(route, separation, region, quad_segs)
        if area is None:            # a robustness failure: report the routes found so far
            break
        try:
            region = region.difference(area)
        except GEOSException:
            break
    return routes
