"""The convergence study of Section IV.B (the paper's Figs. 9 and 10), as data.

Part ``example``: the sampled value on :func:`~ambush_planner.environments.paper_example`
versus the graph size, for the 8-grid (one run per spacing) and RRG (several seeds per size).
Part ``random``: ``value * l_R`` (the ratio to the continuous value ``1/l_R``) on random
polygonal environments, for both builders at every density. Every run is one CSV row; the
study can resume from a partial CSV. Densities: grid spacings as fractions of R, RRG sample
counts. A graph too sparse to join source and sink gives a row with NaN values (undefined, as
in the paper's smallest grids). Pure: progress goes to a callback.
"""
from __future__ import annotations

import csv
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..continuous.cut import ambush_cut
from ..environments import paper_example, random_environment, rasterize
from ..errors import GoalOccupiedError, NoPathError, SolverTimeout, StartOccupiedError
from ..polygon import PolygonEnvironment
from .chain_bound import chain_bound
from .planner import plan
from .settings import SampledGameSettings

#: A run is "within 5 %" when ``|value * l_R - 1| <= WITHIN``; "not 2 % below" when ``>= 1 - BELOW``.
WITHIN = 0.05
BELOW = 0.02
FIELDS = ('part', 'environment', 'builder', 'density', 'seed', 'radius', 'num_vertices', 'num_edges',
          'num_sites', 'l_R', 'value', 'ratio', 'guaranteed_value', 'guaranteed_ratio',
          'attained_value', 'attained_ratio', 'site_rounds', 'build_seconds', 'solve_seconds',
          'rounds_seconds', 'seconds')


@dataclass(frozen=True)
class StudyConfig:
    """Sizes of the study. Grid densities are spacings ``R / f`` for ``f`` in ``grid_divisors``;
    RRG densities are sample counts. ``radius``: R on the example (the paper's 1.3 m) and
    ``random_radius`` on the random 10 x 6 m environments; ambush sites every
    ``R / ambush_divisor``. ``robust``, ``gap_sites``, ``offset_vertices``, ``site_rounds``:
    as in :class:`~ambush_planner.sampled.SampledGameSettings` (None: its default)."""

    radius: float = 1.3
    random_radius: float = 0.8
    example_grid_divisors: tuple[float, ...] = (0.5, 0.75, 1, 1.5, 2, 3, 4, 5, 6)
    example_rrg_samples: tuple[int, ...] = (100, 200, 400, 700, 1000, 1500)
    example_seeds: int = 5
    grid_divisors: tuple[float, ...] = (1, 2, 3, 4, 6, 8)
    rrg_samples: tuple[int, ...] = (250, 500, 1000, 2000)
    num_environments: int = 25
    random_seeds: int = 1
    ambush_divisor: float = 3.0          # ambush sites every R / ambush_divisor
    robust: bool = False
    gap_sites: bool | None = None        # None: the settings' default (on for polygon maps)
    offset_vertices: bool | None = None
    site_rounds: int | None = None
    seed: int = 2024

    @classmethod
    def quick(cls) -> StudyConfig:
        """A preset of a few seconds (for tests and a first look): no site rounds."""
        return cls(example_grid_divisors=(0.5, 1), example_rrg_samples=(60,), example_seeds=2,
                   grid_divisors=(1, 2), rrg_samples=(80,), num_environments=2, site_rounds=0)


@dataclass(frozen=True)
class Run:
    """One plan of the study: which environment, builder, density and seed."""

    part: str
    environment: int
    builder: str
    density: float
    seed: int

    @property
    def key(self) -> tuple:
        return (self.part, self.environment, self.builder, float(self.density), self.seed)


