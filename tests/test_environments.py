"""Hand-built and random polygonal environments."""
import numpy as np
import pytest

from ambush_planner.environments import (corridor_with_hole, hole_touching_top,
                                         named_environments, random_environment, random_hole,
                                         rectangle, two_holes_in_series)
from ambush_planner.errors import InvalidMapError
from ambush_planner.polygon import PolygonEnvironment


@pytest.mark.parametrize('name', sorted(named_environments()))
def test_named_environments_are_valid_and_round_trip(name):
    env = named_environments()[name]
    again = PolygonEnvironment.from_dict(env.to_dict())
    assert again.to_dict() == env.to_dict()
    assert env.free_space.is_valid and env.free_space.area > 0


def test_rectangle_top_and_bottom():
    env = rectangle(10, 6)
    assert set(env.top.coords) == {(10.0, 6.0), (0.0, 6.0)}
    assert set(env.bottom.coords) == {(0.0, 0.0), (10.0, 0.0)}


def test_two_holes_in_series_gaps():
    env = two_holes_in_series(10, 6, gaps=(1.0, 1.5, 2.0), hole_height=0.5)
    lower, upper = env.holes
    assert lower.bounds[1] == 1.0
    assert upper.bounds[1] - lower.bounds[3] == 1.5
    assert 6.0 - upper.bounds[3] == 2.0


def test_hole_touching_top_touches():
    env = hole_touching_top()
    assert env.holes[0].distance(env.top) == 0.0
    assert env.holes[0].distance(env.bottom) == 3.0


def test_corridor_with_hole_rejects_a_hole_outside():
    with pytest.raises(InvalidMapError, match='not inside'):
        corridor_with_hole(10, 6, (8, 2, 12, 3))


def test_random_environment_is_reproducible_and_valid():
    a = random_environment(np.random.default_rng(3), num_holes=5)
    b = random_environment(np.random.default_rng(3), num_holes=5)
    assert a.to_dict() == b.to_dict()
    assert len(a.holes) == 5
    assert a.bounds == (0.0, 0.0, 10.0, 6.0)
    for i, hole in enumerate(a.holes):
        assert hole.distance(a.boundary.exterior) >= 0.1
        assert all(hole.distance(other) >= 0.1 for other in a.holes[:i])


@pytest.mark.parametrize('seed', range(20))
def test_random_environment_parameters(seed):
    rng = np.random.default_rng(seed)
    env = random_environment(rng, width=8, height=4, num_holes=3, size_range=(0.3, 0.6),
                             vertex_range=(3, 5), min_gap=0.2)
    assert env.bounds == (0.0, 0.0, 8.0, 4.0)
    assert len(env.holes) == 3
    assert all(3 <= len(h.exterior.coords) - 1 <= 5 for h in env.holes)
    assert all(h.distance(env.boundary.exterior) >= 0.2 for h in env.holes)


def test_random_environment_too_crowded():
    with pytest.raises(InvalidMapError, match='could not place'):
        random_environment(np.random.default_rng(0), width=2, height=2, num_holes=10,
                           size_range=(0.8, 0.9), max_attempts=20)


def test_random_environment_bad_parameters():
    with pytest.raises(InvalidMapError):
        random_environment(np.random.default_rng(0), width=-1)


def test_random_hole_is_simple():
    rng = np.random.default_rng(1)
    for n in range(3, 9):
        hole = random_hole(rng, (0.0, 0.0), 1.0, n)
        assert hole.is_valid and len(hole.exterior.coords) == n + 1
