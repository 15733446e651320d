"""BLUE's side of sampling near the cut: graph vertices on the obstacles' offset curves.

In the continuous game BLUE's ``l_R`` routes are pairwise ``2R`` apart, and where the cut is
tight they are *exactly* ``2R`` apart: the greedy construction of
:mod:`~ambush_planner.continuous.routes` (the grass-fire picture of Theorem III.1) runs each
route along the boundary of what the earlier routes' ``2R``-neighbourhoods leave, so every
route follows, piece by piece, a curve at distance ``2R j`` from some obstacle. A lattice or
random graph approximates such routes only at very high density. These vertices put those
curves into the graph: points every ``spacing`` along the curves at distance

    ``d_j = vehicle radius + eps + j (2R + mu)``,  ``j = 0, 1, ..., levels - 1``

from every obstacle (``eps`` = :data:`OFFSET_EPSILON` R off the wall; ``mu`` =
:data:`OFFSET_MARGIN` R: routes on consecutive curves of one obstacle are then strictly more
than ``2R`` apart although the curves are drawn as chords, by enough for the continuous
guarantee to see it in simple cases; measured, a margin of 0.01 R to 0.03 R keeps the
sampled value at ``1/l_R`` on the study's 25 environments, 0.05 R loses one).

- Polygon maps: each obstacle separately (Top, Bottom, every hole), with exact shapely
  offsets (mitred at ``j = 0``, round arcs of chords lying outside the true curve for
  ``j >= 1``); ``levels`` defaults to the cut's ``l_R`` (no route needs a curve further out).
- Occupancy grids: level lines of the Euclidean distance transform of the inflated map (the
  distance to the nearest obstacle of any component; the map's outside counts as one),
  resampled every ``spacing``; levels up to :data:`MAX_LEVELS` or the largest distance.
"""
from __future__ import annotations

import math

import contourpy
import numpy as np
import shapely
from scipy import ndimage
from shapely.geometry.base import BaseGeometry

from ..free_space import GridFreeSpace
from ..polygon import PolygonEnvironment
from .world import World

#: The innermost curve's distance from the obstacles, in units of R.
OFFSET_EPSILON = 1e-3
#: Extra separation between consecutive curves, in units of R.
OFFSET_MARGIN = 0.03
#: Most curves per obstacle (grids; polygon maps use l_R).
MAX_LEVELS = 16
#: Segments per quarter circle of the round offsets.
QUAD_SEGS = 8


def offset_levels(radius: float, count: int, base: float = 0.0) -> np.ndarray:
    """The distances ``d_j`` (m) of the first ``count`` curves (see the module docstring)."""
    j = np.arange(max(int(count), 0))
    return base + OFFSET_EPSILON * radius + j * (2 * radius + OFFSET_MARGIN * radius)


def offset_points(world: World, radius: float, spacing: float, *, vehicle_radius: float = 0.0,
                  levels: int | None = None) -> np.ndarray:
    """Points (``(n, 2)``, m) every ``spacing`` along the offset curves of ``world``'s obstacles
    for reach ``radius``; ``levels`` curves per obstacle (default: see the module docs)."""
    if isinstance(world.map, PolygonEnvironment):
        return polygon_offset_points(world.map, world.space.region,  # type: ignore[attr-defined]
                                     radius, spacing, levels or 1, vehicle_radius)
    assert isinstance(world.space, GridFreeSpace)
    return grid_offset_points(world.space, radius, spacing, levels)


def polygon_offset_points(env: PolygonEnvironment, free: BaseGeometry, radius: float,
                          spacing: float, levels: int, vehicle_radius: float = 0.0
                          ) -> np.ndarray:
    """Offset-curve points of every obstacle of ``env`` (Top, Bottom, holes) inside ``free``
    (the open free space)."""
    curves = []
    widen = 1.0 / math.cos(math.pi / (4 * QUAD_SEGS))   # chords outside the true arc
    for obstacle in (env.top, env.bottom, *env.holes):
        for j, distance in enumerate(offset_levels(radius, levels, vehicle_radius)):
            if j == 0:
                zone = obstacle.buffer(distance, join_style='mitre', cap_style='flat')
            else:
                zone = obstacle.buffer(distance * widen, quad_segs=QUAD_SEGS, cap_style='flat')
            curves.append(zone.boundary)
    lines = shapely.intersection(np.array(curves, dtype=object), free)
    points = shapely.get_coordinates(shapely.segmentize(lines, spacing))
    # Flat caps run along the source and sink segments, on the boundary: drop those points.
    return points[shapely.contains_xy(free, points[:, 0], points[:, 1])]


def grid_offset_points(space: GridFreeSpace, radius: float, spacing: float,
                       levels: int | None = None) -> np.ndarray:
    """Points every ``spacing`` along the level lines of the distance to the obstacles."""
    res = space.resolution
    blocked = np.pad(~space.free, 1, constant_values=True)
    if blocked.all():
        return np.zeros((0, 2))
    distance = ndimage.distance_transform_edt(~blocked) * res
    # Centre-to-centre distances: the walls are about half a cell nearer.
    margin = max(OFFSET_MARGIN * radius, 0.25 * res)
    count = levels if levels is not None else MAX_LEVELS
    base = 1.5 * res
    values = base + np.arange(count) * (2 * radius + margin)
    values = values[values < distance.max()]
    x = space.origin[0] + (np.arange(blocked.shape[1]) - 0.5) * res
    y = space.origin[1] + (np.arange(blocked.shape[0]) - 0.5) * res
    generator = contourpy.contour_generator(x, y, distance,
                                            line_type=contourpy.LineType.Separate)
    out = [resample(line, spacing) for value in values for line in generator.lines(value)]
    return np.vstack(out) if out else np.zeros((0, 2))


def resample(line: np.ndarray, spacing: float) -> np.ndarray:
    """Points every ``spacing`` (m) by arc length along the polyline ``line`` (ends kept)."""
    line = np.asarray(line, dtype=float).reshape(-1, 2)
    if line.shape[0] < 2:
        return line
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(line, axis=0), axis=1))])
    count = max(int(math.ceil(s[-1] / spacing)), 1)
    at = np.linspace(0.0, s[-1], count + 1)
    return np.column_stack([np.interp(at, s, line[:, 0]), np.interp(at, s, line[:, 1])])
