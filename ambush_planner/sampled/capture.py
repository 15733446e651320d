"""The capture matrix ``D`` of equation (6): which arcs take BLUE into which reach zones.

``D[k, e] = alpha_k`` when arc ``e`` enters the reach zone of site ``k`` (the closed disc of
radius R around it), else 0. Two rules:

- ``segment`` (default, faithful to the continuous game): the arc's segment comes within R
  of the site while its tail is outside the zone (or is a virtual source). A vehicle driving
  along the edge is caught wherever it passes within R.
- ``nodes`` (the paper's rule): the arc's head is within R, its tail is not. Arcs into a
  virtual sink capture nothing (BLUE stops at a sink node). An edge can cut through a zone
  between two vertices outside it, so this rule is optimistic for BLUE.

Distances within a relative :data:`TIE_TOLERANCE` of R count as inside (closed discs, and
lattices of commensurate steps put many points at exactly R, where rounding would decide).
Built from KD-tree pair queries and sparse products, with no loop over arcs or sites.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.spatial import cKDTree

from ..geometry import points_within, segments_near_points
from .terminals import GameGraph

#: Relative tolerance on R within which a point counts as inside a reach zone.
TIE_TOLERANCE = 1e-9


def capture_matrix(gg: GameGraph, sites: np.ndarray, rewards: np.ndarray, radius: float,
                   rule: str = 'segment') -> sp.csr_matrix:
    """``D`` (sites x arcs, CSR) for the arcs of ``gg`` and sites ``sites`` with ``rewards``."""
    num_sites, num_points = sites.shape[0], gg.points.shape[0]
    radius = radius * (1 + TIE_TOLERANCE)
    tree = cKDTree(sites) if num_sites else None
    p, s = points_within(gg.points, sites, radius, tree)
    # One extra all-zero row stands for the "outside every zone" tail of virtual arcs.
    zones = sp.csr_matrix((np.ones(p.size), (p, s)), shape=(num_points + 1, num_sites))
    tail_rows = np.where(gg.tail_virtual, num_points, gg.seg_a)
    if rule == 'nodes':
        reached = zones[np.where(gg.heads >= gg.graph.num_vertices, num_points, gg.seg_b)]
    elif rule == 'segment':
        ends = np.sort(np.column_stack([gg.seg_a, gg.seg_b]), axis=1)
        unique, inverse = np.unique(ends, axis=0, return_inverse=True)
        seg, site = segments_near_points(gg.points[unique[:, 0]], gg.points[unique[:, 1]],
                                         sites, radius, tree)
        near = sp.csr_matrix((np.ones(seg.size), (seg, site)), shape=(unique.shape[0], num_sites))
        reached = near[inverse.ravel()]
    else:
        raise ValueError(f'unknown capture rule {rule!r}')
    entering = (reached - reached.multiply(zones[tail_rows])).tocsr()
    entering.eliminate_zeros()
    return (sp.diags(np.asarray(rewards, dtype=float)) @ entering.T).tocsr()
