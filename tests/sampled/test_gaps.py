"""Gaps between obstacles and RED's sites C_ik on them: polygon maps (critical graph and cut),
occupancy grids (distance transform), and the sampled value they keep from falling below 1/l_R."""
from __future__ import annotations

import numpy as np
import pytest

from ambush_planner.continuous.cut import ambush_count, ambush_cut
from ambush_planner.environments import corridor_with_hole, random_environment, two_holes_in_series
from ambush_planner.free_space import GridFreeSpace
from ambush_planner.geometry import point_segment_distance
from ambush_planner.occupancy import OccupancyGrid
from ambush_planner.sampled import SampledGameSettings, plan
from ambush_planner.sampled.gaps import Gaps, gap_sites, grid_gaps, polygon_gaps

PLAIN = dict(offset_vertices=False, site_rounds=0, exact_routes=False)   # the LP alone


def covered(gaps: Gaps, sites: np.ndarray, radius: float) -> bool:
    """Every point of every gap lies within R of a site (dense sampling)."""
    t = np.linspace(0, 1, 501)
    for a, b in zip(gaps.a, gaps.b):
        pts = a + t[:, None] * (b - a)
        d = np.linalg.norm(pts[:, None, :] - sites[None], axis=2).min(axis=1)
        if not np.all(d <= radius * (1 + 1e-9)):
            return False
    return True


def test_polygon_gaps_hold_the_cut_and_its_sites_are_theorem_iii2s_points():
    env = two_holes_in_series(gaps=(1.0, 1.5, 2.0))
    radius = 0.6
    cut = ambush_cut(env, radius)
    gaps = polygon_gaps(env, radius)
    assert gaps.cut_count == cut.l_R
    for segment in cut.segments:
        a, b = (np.asarray(c) for c in (segment.coords[0], segment.coords[-1]))
        hit = (np.linalg.norm(gaps.a - a, axis=1) + np.linalg.norm(gaps.b - b, axis=1) < 1e-9) | \
              (np.linalg.norm(gaps.a - b, axis=1) + np.linalg.norm(gaps.b - a, axis=1) < 1e-9)
        assert hit.any()
    sites = gap_sites(gaps, radius)
    counts = [ambush_count(s, radius) for s in gaps.lengths]
    assert sites.shape == (sum(counts), 2)
    # Each site lies on its gap, and the closed discs cover every gap.
    owner = np.repeat(np.arange(len(counts)), counts)
    assert np.all(point_segment_distance(sites, gaps.a[owner], gaps.b[owner]) < 1e-9)
    assert covered(gaps, sites, radius)


def test_vehicle_radius_shortens_the_gaps():
    env = corridor_with_hole(hole=(4.0, 2.0, 6.0, 3.0))
    plain, inflated = polygon_gaps(env, 0.8), polygon_gaps(env, 0.8, vehicle_radius=0.25)
    assert sorted(np.round(inflated.lengths, 9)) == pytest.approx(
        sorted(np.round(plain.lengths - 0.5, 9)))
    # Gaps of 2 m below the hole and 3 m above: 2 + 2 ambushes; inflated, 1.5 m and 2.5 m: 1 + 2.
    assert plain.cut_count == 4 and inflated.cut_count == 3


def test_grid_gaps_find_the_narrowest_passage_between_blocks():
    data = np.zeros((40, 60), dtype=np.int8)        # 6 x 4 m at 0.1 m
    data[5:35, 10:20] = 100                          # two blocks 1.2 m apart
    data[5:35, 32:42] = 100
    space = GridFreeSpace(OccupancyGrid(data, 0.1).free_mask(), 0.1)
    gaps = grid_gaps(space)
    assert gaps.cut_count is None
    across = np.abs(gaps.b - gaps.a)
    between = (np.minimum(gaps.a[:, 0], gaps.b[:, 0]) > 1.9) & \
              (np.maximum(gaps.a[:, 0], gaps.b[:, 0]) < 3.3) & (across[:, 0] > across[:, 1])
    assert between.sum() == 1
    assert gaps.lengths[between][0] == pytest.approx(1.2, abs=0.15)
    # Block to map border: 0.5 m below and above each block, 1 m left of the first.
    assert gaps.lengths.min() == pytest.approx(0.5, abs=0.15)
    assert grid_gaps(GridFreeSpace(np.ones((10, 10), dtype=bool), 0.1)).a.shape == (0, 2)


@pytest.mark.parametrize('seed', [5, 11])
def test_gap_sites_keep_the_value_from_falling_below_one_over_l_r(seed):
    """Gaps just under 2R (0.971 and 0.98 x 2R in these environments): a lattice of sites
    misses the lens where one disc covers the gap, Theorem III.2's points do not."""
    env = random_environment(np.random.default_rng([2024, seed]))
    radius = 0.8
    truth = 1 / ambush_cut(env, radius).l_R
    common = dict(ambush_radius=radius, graph_spacing=radius / 8, **PLAIN)
    lattice = plan(env, SampledGameSettings(gap_sites=False, **common))
    with_gaps = plan(env, SampledGameSettings(**common))
    assert lattice.lp_value < truth - 0.02
    assert with_gaps.lp_value >= truth - 1e-9
    assert with_gaps.num_ambush_sites > lattice.num_ambush_sites


def test_grids_get_gap_sites_only_when_asked():
    data = np.zeros((30, 40), dtype=np.int8)
    data[10:20, 15:25] = 100
    grid = OccupancyGrid(data, 0.25)
    kwargs = dict(start=(1.0, 3.5), goal=(9.0, 3.5))
    common = dict(ambush_radius=0.8, graph_spacing=0.4, exact_routes=False)    # the LP's sites
    default = plan(grid, SampledGameSettings(**common), **kwargs)
    asked = plan(grid, SampledGameSettings(gap_sites=True, **common), **kwargs)
    assert asked.game.site_xy.shape[0] > default.game.site_xy.shape[0]
    assert asked.lp_value >= default.lp_value - 1e-9
