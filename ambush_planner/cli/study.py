"""``ambush-planner study``: the convergence study of Section IV.B (the paper's Figs. 9 and 10)."""
from __future__ import annotations

import argparse
import json
import sys
from dataclasses import asdict, replace
from pathlib import Path

from ..errors import InvalidSettingsError
from ..sampled.study import (BELOW, EXACTNESS_MAPS, WITHIN, ExactnessConfig, Study, StudyConfig,
                             converged_level, run_exactness, summarise, summarise_exactness)
from .site_flags import add_site_generation_flags


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        'study', help='convergence of the sampled game to 1/l_R (Figs. 9 and 10)',
        description='Solve the sampled game on the paper-like example environment (value vs '
                    '|V|) and on random polygonal environments (value x l_R vs density) for the '
                    '8-grid and RRG. Writes study.csv, summary.json, fig9_example.png and '
                    'fig10_random.png to --out; progress goes to stderr. Long: see --quick.')
    p.add_argument('--out', default='study', metavar='DIR', help='output folder (default study/)')
    p.add_argument('--quick', action='store_true', help='a preset of a few seconds')
    p.add_argument('--environments', type=int, metavar='N', help='random environments (25)')
    p.add_argument('--grid-divisors', metavar='F,F,...',
                   help='grid spacings R/F on the random environments (1,2,3,4,6,8)')
    p.add_argument('--rrg-samples', metavar='N,N,...',
                   help='RRG sample counts on the random environments (250,500,1000,2000)')
    p.add_argument('--seeds', type=int, metavar='S', help='RRG seeds on the example (5)')
    p.add_argument('--radius', type=float, metavar='R',
                   help='R on the random environments (0.8 m)')
    p.add_argument('--ambush-divisor', type=float, metavar='F',
                   help='ambush sites every R/F (default 3)')
    p.add_argument('--robust', action='store_true', help='plan robustly (sample --robust)')
    add_site_generation_flags(p, on='on', rounds='16')
    p.add_argument('--exactness', action='store_true',
                   help='the exactness study instead: default plans on random polygon maps and '
                        'their rasterized grids, exposure / optimum and guarantee / exposure')
    p.add_argument('--radii', metavar='R,R,...',
                   help='--exactness: the radii R (m; default 0.5,0.8,1.2)')
    p.add_argument('--maps', metavar='KIND,...',
                   help='--exactness: polygon, grid, inside (default all three)')
    p.add_argument('--skip-example', action='store_true', help='only the random environments')
    p.add_argument('--resume', action='store_true',
                   help='keep the rows already in DIR/study.csv and run only the missing ones')
    p.set_defaults(run=run)


def config_from(args: argparse.Namespace) -> StudyConfig:
    config = StudyConfig.quick() if args.quick else StudyConfig()
    changes: dict = {}
    if args.environments is not None:
        changes['num_environments'] = _positive(args.environments, '--environments')
    if args.grid_divisors:
        changes['grid_divisors'] = tuple(_numbers(args.grid_divisors, '--grid-divisors', float))
    if args.rrg_samples:
        changes['rrg_samples'] = tuple(_numbers(args.rrg_samples, '--rrg-samples', int))
    if args.seeds is not None:
        changes['example_seeds'] = _positive(args.seeds, '--seeds')
    if args.robust:
        changes['robust'] = True
    if args.gap_sites is not None:
        changes['gap_sites'] = args.gap_sites
    if args.offsets is not None:
        changes['offset_vertices'] = args.offsets
    if args.site_rounds is not None:
        if args.site_rounds < 0:
            raise InvalidSettingsError(f'--site-rounds must be >= 0, got {args.site_rounds}')
        changes['site_rounds'] = args.site_rounds
    if args.ambush_divisor is not None:
        if not args.ambush_divisor > 0:
            raise InvalidSettingsError(f'--ambush-divisor must be > 0, got {args.ambush_divisor}')
        changes['ambush_divisor'] = args.ambush_divisor
    if args.skip_example:
        changes['example_grid_divisors'] = ()
        changes['example_rrg_samples'] = ()
    if args.radius is not None:
        if not args.radius > 0:
            raise InvalidSettingsError(f'--radius must be > 0, got {args.radius}')
        changes['random_radius'] = args.radius
    return replace(config, **changes)


