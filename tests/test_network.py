"""The discrete game of Section II on networkx graphs."""
from fractions import Fraction

import math

import networkx as nx
import numpy as np
import pytest

from ambush_planner import InvalidGameError, NoPathError, network_game, solve
from ambush_planner.network import read_node_link

from .games import fig1_graph


@pytest.mark.parametrize('method', ['lp', 'uniform', 'auto'])
def test_fig1_value_one_half_and_red_on_5_and_6(method):
    game = network_game(fig1_graph(), 1, 7)
    result = solve(game, method=method)
    assert Fraction(result.value).limit_denominator(1000) == Fraction(1, 2)
    assert result.value == pytest.approx(0.5, abs=1e-12)
    red = dict(zip(game.vertex_labels, result.red))
    assert red[5] == pytest.approx(0.5, abs=1e-12)
    assert red[6] == pytest.approx(0.5, abs=1e-12)
    assert sum(red[v] for v in (1, 2, 3, 4, 7)) == pytest.approx(0.0, abs=1e-12)
    assert result.certificate.closes()


def test_fig1_exact_value_from_the_min_cut():
    result = solve(network_game(fig1_graph(), 1, 7), method='uniform')
    assert result.exact_value == Fraction(1, 2)
    assert result.kappa == 2


def test_default_rewards_are_one_inside_and_zero_at_terminals():
    game = network_game(fig1_graph(), 1, 7)
    rewards = dict(zip(game.vertex_labels, game.site_rewards))
    assert rewards == {1: 0.0, 2: 1.0, 3: 1.0, 4: 1.0, 5: 1.0, 6: 1.0, 7: 0.0}


def test_rewards_from_node_attribute_and_mapping():
    g = fig1_graph()
    nx.set_node_attributes(g, {5: 3.0}, 'reward')
    game = network_game(g, 1, 7)
    assert dict(zip(game.vertex_labels, game.site_rewards))[5] == 3.0
    game = network_game(g, 1, 7, rewards={5: 0.5, 6: 0.5})
    rewards = dict(zip(game.vertex_labels, game.site_rewards))
    assert rewards[5] == 0.5 and rewards[2] == 1.0


def test_undirected_graph_means_both_directions():
    g = nx.Graph([(0, 1), (1, 2)])
    game = network_game(g, 0, 2)
    arcs = set(zip(game.tails.tolist(), game.heads.tolist()))
    assert arcs == {(0, 1), (1, 0), (1, 2), (2, 1)}


@pytest.mark.parametrize('kwargs, error, words', [
    (dict(source=9, sink=7), InvalidGameError, 'source'),
    (dict(source=1, sink=9), InvalidGameError, 'sink'),
    (dict(source=1, sink=1), InvalidGameError, 'differ'),
    (dict(source=7, sink=1), NoPathError, 'no path'),
    (dict(source=1, sink=7, rewards={3: -1.0}), InvalidGameError, '>= 0'),
    (dict(source=1, sink=7, rewards={3: math.nan}), InvalidGameError, 'finite'),
    (dict(source=1, sink=7, rewards={3: 'x'}), InvalidGameError, 'not a number'),
    (dict(source=1, sink=7, num_ambushes=0), InvalidGameError, 'num_ambushes'),
    (dict(source=1, sink=7, num_ambushes=99), InvalidGameError, 'exceeds'),
])
def test_bad_input_is_a_clear_error(kwargs, error, words):
    with pytest.raises(error, match=words):
        network_game(fig1_graph(), **kwargs)


def test_read_node_link_accepts_edges_and_links(tmp_path):
    import json
    g = fig1_graph()
    for key in ('edges', 'links'):
        path = tmp_path / f'{key}.json'
        path.write_text(json.dumps(nx.node_link_data(g, edges=key)))
        assert sorted(read_node_link(path).edges) == sorted(g.edges)


def test_read_node_link_rejects_garbage(tmp_path):
    path = tmp_path / 'bad.json'
    path.write_text('{"nodes": 3')
    with pytest.raises(InvalidGameError, match='not valid JSON'):
        read_node_link(path)
    with pytest.raises(InvalidGameError, match='cannot read'):
        read_node_link(tmp_path / 'missing.json')


def test_three_paths_in_parallel_give_one_third():
    g = nx.DiGraph([(0, a) for a in (1, 2, 3)] + [(a, 4) for a in (1, 2, 3)])
    result = solve(network_game(g, 0, 4), method='lp')
    assert result.value == pytest.approx(1 / 3, abs=1e-12)
    assert np.allclose(sorted(r.probability for r in result.routes), [1 / 3] * 3)
