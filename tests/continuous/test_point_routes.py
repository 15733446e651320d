"""BLUE's routes between a point start and goal: one ambush outside the safe discs catches at
most one of them, measured by the exposure evaluator, on maps whose optimum is derivable."""
from __future__ import annotations

import numpy as np
import pytest
from shapely.geometry import LineString, Point, Polygon, box

from ambush_planner.continuous.chains import blocking_chain
from ambush_planner.continuous.point_routes import (SLIT_WIDTH, leg, point_routes,
                                                     terminal_environment)
from ambush_planner.environments import corridor
from ambush_planner.exposure import exposure

R = 0.5


def _worst(lines, region, start, goal, safe):
    """The exposure of ``lines`` (equal probabilities) to one ambush in ``region`` outside
    the safe discs."""
    red = region.difference(LineString([start, start]).buffer(safe, quad_segs=64)) \
        .difference(LineString([goal, goal]).buffer(safe, quad_segs=64))
    routes = [(1.0 / len(lines), line) for line in lines]
    return exposure(routes, R, red)


@pytest.mark.parametrize('height, start, goal, discs', [
    # 5R high: three routes fit (y = 0, 2.5 R, 5R are 2.5 R apart) and RED's three discs
    # across the corridor meet every path (tests/continuous/test_chains.py derives the 3).
    (2.5, (0.05, 1.25), (9.95, 1.25), 3),
    # 12R high, start and goal 0.1 R off the end walls: around a safe disc of 2R a disc of R
    # covers at most 60 degrees of the turn, and the free half-turn about the start is
    # 180 + 2 asin(0.05) = 185.7 degrees, so RED needs 4 discs there (a chain across the
    # corridor needs 6); four routes leaving the start 61.9 degrees apart fit in it.
    (6.0, (0.05, 3.0), (9.95, 3.0), 4),
    # The 5R corridor with start and goal inside it (their terminal discs meet no wall: each
    # is slit to the end wall behind it). RED's three discs across it, between the safe
    # discs, still meet every path; three routes still fit: the outer two leave the start
    # more than 60 degrees from the middle one (a point 2R from the start then lies more
    # than R from both) and run along the walls.
    (2.5, (3.0, 1.25), (7.0, 1.25), 3),
    (2.5, (3.0, 0.6), (7.0, 1.9), 3),
])
def test_as_many_routes_as_red_needs_discs_and_no_ambush_catches_two(height, start, goal,
                                                                     discs):
    env = corridor(10.0, height)
    chain = blocking_chain(env.free_space, start, goal, R, 2 * R)
    assert chain.separated and chain.length == discs
    lines = point_routes(env.free_space, start, goal, R, 2 * R, env.boundary, 10)
    assert len(lines) == discs
    for line in lines:
        assert np.allclose(line[0], start) and np.allclose(line[-1], goal)
        assert env.free_space.buffer(1e-9).covers(LineString(line))
    measured = _worst(lines, env.boundary, start, goal, 2 * R)
    assert measured.settled and measured.value == pytest.approx(1 / discs, abs=1e-9)


def test_routes_stop_at_max_routes_top_first():
    env = corridor(10.0, 6.0)
    start, goal = (0.05, 3.0), (9.95, 3.0)
    lines = point_routes(env.free_space, start, goal, R, 2 * R, env.boundary, 2)
    assert len(lines) == 2
    assert lines[0][:, 1].max() > lines[1][:, 1].max()      # the first hugs the top wall


