"""Property tests of the core (hypothesis): random games never crash the solvers, and every
answer is a valid pair of strategies whose certificate closes."""
from __future__ import annotations

import networkx as nx
import numpy as np
from hypothesis import HealthCheck, assume, event, given, settings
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


# --- maps and polygon environments -----------------------------------------------------------
MAP_PROPERTY = settings(max_examples=60, deadline=None, derandomize=True,
                        suppress_health_check=[HealthCheck.too_slow])


def check_plan(plan) -> None:
    check_result(plan.game, plan.result)
    probabilities = np.array([r.probability for r in plan.routes])
    assert abs(probabilities.sum() - 1) <= 1e-9 and probabilities.min() >= 0
    assert plan.guaranteed_value >= 0


@st.composite
def occupancy_grids(draw):
    from ambush_planner.occupancy import OccupancyGrid
    height, width = draw(st.integers(8, 30)), draw(st.integers(8, 30))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    data = np.where(rng.random((height, width)) < draw(st.floats(0, 0.4)), 100, 0)
    data[rng.random((height, width)) < 0.05] = -1
    grid = OccupancyGrid(data=data.astype(np.int8), resolution=draw(st.sampled_from([0.1, 0.5, 1.0])))
    x1, y1 = width * grid.resolution, height * grid.resolution
    point = st.tuples(st.floats(-0.1 * x1, 1.1 * x1), st.floats(-0.1 * y1, 1.1 * y1))
    return grid, draw(point), draw(point)


@MAP_PROPERTY
@given(occupancy_grids(), st.floats(0.3, 3.0), st.sampled_from(['grid', 'prm', 'rrg']),
       st.integers(1, 2), st.booleans())
def test_random_occupancy_grids_plan_or_refuse_clearly(case, radius_cells, graph, k, robust):
    from ambush_planner.sampled import SampledGameSettings, plan
    grid, start, goal = case
    settings_ = SampledGameSettings(ambush_radius=radius_cells * grid.resolution * 3,
                                    graph_type=graph, num_samples=150, num_ambushes=k,
                                    robust=robust, seed=1)
    try:
        result = plan(grid, settings_, start=start, goal=goal)
    except AmbushPlannerError:
        event('refused')
        return
    event('planned')
    check_plan(result)


# The polygon defaults (gap sites, offset vertices, site rounds) but at most 4 site rounds, and
# R >= 0.6 (l_R <= 5 on these 10 x 6 m maps): at R = 0.4 (l_R = 8, eight offset curves per
# obstacle) or with all 16 rounds one plan can take tens of seconds (README, Limitations).
@settings(max_examples=10, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 2**32 - 1), st.floats(0.6, 2.0), st.integers(0, 4))
def test_random_polygon_environments_never_crash(seed, radius, holes):
    from ambush_planner.continuous_game import solve_continuous
    from ambush_planner.environments import random_environment
    from ambush_planner.sampled import SampledGameSettings, plan
    env = random_environment(np.random.default_rng(seed), num_holes=holes)
    continuous = solve_continuous(env, radius, routes=False)
    assert continuous.l_R >= 1 and continuous.separation_ok
    try:
        result = plan(env, SampledGameSettings(ambush_radius=radius, graph_spacing=radius,
                                               site_rounds=4, seed=seed))
    except AmbushPlannerError:
        event('refused')
        return
    event('planned')
    check_plan(result)
    assert result.guaranteed_value >= float(continuous.value) - 1e-9
    # Gap sites (on by default here): RED holds the cut's C_ik, so the LP value is not below.
    assert result.value >= float(continuous.value) - 1e-9
