"""RED's blocking chains in the game with a point start and goal (metres, map frame).

With a point start ``s`` and goal ``t``, RED may stand anywhere in its region except the open
safe discs of radius ``rho`` around them. If closed discs of radius ``R`` at ``n`` such points
cut every ``s -> t`` path of the free space ``F``, RED choosing one of them uniformly catches
every route with probability at least ``1/n``: ``1/n`` is a lower bound on the game value,
whatever BLUE does. It is the point game's counterpart of ``1/l_R`` (Section III), and exact
where a plan's exposure meets it.

**The chain graph.** Nodes are the obstacles (the outside of ``F``'s outer ring and each of its
holes, cost 0) and candidate ambush points (cost 1): a lattice over RED's region, points on the
safe circles, and the straight chains of Section III between two obstacles (``ceil(d / 2R)``
points evenly along the shortest segment from an edge of one to the other, one edge of that
cost). Two points at most ``2R`` apart are joined (their closed discs meet), a point and an
obstacle along the shortest segment to each edge of its ring the disc reaches (so a disc
meeting an obstacle in two places joins it with both parities). A closed walk of the graph
traces a closed curve covered by the discs and the obstacles: point to point along the
segment between them, point to obstacle along its segment, and inside an obstacle.

**Separation by parity.** Fix a path ``gamma`` from ``s`` to ``t`` inside ``F``. A closed curve
that avoids ``s`` and ``t`` and crosses ``gamma`` an odd number of times separates them (its
winding numbers about them differ). ``gamma`` meets no obstacle, so the parts inside
obstacles never cross it, and the parity of a walk is the sum of its segments' crossings.
The cheapest separating chain is therefore the cheapest walk from
``(o, even)`` to ``(o, odd)`` in the graph's parity double cover, over obstacles ``o``; rings
of points alone (around a safe disc of radius ``rho``, at least :func:`ring_floor` points)
are searched from the safe circles when no chain through an obstacle is that cheap. The curve
avoids ``s`` and ``t``: it lies in the discs, whose centres are ``rho > R`` from them, and in
obstacles. The proof in full: ``docs/exactness.md``.

**Checked.** The chain found is verified on its own
(:func:`~ambush_planner.continuous.separation.discs_separate_points`): ``F``
minus the discs, each a polygon between ``R (1 + DISC_TOLERANCE / 2)`` and
``R (1 + DISC_TOLERANCE)``, leaves ``s`` and ``t`` in different pieces. The lattice makes the
search an upper bound on the least chain, so the result is a proven lower bound ``1/n`` of the
value, not always the greatest one.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
import scipy.sparse as sp
import shapely
from scipy.sparse.csgraph import dijkstra
from scipy.spatial import cKDTree
from shapely.geometry import LineString, MultiPolygon, Point, Polygon

from ..errors import NoPathError
from ..geometry import group_positions
from .cut import ambush_counts, check_radius
from .separation import components, discs_separate_points

XY = tuple[float, float]
#: Lattice step of the candidate points, in units of R (coarser when that would exceed
#: MAX_POINTS points).
SPACING = 0.2
MAX_POINTS = 12_000
#: Points on each safe circle, per radian.
CIRCLE_POINTS_PER_RADIAN = 48
#: Relative slack on the reach tests (points count as joined within ``2R (1 - SLACK)``, a point
#: and an obstacle within ``R (1 - SLACK)``): the verification's discs then surely meet.
SLACK = 1e-9
#: Extra weight of every hop of the search (sparse matrices drop zero weights).
HOP = 1e-6
#: Offset of the lattice from RED's region's corner, in steps (irrational: keeps the points
#: off the grid lines and cell centres of rasterized maps, where crossings would be degenerate).
LATTICE_OFFSET = (math.sqrt(2) - 1, math.sqrt(3) - 1)
#: Where the path gamma crosses each triangle edge, as a fraction of it (irrational, as above).
CROSSING_AT = (math.sqrt(5) - 1) / 2


@dataclass(frozen=True)
class BlockingChain:
    """Ambush points (``centres``, ``(n, 2)``) whose closed discs of radius ``radius`` cut
    every start -> goal path; ``separated`` says the geometric check confirmed it."""

    centres: np.ndarray
    radius: float
    separated: bool

    @property
    def length(self) -> int:
        return int(self.centres.shape[0])

    @property
    def lower_bound(self) -> Fraction:
        """``1/n``: what RED's uniform choice of the chain's points guarantees (0 unchecked)."""
        return Fraction(1, self.length) if self.separated and self.length else Fraction(0)


def blocking_chain(free: Polygon | MultiPolygon, start: XY, goal: XY, radius: float,
                   safe_radius: float, red_region: Polygon | None = None,
                   spacing: float | None = None, max_discs: int | None = None) -> BlockingChain:
    """The cheapest chain of discs of radius ``radius`` found that separates ``start`` from
    ``goal`` in ``free``, with centres in ``red_region`` (default: ``free``'s outer ring and
    what it encloses) at least ``safe_radius`` from both. ``spacing``: the candidate lattice's
    step (m, default ``SPACING * R``). ``max_discs``: only chains of at most that many discs
    are searched (obstacles farther apart than that many diameters are not joined), an empty,
    unseparated chain when there is none. :class:`NoPathError` when no free path joins them.
    """
    radius = check_radius(radius)
    s, t = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
    part = _part_holding(free, s, t)
    region = red_region if red_region is not None else Polygon(part.exterior)
    obstacles = [Polygon(part.exterior)] + [Polygon(ring) for ring in part.interiors]
    gamma = free_path(part, s, t)
    safe = max(float(safe_radius), 0.0)
    points = _candidates(region, s, t, radius, safe, spacing)
    if safe <= radius:              # a disc may hold a terminal: one ambush catches every route
        near = np.flatnonzero(np.linalg.norm(points - s, axis=1) <= radius * (1 - SLACK))
        if near.size:
            return BlockingChain(points[near[:1]], radius, True)
    graph = _ChainGraph(obstacles, points, radius, gamma)
    graph.add_straight_chains(lambda xy: _allowed(xy, region, s, t, safe), max_discs)
    best = graph.cheapest_separating_walk(ring_floor(radius, safe),
                                          _ring_sources(points, s, t, safe, radius), max_discs)
    if best is None:
        return BlockingChain(np.zeros((0, 2)), radius, False)
    centres = np.array(best, dtype=float).reshape(-1, 2)
    return BlockingChain(centres, radius, discs_separate_points(part, centres, radius, s, t))


def free_path(free: Polygon, start: np.ndarray, goal: np.ndarray) -> LineString:
    """A path from ``start`` to ``goal`` inside ``free`` over the triangles of a constrained
    Delaunay triangulation: centroid, a point of the shared edge, next centroid (each piece
    inside one triangle, none along an edge)."""
    triangles = shapely.get_parts(shapely.constrained_delaunay_triangles(free))
    corners = shapely.get_coordinates(shapely.get_exterior_ring(triangles)).reshape(-1, 4, 2)
    corners = corners[:, :3]
    owner = {}
    neighbours: list[list[tuple[int, np.ndarray]]] = [[] for _ in range(len(triangles))]
    for i, tri in enumerate(corners):
        for a, b in ((0, 1), (1, 2), (2, 0)):
            key = tuple(sorted((tuple(tri[a]), tuple(tri[b]))))
            if key in owner:
                j = owner.pop(key)
                middle = tri[a] + CROSSING_AT * (tri[b] - tri[a])
                neighbours[i].append((j, middle))
                neighbours[j].append((i, middle))
            else:
                owner[key] = i
    first = _triangle_at(triangles, start)
    last = _triangle_at(triangles, goal)
    came: dict[int, tuple[int, np.ndarray] | None] = {first: None}
    queue = deque([first])
    while queue and last not in came:
        i = queue.popleft()
        for j, middle in neighbours[i]:
            if j not in came:
                came[j] = (i, middle)
                queue.append(j)
    if last not in came:
        raise NoPathError('no free path joins the start and the goal')
    centroid = corners.mean(axis=1)
    points = [goal, centroid[last]]
    step = came[last]
    while step is not None:
        points += [step[1], centroid[step[0]]]
        step = came[step[0]]
    points.append(start)
    return LineString(points[::-1])


class _ChainGraph:
    """The chain graph (module docstring): obstacles ``0 .. m-1``, points ``m ..``."""

    def __init__(self, obstacles: list[Polygon], points: np.ndarray, radius: float,
                 gamma: LineString) -> None:
        self.obstacles, self.points, self.radius, self.gamma = obstacles, points, radius, gamma
        self.m = len(obstacles)
        self.tails: list[np.ndarray] = []
        self.heads: list[np.ndarray] = []
        self.costs: list[np.ndarray] = []
        self.odd: list[np.ndarray] = []
        self.chains: dict[tuple[int, int, bool], np.ndarray] = {}   # (a, b, odd) -> centres
        self._join_points()
        self._join_obstacles()

    def _add(self, tails: np.ndarray, heads: np.ndarray, costs: np.ndarray,
             odd: np.ndarray) -> None:
        self.tails.append(tails)
        self.heads.append(heads)
        self.costs.append(costs)
        self.odd.append(odd)

    def _join_points(self) -> None:
        tree = cKDTree(self.points)
        pairs = tree.query_pairs(2 * self.radius * (1 - SLACK), output_type='ndarray')
        # a segment no longer than 2R crosses gamma only if both ends are within 2R of it
        near = shapely.dwithin(shapely.points(self.points), self.gamma, 2 * self.radius)
        a, b = self.points[pairs[:, 0]], self.points[pairs[:, 1]]
        maybe = np.flatnonzero(near[pairs[:, 0]] & near[pairs[:, 1]])
        self._add(pairs[:, 0] + self.m, pairs[:, 1] + self.m, np.zeros(len(pairs)),
                  self._odd(a, b, maybe))

    def _join_obstacles(self) -> None:
        """A point and an obstacle its disc reaches, along the shortest segment to each edge of
        the obstacle's ring within ``R``: a disc that meets an obstacle in several places (a
        gap between two arms of it) joins it with both parities. A point inside an obstacle
        joins it at no distance."""
        rings = [np.asarray(o.exterior.coords) for o in self.obstacles]
        starts = np.concatenate([r[:-1] for r in rings])
        ends = np.concatenate([r[1:] for r in rings])
        owner = np.repeat(np.arange(self.m), [len(r) - 1 for r in rings])
        tree = shapely.STRtree(shapely.linestrings(np.stack([starts, ends], axis=1)))
        point, edge = tree.query(shapely.points(self.points), predicate='dwithin',
                                 distance=self.radius * (1 - SLACK))
        xy = self.points[point]
        a, d = starts[edge], ends[edge] - starts[edge]
        along = np.clip(np.einsum('ij,ij->i', xy - a, d)
                        / np.maximum(np.einsum('ij,ij->i', d, d), 1e-300), 0.0, 1.0)
        odd = self._odd(xy, a + along[:, None] * d)
        keys = np.unique(np.stack([point, owner[edge], odd], axis=1), axis=0)
        inside = []
        for k, obstacle in enumerate(self.obstacles):
            held = shapely.contains_xy(obstacle, self.points[:, 0], self.points[:, 1])
            within = np.flatnonzero(~held if k == 0 else held)   # outside the outer ring
            inside.append(np.stack([within, np.full(within.size, k),
                                    np.zeros(within.size, dtype=np.int64)], axis=1))
        keys = np.unique(np.concatenate([keys.reshape(-1, 3)] + inside), axis=0)
        self._add(keys[:, 0] + self.m, keys[:, 1], np.zeros(len(keys)), keys[:, 2] == 1)

    def add_straight_chains(self, allowed, max_discs: int | None = None) -> None:
        """Section III's straight chains between obstacles, along the shortest segment from
        each edge of one obstacle's ring to another obstacle (so every local gap is offered,
        such as both sides of a hole): of those whose points are all ``allowed`` (and, given
        ``max_discs``, no more than that many), the cheapest of each parity per pair (fewest
        discs, then shortest; ties: the first found, obstacle ``i``'s segments towards ``j``
        in sorted order, pairs ``(i, j)`` in order). All pairs' segments are measured at once."""
        shapes = np.array([o.exterior if k == 0 else o for k, o in enumerate(self.obstacles)],
                          dtype=object)
        if max_discs is None:
            near = ~np.eye(self.m, dtype=bool)
        else:
            near = np.zeros((self.m, self.m), dtype=bool)
            i, j = shapely.STRtree(shapes).query(shapes, predicate='dwithin',
                                                 distance=2 * self.radius * max_discs)
            near[i, j] = i != j
        rings = [np.asarray(o.exterior.coords) for o in self.obstacles]
        edges = shapely.linestrings(np.concatenate(
            [np.stack([r[:-1], r[1:]], axis=1) for r in rings]))
        first = np.cumsum([0] + [len(r) - 1 for r in rings])
        tails, heads = np.nonzero(near)                  # the pairs (i, j), in order
        sizes = first[tails + 1] - first[tails]
        pair = np.repeat(np.arange(tails.size), sizes)
        edge = first[tails][pair] + group_positions(sizes)
        ends = shapely.get_coordinates(shapely.shortest_line(edges[edge], shapes[heads[pair]]))
        ends = ends.reshape(-1, 4)
        # Each pair's distinct segments, sorted as np.unique(axis=0) sorts them.
        order = np.lexsort((ends[:, 3], ends[:, 2], ends[:, 1], ends[:, 0], pair))
        ends, pair = ends[order], pair[order]
        distinct = np.ones(pair.size, dtype=bool)
        distinct[1:] = (pair[1:] != pair[:-1]) | np.any(ends[1:] != ends[:-1], axis=1)
        ends, pair = ends[distinct].reshape(-1, 2, 2), pair[distinct]
        p, q = ends[:, 0], ends[:, 1]
        lengths = np.linalg.norm(q - p, axis=1)
        # distinct obstacles of F leave a passage however narrow: one disc at least
        discs = np.maximum(1, ambush_counts(lengths, self.radius))
        found = np.arange(pair.size) if max_discs is None else np.flatnonzero(discs <= max_discs)
        if found.size == 0:
            return
        n = discs[found]
        owner = np.repeat(found, n)
        offsets = np.cumsum(n) - n
        centres = p[owner] + ((group_positions(n) + 0.5) / discs[owner])[:, None] \
            * (q[owner] - p[owner])
        ok = np.logical_and.reduceat(allowed(centres), offsets)
        found, offsets = found[ok], offsets[ok]
        if found.size == 0:
            return
        odd = self._odd(p[found], q[found])
        a, b = np.minimum(tails[pair[found]], heads[pair[found]]), \
            np.maximum(tails[pair[found]], heads[pair[found]])
        key = (a * self.m + b) * 2 + odd
        # The cheapest of each key; the keys in the order their first chain was found.
        cheapest = np.lexsort((found, lengths[found], discs[found], key))
        heads_of_keys = cheapest[np.r_[True, key[cheapest][1:] != key[cheapest][:-1]]]
        _, earliest = np.unique(key, return_index=True)      # heads_of_keys: by key too
        for c in heads_of_keys[np.argsort(earliest, kind='stable')]:
            i, j, flip, count = int(a[c]), int(b[c]), bool(odd[c]), int(discs[found[c]])
            self.chains[(i, j, flip)] = self.chains[(j, i, flip)] = \
                centres[offsets[c]:offsets[c] + count]
            self._add(np.array([i]), np.array([j]), np.array([float(count)]), np.array([flip]))

    def _odd(self, a: np.ndarray, b: np.ndarray, maybe: np.ndarray | None = None
             ) -> np.ndarray:
        """Whether each segment ``a -> b`` crosses ``gamma`` an odd number of times
        (``maybe``: the indices of those that may cross; default: measured)."""
        odd = np.zeros(len(a), dtype=bool)
        if len(a) == 0:
            return odd
        idx = maybe if maybe is not None else np.flatnonzero(shapely.dwithin(
            shapely.points(a), self.gamma, np.linalg.norm(b - a, axis=1) + 1e-12))
        if idx.size == 0:
            return odd
        g = np.asarray(self.gamma.coords)
        lines = shapely.linestrings(np.stack([a[idx], b[idx]], axis=1))
        pieces = shapely.linestrings(np.stack([g[:-1], g[1:]], axis=1))
        tree = shapely.STRtree(pieces)
        hit_line, hit_piece = tree.query(lines, predicate='intersects')
        if hit_line.size:
            crossings = _proper_crossings(a[idx][hit_line], b[idx][hit_line],
                                          g[:-1][hit_piece], g[1:][hit_piece])
            counts = np.bincount(hit_line, weights=crossings, minlength=idx.size)
            odd[idx] = counts.astype(np.int64) % 2 == 1
        return odd

    def cheapest_separating_walk(self, ring_floor: int, ring_sources: np.ndarray,
                                 max_discs: int | None = None) -> list | None:
        """The centres of the cheapest odd closed walk (module docstring), or None: from the
        obstacles, and also from the points ``ring_sources`` unless it costs ``ring_floor``
        at most; given ``max_discs``, of at most that many discs."""
        tails, heads = np.concatenate(self.tails), np.concatenate(self.heads)
        extra, odd = np.concatenate(self.costs), np.concatenate(self.odd)
        n = self.m + len(self.points)
        node_cost = np.r_[np.zeros(self.m), np.ones(len(self.points))]
        # both directions; entering a node pays its cost, a straight chain its points
        u, v = np.r_[tails, heads], np.r_[heads, tails]
        weight = node_cost[v] + np.r_[extra, extra]
        flip = np.r_[odd, odd]
        rows = np.r_[u, u + n]
        cols = np.r_[np.where(flip, v + n, v), np.where(flip, v, v + n)]
        # a sparse matrix drops zero weights: every hop pays HOP more, rounded away at the end;
        # no entry repeats (point pairs, point-obstacle-parity triples and obstacle pairs are
        # each listed once), so CSR adds nothing up
        graph = sp.csr_matrix((np.r_[weight, weight] + HOP, (rows, cols)), shape=(2 * n, 2 * n))
        limit = np.inf if max_discs is None else max_discs + 0.5
        best = _best_return(graph, np.arange(self.m), n, None, limit)
        if (best is None or round(best[0]) > ring_floor) and ring_floor <= limit:
            best = _best_return(graph, ring_sources + self.m, n, best, limit)
        if best is None:
            return None
        _, first, pred = best
        walk = [first + n]
        while walk[-1] != first:
            walk.append(int(pred[walk[-1]]))
            if walk[-1] < 0:
                return None
        centres: dict[tuple, None] = {}
        walk.reverse()
        for x, y in zip(walk[:-1], walk[1:]):
            a, b = x % n, y % n
            if b >= self.m:
                centres[tuple(self.points[b - self.m])] = None
            elif a < self.m:
                chain = self.chains.get((a, b, (x >= n) != (y >= n)), ())
                centres.update(dict.fromkeys(map(tuple, chain)))
        return list(centres)


