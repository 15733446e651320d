"""``solve_fast``: the reference LP's optimum by a restricted master and two global oracles.

1. *Seed.* A few rounds of multiplicative weights (:mod:`.seed`) — or a warm start mapped from
   a previous plan (:mod:`.warm_start`) — give the master its first arcs and site rows.
2. *Master.* The LP of ``lp.py`` restricted to those arcs and rows (:mod:`.master`), re-solved
   by HiGHS's simplex from its previous basis.
3. *Oracles* on the whole game (:mod:`.oracles`): RED's best reply to the master's flow adds the
   overloaded sites; BLUE's best reply (Dijkstra under ``D^T q``) to the master's duals adds
   the arcs of a cheaper path. When neither finds anything the two bounds meet: the master's
   optimum is the full LP's. Under a length budget the master carries the budget row, BLUE's
   best reply prices arcs at ``D^T q + lambda l`` with the row's dual ``lambda``, and the lower
   bound is that path's cost minus ``lambda L``; the seed includes the shortest path, so the
   master is feasible from the start.

The answer goes through :func:`~ambush_planner.solution.finish`, which certifies it
independently. If the master stalls numerically, needs more than ``max_rounds`` rounds (games
whose optimal RED strategy spreads over hundreds of sites) or the final certificate does not
close, the one-shot LP is solved instead (``stats['fallback']`` says why) — never an
uncertified answer. Either way BLUE's routes are then thinned to a basic optimum of the LP
over them (:mod:`.sparse`), certified again.
"""
from __future__ import annotations

import dataclasses
import logging
import time
from dataclasses import dataclass

import numpy as np

from ..certificate import fits_budget
from ..errors import InvalidGameError, NoPathError, SolverError, SolverTimeout
from ..game import AmbushGame
from ..lp import solve_lp
from ..progress import FALLBACK, SOLVER_ROUND, Progress, ProgressCallback
from ..result import CERTIFICATE_TOLERANCE, GameResult
from ..solution import finish
from .master import MasterSolution, RestrictedMaster
from .oracles import ShortestPaths, overloaded_sites, top_k_sum
from .seed import multiplicative_weights
from .sparse import sparsify
from .warm_start import WarmStart

METHOD = 'fast'
_LOG = logging.getLogger(__name__)


@dataclass(frozen=True)
class FastOptions:
    """Tuning of :func:`solve_fast`; the defaults are what the benchmarks chose.

    - ``seed_rounds``: multiplicative-weights rounds of a cold start.
    - ``seed_sites``: site rows a cold start begins with (the most loaded by the seed's flow).
    - ``sites_per_round``: most overloaded sites added per round.
    - ``max_rounds``: master/oracle rounds before giving up on generation and solving the
      one-shot LP (games whose optimal RED strategy spreads over hundreds of sites converge
      slowly; see docs/solver.md).
    - ``gap``: the loop stops when the oracles' bounds are within ``gap * max(1, |value|)``.
    - ``highs_tolerance``: HiGHS's primal/dual feasibility tolerance in the master.
    - ``fallback``: solve the one-shot LP when generation does not finish (else raise
      :class:`~ambush_planner.errors.SolverError`).
    - ``sparse``: hand out a basic optimal BLUE distribution (:mod:`.sparse`: few routes,
      the same value, the certificate recomputed) instead of the optimal flow's decomposition.
    - ``stop_after``: stop after this many rounds as a time limit would (None: never); replay
      uses it to reproduce a solve that the time limit stopped.
    """

    seed_rounds: int = 10
    seed_sites: int = 50
    sites_per_round: int = 50
    max_rounds: int = 60
    gap: float = 1e-9
    highs_tolerance: float = 1e-10
    fallback: bool = True
    sparse: bool = True
    stop_after: int | None = None

    def __post_init__(self) -> None:
        for name in ('seed_rounds', 'seed_sites', 'sites_per_round', 'max_rounds', 'stop_after'):
            value = getattr(self, name)
            if name == 'stop_after' and value is None:
                continue
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
                raise InvalidGameError(f'FastOptions.{name} must be an integer >= 1, got {value!r}')
        for name in ('gap', 'highs_tolerance'):
            value = getattr(self, name)
            if not 0 < value < CERTIFICATE_TOLERANCE:
                raise InvalidGameError(f'FastOptions.{name} must lie in (0, {CERTIFICATE_TOLERANCE}), '
                                       f'got {value!r}')


