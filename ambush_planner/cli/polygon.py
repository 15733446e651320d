"""``ambush-planner polygon ENV.json --radius R``: the continuous game of Section III."""
from __future__ import annotations

import argparse

from ..continuous.cut import check_radius, critical_graph
from ..continuous.game import ContinuousGameResult, solve_continuous
from ..polygon import PolygonEnvironment
from .output import print_json


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        'polygon', help='solve the continuous ambush game on a polygonal environment (JSON)',
        description='Solve the continuous ambush game (Theorem III.2) on a polygonal environment '
                    '{"boundary", "holes", "source", "sink"}: the ambush-minimal cut, the value '
                    '1/l_R, RED\'s ambush points and BLUE\'s routes, both checked geometrically.')
    p.add_argument('environment', metavar='ENV.json')
    p.add_argument('--radius', '-R', type=float, required=True, metavar='R',
                   help='ambush radius R in metres (> 0): BLUE is caught within distance R')
    p.add_argument('--no-routes', action='store_true',
                   help="skip the construction of BLUE's routes (the slowest part)")
    p.add_argument('--json', action='store_true', help='print one JSON object')
    p.add_argument('--plot', metavar='OUT.png', help='write a figure of the solution')
    p.set_defaults(run=run)


def _xy(coords) -> list[list[float]]:
    return [[float(x), float(y)] for x, y in coords]


def summary(result: ContinuousGameResult) -> dict:
    """The JSON document of a solved continuous game (see the README)."""
    cut = result.cut
    return {
        'radius': result.radius,
        'l_R': result.l_R,
        'value': float(result.value),
        'value_fraction': str(result.value),
        'cut': [_xy(s.coords) for s in cut.segments],
        'cut_nodes': [str(n) for n in cut.path],
        'cut_counts': list(cut.counts),
        'cut_length': cut.length,
        'ambush_points': _xy(result.ambush_points),
        'ambush_probability': float(result.value),
        'separation_ok': result.separation_ok,
        'blue_routes': [_xy(r.coords) for r in result.blue_routes],
        'blue_probability': float(result.blue_probability) if result.blue_probability else None,
        'routes_found': result.routes_found,
        'routes_ok': result.routes.ok,
        'min_route_separation': result.routes.min_separation,
        'optimal': result.optimal,
    }


def run(args: argparse.Namespace) -> int:
    radius = check_radius(args.radius)
    env = PolygonEnvironment.from_json(args.environment)
    graph = critical_graph(env)
    result = solve_continuous(env, radius, routes=not args.no_routes, graph=graph)
    if args.plot:
        from ..figures.continuous import save_figure     # matplotlib only when asked
        save_figure(result, args.plot, graph)
    if args.json:
        print_json(summary(result))
        return 0
    cut = result.cut
    print(f'{len(env.holes)} holes, ambush radius R = {radius:g} m')
    print(f'ambush-minimal cut: {" -> ".join(map(str, cut.path))}, counts '
          f'{" + ".join(map(str, cut.counts))} = l_R = {result.l_R} (length {cut.length:.4g} m)')
    print(f'game value: {result.value} = {float(result.value):.6g}')
    print(f'RED: {len(result.ambush_points)} ambush points, each with probability {result.value}; '
          f'discs separate source from sink: {"yes" if result.separation_ok else "NO"}')
    for x, y in result.ambush_points:
        print(f'  ({x:.4f}, {y:.4f})')
    if args.no_routes:
        print('BLUE: routes not constructed (--no-routes)')
    else:
        print(f'BLUE: {result.routes_found} of {result.l_R} routes, min separation '
              f'{result.routes.min_separation:.12g} m (> 2R = {2 * radius:g}: '
              f'{"yes" if result.routes.ok else "NO"})')
        print('optimal (both strategies checked): ' + ('yes' if result.optimal else
              f'no, value in [{result.lower}, {result.upper}]'))
    if args.plot:
        print(f'figure written to {args.plot}')
    return 0
