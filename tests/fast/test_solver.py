"""The fast solver returns the one-shot LP's optimum with a closed certificate.

Values are compared with :func:`solve_lp` (the reference) on random networks, vertex games with
uniform rewards (Theorem II.3), grid games with lattice sites (k = 1..3, random rewards), cold
and warm-started after a corridor is closed, and the shipped city map built through the product
path. No timing assertions.
"""
import dataclasses

import numpy as np
import pytest
import scipy.sparse as sp

from ambush_planner import (
    AmbushGame,
    InvalidGameError,
    NoPathError,
    SolverError,
    SolverTimeout,
    network_game,
    solve,
    solve_lp,
    solve_uniform,
)
from ambush_planner.certificate import red_best_reply_value
from ambush_planner.demo_map import demo_map
from ambush_planner.fast import FastOptions, WarmStart, solve_fast
from ambush_planner.fast import master as master_module
from ambush_planner.fast.master import (
    DEVEX_BELOW,
    DEVEX_ROW_SHARE,
    PRICING_CHOOSE,
    PRICING_DEVEX,
    RestrictedMaster,
)
from ambush_planner.fast.oracles import ShortestPaths
from ambush_planner.progress import FALLBACK
from ambush_planner.sampled import SampledGameSettings
from ambush_planner.sampled.planner import build
from ambush_planner.solvers import METHODS

from ..fast_games import HOLES, grid_game
from ..games import fig1_graph, random_graph


def assert_same_optimum(fast, reference):
    assert fast.certificate.closes(), fast.certificate
    assert fast.value == pytest.approx(reference.value, rel=1e-7, abs=1e-9)
    assert fast.red.sum() <= fast.num_ambushes + 1e-9
    assert fast.red.max(initial=0.0) <= 1 + 1e-9
    assert fast.routes.probabilities.sum() == pytest.approx(1.0, abs=1e-9)


@pytest.mark.parametrize('k', [1, 2, 3])
def test_random_networks_with_random_rewards(k):
    rng = np.random.default_rng(800 + k)
    for _ in range(20):
        graph, s, t = random_graph(rng, directed=bool(rng.integers(2)))
        if k > graph.number_of_nodes():
            continue
        rewards = {v: float(rng.uniform(0.1, 2.0)) for v in graph.nodes}
        rewards[s] = rewards[t] = 0.0
        game = network_game(graph, s, t, rewards=rewards, num_ambushes=k)
        result = solve_fast(game)
        assert result.method == 'fast'
        assert_same_optimum(result, solve_lp(game))


def test_vertex_games_with_uniform_rewards_match_theorem_II_3():
    rng = np.random.default_rng(88)
    for _ in range(20):
        graph, s, t = random_graph(rng, directed=False)
        game = network_game(graph, s, t)
        exact = solve_uniform(game)
        result = solve_fast(game)
        assert result.certificate.closes()
        assert result.value == pytest.approx(float(exact.exact_value), abs=1e-9)


def test_fig1_network():
    result = solve_fast(network_game(fig1_graph(), 1, 7))
    assert result.value == pytest.approx(0.5, abs=1e-12)
    assert result.certificate.closes()


@pytest.mark.parametrize('cells,sites,rewards,k', [
    (30, 30, 'uniform', 1), (30, 30, 'random', 2), (30, 20, 'random', 3),
    (60, 40, 'uniform', 1), (60, 40, 'random', 1), (60, 40, 'random', 2)])
def test_grid_games_match_the_reference(cells, sites, rewards, k):
    game = grid_game(cells, sites, rewards=rewards, num_ambushes=k, seed=cells + k)
    result = solve_fast(game)
    assert result.method == 'fast' and 'fallback' not in result.stats
    assert_same_optimum(result, solve_lp(game))


def test_corner_to_corner_with_a_smaller_radius():
    game = grid_game(40, 30, radius=0.7, rewards='random', start=(0.5, 0.5), goal=(9.5, 9.5))
    assert_same_optimum(solve_fast(game), solve_lp(game))


@pytest.mark.parametrize('k', [1, 2])
def test_the_shipped_city_map_through_the_product_path(k):
    # The benchmark's 50k-vertex CIT instance, coarsened: the demo map, depot to bank, R = 4 m.
    grid, meta = demo_map()
    settings = SampledGameSettings(ambush_radius=meta['ambush_radius'], num_ambushes=k,
                                   graph_type='grid', graph_spacing=0.8, ambush_spacing=1.5,
                                   capture='nodes')
    game = build(grid, settings, start=tuple(meta['start']), goal=tuple(meta['goal'])).game
    assert game.num_vertices > 1000 and game.num_sites > 300
    result = solve_fast(game)
    assert result.method == 'fast'
    assert_same_optimum(result, solve_lp(game))


