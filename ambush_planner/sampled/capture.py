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

from ..geometry import (group_positions, point_segment_distance, points_within,
                        segments_near_points)
from .terminals import GameGraph

#: Relative tolerance on R within which a point counts as inside a reach zone.
TIE_TOLERANCE = 1e-9
#: Points within this many lattice steps of a lattice point are on it (rounding).
LATTICE_TOLERANCE = 1e-9
#: Relative slack of the node rule's ring: sites a little nearer the head than ``R - l`` are
#: tested too (floating point), never fewer.
RING_SLACK = 1e-9


def capture_matrix(gg: GameGraph, sites: np.ndarray, rewards: np.ndarray, radius: float,
                   rule: str = 'segment') -> sp.csr_matrix:
    """``D`` (sites x arcs, CSR, canonical: sorted indices) for the arcs of ``gg`` and sites
    ``sites`` with ``rewards``."""
    if rule not in ('segment', 'nodes'):
        raise ValueError(f'unknown capture rule {rule!r}')
    radius = radius * (1 + TIE_TOLERANCE)
    arcs, found = np.arange(gg.num_arcs), []
    if rule == 'segment':
        stencil = _stencil_pairs(gg, sites, radius)
        if stencil is not None:
            covered, arc, site = stencil
            found.append((arc, site))
            arcs = np.flatnonzero(~covered)
    found.append(_entering_pairs(gg, arcs, sites, radius, rule))
    arc, site = (np.concatenate(parts) for parts in zip(*found))
    entering = sp.csr_matrix((np.asarray(rewards, dtype=float)[site], (site, arc)),
                             shape=(sites.shape[0], gg.num_arcs))
    entering.eliminate_zeros()
    entering.sort_indices()
    return entering


def _entering_pairs(gg: GameGraph, arcs: np.ndarray, sites: np.ndarray, radius: float,
                    rule: str) -> tuple[np.ndarray, np.ndarray]:
    """(arc, site) pairs of ``arcs`` entering the zones of ``sites``, by KD-tree queries."""
    num_sites, num_points = sites.shape[0], gg.points.shape[0]
    empty = np.zeros(0, dtype=np.int64)
    if arcs.size == 0 or num_sites == 0:
        return empty, empty.copy()
    tree = cKDTree(sites)
    if rule == 'nodes':
        return _node_rule_pairs(gg, arcs, sites, radius, tree)
    # The zones of the points these arcs end at (the others' rows stay empty); one extra
    # all-zero row stands for the "outside every zone" tail of virtual arcs.
    ends = np.unique(np.concatenate([gg.seg_a[arcs], gg.seg_b[arcs]]))
    p, s = points_within(gg.points[ends], sites, radius, tree)
    zones = sp.csr_matrix((np.ones(p.size), (ends[p], s)), shape=(num_points + 1, num_sites))
    tail_rows = np.where(gg.tail_virtual[arcs], num_points, gg.seg_a[arcs])
    ends = np.sort(np.column_stack([gg.seg_a[arcs], gg.seg_b[arcs]]), axis=1)
    unique, inverse = np.unique(ends, axis=0, return_inverse=True)
    seg, site = segments_near_points(gg.points[unique[:, 0]], gg.points[unique[:, 1]],
                                     sites, radius, tree)
    near = sp.csr_matrix((np.ones(seg.size), (seg, site)), shape=(unique.shape[0], num_sites))
    reached = near[inverse.ravel()]
    entering = (reached - reached.multiply(zones[tail_rows])).tocoo()
    keep = entering.data != 0
    return arcs[entering.row[keep]], entering.col[keep].astype(np.int64)


def _node_rule_pairs(gg: GameGraph, arcs: np.ndarray, sites: np.ndarray, radius: float,
                     tree: cKDTree) -> tuple[np.ndarray, np.ndarray]:
    """The node rule's (arc, site) pairs: the head within ``radius`` of the site, the tail not
    (a virtual tail is outside every zone; a virtual head enters none). A site the head is
    within ``radius - l`` of, ``l`` the arc's length, has the tail within ``radius`` too, so
    only the sites in the ring beyond that are tested against the tail: a few per arc where
    every zone holds hundreds of vertices."""
    real = arcs[gg.heads[arcs] < gg.graph.num_vertices]
    heads, tails = gg.seg_b[real], gg.seg_a[real]
    lengths = np.where(gg.tail_virtual[real], np.inf,
                       np.linalg.norm(gg.points[heads] - gg.points[tails], axis=1))
    points, head_of = np.unique(heads, return_inverse=True)
    # The longest arc into each head point bounds its ring from inside.
    longest = np.full(points.size, -np.inf)
    np.maximum.at(longest, head_of, lengths)
    pairs = cKDTree(gg.points[points]).sparse_distance_matrix(tree, radius,
                                                              output_type='ndarray')
    ring = pairs['v'] >= radius - longest[pairs['i']] - RING_SLACK * radius
    i, j = pairs['i'][ring].astype(np.int64), pairs['j'][ring].astype(np.int64)
    order = np.argsort(i, kind='stable')
    i, j = i[order], j[order]
    start = np.searchsorted(i, np.arange(points.size))
    count = np.searchsorted(i, np.arange(points.size), side='right') - start
    per_arc = count[head_of]
    arc = np.repeat(np.arange(real.size), per_arc)
    site = j[np.repeat(start[head_of], per_arc) + group_positions(per_arc)]
    # The tail outside the zone, as the KD-tree decides it (squared distance <= radius^2).
    d = sites[site] - gg.points[tails[arc]]
    outside = gg.tail_virtual[real[arc]] | (d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1]
                                            > radius * radius)
    return real[arc[outside]], site[outside]


