"""City scale end to end: a 2 x 2 km district, from the map to certified, smoothed routes.

The map is :func:`~ambush_planner.environments.district` (0.5 m per cell, 16M cells, the
node's ``max_map_cells``), corner to corner, R = 10 m, the node's defaults with robust
planning. One :func:`~ambush_planner.sampled.planner.plan` per seed, each in a child process
of its own (its peak memory ``VmHWM`` is its own), timed stage by stage from the planner's
progress reports:

- *map*: generating the occupancy grid;
- *build*: graph, terminals, sites, capture matrix (``SampledPlan.build_seconds``);
- *solve*: the fast solver, certificate closed, routes thinned (``solve_seconds``);
- *certified*: map + build + solve, the time to an exact, certified route distribution;
- *smooth + guarantee*: smoothing the routes and the exposure evaluator's guarantee against an
  ambush anywhere (``guarantee_seconds``);
- *plan()*: everything after the map, as the node runs it.

Each stage is also printed as a share of the whole (map + plan()).

    .venv/bin/python benchmarks/bench_district.py                 # seeds 0 and 1
    .venv/bin/python benchmarks/bench_district.py --seeds 0 --k 3
"""
from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np

from ambush_planner.environments import district
from ambush_planner.sampled import SampledGameSettings
from ambush_planner.sampled.planner import plan
from bench_solver import peak_mib, run_script

RADIUS = 10.0                    # m


def child(seed: int, k: int) -> None:
    """One district plan; a JSON line on stdout."""
    started = time.perf_counter()
    grid, start, goal = district(np.random.default_rng(seed))
    mapped = time.perf_counter()
    settings = SampledGameSettings(ambush_radius=RADIUS, num_ambushes=k, robust=True)
    result = plan(grid, settings, start=start, goal=goal)
    done = time.perf_counter()
    print(json.dumps({
        'map': mapped - started, 'build': result.build_seconds, 'solve': result.solve_seconds,
        'smooth_guarantee': result.guarantee_seconds, 'plan': done - mapped,
        'vertices': result.num_vertices, 'arcs': result.game.num_arcs,
        'sites': result.num_ambush_sites, 'value': result.value, 'lp_value': result.lp_value,
        'gap': result.certificate.gap, 'routes': len(result.routes),
        'rounds': result.result.stats.get('iterations'), 'peak_mib': peak_mib()}))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--seeds', default='0,1', help='comma-separated district seeds')
    parser.add_argument('--k', type=int, default=1, help='number of ambushes')
    parser.add_argument('--child', type=int, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child is not None:
        child(args.child, args.k)
        return 0
    print(f'district 2 x 2 km at 0.5 m (16M cells), R = {RADIUS:g} m, k = {args.k}, robust; '
          'times in s (share of map + plan()), memory = peak RSS of the planning process')
    print(f'{"seed":>4} {"vertices":>9} {"arcs":>9} {"sites":>9} | {"map":>11} {"build":>11} '
          f'{"solve":>11} | {"certified":>9} | {"smooth+guar":>11} | {"plan()":>7} | '
          f'{"value":>12} {"LP value":>12} {"gap":>8} routes rounds {"MiB":>6}')
    for seed in (int(s) for s in args.seeds.split(',') if s):
        row = run_script(__file__, [str(seed), '--k', str(args.k)])
        whole = row['map'] + row['plan']

        def share(key: str) -> str:
            return f'{row[key]:5.2f} ({row[key] / whole:3.0%})'

        certified = row['map'] + row['build'] + row['solve']
        print(f'{seed:>4} {row["vertices"]:>9,} {row["arcs"]:>9,} {row["sites"]:>9,} | '
              f'{share("map")} {share("build")} {share("solve")} | {certified:9.2f} | '
              f'{share("smooth_guarantee")} | {row["plan"]:7.2f} | {row["value"]:12.10f} '
              f'{row["lp_value"]:12.10f} {row["gap"]:8.1e} {row["routes"]:>6} '
              f'{row["rounds"]!s:>6} {row["peak_mib"]:>6.0f}', flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
