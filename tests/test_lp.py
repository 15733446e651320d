"""The one-shot LP (5) and its k-ambush form, against exact values and an independent oracle."""
from fractions import Fraction

import networkx as nx
import numpy as np
import pytest

from ambush_planner import SolverError, network_game, solve_lp
from ambush_planner.uniform import min_vertex_cut

from .games import fig1_graph, path_matrix_game_value, random_graph


@pytest.mark.parametrize('directed', [True, False])
def test_uniform_rewards_value_is_one_over_kappa_on_random_graphs(directed):
    rng = np.random.default_rng(20261214 + directed)
    for _ in range(60):
        graph, s, t = random_graph(rng, directed)
        game = network_game(graph, s, t)
        kappa = nx.node_connectivity(graph, s, t)
        assert min_vertex_cut(game).kappa == kappa
        result = solve_lp(game)
        assert abs(result.value - 1 / kappa) <= 1e-9
        assert Fraction(result.value).limit_denominator(100) == Fraction(1, kappa)
        assert result.certificate.gap <= 1e-7
        assert result.certificate.lower <= result.value + 1e-9 <= result.certificate.upper + 2e-9


@pytest.mark.parametrize('k', [1, 2, 3])
def test_random_rewards_match_the_path_matrix_game(k):
    rng = np.random.default_rng(7 * k)
    for _ in range(25):
        graph, s, t = random_graph(rng, directed=bool(rng.integers(2)))
        rewards = {v: float(rng.uniform(0.1, 2.0)) for v in graph.nodes}
        rewards[s] = rewards[t] = 0.0
        if k > graph.number_of_nodes():
            continue
        result = solve_lp(network_game(graph, s, t, rewards=rewards, num_ambushes=k))
        oracle = path_matrix_game_value(graph, s, t, rewards, k)
        assert result.value == pytest.approx(oracle, abs=1e-7)
        assert result.certificate.gap <= 1e-7
        assert result.red.sum() == pytest.approx(k, abs=1e-9)
        assert result.red.max() <= 1 + 1e-9


def test_k_ambushes_on_fig1():
    # Two teams: RED takes both 5 and 6 and catches BLUE surely.
    result = solve_lp(network_game(fig1_graph(), 1, 7, num_ambushes=2))
    assert result.value == pytest.approx(1.0, abs=1e-12)
    assert result.certificate.closes()


def test_sink_reward_is_paid_by_every_path():
    g = fig1_graph()
    result = solve_lp(network_game(g, 1, 7, rewards={7: 0.25}))
    # RED can sit at the sink (0.25 surely) or at the cut {5, 6} (1/2): it takes the cut.
    assert result.value == pytest.approx(0.5, abs=1e-9)
    result = solve_lp(network_game(g, 1, 7, rewards={7: 0.75}))
    assert result.value == pytest.approx(0.75, abs=1e-9)


def test_flow_is_a_unit_flow_and_red_sums_to_one():
    game = network_game(fig1_graph(), 1, 7)
    result = solve_lp(game)
    residual = game.flow_matrix() @ result.flow - game.supply()
    assert np.abs(residual).max() <= 1e-12
    assert result.flow.min() >= 0
    assert result.red.sum() == pytest.approx(1.0, abs=1e-12)


def test_direct_edge_gives_value_zero():
    g = nx.DiGraph([(0, 1), (1, 2), (0, 2)])
    result = solve_lp(network_game(g, 0, 2))
    assert result.value == pytest.approx(0.0, abs=1e-12)
    assert result.certificate.closes()


def test_unknown_highs_method_is_a_solver_error():
    with pytest.raises((SolverError, ValueError)):
        solve_lp(network_game(fig1_graph(), 1, 7), method='no-such-method')
