"""The demo's simulated van and its closure (no DDS): what ``scripts/demo`` relies on."""
from __future__ import annotations

import numpy as np

from ambush_planner.demo_map import demo_map
from ambush_planner.figures.demo import MissionTrace, save_mission_figure
from ambush_planner.ros.demo import CLOSURE_X, SPEED, SimulatedVan, closure_ahead
from ambush_planner.ros.mission import route_blocked
from ambush_planner.sampled import SampledGameSettings

ROUTE = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]])


def test_the_van_drives_speed_times_dt_along_its_route_and_halts():
    van = SimulatedVan(ROUTE[0])
    van.step(1.0)
    assert np.allclose(van.position, ROUTE[0])                 # no route yet: it stays
    van.follow(ROUTE)
    van.step(1.0)
    assert np.allclose(van.position, (SPEED, 0.0))
    van.step(12.0 / SPEED - 1.0)                               # 12 m in all: round the corner
    assert np.allclose(van.position, (10.0, 2.0))
    van.halted = True
    van.step(1.0)
    assert np.allclose(van.position, (10.0, 2.0))
    van.follow(ROUTE)
    van.step(100.0)
    assert np.allclose(van.position, ROUTE[-1])                # it stops at the end


def test_the_closure_blocks_the_street_of_the_route_and_only_it():
    grid, meta = demo_map()
    settings = SampledGameSettings(ambush_radius=4.0)
    # the middle street (y 17-23 m), straight from the depot to the bank
    middle = np.array([meta['start'], [30.0, 20.0], meta['goal']])
    north = np.array([meta['start'], [5.0, 35.0], [55.0, 35.0], meta['goal']])
    assert not route_blocked(grid, middle, settings) and not route_blocked(grid, north, settings)
    closed, (x0, x1, y0, y1) = closure_ahead(grid, middle)
    assert (x0, x1) == CLOSURE_X and y0 <= 20.0 <= y1
    assert route_blocked(closed, middle, settings)
    assert not route_blocked(closed, north, settings)


def test_the_mission_figure_is_drawn(tmp_path):
    grid, meta = demo_map()
    trace = MissionTrace(first=ROUTE, driven=ROUTE[:2], closure=(28.0, 31.0, 17.0, 23.0),
                         new=ROUTE[1:], after=np.zeros((0, 2)))
    save_mission_figure(grid, trace, meta, 'a mission', tmp_path / 'mission.png')
    assert (tmp_path / 'mission.png').stat().st_size > 10_000
