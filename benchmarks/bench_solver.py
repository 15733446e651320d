"""The fast exact solver against the one-shot LP, side by side.

The instances: an 8-connected grid over a 10 x 10 m map with three rectangular
holes, ambush sites on a lattice, R = 1.3 m, the paper's node capture rule, built through the
product path (``ambush_planner.sampled.planner.build``, the same code ``plan()`` runs); and
``city``, the same builder on the shipped demo map (60 x 40 m, depot to bank, R = 4 m) at
50k vertices and 10k sites. Every solve runs in a child process of its own, so its peak
memory (``VmHWM``) is its own.

    .venv/bin/python benchmarks/bench_solver.py                 # small, medium, large, replans
    .venv/bin/python benchmarks/bench_solver.py --instances city --reference-limit 600
    .venv/bin/python benchmarks/bench_solver.py --instances huge --reference-limit 600
    .venv/bin/python benchmarks/bench_solver.py --instances large --rewards random --k 3
    .venv/bin/python benchmarks/bench_solver.py --instances '' --replan medium-dense
    .venv/bin/python benchmarks/bench_solver.py --figure docs/images/solver_regimes.png
    .venv/bin/python benchmarks/bench_solver.py --length-ratio 1.1 --replan ''   # with a budget

Replanning closes a corridor on each ``--replan`` instance (default ``large`` and
``small-dense``; on ``city`` a wall across the middle street) and times the cold and the
warm-started fast solve of the new game (the warm start mapped from the old game's plan) and
the one-shot LP, and prints the certification floor (:func:`certification_floor`): the part of
a fast solve that no warm start can save.

Columns: sizes, both solvers' wall times and their ratio, both values, their relative
difference, the fast solver's certificate gap and both peak memories (MiB).
"""
from __future__ import annotations

import argparse
import json
import pickle
import resource
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ambush_planner.demo_map import demo_map
from ambush_planner.errors import SolverError, SolverTimeout
from ambush_planner.fast import FastOptions, WarmStart, solve_fast
from ambush_planner.fast.master import RestrictedMaster
from ambush_planner.fast.oracles import ShortestPaths
from ambush_planner.figures.sampled import save_plans
from ambush_planner.game import AmbushGame
from ambush_planner.lp import solve_lp
from ambush_planner.occupancy import OccupancyGrid
from ambush_planner.result import GameResult
from ambush_planner.sampled import SampledGameSettings
from ambush_planner.sampled.planner import build, plan
from ambush_planner.solution import finish

SIDE = 10.0                       # m
RESOLUTION = 0.025                # m per occupancy cell
HOLES = ((2.5, 4.5, 1.5, 5.5), (6.0, 8.0, 5.5, 7.5), (5.0, 7.0, 1.0, 3.0))
#: "A corridor closed" (x0, x1, y0, y1 in m): a wall from the second hole to the top of the
#: 10 x 10 m map, and on the city map a wall across the middle east-west street.
CLOSED_CORRIDOR = (6.5, 7.5, 7.5, 10.0)
CLOSED_STREET = (28.0, 30.0, 16.0, 24.0)
START, GOAL = (0.5, 5.0), (9.5, 5.0)
RADIUS = 1.3


@dataclass(frozen=True)
class Instance:
    """Grid cells and site lattice points per side of the 10 x 10 m map, or, for ``city``
    instances, the grid and site spacings (m) on the shipped demo map."""

    name: str
    cells: int = 0
    sites: int = 0
    city: tuple[float, float] | None = None


#: The grid instances, the 50k one, and two in the hard regime (sites every R / 13: RED's
#: optimum spreads over 100-450 sites, see docs/solver.md); and
#: the 50k / 10k one on the shipped CIT map (depot to bank, R = 4 m, sites every R / 9).
INSTANCES = {i.name: i for i in (Instance('small', 30, 30), Instance('medium', 60, 40),
                                 Instance('large', 100, 50), Instance('huge', 244, 100),
                                 Instance('small-dense', 30, 100),
                                 Instance('medium-dense', 60, 100),
                                 Instance('city', city=(0.16, 0.45)))}


def occupancy(holes=HOLES) -> OccupancyGrid:
    """The 10 x 10 m map as an occupancy grid: 100 inside the holes, 0 elsewhere."""
    n = round(SIDE / RESOLUTION)
    return with_walls(OccupancyGrid(data=np.zeros((n, n), dtype=np.int8), resolution=RESOLUTION),
                      holes)


