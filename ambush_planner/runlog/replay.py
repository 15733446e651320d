"""Replay a run log in the pure core and check that it reproduces what the node published.

For every logged plan: the map matches the digest the node recorded, and
:func:`~ambush_planner.sampled.plan` on the logged map(s), settings, start and goal gives the
same value and guaranteed value (relative 1e-9), the same number of sites in the game, the same
routes in the same order (probabilities and points, 1e-9) and the same ambush sites. It runs
with the solver the node used (a default that changed between versions does not change the
replay), with the number of site rounds the node ran (its time limit may have stopped them)
and without a time limit (a solve that finished in the node does not depend on it). For every
``~/plan_route`` call: its response is the logged plan and its request agrees with the plan's
inputs. For every dispatch: the path is the route of the plan it names, with that route's
probability. When the node drew routes from a seeded generator (the ``seed`` parameter), the
draws are redone in order and must pick the same routes.

That is the ``exact`` check, which holds on the same sources, versions and CPU kernels. The
``equivalent`` check asks what a safety reviewer asks of a log recorded by another version:
each plan re-solved by the current planner has the same value (relative
:data:`EQUIVALENT_TOLERANCE`), or a lower one (better: reported with the difference); its
certificate's gap is no wider than the logged one's unless its value is better (a plan no
better must be proven as far); its guaranteed value is no higher; and every logged dispatch
was a valid draw of its logged plan (routes and draw order are not compared: another
decomposition of an optimal flow is as good). ``Report.info['verdict']`` says ``same``,
``better`` or ``worse``.
"""
from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import AmbushPlannerError
from ..result import CERTIFICATE_TOLERANCE
from ..routes import sample_index, with_point_count
from ..sampled import SafeZone, SampledGameSettings, SampledPlan, plan
from ..solvers import METHODS
from . import messages
from .layout import POLYGON_MAP
from .reader import DispatchEntry, ExchangeEntry, PlanEntry, RunLog
from .session import software_versions

#: Relative tolerance on values, absolute on probabilities and coordinates (m).
TOLERANCE = 1e-9
#: Relative tolerance of the ``equivalent`` check on values.
EQUIVALENT_TOLERANCE = 1e-7
#: The two checks.
CHECKS = ('exact', 'equivalent')
#: Values this close to 0 count as equal to 0 (a relative tolerance cannot compare with 0).
ZERO = 1e-15


@dataclass(frozen=True)
class Check:
    """One comparison: what was checked, whether it held, and the numbers."""

    name: str
    ok: bool
    detail: str = ''


@dataclass
class Report:
    """The checks of one logged item (a plan, a call, a dispatch) or of the whole log."""

    kind: str
    ident: str
    file: str
    checks: list[Check] = field(default_factory=list)
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return all(c.ok for c in self.checks)

    def check(self, name: str, ok: bool, detail: str = '') -> bool:
        self.checks.append(Check(name, bool(ok), detail))
        return bool(ok)

    def as_dict(self) -> dict[str, Any]:
        return {'kind': self.kind, 'id': self.ident, 'file': self.file, 'ok': self.ok,
                **self.info, 'checks': [dataclasses.asdict(c) for c in self.checks]}


@dataclass
class ReplayReport:
    """Everything :func:`replay` found; ``ok`` when there is no mismatch."""

    source: str
    #: ``offline`` (re-solved in the core) or ``live`` (played into a node).
    mode: str = 'offline'
    #: ``exact`` or ``equivalent`` (see the module docstring).
    check: str = 'exact'
    plans: list[Report] = field(default_factory=list)
    calls: list[Report] = field(default_factory=list)
    dispatches: list[Report] = field(default_factory=list)
    draws: Report | None = None
    notes: list[str] = field(default_factory=list)

    @property
    def reports(self) -> list[Report]:
        return self.plans + self.calls + self.dispatches + ([self.draws] if self.draws else [])

    @property
    def ok(self) -> bool:
        return all(r.ok for r in self.reports)

    @property
    def mismatches(self) -> int:
        return sum(not c.ok for r in self.reports for c in r.checks)

    def failures(self) -> list[str]:
        """One line per failed check: what, where, and the numbers."""
        return [f'{r.kind} {r.ident} ({r.file}): {c.name}' + (f': {c.detail}' if c.detail else '')
                for r in self.reports for c in r.checks if not c.ok]

    def assert_equivalent(self) -> None:
        """Raise AssertionError, listing every failed check, unless the log replayed (an exact
        replay that holds is equivalent too)."""
        if not self.ok:
            raise AssertionError(f'replay of {self.source} ({self.check}): {self.mismatches} '
                                 'failed check(s)\n  ' + '\n  '.join(self.failures()))

    def as_dict(self) -> dict[str, Any]:
        return {'source': self.source, 'mode': self.mode, 'check': self.check, 'ok': self.ok,
                'mismatches': self.mismatches,
                'notes': self.notes, 'plans': [r.as_dict() for r in self.plans],
                'plan_route_calls': [r.as_dict() for r in self.calls],
                'dispatches': [r.as_dict() for r in self.dispatches],
                'draw_sequence': self.draws.as_dict() if self.draws else None}