@dataclass
class Study:
    """Runs the study of ``config``; rows go to ``csv_path`` as they finish."""

    config: StudyConfig
    csv_path: Path
    progress: Callable[[str], None] = lambda message: None
    _environments: dict[int, PolygonEnvironment] = field(default_factory=dict)

    def runs(self) -> Iterator[Run]:
        c = self.config
        for f in c.example_grid_divisors:
            yield Run('example', -1, 'grid', f, 0)
        for n in c.example_rrg_samples:
            for s in range(c.example_seeds):
                yield Run('example', -1, 'rrg', n, s)
        for e in range(c.num_environments):
            for f in c.grid_divisors:
                yield Run('random', e, 'grid', f, 0)
            for n in c.rrg_samples:
                for s in range(c.random_seeds):
                    yield Run('random', e, 'rrg', n, s)

    def environment(self, index: int) -> PolygonEnvironment:
        """The example (index -1) or random environment ``index`` (seeded by the config)."""
        if index not in self._environments:
            self._environments[index] = paper_example() if index < 0 else random_environment(
                np.random.default_rng([self.config.seed, index]))
        return self._environments[index]

    def run(self, resume: bool = False) -> list[dict]:
        """Run every missing run (all, unless ``resume`` keeps the rows already in the CSV)."""
        rows = read_rows(self.csv_path) if resume and self.csv_path.exists() else []
        done = {_key(r) for r in rows}
        todo = [r for r in self.runs() if r.key not in done]
        self.csv_path.parent.mkdir(parents=True, exist_ok=True)
        with open(self.csv_path, 'w' if not rows else 'a', newline='') as out:
            writer = csv.DictWriter(out, fieldnames=FIELDS)
            if not rows:
                writer.writeheader()
            started = time.perf_counter()
            for i, run in enumerate(todo, 1):
                row = self.measure(run)
                writer.writerow(row)
                out.flush()
                rows.append(row)
                self.progress(f'[{i}/{len(todo)}] {run.part} env {run.environment} {run.builder} '
                              f'{_density_label(run.builder, run.density)} seed {run.seed}: '
                              f'|V| = {row["num_vertices"]}, value * l_R = {row["ratio"]:.3f} '
                              f'({_seconds(row):.1f} s; '
                              f'{time.perf_counter() - started:.0f} s so far)')
        return rows

    def measure(self, run: Run) -> dict:
        env = self.environment(run.environment)
        radius = self.config.radius if run.part == 'example' else self.config.random_radius
        l_r = ambush_cut(env, radius).l_R
        c = self.config
        # The LP's convergence: the continuous game's exact routes would need no LP.
        common = dict(ambush_radius=radius, robust=c.robust,
                      ambush_spacing=radius / c.ambush_divisor, gap_sites=c.gap_sites,
                      offset_vertices=c.offset_vertices, site_rounds=c.site_rounds,
                      exact_routes=False)
        if run.builder == 'grid':
            settings = SampledGameSettings(graph_spacing=radius / run.density, **common)
        else:
            settings = SampledGameSettings(graph_type='rrg', num_samples=int(run.density),
                                           seed=self.config.seed * 1000 + run.seed, **common)
        base = {'part': run.part, 'environment': run.environment, 'builder': run.builder,
                'density': run.density, 'seed': run.seed, 'radius': radius, 'l_R': l_r}
        started = time.perf_counter()
        try:
            result = plan(env, settings)
        except NoPathError:                  # too sparse to join source and sink: undefined
            nan = float('nan')
            return base | {'num_vertices': 0, 'num_edges': 0, 'num_sites': 0, 'value': nan,
                           'ratio': nan, 'guaranteed_value': nan, 'guaranteed_ratio': nan,
                           'attained_value': nan, 'attained_ratio': nan, 'site_rounds': 0,
                           'build_seconds': 0.0, 'solve_seconds': 0.0, 'rounds_seconds': 0.0,
                           'seconds': time.perf_counter() - started}
        return base | {'num_vertices': result.num_vertices, 'num_edges': result.num_edges,
                       'num_sites': result.num_ambush_sites, 'value': result.lp_value,
                       'ratio': result.lp_value * l_r, 'guaranteed_value': result.guaranteed_value,
                       'guaranteed_ratio': result.guaranteed_value * l_r,
                       'attained_value': result.guarantee.attained,
                       'attained_ratio': result.guarantee.attained * l_r,
                       'site_rounds': result.site_rounds,
                       'build_seconds': result.build_seconds,
                       'solve_seconds': result.solve_seconds,
                       'rounds_seconds': result.rounds_seconds,
                       'seconds': time.perf_counter() - started}


