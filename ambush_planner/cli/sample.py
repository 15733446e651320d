"""``ambush-planner sample MAP --radius R``: the sampled continuous game (Section IV) on a map.

MAP is a polygon environment (JSON) or a map_server occupancy grid (YAML + image).
"""
from __future__ import annotations

import argparse
import dataclasses
import math
import sys
import time
from pathlib import Path

from ..continuous.chains import BlockingChain
from ..errors import InvalidSettingsError
from ..geometry import turning_radius
from ..occupancy import OccupancyGrid
from ..polygon import PolygonEnvironment
from ..progress import Progress
from ..sampled import SampledGameSettings, SampledPlan, make_world, plan
from ..sampled.chain_bound import bound_value, chain_bound
from ..sampled.settings import (CAPTURE_RULES, DEFAULT_TIME_LIMIT, GRAPH_TYPES, SITE_SAMPLINGS,
                                default)
from .output import print_json
from .site_flags import add_site_generation_flags


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        'sample', help='solve the sampled continuous ambush game on a polygon or occupancy map',
        description='Sample a graph over the map (8-grid, PRM* or RRG), put ambush sites with '
                    'reach R all over it (obstacles included), solve the LP and report BLUE\'s '
                    'routes, RED\'s sites and a guarantee that holds against ambushes anywhere. '
                    'MAP: a polygon environment (.json) or a map_server map (.yaml).')
    add_game_arguments(p)
    p.add_argument('--max-length-ratio', type=float, default=default('max_length_ratio'),
                   metavar='B', help='keep the expected route length within B times the '
                   'shortest path (B >= 1; default 0: no budget); see `ambush-planner front`')
    p.add_argument('--lower-bound', action='store_true',
                   help='also find RED\'s blocking chain between --start and --goal (uniform '
                   'rewards): no plan concedes less than its bound, so value / bound bounds '
                   'how far the plan is from the optimum')
    p.add_argument('--json', action='store_true', help='print one JSON object')
    p.add_argument('--plot', metavar='OUT.png', help='write a figure like the paper\'s Fig. 8')
    p.set_defaults(run=run)


def add_game_arguments(p: argparse.ArgumentParser) -> None:
    """The map and the sampled game's settings (shared by ``sample`` and ``front``)."""
    p.add_argument('map', metavar='MAP')
    p.add_argument('--radius', '-R', type=float, required=True, metavar='R',
                   help='ambush radius R (m): BLUE is caught within this distance of an ambush')
    p.add_argument('--graph', default=default('graph_type'), choices=GRAPH_TYPES,
                   help=f'graph builder (default {default("graph_type")})')
    p.add_argument('--nodes', type=int, metavar='N',
                   help='PRM*/RRG: samples; grid: about N vertices (spacing sqrt(free area / N))')
    p.add_argument('--spacing', type=float, metavar='H', help='grid step (m; default R/3)')
    p.add_argument('--min-turning-radius', type=float, metavar='M',
                   help='lattice: the vehicle\'s minimum turning radius (m; default R); every '
                        'route has curvature <= 1/M')
    p.add_argument('--start-heading', type=float, metavar='DEG',
                   help='lattice: the direction the vehicle faces at --start (degrees, '
                        'counter-clockwise from +x; default: any)')
    p.add_argument('--ambush-spacing', type=float, metavar='H',
                   help='ambush-site lattice step (m; default R/3)')
    p.add_argument('--ambush-sampling', default=default('ambush_sampling'),
                   choices=SITE_SAMPLINGS)
    add_site_generation_flags(p, on='on for polygon maps, off for occupancy grids',
                              rounds='16 for polygon maps, 0 for occupancy grids')
    p.add_argument('--offset-spacing', type=float, metavar='H',
                   help='spacing of the offset vertices (m; default R/4)')
    p.add_argument('--capture', default=default('capture'), choices=CAPTURE_RULES,
                   help='segment: an edge passing within R is caught (default); nodes: the '
                        "paper's rule, only vertices within R count")
    p.add_argument('--robust', action=argparse.BooleanOptionalAction, default=None,
                   help='grow reach zones by the site spacing / sqrt(2), so that the LP value '
                        'bounds an ambush anywhere (k = 1; default: on for occupancy grids, '
                        'off for polygon maps)')
    p.add_argument('--smoothing', action=argparse.BooleanOptionalAction,
                   default=default('smoothing'),
                   help='shortcut and chamfer the routes in the free space without entering any '
                        'ambush zone more often (default on)')
    p.add_argument('--exact-routes', action=argparse.BooleanOptionalAction,
                   default=default('exact_routes'),
                   help="hand out the continuous game's routes where they apply (a polygon "
                        "map entered and left at its segments; start and goal near the map's "
                        'outer walls) when their guarantee is no higher (default on)')
    p.add_argument('--ambushes', type=int, default=default('num_ambushes'), metavar='K',
                   help='number of ambushes')
    p.add_argument('--start', metavar='X,Y', help='start position (m); default the source segment')
    p.add_argument('--goal', metavar='X,Y', help='goal position (m); default the sink segment')
    p.add_argument('--safe-radius', type=float, metavar='M',
                   help='no ambush reward within M of start and goal (default 2R; 0 at segments)')
    p.add_argument('--vehicle-radius', type=float, default=default('vehicle_radius'),
                   metavar='M', help='inflate obstacles by M (default %(default)s)')
    p.add_argument('--occupied-threshold', type=int, default=default('occupied_threshold'),
                   metavar='T', help='grid cells >= T (0..100) are obstacles (default %(default)s)')
    p.add_argument('--unknown-free', action='store_true', help='treat unknown grid cells as free')
    p.add_argument('--rewards', metavar='REWARDS.yaml',
                   help='reward layer (map_server YAML, 0..100 scaled to alpha 0..1)')
    p.add_argument('--seed', type=int, help='seed of the sampling (default OS entropy)')
    p.add_argument('--time-limit', type=float, default=DEFAULT_TIME_LIMIT, metavar='S',
                   help='seconds the solve may take (default %(default)s): it stops with the '
                        'best routes found and their guarantee (the certificate then has a gap)')


