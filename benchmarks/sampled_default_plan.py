"""Time and peak memory of one plan with the default settings on a 10^5-cell occupancy grid,
R = 10 cells (the synthetic city of ``sampled_large_map.py`` at 400 x 250 cells), printing the
plan's value against an ambush anywhere and its bracket. Run:
``/usr/bin/time -v .venv/bin/python benchmarks/sampled_default_plan.py`` (the peak memory is
"Maximum resident set size"); the time is printed against a plain shortest-path graph build
measured in the same run as the reference.
"""
from __future__ import annotations

import resource
import time

import numpy as np

from ambush_planner.occupancy import OccupancyGrid
from ambush_planner.sampled import SampledGameSettings, build, plan

WIDTH, HEIGHT = 400, 250        # cells: 10^5
RADIUS = 10.0                   # m = 10 cells at 1 m
START, GOAL = (3.0, 125.0), (397.0, 125.0)


def synthetic_city(seed: int = 0) -> OccupancyGrid:
    """Blocks of buildings between streets 4-8 cells wide; free yards at start and goal."""
    rng = np.random.default_rng(seed)
    data = np.zeros((HEIGHT, WIDTH), dtype=np.int8)

    def cuts(size: int) -> list[int]:
        out = [0]
        while out[-1] < size - 25:
            out.append(out[-1] + int(rng.integers(18, 32)))
        return out + [size]

    xs, ys = cuts(WIDTH), cuts(HEIGHT)
    for x0, x1 in zip(xs[:-1], xs[1:]):
        for y0, y1 in zip(ys[:-1], ys[1:]):
            gap = int(rng.integers(4, 9))
            value = -1 if rng.random() < 0.05 else 100
            data[y0 + gap // 2:y1 - (gap + 1) // 2, x0 + gap // 2:x1 - (gap + 1) // 2] = value
    for x, y in (START, GOAL):
        data[int(y) - 6:int(y) + 6, max(int(x) - 6, 0):int(x) + 6] = 0
    return OccupancyGrid(data, 1.0)


def main() -> int:
    grid = synthetic_city()
    settings = SampledGameSettings(ambush_radius=RADIUS, seed=0)
    started = time.perf_counter()
    build(grid, settings, start=START, goal=GOAL)
    reference = time.perf_counter() - started
    started = time.perf_counter()
    result = plan(grid, settings, start=START, goal=GOAL)
    total = time.perf_counter() - started
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    g = result.guarantee
    print(f'map {grid.width} x {grid.height} = {grid.data.size} cells, R = {RADIUS:g} cells; '
          f'|V| = {result.num_vertices}, sites = {result.num_ambush_sites}, robust '
          f'{result.settings.robust}')
    print(f'value {result.value:.6f} (attained {g.attained:.6f}, settled {g.settled}), LP '
          f'{result.lp_value:.6f}')
    print(f'plan {total:.2f} s = {total / reference:.1f} x the build alone ({reference:.2f} s); '
          f'guarantee {result.guarantee_seconds:.2f} s; peak RSS {peak:.0f} MiB')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
