"""Geometric checks: RED's disc barrier and BLUE's route separation."""
import math

import pytest
from shapely.geometry import LineString, Point

from ambush_planner.continuous.separation import (DISC_TOLERANCE, check_routes, crossing_components,
                                                  disc, discs_separate)
from ambush_planner.environments import corridor, corridor_with_hole


@pytest.mark.parametrize('radius', [1e-3, 0.5, 1.3, 250.0])
def test_disc_is_sandwiched(radius):
    polygon = disc((1.0, -2.0), radius)
    inner = Point(1.0, -2.0).buffer(radius * (1 + DISC_TOLERANCE / 2) * 0.999999999, quad_segs=1)
    # Every polygon vertex lies on the outer circle; every edge is beyond the inner one.
    xy = list(polygon.exterior.coords)
    assert all(math.hypot(x - 1.0, y + 2.0) <= radius * (1 + DISC_TOLERANCE) * (1 + 1e-12)
               for x, y in xy)
    assert polygon.exterior.distance(Point(1.0, -2.0)) >= radius * (1 + DISC_TOLERANCE / 2) * (1 - 1e-12)
    assert polygon.contains(inner)


def test_touching_discs_separate_a_corridor():
    # Height 4 = two diameters: discs of radius 1 at y = 1 and y = 3 touch at (5, 2).
    env = corridor(10, 4)
    assert discs_separate(env, [(5.0, 1.0), (5.0, 3.0)], 1.0).separated
    # Slightly smaller discs leave gaps: the check is not vacuous.
    report = discs_separate(env, [(5.0, 1.0), (5.0, 3.0)], 0.999)
    assert not report.separated and report.crossing == 1
    # One disc is not enough.
    assert not discs_separate(env, [(5.0, 1.0)], 1.0).separated


def test_holes_are_part_of_the_barrier():
    env = corridor_with_hole(10, 6, (4, 2, 6, 3))
    above, below = [(5.0, 3.75), (5.0, 5.25)], [(5.0, 1.0)]   # gaps 3 m (two discs), 2 m (one)
    assert not discs_separate(env, above + below, 0.75).separated    # the 2 m gap needs R >= 1
    assert discs_separate(env, above + below, 1.0).separated
    assert not discs_separate(env, above, 1.0).separated


def test_nothing_blocks():
    env = corridor(10, 4)
    assert len(crossing_components(env, env.free_space)) == 1
    assert not discs_separate(env, [], 1.0).separated


def test_check_routes():
    env = corridor(10, 4)
    top, bottom = LineString([(0, 4), (10, 4)]), LineString([(0, 0), (10, 0)])
    check = check_routes(env, [top, bottom], 1.0)
    assert check.ok and check.valid == (True, True) and check.min_separation == 4.0
    assert not check_routes(env, [top, bottom], 2.0).ok            # exactly 2R apart: not > 2R
    middle = LineString([(0, 2), (10, 2)])
    assert check_routes(env, [top, middle], 0.99).ok
    assert not check_routes(env, [top, middle], 1.0).ok
    outside = LineString([(0, 2), (5, 5), (10, 2)])
    assert check_routes(env, [outside], 1.0).valid == (False,)
    short = LineString([(0, 2), (5, 2)])
    assert check_routes(env, [short], 1.0).valid == (False,)
    assert check_routes(env, [], 1.0).ok and check_routes(env, [], 1.0).min_separation == math.inf