def with_walls(grid: OccupancyGrid, walls) -> OccupancyGrid:
    """``grid`` with the cells whose centres lie in the ``(x0, x1, y0, y1)`` boxes occupied."""
    x0, y0, _, _ = grid.bounds
    x, y = np.meshgrid(x0 + (np.arange(grid.width) + 0.5) * grid.resolution,
                       y0 + (np.arange(grid.height) + 0.5) * grid.resolution)
    data = np.array(grid.data)
    for a, b, c, d in walls:
        data[(x >= a) & (x <= b) & (y >= c) & (y <= d)] = 100
    return OccupancyGrid(data=data, resolution=grid.resolution, origin=grid.origin,
                         frame_id=grid.frame_id)


def reward_layer(seed: int, width: float = SIDE, height: float = SIDE) -> OccupancyGrid:
    """A seeded random reward layer over a ``width`` x ``height`` m map: alpha in [0.5, 1]
    per 0.5 m block."""
    shape = (round(height / 0.5), round(width / 0.5))
    blocks = np.random.default_rng(seed).integers(50, 101, size=shape).astype(np.int8)
    return OccupancyGrid(data=blocks, resolution=0.5)


def setup(instance: Instance, *, k: int = 1, closed: bool = False, length_ratio: float = 0.0
          ) -> tuple[OccupancyGrid, SampledGameSettings, tuple, tuple]:
    """The instance's map, settings, start and goal; ``closed``: with :data:`CLOSED_CORRIDOR`
    (or :data:`CLOSED_STREET` on the city); ``length_ratio``: the length budget (0: none)."""
    if instance.city is None:
        grid = occupancy(HOLES + ((CLOSED_CORRIDOR,) if closed else ()))
        start, goal, radius = START, GOAL, RADIUS
        spacings = (SIDE / instance.cells, SIDE / instance.sites)
    else:
        grid, meta = demo_map()
        grid = with_walls(grid, (CLOSED_STREET,) if closed else ())
        start, goal, radius = tuple(meta['start']), tuple(meta['goal']), meta['ambush_radius']
        spacings = instance.city
    settings = SampledGameSettings(ambush_radius=radius, num_ambushes=k, graph_type='grid',
                                   graph_spacing=spacings[0], ambush_spacing=spacings[1],
                                   capture='nodes', max_length_ratio=length_ratio)
    return grid, settings, start, goal


def build_game(instance: Instance, *, k: int, rewards: str, closed: bool = False,
               length_ratio: float = 0.0) -> AmbushGame:
    """The instance's game (see :func:`setup`), with a random reward layer if asked."""
    grid, settings, start, goal = setup(instance, k=k, closed=closed, length_ratio=length_ratio)
    x0, y0, x1, y1 = grid.bounds
    layer = reward_layer(instance.cells, x1 - x0, y1 - y0) if rewards == 'random' else None
    return build(grid, settings, start=start, goal=goal, rewards=layer).game


def regimes_figure(path: Path) -> None:
    """``small`` and ``small-dense`` solved through :func:`plan` and drawn side by side: the
    same grid, sites every R / 3.9 (easy) and every R / 13 (hard)."""
    plans, titles = [], []
    for name, regime in (('small', 'easy'), ('small-dense', 'hard')):
        grid, settings, start, goal = setup(INSTANCES[name])
        solved = plan(grid, settings, start=start, goal=goal, method='fast')
        plans.append(solved)
        titles.append(f'{name} ({regime}): value {solved.value:.7f}, RED on {len(solved.red)} '
                      f'sites, {len(solved.routes)} routes')
    save_plans(plans, grid, path, columns=2, titles=titles)
    print(f'wrote {path}')


# --- child processes: one solve each, JSON on stdout ----------------------------------------
def child(method: str, path: str, time_limit: float | None, old: str | None) -> None:
    with open(path, 'rb') as f:
        game = pickle.load(f)
    out: dict = {}
    started = time.perf_counter()
    try:
        if method == 'lp':
            result = solve_lp(game, time_limit=time_limit)
        elif method == 'fast':
            # With a time limit: no LP fallback and no round cap, so the row shows what
            # generation alone reaches in that time.
            options = FastOptions() if time_limit is None else FastOptions(
                fallback=False, max_rounds=10**9)
            result = solve_fast(game, time_limit=time_limit, options=options)
        else:                                       # 'warm': cold and warm solves of `game`
            with open(old, 'rb') as f:
                previous = pickle.load(f)
            previous_result = solve_fast(previous)
            cold = solve_fast(game)
            mapped = time.perf_counter()
            hints = WarmStart.from_previous(game, previous, previous_result)
            out['map_seconds'] = time.perf_counter() - mapped
            result = solve_fast(game, warm_start=hints)
            out['seconds'] = out['map_seconds'] + result.solve_seconds
            out.update(cold_seconds=cold.solve_seconds, cold_value=cold.value,
                       cold_method=cold.method, cold_stats=_plain(cold.stats),
                       floor_seconds=certification_floor(game, cold))
        out.setdefault('seconds', time.perf_counter() - started)
        out.update(value=result.value, gap=result.certificate.gap, method=result.method,
                   stats=_plain(result.stats))
    except (SolverTimeout, SolverError) as exc:
        out.update(seconds=time.perf_counter() - started, timeout=str(exc))
    out['peak_mib'] = peak_mib()
    print(json.dumps(out))