#: Columns of the exactness study (:func:`exactness_rows`).
EXACTNESS_FIELDS = ('environment', 'radius', 'map', 'l_R', 'optimum', 'value', 'attained',
                    'lp_value', 'exposure_ratio', 'guarantee_ratio', 'settled', 'num_vertices',
                    'site_rounds', 'robust', 'seconds', 'chain', 'bound_ratio', 'exact')
#: The map kinds of the exactness study: the polygon map at its segments, its grid between
#: poses near the sides, and the grid between poses inside the map.
EXACTNESS_MAPS = ('polygon', 'grid', 'inside')


@dataclass(frozen=True)
class ExactnessConfig:
    """The exactness study: ``num_environments`` random 10 x 6 m polygon maps (seeded by
    ``seed``), each planned with the default settings as a polygon map (source and sink
    segments) and rasterized at ``resolution`` (m) as an occupancy grid (``grid``: start and
    goal at mid-left and mid-right, ``margin`` m from the sides; ``inside``: ``inside`` m from
    them; safe discs 2R), for each R of ``radii``; ``maps``: which of the three."""

    num_environments: int = 50
    radii: tuple[float, ...] = (0.5, 0.8, 1.2)
    resolution: float = 0.05
    margin: float = 0.075
    inside: float = 1.5
    seed: int = 2024
    maps: tuple[str, ...] = EXACTNESS_MAPS


def exactness_rows(config: ExactnessConfig, progress: Callable[[str], None] = lambda m: None,
                   done: set[tuple] | None = None) -> Iterator[dict]:
    """One row per plan: its value against an ambush anywhere (``value``, the guarantee) and
    the best actual ambush point (``attained``) against the polygon's optimum ``1/l_R``
    (``exposure_ratio = attained * l_R``) and against each other (``guarantee_ratio =
    value / attained``), with the plan's wall time. ``chain``: the number of discs of RED's
    blocking chain, ``l_R`` on a polygon map, :func:`chain_bound` with the grid's point
    start and goal (NaN unchecked); ``bound_ratio = attained * chain`` bounds the plan's
    exposure over its own map's optimum from above; ``exact``: the plan handed out the
    continuous game's routes (:mod:`~ambush_planner.sampled.exact`). ``done`` keys
    ``(environment, radius, map)`` are skipped."""
    done = done or set()
    for e in range(config.num_environments):
        env = random_environment(np.random.default_rng([config.seed, e]))
        grid = rasterize(env, config.resolution).grid
        x0, y0, x1, y1 = env.free_space.bounds
        middle = 0.5 * (y0 + y1)
        poses = {kind: {'start': (x0 + off, middle), 'goal': (x1 - off, middle)}
                 for kind, off in (('grid', config.margin), ('inside', config.inside))}
        for radius in config.radii:
            l_r = ambush_cut(env, radius).l_R
            for kind, world, where in (('polygon', env, {}), ('grid', grid, poses['grid']),
                                       ('inside', grid, poses['inside'])):
                if kind not in config.maps or (e, float(radius), kind) in done:
                    continue
                settings = SampledGameSettings(ambush_radius=radius, seed=0)
                started = time.perf_counter()
                try:
                    result = plan(world, settings, **where)
                except (NoPathError, StartOccupiedError, GoalOccupiedError):
                    continue                 # an obstacle on a pose, or none between them
                except SolverTimeout:        # the first solve did not end: no plan, say so
                    nan = float('nan')
                    progress(f'env {e} R = {radius:g} {kind}: timed out')
                    yield {'environment': e, 'radius': radius, 'map': kind, 'l_R': l_r,
                           'optimum': 1 / l_r, 'value': nan, 'attained': nan, 'lp_value': nan,
                           'exposure_ratio': nan, 'guarantee_ratio': nan, 'settled': False,
                           'num_vertices': 0, 'site_rounds': 0, 'robust': None,
                           'seconds': time.perf_counter() - started,
                           'chain': _chain(world, settings, where, l_r), 'bound_ratio': nan,
                           'exact': False}
                    continue
                seconds = time.perf_counter() - started
                g = result.guarantee
                row = {'environment': e, 'radius': radius, 'map': kind, 'l_R': l_r,
                       'optimum': 1 / l_r, 'value': result.value, 'attained': g.attained,
                       'lp_value': result.lp_value, 'exposure_ratio': g.attained * l_r,
                       'guarantee_ratio': g.value / g.attained if g.attained > 0
                       else float('nan'), 'settled': g.settled,
                       'num_vertices': result.num_vertices, 'site_rounds': result.site_rounds,
                       'robust': result.settings.robust, 'seconds': seconds,
                       'exact': result.exact is not None}
                row['chain'] = _chain(world, settings, where, l_r)
                row['bound_ratio'] = g.attained * row['chain']
                progress(f'env {e} R = {radius:g} {kind}: exposure x l_R = '
                         f'{row["exposure_ratio"]:.4f}, exposure x chain = '
                         f'{row["bound_ratio"]:.4f}, guarantee / exposure = '
                         f'{row["guarantee_ratio"]:.4f} ({seconds:.1f} s)')
                yield row


