"""Map message validation: each defect is rejected with its reason; a fuzz run of 10,000
generated messages lets no exception but InvalidMapError escape."""
from __future__ import annotations

import array
import math

import numpy as np
import pytest
from ambush_planner_msgs.msg import PolygonMap
from geometry_msgs.msg import Point, Point32, Polygon
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from nav_msgs.msg import OccupancyGrid as OccupancyGridMsg

from ambush_planner.environments import paper_example
from ambush_planner.errors import InvalidMapError
from ambush_planner.occupancy import OccupancyGrid
from ambush_planner.polygon import PolygonEnvironment
from ambush_planner.ros.conversions import occupancy_grid_msg, polygon_map_msg
from ambush_planner.ros.validation import occupancy_grid_from_msg, polygon_environment_from_msg


def grid_msg(width=4, height=3, resolution=0.5, frame='map') -> OccupancyGridMsg:
    data = np.zeros((height, width), dtype=np.int8)
    data[1, 2] = 100
    msg = occupancy_grid_msg(OccupancyGrid(data=data, resolution=resolution, frame_id=frame))
    return msg


def test_a_good_map_converts_exactly():
    grid = occupancy_grid_from_msg(grid_msg(), map_frame='map')
    assert grid.data.shape == (3, 4) and grid.data[1, 2] == 100 and grid.resolution == 0.5


def defect(**changes):
    msg = grid_msg()
    for path, value in changes.items():
        target = msg
        *parents, leaf = path.split('__')
        for name in parents:
            target = getattr(target, name)
        setattr(target, leaf, value)
    return msg


@pytest.mark.parametrize('msg, words', [
    (defect(header__frame_id=''), 'empty header.frame_id'),
    (defect(header__frame_id='odom'), "frame 'odom'"),
    (defect(info__width=0), 'empty'),
    (defect(info__height=0), 'empty'),
    (defect(info__width=2**32 - 1, info__height=2**32 - 1), 'more than the cap'),
    (defect(info__width=5), 'data has 12 values'),
    (defect(info__resolution=float('nan')), 'resolution'),
    (defect(info__resolution=float('inf')), 'resolution'),
    (defect(info__resolution=1e-9), 'resolution'),
    (defect(info__origin__position__x=float('nan')), 'origin position is not finite'),
    (defect(info__origin__position__y=float('inf')), 'origin position is not finite'),
    (defect(info__origin__orientation__w=2.0), 'not a unit quaternion'),
    (defect(info__origin__orientation__w=0.0), 'not a unit quaternion'),
    (defect(info__origin__orientation__z=float('nan')), 'orientation is not finite'),
])
def test_defective_maps_are_rejected_with_the_reason(msg, words):
    with pytest.raises(InvalidMapError, match=words.replace('(', r'\(').replace(')', r'\)')):
        occupancy_grid_from_msg(msg, map_frame='map')


def test_the_cell_cap_is_checked_before_the_data():
    msg = defect(info__width=10_000, info__height=10_000)    # 1e8 cells, 12 values of data
    with pytest.raises(InvalidMapError, match='more than the cap of 16000000'):
        occupancy_grid_from_msg(msg)
    with pytest.raises(InvalidMapError, match='more than the cap of 5'):
        occupancy_grid_from_msg(grid_msg(), max_cells=5)


def test_values_out_of_range_are_rejected():
    msg = grid_msg()
    msg.data[0] = -7
    with pytest.raises(InvalidMapError, match='-1'):
        occupancy_grid_from_msg(msg)


def polygon(points) -> Polygon:
    return Polygon(points=[Point32(x=float(x), y=float(y), z=0.0) for x, y in points])


def test_a_good_polygon_map_converts():
    env = paper_example()
    back = polygon_environment_from_msg(polygon_map_msg(env, 'map'), map_frame='map')
    assert back.to_dict() == PolygonEnvironment.from_dict(env.to_dict()).to_dict() or \
        back.free_space.symmetric_difference(env.free_space).area < 1e-6


def polygon_defect(**kw) -> PolygonMap:
    base = PolygonMap()
    base.header.frame_id = 'map'
    base.boundary = polygon([(0, 0), (10, 0), (10, 6), (0, 6)])
    base.holes = [polygon([(4, 2), (6, 2), (6, 4), (4, 4)])]
    base.source_a, base.source_b = Point(x=0.0, y=1.0), Point(x=0.0, y=5.0)
    base.sink_a, base.sink_b = Point(x=10.0, y=1.0), Point(x=10.0, y=5.0)
    for name, value in kw.items():
        setattr(base, name, value)
    return base


