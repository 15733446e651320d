"""Where BLUE may drive: point and whole-segment collision checks, uniform free samples.

Two implementations of one :class:`FreeSpace` protocol, both vectorised:

- :class:`PolygonFreeSpace`: a shapely (Multi)Polygon, open (its boundary is not free).
  Points by ``shapely.contains_xy``; a segment is free when both ends are and it crosses no
  boundary edge (an STRtree of the boundary's edges).
- :class:`GridFreeSpace`: a boolean mask of free cells (row 0 = bottom). A segment is free
  when every cell it passes through is (the exact supercover: the cells it enters at each
  grid-line crossing), so no corner is cut. A free bounding box (a summed-area table) or a
  probe point inside an occupied cell decides most segments first, with the same answer.

Coordinates are metres in the map frame.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Protocol

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon
from shapely.strtree import STRtree

from .geometry import Bounds, group_positions
from .polygon import PolygonEnvironment

#: Largest number of grid-line crossings examined at once (bounds memory on long segments).
CROSSINGS_PER_CHUNK = 4_000_000
#: Cells between the points a segment is first probed at, and the most points per segment.
SAMPLE_STEP, MAX_SAMPLES = 2.0, 256
#: A probe this close to a grid line (in cells) decides nothing: rounding could put it in a
#: cell the segment only touches.
LINE_CLEARANCE = 1e-6


class FreeSpace(Protocol):
    """What graph builders and terminal attachment need of the free space."""

    @property
    def bounds(self) -> Bounds: ...

    @property
    def area(self) -> float: ...                                   # m^2 of free space

    def contains(self, xy: np.ndarray) -> np.ndarray: ...          # (n, 2) -> (n,) bool

    def segments_free(self, a: np.ndarray, b: np.ndarray) -> np.ndarray: ...   # (n,) bool

    def sample(self, rng: np.random.Generator, count: int) -> np.ndarray: ...  # (count, 2)


@dataclass(frozen=True, eq=False)
class PolygonFreeSpace:
    """The open region ``region`` (a Polygon or MultiPolygon, metres)."""

    region: Polygon | MultiPolygon
    _edges: STRtree = field(init=False, repr=False)

    def __post_init__(self) -> None:
        shapely.prepare(self.region)
        rings = shapely.get_rings(shapely.get_parts(self.region))
        coords = [np.asarray(r.coords) for r in rings]
        starts = np.concatenate([c[:-1] for c in coords]) if coords else np.zeros((0, 2))
        ends = np.concatenate([c[1:] for c in coords]) if coords else np.zeros((0, 2))
        object.__setattr__(self, '_edges', STRtree(shapely.linestrings(
            np.stack([starts, ends], axis=1))))

    @classmethod
    def from_environment(cls, env: PolygonEnvironment, vehicle_radius: float = 0.0
                         ) -> PolygonFreeSpace:
        """The free space of ``env`` shrunk by ``vehicle_radius`` (m)."""
        region = env.free_space
        if vehicle_radius > 0:
            region = region.buffer(-vehicle_radius)
        return cls(region)

    @property
    def bounds(self) -> Bounds:
        return tuple(self.region.bounds)  # type: ignore[return-value]

    @property
    def area(self) -> float:
        return float(self.region.area)

    def contains(self, xy: np.ndarray) -> np.ndarray:
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        return shapely.contains_xy(self.region, xy[:, 0], xy[:, 1])

    def segments_free(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        a = np.asarray(a, dtype=float).reshape(-1, 2)
        b = np.asarray(b, dtype=float).reshape(-1, 2)
        ok = self.contains(a) & self.contains(b)
        lines = shapely.linestrings(np.stack([a, b], axis=1))
        hits = self._edges.query(lines, predicate='intersects')
        ok[hits[0]] = False
        return ok

    def sample(self, rng: np.random.Generator, count: int) -> np.ndarray:
        return _rejection_sample(self, rng, count)


@dataclass(frozen=True, eq=False)
class GridFreeSpace:
    """Free cells ``free[row, col]`` of a grid with ``resolution`` m cells, corner ``origin``."""

    free: np.ndarray
    resolution: float
    origin: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self) -> None:
        free = np.ascontiguousarray(self.free, dtype=bool)
        free.setflags(write=False)
        object.__setattr__(self, 'free', free)

    @property
    def bounds(self) -> Bounds:
        x0, y0 = self.origin
        h, w = self.free.shape
        return x0, y0, x0 + w * self.resolution, y0 + h * self.resolution

    @property
    def area(self) -> float:
        return float(self.free.sum()) * self.resolution ** 2

    def _cells(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Cell coordinates (fractional: column u, row v) of map points."""
        return ((xy[..., 0] - self.origin[0]) / self.resolution,
                (xy[..., 1] - self.origin[1]) / self.resolution)

    def _free_at(self, col: np.ndarray, row: np.ndarray) -> np.ndarray:
        h, w = self.free.shape
        inside = (row >= 0) & (row < h) & (col >= 0) & (col < w)
        return self.free.ravel().take(np.where(inside, row * w + col, 0)) & inside

    def contains(self, xy: np.ndarray) -> np.ndarray:
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        u, v = self._cells(xy)
        return self._free_at(np.floor(u).astype(np.int64), np.floor(v).astype(np.int64))

    def segments_free(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        a = np.asarray(a, dtype=float).reshape(-1, 2)
        b = np.asarray(b, dtype=float).reshape(-1, 2)
        u0, v0 = self._cells(a)
        u1, v1 = self._cells(b)
        # Two shortcuts decide most segments exactly as the supercover would: a bounding box
        # of free cells (one cell of margin for rounding) frees it, and a point of it well
        # inside an occupied cell blocks it. The rest take the supercover.
        ok = self._box_free(u0, v0, u1, v1)
        rest = np.flatnonzero(~ok)
        if rest.size == 0:
            return ok
        u0, v0, u1, v1 = u0[rest], v0[rest], u1[rest], v1[rest]
        crossings = np.abs(np.floor(u1) - np.floor(u0)) + np.abs(np.floor(v1) - np.floor(v0)) + 2
        cumulative = np.cumsum(crossings)
        cuts = np.searchsorted(cumulative, CROSSINGS_PER_CHUNK
                               * np.arange(1, int(cumulative[-1] // CROSSINGS_PER_CHUNK) + 1))
        edges = np.unique(np.concatenate([[0], cuts, [rest.size]]))
        for start, end in zip(edges[:-1], edges[1:]):
            part = np.arange(start, end)
            part = part[~self._sample_blocked(u0[part], v0[part], u1[part], v1[part])]
            ok[rest[part]] = self._supercover_free(u0[part], v0[part], u1[part], v1[part])
        return ok

    @cached_property
    def _occupied_below(self) -> np.ndarray:
        """``S[r, c]``: how many of the cells ``[0, r) x [0, c)`` are occupied."""
        h, w = self.free.shape
        table = np.zeros((h + 1, w + 1), dtype=np.int32)
        np.cumsum(np.cumsum(~self.free, axis=0, dtype=np.int32), axis=1, out=table[1:, 1:])
        return table

    def _box_free(self, u0: np.ndarray, v0: np.ndarray, u1: np.ndarray,
                  v1: np.ndarray) -> np.ndarray:
        """Whether each segment's cell box, grown by one cell, lies in the grid and is free."""
        h, w = self.free.shape
        with np.errstate(invalid='ignore'):
            c0, c1 = np.floor(np.minimum(u0, u1)) - 1, np.floor(np.maximum(u0, u1)) + 2
            r0, r1 = np.floor(np.minimum(v0, v1)) - 1, np.floor(np.maximum(v0, v1)) + 2
            inside = (c0 >= 0) & (r0 >= 0) & (c1 <= w) & (r1 <= h)
        c0, c1, r0, r1 = (np.where(inside, x, 0).astype(np.int64) for x in (c0, c1, r0, r1))
        table = self._occupied_below
        occupied = table[r1, c1] - table[r0, c1] - table[r1, c0] + table[r0, c0]
        return inside & (occupied == 0)

    def _sample_blocked(self, u0: np.ndarray, v0: np.ndarray, u1: np.ndarray,
                        v1: np.ndarray) -> np.ndarray:
        """Whether a point of each segment, one every :data:`SAMPLE_STEP` cells and farther
        than :data:`LINE_CLEARANCE` from every grid line, lies in an occupied cell (so the
        segment passes through it)."""
        n = u0.size
        samples = np.ceil(np.maximum(np.abs(u1 - u0), np.abs(v1 - v0)) / SAMPLE_STEP)
        count = np.clip(samples, 1, MAX_SAMPLES).astype(np.int64)
        owner = np.repeat(np.arange(n), count)
        t = (group_positions(count) + 0.5) / count[owner]
        u, v = u0[owner] + t * (u1 - u0)[owner], v0[owner] + t * (v1 - v0)[owner]
        col, row = np.floor(u), np.floor(v)
        clear = (np.minimum(u - col, col + 1 - u) > LINE_CLEARANCE) \
            & (np.minimum(v - row, row + 1 - v) > LINE_CLEARANCE)
        blocked = clear & ~self._free_at(col.astype(np.int64), row.astype(np.int64))
        return np.bincount(owner[blocked], minlength=n) > 0

    def _supercover_free(self, u0: np.ndarray, v0: np.ndarray, u1: np.ndarray,
                         v1: np.ndarray) -> np.ndarray:
        """Whether every cell each segment (in cell units) passes through is free.

        A segment passes through its first cell and through the cell it enters at each grid
        line it crosses; where a crossing meets a grid corner, the cell whose lower-left
        corner that is counts too (a cell it only touches). No sort: each crossing names its
        cells."""
        n = u0.size
        du, dv = u1 - u0, v1 - v0
        owners = [np.arange(n)]
        cols, rows = [_cell_after(u0, du)], [_cell_after(v0, dv)]
        for p0, p1, dp, q0, dq, along, across in ((u0, u1, du, v0, dv, cols, rows),
                                                  (v0, v1, dv, u0, du, rows, cols)):
            low, high = np.minimum(p0, p1), np.maximum(p0, p1)
            first = np.floor(low) + 1                 # grid lines strictly after the start ...
            count = np.maximum(np.ceil(high) - first, 0).astype(np.int64)   # ... before the end
            owner = np.repeat(np.arange(n), count)
            line = first[owner] + group_positions(count)
            q = q0[owner] + (line - p0[owner]) / dp[owner] * dq[owner]
            line_cell = line.astype(np.int64)
            owners += [owner, owner]
            along += [np.where(dp[owner] > 0, line_cell, line_cell - 1), line_cell]
            across += [_cell_after(q, dq[owner]), np.floor(q).astype(np.int64)]
        ok = np.ones(n, dtype=bool)
        ok[np.concatenate(owners)[~self._free_at(np.concatenate(cols),
                                                  np.concatenate(rows))]] = False
        return ok

    def polygon(self, grow: float = 0.0) -> Polygon | MultiPolygon:
        """The union of the closed free cells, each grown by ``grow`` m on every side (a small
        ``grow`` joins cells that meet only at a corner): runs of free cells along each row
        as rectangles, merged."""
        padded = np.pad(self.free, ((0, 0), (1, 1)))
        change = np.diff(padded.astype(np.int8), axis=1)
        rows, begins = np.nonzero(change == 1)
        _, ends = np.nonzero(change == -1)
        x0, y0 = self.origin
        r = self.resolution
        boxes = shapely.box(x0 + begins * r - grow, y0 + rows * r - grow,
                            x0 + ends * r + grow, y0 + (rows + 1) * r + grow)
        return shapely.union_all(boxes)

    def sample(self, rng: np.random.Generator, count: int) -> np.ndarray:
        """Uniform over the free cells' area: a free cell uniformly, then a point in it."""
        rows, cols = np.nonzero(self.free)
        if rows.size == 0:
            return np.zeros((0, 2))
        pick = rng.integers(0, rows.size, size=count)
        jitter = rng.random((count, 2))
        return np.column_stack([self.origin[0] + (cols[pick] + jitter[:, 0]) * self.resolution,
                                self.origin[1] + (rows[pick] + jitter[:, 1]) * self.resolution])


def _cell_after(p: np.ndarray, dp: np.ndarray) -> np.ndarray:
    """The cell index (along one axis) just after coordinate ``p`` moving by ``dp``."""
    return np.where(dp < 0, np.ceil(p) - 1, np.floor(p)).astype(np.int64)


def _rejection_sample(space: FreeSpace, rng: np.random.Generator, count: int) -> np.ndarray:
    """``count`` points uniform over ``space`` by rejection from its bounding box."""
    x0, y0, x1, y1 = space.bounds
    box_area = max((x1 - x0) * (y1 - y0), 1e-300)
    accept = max(space.area / box_area, 1e-6)
    out: list[np.ndarray] = []
    have = 0
    for _ in range(10_000):
        if have >= count:
            break
        batch = int(min(max((count - have) / accept * 1.2, 64), 5_000_000))
        pts = np.column_stack([rng.uniform(x0, x1, batch), rng.uniform(y0, y1, batch)])
        pts = pts[space.contains(pts)]
        out.append(pts)
        have += pts.shape[0]
    points = np.concatenate(out) if out else np.zeros((0, 2))
    return points[:count]
