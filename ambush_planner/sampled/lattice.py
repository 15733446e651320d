"""The maneuver lattice: BLUE drives only forward motion primitives of a vehicle whose turning
radius is at least M, so every route has curvature at most 1/M by construction.

A state is a free lattice point with one of eight headings (:mod:`.maneuvers`). The lattice
step is the graph spacing adjusted (to the nearest ``M / (n (1 + sqrt 2))``) so that every
45-degree turn is an arc of radius exactly M. A primitive is kept when its whole swept
polyline is free (obstacles inflated by the vehicle radius); each of its segments becomes an
arc of the game through vertices of its own, so the capture rule, the routes and the solvers
see a game graph like any other (:class:`~ambush_planner.sampled.terminals.GameGraph`, road
graph kind ``'lattice'``).

Terminals:

- a start pose without a heading joins every state within ``2 M`` plus one step by the
  circular arc that leaves the start and arrives at the state along its heading, when that arc
  turns by less than 90 degrees with radius at least M and is free; a goal pose likewise, by
  the arc leaving the state along its heading; start and goal within that distance are joined
  by a straight when free;
- a start pose with a heading (the direction the vehicle faces) joins each of those states by
  the shortest free Dubins path (turn of radius M, straight, turn of radius M) from the pose
  to the state, so that the route leaves along the heading;
- a source segment (polygon maps) enters a state along its heading: the straight leg, at
  most two steps long, from the segment to the state; a sink segment is left the same way.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree
from shapely.geometry import LineString

from ..builders import RoadGraph, canonical_edges
from ..builders.graph import MAX_VERTICES
from ..errors import InvalidSettingsError, NoPathError
from ..geometry import lattice, lattice_shape
from .maneuvers import (HEADING_STEP, NUM_HEADINGS, TURN_FACTOR, arc_points, dubins_paths,
                        heading_vector, motion_primitives, tangent_arc, turn_steps)
from .terminals import LEG_END_MARGIN, LEG_SHORTENING, GameGraph, close_terminals
from .world import World

#: Legs from a source/sink segment are at most this many lattice steps long.
LEG_STEPS = 2.0
#: Points closer than this (m) on every axis are one place (rounding between the ways along
#: a polyline).
SAME_PLACE = 1e-9
#: Relative slack on the turning radius of the terminal arcs (rounding).
RADIUS_TOLERANCE = 1e-9


class _Chains:
    """Directed polylines between vertices, each segment an arc, interior points new vertices."""

    def __init__(self, num_vertices: int) -> None:
        self.num_vertices = num_vertices
        self.xy: list[np.ndarray] = []
        self.tails: list[np.ndarray] = []
        self.heads: list[np.ndarray] = []

    def add(self, first: np.ndarray, last: np.ndarray, polylines: np.ndarray) -> None:
        """Chains from vertices ``first[i]`` to ``last[i]`` along ``polylines[i]`` (``(N, m+1,
        2)``, m >= 1 segments each)."""
        count, m = polylines.shape[0], polylines.shape[1] - 1
        if count == 0:
            return
        inner = self.num_vertices + np.arange(count * (m - 1)).reshape(count, m - 1)
        self.num_vertices += count * (m - 1)
        self.xy.append(polylines[:, 1:-1].reshape(-1, 2))
        chain = np.column_stack([first, inner, last])
        self.tails.append(chain[:, :-1].ravel())
        self.heads.append(chain[:, 1:].ravel())

    def vertex(self, xy: np.ndarray) -> int:
        """A new vertex at ``xy``."""
        self.xy.append(np.asarray(xy, dtype=float).reshape(1, 2))
        self.num_vertices += 1
        return self.num_vertices - 1

    def arcs(self) -> tuple[np.ndarray, np.ndarray]:
        if not self.tails:
            return np.zeros(0, np.int64), np.zeros(0, np.int64)
        return np.concatenate(self.tails), np.concatenate(self.heads)


def lattice_game_graph(world: World, spacing: float, turning_radius: float,
                       start: np.ndarray | None, goal: np.ndarray | None,
                       start_heading: float | None = None) -> GameGraph:
    """The game graph of the maneuver lattice (see the module docstring) for a minimum turning
    radius ``turning_radius`` (m) and a lattice step near ``spacing`` (m); ``start_heading``
    (rad, counter-clockwise from +x): the direction the vehicle faces at the start (None:
    free)."""
    space = world.space
    n = turn_steps(turning_radius, spacing)
    step = turning_radius / (n * TURN_FACTOR)
    rows, cols = lattice_shape(space.bounds, step)
    if rows * cols * NUM_HEADINGS > MAX_VERTICES:
        raise InvalidSettingsError(
            f'a maneuver lattice of step {step:.3g} m (turning radius {turning_radius:g} m) has '
            f'{rows * cols * NUM_HEADINGS} states, more than {MAX_VERTICES}; use a larger '
            'graph_spacing or min_turning_radius')
    grid_xy = lattice(space.bounds, step)
    free = space.contains(grid_xy).reshape(rows, cols)
    index = np.full((rows, cols), -1, dtype=np.int64)
    index[free] = np.arange(int(free.sum()))
    point_xy = grid_xy[free.ravel()]
    num_states = point_xy.shape[0] * NUM_HEADINGS
    chains = _Chains(num_states)
    for primitive in motion_primitives(n):
        dx, dy = primitive.offset
        r0, r1 = max(0, -dy), rows - max(0, dy)
        c0, c1 = max(0, -dx), cols - max(0, dx)
        if r0 >= r1 or c0 >= c1:
            continue
        u = index[r0:r1, c0:c1]
        v = index[r0 + dy:r1 + dy, c0 + dx:c1 + dx]
        both = (u >= 0) & (v >= 0)
        u, v = u[both], v[both]
        polylines = point_xy[u][:, None, :] + step * primitive.points[None]
        polylines[:, -1] = point_xy[v]
        ok = _free_polylines(world, polylines)
        chains.add(u[ok] * NUM_HEADINGS + primitive.start, v[ok] * NUM_HEADINGS + primitive.end,
                   polylines[ok])
    reach = 2.0 * turning_radius + step
    start_vertex = None if start is None else chains.vertex(start)
    goal_vertex = None if goal is None else chains.vertex(goal)
    tree = cKDTree(point_xy) if point_xy.shape[0] else None
    for vertex, pose, leaving, heading in ((start_vertex, start, False, start_heading),
                                           (goal_vertex, goal, True, None)):
        if vertex is not None and tree is not None:
            _pose_arcs(world, chains, point_xy, tree, vertex, pose, turning_radius, reach,
                       leaving, heading)
    if start_vertex is not None and goal_vertex is not None and start_heading is None \
            and np.hypot(*(goal - start)) <= reach \
            and space.segments_free(start[None], goal[None])[0]:
        chains.add(np.array([start_vertex]), np.array([goal_vertex]), np.array([[start, goal]]))
    tails, heads = chains.arcs()
    xy = np.vstack([np.repeat(point_xy, NUM_HEADINGS, axis=0), *chains.xy])
    # States no primitive reaches or leaves are dropped; the rest keep their order.
    used = np.zeros(chains.num_vertices, dtype=bool)
    used[tails] = used[heads] = True
    used[num_states:] = True
    renumber = np.cumsum(used) - 1
    tails, heads, xy = renumber[tails], renumber[heads], xy[used]
    start_vertex = None if start_vertex is None else int(renumber[start_vertex])
    goal_vertex = None if goal_vertex is None else int(renumber[goal_vertex])
    state_points = np.flatnonzero(used[:num_states])
    state_xy = point_xy[state_points // NUM_HEADINGS]
    state_heading = state_points % NUM_HEADINGS
    graph = RoadGraph(xy=xy, edges=canonical_edges(np.column_stack([tails, heads])),
                      spacing=step, kind='lattice')
    try:
        return _with_terminals(world, graph, tails, heads, state_xy, state_heading, step,
                               start_vertex, goal_vertex, start, goal)
    except NoPathError:
        if start_heading is None:
            raise
        raise NoPathError(f'facing {math.degrees(start_heading):.0f} degrees at the start and '
                          f'turning at radius >= {turning_radius:g} m, driving forward only, the '
                          'vehicle has no route to the goal on the maneuver lattice') from None


def _pose_arcs(world: World, chains: _Chains, point_xy: np.ndarray, tree: cKDTree, vertex: int,
               pose: np.ndarray, turning_radius: float, reach: float, leaving: bool,
               heading: float | None = None) -> None:
    """Arcs between the pose ``vertex`` at ``pose`` and the states within ``reach`` (of the
    lattice points ``point_xy``, indexed by ``tree``): into them (a start, ``leaving`` False)
    or out of them (a goal). A start with a ``heading`` (rad) joins each state by its shortest
    free Dubins path instead of a single arc."""
    near = np.asarray(tree.query_ball_point(pose, reach), dtype=np.int64)
    limit = (1.0 + RADIUS_TOLERANCE) / turning_radius
    found: list[tuple[int, float, np.ndarray]] = []        # (state, length, polyline)
    for p in near:
        for h in range(NUM_HEADINGS):
            state = p * NUM_HEADINGS + h
            if heading is not None:
                found += [(state, length, points) for length, points in
                          dubins_paths(pose, heading, point_xy[p], h * HEADING_STEP,
                                       turning_radius) if points.shape[0] >= 2]
                continue
            direction = heading_vector(h) if leaving else -heading_vector(h)
            arc = tangent_arc(point_xy[p], direction, pose)
            if arc is None or abs(arc[0]) > limit:
                continue
            points = arc_points(point_xy[p], direction, *arc)
            points[-1] = pose
            found.append((state, arc[1], points if leaving else points[::-1]))
    free = _free_polylines(world, [points for _, _, points in found])
    best: dict[int, tuple[float, np.ndarray]] = {}
    for (state, length, points), ok in zip(found, free):
        if ok and (state not in best or length < best[state][0]):
            best[state] = (length, points)
    by_count: dict[int, list[tuple[int, np.ndarray]]] = {}
    for state, (_, points) in best.items():
        by_count.setdefault(points.shape[0], []).append((state, points))
    for group in by_count.values():
        states = np.array([state for state, _ in group])
        polylines = np.array([points for _, points in group])
        pose_side = np.full(states.size, vertex)
        if leaving:
            chains.add(states, pose_side, polylines)
        else:
            chains.add(pose_side, states, polylines)


def _free_polylines(world: World, polylines: np.ndarray | list[np.ndarray]) -> np.ndarray:
    """Whether each polyline (an ``(N, m, 2)`` array, or a list of ``(m_i, 2)`` arrays) lies in
    the free space: all its segments, checked in one batch."""
    if len(polylines) == 0:
        return np.zeros(0, dtype=bool)
    if isinstance(polylines, np.ndarray):
        free = world.space.segments_free(polylines[:, :-1].reshape(-1, 2),
                                         polylines[:, 1:].reshape(-1, 2))
        return free.reshape(polylines.shape[0], -1).all(axis=1)
    a = np.concatenate([points[:-1] for points in polylines])
    b = np.concatenate([points[1:] for points in polylines])
    counts = np.array([len(points) - 1 for points in polylines])
    return np.logical_and.reduceat(world.space.segments_free(a, b), np.cumsum(counts) - counts)


def _with_terminals(world: World, graph: RoadGraph, tails: np.ndarray, heads: np.ndarray,
                    state_xy: np.ndarray, state_heading: np.ndarray, step: float,
                    start_vertex: int | None, goal_vertex: int | None,
                    start: np.ndarray | None, goal: np.ndarray | None) -> GameGraph:
    """The :class:`GameGraph` of the lattice's arcs with a virtual source (and sink) on the
    pose vertices or the world's segments. States are vertices ``0 .. len(state_xy)-1``."""
    # One point per place: the eight states of a lattice point, and the two ways along a
    # primitive's polyline, share their segments (the capture rule checks each once).
    unique_xy, point_of = _unique_points(graph.xy)

    def legs(segment: LineString | None, role: str) -> tuple[np.ndarray, np.ndarray]:
        return _segment_legs(world, segment, state_xy, state_heading, step,
                             -1.0 if role == 'source' else 1.0, role)

    return close_terminals(world, graph, unique_xy, point_of, tails, heads, start_vertex,
                           goal_vertex, legs, start, goal)


