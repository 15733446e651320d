"""Gaps between obstacles: where the ambush-minimal cut runs, and where sampling matters most.

A *gap* is a segment ``a[i] -> b[i]`` (metres, map frame) across the free space joining two
obstacles at (nearly) their closest points. Every source -> goal path crosses the cut, a chain
of gaps (Section III), so the sampled game is decided there:

- RED (:func:`gap_sites`): the points ``C_ik`` of Theorem III.2 on every gap at the gap's own
  count ``n = ceil(|s| / 2R)``, the midpoints of ``n`` equal sub-segments; their closed discs
  of radius R cover the gap. A site lattice hits the thin lens where one disc covers a gap
  just under a multiple of ``2R`` only by chance; these points hit it exactly.
- BLUE (:mod:`~ambush_planner.sampled.offsets`, added by
  :func:`~ambush_planner.builders.refine.add_vertices`): extra graph vertices along the
  obstacles' offset curves, so that the graph holds routes exactly ``2R`` apart through the
  gaps.

Two sources of gaps:

- :func:`polygon_gaps`: the critical graph's edges (Definition III.3) whose segment crosses
  only free space, and the ambush-minimal cut's segments (which may cross a hole). With a
  vehicle radius the segments are shortened by it at both ends (the free space shrinks by it).
  The cut's ``C_ik`` are then RED's optimal continuous strategy, so with uniform rewards the
  sampled value is never below ``1/l_R``.
- :func:`grid_gaps`: for an occupancy grid, the narrowest gap between every two obstacle
  components whose free regions of influence touch (a Euclidean distance transform with
  nearest-obstacle indices: the generalised Voronoi boundary between two components passes
  through the midpoint of their closest pair). The map's outside counts as one obstacle.
  Approximate (cell-centre geometry, one gap per pair of components); vectorised.
"""
from __future__ import annotations

from typing import NamedTuple

import networkx as nx
import numpy as np
from scipy import ndimage

from ..continuous.cut import (TOUCH_TOLERANCE, ambush_count, ambush_counts, critical_graph,
                              shortest_cut_path)
from ..free_space import GridFreeSpace
from ..geometry import group_positions
from ..polygon import PolygonEnvironment
from .world import World

#: A gap counts as crossing only free space when it stays within this distance (m) of it.
FREE_TOLERANCE = 1e-9
#: Gaps with more sites than this many (a long gap across a large map) are left out.
MAX_GAP_COUNT = 64


class Gaps(NamedTuple):
    """Gap segments ``a[i] -> b[i]`` (``(n, 2)`` each, metres) and, for a polygon map, the
    ambush cardinality ``l_R`` of its (vehicle-radius shrunk) ambush-minimal cut."""

    a: np.ndarray
    b: np.ndarray
    cut_count: int | None = None

    @property
    def lengths(self) -> np.ndarray:
        return np.linalg.norm(self.b - self.a, axis=1)


def world_gaps(world: World, radius: float, vehicle_radius: float = 0.0) -> Gaps:
    """The gaps of ``world``'s map for reach ``radius`` (m): :func:`polygon_gaps` or
    :func:`grid_gaps` (whose obstacles are already inflated by the vehicle radius)."""
    if isinstance(world.map, PolygonEnvironment):
        return polygon_gaps(world.map, radius, vehicle_radius)
    assert isinstance(world.space, GridFreeSpace)
    return grid_gaps(world.space)


def polygon_gaps(env: PolygonEnvironment, radius: float, vehicle_radius: float = 0.0) -> Gaps:
    """The gaps of a polygon environment for ambush radius ``radius`` (see the module docs)."""
    graph = critical_graph(env)
    free = env.free_space.buffer(FREE_TOLERANCE)
    shrunk = nx.Graph()
    keep: dict[frozenset, tuple[np.ndarray, np.ndarray]] = {}
    for u, v, data in graph.edges(data=True):
        a, b = (np.asarray(c, dtype=float) for c in (data['segment'].coords[0],
                                                     data['segment'].coords[-1]))
        a, b, length = _shorten(a, b, float(data['length']), vehicle_radius)
        shrunk.add_edge(u, v, length=length, a=a, b=b)
        if length > TOUCH_TOLERANCE and free.covers(data['segment']):
            keep[frozenset((u, v))] = (a, b)
    path = shortest_cut_path(shrunk, radius)
    count = 0
    for u, v in zip(path, path[1:]):
        edge = shrunk.edges[u, v]
        count += ambush_count(edge['length'], radius)
        if edge['length'] > TOUCH_TOLERANCE:
            keep[frozenset((u, v))] = (edge['a'], edge['b'])
    return Gaps(*_stack(list(keep.values())), cut_count=count)


