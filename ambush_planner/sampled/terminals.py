"""From a road graph to the directed graph of the LP: both directions of every edge, and the
terminals (metres, map frame).

Every arc carries the segment BLUE drives along it, as two indices into ``points``, so the
capture rule and the routes need no special cases:

- a start *pose* becomes a graph vertex joined to its free neighbours (within ``sqrt(2)``
  times the graph's spacing, else its nearest visible vertices); a virtual source enters it by
  a zero-length arc, so the reach zones around the start catch BLUE at departure;
- a source *segment* (polygon maps): a virtual source with an arc to every vertex within one
  spacing of the segment whose leg from the segment (its closest point) is free; the leg is
  the arc's segment, entered from outside every zone;
- a goal pose is a graph vertex and the sink; a sink segment gets a virtual sink reached from
  the vertices near it along their legs.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import breadth_first_order
from scipy.spatial import cKDTree
from shapely.geometry import LineString

from ..builders import RoadGraph
from ..errors import NoPathError
from ..geometry import point_segment_distance, without_repeats
from .world import World

#: Fallback when no vertex lies within the connection radius of a pose: try this many nearest.
FALLBACK_NEIGHBOURS = 16
#: Legs end this fraction short of the boundary, so that touching the segment is not a collision.
LEG_SHORTENING = 1e-6
#: Leg end points stay this fraction of the segment away from its ends (its corners).
LEG_END_MARGIN = 1e-3


@dataclass(frozen=True, eq=False)
class GameGraph:
    """The LP's directed graph. Game vertices ``0 .. graph.num_vertices-1`` are the road graph's
    (start and goal poses included); ``source``/``sink`` may be extra virtual vertices.
    Arc ``e`` runs ``tails[e] -> heads[e]`` along the segment ``points[seg_a[e]] ->
    points[seg_b[e]]``; ``tail_virtual[e]`` marks arcs out of a virtual source (BLUE enters
    the map on them, from outside every reach zone)."""

    graph: RoadGraph
    points: np.ndarray
    num_vertices: int
    tails: np.ndarray
    heads: np.ndarray
    seg_a: np.ndarray
    seg_b: np.ndarray
    tail_virtual: np.ndarray
    source: int
    sink: int
    start_vertex: int | None
    goal_vertex: int | None

    @property
    def num_arcs(self) -> int:
        return int(self.tails.size)

    def vertex_xy(self) -> np.ndarray:
        """Coordinates of the game vertices (NaN for virtual ones)."""
        xy = np.full((self.num_vertices, 2), np.nan)
        xy[:self.graph.num_vertices] = self.graph.xy
        return xy

    def arc_lengths(self) -> np.ndarray:
        """Length (m) of the segment BLUE drives along each arc."""
        return np.linalg.norm(self.points[self.seg_b] - self.points[self.seg_a], axis=1)

    def route_points(self, arcs: np.ndarray) -> np.ndarray:
        """The polyline (``(N, 2)``, metres) BLUE drives along the arcs of one route."""
        ids = np.concatenate([self.seg_a[arcs[:1]], self.seg_b[arcs]])
        return without_repeats(self.points[ids])


def attach_terminals(world: World, graph: RoadGraph, start: np.ndarray | None,
                     goal: np.ndarray | None) -> GameGraph:
    """The game graph of ``graph`` with the start/goal poses (or the world's segments)."""
    n0 = graph.num_vertices
    poses = [p for p in (start, goal) if p is not None]
    new_edges = [_pose_edges(world, graph, p, n0 + i) for i, p in enumerate(poses)]
    if len(poses) == 2 and np.linalg.norm(start - goal) <= np.sqrt(2) * graph.spacing \
            and world.space.segments_free(start[None], goal[None])[0]:
        new_edges.append(np.array([[n0, n0 + 1]]))
    if poses:
        graph = graph.with_vertices(np.array(poses), np.vstack(new_edges))
    start_vertex = n0 if start is not None else None
    goal_vertex = (n0 + (start is not None)) if goal is not None else None
    e = graph.edges
    tails, heads = np.concatenate([e[:, 0], e[:, 1]]), np.concatenate([e[:, 1], e[:, 0]])
    return close_terminals(
        world, graph, graph.xy, np.arange(graph.num_vertices), tails, heads,
        start_vertex, goal_vertex,
        lambda segment, role: _segment_legs(world, graph, segment, role), start, goal)


#: The legs of a source or sink segment: (segment, 'source'|'sink') -> (the vertices the legs
#: join, the legs' ends on the segment (m)).
Legs = Callable[[LineString | None, str], tuple[np.ndarray, np.ndarray]]


def close_terminals(world: World, graph: RoadGraph, points: np.ndarray, point_of: np.ndarray,
                    tails: np.ndarray, heads: np.ndarray, start_vertex: int | None,
                    goal_vertex: int | None, legs: Legs, start: np.ndarray | None,
                    goal: np.ndarray | None) -> GameGraph:
    """The :class:`GameGraph` of ``graph``'s arcs ``tails -> heads`` (each driven along the
    segment between the ``points`` of its ends, vertex ``v`` at ``points[point_of[v]]``) with
    a virtual source entering the start vertex or the source segment's ``legs``, and the goal
    vertex as the sink or a virtual sink at the end of the sink segment's ``legs``; checks
    that the sink can be reached."""
    num_vertices, num_points = graph.num_vertices, points.shape[0]
    all_points = [points]
    arc_tails, arc_heads = [tails], [heads]
    seg_a, seg_b = [point_of[tails]], [point_of[heads]]
    virtual = [np.zeros(tails.size, dtype=bool)]
    # Source side: a virtual source entering the start vertex, or the source segment's legs.
    source = num_vertices
    num_vertices += 1
    if start_vertex is not None:
        vertices, ends = np.array([start_vertex]), point_of[[start_vertex]]
    else:
        vertices, leg_points = legs(world.source, 'source')
        ends = num_points + np.arange(vertices.size)
        all_points.append(leg_points)
        num_points += vertices.size
    arc_tails.append(np.full(vertices.size, source))
    arc_heads.append(vertices)
    seg_a.append(ends)
    seg_b.append(point_of[vertices])
    virtual.append(np.ones(vertices.size, dtype=bool))
    # Sink side: the goal vertex itself, or a virtual sink reached along the sink's legs.
    if goal_vertex is not None:
        sink = goal_vertex
    else:
        sink = num_vertices
        num_vertices += 1
        vertices, leg_points = legs(world.sink, 'sink')
        all_points.append(leg_points)
        arc_tails.append(vertices)
        arc_heads.append(np.full(vertices.size, sink))
        seg_a.append(point_of[vertices])
        seg_b.append(num_points + np.arange(vertices.size))
        virtual.append(np.zeros(vertices.size, dtype=bool))
    game_graph = GameGraph(
        graph=graph, points=np.vstack(all_points), num_vertices=num_vertices,
        tails=np.concatenate(arc_tails).astype(np.int64),
        heads=np.concatenate(arc_heads).astype(np.int64),
        seg_a=np.concatenate(seg_a).astype(np.int64), seg_b=np.concatenate(seg_b).astype(np.int64),
        tail_virtual=np.concatenate(virtual), source=source, sink=sink,
        start_vertex=start_vertex, goal_vertex=goal_vertex)
    _check_connected(world, game_graph, start, goal)
    return game_graph


def _pose_edges(world: World, graph: RoadGraph, point: np.ndarray, index: int) -> np.ndarray:
    """Edges from the new vertex ``index`` at ``point`` to its free neighbours in ``graph``."""
    if graph.num_vertices == 0:
        return np.zeros((0, 2), dtype=np.int64)
    tree = cKDTree(graph.xy)
    near = np.asarray(tree.query_ball_point(point, np.sqrt(2) * graph.spacing * (1 + 1e-9)),
                      dtype=np.int64)
    free = near[world.space.segments_free(np.repeat(point[None], near.size, 0), graph.xy[near])]
    if free.size == 0:
        k = min(FALLBACK_NEIGHBOURS, graph.num_vertices)
        near = np.atleast_1d(tree.query(point, k=k)[1]).astype(np.int64)
        free = near[world.space.segments_free(np.repeat(point[None], near.size, 0),
                                              graph.xy[near])]
    return np.column_stack([np.full(free.size, index), free])


def _segment_legs(world: World, graph: RoadGraph, segment: LineString | None, role: str
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Vertices within one spacing of ``segment`` with a free leg to it, and the legs' ends."""
    if segment is None:
        raise NoPathError(f'this map has no {role} segment: give a '
                          f'{"start" if role == "source" else "goal"} position')
    a, b = (np.asarray(c, dtype=float) for c in segment.coords)
    d = point_segment_distance(graph.xy, a[None], b[None])
    near = np.flatnonzero(d <= graph.spacing)
    ab = b - a
    t = np.clip(((graph.xy[near] - a) @ ab) / (ab @ ab), LEG_END_MARGIN, 1 - LEG_END_MARGIN)
    ends = a + t[:, None] * ab
    short = ends + LEG_SHORTENING * (graph.xy[near] - ends)
    free = world.leg_space.segments_free(graph.xy[near], short)
    if not free.any():
        raise NoPathError(f'no graph vertex lies within {graph.spacing:.3g} m of the {role} '
                          'segment with a free line to it; use a denser graph')
    return near[free], ends[free]


def _check_connected(world: World, gg: GameGraph, start: np.ndarray | None,
                     goal: np.ndarray | None) -> None:
    adjacency = csr_matrix((np.ones(gg.num_arcs), (gg.tails, gg.heads)),
                           shape=(gg.num_vertices, gg.num_vertices))
    reached = breadth_first_order(adjacency, gg.source, directed=True, return_predecessors=False)
    if gg.sink in reached:
        return
    if start is not None and goal is not None and not world.connected(start, goal):
        raise NoPathError('start and goal lie in different parts of the free space: no path '
                          'joins them on this map')
    raise NoPathError(f'start and goal are not connected in the {gg.graph.kind} graph '
                      f'({gg.graph.num_vertices} vertices, {gg.graph.num_edges} edges): '
                      'the free space may be disconnected or the graph too coarse')
