"""The sampled game end to end on a 200 x 200-cell occupancy grid, R = 10 cells.

The map is the seeded synthetic city :func:`~ambush_planner.environments.block_city`: 1 m
cells, blocks of buildings of random size separated by streets 4-8 m wide, some unknown cells.
The LP's plans (``exact_routes=False``: by default the start and goal, 3 m from the sides, get
the routes between poses). Run: ``.venv/bin/python benchmarks/sampled_large_map.py``.
"""
from __future__ import annotations

import sys
import time

import numpy as np

from ambush_planner.environments import block_city
from ambush_planner.sampled import SampledGameSettings, plan

RADIUS = 10.0               # m = 10 cells


def main() -> int:
    grid, start, goal = block_city(200, 200)
    print(f'map: {grid.width} x {grid.height} cells at {grid.resolution} m, '
          f'{np.mean(grid.data == 0):.0%} free; R = {RADIUS:g} m; start {start}, goal {goal}')
    cases = [('grid', {}), ('grid', {'graph_spacing': RADIUS / 2}),
             ('prm', {'num_samples': 2000}), ('rrg', {'num_samples': 2000})]
    for graph_type, extra in cases:
        settings = SampledGameSettings(ambush_radius=RADIUS, graph_type=graph_type, seed=0,
                                       exact_routes=False, **extra)
        started = time.perf_counter()
        result = plan(grid, settings, start=start, goal=goal)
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
