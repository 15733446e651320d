"""Property tests of the core (hypothesis): random games never crash the solvers, and every
answer is a valid pair of strategies whose certificate closes.

The generators draw valid problems by construction (every network has an s-t path, every grid
a corridor joining start and goal), so nearly every example reaches the solvers; defects are
drawn on purpose and must be refused with their own error and message."""
from __future__ import annotations

import dataclasses

import networkx as nx
import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from ambush_planner import AmbushPlannerError, network_game, solve
from ambush_planner.errors import (GoalOccupiedError, GoalOutsideMapError, NoPathError,
                                   StartOccupiedError, StartOutsideMapError)
from ambush_planner.game import AmbushGame

PROPERTY = settings(max_examples=150, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow])


def check_result(game: AmbushGame, result, value_bounded: bool = True) -> None:
    """The invariants every solve must satisfy. ``value_bounded``: the value is at most k times
    the largest reward, true when a path meets each site at most once (networks); a sampled
    graph's path may enter a reach zone twice, and the LP counts every entry."""
    probabilities = result.routes.probabilities
    assert probabilities.min() >= 0
    assert abs(probabilities.sum() - 1) <= 1e-9
    for route in result.routes:
        assert route.vertices[0] == game.source and route.vertices[-1] == game.sink
        assert np.array_equal(game.tails[route.arcs], route.vertices[:-1])
        assert np.array_equal(game.heads[route.arcs], route.vertices[1:])
        assert len(set(route.vertices.tolist())) == len(route.vertices)
    top = game.num_ambushes * (game.site_rewards.max() if game.num_sites else 0.0)
    assert -1e-9 <= result.value
    if value_bounded:
        assert result.value <= top + 1e-9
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
    # An s-t path through some of the other vertices, so that every drawn game is playable.
    inner = draw(st.lists(st.integers(1, n - 2), unique=True, max_size=n - 2)) if n > 2 else []
    nx.add_path(graph, [s, *inner, t])
    uniform = draw(st.booleans())
    rewards = None if uniform else {
        v: draw(st.floats(0, 5, allow_nan=False)) for v in graph.nodes}
    k = draw(st.integers(1, min(3, n)))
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
    if plan.result is not None:                   # None: the exact routes, no LP solved
        check_result(plan.game, plan.result, value_bounded=False)
    probabilities = np.array([r.probability for r in plan.routes])
    assert abs(probabilities.sum() - 1) <= 1e-9 and probabilities.min() >= 0
    # An ambush anywhere catches a route at most once: at most k times the reward (1 here).
    assert 0 <= plan.guaranteed_value <= plan.settings.num_ambushes + 1e-9


@st.composite
def occupancy_grids(draw):
    """A random grid with start and goal in free cells joined by a carved corridor wide enough
    for any grid spacing drawn below (<= 3 cells): a valid planning problem by construction."""
    from ambush_planner.occupancy import OccupancyGrid
    height, width = draw(st.integers(12, 30)), draw(st.integers(12, 30))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    data = np.where(rng.random((height, width)) < draw(st.floats(0, 0.4)), 100, 0)
    data[rng.random((height, width)) < 0.05] = -1
    resolution = draw(st.sampled_from([0.1, 0.5, 1.0]))
    (r0, c0), (r1, c1) = ((int(rng.integers(3, height - 3)), int(rng.integers(3, width - 3)))
                          for _ in range(2))
    half = CORRIDOR_HALF_WIDTH
    data[min(r0, r1) - half:max(r0, r1) + half + 1, c0 - half:c0 + half + 1] = 0
    data[r1 - half:r1 + half + 1, min(c0, c1) - half:max(c0, c1) + half + 1] = 0
    grid = OccupancyGrid(data=data.astype(np.int8), resolution=resolution)
    centre = lambda r, c: ((c + 0.5) * resolution, (r + 0.5) * resolution)  # noqa: E731
    return grid, centre(r0, c0), centre(r1, c1)


