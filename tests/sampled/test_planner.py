"""``plan`` end to end: polygon maps and occupancy grids, values against 1/l_R, routes in free
space, settings validation and every documented error."""
from __future__ import annotations

import dataclasses
import math
import time
from importlib.resources import files

import numpy as np
import pytest

from ambush_planner.continuous.cut import ambush_cut
from ambush_planner.environments import block_city, corridor, random_environment
from ambush_planner.errors import (GoalOccupiedError, GoalOutsideMapError, InvalidSettingsError,
                                   NoPathError, SolverTimeout, StartOccupiedError,
                                   StartOutsideMapError)
from ambush_planner.occupancy import OccupancyGrid
from ambush_planner.sampled import SampledGameSettings, plan
from ambush_planner.sampled.planner import build, finish_plan, prefer_lower_guarantee
from ambush_planner.solvers import solve

from ..ros.maps import GOAL, START, corridor_map

DEMO = files('ambush_planner') / 'data' / 'demo_city.yaml'
SMALL = {'grid': dict(graph_spacing=0.4), 'prm': dict(num_samples=250),
         'rrg': dict(num_samples=400)}


def open_grid(width=40, height=30, resolution=0.25) -> np.ndarray:
    return np.zeros((height, width), dtype=np.int8)


@pytest.mark.parametrize('graph_type', sorted(SMALL))
@pytest.mark.parametrize('seed', [0, 1])
def test_guaranteed_value_never_below_the_continuous_value(graph_type, seed):
    env = random_environment(np.random.default_rng(seed), num_holes=3)
    radius = 0.8
    truth = 1 / ambush_cut(env, radius).l_R
    # No site rounds (they only add sites; tests/sampled/test_rounds.py has them): PRM*'s long
    # edges with the offset vertices make each round's LP slow.
    result = plan(env, SampledGameSettings(ambush_radius=radius, graph_type=graph_type,
                                           seed=seed, site_rounds=0, exact_routes=False,
                                           **SMALL[graph_type]))
    assert result.guaranteed_value >= truth - 1e-9
    assert result.lp_value >= truth - 1e-9          # gap sites: never below 1/l_R
    assert result.guarantee.attained <= result.guaranteed_value
    assert result.certificate.closes()
    assert sum(p for p, _ in result.routes) == pytest.approx(1.0)


@pytest.mark.parametrize('seed', [0, 2])
def test_robust_plans_value_bounds_every_continuous_ambush(seed):
    env = random_environment(np.random.default_rng(seed), num_holes=3)
    radius = 0.8
    truth = 1 / ambush_cut(env, radius).l_R
    lattice = dict(gap_sites=False, offset_vertices=False, site_rounds=0, exact_routes=False)
    plain = plan(env, SampledGameSettings(ambush_radius=radius, graph_spacing=0.4, **lattice))
    robust = plan(env, SampledGameSettings(ambush_radius=radius, graph_spacing=0.4, robust=True,
                                           **lattice))
    # No ambush point anywhere beats the robust LP value (for k = 1): the evaluator's sound
    # upper bound on every point's take stays below it ...
    assert robust.guarantee.attained <= robust.guaranteed_value <= robust.lp_value + 1e-9
    assert robust.value >= truth - 1e-9
    # ... and robust routes are no easier to ambush than plain ones (on the same graph).
    assert robust.guarantee.attained <= plain.guarantee.attained + 1e-9
    # With the polygon defaults (offsets, gap sites, site rounds) robust still bounds.
    default = plan(env, SampledGameSettings(ambush_radius=radius, graph_spacing=0.4, robust=True,
                                            exact_routes=False))
    assert default.guarantee.attained <= default.guaranteed_value <= default.lp_value + 1e-9
    with pytest.raises(InvalidSettingsError, match='lattice'):
        SampledGameSettings(ambush_radius=1.0, robust=True, ambush_sampling='random')


