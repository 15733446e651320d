"""BLUE's routes between a point start and goal: Section III's greedy, apart through RED's region.

RED may not stand within the safe radius ``rho`` of the start ``s`` or the goal ``t``, so two
routes conflict only where one ambush point ``p`` of RED's region ``A`` (the map outside the
safe discs) comes within ``R`` of both. The points a route ``r`` conflicts with form its
*reach* ``N(r) = {q : |q - p| <= R for some p in A with dist(p, r) <= R}``: the ``R``-buffer of
``A``'s part of ``r``'s ``R``-buffer. Far from the terminals that is the ``2R``-neighbourhood
of Section III; it never comes within ``rho - R`` of ``s`` or ``t``, so routes may meet there.

The construction is Section III's greedy of uppermost paths with reaches in place of the
``2R``-neighbourhoods: on the environment ``E`` = the free space minus the *terminal discs* of
radius ``(rho - R) / 2`` around ``s`` and ``t`` (entered where ``E`` meets the start's, left
where it meets the goal's), the first route hugs Top; each route is joined to ``s`` and ``t``
by legs inside the terminal discs (which no reach enters; a leg bending round an obstacle
there must stay out of the earlier routes' reaches too); its reach (grown by
:data:`BUILD_MARGIN` against the buffers' chords) is removed, and the next route hugs the upper
side of what is left, until nothing joins the terminal discs. So no ambush catches two routes.

The greedy needs each terminal disc on ``E``'s outer ring. A disc that does not meet the
map's outer walls (a start in the middle of a street, in a square) is joined to them by a
:func:`slit`: a thin strip cut from the free space along the ray from its terminal directly
away from the other one, through obstacles and across whatever free space lies behind. Routes
cannot cross the slit, so fewer may fit where the best routes would (they rarely leave a
terminal backwards; the plan tries slits turned off that ray too); the routes found are valid
either way. The plan measures them with the
exposure evaluator, and they are optimal when that exposure meets RED's blocking chain
(:mod:`.chains`). Metres, map frame.
"""
from __future__ import annotations

import math

import numpy as np
import shapely
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra
from shapely.errors import GEOSException
from shapely.geometry import LineString, MultiLineString, MultiPolygon, Point, Polygon

from ..errors import AmbushPlannerError
from ..polygon import PolygonEnvironment
from .cut import closed_gaps, critical_graph
from .routes import QUAD_SEGS, uppermost_route
from .separation import components, gap_barrier

#: Segments per quarter circle of the reaches' buffers.
REACH_QUAD_SEGS = 16
#: How far inside its true arcs a buffer of ``q`` segments per quarter circle may run,
#: relative to its radius: GEOS puts the vertices on the arc and cuts it by chords.
CHORD_ERROR = 1.0 / math.cos(math.pi / (4 * REACH_QUAD_SEGS)) - 1.0
#: Relative growth of the reaches' buffers over ``R`` (:func:`reach`): the polygon holds the
#: true reach for ``R (1 + 1e-3)``, so a route that avoids it is clearly out of the true one
#: (the evaluator need not settle a tie).
REACH_MARGIN = CHORD_ERROR + 1e-3
#: The construction removes reaches that hold the true ones for ``R (1 + REACH_MARGIN +
#: 1e-3)``, beyond everything :func:`reach` draws: each route stays clear of the others'
#: reaches as drawn, which smoothing keeps so.
BUILD_MARGIN = REACH_MARGIN + CHORD_ERROR + 1e-3
#: Tolerance (x R) to which RED's part of a route's buffer is simplified before it is buffered
#: again, that buffer grown by as much: a simplified outline lies within it of the original,
#: so the reach drawn still holds the true one; GEOS buffers outlines with many short,
#: nearly collinear edges (arcs of earlier reaches that a route follows) slowly, up to
#: seconds, and fast once they are simplified.
REACH_SIMPLIFY = 1e-3
#: Distance (m) within which an edge of ``E``'s outer ring counts as lying on a terminal disc.
ON_CIRCLE_TOLERANCE = 1e-7
#: A terminal disc keeps to this fraction of its centre's distance from the nearest hole: a
#: hole crossing it would put part of the source or sink on the hole, where no straight leg
#: reaches.
TERMINAL_SHRINK = 0.9
#: Width (x R) of the slit that joins a terminal disc inside the free space to its outer ring.
SLIT_WIDTH = 1e-3
#: Most reflex corners a leg's shortest path is searched over (the search is quadratic).
MAX_LEG_CORNERS = 400


