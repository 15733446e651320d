"""The sampled game end to end on a 200 x 200-cell occupancy grid, R = 10 cells.

The map is a seeded synthetic city: 1 m cells, blocks of buildings of random size separated by
streets 4-8 m wide, some unknown cells. Run: ``.venv/bin/python benchmarks/sampled_large_map.py``.
"""
from __future__ import annotations

import sys
import time

import numpy as np

from ambush_planner.occupancy import OccupancyGrid
from ambush_planner.sampled import SampledGameSettings, plan

CELLS = 200
RESOLUTION = 1.0            # m per cell
RADIUS = 10.0               # m = 10 cells
START, GOAL = (3.0, 100.0), (197.0, 100.0)


def synthetic_city(seed: int = 0) -> OccupancyGrid:
    """Blocks of buildings between streets; a free yard around the start and the goal."""
    rng = np.random.default_rng(seed)
    data = np.zeros((CELLS, CELLS), dtype=np.int8)
    xs = _cuts(rng)
    ys = _cuts(rng)
    for x0, x1 in zip(xs[:-1], xs[1:]):
        for y0, y1 in zip(ys[:-1], ys[1:]):
            gap = int(rng.integers(4, 9))           # street width (cells)
            value = -1 if rng.random() < 0.05 else 100
            data[y0 + gap // 2:y1 - (gap + 1) // 2, x0 + gap // 2:x1 - (gap + 1) // 2] = value
    for x, y in (START, GOAL):
        data[int(y) - 6:int(y) + 6, max(int(x) - 6, 0):int(x) + 6] = 0
    return OccupancyGrid(data, RESOLUTION)


def _cuts(rng: np.random.Generator) -> list[int]:
    cuts = [0]
    while cuts[-1] < CELLS - 25:
        cuts.append(cuts[-1] + int(rng.integers(18, 32)))
    return cuts + [CELLS]


def main() -> int:
    grid = synthetic_city()
    print(f'map: {grid.width} x {grid.height} cells at {grid.resolution} m, '
          f'{np.mean(grid.data == 0):.0%} free; R = {RADIUS:g} m; start {START}, goal {GOAL}')
    cases = [('grid', {}), ('grid', {'graph_spacing': RADIUS / 2}),
             ('prm', {'num_samples': 2000}), ('rrg', {'num_samples': 2000})]
    for graph_type, extra in cases:
        settings = SampledGameSettings(ambush_radius=RADIUS, graph_type=graph_type, seed=0, **extra)
        started = time.perf_counter()
        result = plan(grid, settings, start=START, goal=GOAL)
        total = time.perf_counter() - started
        print(f'{graph_type:4} spacing {settings.graph_spacing_m:5.2f} m / n {settings.num_samples}: '
              f'|V| = {result.num_vertices}, |E| = {result.num_edges}, '
              f'arcs = {result.game.num_arcs}, sites = {result.num_ambush_sites}, '
              f'D nnz = {result.game.capture.nnz}; value {result.value:.4f}, guaranteed '
              f'{result.guaranteed_value:.4f}; build {result.build_seconds:.2f} s, solve '
              f'{result.solve_seconds:.2f} s, guarantee {result.guarantee_seconds:.2f} s, '
              f'total {total:.2f} s', flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
