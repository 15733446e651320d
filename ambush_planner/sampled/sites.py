"""RED's ambush sites and their rewards alpha (metres, map frame).

Sites cover the whole map, obstacles included: a lattice or uniform random points in the
region. The reward of a point is 1 (uniform) or the value of a reward layer (an
:class:`~ambush_planner.occupancy.OccupancyGrid`-shaped raster: 0..100 scaled to 0..1; unknown
cells and points off the layer count as 1, the worst case), and 0 within ``safe_radius`` of a
*safe* geometry (the start and the goal, or the source and sink segments, or the
:class:`SafeZone` polylines a caller gives), each with its own radius.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import NamedTuple

import numpy as np
import shapely
from scipy import ndimage
from shapely.geometry import LineString, Point, Polygon, box
from shapely.geometry.base import BaseGeometry

from ..errors import InvalidSettingsError
from ..geometry import lattice, lattice_shape
from ..occupancy import OccupancyGrid

#: Largest number of ambush sites (each is one LP row).
MAX_SITES = 2_000_000


class SafeZone(NamedTuple):
    """Where RED gets no reward: within ``radius`` (m) of the polyline ``points`` (map frame,
    metres; one point: a disc). Hashable, so plan inputs holding zones compare by value."""

    points: tuple[tuple[float, float], ...]
    radius: float

    @classmethod
    def along(cls, points: object, radius: float) -> SafeZone:
        """A zone from any ``(N, 2)`` array-like of points (N >= 1) and a radius >= 0 (m)."""
        xy = np.asarray(points, dtype=float).reshape(-1, 2)
        if xy.shape[0] == 0 or not np.all(np.isfinite(xy)):
            raise InvalidSettingsError('a safe zone needs at least one finite point')
        if not (math.isfinite(radius) and radius >= 0):
            raise InvalidSettingsError(f'a safe zone radius must be >= 0 m, got {radius!r}')
        return cls(tuple((float(x), float(y)) for x, y in xy), float(radius))

    def geometry(self) -> BaseGeometry:
        """The polyline (or point) whose ``radius`` neighbourhood is safe."""
        unique = list(dict.fromkeys(self.points))
        return Point(unique[0]) if len(unique) == 1 else LineString(self.points)


def ambush_sites(region: Polygon, spacing: float, sampling: str,
                 rng: np.random.Generator, margin: float = 0.0) -> np.ndarray:
    """Sites in ``region`` grown by ``margin`` (boundary included): a lattice of step
    ``spacing`` or, for ``sampling='random'``, ``area / spacing**2`` uniform points."""
    if margin > 0:
        region = region.buffer(margin)
    rows, cols = lattice_shape(region.bounds, spacing)
    if rows * cols > MAX_SITES:
        raise InvalidSettingsError(f'ambush sites every {spacing:g} m make {rows * cols} sites, '
                                   f'more than {MAX_SITES}; use a larger ambush_spacing')
    if sampling == 'lattice':
        points = lattice(region.bounds, spacing)
        return points[shapely.intersects_xy(region, points[:, 0], points[:, 1])]
    count = max(int(round(region.area / spacing ** 2)), 1)
    x0, y0, x1, y1 = region.bounds
    out, have = [], 0
    while have < count:
        pts = np.column_stack([rng.uniform(x0, x1, 2 * count), rng.uniform(y0, y1, 2 * count)])
        pts = pts[shapely.intersects_xy(region, pts[:, 0], pts[:, 1])]
        out.append(pts)
        have += pts.shape[0]
    return np.concatenate(out)[:count]


@dataclass(frozen=True, eq=False)
class RewardField:
    """RED's reward alpha(x) at every point x of the map (see the module docstring)."""

    layer: OccupancyGrid | None
    safe: tuple[tuple[BaseGeometry, float], ...] = ()     # (geometry, safe radius in m)
    region: Polygon | None = None      # where RED may stand; None: anywhere

    @cached_property
    def _off_layer(self) -> BaseGeometry | None:
        """The part of the region the layer does not cover (alpha 1 there); None: unbounded."""
        if self.layer is None or self.region is None:
            return None
        return self.region.difference(box(*self.layer.bounds))

    def at(self, xy: np.ndarray) -> np.ndarray:
        """alpha at the points ``xy`` ``(n, 2)``."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        alpha = np.ones(xy.shape[0]) if self.layer is None else _layer_alpha(
            self.layer, xy, self._alpha_raster())
        alpha[self._within_safe(xy, 0.0)] = 0.0
        return alpha

    def site_rewards(self, xy: np.ndarray, margin: float) -> np.ndarray:
        """alpha of ambush sites at ``xy``: :meth:`upper` over their ``margin`` (m; robust
        planning grows the zones by it), or :meth:`at` when the margin is 0."""
        return self.upper(xy, margin) if margin > 0 else self.at(xy)

    def upper(self, xy: np.ndarray, radius: float) -> np.ndarray:
        """An upper bound on alpha over the disc of ``radius`` (m) around each point: the
        largest layer value of the cells the disc meets, 0 only if the disc lies inside one
        safe zone."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        if self.layer is None:
            alpha = np.ones(xy.shape[0])
        else:
            res = self.layer.resolution
            reach = int(math.ceil((radius + res * math.sqrt(2)) / res))
            dy, dx = np.mgrid[-reach:reach + 1, -reach:reach + 1]
            footprint = np.hypot(dx, dy) * res <= radius + res * math.sqrt(2)
            # Off the layer alpha is 1: pad with 1 unless we know where RED may stand there.
            off = self._off_layer
            fill = 1.0 if off is None else 0.0
            padded = np.pad(self._alpha_raster(), reach, constant_values=fill)
            maxed = ndimage.maximum_filter(padded, footprint=footprint, mode='constant', cval=fill)
            row, col = self.layer.world_to_cell(xy[:, 0], xy[:, 1])
            row, col = row + reach, col + reach
            inside = (row >= 0) & (row < maxed.shape[0]) & (col >= 0) & (col < maxed.shape[1])
            alpha = np.full(xy.shape[0], fill)
            alpha[inside] = maxed[row[inside], col[inside]]
            if off is not None and not off.is_empty:
                alpha[shapely.distance(off, shapely.points(xy)) <= radius] = 1.0
        alpha[self._within_safe(xy, radius)] = 0.0
        return alpha

    def _alpha_raster(self) -> np.ndarray:
        assert self.layer is not None
        data = self.layer.data.astype(float)
        return np.where(data < 0, 1.0, data / 100.0)

    def _within_safe(self, xy: np.ndarray, margin: float) -> np.ndarray:
        """Points whose disc of radius ``margin`` lies within the safe radius of one safe geometry."""
        inside = np.zeros(xy.shape[0], dtype=bool)
        for geometry, radius in self.safe:
            if radius <= margin:
                continue
            # Only points in the geometry's box grown by radius - margin can be inside.
            x0, y0, x1, y1 = geometry.bounds
            grow = (radius - margin) * (1 + 1e-9) + 1e-9
            near = np.flatnonzero((xy[:, 0] >= x0 - grow) & (xy[:, 0] <= x1 + grow)
                                  & (xy[:, 1] >= y0 - grow) & (xy[:, 1] <= y1 + grow))
            inside[near] |= shapely.distance(geometry, shapely.points(xy[near])) + margin \
                <= radius
        return inside


def _layer_alpha(layer: OccupancyGrid, xy: np.ndarray, raster: np.ndarray) -> np.ndarray:
    row, col = layer.world_to_cell(xy[:, 0], xy[:, 1])
    inside = (row >= 0) & (row < layer.height) & (col >= 0) & (col < layer.width)
    alpha = np.ones(xy.shape[0])
    alpha[inside] = raster[row[inside], col[inside]]
    return alpha
