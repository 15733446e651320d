"""BLUE's offset vertices: curves at distances eps + j (2R + mu) from every obstacle, on polygon
maps and occupancy grids, and the sampled value they bring to 1/l_R on coarse graphs."""
from __future__ import annotations

import numpy as np
import pytest
import shapely

from ambush_planner.continuous.cut import ambush_cut
from ambush_planner.environments import corridor, corridor_with_hole, random_environment
from ambush_planner.free_space import GridFreeSpace, PolygonFreeSpace
from ambush_planner.sampled import SampledGameSettings, plan
from ambush_planner.sampled.offsets import (OFFSET_EPSILON, OFFSET_MARGIN, QUAD_SEGS,
                                            grid_offset_points,
                                            offset_levels, polygon_offset_points, resample)


def test_levels_are_eps_then_steps_of_2r_plus_margin():
    levels = offset_levels(0.5, 3, base=0.1)
    assert levels == pytest.approx([0.1 + OFFSET_EPSILON * 0.5,
                                    0.1 + OFFSET_EPSILON * 0.5 + (1 + OFFSET_MARGIN * 0.5),
                                    0.1 + OFFSET_EPSILON * 0.5 + 2 * (1 + OFFSET_MARGIN * 0.5)])
    assert offset_levels(0.5, 0).size == 0


def test_polygon_points_lie_on_some_obstacles_offset_curve_in_free_space():
    env = corridor_with_hole()
    radius, spacing = 0.8, 0.2
    levels = offset_levels(radius, 3)
    points = polygon_offset_points(env, env.free_space, radius, spacing, 3)
    assert points.shape[0] > 100
    free = PolygonFreeSpace(env.free_space)
    assert free.contains(points).all()
    obstacles = [env.top, env.bottom, *env.holes]
    d = np.stack([shapely.distance(o, shapely.points(points)) for o in obstacles])
    # Round offsets are drawn as chords outside the true curve, at most 0.5 % further out; the
    # innermost, mitred, has its corners up to 5 eps out (shapely's mitre limit).
    slack = np.array([4 * levels[0], *(5e-3 * levels[1:])])
    off = (d[:, :, None] >= levels - 1e-9) & (d[:, :, None] <= levels + slack + 1e-9)
    assert off.any(axis=(0, 2)).all()
    # Along x = 1, left of the hole: the curves of Bottom (y = 0) and Top (y = 6), each 2R + mu
    # (widened) from the previous one of its obstacle.
    across = np.sort(points[np.abs(points[:, 0] - 1.0) < 1e-9, 1])
    widen = 1 / np.cos(np.pi / (4 * QUAD_SEGS))
    drawn = np.array([levels[0], *(levels[1:] * widen)])
    assert across == pytest.approx(np.sort(np.concatenate([drawn, 6 - drawn])))
    assert np.diff(drawn).min() > 2 * radius


def test_grid_points_follow_the_distance_transform():
    free = np.ones((40, 60), dtype=bool)           # 6 x 4 m at 0.1 m, a block in the middle
    free[15:25, 25:35] = False
    space = GridFreeSpace(free, 0.1)
    points = grid_offset_points(space, 0.5, 0.1, levels=2)
    assert points.shape[0] > 50 and space.contains(points).mean() > 0.95
    # Distances (cell centre to nearest blocked cell centre, the map's outside blocked).
    blocked = np.argwhere(np.pad(~free, 1, constant_values=True))
    centres = (blocked[:, ::-1] - 0.5) * 0.1
    from scipy.spatial import cKDTree
    d = cKDTree(centres).query(points)[0]
    first, second = 0.15, 0.15 + 1.0 + max(OFFSET_MARGIN * 0.5, 0.025)
    assert np.all((np.abs(d - first) < 0.06) | (np.abs(d - second) < 0.06))
    assert grid_offset_points(GridFreeSpace(np.zeros((5, 5), dtype=bool), 0.1), 0.5, 0.1).size == 0


def test_resample_spaces_points_evenly_and_keeps_the_ends():
    line = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])
    points = resample(line, 0.3)
    steps = np.linalg.norm(np.diff(points, axis=0), axis=1)
    assert np.allclose(points[[0, -1]], line[[0, -1]])
    assert steps.max() <= 0.3 + 1e-9 and len(points) == 8


@pytest.mark.parametrize('seed', [3, 9])
def test_offsets_reach_one_over_l_r_where_a_coarse_grid_cannot(seed):
    """Four routes exactly 2R apart through the cut: the grid at R/3 finds three."""
    env = random_environment(np.random.default_rng([2024, seed]))
    radius = 0.8
    truth = 1 / ambush_cut(env, radius).l_R
    common = dict(ambush_radius=radius, graph_spacing=radius / 3, site_rounds=0,
                  exact_routes=False)
    grid = plan(env, SampledGameSettings(offset_vertices=False, **common))
    offsets = plan(env, SampledGameSettings(**common))
    assert grid.lp_value > truth * 1.05
    assert offsets.lp_value == pytest.approx(truth)
    assert offsets.num_vertices > grid.num_vertices


def test_corridor_routes_on_the_offsets_are_certified():
    env = corridor(10.0, 6.0)
    result = plan(env, SampledGameSettings(ambush_radius=0.8, graph_spacing=0.8,
                                           exact_routes=False))
    assert result.exact is None and result.value == pytest.approx(0.25)
    assert result.guaranteed_value == pytest.approx(0.25, abs=1e-3)