def read_map(path: str | Path) -> PolygonEnvironment | OccupancyGrid:
    """A polygon environment (.json) or an occupancy grid (.yaml / .yml)."""
    if Path(path).suffix.lower() in ('.yaml', '.yml'):
        return OccupancyGrid.from_yaml(path)
    return PolygonEnvironment.from_json(path)


def parse_point(text: str | None, name: str) -> tuple[float, float] | None:
    if text is None:
        return None
    try:
        x, y = (float(v) for v in text.split(','))
    except ValueError:
        raise InvalidSettingsError(f'--{name} must be X,Y in metres, got {text!r}') from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise InvalidSettingsError(f'--{name} must be finite, got {text!r}')
    return x, y


def settings_from(args: argparse.Namespace, world: PolygonEnvironment | OccupancyGrid
                  ) -> SampledGameSettings:
    settings = SampledGameSettings(
        ambush_radius=args.radius, num_ambushes=args.ambushes, graph_type=args.graph,
        graph_spacing=args.spacing, min_turning_radius=args.min_turning_radius,
        ambush_spacing=args.ambush_spacing,
        ambush_sampling=args.ambush_sampling, gap_sites=args.gap_sites,
        offset_vertices=args.offsets, offset_spacing=args.offset_spacing,
        site_rounds=args.site_rounds, capture=args.capture, safe_radius=args.safe_radius,
        vehicle_radius=args.vehicle_radius, occupied_threshold=args.occupied_threshold,
        unknown_is_occupied=not args.unknown_free, robust=args.robust, smoothing=args.smoothing,
        exact_routes=args.exact_routes,
        max_length_ratio=getattr(args, 'max_length_ratio', default('max_length_ratio')),
        seed=args.seed)
    if args.nodes is None:
        return settings
    if args.nodes < 2:
        raise InvalidSettingsError(f'--nodes must be >= 2, got {args.nodes}')
    if args.graph not in ('grid', 'lattice'):
        return dataclasses.replace(settings, num_samples=args.nodes)
    if args.spacing is not None:
        raise InvalidSettingsError(f'give --nodes or --spacing for a {args.graph}, not both')
    area = make_world(world, settings).space.area
    return dataclasses.replace(settings, graph_spacing=math.sqrt(area / args.nodes))