def test_corridor_reaches_one_over_l_r_with_routes_2r_apart():
    env = corridor(10.0, 6.0)
    result = plan(env, SampledGameSettings(ambush_radius=0.8))
    l_r = ambush_cut(env, 0.8).l_R
    assert l_r == 4
    assert result.value == pytest.approx(1 / l_r)
    assert result.guaranteed_value == pytest.approx(1 / l_r, abs=1e-3)
    # Routes run from the source segment (x = 0) to the sink segment (x = 10).
    for _, points in result.routes:
        assert points[0, 0] == pytest.approx(0.0) and points[-1, 0] == pytest.approx(10.0)
    assert result.num_ambush_sites == result.game.num_sites > 0
    assert result.red and all(0 < s.probability <= 1 for s in result.red)
    assert sum(s.probability for s in result.red) == pytest.approx(1.0)


def test_demo_city_routes_stay_in_inflated_free_space_and_join_start_to_goal():
    grid = OccupancyGrid.from_yaml(DEMO)
    settings = SampledGameSettings(ambush_radius=4.0, vehicle_radius=0.5, seed=0)
    start, goal = (3.0, 20.0), (57.0, 20.0)
    result = plan(grid, settings, start=start, goal=goal)
    free = grid.free_mask(settings.occupied_threshold, settings.unknown_is_occupied, 0.5)
    probabilities = [p for p, _ in result.routes]
    assert probabilities == sorted(probabilities, reverse=True)
    assert sum(probabilities) == pytest.approx(1.0)
    for _, points in result.routes:
        assert np.allclose(points[0], start) and np.allclose(points[-1], goal)
        t = np.linspace(0, 1, 50)
        dense = (points[:-1, None, :] + t[None, :, None] * (points[1:] - points[:-1])[:, None, :])
        rows, cols = grid.world_to_cell(dense[..., 0].ravel(), dense[..., 1].ravel())
        assert free[rows, cols].all()
    # Three streets 14 m apart (more than 2R): three well-separated routes, and no point
    # within R of two, so the value against an ambush anywhere is exactly 1/3.
    assert result.value == pytest.approx(1 / 3, abs=1e-6)
    assert result.guarantee.attained == pytest.approx(1 / 3, abs=1e-12)
    assert result.frame_id == 'map'
    # The safe zones: no site with a reward within 2R of the depot or the bank.
    for centre in (start, goal):
        assert np.hypot(*(result.game.site_xy - centre).T).min() \
            > 2 * 4.0 - result.settings.site_margin_m
    drawn = result.sample(np.random.default_rng(0))
    assert any(drawn is route for route in result.routes)


def test_num_ambushes_and_reward_layer_scale_the_value():
    env = corridor(8.0, 4.0)
    base = plan(env, SampledGameSettings(ambush_radius=0.8, graph_spacing=0.4))
    two = plan(env, SampledGameSettings(ambush_radius=0.8, graph_spacing=0.4, num_ambushes=2))
    assert two.value >= base.value and two.guaranteed_value >= two.value - 1e-9
    assert sum(s.probability for s in two.red) == pytest.approx(2.0)
    half = OccupancyGrid(np.full((20, 40), 50, dtype=np.int8), 0.25, (-1.0, -0.5, 0.0))
    scaled = plan(env, SampledGameSettings(ambush_radius=0.8, graph_spacing=0.4), rewards=half)
    assert scaled.value == pytest.approx(base.value / 2)
    assert all(s.reward == pytest.approx(0.5) for s in scaled.red)


def test_grid_with_start_and_goal_and_node_rule():
    """Value 1/2 under both capture rules: the wall (x 4.5-5.5 m, y 1.25-6.25 m) leaves two
    passages 1.25 m wide and 5 m > 2R apart. One disc of R = 1 m at a passage's middle covers
    its whole width, so RED's even split over the two passages catches every route with 1/2;
    no disc meets both passages, so BLUE's even split holds every ambush to 1/2."""
    data = open_grid()
    data[5:25, 18:22] = 100                    # a wall in the middle, open above and below
    grid = OccupancyGrid(data, 0.25, (0.0, 0.0, 0.0), frame_id='odom')
    for rule in ('segment', 'nodes'):
        result = plan(grid, SampledGameSettings(ambush_radius=1.0, capture=rule, safe_radius=1.5,
                                                exact_routes=False),       # the LP's rules
                      start=(1.0, 3.75), goal=(9.0, 3.75))
        assert result.frame_id == 'odom'
        assert result.value == pytest.approx(0.5, abs=1e-9) and result.certificate.closes()
        assert result.lp_value == pytest.approx(0.5, abs=1e-9)
        assert result.num_vertices == result.graph.num_vertices > 0
        assert result.num_edges == result.graph.num_edges