def ring_floor(radius: float, safe_radius: float) -> int:
    """Least number of discs of radius ``radius`` in a closed ring around a point whose
    centres keep ``safe_radius`` from it: a pair of neighbours (at most ``2R`` apart) spans
    at most ``2 asin(R / rho)`` of the turn about it."""
    if safe_radius <= radius:
        return 1
    return math.ceil(math.pi / math.asin(radius / safe_radius) * (1 - 1e-12))


def _ring_sources(points: np.ndarray, s: np.ndarray, t: np.ndarray, safe: float,
                  radius: float) -> np.ndarray:
    """Indices of points next to the safe circles, where a ring around a safe disc starts."""
    out = []
    for centre in (s, t):
        near = np.flatnonzero(np.linalg.norm(points - centre, axis=1) <= safe + 0.25 * radius)
        out.append(near[:: max(1, near.size // 24)])
    return np.concatenate(out)


def _proper_crossings(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray
                      ) -> np.ndarray:
    """1 where segment ``ab`` crosses segment ``cd``, counting a crossing at ``c`` but not at
    ``d`` (so a path's shared vertices count once), else 0."""
    def cross(o, p, q):
        return (p[:, 0] - o[:, 0]) * (q[:, 1] - o[:, 1]) - (p[:, 1] - o[:, 1]) * (q[:, 0] - o[:, 0])
    side_c, side_d = cross(a, b, c), cross(a, b, d)
    side_a, side_b = cross(c, d, a), cross(c, d, b)
    # a vertex of the path on the line of ab counts on the positive side, from both pieces
    return (((side_c >= 0) != (side_d >= 0)) & ((side_a > 0) != (side_b > 0))).astype(float)


def _best_return(graph: sp.csr_matrix, sources: np.ndarray, n: int,
                 best: tuple | None, limit: float = np.inf) -> tuple | None:
    """``(cost, source, predecessors)`` of the cheapest walk from some ``(o, even)`` to
    ``(o, odd)``, ``o`` in ``sources``, costing at most ``limit``, if cheaper than ``best``."""
    if len(sources) == 0:
        return best
    dist, pred = dijkstra(graph, indices=sources, return_predecessors=True, limit=limit)
    for row, o in enumerate(sources):
        d = dist[row, o + n]
        if np.isfinite(d) and (best is None or d < best[0]):
            best = (float(d), int(o), pred[row])
    return best


def _part_holding(free: Polygon | MultiPolygon, s: np.ndarray, t: np.ndarray) -> Polygon:
    """The piece of ``free`` holding both points; :class:`NoPathError` if there is none."""
    for part in components(free):
        if part.intersects(Point(s)):
            if part.intersects(Point(t)):
                return part
            break
    raise NoPathError('the start and the goal are not in one piece of the free space')


def _triangle_at(triangles: np.ndarray, xy: np.ndarray) -> int:
    hits = np.flatnonzero(shapely.intersects(triangles, Point(xy)))
    if hits.size == 0:
        raise NoPathError(f'({xy[0]:g}, {xy[1]:g}) is not in the free space')
    return int(hits[0])


def _allowed(xy: np.ndarray, region: Polygon, s: np.ndarray, t: np.ndarray,
             safe: float) -> np.ndarray:
    """Where RED may stand: in ``region``, at least ``safe`` from ``s`` and ``t``."""
    xy = np.asarray(xy, dtype=float).reshape(-1, 2)
    return shapely.intersects_xy(region, xy[:, 0], xy[:, 1]) \
        & (np.linalg.norm(xy - s, axis=1) >= safe) & (np.linalg.norm(xy - t, axis=1) >= safe)


def _candidates(region: Polygon, s: np.ndarray, t: np.ndarray, radius: float, safe: float,
                spacing: float | None) -> np.ndarray:
    """The lattice over ``region`` and points on the safe circles, where RED may stand."""
    x0, y0, x1, y1 = region.bounds
    step = spacing if spacing is not None else SPACING * radius
    step = max(step, math.sqrt((x1 - x0) * (y1 - y0) / MAX_POINTS))
    xs = x0 + (LATTICE_OFFSET[0] + np.arange(math.ceil((x1 - x0) / step))) * step
    ys = y0 + (LATTICE_OFFSET[1] + np.arange(math.ceil((y1 - y0) / step))) * step
    grid = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)
    circles = []
    if safe > 0:
        count = math.ceil(2 * math.pi * CIRCLE_POINTS_PER_RADIAN)
        angle = (np.arange(count) + 0.5) * 2 * math.pi / count
        ring = np.stack([np.cos(angle), np.sin(angle)], axis=1) * safe * (1 + SLACK)
        circles = [s + ring, t + ring]
    points = np.vstack([grid] + circles)
    return points[_allowed(points, region, s, t, safe)]