def close(a: float, b: float) -> bool:
    """Equal within ``TOLERANCE`` relative to the larger magnitude."""
    return math.isclose(a, b, rel_tol=TOLERANCE, abs_tol=ZERO)


def same_points(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and bool(np.all(np.abs(a - b) <= TOLERANCE))


def same_curve(path: np.ndarray, route: np.ndarray) -> bool:
    """A dispatched path is its route, with points added to the plan's common point count."""
    return same_points(path, with_point_count(route, len(path)))


# --- plans ---------------------------------------------------------------------------------
def world_of(entry: PlanEntry) -> Any:
    """The core map a plan was computed on."""
    if entry.map.type == POLYGON_MAP:
        return messages.polygon_environment(entry.map.value)
    return messages.occupancy_grid(entry.map.value)


#: Settings added after the first logging version, with what that version did (off). A log
#: that lacks one was recorded before it existed, so it replays with that behaviour, not with
#: today's default (the logging node records every field, ``None`` included).
LEGACY_SETTINGS: dict[str, Any] = {'gap_sites': False, 'offset_vertices': False,
                                   'site_rounds': 0, 'smoothing': False, 'exact_routes': False}


def settings_of(entry: PlanEntry) -> SampledGameSettings:
    """The settings the plan was solved with, its site rounds set to the number it ran (the
    node's time limit may have stopped them; replay applies none)."""
    known = {f.name for f in dataclasses.fields(SampledGameSettings)}
    unknown = sorted(set(entry.info.settings) - known)
    if unknown:
        raise AmbushPlannerError(f'the log has settings {", ".join(unknown)} that this version of '
                                 'ambush_planner does not know (logged by another version)')
    ran = {} if entry.info.site_rounds is None else {'site_rounds': entry.info.site_rounds}
    return SampledGameSettings(**(LEGACY_SETTINGS | entry.info.settings | ran))


def solve_method(solver: str) -> str:
    """The :func:`~ambush_planner.solvers.solve` method that gives ``GameResult.method`` ``solver``
    (``fast->lp:highs-ds``: ``fast``, which fell back by itself; unknown: ``auto``)."""
    name = solver.split('->')[0].split(':')[0]
    return name if name in METHODS else 'auto'


def inputs_key(entry: PlanEntry) -> str:
    """What a plan was computed from, as one string: plans with equal keys are solved once
    (plans are deterministic given their inputs)."""
    info = entry.info
    return json.dumps([info.map_sha256, info.reward_sha256, info.settings, info.site_rounds,
                       info.start, info.goal, info.start_zones, info.solver,
                       info.start_heading, info.stopped_after, info.exact_steps,
                       info.smoothed_routes],
                      sort_keys=True,
                      default=str)


def resolve(entry: PlanEntry, world: Any, rewards: Any) -> SampledPlan:
    """Solve the plan again in the core from what the log says it was computed from."""
    info = entry.info
    return plan(world, settings_of(entry),
                start=tuple(info.start) if info.start is not None else None,
                goal=tuple(info.goal) if info.goal is not None else None,
                rewards=rewards, method=solve_method(info.solver), time_limit=None,
                start_heading=info.start_heading, stop_after=info.stopped_after,
                exact_steps=info.exact_steps, smoothed_routes=info.smoothed_routes,
                start_zones=None if info.start_zones is None else tuple(
                    SafeZone.along(zone['points'], zone['radius']) for zone in info.start_zones))


@dataclass(frozen=True)
class Outcome:
    """What a plan published, in comparable form: values, routes (probability, ``(N, 2)``
    points), ambush sites (x, y, probability), the number of sites in the game, the
    certificate's gap."""

    value: float
    guaranteed_value: float
    routes: list[tuple[float, np.ndarray]]
    sites: list[tuple[float, float, float]]
    game_sites: int
    certificate_gap: float

    @classmethod
    def of_message(cls, d: Any) -> Outcome:
        """From a ``RouteDistribution`` (decoded from a log, or an rclpy message)."""
        return cls(d.game_value, d.guaranteed_value,
                   [(w.probability, messages.path_points(w.path)) for w in d.routes],
                   [(s.position.x, s.position.y, s.probability) for s in d.ambush_strategy],
                   int(d.num_ambush_sites), d.certificate_gap)

    @classmethod
    def of_plan(cls, p: SampledPlan) -> Outcome:
        return cls(p.value, p.guaranteed_value,
                   [(r.probability, np.asarray(r.points, dtype=float)) for r in p.routes],
                   [(s.x, s.y, s.probability) for s in p.red], p.num_ambush_sites,
                   p.certificate.gap)


def compare(report: Report, logged: Outcome, other: Outcome, label: str = 'replayed') -> None:
    """Check ``other`` against the ``logged`` outcome (see the module docstring)."""
    for name, a, b in (('value', logged.value, other.value),
                       ('guaranteed value', logged.guaranteed_value, other.guaranteed_value)):
        report.check(name, close(a, b), f'logged {a!r}, {label} {b!r}')
    same_game = logged.game_sites == other.game_sites
    report.check('game sites', same_game, f'{logged.game_sites} logged, {other.game_sites} {label}'
                 + ('' if same_game else ": RED's site rounds added other sites (a time limit "
                    'stops them)'))
    routes_ok = len(logged.routes) == len(other.routes) and all(
        abs(pa - pb) <= TOLERANCE and same_points(a, b)
        for (pa, a), (pb, b) in zip(logged.routes, other.routes))
    report.check('routes', routes_ok, f'{len(logged.routes)} logged, {len(other.routes)} {label}'
                 + ('' if routes_ok else ': the routes or their probabilities differ'))
    sites_ok = len(logged.sites) == len(other.sites) and all(
        max(abs(u - v) for u, v in zip(a, b)) <= TOLERANCE
        for a, b in zip(logged.sites, other.sites))
    report.check('ambush sites', sites_ok,
                 f'{len(logged.sites)} logged, {len(other.sites)} {label}')


def equivalent(report: Report, logged: Outcome, replayed: SampledPlan) -> None:
    """The ``equivalent`` check of a re-solved plan (see the module docstring)."""
    verdicts = []
    for name, a, b in (('value', logged.value, replayed.value),
                       ('guaranteed value', logged.guaranteed_value,
                        replayed.guaranteed_value)):
        same = math.isclose(a, b, rel_tol=EQUIVALENT_TOLERANCE, abs_tol=ZERO)
        verdict = 'same' if same else 'better' if b < a else 'worse'
        verdicts.append(verdict)
        report.check(f'{name} no worse', verdict != 'worse',
                     f'logged {a!r}, now {b!r}' + ('' if same else f' ({verdict} by {a - b:+.3g})'))
    gap, logged_gap = replayed.certificate.gap, logged.certificate_gap
    report.check('certificate no looser', gap <= logged_gap + CERTIFICATE_TOLERANCE
                 or 'better' in verdicts, f'gap {gap:.3g}, logged {logged_gap:.3g}')
    report.info['verdict'] = 'worse' if 'worse' in verdicts else \
        'better' if 'better' in verdicts else 'same'


def replay_plan(entry: PlanEntry, check: str = 'exact',
                solved: dict[str, SampledPlan] | None = None) -> tuple[Report, SampledPlan | None]:
    """Check one logged plan; ``solved`` caches re-solves by :func:`inputs_key` (a fleet's
    logs repeat the same plans)."""
    info = entry.info
    report = Report('plan', info.plan_id, entry.file.path.name)
    report.info.update(value=entry.distribution.value.game_value,
                       routes=len(entry.distribution.value.routes), solver=info.solver,
                       world_version=info.world_version, graph_seed=info.settings.get('seed'))
    try:
        world = world_of(entry)
        rewards = messages.occupancy_grid(entry.rewards.value) if entry.rewards else None
    except AmbushPlannerError as exc:
        report.check('map', False, f'the logged map is not a valid map: {exc}')
        return report, None
    same = messages.map_digest(world) == info.map_sha256
    report.check('map digest', same, 'the logged map is the one the node planned on' if same
                 else 'the logged map differs from the one the node planned on')
    if rewards is not None:
        report.check('reward map digest', messages.map_digest(rewards) == info.reward_sha256)
    key = inputs_key(entry) if same else None       # a changed map is solved on its own
    try:
        replayed = solved.get(key) if solved is not None and key else None
        if replayed is None:
            replayed = resolve(entry, world, rewards)
            if solved is not None and key:
                solved[key] = replayed
    except AmbushPlannerError as exc:
        report.check('re-solve', False, f'{type(exc).__name__}: {exc}')
        return report, None
    report.info['replayed_value'] = replayed.value
    if check == 'equivalent':
        equivalent(report, Outcome.of_message(entry.distribution.value), replayed)
        return report, replayed
    report.check('solver', replayed.method == info.solver,
                 f'logged {info.solver}, replayed {replayed.method}')
    compare(report, Outcome.of_message(entry.distribution.value), Outcome.of_plan(replayed))
    return report, replayed


# --- calls and dispatches ------------------------------------------------------------------
def distribution_key(d: Any) -> tuple:
    """What identifies a published distribution (plan id, numbers, routes, sites)."""
    return (d.plan_id, d.game_value, d.guaranteed_value, d.certificate_gap,
            tuple((w.probability, messages.path_points(w.path).tobytes()) for w in d.routes),
            tuple((s.position.x, s.position.y, s.probability, s.reward)
                  for s in d.ambush_strategy))


def replay_call(entry: ExchangeEntry, plans: dict[str, PlanEntry]) -> Report:
    response, request = entry.response, entry.request
    report = Report('plan_route', str(entry.info.sequence), entry.file.path.name,
                    info={'error_code': int(response.error_code),
                          'plan_id': entry.info.plan_id})
    if response.error_code != 0:
        report.info['error_msg'] = response.error_msg
        return report                                 # nothing was planned: nothing to redo
    logged = plans.get(response.distribution.plan_id)
    if not report.check('plan logged', logged is not None,
                        f'plan {response.distribution.plan_id!r}'):
        return report
    report.check('response is the plan',
                 distribution_key(response.distribution) == distribution_key(
                     logged.distribution.value))
    info, params = logged.info, logged.parameters
    radius = request.ambush_radius or params.get('ambush_radius')
    k = request.num_ambushes or params.get('num_ambushes')
    # Logs from before the length budget have neither the field nor the parameter: no budget.
    ratio = getattr(request, 'max_length_ratio', 0.0) or params.get('max_length_ratio', 0.0)
    report.check('request matches the plan inputs',
                 list(messages.pose_xy(request.start)) == info.start
                 and list(messages.pose_xy(request.goal)) == info.goal
                 and radius == info.settings.get('ambush_radius')
                 and k == info.settings.get('num_ambushes')
                 and ratio == info.settings.get('max_length_ratio', 0.0),
                 f'start {info.start}, goal {info.goal}, R {radius}, k {k}, '
                 f'length ratio {ratio}')
    return report


def replay_dispatch(entry: DispatchEntry, plans: dict[str, PlanEntry],
                    replayed: dict[str, SampledPlan], check: str = 'exact') -> Report:
    info = entry.info
    report = Report('dispatch', str(info.draw), entry.file.path.name,
                    info={'plan_id': info.plan_id, 'route_index': info.route_index,
                          'probability': info.probability, 'service': info.service})
    logged = plans.get(info.plan_id)
    if not report.check('plan logged', logged is not None, f'plan {info.plan_id!r}'):
        return report
    routes = logged.distribution.value.routes
    points = messages.path_points(entry.path.value)
    in_support = 0 <= info.route_index < len(routes) and same_curve(
        points, messages.path_points(routes[info.route_index].path))
    report.check('path in the plan\'s support', in_support,
                 f'route {info.route_index} of {len(routes)}')
    if in_support:
        report.check('probability', abs(routes[info.route_index].probability
                                        - info.probability) <= TOLERANCE)
    again = replayed.get(info.plan_id) if check == 'exact' else None
    if again is not None and in_support:
        report.check('path in the replayed support', info.route_index < len(again.routes)
                     and same_curve(points, np.asarray(again.routes[info.route_index].points)))
    return report


def replay_draws(dispatches: Sequence[DispatchEntry], seed: int | None,
                 probabilities: dict[str, np.ndarray]) -> Report | None:
    """Redo the node's seeded draws in order from the logged plans' route ``probabilities``
    (by plan id; ``seed``: the session's; a draw that records its own seed uses it, and a
    change of seed starts a new generator, as in the node); None when they cannot be redone
    (OS entropy, or draws or plans missing from the log)."""
    ordered = sorted(dispatches, key=lambda d: d.info.draw)
    if not ordered or [d.info.draw for d in ordered] != list(range(1, len(ordered) + 1)) or \
            any(d.info.plan_id not in probabilities for d in ordered):
        return None
    seeds = [seed if d.info.seed is None else d.info.seed for d in ordered]
    if all(s is None or s < 0 for s in seeds):
        return None
    report = Report('draws', ', '.join(f'seed {s}' for s in dict.fromkeys(seeds)
                                       if s is not None and s >= 0), '',
                    info={'draws': len(ordered)})
    wrong, redone, rng, current = [], 0, None, object()
    for entry, stream in zip(ordered, seeds):
        if stream != current:
            current = stream
            rng = np.random.default_rng(stream) if stream is not None and stream >= 0 else None
        if rng is None:
            continue                                   # drawn from OS entropy
        redone += 1
        if sample_index(probabilities[entry.info.plan_id], rng) != entry.info.route_index:
            wrong.append(entry.info.draw)
    report.check('draws reproduced from the seed', not wrong,
                 f'{redone} draws' + (f'; differ at draws {wrong[:10]}' if wrong else ''))
    return report


def session_draws(log: RunLog, probabilities: dict[str, np.ndarray]) -> Report | None:
    """:func:`replay_draws` of each session of ``log`` (each numbers its own draws), as one
    report; None when no session's draws can be redone."""
    sessions: dict[str, list[DispatchEntry]] = {}
    for d in log.dispatches:
        sessions.setdefault(d.file.info.session, []).append(d)
    reports = [r for r in (replay_draws(ds, ds[0].file.session.dispatch_seed, probabilities)
                           for ds in sessions.values()) if r is not None]
    if not reports:
        return None
    if len(reports) == 1:
        return reports[0]
    merged = Report('draws', f'{len(reports)} sessions', '',
                    info={'draws': sum(r.info['draws'] for r in reports)})
    for name, r in zip(sessions, reports):
        merged.checks += [Check(f'{c.name} ({name})', c.ok, c.detail) for c in r.checks]
    return merged


def replay(log: RunLog, progress: Callable[[str], None] | None = None,
           check: str = 'exact') -> ReplayReport:
    """Check every plan, call and dispatch of ``log`` with the ``exact`` or the
    ``equivalent`` check (see the module docstring)."""
    if check not in CHECKS:
        raise ValueError(f'check must be one of {", ".join(CHECKS)}, got {check!r}')
    report = ReplayReport(source=str(log.source), check=check)
    plans = {p.info.plan_id: p for p in log.plans}
    replayed: dict[str, SampledPlan] = {}
    solved: dict[str, SampledPlan] = {}
    for entry in log.plans:
        if progress:
            progress(f'replaying plan {entry.info.plan_id}')
        plan_report, again = replay_plan(entry, check, solved)
        report.plans.append(plan_report)
        if again is not None:
            replayed[entry.info.plan_id] = again
    report.calls = [replay_call(e, plans) for e in log.exchanges]
    report.dispatches = [replay_dispatch(d, plans, replayed, check) for d in log.dispatches]
    logged = {plan_id: np.array([r.probability for r in p.distribution.value.routes])
              for plan_id, p in plans.items()}
    report.draws = session_draws(log, logged)
    report.notes = notes(log)
    if report.draws is None and log.dispatch_seed is not None and log.dispatches:
        report.notes.append('the seeded draws were not redone: the log lacks some draws or '
                            'the plans they were drawn from')
    return report


def notes(log: RunLog) -> list[str]:
    """What the reader should know that is not a mismatch."""
    out = []
    if log.partial:
        out.append(f'{len(log.partial)} file(s) were being written when the node stopped '
                   f'(not read): {", ".join(p.name for p in log.partial)}')
    if log.closed is False:
        out.append('the session was not closed cleanly (no metadata.yaml): the node was killed '
                   'or is still running; every .mcap file in it is complete')
    now = software_versions()
    logged = log.files[0].versions if log.files else {}
    differ = sorted(k for k in now if k in logged and logged[k] != now[k])
    if differ:
        out.append('versions differ from the logging node: ' + ', '.join(
            f'{k} {logged[k]} -> {now[k]}' for k in differ))
    if log.dispatches and log.dispatch_seed is None:
        out.append('routes were drawn from OS entropy (seed -1): the draws cannot be redone, '
                   'only checked to be routes of their plans')
    return out