@pytest.mark.parametrize('msg, words', [
    (polygon_defect(boundary=polygon([(0, 0), (10, 0)])), 'at least 3'),
    (polygon_defect(holes=[polygon([(4, 2), (6, 2)])]), 'hole 0 has 2 vertices'),
    (polygon_defect(boundary=polygon([(0, 0), (10, 6), (10, 0), (0, 6)])), 'not a simple polygon'),
    (polygon_defect(holes=[polygon([(14, 2), (16, 2), (16, 4), (14, 4)])]), 'not inside'),
    (polygon_defect(source_a=Point(x=3.0, y=3.0)), 'source segment does not lie on the boundary'),
    (polygon_defect(sink_b=Point(x=float('nan'), y=1.0)), 'not finite'),
    (polygon_defect(boundary=polygon([(0, 0), (float('inf'), 0), (10, 6)])), 'not finite'),
])
def test_defective_polygon_maps_are_rejected(msg, words):
    with pytest.raises(InvalidMapError, match=words):
        polygon_environment_from_msg(msg, map_frame='map')


def test_polygon_vertex_cap():
    msg = polygon_defect()
    with pytest.raises(InvalidMapError, match='more than the cap of 5'):
        polygon_environment_from_msg(msg, max_vertices=5)


# --- fuzz ----------------------------------------------------------------------------------
floats32 = st.floats(width=32, allow_nan=True, allow_infinity=True)
small = st.floats(min_value=-20, max_value=20, allow_nan=False, width=32)


@st.composite
def occupancy_messages(draw) -> OccupancyGridMsg:
    msg = OccupancyGridMsg()
    msg.header.frame_id = draw(st.sampled_from(['map', '', 'odom', 'map ']))
    shape_kind = draw(st.sampled_from(['consistent', 'random']))
    width = draw(st.integers(0, 12)) if shape_kind == 'consistent' else draw(st.integers(0, 2**32 - 1))
    height = draw(st.integers(0, 12)) if shape_kind == 'consistent' else draw(st.integers(0, 2**32 - 1))
    msg.info.width, msg.info.height = width, height
    n = width * height if shape_kind == 'consistent' and draw(st.booleans()) else draw(st.integers(0, 40))
    msg.data = array.array('b', draw(st.binary(min_size=n, max_size=n)))
    msg.info.resolution = draw(st.one_of(floats32, st.just(0.05)))
    o = msg.info.origin
    o.position.x, o.position.y, o.position.z = (draw(st.one_of(st.floats(), st.just(0.0)))
                                                 for _ in range(3))
    o.orientation.x, o.orientation.y, o.orientation.z, o.orientation.w = draw(st.one_of(
        st.tuples(st.floats(), st.floats(), st.floats(), st.floats()),
        st.just((0.0, 0.0, 0.0, 1.0)),
        st.floats(-math.pi, math.pi).map(lambda a: (0.0, 0.0, math.sin(a / 2), math.cos(a / 2)))))
    return msg


@st.composite
def polygon_messages(draw) -> PolygonMap:
    def ring(max_size):
        return polygon(draw(st.lists(st.tuples(st.one_of(small, floats32), st.one_of(small, floats32)),
                                     max_size=max_size)))
    msg = PolygonMap()
    msg.header.frame_id = draw(st.sampled_from(['map', '']))
    msg.boundary = draw(st.one_of(st.just(polygon([(0, 0), (10, 0), (10, 6), (0, 6)])),
                                  st.builds(lambda: ring(8))))
    msg.holes = draw(st.lists(st.one_of(st.just(polygon([(4, 2), (6, 2), (6, 4), (4, 4)])),
                                        st.builds(lambda: ring(6))), max_size=3))

    def point():
        x, y = draw(st.one_of(st.tuples(small, small), st.sampled_from(
            [(0.0, 1.0), (0.0, 5.0), (10.0, 1.0), (10.0, 5.0)]), st.tuples(floats32, floats32)))
        return Point(x=float(x), y=float(y), z=0.0)
    msg.source_a, msg.source_b, msg.sink_a, msg.sink_b = point(), point(), point(), point()
    return msg


FUZZ = settings(max_examples=6000, deadline=None, derandomize=True,
                suppress_health_check=list(HealthCheck))


@FUZZ
@given(occupancy_messages())
def test_fuzz_occupancy_grid_validation(msg):
    try:
        grid = occupancy_grid_from_msg(msg, map_frame='map')
    except InvalidMapError:
        return
    assert grid.data.size == msg.info.width * msg.info.height


@settings(FUZZ, max_examples=4000)
@given(polygon_messages())
def test_fuzz_polygon_map_validation(msg):
    try:
        env = polygon_environment_from_msg(msg, map_frame='map')
    except InvalidMapError:
        return
    assert env.free_space.area > 0