@pytest.mark.parametrize('start, goal, error', [
    ((-1.0, 3.0), (9.0, 3.0), StartOutsideMapError),
    ((1.0, 3.0), (9.0, 30.0), GoalOutsideMapError),
    ((5.0, 3.0), (9.0, 3.0), StartOccupiedError),
    ((1.0, 3.0), (5.0, 6.0), GoalOccupiedError),
    ((1.0, 3.0), (9.0, 3.0), NoPathError),
])
def test_errors_for_bad_start_and_goal(start, goal, error):
    data = open_grid()
    data[:, 18:22] = 100                       # a wall across the whole map
    grid = OccupancyGrid(data, 0.25)
    with pytest.raises(error):
        plan(grid, SampledGameSettings(ambush_radius=0.6), start=start, goal=goal)


def test_unknown_cells_block_unless_configured():
    data = open_grid()
    data[:, 18:22] = -1
    grid = OccupancyGrid(data, 0.25)
    with pytest.raises(NoPathError, match='different parts'):
        plan(grid, SampledGameSettings(ambush_radius=0.6), start=(1, 3), goal=(9, 3))
    result = plan(grid, SampledGameSettings(ambush_radius=1.0, unknown_is_occupied=False),
                  start=(1, 3), goal=(9, 3))
    assert result.value > 0


def test_grid_needs_start_and_goal_and_time_limit_is_passed_on():
    grid = OccupancyGrid(open_grid(), 0.25)
    with pytest.raises(InvalidSettingsError, match='start and goal'):
        plan(grid, SampledGameSettings(ambush_radius=0.6))
    with pytest.raises(SolverTimeout):
        plan(corridor(), SampledGameSettings(ambush_radius=1.0, graph_spacing=0.3,
                                             exact_routes=False), time_limit=1e-4)


def test_a_plan_the_time_limit_stops_hands_out_the_best_routes_with_their_guarantee():
    # Sites every R / 10 on a 0.25 m grid: the first solve needs far more than 0.5 s.
    grid = corridor_map()
    settings = SampledGameSettings(ambush_radius=1.0, graph_spacing=0.25, ambush_spacing=0.1,
                                   capture='nodes', seed=0, exact_routes=False)
    stopped = plan(grid, settings, start=START, goal=GOAL, time_limit=0.5)
    assert stopped.stopped_after >= 1 and not stopped.certificate.closes()
    assert not stopped.smoothed and stopped.site_rounds == 0
    # The value users read is the routes' guarantee, sound as for any plan.
    assert stopped.value == stopped.guarantee.value >= stopped.guarantee.attained
    assert stopped.value >= stopped.lp_value - 1e-9 >= stopped.certificate.lower - 1e-9
    # Stopped after the same rounds without a clock (replay), the plan is the same.
    again = plan(grid, settings, start=START, goal=GOAL, time_limit=None,
                 stop_after=stopped.stopped_after)
    assert again.stopped_after == stopped.stopped_after and again.value == stopped.value
    assert [r.probability for r in again.routes] == [r.probability for r in stopped.routes]
    assert all(np.array_equal(a.points, b.points) for a, b in zip(again.routes, stopped.routes))