def point_routes(free: Polygon | MultiPolygon, start: tuple[float, float],
                 goal: tuple[float, float], radius: float, safe_radius: float,
                 red_region: Polygon, max_routes: int, mirrored: bool = False,
                 turn: float = 0.0) -> list[np.ndarray]:
    """Up to ``max_routes`` routes (``(N, 2)`` polylines, ``start`` -> ``goal``, Top first)
    built as the module docstring says inside ``free``, RED standing in ``red_region`` outside
    the safe discs of ``safe_radius``; ``[]`` where the construction does not apply.
    ``mirrored``: the greedy runs from Bottom instead (on the map mirrored in ``y = 0``, the
    routes mirrored back), which may fit more routes where obstacles make the two sides
    differ. ``turn`` (rad, counter-clockwise, in the frame the greedy runs in): the slits'
    turn from directly away from the other terminal."""
    if mirrored:
        flip = np.array([1.0, -1.0])
        lines = point_routes(_mirror(free), tuple(np.asarray(start) * flip),
                             tuple(np.asarray(goal) * flip), radius, safe_radius,
                             _mirror(red_region), max_routes, turn=turn)
        return [line * flip for line in lines]
    s, t = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
    env = terminal_environment(free, s, t, radius, safe_radius, turn)
    if env is None:
        return []
    holder = shapely.buffer(free, ON_CIRCLE_TOLERANCE)
    shapely.prepare(holder)
    try:
        red = red_outside(red_region, s, t, safe_radius)
        gaps = closed_gaps(critical_graph(env))
        region: shapely.Geometry = env.free_space.difference(
            shapely.union_all(gap_barrier(gaps))) if gaps else env.free_space
        lines: list[np.ndarray] = []
        taken: list[shapely.Geometry] = []       # the routes' reaches so far
        while len(lines) < max_routes:
            route = uppermost_route(env, region)
            if route is None:
                break
            xy = np.asarray(route.coords)
            first, last = leg(holder, s, xy[0]), leg(holder, xy[-1], t)
            # A leg round an obstacle may leave its terminal disc: it must stay out of the
            # other routes' reaches as the route does.
            if first is None or last is None or (taken and shapely.intersects(
                    shapely.union_all(taken), MultiLineString([first, last]))):
                break
            lines.append(np.vstack([first[:-1], xy, last[1:]]))
            taken.append(reach(lines[-1], radius, red, BUILD_MARGIN))
            region = region.difference(taken[-1])
    except (AmbushPlannerError, GEOSException):
        return []
    return lines


def _mirror(geometry: shapely.Geometry) -> shapely.Geometry:
    """``geometry`` mirrored in the line ``y = 0``."""
    return shapely.transform(geometry, lambda xy: xy * [1.0, -1.0])


def red_outside(red_region: Polygon, start: np.ndarray, goal: np.ndarray,
                safe_radius: float) -> shapely.Geometry:
    """Where RED may stand: ``red_region`` outside the safe discs (each a polygon inscribed in
    its circle, so a little more is kept than RED has)."""
    safe = shapely.union_all([Point(p).buffer(safe_radius, quad_segs=QUAD_SEGS)
                              for p in (start, goal)])
    return shapely.difference(red_region, safe)