def summary(result: SampledPlan, polygon_map: bool = False) -> dict:
    """The JSON document of a solved sampled game (see the README); ``polygon_map`` resolves
    the settings whose default depends on the map kind."""
    s = result.settings
    return {
        'value': result.value,
        'guaranteed_value': result.guaranteed_value,
        'lp_value': result.lp_value,
        'guarantee_attained': result.guarantee.attained,
        'expected_length': result.expected_length,
        'shortest_length': result.shortest_length,
        'length_price': 0.0 if result.result is None else result.result.length_price,
        'num_vertices': result.num_vertices,
        'num_edges': result.num_edges,
        'num_ambush_sites': result.num_ambush_sites,
        'build_seconds': result.build_seconds,
        'solve_seconds': result.solve_seconds,
        'frame_id': result.frame_id,
        'settings': {'ambush_radius': s.ambush_radius, 'num_ambushes': s.num_ambushes,
                     'graph_type': s.graph_type, 'graph_spacing': s.graph_spacing_m,
                     'num_samples': s.num_samples, 'ambush_spacing': s.ambush_spacing_m,
                     'capture': s.capture, 'robust': s.robust_on(polygon_map), 'seed': s.seed,
                     'gap_sites': s.gap_sites_on(polygon_map),
                     'offset_vertices': s.offset_vertices_on(polygon_map),
                     'offset_spacing': s.offset_spacing_m,
                     'site_rounds': s.site_rounds_for(polygon_map),
                     'max_length_ratio': s.max_length_ratio, 'smoothing': s.smoothing_on,
                     'exact_routes': s.exact_routes,
                     'min_turning_radius': s.min_turning_radius_m
                     if s.graph_type == 'lattice' else None},
        'smoothed': result.smoothed,
        'exact': None if result.exact is None else {'num_routes': result.exact.num_routes,
                                                    'proven_optimal': result.proven_optimal},
        'site_rounds': result.site_rounds,
        'rounds_seconds': result.rounds_seconds,
        'stopped_after': result.stopped_after,
        'exact_steps': result.exact_steps,
        'smoothed_routes': result.smoothed_routes,
        'routes': [{'probability': p, 'points': pts} for p, pts in result.routes],
        'red': [{'x': r.x, 'y': r.y, 'probability': r.probability, 'reward': r.reward}
                for r in result.red],
        'certificate': {'upper': result.certificate.upper, 'lower': result.certificate.lower,
                        'gap': result.certificate.gap},
    }


#: A plan running longer than this (s) reports its stages on stderr.
QUIET_SECONDS = 5.0


def stderr_progress(quiet: float = QUIET_SECONDS):
    """A progress callback that prints each stage to stderr once the plan has run ``quiet``
    seconds, so that a long plan says what it is doing."""
    started = time.perf_counter()

    def report(progress: Progress) -> None:
        elapsed = time.perf_counter() - started
        if elapsed >= quiet:
            round_ = f' {progress.round}' if progress.round else ''
            print(f'[{elapsed:6.1f} s] {progress.stage}{round_}: {progress.detail}',
                  file=sys.stderr, flush=True)
    return report


def game_inputs(args: argparse.Namespace) -> tuple[PolygonEnvironment | OccupancyGrid,
                                                     SampledGameSettings, dict]:
    """The map, the settings and the other keyword arguments of ``plan`` (start, goal, reward
    layer, time limit) from the arguments of :func:`add_game_arguments`."""
    world = read_map(args.map)
    rewards = OccupancyGrid.from_yaml(args.rewards) if args.rewards else None
    return world, settings_from(args, world), dict(
        start=parse_point(args.start, 'start'), goal=parse_point(args.goal, 'goal'),
        rewards=rewards, time_limit=args.time_limit,
        start_heading=None if args.start_heading is None else math.radians(args.start_heading))


def lower_bound(args: argparse.Namespace, world: PolygonEnvironment | OccupancyGrid,
                settings: SampledGameSettings, inputs: dict) -> BlockingChain | None:
    """RED's blocking chain for ``--lower-bound`` (None without it); refuses what it cannot
    bound with :class:`InvalidSettingsError`."""
    if not getattr(args, 'lower_bound', False):
        return None
    if inputs['start'] is None or inputs['goal'] is None:
        raise InvalidSettingsError('--lower-bound needs --start and --goal (with source and '
                                   'sink segments the optimum is 1/l_R: ambush-planner polygon)')
    if inputs['rewards'] is not None:
        raise InvalidSettingsError('--lower-bound holds for uniform rewards: drop --rewards')
    return chain_bound(world, settings, inputs['start'], inputs['goal'])


