"""Flow decomposition and drawing realized paths."""
import subprocess
import sys

import numpy as np
import pytest
from scipy.stats import chisquare

from ambush_planner import decompose_flow, network_game, solve_lp

from .games import random_graph


def test_decomposition_reproduces_the_flow_on_random_games():
    rng = np.random.default_rng(11)
    for _ in range(40):
        graph, s, t = random_graph(rng, directed=False)
        rewards = {v: float(rng.uniform(0.1, 1)) for v in graph.nodes}
        game = network_game(graph, s, t, rewards=rewards)
        result = solve_lp(game)
        probabilities = result.routes.probabilities
        assert probabilities.sum() == pytest.approx(1.0, abs=1e-12)
        assert probabilities.min() > 0
        assert np.allclose(result.routes.arc_marginals(game.num_arcs), result.flow, atol=1e-12)
        for route in result.routes:
            assert route.vertices[0] == s and route.vertices[-1] == t
            assert len(set(route.vertices.tolist())) == len(route.vertices)    # simple
            assert np.array_equal(game.tails[route.arcs], route.vertices[:-1])
            assert np.array_equal(game.heads[route.arcs], route.vertices[1:])


def test_cycles_are_removed():
    # 0 -> 1 -> 3 with a cycle 1 -> 2 -> 1 carrying extra flow.
    tails = np.array([0, 1, 1, 2])
    heads = np.array([1, 3, 2, 1])
    flow = np.array([1.0, 1.0, 0.4, 0.4])
    routes = decompose_flow(4, tails, heads, 0, 3, flow)
    assert [r.vertices.tolist() for r in routes] == [[0, 1, 3]]
    assert routes.arc_marginals(4).tolist() == [1.0, 1.0, 0.0, 0.0]


def test_two_paths_split_by_their_flow():
    tails = np.array([0, 0, 1, 2])
    heads = np.array([1, 2, 3, 3])
    routes = decompose_flow(4, tails, heads, 0, 3, np.array([0.7, 0.3, 0.7, 0.3]))
    assert [(r.vertices.tolist(), round(r.probability, 12)) for r in routes] == [
        ([0, 1, 3], 0.7), ([0, 2, 3], 0.3)]


def test_noise_below_tolerance_is_dropped_and_renormalised():
    tails = np.array([0, 0, 1, 2])
    heads = np.array([1, 2, 3, 3])
    routes = decompose_flow(4, tails, heads, 0, 3, np.array([1.0 + 1e-13, 1e-13, 1.0, 0.0]))
    assert len(routes) == 1 and routes[0].probability == 1.0


def test_seeded_sampling_matches_probabilities():
    tails = np.array([0, 0, 0, 1, 2, 3])
    heads = np.array([1, 2, 3, 4, 4, 4])
    p = np.array([0.5, 0.3, 0.2])
    routes = decompose_flow(5, tails, heads, 0, 4, np.r_[p, p])
    rng = np.random.default_rng(12345)
    draws = np.array([routes.sample_index(rng) for _ in range(3000)])
    counts = np.bincount(draws, minlength=3)
    assert chisquare(counts, 3000 * routes.probabilities).pvalue > 1e-3
    again = np.random.default_rng(12345)
    assert [routes.sample_index(again) for _ in range(50)] == draws[:50].tolist()


#: Draws in another process: a process that seeded its draws (a fixed seed anywhere, even a
#: module-level generator seeded once) repeats the same sequence in every run; OS entropy does not.
DRAWS_IN_A_FRESH_PROCESS = """
import numpy as np
from ambush_planner import decompose_flow
routes = decompose_flow(4, np.array([0, 0, 1, 2]), np.array([1, 2, 3, 3]), 0, 3,
                        np.array([0.5, 0.5, 0.5, 0.5]))
print(''.join(str(routes.sample_index()) for _ in range(64)))
"""


def test_unseeded_sampling_draws_from_os_entropy():
    # Two routes of probability 1/2: 64 draws per process. Two processes agree on all 64 with
    # probability 2^-64 under OS entropy, and always when the draws are seeded.
    runs = [subprocess.run([sys.executable, '-c', DRAWS_IN_A_FRESH_PROCESS], check=True,
                           capture_output=True, text=True).stdout.strip() for _ in range(2)]
    assert all(len(r) == 64 and set(r) <= {'0', '1'} for r in runs)
    assert runs[0] != runs[1]

def test_with_point_count_keeps_the_curve_and_reaches_the_count():
    from ambush_planner.routes import equal_point_counts, with_point_count
    from shapely.geometry import LineString
    route = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 1.0]])
    padded = with_point_count(route, 9)
    assert len(padded) == 9
    assert np.array_equal(padded[[0, -1]], route[[0, -1]])
    # The same curve: every original vertex is kept, every added point lies on a segment,
    # in order (arc length grows), and the length is unchanged.
    assert all(any(np.allclose(v, p) for p in padded) for v in route)
    line = LineString(route)
    along = [line.project(LineString([p, p]).centroid) for p in padded]
    assert all(line.distance(LineString([p, p]).centroid) < 1e-12 for p in padded)
    assert along == sorted(along)
    assert LineString(padded).length == pytest.approx(line.length, abs=1e-12)
    # The 3 m segment gets three times the points of the 1 m one (6 added: 4.5 and 1.5 -> 5, 1);
    # y = 0 on the first segment: its two ends and its 5 added points.
    assert sum(1 for p in padded if p[1] == 0.0) == 2 + 5
    assert np.array_equal(with_point_count(route, 2), route)          # never fewer points
    assert [len(p) for p in equal_point_counts([route, route[:2], padded])] == [9, 9, 9]
    # With a spacing: enough points for the longest (4 m) about 0.5 m apart, for every route.
    dense = equal_point_counts([route, route[:2]], spacing=0.5)
    assert [len(p) for p in dense] == [9, 9]
    assert max(np.hypot(*np.diff(p, axis=0).T).max() for p in dense) <= 0.5 + 1e-12
