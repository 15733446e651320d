"""Polygonal environments for tests, examples and benchmarks (metres, map frame).

Every environment is a :class:`~ambush_planner.polygon.PolygonEnvironment`. The hand-built
ones have answers that can be worked out by hand; :func:`random_environment` draws
environments like the paper's benchmark (Section IV.B): a rectangle crossed from its left
side (source) to its right side (sink) around a few random, non-overlapping polygonal holes.
"""
from __future__ import annotations

import math

import numpy as np
from shapely.geometry import Polygon

from .errors import InvalidMapError
from .polygon import PolygonEnvironment

Box = tuple[float, float, float, float]    # (min_x, min_y, max_x, max_y)


def _box(box: Box) -> list[list[float]]:
    x0, y0, x1, y1 = box
    return [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]


def rectangle(width: float, height: float, holes: list[list[list[float]]] | None = None,
              ) -> PolygonEnvironment:
    """``[0, width] x [0, height]``, source the left side, sink the right side.

    Top is then the upper side ``y = height``, Bottom the lower side ``y = 0``.
    """
    return PolygonEnvironment.from_dict({
        'boundary': _box((0.0, 0.0, width, height)), 'holes': holes or [],
        'source': [[0.0, 0.0], [0.0, height]], 'sink': [[width, 0.0], [width, height]]})


def corridor(width: float = 10.0, height: float = 6.0) -> PolygonEnvironment:
    """An empty rectangular corridor: ``l_R = ceil(height / 2R)``."""
    return rectangle(width, height)


def corridor_with_hole(width: float = 10.0, height: float = 6.0,
                       hole: Box = (4.0, 2.0, 6.0, 3.0)) -> PolygonEnvironment:
    """A corridor with one rectangular hole ``hole``: gaps ``y0`` below and ``height - y1``
    above, so ``l_R = min(ceil(height/2R), ceil(y0/2R) + ceil((height - y1)/2R))``."""
    return rectangle(width, height, [_box(hole)])


def two_holes_in_series(width: float = 10.0, height: float = 6.0,
                        gaps: tuple[float, float, float] = (1.0, 1.5, 2.0),
                        hole_height: float = 0.5) -> PolygonEnvironment:
    """Two rectangular holes stacked across the corridor (the cut runs Top, hole 1, hole 0,
    Bottom): bottom gap ``gaps[0]``, gap between the holes ``gaps[1]``, top gap ``gaps[2]``.

    ``height`` is ignored if it is too small; the holes are ``hole_height`` high and span
    ``x`` in ``[0.4, 0.6] * width``.
    """
    g0, g1, g2 = gaps
    height = max(height, g0 + g1 + g2 + 2 * hole_height)
    x0, x1 = 0.4 * width, 0.6 * width
    lower = (x0, g0, x1, g0 + hole_height)
    upper = (x0, g0 + hole_height + g1, x1, g0 + 2 * hole_height + g1)
    # The top gap is what is left: stretch the upper hole to make it exactly g2.
    upper = (upper[0], upper[1], upper[2], height - g2)
    return rectangle(width, height, [_box(lower), _box(upper)])


def hole_touching_top(width: float = 10.0, height: float = 6.0,
                      hole: Box = (4.0, 3.0, 6.0, 6.0)) -> PolygonEnvironment:
    """A rectangular hole sharing its upper edge with Top (``hole[3] == height``): the passage
    above it is closed, so ``l_R = ceil(hole[1] / 2R)`` (when that beats the open side)."""
    return rectangle(width, height, [_box(hole)])


def paper_example() -> PolygonEnvironment:
    """An environment in the spirit of the paper's Fig. 5: a 16 x 11 m non-convex room (a bay
    in the floor, a bump in the ceiling) crossed from its left wall (source) to its right wall
    (sink) around five holes of varied shapes in three columns.

    As in the paper, ``l_1.3 = 5`` (cut Top - hole 2 - Bottom, counts 3 + 2); ``l_0.5 = 9``,
    ``l_1 = 5``, ``l_2 = 3`` (checked by the tests).
    """
    return PolygonEnvironment.from_dict({
        'boundary': [[0, 0], [7, 0], [8, -1.5], [9, 0], [16, 0], [16, 11], [10, 11], [8, 12],
                     [6, 11], [0, 11]],
        'holes': [
            [[2.4, 2.8], [4.4, 2.9], [4.0, 4.3], [2.8, 4.1]],
            [[2.6, 6.8], [4.6, 7.0], [3.4, 8.3]],
            [[7.0, 3.0], [8.4, 2.7], [9.6, 3.6], [9.0, 5.5], [7.4, 5.2]],
            [[11.0, 2.7], [13.2, 2.9], [12.6, 4.3], [11.4, 4.1]],
            [[11.2, 7.3], [13.0, 7.1], [13.6, 7.9], [12.0, 8.2]],
        ],
        'source': [[0, 0], [0, 11]],
        'sink': [[16, 0], [16, 11]],
    })