def _stencil_pairs(gg: GameGraph, sites: np.ndarray, radius: float
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """The segment rule by index arithmetic where it is translation-invariant: arcs one
    lattice step long (along an axis or a diagonal) between lattice points of a site lattice of
    the same step enter the zones of a fixed set of sites relative to their tail. Returns
    (which arcs it covered, arc, site), or None when the sites are not such a lattice."""
    step = gg.graph.spacing
    if sites.shape[0] == 0 or not step > 0:
        return None
    origin = sites[0]
    site_cells = (sites - origin) / step
    cells = np.rint(site_cells)
    if np.abs(site_cells - cells).max() > LATTICE_TOLERANCE:
        return None
    cells = cells.astype(np.int64)
    low = cells.min(axis=0)
    shape = cells.max(axis=0) - low + 1
    index = np.full((shape[0], shape[1]), -1, dtype=np.int64)
    index[cells[:, 0] - low[0], cells[:, 1] - low[1]] = np.arange(sites.shape[0])
    tails, heads = gg.points[gg.seg_a], gg.points[gg.seg_b]
    moves = (heads - tails) / step
    unit = np.rint(moves)
    offset = (tails - origin) / step
    one_step = (~gg.tail_virtual & (np.abs(moves - unit).max(axis=1) <= LATTICE_TOLERANCE)
                & (np.abs(unit).max(axis=1) == 1))
    if not one_step.any():
        return None
    # The tails' common offset from the site lattice, from the first such arc; arcs whose
    # tails have another one are left to the general rule.
    first = offset[np.flatnonzero(one_step)[0]]
    shift = first - np.floor(first)
    base = np.rint(offset - shift)
    covered = one_step & (np.abs(offset - base - shift).max(axis=1) <= LATTICE_TOLERANCE)
    reach = int(np.ceil(radius / step)) + 2
    window = np.arange(-reach, reach + 2)
    offsets = np.stack(np.meshgrid(window, window, indexing='ij'), axis=-1).reshape(-1, 2)
    where = (offsets - shift) * step             # the sites relative to the tail (m)
    # The site index on a grid padded by the window, so that every stencil cell of a covered
    # arc's tail falls inside it (-1: no site there).
    tail = base[covered].astype(np.int64) - low
    pad_low = np.maximum(reach - tail.min(axis=0), 0)
    padded_shape = np.maximum(shape, tail.max(axis=0) + reach + 2) + pad_low
    padded = np.full(padded_shape, -1, dtype=np.int64)
    padded[pad_low[0]:pad_low[0] + shape[0], pad_low[1]:pad_low[1] + shape[1]] = index
    flat, width = padded.ravel(), padded_shape[1]
    move_code = np.full(gg.num_arcs, -1, dtype=np.int64)
    move_code[covered] = (unit[covered, 0].astype(np.int64) + 1) * 3 + unit[covered, 1] + 1
    found_arcs, found_sites = [], []
    for code in np.flatnonzero(np.bincount(move_code[covered], minlength=9)):
        head = np.array([code // 3 - 1, code % 3 - 1], dtype=float) * step
        near = point_segment_distance(where, np.zeros(2), head) <= radius
        stencil = offsets[near & (np.hypot(where[:, 0], where[:, 1]) > radius)]
        arcs = np.flatnonzero(move_code == code)
        cell = base[arcs].astype(np.int64) - low + pad_low
        site = flat[(cell[:, 0] * width + cell[:, 1])[:, None]
                    + (stencil[:, 0] * width + stencil[:, 1])[None, :]]
        hit = site >= 0
        found_arcs.append(np.broadcast_to(arcs[:, None], hit.shape)[hit])
        found_sites.append(site[hit])
    return covered, np.concatenate(found_arcs), np.concatenate(found_sites)
