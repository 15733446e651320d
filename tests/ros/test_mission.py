"""Missions without DDS: the throttle, the driven track and its safe zone, arrival, blocking."""
from __future__ import annotations

import numpy as np
import pytest

from ambush_planner.environments import paper_example
from ambush_planner.ros.mission import (REPLAN_INTERVAL, TRACK_SPACING, Mission, MissionState,
                                        ReplanThrottle, route_blocked)
from ambush_planner.sampled import SampledGameSettings

from .maps import GOAL, START, corridor_map

R = 2.0


def mission(**kwargs) -> Mission:
    args = dict(mission_id='m', goal=(20.0, 0.0), origin=(0.0, 0.0), ambush_radius=R,
                num_ambushes=1, goal_tolerance=1.0, depot_radius=2 * R)
    return Mission(**(args | kwargs))


# --- the throttle: a change starts at once, or when the running replan ends -------------------
def test_a_change_with_nothing_running_is_due_at_once():
    t = ReplanThrottle()
    assert not t.due(0.0)
    t.changed(10.0)
    assert t.due(10.0)


def test_changes_during_a_replan_wait_for_its_end_and_are_covered_by_one_replan():
    t = ReplanThrottle()
    t.changed(0.0)
    t.started(0.0)
    for now in np.arange(0.05, 3.0, 0.05):      # a 20 Hz stream while a 3 s replan runs
        t.changed(now)
        assert not t.due(now)
    t.finished()
    assert t.due(3.0)                           # at once: never postponed by the stream
    t.started(3.0)
    assert not t.pending                        # one replan for all the changes


def test_replans_start_at_most_every_interval():
    t = ReplanThrottle()
    t.changed(0.0)
    t.started(0.0)
    t.finished()
    t.changed(0.1)
    assert not t.due(REPLAN_INTERVAL - 0.01) and t.due(REPLAN_INTERVAL)


# --- the driven track and the replan's safe zones ---------------------------------------------
def test_poses_are_kept_every_spacing_and_the_zone_is_r_minus_the_spacing():
    m = mission()
    step = TRACK_SPACING * R / 4                 # poses a quarter spacing apart
    for x in np.arange(step, 5.0 + 1e-9, step):
        m.record((x, 0.0))
    kept = np.array(m.driven)
    assert np.allclose(np.diff(kept[:, 0]), TRACK_SPACING * R)
    depot, track = m.start_zones()
    assert depot.points == ((0.0, 0.0),) and depot.radius == 2 * R
    assert track.radius == pytest.approx(R - TRACK_SPACING * R)
    assert track.points[0] == (0.0, 0.0) and track.points[-1] == pytest.approx((5.0, 0.0))


def test_jumps_between_poses_shrink_the_zone():
    m = mission()
    m.record((0.5 * R, 0.0))                     # a jump of R/2, more than the spacing
    assert m.start_zones()[1].radius == pytest.approx(0.5 * R)
    m.record((2.5 * R, 0.0))                     # a jump of 2R: no zone along the track
    assert m.start_zones()[1].radius == 0.0


def test_arrival_is_within_the_goal_tolerance():
    m = mission()
    assert not m.record((18.9, 0.0))
    assert m.record((19.2, 0.5))                 # 0.94 m from the goal


def test_the_remaining_route_starts_at_the_vehicle_projection():
    m = mission()
    m.drive('p', np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]]), replan=False)
    assert m.state == MissionState.DRIVING and m.replans == 0
    m.record((4.0, 0.3))
    assert np.allclose(m.remaining_route(), [[4.0, 0.0], [10.0, 0.0], [10.0, 10.0]])
    m.drive('q', np.array([[4.0, 0.3], [20.0, 0.0]]), replan=True)
    assert m.replans == 1 and m.plan_id == 'q'


# --- blocked routes ------------------------------------------------------------------------------
def test_route_blocked_on_a_grid_and_on_a_polygon_map():
    settings = SampledGameSettings(ambush_radius=1.0)
    straight = np.array([START, GOAL])            # the middle corridor
    assert not route_blocked(corridor_map(), straight, settings)
    assert route_blocked(corridor_map(closed=True), straight, settings)
    # 0.2 m below the buildings' edge (y = 6 m): free for a point, not for a 0.5 m vehicle
    edge = np.array([[1.0, 5.8], [15.0, 5.8]])
    assert not route_blocked(corridor_map(), edge, settings)
    assert route_blocked(corridor_map(), edge, SampledGameSettings(ambush_radius=1.0,
                                                                   vehicle_radius=0.5))
    env = paper_example()
    inside = np.array(env.free_space.representative_point().coords)
    assert not route_blocked(env, inside, settings)
    assert route_blocked(env, np.array([[-5.0, -5.0], inside[0]]), settings)