@dataclass(frozen=True)
class _Best:
    """The best the rounds found so far: BLUE's flow with the lowest upper bound, RED's duals
    with the highest lower bound (and that round's length price), the rounds run, the stats."""

    flow: np.ndarray
    red: np.ndarray
    price: float
    upper: float
    rounds: int
    stats: dict


class _Fallback(Exception):
    """The exact loop cannot finish on its own: solve the one-shot LP instead."""

    def __init__(self, reason: str, best: _Best | None = None) -> None:
        super().__init__(reason)
        self.best = best


class _Stopped(Exception):
    """The time limit (or ``FastOptions.stop_after``) ended the rounds."""

    def __init__(self, reason: str, best: _Best) -> None:
        super().__init__(reason)
        self.best = best


def solve_fast(game: AmbushGame, *, time_limit: float | None = None,
               warm_start: WarmStart | None = None,
               options: FastOptions | None = None,
               progress: ProgressCallback | None = None) -> GameResult:
    """Solve ``game`` exactly (the one-shot LP's optimum) by constraint and arc generation.

    ``warm_start``: hints for *this* game, usually ``WarmStart.from_previous(game, old_game,
    old_result)`` after a map change; they only choose where the search starts. Raises
    :class:`~ambush_planner.errors.NoPathError` when the sink is unreachable and
    :class:`~ambush_planner.errors.SolverTimeout` past ``time_limit`` seconds (or after
    ``options.stop_after`` rounds); its ``best`` is then the best flow the finished rounds
    found, with a certificate that brackets the optimum (None if no round finished).
    ``progress`` gets a :data:`~ambush_planner.progress.SOLVER_ROUND` report after every round,
    and a :data:`~ambush_planner.progress.FALLBACK` one before the one-shot LP takes over.
    """
    started = time.perf_counter()
    opts = options or FastOptions()
    if warm_start is not None:
        warm_start.check_fits(game)
    deadline = None if time_limit is None else started + float(time_limit)
    try:
        flow, red, price, value, stats = _generate(game, opts, warm_start, deadline, progress,
                                                   time_limit)
        result = finish(game, value, flow, red, method=METHOD, started=started, stats=stats,
                        length_price=price)
        if not result.certificate.closes():
            raise _Fallback('the certificate of the restricted master did not close '
                            f'(gap {result.certificate.gap:.3g})')
    except _Stopped as stop:
        raise SolverTimeout(str(stop), best=_stopped_result(game, stop.best, started, opts)) \
            from None
    except _Fallback as reason:
        if not opts.fallback:
            raise SolverError(f'the fast solver could not finish: {reason}') from None
        remaining = _remaining(deadline)
        if progress is not None:
            limit = 'no time limit' if remaining is None else f'at most {remaining:.3g} s'
            progress(Progress(FALLBACK, detail=f'{reason}: the one-shot LP solves the game '
                                               f'({limit})'))
        try:
            result = solve_lp(game, time_limit=remaining)
        except SolverTimeout as exc:
            best = None if reason.best is None else _stopped_result(game, reason.best, started,
                                                                  opts)
            raise SolverTimeout(f'{exc} (after the fast solver: {reason})', best=best) from None
        result = dataclasses.replace(result, method=f'{METHOD}->{result.method}',
                                     stats=dict(result.stats, fallback=str(reason)))
    if opts.sparse:
        clock = time.perf_counter()
        result = sparsify(game, result, tolerance=opts.highs_tolerance,
                          time_limit=_remaining(deadline))
        result.stats['sparse_seconds'] = time.perf_counter() - clock
    return dataclasses.replace(result, solve_seconds=time.perf_counter() - started)