def test_warm_start_after_closing_a_corridor():
    before = grid_game(60, 40, rewards='random', seed=3)
    old = solve_fast(before)
    # Close the passage between the second hole and the top wall.
    after = grid_game(60, 40, rewards='random', seed=3, holes=HOLES + ((6.5, 7.5, 7.5, 10.0),))
    assert after.num_vertices < before.num_vertices
    hints = WarmStart.from_previous(after, before, old)
    assert hints.arcs.size and hints.sites.size
    warm = solve_fast(after, warm_start=hints)
    assert warm.stats['start'] == 'warm'
    assert_same_optimum(warm, solve_lp(after))


def test_warm_start_on_the_same_game_and_without_coordinates():
    game = grid_game(30, 30, rewards='random', seed=5)
    first = solve_fast(game)
    again = solve_fast(game, warm_start=WarmStart.from_result(game, first))
    assert again.value == pytest.approx(first.value, abs=1e-9)
    bare = dataclasses.replace(game, vertex_xy=None, site_xy=None)
    mapped = WarmStart.from_previous(bare, bare, first)       # same sizes: mapped by index
    assert solve_fast(bare, warm_start=mapped).value == pytest.approx(first.value, abs=1e-9)


def test_warm_start_in_the_hard_regime_needs_no_fallback():
    # Sites every R / 13: RED's optimum spreads over ~40 sites and a cold start needs more than
    # 60 rounds (it falls back to the one-shot LP). Started from that optimum, generation alone
    # certifies the same value.
    game = grid_game(30, 100)
    reference = solve_lp(game)
    assert np.count_nonzero(reference.red > 1e-9) > 20
    warm = solve_fast(game, warm_start=WarmStart.from_result(game, reference))
    assert warm.method == 'fast' and 'fallback' not in warm.stats
    assert_same_optimum(warm, reference)


def test_warm_start_is_checked_against_the_game():
    small = grid_game(30, 30)
    hints = WarmStart.from_result(small, solve_fast(small))
    with pytest.raises(InvalidGameError, match='warm start was made for'):
        solve_fast(grid_game(40, 30), warm_start=hints)
    other = dataclasses.replace(grid_game(40, 30), vertex_xy=None, site_xy=None)
    with pytest.raises(InvalidGameError, match='cannot map a warm start'):
        WarmStart.from_previous(other, dataclasses.replace(small, vertex_xy=None),
                                solve_fast(small))


def test_parallel_arcs_and_self_loops():
    # 0 -> {1, 2} -> 3, arc 0->1 doubled (the cheap copy must be chosen), a loop at 1.
    tails = np.array([0, 0, 0, 1, 2, 1])
    heads = np.array([1, 1, 2, 3, 3, 1])
    capture = sp.csr_matrix(np.array([[1.0, 0.0, 0.0, 0.0, 0.0, 1.0],    # site 0: copy A, loop
                                      [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]]))  # site 1: 0 -> 2
    game = AmbushGame(num_vertices=4, tails=tails, heads=heads, source=0, sink=3,
                      capture=capture)
    result = solve_fast(game)
    assert result.value == pytest.approx(0.0, abs=1e-12)      # copy B of 0->1 is free
    assert_same_optimum(result, solve_lp(game))


def test_master_prices_short_re_solves_with_devex():
    game = grid_game(30, 30)
    master = RestrictedMaster(game, tolerance=1e-10)
    master.add_arcs(ShortestPaths(game).best_reply(np.zeros(game.num_arcs)).arcs)
    master.add_sites(np.arange(game.num_sites))

    def pricing() -> int:
        return master._highs.getOptionValue('simplex_dual_edge_weight_strategy')[1]

    first = master.solve()                       # one path: a short solve
    assert pricing() == PRICING_CHOOSE and first.simplex_iterations < DEVEX_BELOW
    master.solve()
    assert pricing() == PRICING_DEVEX
    master.add_arcs(np.arange(game.num_arcs))
    long = max(DEVEX_BELOW, DEVEX_ROW_SHARE * master._num_rows)
    assert master.solve().simplex_iterations >= long             # the whole graph: a long one
    whole = master.solve()
    assert pricing() == PRICING_CHOOSE
    master.reset_basis()
    assert master.solve().objective == pytest.approx(whole.objective, abs=1e-12)
    assert pricing() == PRICING_CHOOSE           # a solve from scratch is never short