def certification_floor(game: AmbushGame, known: GameResult) -> float:
    """Seconds any fast solve of ``game`` spends even when handed the optimum ``known``: the
    solver's Dijkstra graph and empty master, one round of both oracles, and ``finish`` (flow
    decomposition and certificate). A warm start cannot beat it."""
    started = time.perf_counter()
    paths = ShortestPaths(game)
    RestrictedMaster(game, tolerance=FastOptions().highs_tolerance)
    game.capture @ known.flow
    paths.best_reply(game.capture.T @ known.red)
    finish(game, known.value, known.flow, known.red, method='floor', started=started, stats={})
    return time.perf_counter() - started


def peak_mib() -> float:
    """Peak resident memory of this process (MiB): ``VmHWM``, which, unlike ``ru_maxrss``,
    does not inherit the parent's peak across fork + exec (Linux)."""
    try:
        for line in Path('/proc/self/status').read_text().splitlines():
            if line.startswith('VmHWM:'):
                return int(line.split()[1]) / 1024
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def _plain(stats: dict) -> dict:
    return {k: (float(v) if isinstance(v, (float, np.floating)) else v) for k, v in stats.items()}


def run_child(method: str, path: Path, time_limit: float | None,
              old: Path | None = None) -> dict:
    extra = [] if time_limit is None else ['--time-limit', str(time_limit)]
    if old is not None:
        extra += ['--old', str(old)]
    return run_script(__file__, [method, str(path), *extra])


def run_script(script: str, args: list[str]) -> dict:
    """Run ``script --child *args`` in a fresh interpreter; its last stdout line (JSON) as a
    dict."""
    cmd = [sys.executable, script, '--child', *args]
    done = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise RuntimeError(f'child {" ".join(args)} failed:\n{done.stderr}')
    return json.loads(done.stdout.strip().splitlines()[-1])


# --- the table ------------------------------------------------------------------------------
def describe(game: AmbushGame) -> str:
    return (f'{game.num_vertices:>7,} {game.num_arcs:>8,} {game.num_sites:>6,} '
            f'{game.capture.nnz:>10,}')


def fmt_time(row: dict) -> str:
    return f"{'>' if 'timeout' in row else ''}{row['seconds']:.2f}"


def rounds(method: str, stats: dict) -> str:
    """How a fast solve ended: its rounds, or the one-shot LP it fell back to."""
    if method == 'fast':
        return f"{stats['iterations']} rounds"
    return f"fell back to {method.split('->')[-1]}: {stats.get('fallback', '?')}"


