"""The continuous game's routes handed out on polygon maps (exactly 1/l_R against an ambush
anywhere, measured by the exposure evaluator, with RED's cut as the proof) and between poses
on grids (1/n, with RED's blocking chain of n discs as the proof)."""
from __future__ import annotations

import dataclasses
import sys
import time
from fractions import Fraction

import numpy as np
import pytest
from shapely.geometry import LineString

from ambush_planner.continuous.cut import ambush_cut
from ambush_planner.continuous.separation import check_routes
from ambush_planner.environments import corridor, random_environment, rasterize
from ambush_planner.occupancy import OccupancyGrid
from ambush_planner.sampled import SafeZone, SampledGameSettings, build, finish_plan, plan
from ambush_planner.sampled import exact as exact_module
from ambush_planner.sampled.exact import StepBudget, exact_routes
from ambush_planner.sampled.planner import MeasuredRoutes, PlannedRoute, plan_built, prefer_exact
from ambush_planner.errors import SolverTimeout
from ambush_planner.solvers import solve
from ambush_planner.sampled.sites import RewardField
from ambush_planner.sampled.smoothing import turn_angles
from ambush_planner.sampled.world import make_world

from ..ros.maps import GOAL, OPTIMUM, RADIUS, START, corridor_map


@pytest.mark.parametrize('seed, radius', [(3, 0.5), (4, 0.8), (4, 1.2)])
def test_polygon_defaults_hand_out_l_r_routes_at_exactly_one_over_l_r(seed, radius):
    env = random_environment(np.random.default_rng([2024, seed]))
    l_r = ambush_cut(env, radius).l_R
    result = plan(env, SampledGameSettings(ambush_radius=radius, seed=0))
    assert result.exact is not None and result.proven_optimal and result.site_rounds == 0
    assert [r.probability for r in result.routes] == [1 / l_r] * l_r
    # The evaluator, which knows nothing of the cut, measures exactly 1/l_R.
    assert result.value == pytest.approx(1 / l_r, abs=1e-9)
    assert result.guarantee.attained == pytest.approx(1 / l_r, abs=1e-12)
    assert len(result.red) == l_r and all(s.probability == 1 / l_r for s in result.red)
    lines = [LineString(r.points) for r in result.routes]
    assert check_routes(env, lines, radius).ok      # source to sink, pairwise > 2R apart


def test_k_ambushes_get_k_over_l_r_proven_up_to_l_r():
    env = corridor(10.0, 6.0)                      # l_R = ceil(6 / 1.6) = 4
    two = plan(env, SampledGameSettings(ambush_radius=0.8, num_ambushes=2))
    assert two.proven_optimal and two.value == pytest.approx(0.5, abs=1e-9)
    assert two.guarantee.attained == pytest.approx(0.5, abs=1e-12)
    assert sum(s.probability for s in two.red) == pytest.approx(2.0)
    # Five ambushes on four routes: each still takes 1/4 of one, but no cut proves 5/4 optimal.
    five = plan(env, SampledGameSettings(ambush_radius=0.8, num_ambushes=5, site_rounds=0))
    assert not five.proven_optimal and five.value <= 5 / 4 + 1e-9


@pytest.mark.parametrize('changes, ends', [
    (dict(exact_routes=False), {}),
    (dict(vehicle_radius=0.1), {}),
    (dict(max_length_ratio=1.2), {}),
    # No safe discs at the poses: no terminal discs for the routes to meet in.
    (dict(safe_radius=0.0), dict(start=(0.5, 3.0), goal=(9.5, 3.0))),
])
def test_the_lp_plans_where_the_exact_routes_do_not_apply(changes, ends):
    env = corridor(10.0, 6.0)
    result = plan(env, SampledGameSettings(ambush_radius=0.8, site_rounds=0, **changes), **ends)
    assert result.exact is None and not result.proven_optimal


def test_a_grid_of_more_than_max_grid_cells_is_planned_by_the_lp(monkeypatch):
    grid = rasterize(corridor(10.0, 6.0), 0.05).grid             # 200 x 120 cells
    ends = dict(start=(0.075, 3.0), goal=(9.925, 3.0))
    settings = SampledGameSettings(ambush_radius=1.2, site_rounds=0)
    monkeypatch.setattr(exact_module, 'MAX_GRID_CELLS', 200 * 120)
    assert plan(grid, settings, **ends).exact is not None
    monkeypatch.setattr(exact_module, 'MAX_GRID_CELLS', 200 * 120 - 1)
    assert plan(grid, settings, **ends).exact is None


