"""Hand-built and random polygonal environments, rasterized maps, districts, reward layers."""
import numpy as np
import pytest
from scipy import ndimage

from ambush_planner.environments import (corridor_with_hole, district, hole_touching_top,
                                         named_environments, random_environment, random_hole,
                                         rasterize, rectangle, reward_blocks,
                                         two_holes_in_series)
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


def test_rasterize_a_corridor_with_a_hole():
    # The hole (4, 2)-(6, 3) covers 4 x 2 cell centres of 0.5 m.
    grid, start, goal = rasterize(corridor_with_hole(), 0.5)
    assert grid.data.shape == (12, 20) and grid.origin == (0.0, 0.0, 0.0)
    assert np.count_nonzero(grid.data == 100) == 8
    assert np.all(grid.data[4:6, 8:12] == 100)
    assert start == pytest.approx((0.25, 3.0)) and goal == pytest.approx((9.75, 3.0))


@pytest.mark.parametrize('seed', range(3))
def test_district(seed):
    grid, start, goal = district(np.random.default_rng(seed), side=400.0, resolution=1.0)
    free = grid.data == 0
    assert free.shape == (400, 400) and set(np.unique(grid.data)) == {0, 100}
    # Streets along every edge, start and goal on crossings near opposite corners.
    assert free[0].all() and free[-1].all() and free[:, 0].all() and free[:, -1].all()
    assert grid.values_at(np.array([start[0], goal[0]]), np.array([start[1], goal[1]])).max() == 0
    assert max(start) <= 16 and min(goal) >= 400 - 16
    # Blocks are rectangles of at most 100 m a side (the last in a row or column may be shorter).
    labels, count = ndimage.label(~free)
    assert count >= 4
    for box in ndimage.find_objects(labels):
        rows, cols = box
        assert rows.stop - rows.start <= 100 and cols.stop - cols.start <= 100
        assert np.all(labels[box] > 0)


def test_reward_blocks():
    layer = reward_blocks(np.random.default_rng(0), 5.0, 3.0, low=0.95, block=1.0)
    assert layer.data.shape == (3, 5) and layer.resolution == 1.0
    assert layer.data.min() >= 95 and layer.data.max() <= 100
    with pytest.raises(InvalidMapError):
        reward_blocks(np.random.default_rng(0), 5.0, 3.0, low=0.5, high=0.4)