def _stopped_result(game: AmbushGame, best: _Best, started: float,
                    opts: FastOptions) -> GameResult:
    """The best flow of rounds that did not finish, certified: its value is RED's best reply
    on every site (an upper bound on the optimum), the certificate's lower bound RED's best
    duals; ``stats['stopped_after']`` counts the rounds. With ``opts.sparse`` its routes are
    remixed by the route LP (:mod:`.sparse`: fewer routes, a value no higher)."""
    result = finish(game, best.upper, best.flow, best.red, method=METHOD, started=started,
                    stats=dict(best.stats, stopped_after=best.rounds), length_price=best.price)
    if opts.sparse:
        result = sparsify(game, result, tolerance=opts.highs_tolerance)
    return dataclasses.replace(result, solve_seconds=time.perf_counter() - started)


def _generate(game: AmbushGame, opts: FastOptions, warm_start: WarmStart | None,
              deadline: float | None, progress: ProgressCallback | None = None,
              time_limit: float | None = None
              ) -> tuple[np.ndarray, np.ndarray, float, float, dict]:
    """The seed and the master/oracle loop; returns BLUE's flow, RED's duals, the length price,
    the value and stats. Raises :class:`_Stopped` when the time limit or ``opts.stop_after``
    ends the rounds (SolverTimeout if none finished) and :class:`_Fallback` when they cannot
    finish on their own."""
    k = game.num_ambushes
    paths = ShortestPaths(game)
    master = RestrictedMaster(game, tolerance=opts.highs_tolerance)
    stats: dict = {'start': 'cold' if warm_start is None else 'warm'}
    clock = time.perf_counter()
    _seed_master(game, paths, master, opts, warm_start)
    stats['seed_seconds'] = time.perf_counter() - clock
    totals = {'iterations': 0, 'simplex_iterations': 0, 'master_seconds': 0.0,
              'oracle_seconds': 0.0}
    best_lower, best_red, best_price = -np.inf, np.zeros(game.num_sites), 0.0
    budget = game.max_length if game.budgeted else 0.0
    best_upper, best_flow = np.inf, np.zeros(game.num_arcs)
    reset = False

    def best() -> _Best:
        return _Best(best_flow, best_red, best_price, float(best_upper), totals['iterations'],
                     dict(stats, **totals, master_arcs=master.num_arcs,
                          master_sites=master.num_sites, lower=best_lower, upper=best_upper))

    def out_of_time() -> Exception:
        reason = (f'the fast solver did not close the gap within the time limit of '
                  f'{time_limit:g} s ({totals["iterations"]} rounds, bounds '
                  f'[{best_lower:.9g}, {best_upper:.9g}])')
        return _Stopped(reason, best()) if totals['iterations'] else SolverTimeout(reason)

    while True:
        remaining = _remaining(deadline)
        if remaining is not None and remaining <= 0:
            raise out_of_time()
        try:
            solution = master.solve(remaining)
        except SolverTimeout:
            raise out_of_time() from None
        totals['iterations'] += 1
        totals['simplex_iterations'] += solution.simplex_iterations
        totals['master_seconds'] += solution.seconds
        clock = time.perf_counter()
        tolerance = opts.gap * max(1.0, abs(solution.objective))
        # RED's best reply to the master's flow: an upper bound, and the violated rows.
        loads = game.capture @ solution.flow
        upper = top_k_sum(loads, k)
        if upper < best_upper:
            best_upper, best_flow = upper, solution.flow
        overloaded = overloaded_sites(loads, solution.z + tolerance / (2 * k), master.site_mask,
                                      opts.sites_per_round)
        # BLUE's best reply to the master's duals: a lower bound, and a path to add.
        price = solution.length_price
        costs = master.by_arc.T @ solution.red
        if price:
            assert game.arc_lengths is not None
            costs = costs + price * game.arc_lengths
        reply = paths.best_reply(costs)
        lower = reply.cost - price * budget
        if lower > best_lower:
            best_lower, best_red, best_price = lower, solution.red, price
        totals['oracle_seconds'] += time.perf_counter() - clock
        _report_round(totals['iterations'], master, solution, (best_lower, best_upper),
                      overloaded.size, progress)
        if best_upper - best_lower <= tolerance:
            break
        if opts.stop_after is not None and totals['iterations'] >= opts.stop_after:
            raise _Stopped(f'the fast solver stopped after {opts.stop_after} rounds (bounds '
                           f'[{best_lower:.9g}, {best_upper:.9g}])', best())
        if totals['iterations'] >= opts.max_rounds:
            raise _Fallback(f'no convergence in {opts.max_rounds} rounds (bounds '
                            f'[{best_lower:.9g}, {best_upper:.9g}], {master.num_sites} site rows)',
                            best())
        added = master.add_sites(overloaded)
        if lower < solution.objective - tolerance / 2:
            added += master.add_arcs(reply.arcs)
        if added == 0:                          # numerical stall: one fresh solve, then give up
            if reset:
                raise _Fallback('the restricted master stalled with a gap of '
                                f'{best_upper - best_lower:.3g}', best())
            master.reset_basis()
            reset = True
    final = best()
    return final.flow, final.red, final.price, 0.5 * (best_lower + best_upper), final.stats


