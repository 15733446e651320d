"""Test maps for the node: three corridors between a depot (west) and a bank (east), and one
corridor entered at its ends."""
from __future__ import annotations

import numpy as np

from ambush_planner.environments import corridor, rasterize
from ambush_planner.occupancy import OccupancyGrid

RESOLUTION = 0.25          # m/cell
WIDTH, HEIGHT = 16.0, 10.0  # m
START, GOAL = (1.0, 5.0), (15.0, 5.0)
RADIUS = 1.0               # ambush reach R (m)
#: Buildings (x0, x1, y0, y1) in metres: they leave corridors at y in [0, 2.5], [4, 6], [7.5, 10].
BUILDINGS = [(6.0, 10.0, 2.5, 4.0), (6.0, 10.0, 6.0, 7.5)]
#: Closing the middle corridor.
ROADBLOCK = (7.0, 9.0, 4.0, 6.0)
#: Closing the top corridor.
TOP_ROADBLOCK = (7.0, 9.0, 7.5, 10.0)
#: The optimum from START to GOAL with R = RADIUS, safe discs of 2R and one ambush: exactly
#: 1/4, open or with the middle corridor closed. RED: four closed discs of R centred 2R from
#: START at 90, 30, -30 and -90 degrees meet one another (their centres are 2R apart) and,
#: the first and last, the west wall (R away): with the wall they enclose START, so every
#: route meets one of them. BLUE: four routes, no two caught by one ambush outside the safe
#: discs (the exact routes between poses, which the node's plan hands out), measured by the
#: exposure evaluator. ``k`` ambushes (k <= 4): k/4. The LP alone, on the node's sites, gets
#: 1/3 (one route per corridor).
OPTIMUM = 1 / 4


def corridor_map(closed: bool = False, scale: int = 1,
                 blocks: tuple[tuple[float, float, float, float], ...] = ()) -> OccupancyGrid:
    """The three-corridor map; ``closed`` blocks the middle corridor; ``scale`` refines cells;
    ``blocks``: more boxes (x0, x1, y0, y1) occupied."""
    res = RESOLUTION / scale
    data = np.zeros((int(round(HEIGHT / res)), int(round(WIDTH / res))), dtype=np.int8)
    for x0, x1, y0, y1 in BUILDINGS + ([ROADBLOCK] if closed else []) + list(blocks):
        data[int(round(y0 / res)):int(round(y1 / res)), int(round(x0 / res)):int(round(x1 / res))] = 100
    return OccupancyGrid(data=data, resolution=res, origin=(0.0, 0.0, 0.0), frame_id='map')


#: An empty corridor 5R high for R = 0.5 m, entered 0.05 m from its ends: RED's three discs
#: across it meet every path and three routes 2.5 R apart fit, so its optimum is exactly 1/3
#: (tests/continuous/test_point_routes.py), reached by the exact routes between poses.
CORRIDOR_RADIUS = 0.5
CORRIDOR_START, CORRIDOR_GOAL = (0.05, 1.25), (9.95, 1.25)


def end_corridor_map() -> OccupancyGrid:
    """The 10 x 2.5 m corridor of :data:`CORRIDOR_START` at 0.05 m per cell."""
    return rasterize(corridor(10.0, 2.5), 0.05).grid


def densify(points: np.ndarray, step: float) -> np.ndarray:
    """Points every ``step`` metres along a polyline (for collision checks of whole segments)."""
    out = [points[:1]]
    for a, b in zip(points[:-1], points[1:]):
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / step)))
        t = np.linspace(0, 1, n + 1)[1:, None]
        out.append(a + t * (b - a))
    return np.concatenate(out)


def in_free_space(grid: OccupancyGrid, points: np.ndarray) -> bool:
    """Whether the whole polyline stays in free cells of ``grid``."""
    dense = densify(points, grid.resolution / 4)
    free = grid.free_mask()
    row, col = grid.world_to_cell(dense[:, 0], dense[:, 1])
    inside = (row >= 0) & (row < grid.height) & (col >= 0) & (col < grid.width)
    return bool(inside.all() and free[row, col].all())


def crosses(points: np.ndarray, box: tuple[float, float, float, float]) -> bool:
    x0, x1, y0, y1 = box
    dense = densify(points, 0.02)
    return bool(np.any((dense[:, 0] > x0) & (dense[:, 0] < x1) &
                       (dense[:, 1] > y0) & (dense[:, 1] < y1)))