@pytest.mark.parametrize('k', [1, 2])
def test_a_large_seed_is_presolved_on_its_first_solve_only(monkeypatch, k):
    # Every master counts as large here; the optimum and the certificate must not change.
    monkeypatch.setattr(master_module, 'PRESOLVE_ABOVE', 0)
    presolve: list[str] = []
    solve_master = RestrictedMaster.solve

    def recorded(self, time_limit=None):
        solution = solve_master(self, time_limit)
        presolve.append(self._highs.getOptionValue('presolve')[1])
        return solution

    monkeypatch.setattr(RestrictedMaster, 'solve', recorded)
    game = grid_game(60, 40, rewards='random', num_ambushes=k, seed=60 + k)
    result = solve_fast(game)
    assert result.method == 'fast' and 'fallback' not in result.stats
    assert_same_optimum(result, solve_lp(game))
    assert len(presolve) > 1 and presolve[0] == 'on' and set(presolve[1:]) == {'off'}


def test_a_time_limit_hands_back_the_best_flow_found_and_stop_after_repeats_it():
    # Sites every R / 13: a cold solve converges after about 2 s of rounds on an idle core
    # (more than 60: by default it would fall back to the one-shot LP there, which an idle
    # core reaches within 0.5 s). With no cap on the rounds, a 0.5 s limit stops it in its
    # rounds on any machine; it hands back the best flow its finished rounds found, certified
    # as a bracket.
    uncapped = FastOptions(max_rounds=1_000_000)
    game = grid_game(30, 100)
    optimum = solve_lp(game).value
    with pytest.raises(SolverTimeout, match='time limit of 0.5 s') as stopped:
        solve_fast(game, time_limit=0.5, options=uncapped)
    best = stopped.value.best
    rounds = best.stats['stopped_after']
    assert rounds >= 1 and not best.certificate.closes()
    assert best.certificate.lower <= optimum + 1e-9 <= best.certificate.upper + 2e-9
    # Its value is what RED gets against its routes on every site, above the optimum.
    assert best.value == pytest.approx(red_best_reply_value(game, best.flow), abs=1e-9)
    assert best.value >= optimum - 1e-9
    assert best.routes.probabilities.sum() == pytest.approx(1.0, abs=1e-9)
    # The same number of rounds, without a clock, gives the same answer.
    with pytest.raises(SolverTimeout, match=f'after {rounds} rounds') as again:
        solve_fast(game, options=dataclasses.replace(uncapped, stop_after=rounds))
    repeat = again.value.best
    assert np.array_equal(repeat.flow, best.flow) and np.array_equal(repeat.red, best.red)
    assert repeat.value == best.value
    # Before any round ends there is nothing to hand back.
    with pytest.raises(SolverTimeout) as nothing:
        solve_fast(game, time_limit=1e-9, options=uncapped)
    assert nothing.value.best is None
    with pytest.raises(InvalidGameError, match='stop_after'):
        FastOptions(stop_after=0)


def test_fallback_and_its_absence():
    game = grid_game(30, 30, rewards='random', seed=9)
    reference = solve_lp(game)
    capped = FastOptions(max_rounds=1, seed_rounds=1, seed_sites=1)
    reports = []
    result = solve_fast(game, options=capped, time_limit=600.0, progress=reports.append)
    assert result.method.startswith('fast->lp')
    assert 'no convergence' in result.stats['fallback']
    # The fallback is reported before the LP runs (it reports nothing until it ends).
    assert [r.stage for r in reports][-1] == FALLBACK
    assert 'no convergence' in reports[-1].detail and 'at most' in reports[-1].detail
    assert_same_optimum(result, reference)
    with pytest.raises(SolverError, match='could not finish'):
        solve_fast(game, options=dataclasses.replace(capped, fallback=False))


def test_errors():
    with pytest.raises(SolverTimeout):
        solve_fast(grid_game(30, 30), time_limit=0.0)
    tails, heads = np.array([0, 2]), np.array([1, 3])
    game = AmbushGame(num_vertices=4, tails=tails, heads=heads, source=0, sink=3,
                      capture=sp.csr_matrix(np.ones((1, 2))))
    with pytest.raises(NoPathError):
        solve_fast(game)
    for bad in ({'seed_rounds': 0}, {'max_rounds': True}, {'gap': 1e-3}):
        with pytest.raises(InvalidGameError):
            FastOptions(**bad)


def test_front_end_dispatch():
    assert 'fast' in METHODS
    game = grid_game(30, 30, rewards='random', seed=2)
    assert solve(game, 'fast').method == 'fast'
    assert solve(game).method == 'fast'                         # auto: not a uniform vertex game
    assert solve(network_game(fig1_graph(), 1, 7)).method == 'uniform'
    assert solve(game, 'lp').method.startswith('lp')