def test_a_terminal_inside_the_free_space_is_slit_to_the_wall_behind_it():
    env = corridor(10.0, 6.0)
    start, goal = np.array([3.0, 3.0]), np.array([7.0, 3.0])
    inside = terminal_environment(env.free_space, start, goal, R, 2 * R)
    # The terminal discs ((2R - R) / 2 = R/2) meet no wall: a strip SLIT_WIDTH R wide runs
    # from each terminal away from the other, to the end wall, and the source and sink are
    # the rest of their circles.
    full, gap = 2 * np.pi * R / 2, SLIT_WIDTH * R
    for arc, centre in ((inside.source, start), (inside.sink, goal)):
        assert arc.length == pytest.approx(full - gap, rel=1e-3)
        assert np.allclose(np.linalg.norm(np.asarray(arc.coords) - centre, axis=1), R / 2, atol=1e-5)
    assert not inside.free_space.intersects(LineString([(0.0, 3.0), (2.75, 3.0)]))
    assert not inside.free_space.intersects(LineString([(7.25, 3.0), (10.0, 3.0)]))
    # Turned a quarter turn counter-clockwise: from the start west becomes south, from the
    # goal east becomes north.
    turned = terminal_environment(env.free_space, start, goal, R, 2 * R, np.pi / 2)
    assert not turned.free_space.intersects(LineString([(3.0, 0.0), (3.0, 2.75)]))
    assert not turned.free_space.intersects(LineString([(7.0, 3.25), (7.0, 6.0)]))
    assert turned.free_space.covers(LineString([(0.5, 3.1), (2.5, 3.1)]))
    # A terminal near a wall is not slit: its disc already meets the outer ring.
    ends = [(0.1, 3.0), (9.9, 3.0)]
    near = terminal_environment(env.free_space, *map(np.array, ends), R, 2 * R)
    discs = sum(env.free_space.intersection(Point(p).buffer(R / 2, quad_segs=64)).area
                for p in ends)
    assert near.free_space.area == pytest.approx(env.free_space.area - discs, rel=1e-6)


def test_safe_discs_no_larger_than_r_leave_no_room_for_legs():
    env = corridor(10.0, 6.0)
    assert terminal_environment(env.free_space, np.array([0.05, 3.0]),
                                np.array([9.95, 3.0]), R, R) is None


def test_a_leg_bends_round_an_obstacle_on_the_shortest_path():
    free = box(0, 0, 4, 4).difference(box(1.5, 1.0, 2.5, 3.0))
    a, b = np.array([0.5, 2.0]), np.array([3.5, 2.0])
    path = leg(free, a, b)
    assert path is not None and np.allclose(path[0], a) and np.allclose(path[-1], b)
    assert free.buffer(1e-9).covers(LineString(path))
    # Over the hole's top corners (1.5, 3) and (2.5, 3): sqrt(2) + 1 + sqrt(2).
    expected = 2 * np.hypot(1.0, 1.0) + 1.0
    assert LineString(path).length == pytest.approx(expected, rel=1e-9)
    assert leg(free, a, a + [0.5, 0.0]).shape == (2, 2)          # a free segment stays straight
    walled = Polygon([(0, 0), (1, 0), (1, 1), (0, 1)])
    assert leg(walled, np.array([0.2, 0.5]), np.array([3.0, 0.5])) is None


def test_a_hole_next_to_the_start_shrinks_its_terminal_disc_so_the_source_stays_on_it():
    # The nominal terminal disc ((2R - R) / 2 = 0.25 m) would cross the hole 0.18 m away:
    # part of the source would lie on the hole, where no leg from the start is straight.
    free = corridor(10.0, 6.0).free_space.difference(box(0.2, 3.1, 0.4, 3.3))
    start, goal = np.array([0.05, 3.0]), np.array([9.95, 3.0])
    env = terminal_environment(free, start, goal, R, 2 * R)
    assert env is not None
    clear = box(0.2, 3.1, 0.4, 3.3).distance(Point(start))
    on_source = np.linalg.norm(np.asarray(env.source.coords) - start, axis=1)
    assert np.allclose(on_source, 0.9 * clear, rtol=1e-3)
    assert np.allclose(np.linalg.norm(np.asarray(env.sink.coords) - goal, axis=1), 0.25,
                       rtol=1e-3)