@pytest.mark.parametrize('kwargs, match', [
    (dict(ambush_radius=0.0), 'ambush_radius'),
    (dict(ambush_radius=-1.0), 'ambush_radius'),
    (dict(ambush_radius=math.nan), 'ambush_radius'),
    (dict(ambush_radius=math.inf), 'ambush_radius'),
    (dict(ambush_radius='a'), 'ambush_radius'),
    (dict(ambush_radius=1.0, num_ambushes=0), 'num_ambushes'),
    (dict(ambush_radius=1.0, graph_type='voronoi'), 'graph_type'),
    (dict(ambush_radius=1.0, capture='edges'), 'capture'),
    (dict(ambush_radius=1.0, ambush_sampling='halton'), 'ambush_sampling'),
    (dict(ambush_radius=1.0, graph_spacing=0.0), 'graph_spacing'),
    (dict(ambush_radius=1.0, safe_radius=-0.1), 'safe_radius'),
    (dict(ambush_radius=1.0, vehicle_radius=math.nan), 'vehicle_radius'),
    (dict(ambush_radius=1.0, occupied_threshold=101), 'occupied_threshold'),
    (dict(ambush_radius=1.0, num_samples=1), 'num_samples'),
    (dict(ambush_radius=1.0, seed=-1), 'seed'),
    (dict(ambush_radius=1.0, unknown_is_occupied=1), 'unknown_is_occupied'),
    (dict(ambush_radius=1.0, gap_sites='yes'), 'gap_sites'),
    (dict(ambush_radius=1.0, offset_vertices=1), 'offset_vertices'),
    (dict(ambush_radius=1.0, offset_spacing=0.0), 'offset_spacing'),
    (dict(ambush_radius=1.0, site_rounds=-1), 'site_rounds'),
    (dict(ambush_radius=1.0, site_rounds=1.5), 'site_rounds'),
    (dict(ambush_radius=1.0, max_length_ratio=0.5), 'max_length_ratio'),
    (dict(ambush_radius=1.0, max_length_ratio=math.inf), 'max_length_ratio'),
    (dict(ambush_radius=1.0, max_length_ratio='long'), 'max_length_ratio'),
])
def test_settings_are_validated(kwargs, match):
    with pytest.raises(InvalidSettingsError, match=match):
        SampledGameSettings(**kwargs)


def test_settings_defaults_derive_from_the_radius():
    s = SampledGameSettings(ambush_radius=3.0)
    assert s.graph_spacing_m == 1.0 and s.ambush_spacing_m == 1.0 and s.rrg_step_m == 3.0
    assert s.safe_radius_m(at_pose=True) == 6.0 and s.safe_radius_m(at_pose=False) == 0.0
    assert SampledGameSettings(ambush_radius=3.0, safe_radius=1.0).safe_radius_m(True) == 1.0
    # Gap sites, offsets and site rounds: on for polygon maps, off for grids, unless set.
    assert s.offset_spacing_m == 0.75 and s.reach_m == 3.0
    assert s.gap_sites_on(True) and not s.gap_sites_on(False)
    assert s.offset_vertices_on(True) and not s.offset_vertices_on(False)
    assert s.site_rounds_for(True) == 16 and s.site_rounds_for(False) == 0
    off = SampledGameSettings(ambush_radius=3.0, gap_sites=False, offset_vertices=True,
                              site_rounds=2)
    assert not off.gap_sites_on(True) and off.offset_vertices_on(False)
    assert off.site_rounds_for(False) == 2


def test_random_sites_and_seeded_plans_are_reproducible():
    env = corridor(6.0, 3.0)
    settings = SampledGameSettings(ambush_radius=0.7, graph_type='prm', num_samples=150,
                                   ambush_sampling='random', seed=4, exact_routes=False)
    a, b = plan(env, settings), plan(env, settings)
    assert (a.value, a.lp_value, a.guaranteed_value) == (b.value, b.lp_value, b.guaranteed_value)
    assert np.array_equal(a.game.site_xy, b.game.site_xy)
    assert a.red == b.red and np.array_equal(a.result.flow, b.result.flow)
    assert len(a.routes) == len(b.routes)
    for (pa, xa), (pb, xb) in zip(a.routes, b.routes):
        assert pa == pb and np.array_equal(xa, xb)
    other = plan(env, dataclasses.replace(settings, seed=5))
    assert not np.array_equal(other.game.site_xy, a.game.site_xy)      # the seed is used


def test_no_rewarded_site_gives_value_zero_and_keeps_k_sites():
    grid = OccupancyGrid(open_grid(20, 20), 0.25)
    result = plan(grid, SampledGameSettings(ambush_radius=1.0, safe_radius=20.0, num_ambushes=2),
                  start=(1, 1), goal=(4, 4))
    assert result.value == 0.0 and result.guaranteed_value == 0.0
    assert result.num_ambush_sites == 2 and all(s.reward == 0 for s in result.red)
    assert np.allclose(result.routes[0].points[[0, -1]], [(1, 1), (4, 4)])


