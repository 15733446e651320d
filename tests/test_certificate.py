"""The certificate bounds the value for any strategies, and closes only at an optimum."""
import numpy as np
import pytest

from ambush_planner import certify, network_game, solve_lp
from ambush_planner.certificate import blue_best_reply_value, red_best_reply_value

from .games import fig1_graph


def test_suboptimal_strategies_give_an_open_gap():
    game = network_game(fig1_graph(), 1, 7)
    optimum = solve_lp(game)
    # BLUE always takes 1-2-5-7; RED uniform on every vertex.
    labels = game.vertex_labels
    path = {(1, 2), (2, 5), (5, 7)}
    flow = np.array([1.0 if (labels[u], labels[v]) in path else 0.0
                     for u, v in zip(game.tails, game.heads)])
    red = np.full(game.num_sites, 1 / game.num_sites)
    cert = certify(game, flow, red)
    assert cert.upper == pytest.approx(1.0)
    assert cert.lower == pytest.approx(2 / 7)
    assert cert.lower <= optimum.value <= cert.upper
    assert not cert.closes()


def test_k_largest_loads():
    game = network_game(fig1_graph(), 1, 7, num_ambushes=2)
    flow = solve_lp(network_game(fig1_graph(), 1, 7)).flow
    assert red_best_reply_value(game, flow) == pytest.approx(1.0)


def test_infeasible_red_is_projected_before_bounding():
    game = network_game(fig1_graph(), 1, 7)
    red = np.zeros(game.num_sites)
    red[list(game.vertex_labels).index(5)] = 3.0            # not a probability
    red[list(game.vertex_labels).index(6)] = 3.0
    assert blue_best_reply_value(game, red) == pytest.approx(0.5)
