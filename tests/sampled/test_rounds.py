"""RED's site generation: points where BLUE's routes are exposed become sites, the LP is solved
again, and the plan's exposure to an ambush anywhere comes down to its value."""
from __future__ import annotations

import sys

import numpy as np
import pytest
from shapely.geometry import box

from ambush_planner.continuous.cut import ambush_cut
from ambush_planner.environments import corridor_with_hole
from ambush_planner.errors import SolverTimeout
from ambush_planner.sampled import SampledGameSettings, build, plan
from ambush_planner.sampled.planner import ROUNDS_SHARE
from ambush_planner.sampled.rounds import MAX_NEW_SITES, add_sites, exposed_points

REGION = box(0, 0, 10, 6)


def parallel(gap: float) -> list[tuple[float, np.ndarray]]:
    x = np.linspace(0, 10, 11)
    return [(0.5, np.column_stack([x, np.full(11, 2.0)])),
            (0.5, np.column_stack([x, np.full(11, 2.0 + gap)]))]


def ones(xy: np.ndarray) -> np.ndarray:
    return np.ones(len(xy))


def test_two_routes_closer_than_2r_expose_the_points_between_them():
    radius = 0.8
    points = exposed_points(parallel(1.5 * radius), None, 0.5, 1, radius, ones, REGION)
    assert 0 < len(points) <= MAX_NEW_SITES
    assert np.allclose(points[:, 1], 2.0 + 0.75 * radius)      # midway, within R of both
    # 2.5 R apart nothing is exposed; a value already at 1 is beaten by nothing either.
    assert exposed_points(parallel(2.5 * radius), None, 0.5, 1, radius, ones, REGION).size == 0
    assert exposed_points(parallel(1.5 * radius), None, 1.0, 1, radius, ones, REGION).size == 0
    # k = 2 ambushes: a point must beat value / 2.
    assert exposed_points(parallel(2.5 * radius), (5.0, 2.0), 1.0, 2, radius, ones,
                          REGION).shape == (0, 2)
    assert exposed_points(parallel(2.5 * radius), (5.0, 2.0), 0.8, 2, radius, ones,
                          REGION).tolist() == [[5.0, 2.0]]
    # Zero rewards (a safe zone) expose nothing.
    assert exposed_points(parallel(1.5 * radius), None, 0.5, 1, radius,
                          lambda xy: np.zeros(len(xy)), REGION).size == 0


def test_add_sites_appends_capture_rows_for_sites_that_catch_something():
    env = corridor_with_hole()
    built = build(env, SampledGameSettings(ambush_radius=0.8, graph_spacing=0.8))
    game = built.game
    points = np.array([[5.0, 1.0], [5.0, 2.5]])       # below the hole; inside it, 0.5 m off
    more = add_sites(game, built.game_graph, points, np.array([1.0, 0.0]), 0.8, 'segment')
    assert more.num_sites == game.num_sites + 1        # the zero-reward site is left out
    assert np.allclose(more.site_xy[-1], [5.0, 1.0])
    assert (more.capture[:game.num_sites] != game.capture).nnz == 0
    assert more.capture[-1].nnz > 0


def test_rounds_bring_the_exposure_down_to_the_value():
    env = corridor_with_hole()
    radius = 0.8
    truth = 1 / ambush_cut(env, radius).l_R
    # The graph routes (smoothing would move them away from the point rounds are about).
    once = plan(env, SampledGameSettings(ambush_radius=radius, site_rounds=0, smoothing=False))
    rounds = plan(env, SampledGameSettings(ambush_radius=radius, smoothing=False))
    # Without rounds the LP's optimum passes two routes within R of a point no site holds.
    assert once.lp_value == pytest.approx(truth) and once.guarantee.attained > truth * 1.5
    assert rounds.site_rounds >= 1 and rounds.rounds_seconds > 0
    assert rounds.num_ambush_sites > once.num_ambush_sites
    assert rounds.value == pytest.approx(truth)
    assert rounds.guarantee.attained == pytest.approx(truth)
    assert rounds.lp_value >= once.lp_value - 1e-9          # rounds only add sites


def test_a_round_that_runs_out_of_time_leaves_the_last_plan(monkeypatch):
    module = sys.modules['ambush_planner.sampled.planner']
    real = module.solve
    calls = []

    def solve(game, method='auto', *, time_limit=None, progress=None, stop_after=None):
        calls.append(time_limit)
        if len(calls) > 1:
            raise SolverTimeout('out of time')
        return real(game, method, time_limit=time_limit, progress=progress,
                    stop_after=stop_after)

    monkeypatch.setattr(module, 'solve', solve)
    env = corridor_with_hole()
    result = plan(env, SampledGameSettings(ambush_radius=0.8, smoothing=False), time_limit=1000.0)
    assert len(calls) == 2 and calls[0] == 1000.0 and 0 < calls[1] <= ROUNDS_SHARE * 1000.0
    assert result.site_rounds == 0 and result.lp_value == pytest.approx(0.25)