def test_build_then_solve_elsewhere_equals_plan():
    from ambush_planner.sampled import build, finish_plan
    from ambush_planner.solvers import solve
    env = corridor(6.0, 3.0)
    settings = SampledGameSettings(ambush_radius=0.7, graph_spacing=0.35, site_rounds=0,
                                   exact_routes=False)
    built = build(env, settings)
    assert built.game.num_arcs == built.game_graph.num_arcs and built.build_seconds >= 0
    split = finish_plan(built, solve(built.game, 'lp'))
    assert split.lp_value == pytest.approx(plan(env, settings, method='lp').lp_value)
    assert split.guaranteed_value >= 1 / ambush_cut(env, 0.7).l_R - 1e-9


@pytest.mark.parametrize('exact', [True, False])
def test_a_200_by_200_cell_map_with_r_10_cells_plans_end_to_end(exact):
    """The large-map timing case of docs/sampled.md (benchmarks/sampled_large_map.py): by
    default the routes between poses, proven by RED's chain; with the LP, robust."""
    grid, start, goal = block_city(200, 200)
    radius = 10 * grid.resolution
    settings = SampledGameSettings(ambush_radius=radius, seed=0, exact_routes=exact)
    result = plan(grid, settings, start=start, goal=goal)
    assert result.num_vertices > 1000 and result.certificate.gap <= 1e-7
    assert result.guarantee.attained <= result.value
    if exact:
        assert result.proven_optimal and result.result is None
        assert result.value == pytest.approx(result.certificate.lower, abs=1e-9)
    else:
        # robust on grids: no ambush point anywhere beats the LP value
        assert result.settings.robust and result.value <= result.lp_value + 1e-9
    free = grid.free_mask(65, True, 0.0)
    for _, points in result.routes:
        assert np.allclose(points[0], start) and np.allclose(points[-1], goal)
        t = np.linspace(0, 1, 20)
        dense = points[:-1, None, :] + t[None, :, None] * (points[1:] - points[:-1])[:, None, :]
        rows, cols = grid.world_to_cell(dense[..., 0].ravel(), dense[..., 1].ravel())
        assert free[rows, cols].all()


def test_smoothing_stops_at_the_time_limit_and_a_replay_smooths_as_many_routes():
    # The LP's routes are smoothed most probable first, none begun past the time limit; the
    # plan says how many were, and a replay (no clock) smooths exactly as many.
    grid = corridor_map()
    settings = SampledGameSettings(ambush_radius=1.0, seed=0, exact_routes=False)
    built = build(grid, settings, start=START, goal=GOAL)
    solved = solve(built.game)                   # as plan() solves it
    assert len(solved.routes) >= 2
    full = finish_plan(built, solved, compare=False)
    graph = finish_plan(built, solved, compare=False, smooth=False)
    assert full.smoothed and full.smoothed_routes is None
    assert not np.array_equal(full.routes[0].points, graph.routes[0].points)
    late = finish_plan(built, solved, compare=False, deadline=time.perf_counter())
    assert late.smoothed_routes == 0 and not late.smoothed
    assert all(np.array_equal(a.points, b.points) for a, b in zip(late.routes, graph.routes))
    one = finish_plan(built, solved, compare=False, smoothed_routes=1)
    assert one.smoothed and one.smoothed_routes == 1
    assert np.array_equal(one.routes[0].points, full.routes[0].points)
    assert all(np.array_equal(a.points, b.points) for a, b in zip(one.routes[1:], graph.routes[1:]))
    # plan() replays a plan cut after one route the same way, and says so.
    again = plan(grid, settings, start=START, goal=GOAL, time_limit=None, smoothed_routes=1)
    expected = prefer_lower_guarantee(built, one)
    assert again.smoothed_routes == 1 and again.value == expected.value
    assert all(np.array_equal(a.points, b.points) for a, b in zip(again.routes, expected.routes))
