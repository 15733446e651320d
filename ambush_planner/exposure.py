"""The exposure of a route distribution: what one ambush *anywhere* on the map gets against it
(metres, map frame). Independent of any solver: it knows the routes, the reach R, where RED
may stand and RED's reward, nothing of the sites or graphs a planner used.

An ambush at a point x with reward alpha(x) catches route r when r passes within R of x (the
closed disc; exact point-segment distances), so it gets ``alpha(x) P(x)``, ``P(x)`` the total
probability of the routes within R of x (a route counts once, however often it enters). The
exposure is the supremum of ``alpha(x) P(x)`` over the region RED may stand in.

It is bracketed by branch and bound over square cells. A cell of side delta and centre y holds
only points within ``rho = delta / sqrt(2)`` of y, so a route within R of one of them is within
``R + rho`` of y, and alpha there is at most the largest alpha on the disc of radius rho:

    U(cell) = alphā(y, rho) * P_{R + rho}(y)   >=   max over x in the cell of alpha(x) P(x),

and the centre is an actual ambush point, ``L(cell) = alpha(y) P_R(y)``. Cells whose U exceeds
the best L found (by more than ``tolerance``) are split in four, down to a smallest side; the
others are settled. ``P`` is piecewise constant on the arrangement of the routes' R
neighbourhoods, so as cells shrink U falls to the largest value of the pieces the cell
touches: the two bounds meet as soon as every cell is smaller than the gaps between
neighbourhoods that do not meet. They stay apart only where the maximum is attained on a set
of measure zero (two routes exactly 2R apart: the points between them at distance R of both),
where the upper bound is the exposure and the lower one misses it.

k ambushes get at most k times the single-ambush exposure (nothing keeps continuous ambushes
apart: they may stand together, so k times the best point is also attained).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np
import scipy.sparse as sp
import shapely
from shapely.geometry import Polygon

from .geometry import (SegmentPieces, group_positions, lattice, lattice_shape,
                       point_segment_distance, segment_distance, segments_near_points,
                       split_segments)

#: Route distributions: ``(probability, polyline (N, 2) in metres)`` per route.
Routes = list[tuple[float, np.ndarray]]
#: Coarsest cell side, in units of R.
START_SPACING = 0.5
#: Smallest cell side by default, in units of R (cells settle where neighbourhoods more than
#: about this far apart meet nothing; see the module docstring).
MIN_SPACING = 1 / 16384
#: Cells are refined while their bound exceeds the best attained value by more than this.
TOLERANCE = 1e-9
#: Route segments are cut into pieces no longer than this (in units of R) for the pair test.
PIECE = 0.25
#: Most pairs of (route, piece) examined by the pair test at one level, and most (route,
#: piece) pairs near a cell for it to be examined (beyond, the cell keeps the plain bound).
PAIR_BUDGET = 4_000_000
MAX_NEAR = 400
#: Most cells examined at one level (a level beyond it stops the refinement there, soundly).
MAX_CELLS = 4_000_000
#: Cells evaluated together (bounds the memory of the sparse incidence products).
CHUNK = 200_000
#: Most candidate (segment piece, cell) pairs evaluated together: a few hundred MB of arrays.
MAX_PAIRS = 4_000_000
#: Relative slack of distance comparisons (floating point): the upper bound counts a route
#: within ``(R + rho)(1 + ROUNDING)``, an attained point one within ``R (1 + ROUNDING)``.
ROUNDING = 1e-12
#: Unsettled cells (the highest bounds) of each level whose routes' closest approaches are
#: tried as ambush points.
WITNESS_CELLS = 8
#: Of the routes near such a cell, those of at most this many distinct piece sets (the most
#: probable) are paired for witnesses: as many as the continuous game hands out between poses
#: at most, whose maximum may sit on a set of measure zero; hundreds of distinct (smoothed)
#: routes of an LP would give a hundred thousand pairs per cell, where their maximum is
#: reached on open sets the cells find.
MAX_WITNESS_KINDS = 32


class Rewards(Protocol):
    """RED's reward alpha(x) in 0..1 (see :class:`~ambush_planner.sampled.RewardField`)."""

    def at(self, xy: np.ndarray) -> np.ndarray:
        """alpha at the points ``xy`` ``(n, 2)``."""

    def upper(self, xy: np.ndarray, radius: float) -> np.ndarray:
        """An upper bound on alpha over the disc of ``radius`` (m) around each point."""


