"""Progress reports of a plan: the stages in order, the fast solver's bounds closing."""
from __future__ import annotations

import math

import numpy as np

from ambush_planner.environments import corridor
from ambush_planner.occupancy import OccupancyGrid
from ambush_planner.progress import GRAPH_BUILT, SITE_ROUND, SOLVED, SOLVER_ROUND
from ambush_planner.result import CERTIFICATE_TOLERANCE
from ambush_planner.sampled import SampledGameSettings, build, plan
from ambush_planner.solvers import solve

from .sampled.test_safe_zones import GOAL, START, two_ways_round


def rewards() -> OccupancyGrid:
    """A reward layer that makes the game non-uniform: the north half is worth more to RED."""
    data = np.full((40, 40), 40, dtype=np.int8)
    data[20:, :] = 100
    return OccupancyGrid(data=data, resolution=0.25)


def test_a_grid_plan_reports_graph_rounds_and_solution():
    reports = []
    result = plan(two_ways_round(), SampledGameSettings(ambush_radius=1.5, graph_spacing=0.5,
                                                        seed=0),
                  start=START, goal=GOAL, rewards=rewards(), progress=reports.append)
    stages = [r.stage for r in reports]
    assert stages[0] == GRAPH_BUILT and 'vertices' in reports[0].detail
    assert stages[-1] == SOLVED and stages.count(SOLVED) == 1
    rounds = [r for r in reports if r.stage == SOLVER_ROUND]
    assert rounds and [r.round for r in rounds] == list(range(1, len(rounds) + 1))
    for r in rounds:               # the best bounds so far: they only tighten
        assert r.lower <= r.upper + CERTIFICATE_TOLERANCE
    assert all(a.upper >= b.upper and a.lower <= b.lower for a, b in zip(rounds, rounds[1:]))
    last = reports[-1]
    assert last.lower - 1e-9 <= result.value <= last.upper + 1e-9
    assert last.upper - last.lower <= CERTIFICATE_TOLERANCE


def test_site_rounds_are_reported_on_polygon_maps():
    reports = []
    result = plan(corridor(), SampledGameSettings(ambush_radius=0.8, graph_spacing=0.4,
                                                  site_rounds=2),
                  progress=reports.append)
    site_rounds = [r for r in reports if r.stage == SITE_ROUND]
    assert len(site_rounds) >= result.site_rounds
    # every solved game is reported: the first and one per site round that was solved
    assert [r.stage for r in reports].count(SOLVED) == 1 + result.site_rounds


def test_one_step_solvers_report_no_rounds():
    game = build(two_ways_round(), SampledGameSettings(ambush_radius=1.5, graph_spacing=0.5,
                                                       seed=0), start=START, goal=GOAL).game
    reports = []
    solve(game, 'lp', progress=reports.append)
    assert reports == []
    solve(game, 'fast', progress=reports.append)
    assert reports and all(r.stage == SOLVER_ROUND and not math.isnan(r.upper) for r in reports)
