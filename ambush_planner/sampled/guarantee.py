"""A bound that holds in the continuous world: what an ambush *anywhere* on the map can get
against BLUE's route distribution (metres, map frame).

An ambush at a point x with reward alpha(x) catches route r when r passes within R of x, so it
gets ``alpha(x) P(x)`` with ``P(x)`` the total probability of the routes within R of x (a
route counts once, however often it enters). Cover the map with square cells of side delta
and centre y: every x of a cell lies within ``rho = delta / sqrt(2)`` of y, a route within R of
x is within ``R + rho`` of y, and alpha(x) is at most the largest alpha on the disc of radius
rho around y. So every cell has the upper bound

    U(cell) = alphā(y, rho) * P_{R + rho}(y)   >=   max over x in the cell of alpha(x) P(x),

and its centre the attained value ``L(cell) = alpha(y) P_R(y)`` (an actual ambush point). The
bound is refined by branch and bound: cells whose U exceeds the best L found by more than a
tolerance are split in four, down to a smallest cell. The result brackets RED's best
continuous reply: ``attained <= best reply <= value``. Points of the map count whether BLUE
can drive there or not; a safe zone counts only where a whole disc lies inside it.

k ambushes get at most k times the single-ambush bound (nothing keeps RED's ambushes apart
in the continuous game: they may stand arbitrarily close together, so k times the best point
is also attained).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import shapely
from shapely.geometry import Polygon

from ..geometry import lattice, lattice_shape, point_segment_distance, segments_near_points
from .sites import RewardField

#: Largest number of cells examined at one refinement level (coarser cells beyond it).
MAX_CELLS = 2_000_000
#: Cells are refined while their bound exceeds the best attained value by more than this.
REFINE_TOLERANCE = 1e-3
#: Coarsest cell side, in units of R, and smallest, in units of the requested spacing.
START_SPACING = 0.5
MAX_LEVELS = 12


@dataclass(frozen=True)
class Guarantee:
    """``value``: the upper bound (what :attr:`SampledPlan.guaranteed_value` reports);
    ``attained``: what an ambush at ``worst`` (m) actually gets, a lower bound on RED's best
    continuous reply; ``spacing``: the smallest cell side used (m); ``levels``: refinements."""

    value: float
    attained: float
    worst: tuple[float, float] | None
    spacing: float
    levels: int


@dataclass(frozen=True, eq=False)
class _Routes:
    """Distinct route segments and which routes use them."""

    a: np.ndarray
    b: np.ndarray
    uses: sp.csr_matrix            # routes x segments, 1 where a route uses a segment
    probs: np.ndarray

    def loads(self, points: np.ndarray, outer: float, inner: float) -> tuple[np.ndarray, np.ndarray]:
        """Probability of the routes within ``outer`` and within ``inner`` of each point."""
        seg, pt = segments_near_points(self.a, self.b, points, outer)
        close = point_segment_distance(points[pt], self.a[seg], self.b[seg]) <= inner
        out = []
        for keep in (np.ones(seg.size, dtype=bool), close):
            near = sp.csr_matrix((np.ones(int(keep.sum())), (seg[keep], pt[keep])),
                                 shape=(self.a.shape[0], points.shape[0]))
            caught = (self.uses @ near).tocsr()
            caught.data[:] = 1.0                      # a route counts once
            out.append(caught.T @ self.probs)
        return out[0], out[1]


def continuous_guarantee(routes: list[tuple[float, np.ndarray]], rewards: RewardField,
                         region: Polygon, radius: float, spacing: float,
                         num_ambushes: int = 1) -> Guarantee:
    """Bracket RED's best continuous reply to ``routes`` ``(probability, polyline (N, 2))``:
    cells are refined down to side ``spacing`` (m) at most (see the module docstring)."""
    if not routes:
        return Guarantee(value=0.0, attained=0.0, worst=None, spacing=spacing, levels=0)
    data = _distinct_segments(routes)
    lo = np.minimum(data.a.min(axis=0), data.b.min(axis=0)) - 2 * radius
    hi = np.maximum(data.a.max(axis=0), data.b.max(axis=0)) + 2 * radius
    rx0, ry0, rx1, ry1 = region.bounds
    bounds = (max(lo[0], rx0), max(lo[1], ry0), min(hi[0], rx1), min(hi[1], ry1))
    delta = max(START_SPACING * radius, spacing)
    rows, cols = lattice_shape(bounds, delta)
    if rows * cols > MAX_CELLS:
        delta *= math.sqrt(rows * cols / MAX_CELLS) * 1.01
    centres = lattice(bounds, delta)
    best, best_at = 0.0, None
    pruned_bound = 0.0
    level = 0
    while True:
        rho = delta / math.sqrt(2)
        centres = centres[shapely.intersects_xy(region.buffer(rho), centres[:, 0], centres[:, 1])]
        outer, inner = data.loads(centres, radius + rho, radius)
        upper = rewards.upper(centres, rho) * outer
        in_region = shapely.intersects_xy(region, centres[:, 0], centres[:, 1])
        attained = np.where(in_region, rewards.at(centres) * inner, 0.0)
        if attained.size and attained.max() > best:
            j = int(np.argmax(attained))
            best, best_at = float(attained[j]), (float(centres[j, 0]), float(centres[j, 1]))
        refine = upper > best + REFINE_TOLERANCE
        last = delta / 2 < spacing * (1 - 1e-9) or level >= MAX_LEVELS or not refine.any() \
            or 4 * int(refine.sum()) > MAX_CELLS
        if last:
            bound = max(pruned_bound, float(upper.max(initial=0.0)), best)
            break
        pruned_bound = max(pruned_bound, float(upper[~refine].max(initial=0.0)))
        quarter = delta / 4
        offsets = np.array([[-quarter, -quarter], [quarter, -quarter],
                            [-quarter, quarter], [quarter, quarter]])
        centres = (centres[refine][:, None, :] + offsets[None]).reshape(-1, 2)
        delta /= 2
        level += 1
    k = num_ambushes
    return Guarantee(value=k * bound, attained=k * best, worst=best_at, spacing=delta,
                     levels=level)


def route_exposure(routes: list[tuple[float, np.ndarray]], points: np.ndarray,
                   radius: float) -> np.ndarray:
    """``P(x)`` at each of ``points``: the total probability of the routes passing within
    ``radius`` (m) of it, a route counting once (what an ambush there gets, reward 1)."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    if not routes or points.shape[0] == 0:
        return np.zeros(points.shape[0])
    return _distinct_segments(routes).loads(points, radius, radius)[1]


def _distinct_segments(routes: list[tuple[float, np.ndarray]]) -> _Routes:
    """Routes share most segments: keep each once, with a route-segment incidence matrix."""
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
    return _Routes(a=ends[:, :2], b=ends[:, 2:], uses=uses,
                   probs=np.array([p for p, _ in routes], dtype=float))