class UniformRewards:
    """alpha = 1 everywhere (no reward layer, no safe zone)."""

    def at(self, xy: np.ndarray) -> np.ndarray:
        return np.ones(np.asarray(xy).reshape(-1, 2).shape[0])

    def upper(self, xy: np.ndarray, radius: float) -> np.ndarray:
        return self.at(xy)


@dataclass(frozen=True)
class Exposure:
    """RED's best reply with ``k`` ambushes anywhere, bracketed.

    ``value``: the sound upper bound; ``attained``: what ambushes at ``worst`` (m) actually get
    (a lower bound); ``spacing``: the smallest cell side reached (m); ``levels``: refinements;
    ``cells``: cells evaluated; ``settled``: whether every cell was settled (``value`` is then
    within ``tolerance`` of ``attained``)."""

    value: float
    attained: float
    worst: tuple[float, float] | None
    spacing: float
    levels: int
    cells: int = 0
    settled: bool = True

    @property
    def gap(self) -> float:
        """``value - attained``: how far the bracket is from exact."""
        return self.value - self.attained


@dataclass(frozen=True, eq=False)
class _Segments:
    """Distinct route segments and which routes use them."""

    a: np.ndarray
    b: np.ndarray
    uses: sp.csr_matrix            # routes x segments, 1 where a route uses a segment
    probs: np.ndarray

    def loads(self, points: np.ndarray, outer: float, inner: float
              ) -> tuple[np.ndarray, np.ndarray]:
        """Probability of the routes within ``outer`` and within ``inner`` of each point."""
        outs, ins = [], []
        # Points in runs of at most CHUNK, and of at most MAX_PAIRS candidate pairs (hundreds
        # of routes over one point would otherwise take gigabytes).
        pieces = SegmentPieces.of(self.a, self.b, outer) if self.a.shape[0] else None
        pairs = np.cumsum(pieces.candidates(points) if pieces is not None
                          else np.zeros(points.shape[0], dtype=np.int64))
        first = 0
        while first < points.shape[0]:
            done = 0 if first == 0 else pairs[first - 1]
            last = int(np.searchsorted(pairs, done + MAX_PAIRS, side='right'))
            last = min(max(last, first + 1), first + CHUNK)
            o, i = self._loads(points[first:last], outer, inner, pieces)
            outs.append(o)
            ins.append(i)
            first = last
        if not outs:
            return np.zeros(0), np.zeros(0)
        return np.concatenate(outs), np.concatenate(ins)

    def _loads(self, points: np.ndarray, outer: float, inner: float,
               pieces: SegmentPieces | None) -> tuple[np.ndarray, np.ndarray]:
        seg, pt = segments_near_points(self.a, self.b, points, outer, pieces=pieces)
        close = point_segment_distance(points[pt], self.a[seg], self.b[seg]) <= inner
        out = []
        for keep in (np.ones(seg.size, dtype=bool), close):
            near = sp.csr_matrix((np.ones(int(keep.sum())), (seg[keep], pt[keep])),
                                 shape=(self.a.shape[0], points.shape[0]))
            caught = (self.uses @ near).tocsr()
            caught.data[:] = 1.0                      # a route counts once
            out.append(caught.T @ self.probs)
        return out[0], out[1]


    def joint(self, points: np.ndarray, outer: float, radius: float) -> np.ndarray:
        """For each cell (centre ``points``, every point within ``outer - radius`` of it): an
        upper bound on the probability caught by one ambush in it that counts two routes
        together only if pieces of them near the cell come within ``2 radius`` of each other
        (an ambush catching both is within ``radius`` of a piece of each). The caught routes
        of any point are pairwise such partners, so they are some route r and partners of r:
        the bound is the largest ``p_r + sum of r's partners' p`` over the routes near.
        Cells are examined in the order given while the work stays within
        :data:`PAIR_BUDGET` pairs, those with more than :data:`MAX_NEAR` (route, piece) pairs
        near not at all; the others get ``inf`` (no bound)."""
        result = np.full(points.shape[0], np.inf)
        seg, pt = segments_near_points(self.a, self.b, points, outer)
        by_piece = self.uses.tocsc()
        count = np.diff(by_piece.indptr)[seg]
        first = np.repeat(by_piece.indptr[seg], count)
        within = group_positions(count)
        route = by_piece.indices[first + within]
        piece, cell = np.repeat(seg, count), np.repeat(pt, count)
        size = np.bincount(cell, minlength=points.shape[0])
        work = np.where(size <= MAX_NEAR, size.astype(np.int64) ** 2, 0)
        chosen = (size <= MAX_NEAR) & (np.cumsum(work) <= PAIR_BUDGET)
        keep = chosen[cell]
        route, piece, cell = route[keep], piece[keep], cell[keep]
        order = np.argsort(cell, kind='stable')
        route, piece, cell = route[order], piece[order], cell[order]
        kept = np.where(chosen, size, 0)
        start = np.cumsum(kept) - kept
        n = size[cell]
        i = np.repeat(np.arange(cell.size), n)
        j = start[cell[i]] + group_positions(n)
        keep = route[i] < route[j]
        i, j = i[keep], j[keep]
        # Routes share pieces: measure each pair of distinct pieces once.
        n_pieces = np.int64(self.a.shape[0])
        first, second = np.minimum(piece[i], piece[j]), np.maximum(piece[i], piece[j])
        pairs, which = np.unique(first * n_pieces + second, return_inverse=True)
        lo, hi = pairs // n_pieces, pairs % n_pieces
        close = (segment_distance(self.a[lo], self.b[lo], self.a[hi], self.b[hi])
                 <= 2 * radius * (1 + ROUNDING))[which.ravel()]
        # (cell, route) pairs and (cell, route, partner) links as sorted integer keys.
        n_routes = np.int64(self.probs.size)
        key = np.unique(cell * n_routes + route)
        if key.size == 0:
            result[chosen] = 0.0
            return result
        total = self.probs[key % n_routes]
        link = np.unique((cell[i[close]] * n_routes + route[i[close]]) * n_routes
                         + route[j[close]])
        if link.size:
            pair, partner = link // n_routes, link % n_routes
            mate = (pair // n_routes) * n_routes + partner          # partners both ways
            np.add.at(total, np.searchsorted(key, pair), self.probs[partner])
            np.add.at(total, np.searchsorted(key, mate), self.probs[pair % n_routes])
        best = np.zeros(points.shape[0])
        np.maximum.at(best, key // n_routes, total)
        result[chosen] = best[chosen]
        return result


def exposure(routes: Routes, radius: float, region: Polygon, rewards: Rewards | None = None,
             *, min_spacing: float | None = None, tolerance: float = TOLERANCE,
             num_ambushes: int = 1) -> Exposure:
    """Bracket the exposure of ``routes`` to ``num_ambushes`` ambushes of reach ``radius`` (m)
    standing anywhere in ``region`` (see the module docstring); cells are refined down to side
    ``min_spacing`` (m; default :data:`MIN_SPACING` R)."""
    rewards = UniformRewards() if rewards is None else rewards
    smallest = MIN_SPACING * radius if min_spacing is None else min_spacing
    if not routes:
        return Exposure(value=0.0, attained=0.0, worst=None, spacing=smallest, levels=0)
    data = _segments(routes, PIECE * radius)
    delta = max(START_SPACING * radius, smallest)
    reach = radius + delta
    lo = np.minimum(data.a.min(axis=0), data.b.min(axis=0)) - reach
    hi = np.maximum(data.a.max(axis=0), data.b.max(axis=0)) + reach
    rx0, ry0, rx1, ry1 = region.bounds
    bounds = (max(lo[0], rx0), max(lo[1], ry0), min(hi[0], rx1), min(hi[1], ry1))
    if bounds[0] > bounds[2] or bounds[1] > bounds[3]:
        return Exposure(value=0.0, attained=0.0, worst=None, spacing=delta, levels=0)
    rows, cols = lattice_shape(bounds, delta)
    if rows * cols > MAX_CELLS:
        delta *= math.sqrt(rows * cols / MAX_CELLS) * 1.01
    centres = lattice(bounds, delta)
    best, best_at = 0.0, None
    pruned, level, cells = 0.0, 0, 0
    while True:
        rho = delta / math.sqrt(2)
        centres = centres[shapely.intersects_xy(region.buffer(rho), centres[:, 0],
                                                centres[:, 1])]
        cells += centres.shape[0]
        outer, inner = data.loads(centres, (radius + rho) * (1 + ROUNDING),
                                  radius * (1 + ROUNDING))
        reward_up = rewards.upper(centres, rho)
        upper = reward_up * outer
        open_ = np.flatnonzero(upper > best + tolerance)
        open_ = open_[np.argsort(-upper[open_], kind='stable')]
        if open_.size:
            upper[open_] = np.minimum(upper[open_], reward_up[open_] * data.joint(
                centres[open_], (radius + rho) * (1 + ROUNDING), radius))
        in_region = shapely.intersects_xy(region, centres[:, 0], centres[:, 1])
        attained = np.where(in_region, rewards.at(centres) * inner, 0.0)
        if attained.size and attained.max() > best:
            j = int(np.argmax(attained))
            best, best_at = float(attained[j]), (float(centres[j, 0]), float(centres[j, 1]))
        refine = upper > best + tolerance
        if refine.any():
            open_cells = np.flatnonzero(refine)
            top = open_cells[np.argsort(-upper[open_cells], kind='stable')[:WITNESS_CELLS]]
            points = _witnesses(data, centres[top], radius, rho)
            points = points[shapely.intersects_xy(region, points[:, 0], points[:, 1])]
            if points.shape[0]:
                take = rewards.at(points) * data.loads(points, radius * (1 + ROUNDING),
                                                       radius * (1 + ROUNDING))[1]
                j = int(np.argmax(take))
                if take[j] > best:
                    best, best_at = float(take[j]), (float(points[j, 0]), float(points[j, 1]))
                    refine = upper > best + tolerance
        # Cells settled earlier may fall below the final best; only those above it count.
        pruned = max(pruned, float(upper[~refine].max(initial=0.0)))
        if not refine.any():
            bound, settled = max(pruned, best), True
            break
        if delta / 2 < smallest * (1 - 1e-9) or 4 * int(refine.sum()) > MAX_CELLS:
            bound, settled = max(pruned, float(upper[refine].max()), best), False
            break
        quarter = delta / 4
        offsets = np.array([[-quarter, -quarter], [quarter, -quarter],
                            [-quarter, quarter], [quarter, quarter]])
        centres = (centres[refine][:, None, :] + offsets[None]).reshape(-1, 2)
        delta /= 2
        level += 1
    k = num_ambushes
    return Exposure(value=k * bound, attained=k * best, worst=best_at, spacing=delta,
                    levels=level, cells=cells, settled=settled)


def _witnesses(data: _Segments, centres: np.ndarray, radius: float, rho: float
               ) -> np.ndarray:
    """Ambush points to try near unsettled cells: for every two routes passing within
    ``R + rho`` of a cell's centre, the midpoint of their closest approach near it (where the
    maximum sits when it is attained on a set of measure zero, e.g. routes exactly 2R apart),
    each point once, in the order first found. Routes that share their pieces near a cell
    (hundreds of a stopped solve's routes share the graph's arcs) give the same points: each
    pair of distinct piece sets is measured once, of the :data:`MAX_WITNESS_KINDS` most
    probable sets. Witnesses only raise the attained value: any subset is sound."""
    points: dict[tuple[float, float], None] = {}
    for y in centres:
        disc = shapely.Point(y).buffer(radius + 2 * rho)
        seg, _ = segments_near_points(data.a, data.b, y[None], radius + rho)
        routes = np.unique(data.uses[:, seg].nonzero()[0])
        kinds: dict[tuple[int, ...], int] = {}
        parts, kind = [], []
        for r in routes:
            mine = seg[data.uses[r, seg].toarray().ravel() > 0]
            key = tuple(mine.tolist())
            if key not in kinds:
                kinds[key] = len(parts)
                lines = shapely.multilinestrings([[data.a[i], data.b[i]] for i in mine])
                parts.append(shapely.intersection(lines, disc))
            kind.append(kinds[key])
        kind = _most_probable(kind, data.probs[routes], MAX_WITNESS_KINDS)
        for a, b in _kind_pairs(kind):
            first, second = parts[a], parts[b]
            if first.is_empty or second.is_empty:
                continue
            line = shapely.shortest_line(first, second)
            if line is not None and shapely.length(line) <= 2 * radius * (1 + ROUNDING):
                x, y_ = shapely.get_coordinates(line).mean(axis=0)
                points.setdefault((float(x), float(y_)), None)
    return np.array(list(points), dtype=float).reshape(-1, 2)


def _kind_pairs(kind: list[int]) -> list[tuple[int, int]]:
    """The distinct ``(kind[i], kind[j])``, ``i < j``, in the order of their first ``(i, j)``:
    a kind's pairs all appear first at its first route, so only those routes are scanned."""
    firsts: dict[int, int] = {}
    for position, a in enumerate(kind):
        firsts.setdefault(a, position)
    pairs = []
    for a, position in firsts.items():
        pairs += [(a, b) for b in dict.fromkeys(kind[position + 1:])]
    return pairs


def _most_probable(kind: list[int], probs: np.ndarray, most: int) -> list[int]:
    """``kind`` (each route's piece set, in route order) restricted to the routes of the
    ``most`` piece sets of highest total probability (ties: the first found), order kept."""
    if len(set(kind)) <= most:
        return kind
    total = np.bincount(kind, weights=probs)
    kept = set(np.argsort(-total, kind='stable')[:most].tolist())
    return [k for k in kind if k in kept]


def route_exposure(routes: Routes, points: np.ndarray, radius: float) -> np.ndarray:
    """``P(x)`` at each of ``points``: the total probability of the routes passing within
    ``radius`` (m) of it, a route counting once (what an ambush there gets, reward 1)."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    if not routes or points.shape[0] == 0:
        return np.zeros(points.shape[0])
    return _segments(routes).loads(points, radius, radius)[1]


def _segments(routes: Routes, piece: float | None = None) -> _Segments:
    """Routes share most segments: keep each once, with a route-segment incidence matrix;
    cut into pieces no longer than ``piece`` (m) if given."""
    pieces_a, pieces_b, owner = [], [], []
    for r, (_, pts) in enumerate(routes):
        pts = np.asarray(pts, dtype=float).reshape(-1, 2)
        a, b = (pts[:-1], pts[1:]) if len(pts) > 1 else (pts, pts)
        pieces_a.append(a)
        pieces_b.append(b)
        owner.append(np.full(a.shape[0], r))
    a, b = np.concatenate(pieces_a), np.concatenate(pieces_b)
    ends, seg_of = np.unique(np.hstack([a, b]), axis=0, return_inverse=True)
    rows = np.concatenate(owner)
    uses = sp.csr_matrix((np.ones(rows.size), (rows, seg_of.ravel())),
                         shape=(len(routes), ends.shape[0]))
    uses.data[:] = 1.0
    a, b = ends[:, :2], ends[:, 2:]
    if piece is not None:
        a, b, parent = split_segments(a, b, piece)
        uses = uses[:, parent].tocsr()
    return _Segments(a=a, b=b, uses=uses,
                     probs=np.array([p for p, _ in routes], dtype=float))
