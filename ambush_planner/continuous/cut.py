"""The critical graph of a polygonal environment and its ambush-minimal cut (Section III).

Conventions (metres, map frame):

- The *critical graph* (Definition III.3) is the complete graph on the nodes ``'top'``,
  ``'bottom'`` and ``0 .. h-1`` (the holes, in the order of ``env.holes``). Each edge carries
  ``length`` (the Euclidean distance between the two sets) and ``segment``, a closest-point
  :class:`~shapely.geometry.LineString` running from the edge's first endpoint ``u`` to its
  second ``v`` as networkx lists the edge ``(u, v)`` (use :func:`edge_segment` to get it
  oriented either way). A node attribute ``geometry`` holds the chain or hole polygon.
- Distances up to :data:`TOUCH_TOLERANCE` count as *touching*: such a gap is closed to BLUE
  and costs RED nothing (ambush count 0).
- The *ambush count* of a segment of length ``|s|`` is ``ceil(|s| / 2R)``: RED needs that many
  closed discs of radius ``R`` to cover it. When ``|s| / 2R`` is within a relative
  :data:`MULTIPLE_TOLERANCE` of an integer ``m`` the count is exactly ``m``: ``m`` closed discs
  centred at the midpoints of ``m`` equal sub-segments of length ``2R`` cover the segment,
  neighbouring discs touching at a point on it. (The paper's ``n_i = floor(|s|/2R) + 1`` points
  per segment agree with ``ceil`` except at exact multiples, where they would spend one more
  ambush than ``l_R`` counts; with closed discs that extra point is unnecessary.)
- The *ambush-minimal cut* is a Top -> Bottom path of least total ambush count ``l_R``; ties
  are broken by least Euclidean length, which keeps every cut segment inside the boundary.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from typing import Hashable

import networkx as nx
import numpy as np
import shapely
from shapely.geometry import LineString

from ..errors import InvalidGameError, NoPathError
from ..polygon import ON_BOUNDARY_TOLERANCE, PolygonEnvironment

#: Gaps (metres) at most this wide count as touching: closed to BLUE, free for RED.
TOUCH_TOLERANCE = ON_BOUNDARY_TOLERANCE
#: Relative tolerance within which ``|s| / 2R`` counts as an exact integer multiple.
MULTIPLE_TOLERANCE = 1e-9

TOP = 'top'
BOTTOM = 'bottom'


def check_radius(radius: float) -> float:
    """``radius`` as a float if it is a finite number > 0, else :class:`InvalidGameError`."""
    try:
        value = float(radius)
    except (TypeError, ValueError):
        raise InvalidGameError(f'the ambush radius must be a number, got {radius!r}') from None
    if not math.isfinite(value) or value <= 0:
        raise InvalidGameError(f'the ambush radius R must be a finite number > 0, got {radius!r}')
    return value


def ambush_count(length: float, radius: float) -> int:
    """``ceil(length / 2R)``: closed discs of radius ``R`` needed to cover a segment.

    0 for touching gaps (``length <= TOUCH_TOLERANCE``); exact multiples of ``2R`` (within a
    relative :data:`MULTIPLE_TOLERANCE`) give the multiple itself.
    """
    radius = check_radius(radius)
    if not math.isfinite(length) or length < 0:
        raise InvalidGameError(f'a segment length must be finite and >= 0, got {length!r}')
    return int(ambush_counts(np.array([float(length)]), radius)[0])


def ambush_counts(lengths: np.ndarray, radius: float) -> np.ndarray:
    """:func:`ambush_count` of each of ``lengths`` (m, finite and >= 0), as integers."""
    lengths = np.asarray(lengths, dtype=float)
    ratio = lengths / (2.0 * check_radius(radius))
    nearest = np.rint(ratio)
    multiple = (nearest >= 1) & (np.abs(ratio - nearest) <= MULTIPLE_TOLERANCE * ratio)
    counts = np.where(multiple, nearest, np.maximum(1.0, np.ceil(ratio)))
    return np.where(lengths <= TOUCH_TOLERANCE, 0.0, counts).astype(np.int64)


def critical_graph(env: PolygonEnvironment) -> nx.Graph:
    """The complete critical graph of ``env`` (Definition III.3); see the module docstring."""
    nodes: list[tuple[Hashable, shapely.Geometry]] = [(TOP, env.top), (BOTTOM, env.bottom)]
    nodes += list(enumerate(env.holes))
    graph = nx.Graph()
    for node, geometry in nodes:
        graph.add_node(node, geometry=geometry)
    for i, (u, a) in enumerate(nodes):
        for v, b in nodes[i + 1:]:
            segment = shapely.shortest_line(a, b)
            graph.add_edge(u, v, length=float(segment.length), segment=segment)
    return graph


def edge_segment(graph: nx.Graph, u: Hashable, v: Hashable) -> LineString:
    """The closest-point segment of edge ``{u, v}`` oriented from ``u``'s set to ``v``'s."""
    segment = graph.edges[u, v]['segment']
    start = shapely.Point(segment.coords[0])
    if graph.nodes[u]['geometry'].distance(start) <= \
            graph.nodes[v]['geometry'].distance(start):
        return segment
    return LineString(segment.coords[::-1])


def closed_gaps(graph: nx.Graph) -> tuple[shapely.Point, ...]:
    """Midpoints of the touching gaps (critical-graph edges no longer than TOUCH_TOLERANCE).

    Such a gap is closed to BLUE; a path through it would pass within ``TOUCH_TOLERANCE / 2``
    of its midpoint. (Where a hole touches a chain at several points, one gap per pair of
    nodes suffices: passing over the hole needs all of them.)
    """
    return tuple(data['segment'].interpolate(0.5, normalized=True)
                 for *_, data in graph.edges(data=True) if data['length'] <= TOUCH_TOLERANCE)


@dataclass(frozen=True)
class AmbushCut:
    """An ambush-minimal Top -> Bottom cut ``gamma*_R`` and its ambush cardinality.

    ``path``: critical-graph nodes from ``'top'`` to ``'bottom'``; ``segments[i]`` joins
    ``path[i]`` to ``path[i+1]`` (closest points, metres); ``counts[i] = ceil(|s_i| / 2R)``
    (0 for touching gaps); ``l_R = sum(counts)``; ``value = Fraction(1, l_R)`` is the value of
    the continuous game (Theorem III.2); ``holes`` are the indices of the holes on the cut.
    """

    radius: float
    path: tuple[Hashable, ...]
    segments: tuple[LineString, ...]
    counts: tuple[int, ...]
    l_R: int
    value: Fraction

    @property
    def holes(self) -> tuple[int, ...]:
        return tuple(int(n) for n in self.path[1:-1])

    @property
    def length(self) -> float:
        """Euclidean length of the cut (metres)."""
        return float(sum(s.length for s in self.segments))


def shortest_cut_path(graph: nx.Graph, radius: float | None = None) -> list[Hashable]:
    """Top -> Bottom path of least ambush count at ``radius`` (ties: least length), or of
    least Euclidean length when ``radius`` is None (Mitchell's continuous minimal cut)."""
    lengths = nx.get_edge_attributes(graph, 'length')
    scale = 2.0 * sum(lengths.values()) + 1.0    # every simple path's length / scale < 1/2

    def weight(u: Hashable, v: Hashable, data: dict) -> float:
        primary = 0 if radius is None else ambush_count(data['length'], radius)
        return primary + data['length'] / scale

    return nx.dijkstra_path(graph, TOP, BOTTOM, weight=weight)


def ambush_cut(env: PolygonEnvironment, radius: float,
               graph: nx.Graph | None = None) -> AmbushCut:
    """The ambush-minimal cut of ``env`` for ambush radius ``radius`` (metres).

    Raises :class:`InvalidGameError` for a radius that is not finite and > 0, and
    :class:`NoPathError` when holes touching Top and Bottom close every passage (``l_R = 0``).
    ``graph`` may pass a precomputed :func:`critical_graph` of ``env``.
    """
    radius = check_radius(radius)
    graph = critical_graph(env) if graph is None else graph
    path = shortest_cut_path(graph, radius)
    segments = tuple(edge_segment(graph, u, v) for u, v in zip(path, path[1:]))
    counts = tuple(ambush_count(s.length, radius) for s in segments)
    l_r = sum(counts)
    if l_r == 0:
        raise NoPathError('no passage from source to sink: holes touching each other or Top and '
                          'Bottom close the free space (the ambush-minimal cut has length 0)')
    return AmbushCut(radius=radius, path=tuple(path), segments=segments, counts=counts,
                     l_R=l_r, value=Fraction(1, l_r))
