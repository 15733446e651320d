"""RED's site generation: points where BLUE's routes are exposed become sites, the LP is solved
again, and the plan's exposure to an ambush anywhere comes down to its value."""
from __future__ import annotations

import sys
import time

import numpy as np
import pytest
from shapely.geometry import box

from ambush_planner.continuous.cut import ambush_cut
from ambush_planner.environments import corridor_with_hole
from ambush_planner.errors import SolverTimeout
from ambush_planner.sampled import SampledGameSettings, build, plan
from ambush_planner.sampled.planner import ROUNDS_SHARE
from ambush_planner.sampled.rounds import (CANDIDATE_CELL, CANDIDATE_SPACING, MAX_NEW_SITES,
                                           add_sites, exposed_points)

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


def test_a_round_measures_one_candidate_per_cell(monkeypatch):
    radius = 0.8
    x = np.linspace(0, 10, 11)
    # 30 routes within 0.003 R of each other: 435 pairs find ~18,000 closest approaches, all
    # in one row of cells along the bundle.
    bundle = [(1 / 30, np.column_stack([x, np.full(11, 2.0 + 1e-4 * radius * i)]))
              for i in range(30)]
    module = sys.modules['ambush_planner.sampled.rounds']
    measured = []

    def route_exposure(routes, points, r):
        measured.append(len(points))
        return np.ones(len(points))

    monkeypatch.setattr(module, 'route_exposure', route_exposure)
    points = exposed_points(bundle, None, 0.5, 1, radius, ones, REGION)
    cells_along = 10 / (CANDIDATE_CELL * radius) + 1
    found = 435 * (10 / (CANDIDATE_SPACING * radius) + 1)
    assert len(measured) == 1 and measured[0] <= 2 * cells_along < found / 10
    assert 0 < len(points) <= MAX_NEW_SITES


def test_the_search_of_route_pairs_ends_at_the_deadline():
    radius = 0.8
    passed = time.perf_counter()
    # Past the deadline no pair is searched; the guarantee's worst point is still measured.
    assert exposed_points(parallel(1.5 * radius), None, 0.5, 1, radius, ones, REGION,
                          deadline=passed).shape == (0, 2)
    assert exposed_points(parallel(1.5 * radius), (5.0, 2.0), 0.4, 1, radius, ones, REGION,
                          deadline=passed).tolist() == [[5.0, 2.0]]
    assert len(exposed_points(parallel(1.5 * radius), None, 0.5, 1, radius, ones, REGION,
                              deadline=passed + 3600)) > 0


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
    # The LP's routes: the continuous game's exact routes would need no rounds.
    once = plan(env, SampledGameSettings(ambush_radius=radius, site_rounds=0, smoothing=False,
                                         exact_routes=False))
    rounds = plan(env, SampledGameSettings(ambush_radius=radius, smoothing=False,
                                           exact_routes=False))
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
    result = plan(env, SampledGameSettings(ambush_radius=0.8, smoothing=False, exact_routes=False),
                  time_limit=1000.0)
    # The first solve has the limit (less what came before it), the round what is left of
    # the rounds' share.
    assert len(calls) == 2 and calls[0] == pytest.approx(1000.0, abs=1.0)
    assert 0 < calls[1] <= ROUNDS_SHARE * 1000.0
    assert result.site_rounds == 0 and result.lp_value == pytest.approx(0.25)
