"""A basic optimal BLUE distribution: same value as the one-shot LP, the certificate closes, and
no more routes than the sites tight at it plus one (a vertex of the optimal face).

Instances: grid games (node rule), the product path on rasterized random 5 x 3 m maps with
sites every R / 6 under the segment rule (uniform, near-uniform rewards, k = 3: the hard
regime's kind) and a small district, and a network where RED's optimum is one site but every
optimal BLUE strategy needs three routes.
"""
import networkx as nx
import numpy as np
import pytest

from ambush_planner import network_game, solve_lp
from ambush_planner.environments import district, random_environment, rasterize, reward_blocks
from ambush_planner.fast import solve_fast
from ambush_planner.fast.sparse import sparsify, tight_sites
from ambush_planner.sampled import SampledGameSettings
from ambush_planner.sampled.planner import build

from ..fast_games import grid_game

RADIUS = 0.8


def assert_basic_optimum(result, reference):
    assert result.certificate.closes(), result.certificate
    assert result.value == pytest.approx(reference.value, rel=1e-7, abs=1e-9)
    assert result.routes.probabilities.sum() == pytest.approx(1.0, abs=1e-9)
    stats = result.stats
    assert stats['routes'] == len(result.routes) <= stats['routes_before']
    assert stats['red_support'] == np.count_nonzero(result.red > 1e-9)


def check(game, result, reference):
    assert_basic_optimum(result, reference)
    assert len(result.routes) <= tight_sites(game, result.flow) + 1
    assert result.stats['tight_sites'] == tight_sites(game, result.flow)


def test_one_ambush_site_but_three_routes():
    # s -> a -> {b1, b2, b3} -> t: every route crosses a (reward 1), each b_i (reward 2.5)
    # only its own. The value is 1, RED's only optimum is a, and BLUE must keep every
    # b_i's probability at most 0.4: three routes, one more than RED's support plus one.
    graph = nx.DiGraph([('s', 'a'), ('a', 'b1'), ('a', 'b2'), ('a', 'b3'),
                        ('b1', 't'), ('b2', 't'), ('b3', 't')])
    game = network_game(graph, 's', 't', rewards={'a': 1.0, 'b1': 2.5, 'b2': 2.5, 'b3': 2.5})
    result = solve_fast(game)
    check(game, result, solve_lp(game))
    assert result.value == pytest.approx(1.0, abs=1e-12)
    assert result.stats['red_support'] == 1 and len(result.routes) == 3
    assert result.routes.probabilities.max() <= 0.4 + 1e-9


@pytest.mark.parametrize('cells,sites,rewards,k', [
    (30, 30, 'uniform', 1), (30, 100, 'uniform', 1), (30, 20, 'random', 3), (60, 40, 'random', 2)])
def test_grid_games(cells, sites, rewards, k):
    game = grid_game(cells, sites, rewards=rewards, num_ambushes=k, seed=cells + k)
    reference = solve_lp(game)
    check(game, solve_fast(game), reference)
    # The LP's own answer, sparsified: same value, never more routes.
    sparse = sparsify(game, reference)
    check(game, sparse, reference)
    assert len(sparse.routes) <= len(reference.routes)


def sampled(seed: int, *, k: int = 1, near_uniform: bool = False, divisor: float = 6.0):
    rng = np.random.default_rng(seed)
    env = random_environment(rng, 5.0, 3.0, num_holes=int(rng.integers(2, 4)),
                             size_range=(0.3, 0.7))
    grid, start, goal = rasterize(env, 0.025)
    settings = SampledGameSettings(ambush_radius=RADIUS, num_ambushes=k,
                                   graph_spacing=RADIUS / divisor,
                                   ambush_spacing=RADIUS / divisor, capture='segment')
    layer = reward_blocks(rng, 5.0, 3.0) if near_uniform else None
    return build(grid, settings, start=start, goal=goal, rewards=layer).game


@pytest.mark.parametrize('seed,k,near_uniform,divisor', [
    (1, 1, False, 4), (2, 1, False, 6), (3, 1, True, 6), (4, 3, False, 6), (5, 3, True, 4)])
def test_sampled_segment_rule_games(seed, k, near_uniform, divisor):
    game = sampled(seed, k=k, near_uniform=near_uniform, divisor=divisor)
    assert game.num_sites > 100
    result = solve_fast(game)
    check(game, result, solve_lp(game))


def test_small_district():
    rng = np.random.default_rng(7)
    grid, start, goal = district(rng, side=200.0, resolution=1.0)
    settings = SampledGameSettings(ambush_radius=10.0, graph_spacing=3.0, ambush_spacing=4.0)
    game = build(grid, settings, start=start, goal=goal).game
    result = solve_fast(game)
    check(game, result, solve_lp(game))


def test_no_time_left_keeps_the_decomposition():
    game = grid_game(30, 100)
    reference = solve_lp(game)
    assert len(reference.routes) > 3
    kept = sparsify(game, reference, time_limit=0.0)
    assert kept.routes is reference.routes and kept.stats['routes'] == len(reference.routes)
    assert kept.certificate == reference.certificate