def grid_gaps(space: GridFreeSpace) -> Gaps:
    """The narrowest gap between every two neighbouring obstacle components of a grid (the
    map's outside is one obstacle), from cell boundary to cell boundary."""
    blocked = np.pad(~space.free, 1, constant_values=True)
    labels, count = ndimage.label(blocked, structure=np.ones((3, 3)))
    if count < 2 or blocked.all():
        return Gaps(*_stack([]))
    _, (rows, cols) = ndimage.distance_transform_edt(~blocked, return_indices=True)
    nearest = labels[rows, cols]
    free = ~blocked
    candidates = []
    for dr, dc in ((0, 1), (1, 0)):
        p = free[:blocked.shape[0] - dr, :blocked.shape[1] - dc]
        q = free[dr:, dc:]
        lp = nearest[:blocked.shape[0] - dr, :blocked.shape[1] - dc]
        lq = nearest[dr:, dc:]
        mask = p & q & (lp != lq)
        ip, jp = np.nonzero(mask)
        iq, jq = ip + dr, jp + dc
        candidates.append((lp[mask], lq[mask], rows[ip, jp], cols[ip, jp], rows[iq, jq],
                           cols[iq, jq]))
    la, lb, r0, c0, r1, c1 = (np.concatenate(parts) for parts in zip(*candidates))
    if la.size == 0:
        return Gaps(*_stack([]))
    swap = la > lb
    la, lb = np.where(swap, lb, la), np.where(swap, la, lb)
    length = np.hypot(r1 - r0, c1 - c0)
    order = np.lexsort((length, lb, la))
    first = np.ones(order.size, dtype=bool)
    first[1:] = (la[order][1:] != la[order][:-1]) | (lb[order][1:] != lb[order][:-1])
    pick = order[first]
    # Cell centres (padded indices) -> map metres, then from cell boundary to cell boundary.
    res = space.resolution
    a = np.column_stack([space.origin[0] + (c0[pick] - 0.5) * res,
                         space.origin[1] + (r0[pick] - 0.5) * res])
    b = np.column_stack([space.origin[0] + (c1[pick] - 0.5) * res,
                         space.origin[1] + (r1[pick] - 0.5) * res])
    d = b - a
    t = 0.5 * res / np.maximum(np.abs(d).max(axis=1), 1e-300)
    return Gaps(a + t[:, None] * d, b - t[:, None] * d)


def gap_sites(gaps: Gaps, radius: float) -> np.ndarray:
    """The points ``C_ik`` on every gap at its own count ``n = ceil(|s| / 2R)`` (exact
    multiples of ``2R`` count as the multiple); gaps needing more than :data:`MAX_GAP_COUNT`
    sites are left out. ``(m, 2)`` metres."""
    a, b = gaps.a, gaps.b
    lengths = np.asarray(gaps.lengths, dtype=float)
    counts = np.where(lengths < 2 * radius * MAX_GAP_COUNT, ambush_counts(lengths, radius), 0)
    owner = np.repeat(np.arange(a.shape[0]), counts)
    k = group_positions(counts)
    t = (2 * k + 1) / (2 * counts[owner])
    return a[owner] + t[:, None] * (b - a)[owner]


def _shorten(a: np.ndarray, b: np.ndarray, length: float, by: float
             ) -> tuple[np.ndarray, np.ndarray, float]:
    """The segment ``a b`` shortened by ``by`` at both ends (length clipped at 0)."""
    if by <= 0 or length <= 0:
        return a, b, length
    if length <= 2 * by:
        mid = 0.5 * (a + b)
        return mid, mid, 0.0
    u = (b - a) / length
    return a + by * u, b - by * u, length - 2 * by


def _stack(pairs: list[tuple[np.ndarray, np.ndarray]]) -> tuple[np.ndarray, np.ndarray]:
    if not pairs:
        return np.zeros((0, 2)), np.zeros((0, 2))
    return (np.array([p[0] for p in pairs], dtype=float).reshape(-1, 2),
            np.array([p[1] for p in pairs], dtype=float).reshape(-1, 2))