def replan(name: str, tmp: Path, *, k: int, rewards: str, reference_limit: float | None,
           reference: bool = True, length_ratio: float = 0.0) -> None:
    """Close a corridor of instance ``name`` (:data:`CLOSED_CORRIDOR`, or
    :data:`CLOSED_STREET` on the city): cold, warm-started and (with ``reference``) LP solves."""
    instance = INSTANCES[name]
    old, new = tmp / f'{name}-before.pkl', tmp / f'{name}-after.pkl'
    old.write_bytes(pickle.dumps(build_game(instance, k=k, rewards=rewards,
                                            length_ratio=length_ratio)))
    after = build_game(instance, k=k, rewards=rewards, closed=True, length_ratio=length_ratio)
    new.write_bytes(pickle.dumps(after))
    warm = run_child('warm', new, None, old)
    ref = run_child('lp', new, reference_limit) if reference else {}
    wall = CLOSED_CORRIDOR if instance.city is None else CLOSED_STREET
    print(f'\nreplanning on {name} after closing the corridor {wall}: {describe(after)}')
    lp = f"LP {fmt_time(ref)} s" if ref else 'LP not run'
    print(f"  cold fast solve {warm['cold_seconds']:.3f} s "
          f"({rounds(warm['cold_method'], warm['cold_stats'])}), warm {warm['seconds']:.3f} s "
          f"(mapping {warm['map_seconds']:.3f} s, {rounds(warm['method'], warm['stats'])}): "
          f"{100 * warm['seconds'] / warm['cold_seconds']:.0f}% of cold; {lp}", flush=True)
    print(f"  certification floor {warm['floor_seconds']:.3f} s "
          f"({100 * warm['floor_seconds'] / warm['cold_seconds']:.0f}% of cold) + mapping "
          f"{warm['map_seconds']:.3f} s: what no warm start can save", flush=True)
    print(f"  values: warm {warm['value']:.10f}, cold {warm['cold_value']:.10f}, "
          f"LP {ref.get('value', np.nan):.10f}; warm gap {warm['gap']:.1e}", flush=True)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--instances', default='small,medium,large',
                        help=f'comma-separated from {",".join(INSTANCES)}')
    parser.add_argument('--k', type=int, default=1, help='number of ambushes')
    parser.add_argument('--rewards', choices=('uniform', 'random'), default='uniform')
    parser.add_argument('--reference-limit', type=float, default=None,
                        help='time limit (s) of the one-shot LP (e.g. 600 on huge)')
    parser.add_argument('--fast-limit', type=float, default=None,
                        help='time limit (s) of the fast solver; with it, no LP fallback')
    parser.add_argument('--skip-reference', action='store_true',
                        help='fast solver only (also in the replanning case)')
    parser.add_argument('--replan', default='large,small-dense',
                        help='comma-separated instances for the corridor-closed replanning case '
                             '("" to skip)')
    parser.add_argument('--length-ratio', type=float, default=0.0, metavar='B',
                        help='a length budget: expected route length <= B x the shortest path '
                             '(0: none)')
    parser.add_argument('--figure', type=Path, metavar='PNG',
                        help='draw the easy and the hard regime (small, small-dense) and exit')
    parser.add_argument('--child', help=argparse.SUPPRESS)
    parser.add_argument('--old', help=argparse.SUPPRESS)
    parser.add_argument('path', nargs='?', help=argparse.SUPPRESS)
    parser.add_argument('--time-limit', type=float, default=None, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        child(args.child, args.path, args.time_limit, args.old)
        return 0
    if args.figure:
        regimes_figure(args.figure)
        return 0
    budget = f' length budget {args.length_ratio:g} x shortest' if args.length_ratio else ''
    print(f'rewards={args.rewards} k={args.k}{budget}  (times in s, memory = peak RSS of the '
          'solving process in MiB)')
    print(f'{"instance":<12} {"vertices":>7} {"arcs":>8} {"sites":>6} {"nnz(D)":>10} | '
          f'{"LP s":>8} {"fast s":>7} {"ratio":>6} | {"LP value":>14} {"fast value":>14} '
          f'{"rel diff":>8} {"gap":>8} | {"LP MiB":>6} {"fast MiB":>8} rounds')
    with tempfile.TemporaryDirectory() as tmp:
        for name in [n for n in args.instances.split(',') if n]:
            game = build_game(INSTANCES[name], k=args.k, rewards=args.rewards,
                              length_ratio=args.length_ratio)
            path = Path(tmp) / f'{name}.pkl'
            path.write_bytes(pickle.dumps(game))
            fast = run_child('fast', path, args.fast_limit)
            ref = {'seconds': float('nan'), 'value': float('nan'), 'peak_mib': float('nan')}
            if not args.skip_reference:
                ref = run_child('lp', path, args.reference_limit)
            ratio = ref['seconds'] / fast['seconds']
            diff = abs(fast.get('value', np.nan) - ref.get('value', np.nan)) / max(
                abs(ref.get('value', np.nan)), 1e-12)
            solved = fast.get('method') == 'fast'        # else its iterations are the LP's
            done = fast.get('stats', {}).get('iterations', '-') if solved else '-'
            note = fast.get('method', '') if fast.get('method') != 'fast' else ''
            for row, who in ((ref, 'LP'), (fast, 'fast')):
                if 'timeout' in row:
                    note += f"  [{who}: {row['timeout']}]"
            print(f'{name:<12} {describe(game)} | {fmt_time(ref):>8} {fmt_time(fast):>7} '
                  f'{ratio:>6.1f} | {ref.get("value", np.nan):>14.10f} '
                  f'{fast.get("value", np.nan):>14.10f} {diff:>8.1e} '
                  f'{fast.get("gap", np.nan):>8.1e} | {ref["peak_mib"]:>6.0f} '
                  f'{fast["peak_mib"]:>8.0f} {done} {note}', flush=True)
        for name in [n for n in args.replan.split(',') if n]:
            replan(name, Path(tmp), k=args.k, rewards=args.rewards,
                   reference_limit=args.reference_limit, reference=not args.skip_reference,
                   length_ratio=args.length_ratio)
    return 0


if __name__ == '__main__':
    sys.exit(main())
