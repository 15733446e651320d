"""What a minimum turning radius costs: on the demo city (streets 4.5-6 m wide, R = 4 m) and on
a seeded 120 x 80 m block city (streets 4-8 m wide, R = 5 m), the 8-connected grid (the
reference: smoothed routes, no turning limit) against the maneuver lattice at several radii M,
in one run.

Prints, per graph: the value against an ambush anywhere, the LP value, the certificate's gap,
the routes, the expected length, the tightest turn on the routes, the graph's size, and the
time (build, solve, total) with its ratio to the grid's total. Run:
``.venv/bin/python benchmarks/bench_lattice.py [--radii 3,4,6,8,10,12,15] [--plot OUT.png]``
(``--plot``: the block city's grid routes and lattice routes at the radii of ``--plot-radii``;
``--primitives OUT.png``: the motion primitives).
"""
from __future__ import annotations

import argparse
import time

from ambush_planner.demo_map import demo_map
from ambush_planner.environments import block_city
from ambush_planner.errors import NoPathError
from ambush_planner.geometry import turning_radius
from ambush_planner.sampled import SampledGameSettings, plan


def row(name: str, result, seconds: float, reference: float) -> str:
    tightest = min(turning_radius(r.points) for r in result.routes)
    turn = 'straight' if tightest == float('inf') else f'{tightest:.2f}'
    return (f'| {name} | {result.value:.4f} | {result.lp_value:.4f} | '
            f'{result.certificate.gap:.1e} | {len(result.routes)} | '
            f'{result.expected_length:.1f} | {turn} | {result.num_vertices} | '
            f'{result.game.num_arcs} | {result.build_seconds:.2f} | {result.solve_seconds:.2f} | '
            f'{seconds:.2f} | {seconds / reference:.1f} |')


def maps():
    """(name, map, R (m), start and goal) of the benchmark's maps."""
    grid, meta = demo_map()
    yield ('demo city', grid, float(meta['ambush_radius']),
           dict(start=tuple(meta['start']), goal=tuple(meta['goal'])))
    city, start, goal = block_city(120, 80)
    yield 'block city 120 x 80 m', city, 5.0, dict(start=start, goal=goal)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--radii', default='3,4,6,8,10,12,15', help='turning radii M (m)')
    parser.add_argument('--plot', metavar='OUT.png')
    parser.add_argument('--plot-radii', default='6,10,15',
                        help='lattice radii drawn by --plot (block city)')
    parser.add_argument('--primitives', metavar='OUT.png', help='draw the motion primitives')
    args = parser.parse_args()
    if args.primitives:
        from ambush_planner.figures.maneuvers import save_primitives
        save_primitives(args.primitives)
    wanted = {float(m) for m in args.plot_radii.split(',')}
    for name, world, radius, ends in maps():
        started = time.perf_counter()
        reference_plan = plan(world, SampledGameSettings(ambush_radius=radius, seed=0), **ends)
        reference = time.perf_counter() - started
        print(f'\n{name}: {world.width} x {world.height} cells at {world.resolution:g} m, R = '
              f'{radius:g} m, node defaults otherwise (robust; smoothing on the grid)')
        print('| graph | value (anywhere) | LP value | gap | routes | expected length (m) | '
              'tightest turn (m) | vertices | arcs | build (s) | solve (s) | total (s) | '
              'x grid |')
        print('|---|---|---|---|---|---|---|---|---|---|---|---|---|')
        print(row('grid (no turning limit)', reference_plan, reference, reference))
        drawn = [(reference_plan, 'grid, smoothed (no turning limit): value '
                  f'{reference_plan.value:.3f}')]
        for m in (float(v) for v in args.radii.split(',')):
            settings = SampledGameSettings(ambush_radius=radius, graph_type='lattice',
                                           min_turning_radius=m, seed=0)
            started = time.perf_counter()
            try:
                result = plan(world, settings, **ends)
            except NoPathError as exc:
                print(f'| lattice M = {m:g} m | no route: {exc} |')
                continue
            seconds = time.perf_counter() - started
            print(row(f'lattice M = {m:g} m (step {result.graph.spacing:.3g} m)', result,
                      seconds, reference))
            if m in wanted:
                drawn.append((result, f'lattice, turning radius {m:g} m: value '
                              f'{result.value:.3f}'))
    if args.plot:
        from ambush_planner.figures.sampled import save_plans
        save_plans([p for p, _ in drawn], world, args.plot, columns=2,
                   titles=[t for _, t in drawn], width=5.0)
        print(f'wrote {args.plot}')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