def _chain(world, settings: SampledGameSettings, where: dict, l_r: int) -> float:
    """The discs of RED's blocking chain: ``l_R`` with segments, else :func:`chain_bound`."""
    if not where:
        return float(l_r)
    chain = chain_bound(world, settings, where['start'], where['goal'])
    return float(chain.length) if chain.separated else float('nan')


def run_exactness(config: ExactnessConfig, csv_path: Path,
                  progress: Callable[[str], None] = lambda m: None,
                  resume: bool = False) -> list[dict]:
    """:func:`exactness_rows` into ``csv_path`` as they come (``resume`` keeps the rows there,
    with empty cells for columns they lack)."""
    rows = read_rows(csv_path) if resume and csv_path.exists() else []
    done = {(int(r['environment']), float(r['radius']), r['map']) for r in rows}
    csv_path.parent.mkdir(parents=True, exist_ok=True)
    with open(csv_path, 'w', newline='') as out:
        writer = csv.DictWriter(out, fieldnames=EXACTNESS_FIELDS, restval='')
        writer.writeheader()
        writer.writerows(rows)
        out.flush()
        for row in exactness_rows(config, progress, done):
            writer.writerow(row)
            out.flush()
            rows.append({k: str(v) for k, v in row.items()})
    return rows


@dataclass(frozen=True)
class ExactnessSummary:
    """The exactness study at one map kind and R: worst and mean ratios, shares, times."""

    map: str
    radius: float
    plans: int
    timed_out: int                    # runs whose first solve did not end within the limit
    mean_exposure_ratio: float
    max_exposure_ratio: float
    exposure_within: float            # share with exposure_ratio <= 1.02
    max_guarantee_ratio: float
    guarantee_within: float           # share with guarantee_ratio <= 1.05
    sound: float                      # share with value >= attained (always 1)
    mean_seconds: float
    max_seconds: float
    mean_bound_ratio: float = float('nan')   # exposure x chain: the ratio to a proven bound
    max_bound_ratio: float = float('nan')
    bound_within: float = float('nan')       # share with bound_ratio <= 1.02


def summarise_exactness(rows: list[dict]) -> list[ExactnessSummary]:
    """Per map kind and R (in that order)."""
    out = []
    for kind in EXACTNESS_MAPS:
        for radius in sorted({float(r['radius']) for r in rows}):
            group = [r for r in rows if r['map'] == kind and float(r['radius']) == radius]
            if not group:
                continue
            all_sec = np.array([float(r['seconds']) for r in group])
            group = [r for r in group if r['value'] not in ('nan', '') and
                     not np.isnan(float(r['value']))]
            if not group:
                continue
            exp = np.array([float(r['exposure_ratio']) for r in group])
            gua = np.array([float(r['guarantee_ratio']) for r in group])
            bound = np.array([float(r.get('bound_ratio') or 'nan') for r in group])
            bound = bound[np.isfinite(bound)]
            sec = all_sec
            out.append(ExactnessSummary(
                map=kind, radius=radius, plans=len(group), timed_out=len(all_sec) - len(group),
                mean_exposure_ratio=float(exp.mean()), max_exposure_ratio=float(exp.max()),
                exposure_within=float(np.mean(exp <= 1.02 + 1e-9)),
                max_guarantee_ratio=float(np.nanmax(gua)),
                guarantee_within=float(np.mean(gua <= 1.05 + 1e-9)),
                sound=float(np.mean([float(r['value']) >= float(r['attained']) - 1e-12
                                     for r in group])),
                mean_seconds=float(sec.mean()), max_seconds=float(sec.max()),
                mean_bound_ratio=float(bound.mean()) if bound.size else float('nan'),
                max_bound_ratio=float(bound.max()) if bound.size else float('nan'),
                bound_within=float(np.mean(bound <= 1.02 + 1e-9)) if bound.size
                else float('nan')))
    return out