def test_a_uniform_reward_below_one_scales_the_proof_and_no_lp_is_solved():
    env = corridor(10.0, 6.0)
    half = OccupancyGrid(np.full((24, 40), 50, dtype=np.int8), 0.25)      # alpha 0.5 all over
    settings = SampledGameSettings(ambush_radius=0.8, site_rounds=0)
    result = plan(env, settings, rewards=half)
    lp = plan(env, SampledGameSettings(ambush_radius=0.8, site_rounds=0, exact_routes=False),
              rewards=half)
    assert result.value <= lp.value + 1e-9
    assert result.value == pytest.approx(0.5 / 4, abs=1e-9)     # half of 1/l_R, by the routes
    # RED's cut, each point at reward 0.5 and ambushed with probability 1/4, takes 1/4 x 0.5
    # from any routes: the certificate closes at 1/8, so the routes are proven optimal.
    assert len(result.red) == 4 and all(s.reward == pytest.approx(0.5) for s in result.red)
    assert [s.probability for s in result.red] == pytest.approx([0.25] * 4)
    assert result.certificate.lower == pytest.approx(0.5 / 4) and result.certificate.closes()
    assert result.proven_optimal and result.result is None


def test_red_s_bound_with_unequal_rewards_weighs_each_point_by_its_reward():
    # Every route meets one of the points: RED ambushing point i with probability c / alpha_i
    # takes c from every route, c = k / sum(1 / alpha_i) while each probability stays <= 1.
    def routes(k, rewards):
        return exact_module.ExactRoutes(polylines=(), num_routes=3, value=Fraction(k, 3),
                                        red_points=np.zeros((len(rewards), 2)),
                                        red_rewards=np.array(rewards, dtype=float))
    two = routes(1, [0.5, 1.0, 1.0])
    assert two.lower_bound == pytest.approx(1 / (2 + 1 + 1))
    assert two.red_probabilities == pytest.approx([0.5, 0.25, 0.25])
    assert routes(1, [1.0, 1.0, 1.0]).lower_bound == 1 / 3
    # k = 3: each point ambushed for sure, the least reward caps it.
    assert routes(3, [0.5, 1.0, 1.0]).lower_bound == 0.5
    assert routes(1, [0.0, 1.0, 1.0]).lower_bound == 0.0 and routes(1, []).lower_bound == 0.0


@pytest.mark.parametrize('seed', [3, 4])
def test_smoothing_keeps_the_exact_routes_separated_and_only_softens_their_turns(seed):
    env = random_environment(np.random.default_rng([2024, seed]))
    rough_settings = SampledGameSettings(ambush_radius=0.8, smoothing=False)
    settings = SampledGameSettings(ambush_radius=0.8)
    world = make_world(env, settings)
    rough = exact_routes(world, rough_settings, RewardField(None))
    smooth = exact_routes(world, settings, RewardField(None))
    assert rough is not None and smooth is not None
    assert check_routes(env, [LineString(p) for p in smooth.polylines], 0.8).ok
    for r, s in zip(rough.polylines, smooth.polylines):
        assert np.allclose(s[[0, -1]], r[[0, -1]])
        assert turn_angles(s).max(initial=0) <= turn_angles(r).max(initial=0) + 1e-9
    assert sum(len(p) for p in smooth.polylines) < sum(len(p) for p in rough.polylines)


@pytest.mark.parametrize('radius, start, goal, discs', [
    # Start and goal 0.075 m off the end walls of a 10 x 6 m corridor, safe discs of 2R.
    # R = 0.5: around a safe disc a disc of R covers at most 60 degrees of the turn and the
    # free turn is 180 + 2 asin(0.075) = 188.6 degrees: 4 discs (across the corridor, 6).
    # R = 1.2: across the corridor ceil(6 / 2.4) = 3 (around the start, 4).
    (0.5, (0.075, 3.0), (9.925, 3.0), 4), (1.2, (0.075, 3.0), (9.925, 3.0), 3),
    # Start and goal inside the corridor, 2.5 m from its ends (their terminal discs slit to
    # the end walls). R = 0.8: across it ceil(6 / 1.6) = 4 discs between the safe discs
    # (around a safe disc, more than 6); four routes 2 m apart fit.
    (0.8, (2.5, 3.0), (7.5, 3.0), 4),
])
def test_grid_defaults_between_poses_meet_red_s_chain_with_no_lp(radius, start, goal, discs):
    grid = rasterize(corridor(10.0, 6.0), 0.05).grid
    settings = SampledGameSettings(ambush_radius=radius, seed=0)
    result = plan(grid, settings, start=start, goal=goal)
    assert result.exact is not None and result.proven_optimal and result.result is None
    assert [r.probability for r in result.routes] == [1 / discs] * discs
    assert result.value == pytest.approx(1 / discs, abs=1e-9)
    assert result.guarantee.attained == pytest.approx(1 / discs, abs=1e-12)
    assert result.certificate.lower == pytest.approx(1 / discs)
    assert len(result.red) == discs
    world = make_world(grid, settings)
    for route in result.routes:               # drivable on the grid, start to goal
        assert np.allclose(route.points[[0, -1]], [start, goal])
        assert world.space.segments_free(route.points[:-1], route.points[1:]).all()


