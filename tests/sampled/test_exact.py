"""The continuous game's routes handed out on polygon maps: exactly 1/l_R against an ambush
anywhere, measured by the exposure evaluator, with RED's cut as the proof."""
from __future__ import annotations

import numpy as np
import pytest
from shapely.geometry import LineString

from ambush_planner.continuous.cut import ambush_cut
from ambush_planner.continuous.separation import check_routes
from ambush_planner.environments import corridor, random_environment
from ambush_planner.occupancy import OccupancyGrid
from ambush_planner.sampled import SampledGameSettings, plan
from ambush_planner.sampled.exact import exact_routes
from ambush_planner.sampled.sites import RewardField
from ambush_planner.sampled.smoothing import turn_angles
from ambush_planner.sampled.world import make_world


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
    ({}, dict(start=(0.5, 3.0), goal=(9.5, 3.0))),
])
def test_the_lp_plans_where_the_exact_routes_do_not_apply(changes, ends):
    env = corridor(10.0, 6.0)
    result = plan(env, SampledGameSettings(ambush_radius=0.8, site_rounds=0, **changes), **ends)
    assert result.exact is None and not result.proven_optimal


def test_a_reward_below_one_on_the_cut_leaves_them_unproven_and_the_lower_guarantee_wins():
    env = corridor(10.0, 6.0)
    half = OccupancyGrid(np.full((24, 40), 50, dtype=np.int8), 0.25)      # alpha 0.5 all over
    settings = SampledGameSettings(ambush_radius=0.8, site_rounds=0)
    result = plan(env, settings, rewards=half)
    lp = plan(env, SampledGameSettings(ambush_radius=0.8, site_rounds=0, exact_routes=False),
              rewards=half)
    assert not result.proven_optimal
    assert result.value <= lp.value + 1e-9
    assert result.value == pytest.approx(0.5 / 4, abs=1e-9)     # half of 1/l_R, by the routes
    assert all(s.reward == pytest.approx(0.5) for s in result.red)   # the LP's sites, not the cut


@pytest.mark.parametrize('seed', [3, 4])
def test_smoothing_keeps_the_exact_routes_separated_and_only_softens_their_turns(seed):
    env = random_environment(np.random.default_rng([2024, seed]))
    rough_settings = SampledGameSettings(ambush_radius=0.8, smoothing=False)
    settings = SampledGameSettings(ambush_radius=0.8)
    world = make_world(env, settings)
    rough = exact_routes(world, rough_settings, RewardField(None), at_segments=True)
    smooth = exact_routes(world, settings, RewardField(None), at_segments=True)
    assert rough is not None and smooth is not None
    assert check_routes(env, [LineString(p) for p in smooth.polylines], 0.8).ok
    for r, s in zip(rough.polylines, smooth.polylines):
        assert np.allclose(s[[0, -1]], r[[0, -1]])
        assert turn_angles(s).max(initial=0) <= turn_angles(r).max(initial=0) + 1e-9
    assert sum(len(p) for p in smooth.polylines) < sum(len(p) for p in rough.polylines)