def reach(line: np.ndarray, radius: float, red: shapely.Geometry,
          margin: float = REACH_MARGIN) -> shapely.Geometry:
    """A polygon holding the reach of route ``line`` (``(N, 2)``, m) with RED in ``red``: the
    points an ambush that catches the route also catches (the module docstring), its buffers
    grown by the relative ``margin``."""
    grow, simplify = radius * (1.0 + margin), radius * REACH_SIMPLIFY
    caught = shapely.intersection(LineString(line).buffer(grow, quad_segs=REACH_QUAD_SEGS), red)
    return shapely.simplify(caught, simplify).buffer(grow + simplify, quad_segs=REACH_QUAD_SEGS)


def leg(free: Polygon, a: np.ndarray, b: np.ndarray) -> np.ndarray | None:
    """The shortest path from ``a`` to ``b`` inside ``free`` within ``|a - b|`` of the nearer
    end (``(N, 2)``, ``a`` first), or None if there is none or it would bend at more than
    :data:`MAX_LEG_CORNERS` candidate corners: the straight segment where it is free, else a
    shortest path over the free space's reflex corners there."""
    if free.covers(LineString([a, b])):
        return np.array([a, b])
    span = float(np.linalg.norm(b - a))
    local = shapely.intersection(free, shapely.union_all([Point(a).buffer(span, quad_segs=8),
                                                          Point(b).buffer(span, quad_segs=8)]))
    corners = _reflex_corners(local)
    if len(corners) > MAX_LEG_CORNERS:
        return None
    shapely.prepare(local)
    nodes = np.vstack([a, b, corners])
    i, j = np.triu_indices(len(nodes), k=1)
    seen = shapely.covers(local, shapely.linestrings(np.stack([nodes[i], nodes[j]], axis=1)))
    lengths = np.linalg.norm(nodes[i[seen]] - nodes[j[seen]], axis=1)
    graph = coo_matrix((lengths, (i[seen], j[seen])), shape=(len(nodes),) * 2)
    dist, previous = dijkstra(graph, directed=False, indices=0, return_predecessors=True)
    if not np.isfinite(dist[1]):
        return None
    path = [1]
    while path[-1] != 0:
        path.append(int(previous[path[-1]]))
    return nodes[path[::-1]]


def _reflex_corners(region: shapely.Geometry) -> np.ndarray:
    """The vertices of ``region``'s rings where the free space turns more than 180 degrees
    (where shortest paths bend), ``(n, 2)``."""
    corners = [np.zeros((0, 2))]
    for part in components(shapely.orient_polygons(region)):
        for ring in [part.exterior, *part.interiors]:
            xy = np.asarray(ring.coords)[:-1]
            before, after = xy - np.roll(xy, 1, axis=0), np.roll(xy, -1, axis=0) - xy
            turn = before[:, 0] * after[:, 1] - before[:, 1] * after[:, 0]
            corners.append(xy[turn < 0])     # free space on the left: a right turn is reflex
    return np.vstack(corners)


def terminal_radius(radius: float, safe_radius: float) -> float:
    """``(rho - R) / 2`` (m): the terminal discs' radius, where no reach comes."""
    return (safe_radius - radius) / 2


def terminal_environment(free: Polygon | MultiPolygon, start: np.ndarray, goal: np.ndarray,
                         radius: float, safe_radius: float, turn: float = 0.0
                         ) -> PolygonEnvironment | None:
    """The environment ``E`` of the module docstring: the piece of ``free`` minus the terminal
    discs (and the slits of those that do not meet its outer ring, turned by ``turn`` rad)
    whose outer ring runs along one stretch of each disc's circle, those stretches its source
    (start side) and sink; None if no piece does, or the safe radius is not larger than
    ``radius``, or the terminal discs overlap."""
    s, t = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
    terminals = _terminal_discs(free, s, t, radius, safe_radius)
    if terminals is None:
        return None
    discs, inside = terminals
    cuts = discs + [slit(free, p, q, SLIT_WIDTH * radius, turn)
                    for p, q, cut in ((s, t, inside[0]), (t, s, inside[1])) if cut]
    rest = shapely.difference(free, shapely.union_all(cuts))
    for piece in components(rest):
        arcs = [_arc(piece, d) for d in discs]
        if arcs[0] is not None and arcs[1] is not None:
            try:
                return PolygonEnvironment(boundary=Polygon(piece.exterior),
                                          holes=tuple(Polygon(r) for r in piece.interiors),
                                          source=arcs[0], sink=arcs[1])
            except (AmbushPlannerError, GEOSException):
                return None
    return None