#: The corridor between start and goal is 2 * 3 + 1 = 7 cells wide: a grid of spacing <= 3
#: cells (R / 3 with R <= 9 cells) always has a row of vertices and edges inside it.
CORRIDOR_HALF_WIDTH = 3


@MAP_PROPERTY
@given(occupancy_grids(), st.floats(0.3, 3.0), st.sampled_from(['grid', 'prm', 'rrg']),
       st.integers(1, 2), st.booleans())
def test_random_occupancy_grids_plan(case, radius_cells, graph, k, robust):
    from ambush_planner.sampled import SampledGameSettings, plan
    grid, start, goal = case
    settings_ = SampledGameSettings(ambush_radius=radius_cells * grid.resolution * 3,
                                    graph_type=graph, num_samples=150, num_ambushes=k,
                                    robust=robust, seed=1)
    try:
        # No time limit: the property is validity, and a loaded machine must not turn it into
        # a timeout.
        result = plan(grid, settings_, start=start, goal=goal, time_limit=None)
    except NoPathError as exc:
        # PRM*/RRG with 150 samples may miss the corridor; the grid never does (see above).
        assert graph != 'grid' and 'graph' in str(exc), exc
        event('sampled graph missed the corridor')
        return
    event('planned')
    check_plan(result)


@MAP_PROPERTY
@given(occupancy_grids(), st.sampled_from(['start', 'goal']), st.sampled_from(['outside', 'occupied']))
def test_bad_terminals_are_refused_with_their_reason(case, role, defect):
    from ambush_planner.sampled import SampledGameSettings, plan
    grid, start, goal = case
    x1, y1 = grid.width * grid.resolution, grid.height * grid.resolution
    if defect == 'outside':
        bad, error, words = (x1 + 1.0, y1 / 2), {'start': StartOutsideMapError,
                                                 'goal': GoalOutsideMapError}[role], 'outside the map'
    else:
        data = grid.data.copy()
        data[0, 0] = 100                       # a corner cell the corridor never reaches
        grid = dataclasses.replace(grid, data=data)
        bad, error, words = ((0.5 * grid.resolution, 0.5 * grid.resolution),
                             {'start': StartOccupiedError, 'goal': GoalOccupiedError}[role],
                             'in an obstacle')
    terminals = {'start': bad if role == 'start' else start, 'goal': bad if role == 'goal' else goal}
    with pytest.raises(error, match=words):
        plan(grid, SampledGameSettings(ambush_radius=grid.resolution * 3, seed=1), **terminals)


# The polygon defaults (gap sites, offset vertices, site rounds) but at most 4 site rounds, and
# R >= 0.6 (l_R <= 5 on these 10 x 6 m maps): at R = 0.4 (l_R = 8, eight offset curves per
# obstacle) or with all 16 rounds one plan can take tens of seconds (README, Limitations).
@settings(max_examples=10, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 2**32 - 1), st.floats(0.6, 2.0), st.integers(0, 4))
def test_random_polygon_environments_never_crash(seed, radius, holes):
    from ambush_planner.continuous.game import solve_continuous
    from ambush_planner.environments import random_environment
    from ambush_planner.sampled import SampledGameSettings, plan
    env = random_environment(np.random.default_rng(seed), num_holes=holes)
    continuous = solve_continuous(env, radius, routes=False)
    assert continuous.l_R >= 1 and continuous.separation_ok
    try:
        result = plan(env, SampledGameSettings(ambush_radius=radius, graph_spacing=radius,
                                               site_rounds=4, seed=seed))
    except NoPathError as exc:
        # A coarse grid (spacing R) may miss a passage the continuous game uses.
        assert 'graph' in str(exc), exc
        event('graph misses a passage')
        return
    event('planned')
    check_plan(result)
    assert result.guaranteed_value >= float(continuous.value) - 1e-9
    if result.proven_optimal:                     # the exact routes: 1/l_R exactly
        assert result.value == pytest.approx(float(continuous.value), abs=1e-9)
    else:   # Gap sites (on by default here): RED holds the cut's C_ik, so the LP is not below.
        assert result.lp_value >= float(continuous.value) - 1e-9
