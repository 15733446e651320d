"""``ambush-planner front MAP --radius R``: the ambush probability against the expected route
length, from the shortest path to the unbudgeted optimum (the exact breakpoints)."""
from __future__ import annotations

import argparse
import csv
import math

from ..front import MAX_FRONT_SOLVES
from ..polygon import PolygonEnvironment
from ..sampled import SampledFront, plan_front
from .output import print_json
from .sample import add_game_arguments, game_inputs

#: The columns of ``--csv`` and the keys of each point in ``--json``.
COLUMNS = ('expected_length', 'max_length', 'length_ratio', 'value', 'lp_value', 'length_price',
           'routes')


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        'front', help='the Pareto front of ambush probability against expected route length',
        description='Solve the sampled game under every length budget from the shortest path '
                    'to the unbudgeted optimum and print the breakpoints of the front (the '
                    'value is convex and piecewise linear in the budget: mixing two '
                    'neighbouring plans gives every point between them). Settings as for '
                    '`ambush-planner sample`.')
    add_game_arguments(p)
    p.add_argument('--max-solves', type=int, default=MAX_FRONT_SOLVES, metavar='N',
                   help='LPs to solve at most (default %(default)s); past them the front is '
                        'marked approximate')
    p.add_argument('--json', action='store_true',
                   help='print {"points": [{"expected_length": ..., "value": ...}, ...], ...}')
    p.add_argument('--plot', metavar='OUT.png', help='write a figure of the front')
    p.add_argument('--csv', metavar='OUT.csv', help='write the points as CSV')
    p.set_defaults(run=run)


def points(front: SampledFront) -> list[dict]:
    """One dict per breakpoint (keys :data:`COLUMNS`; lengths in m, values probabilities):
    ``max_length`` the budget on the graph routes' expected length, ``length_ratio`` it over
    the shortest path, ``expected_length`` what the routes handed out drive (no more)."""
    return [{'expected_length': p.expected_length, 'max_length': budget,
             'length_ratio': budget / front.shortest_length if front.shortest_length > 0
             else 1.0,
             'value': p.value, 'lp_value': p.lp_value,
             'length_price': p.result.length_price, 'routes': len(p.routes)}
            for p, budget in zip(front.plans, front.budgets)]


def run(args: argparse.Namespace) -> int:
    world, settings, inputs = game_inputs(args)
    front = plan_front(world, settings, max_solves=args.max_solves, **inputs)
    rows = points(front)
    if args.csv:
        with open(args.csv, 'w', newline='') as out:
            writer = csv.DictWriter(out, fieldnames=COLUMNS)
            writer.writeheader()
            writer.writerows(rows)
    if args.plot:
        from ..figures.front import save_front
        save_front(front, args.plot, world=world, title=f'{args.map}, R = {args.radius:g} m')
    if args.json:
        print_json({'points': rows, 'shortest_length': front.shortest_length,
                    'unbudgeted_length': front.unbudgeted.expected_length,
                    'exact': front.exact, 'solves': front.solves, 'seconds': front.seconds,
                    'polygon_map': isinstance(world, PolygonEnvironment)})
        return 0
    kind = 'exact breakpoints' if front.exact else \
        f'approximate: {args.max_solves} solves did not prove every segment'
    print(f'shortest path {front.shortest_length:.2f} m; {len(rows)} points ({kind}); '
          f'{front.solves} solves in {front.seconds:.2f} s')
    print(' budget x shortest   expected length (m)   value (anywhere)   LP value   routes')
    for row in rows:
        print(f'  {row["length_ratio"]:16.4f}   {row["expected_length"]:19.2f}   '
              f'{row["value"]:16.6g}   {row["lp_value"]:8.6g}   {row["routes"]:6d}')
    print('the budget bounds the graph routes\' expected length; the routes handed out '
          '(smoothed) drive no more.\nBetween two points, mixing their plans gives the straight '
          'line between them.')
    last, free = front.plans[-1], front.unbudgeted
    if free.expected_length > last.expected_length * (1 + 1e-6):
        ratio = math.ceil(1e4 * rows[-1]['length_ratio']) / 1e4
        print(f'the plan without a budget drives {free.expected_length:.2f} m on average for '
              f'the same value; --max-length-ratio {ratio:.4f} gets it with about '
              f'{last.expected_length:.2f} m')
    for name in ('csv', 'plot'):
        if getattr(args, name):
            print(f'{name}: {getattr(args, name)}')
    return 0
