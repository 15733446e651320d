"""Property tests of the core (hypothesis): random games never crash the solvers, and every
answer is a valid pair of strategies whose certificate closes."""
from __future__ import annotations

import networkx as nx
import numpy as np
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from ambush_planner import AmbushPlannerError, network_game, solve
from ambush_planner.game import AmbushGame

PROPERTY = settings(max_examples=150, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow])


def check_result(game: AmbushGame, result) -> None:
    """The invariants every solve must satisfy."""
    probabilities = result.routes.probabilities
    assert probabilities.min() >= 0
    assert abs(probabilities.sum() - 1) <= 1e-9
    for route in result.routes:
        assert route.vertices[0] == game.source and route.vertices[-1] == game.sink
        assert np.array_equal(game.tails[route.arcs], route.vertices[:-1])
        assert np.array_equal(game.heads[route.arcs], route.vertices[1:])
        assert len(set(route.vertices.tolist())) == len(route.vertices)
    top = game.num_ambushes * (game.site_rewards.max() if game.num_sites else 0.0)
    assert -1e-9 <= result.value <= top + 1e-9
    assert result.red.min() >= 0 and result.red.max() <= 1 + 1e-9
    assert result.red.sum() <= game.num_ambushes + 1e-9
    assert result.certificate.gap <= 1e-7
    assert result.certificate.lower - 1e-7 <= result.value <= result.certificate.upper + 1e-7


@st.composite
def network_games(draw) -> AmbushGame:
    n = draw(st.integers(2, 9))
    directed = draw(st.booleans())
    edges = draw(st.lists(st.tuples(st.integers(0, n - 1), st.integers(0, n - 1)),
                          min_size=1, max_size=3 * n))
    graph = (nx.DiGraph if directed else nx.Graph)()
    graph.add_nodes_from(range(n))
    graph.add_edges_from((u, v) for u, v in edges if u != v)
    s, t = 0, n - 1
    assume(nx.has_path(graph, s, t))
    uniform = draw(st.booleans())
    rewards = None if uniform else {
        v: draw(st.floats(0, 5, allow_nan=False)) for v in graph.nodes}
    k = draw(st.integers(1, 3))
    assume(k <= n)
    return network_game(graph, s, t, rewards=rewards, num_ambushes=k)


@PROPERTY
@given(network_games(), st.sampled_from(['auto', 'lp']))
def test_random_network_games_solve_to_certified_strategies(game, method):
    try:
        result = solve(game, method=method)
    except AmbushPlannerError as exc:       # a clear error is acceptable, a crash is not
        raise AssertionError(f'valid game refused: {exc}') from exc
    check_result(game, result)


@PROPERTY
@given(network_games())
def test_methods_agree_on_the_value(game):
    assert abs(solve(game, 'auto').value - solve(game, 'lp').value) <= 1e-7