def slit_terminals(free: Polygon | MultiPolygon, start: np.ndarray, goal: np.ndarray,
                   radius: float, safe_radius: float) -> bool:
    """Whether :func:`terminal_environment` slits a terminal disc (one meets no outer wall)."""
    terminals = _terminal_discs(free, np.asarray(start, dtype=float),
                                np.asarray(goal, dtype=float), radius, safe_radius)
    return terminals is not None and any(terminals[1])


def _terminal_discs(free: Polygon | MultiPolygon, s: np.ndarray, t: np.ndarray, radius: float,
                    safe_radius: float) -> tuple[list[Polygon], list[bool]] | None:
    """The terminal discs around ``s`` and ``t`` (shrunk near holes) and whether each lies
    inside ``free`` (meets no outer ring); None where there are none (the safe radius no
    larger than ``radius``) or they overlap."""
    terminal = terminal_radius(radius, safe_radius)
    if terminal <= 0 or np.linalg.norm(s - t) <= 2 * terminal:
        return None
    holes = np.array([ring for part in components(free) for ring in part.interiors],
                     dtype=object)
    discs = []
    for p in (s, t):
        clear = float(shapely.distance(holes, Point(p)).min()) if holes.size else np.inf
        discs.append(Point(p).buffer(min(terminal, TERMINAL_SHRINK * clear),
                                     quad_segs=QUAD_SEGS))
    outer = shapely.union_all([part.exterior for part in components(free)])
    return discs, [not disc.intersects(outer) for disc in discs]


def slit(free: shapely.Geometry, centre: np.ndarray, away_from: np.ndarray,
         width: float, turn: float = 0.0) -> Polygon:
    """A strip ``width`` (m) wide along the ray from ``centre`` directly away from
    ``away_from`` (turned ``turn`` rad counter-clockwise), beyond ``free``'s bounds: cut from
    the free space, it joins a terminal disc inside it to the outer ring. Routes cannot cross
    it; leaving the disc away from the other terminal, few need to."""
    minx, miny, maxx, maxy = free.bounds
    away = (centre - away_from) / np.linalg.norm(centre - away_from)
    c, s = math.cos(turn), math.sin(turn)
    direction = np.array([c * away[0] - s * away[1], s * away[0] + c * away[1]])
    end = centre + 2.0 * math.hypot(maxx - minx, maxy - miny) * direction
    return LineString([centre, end]).buffer(width / 2, cap_style='flat')


def _arc(piece: Polygon, disc: Polygon) -> LineString | None:
    """The stretch of ``piece``'s outer ring along ``disc``'s circle, in ring order: from
    the first to the last of its edges on the circle, across the obstacles that cross the
    circle in between (the complement of the longest run of edges off it); None when no edge,
    or every edge, is on it."""
    ring = np.asarray(piece.exterior.coords)[:-1]
    n = len(ring)
    middles = (ring + np.roll(ring, -1, axis=0)) / 2
    on = shapely.distance(shapely.points(middles), disc.exterior) <= ON_CIRCLE_TOLERANCE
    if not on.any() or on.all():
        return None
    off_starts = np.flatnonzero(~on & np.roll(on, 1))     # edge i off, edge i - 1 on
    lengths = [int(np.argmax(np.roll(on, -int(i)))) for i in off_starts]
    gap = int(np.argmax(lengths))
    first = (int(off_starts[gap]) + lengths[gap]) % n      # the first edge on the circle
    count = n - lengths[gap]                               # edges from it to the last on it
    return LineString([ring[(first + k) % n] for k in range(count + 1)])
