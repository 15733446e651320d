"""The settings of a sampled continuous ambush game (Section IV), validated on construction.

Lengths are metres in the map frame. ``None`` means "derived from the ambush radius R" (see
each field); the ``*_m`` properties give the resolved values.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..builders import BUILDERS, GraphSpec
from ..checks import finite_float
from ..errors import InvalidSettingsError
from ..exposure import MIN_SPACING
from ..occupancy import DEFAULT_OCCUPIED_THRESHOLD

#: The road-graph builders, and the maneuver lattice (:mod:`~ambush_planner.sampled.lattice`).
GRAPH_TYPES = (*BUILDERS, 'lattice')
CAPTURE_RULES = ('segment', 'nodes')
SITE_SAMPLINGS = ('lattice', 'random')
#: Rounds of site generation on polygon maps by default, and the most accepted.
DEFAULT_SITE_ROUNDS = 16
MAX_SITE_ROUNDS = 1000
#: Seconds a plan may take by default (the core's :func:`~ambush_planner.sampled.plan`, the
#: CLI's ``--time-limit`` and the node's ``solver_time_limit``).
DEFAULT_TIME_LIMIT = 60.0


@dataclass(frozen=True)
class SampledGameSettings:
    """What :func:`~ambush_planner.sampled.plan` needs besides the map and the terminals.

    - ``ambush_radius``: RED's reach R (m): BLUE is caught when it passes within R of an ambush.
    - ``num_ambushes``: k, the number of ambushes RED sets (at distinct sites).
    - ``graph_type``: ``'grid'`` (8-connected lattice), ``'prm'`` (PRM*, Algorithm 1),
      ``'rrg'`` (RRG, Algorithm 2) or ``'lattice'`` (forward maneuvers with a minimum turning
      radius, :mod:`~ambush_planner.sampled.lattice`; no offset vertices, no smoothing).
    - ``graph_spacing``: grid step (m); default R / 3. The maneuver lattice's step is the
      nearest ``min_turning_radius / (n (1 + sqrt 2))``, n = 1, 2, ...
    - ``min_turning_radius``: the maneuver lattice's turning radius M (m; > 0): every route
      then has curvature at most 1/M; default R.
    - ``num_samples``: PRM*/RRG samples (RRG: iterations; vertices are the accepted ones + 1).
    - ``rrg_step``: RRG's Steer step eta (m); default R.
    - ``ambush_spacing``: ambush-site lattice step (m), or for random sites the mean spacing
      (one site per ``ambush_spacing**2`` of map); default R / 3.
    - ``ambush_sampling``: ``'lattice'`` or ``'random'`` (uniform) sites over the whole map,
      obstacles included (RED may hide where BLUE cannot drive).
    - ``gap_sites`` (RED): ambush sites also at the points ``C_ik`` of Theorem III.2 on every
      gap between obstacles (:mod:`~ambush_planner.sampled.gaps`: the critical graph's free
      edges and the ambush-minimal cut on polygon maps, the narrowest gap between neighbouring
      obstacle components on occupancy grids), each at the gap's own count.
    - ``offset_vertices`` (BLUE): graph vertices also along the obstacles' offset curves at
      distances ``eps + j (2R + mu)`` (:mod:`~ambush_planner.sampled.offsets`), where the
      continuous game's ``2R``-separated routes run; every ``offset_spacing`` (m, default
      R / 4), joined to each other within 1.5 ``offset_spacing`` and to the graph within its
      spacing.
    - ``site_rounds`` (RED): after each solve, points where an ambush would beat the value
      (two routes' closest approaches within 2R, the guarantee's worst point) become sites
      and the LP is solved again, at most this many times
      (:mod:`~ambush_planner.sampled.rounds`); 0: no rounds.
      For these three, ``None`` (default) means on for polygon maps (``site_rounds`` =
      :data:`DEFAULT_SITE_ROUNDS`), off for occupancy grids; :meth:`resolved` fixes them.
    - ``capture``: ``'segment'`` (default: an arc enters site k's zone when its segment comes
      within R of the site while its tail is outside; faithful to the continuous game) or
      ``'nodes'`` (the paper's rule: the arc's head is within R, its tail is not).
    - ``safe_radius``: no reward within this distance (m) of the start and the goal (or of
      the source/sink segments); default 2R for start/goal poses (RED just outside a zone
      narrower than R would catch every departure), 0 for segments.
    - ``vehicle_radius``: obstacles are inflated by this much (m).
    - ``occupied_threshold`` / ``unknown_is_occupied``: occupancy-grid cells with value >=
      the threshold (0..100), and unknown ones if asked, are obstacles.
    - ``robust``: plan against a game whose value bounds what an ambush *anywhere* gets (for
      k = 1): every reach zone grows by the site lattice's covering radius
      ``ambush_spacing / sqrt(2)``, sites cover the map's margin too, and a site's reward is
      the largest within that radius. Slightly pessimistic; needs lattice sites. ``None``
      (default): on for occupancy grids with lattice sites, off for polygon maps (where gap
      sites, offset vertices and site rounds make the plain game exact).
    - ``max_length_ratio``: a budget on BLUE's expected route length, at most this times the
      shortest start-goal path on the graph (>= 1; e.g. 1.1 allows 10 % more driving on
      average); 0 (default): no budget. The value can only grow as the budget tightens; see
      :mod:`~ambush_planner.front` for the whole trade-off.
    - ``smoothing``: shortcut and chamfer every route inside the free space without entering
      any reach zone more often (:mod:`~ambush_planner.sampled.smoothing`); the smoothed routes
      are handed out when their guarantee is no higher than the graph routes'. Default on.
    - ``exact_routes``: hand out the continuous game's routes (:mod:`~ambush_planner.sampled.exact`)
      when their guarantee is no higher than the LP's routes': on a polygon map entered and
      left at its segments (vehicle radius 0) its ``l_R`` routes pairwise more than 2R apart;
      between a start and a goal pose (any map; grids up to 4M cells) as many routes as fit,
      no two caught by one ambush, proven when RED's blocking chain has as many discs. No
      length budget, a road graph. When they are proven optimal no LP is solved. Default on.
    - ``guarantee_spacing``: the smallest cell side delta (m) down to which the continuous
      guarantee is refined (see :mod:`~ambush_planner.exposure`); default R / 1024.
    - ``seed``: seeds PRM*/RRG and random sites (``None``: fresh OS entropy).
    """

    ambush_radius: float
    num_ambushes: int = 1
    graph_type: str = 'grid'
    graph_spacing: float | None = None
    min_turning_radius: float | None = None
    num_samples: int = 1000
    rrg_step: float | None = None
    ambush_spacing: float | None = None
    ambush_sampling: str = 'lattice'
    gap_sites: bool | None = None
    offset_vertices: bool | None = None
    offset_spacing: float | None = None
    site_rounds: int | None = None
    capture: str = 'segment'
    safe_radius: float | None = None
    vehicle_radius: float = 0.0
    occupied_threshold: int = DEFAULT_OCCUPIED_THRESHOLD
    unknown_is_occupied: bool = True
    robust: bool | None = None
    max_length_ratio: float = 0.0
    smoothing: bool = True
    exact_routes: bool = True
    guarantee_spacing: float | None = None
    seed: int | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, 'ambush_radius', _length(self.ambush_radius, 'ambush_radius'))
        if self.ambush_radius <= 0:
            raise InvalidSettingsError(f'ambush_radius must be > 0 m, got {self.ambush_radius!r}')
        _integer(self.num_ambushes, 'num_ambushes', 1)
        _choice(self.graph_type, 'graph_type', GRAPH_TYPES)
        _choice(self.ambush_sampling, 'ambush_sampling', SITE_SAMPLINGS)
        _choice(self.capture, 'capture', CAPTURE_RULES)
        _integer(self.num_samples, 'num_samples', 2)
        _integer(self.occupied_threshold, 'occupied_threshold', 1, 100)
        for name in ('graph_spacing', 'rrg_step', 'ambush_spacing', 'guarantee_spacing',
                     'offset_spacing', 'min_turning_radius'):
            value = getattr(self, name)
            if value is not None:
                value = _length(value, name)
                if value <= 0:
                    raise InvalidSettingsError(f'{name} must be > 0 m, got {value!r}')
                object.__setattr__(self, name, value)
        for name in ('safe_radius', 'vehicle_radius'):
            value = getattr(self, name)
            if value is not None:
                value = _length(value, name)
                if value < 0:
                    raise InvalidSettingsError(f'{name} must be >= 0 m, got {value!r}')
                object.__setattr__(self, name, value)
        for name in ('smoothing', 'exact_routes'):
            if not isinstance(getattr(self, name), bool):
                raise InvalidSettingsError(f'{name} must be a bool, got {getattr(self, name)!r}')
        if not isinstance(self.unknown_is_occupied, bool):
            raise InvalidSettingsError('unknown_is_occupied must be a bool, got '
                                       f'{self.unknown_is_occupied!r}')
        for name in ('gap_sites', 'offset_vertices', 'robust'):
            if getattr(self, name) is not None and not isinstance(getattr(self, name), bool):
                raise InvalidSettingsError(f'{name} must be a bool or None, got '
                                           f'{getattr(self, name)!r}')
        if self.graph_type == 'lattice' and self.offset_vertices:
            raise InvalidSettingsError('the maneuver lattice takes no offset vertices (they would '
                                       'join the lattice by straight edges of any heading)')
        if self.robust is True and self.ambush_sampling != 'lattice':
            raise InvalidSettingsError('robust planning needs ambush_sampling = lattice (random '
                                       'sites do not cover the map within a known radius)')
        ratio = finite_float(self.max_length_ratio, 'max_length_ratio', InvalidSettingsError)
        if ratio != 0 and ratio < 1:
            raise InvalidSettingsError('max_length_ratio must be 0 (no length budget) or >= 1 (a '
                                       f'multiple of the shortest path), got {ratio!r}')
        object.__setattr__(self, 'max_length_ratio', ratio)
        if self.seed is not None:
            _integer(self.seed, 'seed', 0)
        if self.site_rounds is not None:
            _integer(self.site_rounds, 'site_rounds', 0, MAX_SITE_ROUNDS)

    @property
    def graph_spacing_m(self) -> float:
        return self.graph_spacing if self.graph_spacing is not None else self.ambush_radius / 3

    @property
    def min_turning_radius_m(self) -> float:
        return self.min_turning_radius if self.min_turning_radius is not None \
            else self.ambush_radius

    @property
    def uses_start_heading(self) -> bool:
        """Whether a plan depends on the direction the vehicle faces at the start: on the
        maneuver lattice only (other graphs ignore it)."""
        return self.graph_type == 'lattice'

    @property
    def smoothing_on(self) -> bool:
        """Whether routes are smoothed: as asked, never on the maneuver lattice (whose routes
        already respect the turning radius, which shortcuts would break)."""
        return self.smoothing and self.graph_type != 'lattice'

    @property
    def ambush_spacing_m(self) -> float:
        return self.ambush_spacing if self.ambush_spacing is not None else self.ambush_radius / 3

    @property
    def rrg_step_m(self) -> float:
        return self.rrg_step if self.rrg_step is not None else self.ambush_radius

    @property
    def guarantee_spacing_m(self) -> float:
        return self.guarantee_spacing if self.guarantee_spacing is not None \
            else MIN_SPACING * self.ambush_radius

    @property
    def site_margin_m(self) -> float:
        """How much robust planning grows the reach zones (m): the lattice's covering radius."""
        return self.ambush_spacing_m / math.sqrt(2) if self.robust else 0.0

    @property
    def reach_m(self) -> float:
        """The radius of the LP's reach zones (m): R, plus the margin when robust."""
        return self.ambush_radius + self.site_margin_m

    @property
    def offset_spacing_m(self) -> float:
        return self.offset_spacing if self.offset_spacing is not None \
            else self.ambush_radius / 4

    def resolved(self, polygon_map: bool) -> SampledGameSettings:
        """These settings with every map-dependent default (``None``) fixed for a polygon map
        (``polygon_map``) or an occupancy grid."""
        return dataclasses.replace(
            self, gap_sites=self.gap_sites_on(polygon_map),
            offset_vertices=self.offset_vertices_on(polygon_map),
            site_rounds=self.site_rounds_for(polygon_map), robust=self.robust_on(polygon_map))

    def robust_on(self, polygon_map: bool) -> bool:
        """Whether the plan is robust on a polygon map (``polygon_map``) or a grid."""
        if self.robust is not None:
            return self.robust
        return not polygon_map and self.ambush_sampling == 'lattice'

    def gap_sites_on(self, polygon_map: bool) -> bool:
        """Whether RED gets the gap sites on a polygon map (``polygon_map``) or a grid."""
        return polygon_map if self.gap_sites is None else self.gap_sites

    def offset_vertices_on(self, polygon_map: bool) -> bool:
        """Whether the graph gets the offset vertices on a polygon map or a grid (never on
        the maneuver lattice)."""
        if self.offset_vertices is None:
            return polygon_map and self.graph_type != 'lattice'
        return self.offset_vertices

    def site_rounds_for(self, polygon_map: bool) -> int:
        """Rounds of site generation on a polygon map or a grid."""
        if self.site_rounds is not None:
            return self.site_rounds
        return DEFAULT_SITE_ROUNDS if polygon_map else 0

    def safe_radius_m(self, at_pose: bool) -> float:
        """The safe radius around a start/goal pose (``at_pose``) or a source/sink segment."""
        if self.safe_radius is not None:
            return self.safe_radius
        return 2.0 * self.ambush_radius if at_pose else 0.0

    def graph_spec(self) -> GraphSpec:
        """What the graph builders need of these settings."""
        return GraphSpec(kind=self.graph_type, spacing=self.graph_spacing_m,
                         num_samples=self.num_samples, step=self.rrg_step_m)


def default(name: str) -> object:
    """The default of the :class:`SampledGameSettings` field ``name`` (the one set of defaults
    the CLI and the node take theirs from)."""
    return {f.name: f.default for f in dataclasses.fields(SampledGameSettings)}[name]


def _length(value: object, name: str) -> float:
    return finite_float(value, f'{name} (m)', InvalidSettingsError)


def _integer(value: object, name: str, low: int, high: int | None = None) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low \
            or (high is not None and value > high):
        bound = f'in {low}..{high}' if high is not None else f'>= {low}'
        raise InvalidSettingsError(f'{name} must be an integer {bound}, got {value!r}')


def _choice(value: object, name: str, choices: tuple[str, ...]) -> None:
    if value not in choices:
        raise InvalidSettingsError(f'{name} must be one of {", ".join(choices)}; got {value!r}')