def run(args: argparse.Namespace) -> int:
    world, settings, inputs = game_inputs(args)
    chain = lower_bound(args, world, settings, inputs)
    result = plan(world, settings, progress=stderr_progress(), **inputs)
    bound = None if chain is None else float(bound_value(chain, settings.num_ambushes))
    if args.plot:
        from ..figures.sampled import save_plans
        save_plans([result], world, args.plot, columns=1, width=7.0, chains=[chain])
    if args.json:
        document = summary(result, isinstance(world, PolygonEnvironment))
        if chain is not None:
            document['lower_bound'] = {'value': bound, 'chain': chain.centres.tolist()}
        print_json(document)
        return 0
    s = result.settings
    if s.graph_type == 'lattice':
        tightest = min(turning_radius(r.points) for r in result.routes)
        print(f'maneuver lattice: turning radius {s.min_turning_radius_m:g} m, step '
              f'{result.graph.spacing:.4g} m; tightest turn on the routes: '
              + ('none (straight)' if tightest == math.inf else f'radius {tightest:.4g} m'))
    print(f'{s.graph_type} graph: {result.num_vertices} vertices, {result.num_edges} edges; '
          f'{result.num_ambush_sites} ambush sites (R = {s.ambush_radius:g} m, '
          f'{s.capture} rule{", robust" if s.robust else ""}, k = {s.num_ambushes})')
    lp = 'not solved (the exact routes are proven)' if result.result is None \
        else f'{result.lp_value:.6g}'
    print(f'value against an ambush anywhere: {result.value:.6g} (attained '
          f'{result.guarantee.attained:.6g})   LP value on the sampled sites: {lp}')
    if result.exact is not None:
        n = result.exact.num_routes
        discs = len(result.exact.red_points)
        print(f"exact routes: the continuous game's {n} routes, no two caught by one ambush"
              + (f", proven optimal by RED's {n} discs" if result.proven_optimal else
                 f"; RED's best chain found has {discs} discs" if discs else
                 '; no chain of RED was found'))
    if chain is not None:
        print(f'lower bound: {bound:.6g} (RED\'s blocking chain of {chain.length} discs'
              + (f'; value / bound = {result.value / bound:.4g})' if bound else
                 ': none found)'))
    budget = f'; budget {s.max_length_ratio:g} x the shortest' if s.max_length_ratio else ''
    print(f'expected route length: {result.expected_length:.2f} m (shortest path '
          f'{result.shortest_length:.2f} m{budget})')
    of = " of the continuous game (RED's discs, the routes' guarantee)" \
        if result.exact is not None else ''
    print(f'certificate{of}: upper {result.certificate.upper:.9g}, lower '
          f'{result.certificate.lower:.9g}, gap {result.certificate.gap:.2e}')
    if result.stopped_after == 0:
        print("the time limit left no time to solve the LP and finish its routes: the "
              "continuous game's routes are handed out")
    elif result.stopped_after is not None and result.exact is not None:
        print(f'the time limit stopped the LP after {result.stopped_after} rounds (the routes '
              "handed out are the continuous game's)")
    elif result.stopped_after is not None:
        print(f'the time limit stopped the solver after {result.stopped_after} rounds: these '
              'are the best routes found, not an optimum (the value above holds for them)')
    rounds = (f', {result.site_rounds} site rounds {result.rounds_seconds:.2f} s'
              if result.site_rounds else '')
    exact = f', exact routes {result.exact.seconds:.2f} s' if result.exact is not None else ''
    print(f'time: build {result.build_seconds:.2f} s, solve {result.solve_seconds:.2f} s{rounds}'
          f'{exact}, guarantee {result.guarantee_seconds:.2f} s')
    print(f'BLUE routes ({len(result.routes)}):')
    for p, pts in result.routes[:10]:
        print(f'  {p:.6f}  {len(pts)} points, ({pts[0, 0]:.2f}, {pts[0, 1]:.2f}) -> '
              f'({pts[-1, 0]:.2f}, {pts[-1, 1]:.2f})')
    if len(result.routes) > 10:
        print(f'  ... {len(result.routes) - 10} more')
    print(f'RED ambush sites ({len(result.red)}):')
    for r in result.red[:10]:
        print(f'  ({r.x:8.3f}, {r.y:8.3f})  {r.probability:.6f}')
    if len(result.red) > 10:
        print(f'  ... {len(result.red) - 10} more')
    if args.plot:
        print(f'figure: {args.plot}')
    return 0