def test_routes_measured_above_red_s_bound_may_be_handed_out_but_are_not_proven():
    env = corridor(10.0, 6.0)                      # l_R = 4
    settings = SampledGameSettings(ambush_radius=0.8, site_rounds=0)
    built = build(env, settings)
    exact = exact_routes(built.world, settings, built.rewards)
    assert exact is not None and exact.num_routes == len(exact.red_points) == 4
    assert exact.lower_bound == 0.25 and not exact.proven      # not measured yet
    lp = finish_plan(built, solve(built.game, 'lp'))
    # Pretend the evaluator measured the routes at 0.3, between RED's 1/4 and an LP plan's 0.4.
    measured = MeasuredRoutes([PlannedRoute(0.25, p) for p in exact.polylines],
                              dataclasses.replace(lp.guarantee, value=0.3), 0.0)
    handed = prefer_exact(dataclasses.replace(lp, guarantee=dataclasses.replace(
        lp.guarantee, value=0.4)), exact, measured)
    assert handed.exact is not None and handed.value == 0.3
    # Not proven, but RED's cut of four discs still bounds any routes at 1/4: it is RED's
    # strategy, and the certificate's lower bound.
    assert not handed.proven_optimal and len(handed.red) == 4
    assert [s.probability for s in handed.red] == [0.25] * 4
    assert handed.certificate.lower == 0.25 and handed.certificate.upper == 0.3


def test_a_plan_from_mid_route_has_no_exact_routes_between_poses():
    # The routes between poses need RED kept out of the disc of 2R around the start; a plan
    # from mid-route keeps RED off the driven path instead, so the LP plans it.
    grid = rasterize(corridor(10.0, 6.0), 0.05).grid
    settings = SampledGameSettings(ambush_radius=1.2, site_rounds=0)
    start, goal = (2.5, 3.0), (9.925, 3.0)
    assert plan(grid, settings, start=start, goal=goal).exact is not None
    driven = (SafeZone.along([(0.075, 3.0), start], 1.2),)
    assert plan(grid, settings, start=start, goal=goal, start_zones=driven).exact is None


def test_unproven_routes_between_poses_carry_red_s_best_chain_as_their_lower_bound():
    # The three-corridor map from its start: four routes at the optimum 1/4, whose proof (a
    # ring of four discs that only touch, tests/ros/maps.py) the chain search does not count;
    # the best chain it finds crosses the corridors, at most two discs each.
    settings = SampledGameSettings(ambush_radius=RADIUS, seed=0)
    result = plan(corridor_map(), settings, start=START, goal=GOAL)
    assert result.exact is not None and not result.proven_optimal
    assert result.value == pytest.approx(OPTIMUM, abs=1e-9) and len(result.routes) == 4
    n = len(result.red)
    assert 4 < n <= 6 and [s.probability for s in result.red] == pytest.approx([1 / n] * n)
    assert result.certificate.lower == pytest.approx(1 / n)
    assert result.certificate.upper == result.value


def test_a_step_budget_runs_its_first_step_then_what_its_deadline_or_count_allows():
    open_ended, late, counted = StepBudget(), StepBudget(deadline=0.0), StepBudget(steps=2)
    assert all(open_ended.take() for _ in range(5)) and open_ended.cut_after is None
    assert [late.take() for _ in range(3)] == [True, False, False] and late.cut_after == 1
    assert [counted.take() for _ in range(3)] == [True, True, False] and counted.cut_after == 2
    assert StepBudget(deadline=0.0, steps=3).take() and StepBudget(steps=0).take() is False


