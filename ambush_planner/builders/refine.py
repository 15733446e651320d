"""Adding vertices to a road graph where the game needs them (metres, map frame).

``add_vertices`` puts extra points into a :class:`~ambush_planner.builders.graph.RoadGraph`:
the points in free space become vertices, each joined to the other new points within
``new_radius`` and to the graph's vertices within ``link_radius`` by collision-checked
segments. KD-tree pair queries and one batched collision check; no loop over points.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from ..free_space import FreeSpace
from .graph import RoadGraph

#: New points closer than this fraction of ``new_radius`` to a vertex (or to an earlier new
#: point) are dropped as duplicates.
DUPLICATE_FRACTION = 1e-6


def add_vertices(graph: RoadGraph, space: FreeSpace, points: np.ndarray, *,
                 new_radius: float, link_radius: float) -> RoadGraph:
    """``graph`` plus the free ``points`` (numbered from ``graph.num_vertices``), joined to
    each other within ``new_radius`` and to the graph within ``link_radius`` (m)."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    points = points[np.all(np.isfinite(points), axis=1)]
    points = points[space.contains(points)]
    if points.shape[0] == 0:
        return graph
    tiny = DUPLICATE_FRACTION * new_radius
    if graph.num_vertices:
        old = cKDTree(graph.xy)
        points = points[old.query(points, distance_upper_bound=tiny)[0] > tiny]
    tree = cKDTree(points)
    duplicate = np.zeros(points.shape[0], dtype=bool)
    close = tree.query_pairs(tiny, output_type='ndarray')
    duplicate[close[:, 1]] = True
    points = points[~duplicate]
    if points.shape[0] == 0:
        return graph
    n0 = graph.num_vertices
    tree = cKDTree(points)
    pairs = [tree.query_pairs(new_radius, output_type='ndarray').astype(np.int64) + n0]
    if n0:
        links = tree.sparse_distance_matrix(old, link_radius, output_type='ndarray')
        pairs.append(np.column_stack([links['i'].astype(np.int64) + n0,
                                      links['j'].astype(np.int64)]))
    edges = np.concatenate(pairs).reshape(-1, 2)
    xy = np.vstack([graph.xy, points])
    edges = edges[space.segments_free(xy[edges[:, 0]], xy[edges[:, 1]])]
    return graph.with_vertices(points, edges)
