"""The maneuver lattice's motion primitives: complete, symmetric, and no tighter than the turn."""
from __future__ import annotations

import math

import numpy as np
import pytest

from ambush_planner.geometry import turning_radius
from ambush_planner.sampled.maneuvers import (ARC_STEP, NUM_HEADINGS, TURN_FACTOR, arc_points,
                                              dubins_paths, heading_vector, motion_primitives,
                                              tangent_arc, turn_steps)

SIZES = [1, 2, 3]


@pytest.mark.parametrize('n', SIZES)
def test_each_heading_goes_straight_or_turns_45_degrees_either_way(n):
    primitives = motion_primitives(n)
    assert len(primitives) == 3 * NUM_HEADINGS
    for h in range(NUM_HEADINGS):
        turns = sorted((p.end - h) % NUM_HEADINGS for p in primitives if p.start == h)
        assert turns == [0, 1, NUM_HEADINGS - 1]
    for p in primitives:
        assert np.array_equal(p.points[0], [0.0, 0.0])
        assert np.allclose(p.points[-1], p.offset, atol=1e-12)


@pytest.mark.parametrize('n', SIZES)
def test_the_set_is_closed_under_rotation_reflection_and_reversal(n):
    keys = {p.key for p in motion_primitives(n)}
    half = NUM_HEADINGS // 2
    for start, end, dx, dy in keys:
        assert ((start + 2) % NUM_HEADINGS, (end + 2) % NUM_HEADINGS, -dy, dx) in keys
        assert (-start % NUM_HEADINGS, -end % NUM_HEADINGS, dx, -dy) in keys
        assert ((end + half) % NUM_HEADINGS, (start + half) % NUM_HEADINGS, -dx, -dy) in keys


@pytest.mark.parametrize('n', SIZES)
def test_turns_are_arcs_of_the_radius_and_every_chain_turns_no_tighter(n):
    radius = n * TURN_FACTOR
    primitives = motion_primitives(n)
    for p in primitives:
        if p.start == p.end:
            assert turning_radius(p.points) == math.inf
        else:
            assert turning_radius(p.points) == pytest.approx(radius, rel=1e-9)
    # Headings match where primitives meet: a kink would score below the radius.
    for p in primitives:
        for q in primitives:
            if q.start == p.end:
                chain = np.vstack([p.points, q.points[1:] + p.offset])
                assert turning_radius(chain) >= radius * (1 - 1e-9), (p.key, q.key)


def test_the_turn_size_keeps_the_step_nearest_the_spacing():
    assert turn_steps(4.0, 4.0 / 3) == 1              # step 1.657 m rather than 0.828 m
    assert turn_steps(10.0, 1.0) == 4                 # 10 / 2.414 = 4.14 steps
    assert turn_steps(0.1, 1.0) == 1                  # at least one step


def test_a_tangent_arc_leaves_along_the_heading_and_reaches_the_target():
    rng = np.random.default_rng(7)
    origin = np.array([1.0, -2.0])
    for h in range(NUM_HEADINGS):
        direction = heading_vector(h)
        for _ in range(20):
            target = origin + rng.uniform(-5, 5, size=2)
            arc = tangent_arc(origin, direction, target)
            if direction @ (target - origin) <= 0:
                assert arc is None
                continue
            curvature, length = arc
            points = arc_points(origin, direction, curvature, length)
            assert np.allclose(points[-1], target, atol=1e-9)
            # The chord's half angle to the heading is half the turn: kappa = 2 sin(phi) / d.
            d = target - origin
            sine = (direction[0] * d[1] - direction[1] * d[0]) / np.hypot(*d)
            assert curvature == pytest.approx(2 * sine / np.hypot(*d), abs=1e-12)
            if len(points) >= 3:
                assert turning_radius(points) == pytest.approx(1 / abs(curvature), rel=1e-9)
    assert tangent_arc(origin, heading_vector(0), origin) is None


def _direction(v):
    return np.arctan2(v[1], v[0])


def _angle_between(a, b):
    return abs(np.angle(np.exp(1j * (a - b))))


def test_dubins_paths_join_two_poses_with_turns_of_the_radius():
    rng = np.random.default_rng(11)
    for _ in range(300):
        start, end = rng.uniform(-6, 6, size=2), rng.uniform(-6, 6, size=2)
        heading, end_heading, radius = rng.uniform(-np.pi, np.pi), rng.uniform(-np.pi, np.pi), \
            rng.uniform(0.5, 3.0)
        paths = dubins_paths(start, heading, end, end_heading, radius)
        assert 2 <= len(paths) <= 4                    # LSL and RSR always exist
        for length, points in paths:
            assert np.array_equal(points[0], start) and np.array_equal(points[-1], end)
            assert turning_radius(points) >= radius * (1 - 1e-9)
            # Leaves along the heading, arrives along the end heading (a chord of an arc lies
            # half an arc step off its tangent).
            assert _angle_between(_direction(points[1] - points[0]), heading) \
                <= ARC_STEP / 2 + 1e-9
            assert _angle_between(_direction(points[-1] - points[-2]), end_heading) \
                <= ARC_STEP / 2 + 1e-9
            chords = float(np.hypot(*np.diff(points, axis=0).T).sum())
            assert chords <= length + 1e-9 and chords >= length * np.cos(ARC_STEP / 2) - 1e-9


def test_a_pose_straight_ahead_is_reached_by_a_straight():
    paths = dubins_paths(np.zeros(2), 0.0, np.array([5.0, 0.0]), 0.0, 1.0)
    length, points = min(paths, key=lambda p: p[0])
    assert length == pytest.approx(5.0) and points.shape == (2, 2)