@pytest.mark.parametrize('steps, least, most', [(1, 0, 0), (2, 5, 6)])
def test_the_steps_of_routes_between_poses_give_routes_first_then_red_s_bound(
        steps, least, most):
    # The three-corridor map from its start (above): the first greedy run gives the four
    # routes at the optimum; the next step, the coarse chain search, RED's bound 1/n (its
    # chain crosses the corridors, at most two discs each), the n discs its strategy.
    settings = SampledGameSettings(ambush_radius=RADIUS, seed=0)
    built = build(corridor_map(), settings, start=START, goal=GOAL)
    budget = StepBudget(steps=steps)
    exact = exact_routes(built.world, settings, built.rewards, *built.terminals, budget=budget)
    assert exact is not None and exact.num_routes == 4 and budget.cut_after == steps
    assert least <= len(exact.red_points) <= most
    assert exact.lower_bound == (0 if least == 0 else pytest.approx(1 / len(exact.red_points)))


def test_routes_between_poses_that_use_up_the_time_limit_are_the_plan_and_replay_exactly():
    # A limit shorter than the first greedy run: no chain search, no time for the LP. The
    # four routes are the plan alone, at the optimum, with the step count and the LP's stop
    # that give the same plan without a clock.
    settings = SampledGameSettings(ambush_radius=RADIUS, seed=0)
    built = build(corridor_map(), settings, start=START, goal=GOAL)
    cut = plan_built(built, time_limit=1e-6)
    assert cut.result is None and cut.method == 'continuous' and not cut.proven_optimal
    assert (cut.exact_steps, cut.stopped_after) == (1, 0)
    assert cut.value == pytest.approx(OPTIMUM, abs=1e-9) and len(cut.routes) == 4
    assert cut.certificate.lower == 0 and cut.red == []
    again = plan_built(built, time_limit=None, exact_steps=1, stop_after=0)
    assert again.result is None and (again.exact_steps, again.stopped_after) == (1, 0)
    assert [r.probability for r in again.routes] == [r.probability for r in cut.routes]
    assert all(np.array_equal(a.points, b.points) for a, b in zip(again.routes, cut.routes))


@pytest.mark.parametrize('lp', ['no round', 'past the limit'])
def test_an_lp_that_cannot_finish_in_time_leaves_the_routes_between_poses(monkeypatch, lp):
    # The three-corridor map: the LP either ends with no round (no plan of its own) or
    # solves but only once the limit has passed, before its routes are smoothed and measured.
    # The continuous game's routes are the plan, recorded as the LP's stop before its first
    # round (replay skips the LP).
    module = sys.modules['ambush_planner.sampled.planner']
    real = module.solve

    def solve(game, method='auto', *, time_limit=None, progress=None, stop_after=None):
        if lp == 'no round':
            raise SolverTimeout('no round')
        result = real(game, 'lp')
        time.sleep(time_limit)                       # the limit passes during the solve
        return result

    monkeypatch.setattr(module, 'solve', solve)
    settings = SampledGameSettings(ambush_radius=RADIUS, seed=0)
    result = plan(corridor_map(), settings, start=START, goal=GOAL, time_limit=3.0)
    assert result.result is None and result.stopped_after == 0 and len(result.routes) == 4
    assert result.value == pytest.approx(OPTIMUM, abs=1e-9)


def test_a_slit_turned_off_the_straight_ray_wins_the_route_it_cost(monkeypatch):
    # One of the exactness study's maps with start and goal 1.5 m inside, R = 0.5: the slits
    # straight away from the other pose cut where a fifth route would run. Turned by
    # SLIT_TURN, five routes fit, meeting RED's chain of five discs: proven optimal.
    env = random_environment(np.random.default_rng([2024, 9]))
    grid = rasterize(env, 0.05).grid
    x0, y0, x1, y1 = env.free_space.bounds
    ends = dict(start=(x0 + 1.5, (y0 + y1) / 2), goal=(x1 - 1.5, (y0 + y1) / 2))
    settings = SampledGameSettings(ambush_radius=0.5, seed=0)
    turned = plan(grid, settings, **ends)
    assert turned.proven_optimal and turned.result is None
    assert len(turned.routes) == len(turned.red) == 5 and turned.value == pytest.approx(0.2)
    monkeypatch.setattr(exact_module, 'SLIT_TURN', 0.0)
    straight = plan(grid, settings, **ends)
    assert not straight.proven_optimal and straight.value == pytest.approx(0.25)
