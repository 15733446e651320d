"""Theorem II.3: min vertex cut, disjoint paths and the equidistributed strategies."""
from fractions import Fraction

import networkx as nx
import numpy as np
import pytest

from ambush_planner import InvalidGameError, network_game, solve_lp, solve_uniform
from ambush_planner.uniform import min_vertex_cut, uniform_reward

from .games import fig1_graph, random_graph


def test_cut_and_paths_on_random_graphs():
    rng = np.random.default_rng(3)
    for _ in range(80):
        graph, s, t = random_graph(rng, directed=bool(rng.integers(2)))
        game = network_game(graph, s, t)
        cut = min_vertex_cut(game)
        kappa = nx.node_connectivity(graph, s, t)
        assert cut.kappa == kappa == len(cut.cut)
        # Removing the cut disconnects s from t.
        labels = [game.vertex_labels[i] for i in cut.cut]
        rest = graph.copy()
        rest.remove_nodes_from(labels)
        assert not nx.has_path(rest, s, t)
        result = solve_uniform(game)
        assert result.exact_value == Fraction(1, kappa)
        assert len(result.routes) == kappa
        inner = [set(r.vertices[1:-1].tolist()) for r in result.routes]
        assert sum(map(len, inner)) == len(set().union(*inner))     # vertex-disjoint
        assert all(r.probability == pytest.approx(1 / kappa) for r in result.routes)
        assert result.certificate.gap <= 1e-12


def test_k_ambushes_up_to_kappa_are_exact():
    g = nx.DiGraph([(0, a) for a in (1, 2, 3)] + [(a, 4) for a in (1, 2, 3)])
    for k in (1, 2, 3):
        game = network_game(g, 0, 4, num_ambushes=k)
        exact = solve_uniform(game)
        assert exact.exact_value == Fraction(k, 3)
        assert solve_lp(game).value == pytest.approx(k / 3, abs=1e-9)


def test_more_ambushes_than_kappa_is_refused():
    with pytest.raises(InvalidGameError, match='kappa'):
        solve_uniform(network_game(fig1_graph(), 1, 7, num_ambushes=3))


def test_scaled_uniform_reward():
    rewards = {v: 2.5 for v in range(2, 7)}
    result = solve_uniform(network_game(fig1_graph(), 1, 7, rewards=rewards))
    assert result.exact_value == Fraction(5, 4)


def test_non_uniform_rewards_are_not_for_the_uniform_solver():
    game = network_game(fig1_graph(), 1, 7, rewards={3: 2.0})
    assert uniform_reward(game) is None
    with pytest.raises(InvalidGameError):
        solve_uniform(game)
    assert uniform_reward(network_game(fig1_graph(), 1, 7, rewards={7: 1.0})) is None


def test_adjacent_source_and_sink_value_zero():
    g = nx.Graph([(0, 1), (1, 2), (0, 2)])
    result = solve_uniform(network_game(g, 0, 2))
    assert result.exact_value == 0
    assert result.kappa is None
    assert [r.vertices.tolist() for r in result.routes] == [[0, 2]]