def run_exactness_study(args: argparse.Namespace) -> int:
    """``study --exactness``: rows to DIR/exactness.csv, the figure DIR/exactness.png, a table."""
    changes: dict = {}
    if args.environments is not None:
        changes['num_environments'] = _positive(args.environments, '--environments')
    if args.radii:
        changes['radii'] = tuple(_numbers(args.radii, '--radii', float))
    if args.maps:
        maps = tuple(m.strip() for m in args.maps.split(','))
        if not maps or any(m not in EXACTNESS_MAPS for m in maps):
            raise InvalidSettingsError(f'--maps takes {", ".join(EXACTNESS_MAPS)} (comma '
                                       f'separated), got {args.maps!r}')
        changes['maps'] = maps
    config = replace(ExactnessConfig(), **changes)
    out = Path(args.out)
    rows = run_exactness(config, out / 'exactness.csv',
                         progress=lambda message: print(message, file=sys.stderr, flush=True),
                         resume=args.resume)
    from ..figures.sampled import save_exactness_figure
    figure = save_exactness_figure(rows, out / 'exactness.png')
    print(f'  {"map":7} {"R":>4} {"plans":>5} {"timed out":>9} {"exposure x l_R":>14} '
          f'{"max":>6} {"<= 1.02":>7} {"exposure x chain":>16} {"max":>6} {"<= 1.02":>7} '
          f'{"guarantee / exposure max":>24} {"<= 1.05":>7} {"mean s":>6} {"max s":>6}')
    for s in summarise_exactness(rows):
        print(f'  {s.map:7} {s.radius:4g} {s.plans:5d} {s.timed_out:9d} '
              f'{s.mean_exposure_ratio:14.3f} {s.max_exposure_ratio:6.3f} '
              f'{s.exposure_within:7.0%} {s.mean_bound_ratio:16.3f} {s.max_bound_ratio:6.3f} '
              f'{s.bound_within:7.0%} {s.max_guarantee_ratio:24.4f} {s.guarantee_within:7.0%} '
              f'{s.mean_seconds:6.1f} {s.max_seconds:6.1f}')
    print(f'wrote {out / "exactness.csv"}, {figure}')
    return 0


def run(args: argparse.Namespace) -> int:
    if args.exactness:
        return run_exactness_study(args)
    config = config_from(args)
    out = Path(args.out)
    study = Study(config, out / 'study.csv',
                  progress=lambda message: print(message, file=sys.stderr, flush=True))
    rows = study.run(resume=args.resume)
    from ..figures.sampled import save_study_figures
    figures = save_study_figures(rows, out)
    levels = summarise(rows)
    result = {'config': asdict(config), 'levels': [asdict(s) for s in levels], 'converged': {}}
    print(f'random environments: value x l_R by density (within 5 %: |ratio - 1| <= {WITHIN}; '
          f'not below: ratio >= {1 - BELOW})')
    print(f'  {"builder":7} {"density":>8} {"mean |V|":>9} {"mean ratio":>10} {"within":>7} '
          f'{"not below":>9} {"guarantee ok":>12} {"attained":>8} {"att. within":>11} '
          f'{"no path":>7}')
    for s in levels:
        density = f'R/{s.density:g}' if s.builder == 'grid' else f'n={int(s.density)}'
        print(f'  {s.builder:7} {density:>8} {s.mean_vertices:9.0f} {s.mean_ratio:10.3f} '
              f'{s.within:7.0%} {s.not_below:9.0%} {s.guaranteed_ok:12.0%} '
              f'{s.mean_attained:8.3f} {s.attained_within:11.0%} {s.undefined:7d}')
    for builder in ('grid', 'rrg'):
        level = converged_level(levels, builder)
        result['converged'][builder] = None if level is None else asdict(level)
        text = 'not reached' if level is None else (
            f'from {"h = R/%g" % level.density if builder == "grid" else "n = %d" % level.density}'
            f' (mean |V| = {level.mean_vertices:.0f})')
        print(f'{builder}: >= 90 % of environments within 5 % of 1/l_R {text}')
    (out / 'summary.json').write_text(json.dumps(result, indent=1) + '\n')
    print('wrote ' + ', '.join(str(p) for p in [out / 'study.csv', out / 'summary.json', *figures]))
    return 0


def _positive(value: int, name: str) -> int:
    if value < 1:
        raise InvalidSettingsError(f'{name} must be >= 1, got {value}')
    return value


def _numbers(text: str, name: str, kind: type) -> list:
    try:
        values = [kind(v) for v in text.split(',') if v.strip()]
    except ValueError:
        raise InvalidSettingsError(f'{name} must be comma-separated numbers, got {text!r}') from None
    if not values or any(v <= 0 for v in values):
        raise InvalidSettingsError(f'{name} must be positive numbers, got {text!r}')
    return values
