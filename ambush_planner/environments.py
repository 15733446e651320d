"""Synthetic maps for tests, examples and benchmarks (metres, map frame).

Polygonal environments (:class:`~ambush_planner.polygon.PolygonEnvironment`): the hand-built
ones have answers that can be worked out by hand; :func:`random_environment` draws
environments like the paper's benchmark (Section IV.B): a rectangle crossed from its left
side (source) to its right side (sink) around a few random, non-overlapping polygonal holes.

Occupancy grids (:class:`~ambush_planner.occupancy.OccupancyGrid`, with a start and a goal):
:func:`rasterize` turns an environment into one, :func:`block_city` draws a seeded city of a
few hundred 1 m cells, and :func:`district` a city district (blocks, streets and squares) of a
few kilometres.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import shapely
from shapely.geometry import Polygon

from .errors import InvalidMapError
from .occupancy import OccupancyGrid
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


class GridMap(NamedTuple):
    """An occupancy grid (0 free, 100 occupied) with a start and a goal (m, map frame)."""

    grid: OccupancyGrid
    start: tuple[float, float]
    goal: tuple[float, float]


def rasterize(environment: PolygonEnvironment, resolution: float, *,
              start: tuple[float, float] | None = None,
              goal: tuple[float, float] | None = None) -> GridMap:
    """``environment`` as an occupancy grid over its bounding box, ``resolution`` m per cell: a
    cell is occupied when its centre lies outside the free space. ``start`` / ``goal`` default
    to the midpoints of the source and sink segments, moved half a cell into the map."""
    x0, y0, x1, y1 = environment.boundary.bounds
    width, height = math.ceil((x1 - x0) / resolution), math.ceil((y1 - y0) / resolution)
    x, y = np.meshgrid(x0 + (np.arange(width) + 0.5) * resolution,
                       y0 + (np.arange(height) + 0.5) * resolution)
    free = shapely.contains_xy(environment.free_space, x, y)
    grid = OccupancyGrid(data=np.where(free, 0, 100).astype(np.int8), resolution=resolution,
                         origin=(x0, y0, 0.0))
    centre = np.array([(x0 + x1) / 2, (y0 + y1) / 2])

    def inside(segment) -> tuple[float, float]:
        mid = np.asarray(segment.interpolate(0.5, normalized=True).coords[0])
        step = centre - mid
        mid = mid + 0.5 * resolution * step / max(float(np.linalg.norm(step)), 1e-12)
        return float(mid[0]), float(mid[1])

    return GridMap(grid, start if start is not None else inside(environment.source),
                   goal if goal is not None else inside(environment.sink))


def block_city(width: int = 200, height: int = 200, seed: int = 0) -> GridMap:
    """A seeded city of ``width`` x ``height`` 1 m cells: blocks of buildings 18-32 m apart
    between streets 4-8 m wide, one block in 20 unknown (-1) rather than occupied, and a free
    12 m yard around the start (3 m from the left edge) and the goal (3 m from the right edge),
    both at mid-height."""
    rng = np.random.default_rng(seed)
    data = np.zeros((height, width), dtype=np.int8)

    def cuts(size: int) -> list[int]:
        out = [0]
        while out[-1] < size - 25:
            out.append(out[-1] + int(rng.integers(18, 32)))
        return out + [size]

    xs, ys = cuts(width), cuts(height)
    for x0, x1 in zip(xs[:-1], xs[1:]):
        for y0, y1 in zip(ys[:-1], ys[1:]):
            gap = int(rng.integers(4, 9))           # street width (cells)
            value = -1 if rng.random() < 0.05 else 100
            data[y0 + gap // 2:y1 - (gap + 1) // 2, x0 + gap // 2:x1 - (gap + 1) // 2] = value
    start, goal = (3.0, height / 2), (width - 3.0, height / 2)
    for x, y in (start, goal):
        data[int(y) - 6:int(y) + 6, max(int(x) - 6, 0):int(x) + 6] = 0
    return GridMap(OccupancyGrid(data, 1.0), start, goal)


def _cuts(rng: np.random.Generator, side: float, blocks: tuple[float, float],
          streets: tuple[float, float]) -> list[tuple[float, float]]:
    """``(start, end)`` (m) of the streets across ``[0, side]``: one at each end, blocks of at
    most ``blocks[1]`` between them (the last block takes what is left, and may be shorter)."""
    out, at = [], 0.0
    while True:
        width = rng.uniform(*streets)
        out.append((at, at + width))
        at += width
        left = side - at
        if left < streets[0]:                     # the street reaches the edge
            out[-1] = (out[-1][0], side)
            return out
        if left <= blocks[1] + streets[1]:        # one last block, then the edge street
            width = min(max(rng.uniform(*streets), left - blocks[1]), left)
            out.append((side - width, side))
            return out
        at += rng.uniform(*blocks)


def district(rng: np.random.Generator, side: float = 2000.0, resolution: float = 0.5, *,
             blocks: tuple[float, float] = (60.0, 100.0),
             streets: tuple[float, float] = (10.0, 16.0),
             squares: float = 0.03) -> GridMap:
    """A square city district ``side`` m wide at ``resolution`` m per cell: rectangular blocks
    of ``blocks`` m (occupied) between streets of ``streets`` m (free), a street along every
    edge, and a share ``squares`` of the blocks left open as squares. The start is the crossing
    nearest the bottom-left corner, the goal the one nearest the top-right corner.

    The default is 4,000 x 4,000 cells (16M, the node's ``max_map_cells``).
    """
    if side <= 0 or resolution <= 0 or not 0 <= squares < 1:
        raise InvalidMapError('side and resolution must be > 0 and squares in [0, 1)')
    cells = math.ceil(side / resolution)
    centres = (np.arange(cells) + 0.5) * resolution
    columns, rows = _cuts(rng, side, blocks, streets), _cuts(rng, side, blocks, streets)

    def street_mask(cuts: list[tuple[float, float]]) -> np.ndarray:
        mask = np.zeros(cells, dtype=bool)
        for a, b in cuts:
            mask |= (centres >= a) & (centres < b)
        return mask

    on_x, on_y = street_mask(columns), street_mask(rows)
    free = on_y[:, None] | on_x[None, :]
    for (_, a), (b, _) in zip(rows[:-1], rows[1:]):           # blocks between streets
        for (_, c), (d, _) in zip(columns[:-1], columns[1:]):
            if rng.random() < squares:
                free[(centres >= a)[:, None] & (centres < b)[:, None]
                     & ((centres >= c) & (centres < d))[None, :]] = True
    grid = OccupancyGrid(data=np.where(free, 0, 100).astype(np.int8), resolution=resolution)

    def crossing(i: int) -> tuple[float, float]:
        (a, b), (c, d) = columns[i], rows[i]
        return (a + b) / 2, (c + d) / 2

    return GridMap(grid, crossing(0), crossing(-1))


def reward_blocks(rng: np.random.Generator, width: float, height: float, *,
                  low: float = 0.95, high: float = 1.0, block: float = 1.0) -> OccupancyGrid:
    """A reward layer over ``[0, width] x [0, height]``: one alpha per ``block`` m square,
    uniform in ``[low, high]`` and stored as percent (the layer's 0..100 scale)."""
    if not 0 <= low <= high <= 1 or block <= 0:
        raise InvalidMapError('rewards need 0 <= low <= high <= 1 and block > 0')
    shape = (math.ceil(height / block), math.ceil(width / block))
    percent = np.rint(100 * rng.uniform(low, high, size=shape)).astype(np.int8)
    return OccupancyGrid(data=percent, resolution=block)
