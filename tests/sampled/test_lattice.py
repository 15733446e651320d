"""The maneuver lattice: routes a vehicle with a minimum turning radius can drive, solved and
certified like every other graph."""
from __future__ import annotations

import numpy as np
import pytest

from ambush_planner.continuous.cut import ambush_cut
from ambush_planner.demo_map import demo_map
from ambush_planner.environments import paper_example
from ambush_planner.errors import InvalidSettingsError, NoPathError
from ambush_planner.geometry import turning_radius
from ambush_planner.occupancy import OccupancyGrid
from ambush_planner.sampled import SampledGameSettings, plan
from ambush_planner.sampled.maneuvers import ARC_STEP, TURN_FACTOR

#: An L-shaped corridor of width W (m): north from the start, then east to the goal.
W = 2.0
L_START, L_GOAL = (5.0, 4.0), (26.0, 25.0)


def l_corridor() -> OccupancyGrid:
    res = 0.25
    data = np.full((120, 120), 100, dtype=np.int8)
    for x0, x1, y0, y1 in ((4.0, 4.0 + W, 2.0, 26.0), (4.0, 28.0, 26.0 - W, 26.0)):
        data[int(y0 / res):int(y1 / res), int(x0 / res):int(x1 / res)] = 0
    return OccupancyGrid(data=data, resolution=res, origin=(0.0, 0.0, 0.0), frame_id='map')


def lattice_settings(radius: float, turn: float, **more) -> SampledGameSettings:
    return SampledGameSettings(ambush_radius=radius, graph_type='lattice',
                               min_turning_radius=turn, **more)


def assert_drivable(result, turn: float) -> None:
    assert result.graph.kind == 'lattice' and not result.smoothed
    assert result.certificate.gap <= 1e-7
    for route in result.routes:
        assert turning_radius(route.points) >= turn * (1 - 1e-9)


@pytest.mark.parametrize('turn', [4.0, 6.0])
def test_demo_city_routes_turn_no_tighter_than_the_radius_and_hold_the_grid_value(turn):
    """Three streets 14 m apart join the depot to the bank: l_R = 3, and no set of routes
    does better than 1/3 against an ambush anywhere. The grid attains it; the lattice, whose
    routes are a subset of what the van could drive, cannot do better, and on these streets
    (4.5-6 m wide) it turns at radius 6 m and still attains it."""
    grid, meta = demo_map()
    ends = dict(start=tuple(meta['start']), goal=tuple(meta['goal']))
    free = plan(grid, SampledGameSettings(ambush_radius=4.0), **ends)
    assert free.value == pytest.approx(1 / 3, abs=1e-9)
    driven = plan(grid, lattice_settings(4.0, turn), **ends)
    assert_drivable(driven, turn)
    assert driven.value >= free.value - 1e-9
    assert driven.value == pytest.approx(1 / 3, abs=1e-9)
    assert driven.graph.spacing == pytest.approx(turn / (round(turn / (TURN_FACTOR * 4 / 3))
                                                         * TURN_FACTOR))


def test_a_corridor_narrower_than_the_turn_has_no_drivable_route():
    """A point vehicle turns the corner of an L-shaped corridor of width W at radius at most
    W (2 + sqrt 2) = 6.83 m (the arc tangent to both outer walls through the inner corner)."""
    corridor = l_corridor()
    ends = dict(start=L_START, goal=L_GOAL)
    with pytest.raises(NoPathError, match='lattice graph'):
        plan(corridor, lattice_settings(1.5, 10.0), **ends)
    # A tight enough turn gets round: one corridor narrower than 2R, so every route is caught.
    driven = plan(corridor, lattice_settings(1.5, 1.5), **ends)
    assert_drivable(driven, 1.5)
    assert driven.value == pytest.approx(1.0, abs=1e-9)
    assert np.allclose(driven.routes[0].points[[0, -1]], [L_START, L_GOAL])


def test_polygon_map_segments_are_crossed_along_a_heading_and_the_value_is_exact():
    """The paper's example at R = 1 m: l_R = 5, so the optimum is 1/5, reached with turns of
    radius 1 m."""
    env = paper_example()
    driven = plan(env, lattice_settings(1.0, 1.0, seed=0))
    assert_drivable(driven, 1.0)
    assert ambush_cut(env, 1.0).l_R == 5
    assert driven.value == pytest.approx(1 / 5, abs=1e-9)
    for route in driven.routes:            # from the source segment to the sink segment
        assert env.source.distance(shapely_point(route.points[0])) <= 1e-9
        assert env.sink.distance(shapely_point(route.points[-1])) <= 1e-9


def shapely_point(xy):
    from shapely.geometry import Point
    return Point(*xy)


def test_lattice_settings_are_validated():
    with pytest.raises(InvalidSettingsError, match='min_turning_radius'):
        lattice_settings(1.0, 0.0)
    with pytest.raises(InvalidSettingsError, match='offset vertices'):
        lattice_settings(1.0, 1.0, offset_vertices=True)
    s = lattice_settings(1.0, 2.0)
    assert not s.smoothing_on and s.smoothing            # smoothing would break the turns
    assert not s.offset_vertices_on(polygon_map=True)
    assert SampledGameSettings(ambush_radius=3.0, graph_type='lattice').min_turning_radius_m == 3.0


@pytest.mark.parametrize('heading', [0.0, np.pi / 2, -np.pi / 2, 0.3])
def test_a_start_heading_is_where_every_route_leaves_to(heading):
    """With the vehicle's heading at the start, every route leaves along it (the first chord
    of a turn of radius M lies within half an arc step of the tangent) and still turns at
    radius >= M everywhere; the value cannot beat the free-heading plan's."""
    grid, meta = demo_map()
    ends = dict(start=tuple(meta['start']), goal=tuple(meta['goal']))
    free = plan(grid, lattice_settings(4.0, 4.0), **ends)
    facing = plan(grid, lattice_settings(4.0, 4.0), start_heading=heading, **ends)
    assert_drivable(facing, 4.0)
    assert facing.value >= free.value - 1e-9
    for route in facing.routes:
        d = route.points[1] - route.points[0]
        off = np.angle(np.exp(1j * (np.arctan2(d[1], d[0]) - heading)))
        assert abs(off) <= ARC_STEP / 2 + 1e-9
        assert np.allclose(route.points[0], ends['start'])


def test_a_vehicle_facing_a_wall_it_cannot_turn_away_from_has_no_route():
    """The depot's yard is 5 m wide: facing west, 1 m from its wall, a van that turns at
    radius 4 m and drives forward only cannot get out."""
    grid, meta = demo_map()
    with pytest.raises(NoPathError, match='facing 180 degrees'):
        plan(grid, lattice_settings(4.0, 4.0), start=tuple(meta['start']),
             goal=tuple(meta['goal']), start_heading=np.pi)
    with pytest.raises(InvalidSettingsError, match='start_heading'):
        plan(grid, lattice_settings(4.0, 4.0), start=tuple(meta['start']),
             goal=tuple(meta['goal']), start_heading=float('nan'))
