"""The hard regime and city scale: the one-shot LP and the fast solver side by side, one run.

Instances (all built through the product path, ``ambush_planner.sampled.planner.build``):

- ``r6-<seed>``: a random 10 x 6 m map (2-6 holes, :func:`~ambush_planner.environments.
  random_environment`, rasterized at 2.5 cm), R = 0.8 m, grid and sites every R / 6, the
  segment rule: ~3,000 vertices, ~2,900 sites, uniform threat (the hard regime);
- ``huge``: the 50k-vertex grid of ``bench_solver.py`` (sites every R / 13, node rule);
- ``district``: a 2 x 2 km district (:func:`~ambush_planner.environments.district`, 0.5 m per
  cell, 16M cells), R = 10 m, the node's defaults with robust planning (grid and sites every
  R / 3, segment rule), corner to corner.

Each in up to three variants (``--variants``): ``uniform`` rewards, ``near`` uniform (alpha
0.95-1 in 1 m blocks; 50 m blocks on the district) and ``k3`` (uniform, k = 3). Every solve
runs in a child process (its peak memory ``VmHWM`` is its own) with ``--limit`` seconds, the
fast solver as the product runs it (after 60 rounds it falls back to the one-shot LP: its time
then includes the LP's). Columns: sizes, build time, both times (the fast solver's includes
thinning its routes) and their ratio, both values, their relative difference, the fast solver's
certificate gap, RED's support and the route counts: the LP's decomposed flow, the same made
basic (:func:`~ambush_planner.fast.sparse.sparsify`, not timed in the LP column), the fast
solver's, and its count before thinning; peak MiB.

    .venv/bin/python benchmarks/bench_scale.py                          # r6-1, r6-2
    .venv/bin/python benchmarks/bench_scale.py --instances huge,district --variants uniform
"""
from __future__ import annotations

import argparse
import json
import pickle
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from ambush_planner.environments import district, random_environment, rasterize, reward_blocks
from ambush_planner.errors import SolverError, SolverTimeout
from ambush_planner.fast import solve_fast
from ambush_planner.fast.sparse import ZERO, sparsify
from ambush_planner.game import AmbushGame
from ambush_planner.lp import solve_lp
from ambush_planner.sampled import SampledGameSettings
from ambush_planner.sampled.planner import build
from bench_solver import INSTANCES, peak_mib, run_script, setup

RADIUS = 0.8                      # m, the r6 maps
CITY_RADIUS = 10.0                # m, the district
DIVISOR = 6                       # r6: grid and sites every R / 6
VARIANTS = ('uniform', 'near', 'k3')


def make_game(name: str, variant: str) -> tuple[AmbushGame, float]:
    """The instance's game and its build time (s)."""
    k = 3 if variant == 'k3' else 1
    near = variant == 'near'
    started = time.perf_counter()
    if name == 'huge':
        grid, settings, start, goal = setup(INSTANCES['huge'], k=k)
        x0, y0, x1, y1 = grid.bounds
        layer = reward_blocks(np.random.default_rng(1), x1 - x0, y1 - y0) if near else None
    elif name == 'district':
        rng = np.random.default_rng(1)
        grid, start, goal = district(rng)
        settings = SampledGameSettings(ambush_radius=CITY_RADIUS, num_ambushes=k, robust=True)
        x0, y0, x1, y1 = grid.bounds
        layer = reward_blocks(rng, x1 - x0, y1 - y0, block=50.0) if near else None
    else:
        rng = np.random.default_rng(int(name.split('-')[1]))
        env = random_environment(rng, 10.0, 6.0, num_holes=int(rng.integers(2, 7)))
        grid, start, goal = rasterize(env, 0.025)
        settings = SampledGameSettings(ambush_radius=RADIUS, num_ambushes=k,
                                       graph_spacing=RADIUS / DIVISOR,
                                       ambush_spacing=RADIUS / DIVISOR, capture='segment')
        layer = reward_blocks(rng, 10.0, 6.0) if near else None
    game = build(grid, settings, start=start, goal=goal, rewards=layer).game
    return game, time.perf_counter() - started


