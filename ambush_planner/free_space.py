"""Where BLUE may drive: point and whole-segment collision checks, uniform free samples.

Two implementations of one :class:`FreeSpace` protocol, both vectorised:

- :class:`PolygonFreeSpace`: a shapely (Multi)Polygon, open (its boundary is not free).
  Points by ``shapely.contains_xy``; a segment is free when both ends are and it crosses no
  boundary edge (an STRtree of the boundary's edges).
- :class:`GridFreeSpace`: a boolean mask of free cells (row 0 = bottom). A segment is free
  when every cell it passes through is (the exact supercover: the cells between consecutive
  crossings of grid lines), so no corner is cut.

Coordinates are metres in the map frame.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon
from shapely.strtree import STRtree

from .geometry import Bounds
from .polygon import PolygonEnvironment

#: Largest number of grid-line crossings examined at once (bounds memory on long segments).
CROSSINGS_PER_CHUNK = 4_000_000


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
        out = np.zeros(row.shape, dtype=bool)
        out[inside] = self.free[row[inside], col[inside]]
        return out

    def contains(self, xy: np.ndarray) -> np.ndarray:
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        u, v = self._cells(xy)
        return self._free_at(np.floor(u).astype(np.int64), np.floor(v).astype(np.int64))

    def segments_free(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        a = np.asarray(a, dtype=float).reshape(-1, 2)
        b = np.asarray(b, dtype=float).reshape(-1, 2)
        ok = np.ones(a.shape[0], dtype=bool)
        if a.shape[0] == 0:
            return ok
        u0, v0 = self._cells(a)
        u1, v1 = self._cells(b)
        crossings = np.abs(np.floor(u1) - np.floor(u0)) + np.abs(np.floor(v1) - np.floor(v0)) + 2
        cumulative = np.cumsum(crossings)
        cuts = np.searchsorted(cumulative, CROSSINGS_PER_CHUNK
                               * np.arange(1, int(cumulative[-1] // CROSSINGS_PER_CHUNK) + 1))
        edges = np.unique(np.concatenate([[0], cuts, [a.shape[0]]]))
        for start, end in zip(edges[:-1], edges[1:]):
            ok[start:end] = self._supercover_free(u0[start:end], v0[start:end],
                                                  u1[start:end], v1[start:end])
        return ok

    def _supercover_free(self, u0: np.ndarray, v0: np.ndarray, u1: np.ndarray,
                         v1: np.ndarray) -> np.ndarray:
        """Whether every cell each segment (in cell units) passes through is free."""
        n = u0.size
        params = [np.zeros(n), np.ones(n)]
        owners = [np.arange(n), np.arange(n)]
        for p0, p1 in ((u0, u1), (v0, v1)):
            low, high = np.minimum(p0, p1), np.maximum(p0, p1)
            first = np.floor(low) + 1                 # grid lines strictly after the start ...
            count = np.maximum(np.ceil(high) - first, 0).astype(np.int64)   # ... before the end
            owner = np.repeat(np.arange(n), count)
            offset = np.arange(owner.size) - np.repeat(np.cumsum(count) - count, count)
            line = first[owner] + offset
            delta = (p1 - p0)[owner]
            params.append((line - p0[owner]) / np.where(delta == 0, 1.0, delta))
            owners.append(owner)
        t = np.concatenate(params)
        owner = np.concatenate(owners)
        order = np.lexsort((t, owner))
        t, owner = t[order], owner[order]
        same = owner[1:] == owner[:-1]
        mid_t = 0.5 * (t[1:] + t[:-1])[same]
        seg = owner[1:][same]
        col = np.floor(u0[seg] + mid_t * (u1 - u0)[seg]).astype(np.int64)
        row = np.floor(v0[seg] + mid_t * (v1 - v0)[seg]).astype(np.int64)
        blocked = ~self._free_at(col, row)
        return np.bincount(seg[blocked], minlength=n) == 0

    def sample(self, rng: np.random.Generator, count: int) -> np.ndarray:
        """Uniform over the free cells' area: a free cell uniformly, then a point in it."""
        rows, cols = np.nonzero(self.free)
        if rows.size == 0:
            return np.zeros((0, 2))
        pick = rng.integers(0, rows.size, size=count)
        jitter = rng.random((count, 2))
        return np.column_stack([self.origin[0] + (cols[pick] + jitter[:, 0]) * self.resolution,
                                self.origin[1] + (rows[pick] + jitter[:, 1]) * self.resolution])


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