def named_environments() -> dict[str, PolygonEnvironment]:
    """The hand-built environments by name (a fresh dict each call)."""
    return {'corridor': corridor(), 'corridor_with_hole': corridor_with_hole(),
            'two_holes_in_series': two_holes_in_series(), 'hole_touching_top': hole_touching_top(),
            'paper_example': paper_example()}


def random_hole(rng: np.random.Generator, center: tuple[float, float], size: float,
                num_vertices: int, irregularity: float = 0.4) -> Polygon:
    """A random star-shaped simple polygon: ``num_vertices`` vertices at angles jittered around
    a regular polygon, at distances ``size * U(1 - irregularity, 1)`` from ``center``."""
    step = 2 * math.pi / num_vertices
    angles = rng.uniform(0, 2 * math.pi) + step * (np.arange(num_vertices)
                                                   + rng.uniform(-0.3, 0.3, num_vertices))
    radii = size * rng.uniform(1 - irregularity, 1, num_vertices)
    cx, cy = center
    return Polygon(list(zip(cx + radii * np.cos(angles), cy + radii * np.sin(angles))))


def random_environment(rng: np.random.Generator, width: float = 10.0, height: float = 6.0,
                       num_holes: int = 4, size_range: tuple[float, float] = (0.4, 1.4),
                       vertex_range: tuple[int, int] = (3, 7), min_gap: float = 0.1,
                       max_attempts: int = 200) -> PolygonEnvironment:
    """A random environment like the paper's benchmark: the rectangle ``[0, width] x [0, height]``
    (source the left side, sink the right side) with ``num_holes`` random star-shaped holes of
    circumradius in ``size_range`` and ``vertex_range`` vertices (inclusive), at least
    ``min_gap`` from each other and from the boundary. Raises :class:`InvalidMapError` when the
    holes cannot be placed in ``max_attempts`` draws each.
    """
    if width <= 0 or height <= 0 or num_holes < 0 or min_gap <= 0:
        raise InvalidMapError('width, height and min_gap must be > 0 and num_holes >= 0')
    inner = Polygon(_box((0.0, 0.0, width, height))).buffer(-min_gap, join_style='mitre')
    holes: list[Polygon] = []
    for _ in range(num_holes):
        for _ in range(max_attempts):
            size = rng.uniform(*size_range)
            center = (rng.uniform(0, width), rng.uniform(0, height))
            hole = random_hole(rng, center, size, int(rng.integers(vertex_range[0],
                                                                    vertex_range[1] + 1)))
            if hole.is_valid and inner.contains(hole) and \
                    all(hole.distance(other) >= min_gap for other in holes):
                holes.append(hole)
                break
        else:
            raise InvalidMapError(f'could not place {num_holes} holes in a {width} x {height} '
                                  f'rectangle; use fewer or smaller holes')
    return rectangle(width, height, [[list(c) for c in h.exterior.coords[:-1]] for h in holes])


def rasterize(env: PolygonEnvironment, resolution: float, frame_id: str = 'map'):
    """``env`` as an :class:`~ambush_planner.occupancy.OccupancyGrid` of ``resolution`` (m per
    cell) over its bounding box: a cell is occupied (100) when its centre is not in the free
    space, free (0) otherwise. The origin is the box's lower-left corner."""
    import shapely

    from .occupancy import OccupancyGrid
    x0, y0, x1, y1 = env.free_space.bounds
    width = max(int(math.ceil((x1 - x0) / resolution - 1e-9)), 1)
    height = max(int(math.ceil((y1 - y0) / resolution - 1e-9)), 1)
    xs = x0 + (np.arange(width) + 0.5) * resolution
    ys = y0 + (np.arange(height) + 0.5) * resolution
    gx, gy = np.meshgrid(xs, ys)
    free = shapely.contains_xy(env.free_space, gx, gy)
    return OccupancyGrid(data=np.where(free, 0, 100).astype(np.int8), resolution=resolution,
                         origin=(x0, y0, 0.0), frame_id=frame_id)