@dataclass(frozen=True)
class LevelSummary:
    """The random part at one builder and density, over environments (and seeds)."""

    builder: str
    density: float
    mean_vertices: float
    mean_ratio: float
    within: float                 # fraction with |ratio - 1| <= WITHIN
    not_below: float              # fraction with ratio >= 1 - BELOW
    guaranteed_ok: float          # fraction of the defined runs with guaranteed_value >= 1/l_R
    runs: int
    undefined: int                # runs whose graph did not join source and sink
    mean_attained: float = float('nan')      # mean attained_value * l_R (RED's best found point)
    attained_within: float = float('nan')    # fraction with attained_value * l_R <= 1 + WITHIN
    mean_seconds: float = float('nan')       # mean build + solve + site-round time (s)


def summarise(rows: list[dict]) -> list[LevelSummary]:
    """Per builder and density, the random part's statistics (densities in increasing order)."""
    out = []
    random_rows = [r for r in rows if r['part'] == 'random']
    for builder in ('grid', 'rrg'):
        densities = sorted({float(r['density']) for r in random_rows if r['builder'] == builder})
        for d in densities:
            group = [r for r in random_rows if r['builder'] == builder and float(r['density']) == d]
            ratio = np.array([float(r['ratio']) for r in group])
            guaranteed = np.array([float(r['guaranteed_ratio']) for r in group])
            attained = np.array([float(r['attained_value']) * float(r['l_R']) for r in group])
            defined = ~np.isnan(ratio)
            out.append(LevelSummary(
                builder=builder, density=d,
                mean_vertices=float(np.mean([int(r['num_vertices']) for r in group])),
                mean_ratio=float(np.mean(ratio[defined])) if defined.any() else float('nan'),
                within=float(np.mean(np.abs(ratio - 1) <= WITHIN)),
                not_below=float(np.mean(ratio >= 1 - BELOW)),
                guaranteed_ok=float(np.mean(guaranteed[defined] >= 1 - 1e-9))
                if defined.any() else float('nan'),
                runs=len(group), undefined=int((~defined).sum()),
                mean_attained=float(np.mean(attained[defined])) if defined.any()
                else float('nan'),
                attained_within=float(np.mean(attained <= 1 + WITHIN)),
                mean_seconds=float(np.mean([_seconds(r) for r in group]))))
    return out


def converged_level(summary: list[LevelSummary], builder: str,
                    fraction: float = 0.9) -> LevelSummary | None:
    """The sparsest density from which on at least ``fraction`` of the runs are within 5 %."""
    levels = [s for s in summary if s.builder == builder]
    for i, level in enumerate(levels):
        if all(s.within >= fraction for s in levels[i:]):
            return level
    return None


def read_rows(path: Path) -> list[dict]:
    with open(path, newline='') as f:
        return list(csv.DictReader(f))


def _key(row: dict) -> tuple:
    return (row['part'], int(row['environment']), row['builder'], float(row['density']),
            int(row['seed']))


def _seconds(row: dict) -> float:
    """Wall time of a row's plan (s). Rows of older studies lack ``seconds``: their build + solve
    + site-round times (approximate: the first solve is left out, the last counted twice)."""
    if row.get('seconds') not in (None, ''):
        return float(row['seconds'])
    return sum(float(row.get(k) or 0.0) for k in ('build_seconds', 'solve_seconds',
                                                   'rounds_seconds'))


def _density_label(builder: str, density: float) -> str:
    return f'h = R/{density:g}' if builder == 'grid' else f'n = {int(density)}'
