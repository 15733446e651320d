"""Smoothing keeps the promise: no route enters a zone of the game more often, the value and
the guarantee do not rise, routes stay in the free space, and no turn is sharper than 100°."""
from __future__ import annotations

import numpy as np
import pytest
from shapely.geometry import LineString, Polygon

from ambush_planner.demo_map import demo_map
from ambush_planner.environments import corridor_with_hole, random_environment
from ambush_planner.errors import InvalidSettingsError
from ambush_planner.exposure import TOLERANCE as EXPOSURE_TOLERANCE
from ambush_planner.free_space import PolygonFreeSpace
from ambush_planner.sampled import SampledGameSettings, plan
from ambush_planner.sampled.smoothing import (MAX_TURN_DEG, SeparationCheck, ZoneCheck,
                                              smooth_route, turn_angles)

from ..ros.maps import GOAL, START, corridor_map

OPEN = PolygonFreeSpace(Polygon([(-1, -1), (11, -1), (11, 5), (-1, 5)]))


def test_turn_angles():
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    assert turn_angles(square) == pytest.approx([90, 90])
    assert turn_angles(np.array([[0, 0], [1, 0], [2, 0], [2, 0], [1, 0]], float)) == \
        pytest.approx([0, 180])


def test_a_shortcut_never_enters_a_zone_the_route_kept_out_of():
    # A detour 2 m around a site of reach 1 m: the straight line would pass through its zone.
    detour = np.array([[0, 0], [0, 2], [5, 2], [10, 2], [10, 0]], dtype=float)
    site = np.array([[5.0, 0.0]])
    for rule in ('segment', 'nodes'):
        smooth = smooth_route(detour, OPEN, ZoneCheck(site, 1.0, rule))
        dense = np.concatenate([np.linspace(a, b, 200) for a, b in zip(smooth, smooth[1:])])
        assert np.linalg.norm(dense - site, axis=1).min() > 1.0
        assert np.allclose(smooth[[0, -1]], detour[[0, -1]])
    # Without the site the detour becomes the straight line.
    straight = smooth_route(detour, OPEN, ZoneCheck(np.zeros((0, 2)), 1.0))
    assert straight.tolist() == [[0, 0], [10, 0]]


def test_a_separated_route_is_never_smoothed_within_the_separation_of_another():
    # The other route peaks at (5, 2); ours passes over the peak 2.6 m above it. The straight
    # line at y = 3 would pass 1 m from it.
    other = np.array([[0, 0], [4, 0], [5, 2], [6, 0], [10, 0]], dtype=float)
    ours = np.array([[0, 3], [2, 3], [3.5, 4.6], [6.5, 4.6], [8, 3], [10, 3]], dtype=float)
    assert LineString(ours).distance(LineString(other)) > 2.0
    for swing in (False, True):
        smooth = smooth_route(ours, OPEN, SeparationCheck([other], 2.0), swing=swing)
        assert LineString(smooth).distance(LineString(other)) > 2.0
        assert np.allclose(smooth[[0, -1]], ours[[0, -1]]) and len(smooth) < len(ours) + 4
    # Without the other route the detour becomes the straight line.
    assert smooth_route(ours, OPEN, SeparationCheck([], 2.0)).tolist() == [[0, 3], [10, 3]]


def test_a_corner_that_cannot_be_cut_is_swung_wide_when_asked():
    # A right angle around the corner of a square obstacle: the chamfer would cross it.
    space = PolygonFreeSpace(Polygon([(-1, -1), (11, -1), (11, 11), (-1, 11)],
                                     [[(0, 0), (4, 0), (4, 4), (0, 4)]]))
    corner = np.array([[2, 4.05], [4.05, 4.05], [4.05, 2]], dtype=float)
    none = SeparationCheck([], 2.0)
    assert turn_angles(smooth_route(corner, space, none)).max() == pytest.approx(90)
    swung = smooth_route(corner, space, none, swing=True)
    assert turn_angles(swung).max() <= MAX_TURN_DEG
    assert np.allclose(swung[[0, -1]], corner[[0, -1]])
    assert space.segments_free(swung[:-1], swung[1:]).all()


def test_a_corner_is_chamfered_into_moderate_turns():
    corner = np.array([[0, 0], [4, 0], [4, 4]], dtype=float)
    # A site inside the corner's reach keeps the shortcut out, not the chamfer.
    smooth = smooth_route(corner, OPEN, ZoneCheck(np.array([[2.0, 2.5]]), 1.4))
    assert turn_angles(smooth).max() <= MAX_TURN_DEG
    assert np.allclose(smooth[[0, -1]], corner[[0, -1]])


def _maps():
    grid, meta = demo_map()
    yield 'demo city', grid, dict(start=tuple(meta['start']), goal=tuple(meta['goal'])), 4.0
    yield 'corridors', corridor_map(), dict(start=START, goal=GOAL), 1.0
    yield 'polygon with a hole', corridor_with_hole(), {}, 0.8
    yield 'random polygons', random_environment(np.random.default_rng(3)), {}, 0.8


@pytest.mark.parametrize('name, world, ends, radius', list(_maps()), ids=lambda v: str(v)[:20])
def test_smoothed_routes_keep_the_value_and_turn_gently(name, world, ends, radius):
    # The LP's routes (on polygon maps the exact routes are smoothed their own way).
    rough = plan(world, SampledGameSettings(ambush_radius=radius, smoothing=False, seed=0,
                                            exact_routes=False), **ends)
    smooth = plan(world, SampledGameSettings(ambush_radius=radius, seed=0, exact_routes=False),
                  **ends)
    assert smooth.settings.smoothing and smooth.smoothed
    assert smooth.lp_value == pytest.approx(rough.lp_value, abs=1e-9)
    assert smooth.value <= rough.value + EXPOSURE_TOLERANCE     # both are bounds within it
    assert smooth.expected_length <= rough.expected_length + 1e-9
    assert len(smooth.routes) == len(rough.routes)
    zones = ZoneCheck(smooth.game.site_xy, smooth.settings.reach_m, smooth.settings.capture)
    space = _space(world, smooth)
    for r, s in zip(rough.routes, smooth.routes):
        assert r.probability == s.probability
        assert np.allclose(s.points[[0, -1]], r.points[[0, -1]])
        assert turn_angles(s.points).max(initial=0) <= MAX_TURN_DEG
        t = np.linspace(0.001, 0.999, 400)[None, :, None]   # route ends may touch segments
        inner = s.points[:-1, None] + t * (s.points[1:] - s.points[:-1])[:, None]
        assert space.contains(inner.reshape(-1, 2)).all()
        assert zones.no_more_entries(r.points, s.points)     # the promise, on the game's sites


def _space(world, plan_):
    from ambush_planner.sampled import make_world
    return make_world(world, plan_.settings).space


def test_smoothing_is_a_validated_setting():
    with pytest.raises(InvalidSettingsError, match='smoothing'):
        SampledGameSettings(ambush_radius=1.0, smoothing='yes')