def child(method: str, path: str, limit: float | None) -> None:
    """One solve of the pickled game; a JSON line on stdout."""
    with open(path, 'rb') as f:
        game = pickle.load(f)
    started = time.perf_counter()
    out: dict = {}
    try:
        if method == 'lp':
            result = solve_lp(game, time_limit=limit)
            out['seconds'] = time.perf_counter() - started
            clock = time.perf_counter()
            thinned = sparsify(game, result)          # the LP's answer made basic, for reference
            out.update(thinned=len(thinned.routes), sparse_seconds=time.perf_counter() - clock)
        else:
            result = solve_fast(game, time_limit=limit)
            out['seconds'] = time.perf_counter() - started
            out['sparse_seconds'] = result.stats.get('sparse_seconds')
        stats = result.stats
        out.update(value=result.value, gap=result.certificate.gap, method=result.method,
                   routes=len(result.routes), before=stats.get('routes_before', len(result.routes)),
                   red=int(np.count_nonzero(result.red > ZERO)),
                   rounds=stats.get('iterations') if result.method == 'fast' else None)
    except (SolverTimeout, SolverError) as exc:
        out['timeout'] = str(exc)
    out.setdefault('seconds', time.perf_counter() - started)
    out['peak_mib'] = peak_mib()
    print(json.dumps(out))


def run_child(method: str, path: Path, limit: float | None) -> dict:
    return run_script(__file__, [method, str(path),
                                 *([] if limit is None else ['--limit', str(limit)])])


def cell(row: dict, key: str, spec: str) -> str:
    return format(row[key], spec) if key in row and row[key] is not None else '-'


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--instances', default='r6-1,r6-2',
                        help='comma-separated: r6-<seed>, huge, district')
    parser.add_argument('--variants', default=','.join(VARIANTS),
                        help=f'comma-separated from {",".join(VARIANTS)}')
    parser.add_argument('--limit', type=float, default=120.0,
                        help='time limit (s) of every solve (0: none)')
    parser.add_argument('--skip-reference', default='',
                        help='comma-separated instances solved by the fast solver only')
    parser.add_argument('--child', help=argparse.SUPPRESS)
    parser.add_argument('path', nargs='?', help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    limit = args.limit if args.limit and args.limit > 0 else None
    if args.child:
        child(args.child, args.path, limit)
        return 0
    print(f'limit {limit} s per solve; times in s, memory = peak RSS of the solving process (MiB); '
          'routes: LP | fast (before thinning)')
    print(f'{"instance":<18} {"vertices":>8} {"arcs":>9} {"sites":>8} {"build":>6} | {"LP s":>7} '
          f'{"fast s":>7} {"ratio":>6} | {"LP value":>13} {"fast value":>13} {"rel diff":>8} '
          f'{"gap":>8} | {"RED":>4} {"routes LP>basic | fast":>22} | {"LP MiB":>6} {"fast MiB":>8} rounds')
    skip = set(filter(None, args.skip_reference.split(',')))
    with tempfile.TemporaryDirectory() as tmp:
        for name in filter(None, args.instances.split(',')):
            for variant in filter(None, args.variants.split(',')):
                game, build_seconds = make_game(name, variant)
                path = Path(tmp) / f'{name}-{variant}.pkl'
                path.write_bytes(pickle.dumps(game))
                del game
                fast = run_child('fast', path, limit)
                ref = {} if name in skip else run_child('lp', path, limit)
                with open(path, 'rb') as f:
                    sizes = pickle.load(f)
                diff = abs(fast.get('value', np.nan) - ref.get('value', np.nan)) / max(
                    abs(ref.get('value', np.nan)), 1e-12)
                ratio = ref.get('seconds', np.nan) / fast['seconds']
                notes = ''.join(f"  [{who}: {row['timeout']}]" for row, who in
                                ((ref, 'LP'), (fast, 'fast')) if 'timeout' in row)
                if fast.get('method', 'fast') != 'fast':
                    notes += f"  [fast: {fast['method']}]"
                lp_time = ('>' if 'timeout' in ref else '') + cell(ref, 'seconds', '.2f')
                fast_time = ('>' if 'timeout' in fast else '') + cell(fast, 'seconds', '.2f')
                routes = f"{cell(ref, 'routes', 'd')}>{cell(ref, 'thinned', 'd')} | " \
                         f"{cell(fast, 'routes', 'd')} ({cell(fast, 'before', 'd')})"
                print(f'{name + " " + variant:<18} {sizes.num_vertices:>8,} {sizes.num_arcs:>9,} '
                      f'{sizes.num_sites:>8,} {build_seconds:>6.1f} | {lp_time:>7} '
                      f'{fast_time:>7} {ratio:>6.1f} | {cell(ref, "value", ".10f"):>13} '
                      f'{cell(fast, "value", ".10f"):>13} {diff:>8.1e} {cell(fast, "gap", ".1e"):>8} '
                      f'| {cell(fast, "red", "d"):>4} {routes:>22} | '
                      f'{cell(ref, "peak_mib", ".0f"):>6} {cell(fast, "peak_mib", ".0f"):>8} '
                      f'{cell(fast, "rounds", "d")}{notes}', flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
