"""Vectorised plane geometry shared by the sampled game: lattices, segment-point distances.

Points are ``(n, 2)`` float arrays in metres (map frame); segments are pairs of such arrays
``a[i] -> b[i]``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

Bounds = tuple[float, float, float, float]          # (min_x, min_y, max_x, max_y), metres


def lattice(bounds: Bounds, spacing: float) -> np.ndarray:
    """Square lattice of step ``spacing`` covering ``bounds``, centred in it (``(n, 2)``).

    Every point of ``bounds`` lies within ``spacing / sqrt(2)`` of a lattice point.
    """
    x0, y0, x1, y1 = bounds
    axes = []
    for low, high in ((x0, x1), (y0, y1)):
        count = max(int(np.ceil((high - low) / spacing - 1e-9)), 1)
        start = 0.5 * (low + high) - 0.5 * (count - 1) * spacing
        axes.append(start + spacing * np.arange(count))
    xs, ys = np.meshgrid(axes[0], axes[1])
    return np.column_stack([xs.ravel(), ys.ravel()])


def lattice_shape(bounds: Bounds, spacing: float) -> tuple[int, int]:
    """(rows, columns) of :func:`lattice` without building it (to bound sizes beforehand)."""
    x0, y0, x1, y1 = bounds
    return (max(int(np.ceil((y1 - y0) / spacing - 1e-9)), 1),
            max(int(np.ceil((x1 - x0) / spacing - 1e-9)), 1))


def polyline_length(points: np.ndarray) -> float:
    """Length (m) of the polyline through ``points`` (``(n, 2)``)."""
    return float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum())


def turning_radius(points: np.ndarray) -> float:
    """The tightest turn of the polyline through ``points`` (``(n, 2)``, m): the smallest
    radius of the circle through three consecutive vertices where it turns (inf if it never
    does). Vertices inside a straight stretch are skipped first, so points added along the
    segments do not change it. A polyline whose vertices lie on arcs of radius >= M and on
    straights tangent to them scores >= M; turning back on itself scores 0."""
    p = without_repeats(np.asarray(points, dtype=float).reshape(-1, 2))
    if p.shape[0] >= 3:
        d1, d2 = p[1:-1] - p[:-2], p[2:] - p[1:-1]
        through = (np.abs(cross(d1, d2)) <= 1e-12 * np.linalg.norm(d1, axis=1)
                   * np.linalg.norm(d2, axis=1)) & (np.einsum('ij,ij->i', d1, d2) > 0)
        p = p[np.concatenate([[True], ~through, [True]])]
    if p.shape[0] < 3:
        return math.inf
    u, v, w = p[:-2], p[1:-1], p[2:]
    a, b = np.linalg.norm(v - u, axis=1), np.linalg.norm(w - v, axis=1)
    c = np.linalg.norm(w - u, axis=1)
    twice_area = np.abs(cross(v - u, w - u))
    back = twice_area <= 1e-12 * a * b          # collinear but not straight through: reversing
    radius = a * b * c / (2 * np.where(back, 1.0, twice_area))
    return float(np.min(np.where(back, 0.0, radius)))


def cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The z component of ``u x v`` for planar vectors (broadcasting over leading axes)."""
    return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]


def without_repeats(points: np.ndarray) -> np.ndarray:
    """A polyline's points (``(n, 2)``) without consecutive repeats."""
    if points.shape[0] < 2:
        return points
    return points[np.concatenate([[True], np.any(points[1:] != points[:-1], axis=1)])]


def point_segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance from each point ``p[i]`` to segment ``a[i] b[i]`` (broadcasting; zero-length ok)."""
    ab = b - a
    ap = p - a
    denom = np.einsum('...i,...i->...', ab, ab)
    t = np.divide(np.einsum('...i,...i->...', ap, ab), denom,
                  out=np.zeros(np.broadcast_shapes(denom.shape, ap.shape[:-1])), where=denom > 0)
    t = np.clip(t, 0.0, 1.0)
    closest = a + t[..., None] * ab
    return np.linalg.norm(p - closest, axis=-1)


def segment_distance(a1: np.ndarray, b1: np.ndarray, a2: np.ndarray, b2: np.ndarray
                     ) -> np.ndarray:
    """Distance between segments ``a1[i] b1[i]`` and ``a2[i] b2[i]`` (0 where they cross)."""
    d1, d2 = b1 - a1, b2 - a2
    crossing = (cross(d1, a2 - a1) * cross(d1, b2 - a1) < 0) & \
        (cross(d2, a1 - a2) * cross(d2, b1 - a2) < 0)
    ends = np.minimum(np.minimum(point_segment_distance(a1, a2, b2),
                                 point_segment_distance(b1, a2, b2)),
                      np.minimum(point_segment_distance(a2, a1, b1),
                                 point_segment_distance(b2, a1, b1)))
    return np.where(crossing, 0.0, ends)


def group_positions(counts: np.ndarray) -> np.ndarray:
    """Each element's position within its group, for consecutive groups of ``counts``
    elements (``[0, 1, 0, 1, 2]`` for ``[2, 3]``)."""
    counts = np.asarray(counts, dtype=np.int64)
    return np.arange(int(counts.sum())) - np.repeat(np.cumsum(counts) - counts, counts)


def split_segments(a: np.ndarray, b: np.ndarray, max_length: float
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Cut every segment into equal pieces no longer than ``max_length``.

    Returns the pieces' starts, ends and the index of the segment each comes from.
    """
    length = np.linalg.norm(b - a, axis=1)
    pieces = np.maximum(np.ceil(length / max_length - 1e-12), 1).astype(np.int64)
    parent = np.repeat(np.arange(a.shape[0]), pieces)
    k = group_positions(pieces)
    n = pieces[parent][:, None]
    ab = (b - a)[parent]
    return a[parent] + ab * (k[:, None] / n), a[parent] + ab * ((k[:, None] + 1) / n), parent