def _unique_points(xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The distinct places among ``xy`` (equal to :data:`SAME_PLACE` m) and the index of
    each row's place."""
    keys = np.round(xy / SAME_PLACE).astype(np.int64)
    _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    return xy[first], inverse.ravel()


def _segment_legs(world: World, segment: LineString | None, state_xy: np.ndarray,
                  state_heading: np.ndarray, step: float, sense: float, role: str
                  ) -> tuple[np.ndarray, np.ndarray]:
    """States whose ray ``sense`` times their heading (-1: behind them, a source; +1: ahead,
    a sink) meets ``segment`` within :data:`LEG_STEPS` steps along a free leg; the legs' ends."""
    if segment is None:
        raise NoPathError(f'this map has no {role} segment: give a '
                          f'{"start" if role == "source" else "goal"} position')
    a, b = (np.asarray(c, dtype=float) for c in segment.coords)
    e = b - a
    d = sense * heading_vector(state_heading)
    w = a - state_xy
    denom = d[:, 0] * e[1] - d[:, 1] * e[0]
    with np.errstate(divide='ignore', invalid='ignore'):
        t = (w[:, 0] * e[1] - w[:, 1] * e[0]) / denom
        tau = (w[:, 0] * d[:, 1] - w[:, 1] * d[:, 0]) / denom
    hit = (np.abs(denom) > 1e-12) & (t > 0) & (t <= LEG_STEPS * step) \
        & (tau >= LEG_END_MARGIN) & (tau <= 1 - LEG_END_MARGIN)
    states = np.flatnonzero(hit)
    ends = a + tau[states, None] * e
    short = ends + LEG_SHORTENING * (state_xy[states] - ends)
    free = world.leg_space.segments_free(state_xy[states], short)
    if not free.any():
        raise NoPathError(f'no lattice state lies within {LEG_STEPS * step:.3g} m of the {role} '
                          'segment, heading through it, with a free line to it; use a denser '
                          'lattice (smaller graph_spacing)')
    return states[free], ends[free]
