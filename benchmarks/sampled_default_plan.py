"""Time and peak memory of one plan with the default settings on a 10^5-cell occupancy grid,
R = 10 cells (the seeded city ``environments.block_city`` at 400 x 250 cells), printing the
plan's value against an ambush anywhere and its bracket. Run:
``/usr/bin/time -v .venv/bin/python benchmarks/sampled_default_plan.py`` (the peak memory is
"Maximum resident set size"); the time is printed against a plain shortest-path graph build
measured in the same run as the reference.
"""
from __future__ import annotations

import resource
import time

from ambush_planner.environments import block_city
from ambush_planner.sampled import SampledGameSettings, build, plan

WIDTH, HEIGHT = 400, 250        # cells: 10^5
RADIUS = 10.0                   # m = 10 cells at 1 m


def main() -> int:
    grid, start, goal = block_city(WIDTH, HEIGHT)
    settings = SampledGameSettings(ambush_radius=RADIUS, seed=0)
    started = time.perf_counter()
    build(grid, settings, start=start, goal=goal)
    reference = time.perf_counter() - started
    started = time.perf_counter()
    result = plan(grid, settings, start=start, goal=goal)
    total = time.perf_counter() - started
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    g = result.guarantee
    print(f'map {grid.width} x {grid.height} = {grid.data.size} cells, R = {RADIUS:g} cells; '
          f'|V| = {result.num_vertices}, sites = {result.num_ambush_sites}, robust '
          f'{result.settings.robust}')
    how = (f'exact routes, proven optimal: {result.proven_optimal}' if result.exact is not None
           else f'LP {result.lp_value:.6f}')
    print(f'value {result.value:.6f} (attained {g.attained:.6f}, settled {g.settled}); {how}')
    print(f'plan {total:.2f} s = {total / reference:.1f} x the build alone ({reference:.2f} s); '
          f'guarantee {result.guarantee_seconds:.2f} s; peak RSS {peak:.0f} MiB')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