@dataclass(frozen=True, eq=False)
class SegmentPieces:
    """Segments cut into pieces no longer than a radius, with a KD-tree of the pieces'
    midpoints: every point within the radius of a segment lies within ``reach`` of the
    midpoint of one of its pieces. ``parent``: the segment each piece comes from."""

    a: np.ndarray
    b: np.ndarray
    parent: np.ndarray
    tree: cKDTree
    reach: float

    @classmethod
    def of(cls, a: np.ndarray, b: np.ndarray, radius: float) -> SegmentPieces:
        """The pieces of the (at least one) segments ``a -> b`` for ``radius``."""
        pa, pb, parent = split_segments(a, b, radius)
        half = 0.5 * float(np.linalg.norm(pb - pa, axis=1).max())
        return cls(pa, pb, parent, cKDTree(0.5 * (pa + pb)), radius + half + 1e-12)

    def candidates(self, points: np.ndarray) -> np.ndarray:
        """For each point, how many pieces :func:`segments_near_points` weighs for it: an
        upper bound on its pairs, to size the work before it is done."""
        return np.asarray(self.tree.query_ball_point(points, self.reach, return_length=True),
                          dtype=np.int64)


def segments_near_points(a: np.ndarray, b: np.ndarray, points: np.ndarray, radius: float,
                         tree: cKDTree | None = None, pieces: SegmentPieces | None = None
                         ) -> tuple[np.ndarray, np.ndarray]:
    """All pairs ``(segment i, point j)`` with ``distance(points[j], a[i] b[i]) <= radius``.

    Without repeats, in no particular order. Long segments are split into pieces of length
    ``<= radius`` first (``pieces``: those already made for ``radius``), so a KD-tree ball of
    radius ``1.5 * radius`` around each piece's midpoint holds every candidate.
    """
    empty = np.zeros(0, dtype=np.int64)
    if a.shape[0] == 0 or points.shape[0] == 0:
        return empty, empty.copy()
    tree = cKDTree(points) if tree is None else tree
    pieces = SegmentPieces.of(a, b, radius) if pieces is None else pieces
    pa, pb, parent = pieces.a, pieces.b, pieces.parent
    candidates = pieces.tree.sparse_distance_matrix(tree, pieces.reach, output_type='ndarray')
    i, j = candidates['i'].astype(np.int64), candidates['j'].astype(np.int64)
    keep = point_segment_distance(points[j], pa[i], pb[i]) <= radius
    seg, pt = parent[i[keep]], j[keep]
    # Only segments cut into several pieces can meet a point twice.
    split = (np.bincount(parent, minlength=a.shape[0]) > 1)[seg]
    if not split.any():
        return seg, pt
    key = np.unique(seg[split] * np.int64(points.shape[0]) + pt[split])
    return (np.concatenate([seg[~split], key // points.shape[0]]),
            np.concatenate([pt[~split], key % points.shape[0]]))


def points_within(points: np.ndarray, centres: np.ndarray, radius: float,
                  tree: cKDTree | None = None) -> tuple[np.ndarray, np.ndarray]:
    """All pairs ``(point i, centre j)`` with ``|points[i] - centres[j]| <= radius``."""
    empty = np.zeros(0, dtype=np.int64)
    if points.shape[0] == 0 or centres.shape[0] == 0:
        return empty, empty.copy()
    tree = cKDTree(centres) if tree is None else tree
    pairs = cKDTree(points).sparse_distance_matrix(tree, radius, output_type='ndarray')
    return pairs['i'].astype(np.int64), pairs['j'].astype(np.int64)