def _seed_master(game: AmbushGame, paths: ShortestPaths, master: RestrictedMaster,
                 opts: FastOptions, warm_start: WarmStart | None) -> None:
    """The master's first arcs and site rows: the multiplicative-weights seed, or the warm
    start's support plus BLUE's best reply to its RED strategy; at least ``k`` site rows; under
    a length budget also the shortest path (raises NoPathError if even it is too long)."""
    if game.budgeted:
        assert game.arc_lengths is not None and game.max_length is not None
        shortest = paths.best_reply(game.arc_lengths)
        if not fits_budget(game, shortest.cost):
            raise NoPathError(f'no path from the source to the sink within the length budget '
                              f'{game.max_length:.6g} m (the shortest is {shortest.cost:.6g} m)')
        master.add_arcs(shortest.arcs)
    if warm_start is None:
        seed = multiplicative_weights(game, paths, master.by_arc, rounds=opts.seed_rounds,
                                      num_sites=opts.seed_sites)
        master.add_arcs(seed.arcs)
        master.add_sites(seed.sites)
    else:
        first = paths.best_reply(master.by_arc.T @ warm_start.red)
        master.add_arcs(np.concatenate([warm_start.arcs, first.arcs]))
        master.add_sites(warm_start.sites)
    k = game.num_ambushes
    if master.num_sites < k:                  # z is free: the master needs k rows to be bounded
        master.add_sites(np.flatnonzero(~master.site_mask)[:k - master.num_sites])


def _report_round(round_: int, master: RestrictedMaster, solution: MasterSolution,
                  bounds: tuple[float, float], overloaded: int,
                  progress: ProgressCallback | None) -> None:
    """One round in the debug log and, if asked, as progress (value bounds, master size)."""
    lower, upper = bounds
    _LOG.debug('round %d: master %.9g (%d arcs, %d sites, %d simplex its, %.3f s), '
               'bounds [%.9g, %.9g], %d overloaded sites', round_, solution.objective,
               master.num_arcs, master.num_sites, solution.simplex_iterations,
               solution.seconds, lower, upper, overloaded)
    if progress is not None:
        progress(Progress(SOLVER_ROUND, round_, float(upper), float(lower),
                          f'{master.num_arcs} arcs, {master.num_sites} site rows in the master'))


def _remaining(deadline: float | None) -> float | None:
    """Seconds left before ``deadline`` (None: no deadline)."""
    if deadline is None:
        return None
    return max(0.0, deadline - time.perf_counter())
