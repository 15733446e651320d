"""The main job, ``scripts/demo``, end to end over DDS; its simulated van and its closure."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ambush_planner.demo_map import demo_map
from ambush_planner.figures.demo import MissionTrace, save_mission_figure
from ambush_planner.ros.demo import CLOSURE_X, SPEED, SimulatedVan, closure_ahead
from ambush_planner.ros.mission import route_blocked
from ambush_planner.runlog.reader import read_log
from ambush_planner.sampled import SampledGameSettings

ROOT = Path(__file__).resolve().parents[2]

ROUTE = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]])


def test_the_main_job_plans_one_third_dispatches_drives_a_mission_and_logs_it(tmp_path):
    """``scripts/demo`` (after the venv set-up it runs ``python -m ambush_planner.ros.demo``).

    The value is exactly 1/3: the district's three east-west streets between the depot and
    the bank are more than 2R = 8 m apart, so one ambush disc meets at most one of them (RED
    gets at most 1/3 against BLUE's even split over three street-disjoint classes of routes)
    and RED's three sites, one per street, meet every route (BLUE cannot do better than 1/3).
    """
    assert '-m ambush_planner.ros.demo "$@"' in (ROOT / 'scripts' / 'demo').read_text()
    out = tmp_path / 'demo'
    done = subprocess.run([sys.executable, '-m', 'ambush_planner.ros.demo', '--out', str(out),
                           '--dispatches', '3'], capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stdout + done.stderr
    assert '      value 0.3333: the probability that an ambush anywhere' in done.stdout
    assert 'RED: 3 ambush sites with positive probability' in done.stdout
    assert 'succeeded after 1 replan(s)' in done.stdout, done.stdout
    for figure in ('distribution.png', 'mission.png'):
        assert (out / figure).stat().st_size > 10_000
    log = read_log(out / 'logs')
    first = log.plans[0].distribution.value
    assert abs(first.game_value - 1 / 3) <= 1e-9 and first.certificate_gap <= 1e-7
    assert sum(r.probability for r in first.routes) == pytest.approx(1.0)
    asked = [d.info for d in log.dispatches if d.info.service == 'dispatch']
    assert len(asked) == 3 and all(d.plan_id == first.plan_id for d in asked)
    assert [m.info.event for m in log.missions][-1] == 'SUCCEEDED'
    assert any(p.info.mission_id for p in log.plans[1:])      # the replan from the van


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
