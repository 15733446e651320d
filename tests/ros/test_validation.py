"""Map message validation: each defect is rejected with its reason; a fuzz run of 6,000
generated messages reaches every check, accepts every valid map and lets no exception but
InvalidMapError escape."""
from __future__ import annotations

import array
import math

import numpy as np
import pytest
from ambush_planner_msgs.msg import PolygonMap
from geometry_msgs.msg import Point, Point32, Polygon
from hypothesis import HealthCheck, event, given, settings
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
# Each generated message is a valid map with at most one defect drawn on purpose, from a list
# that names every check of the validators, or (one draw in 15 or 16) fields of arbitrary values.
# A valid map must be accepted, a defect refused with InvalidMapError naming it, and arbitrary
# fields refused or accepted but never raise anything else. The defects are drawn uniformly:
# with --hypothesis-show-statistics every defect of either map kind is reached by 4-10 % of the
# examples, valid maps by 6-10 % and arbitrary fields by 5-11 %.
floats32 = st.floats(width=32, allow_nan=True, allow_infinity=True)
small = st.floats(min_value=-20, max_value=20, allow_nan=False, width=32)
not_finite = st.sampled_from([math.nan, math.inf, -math.inf])

#: Occupancy-grid defects and the words of the refusal.
GRID_DEFECTS = {
    'empty frame': 'empty header.frame_id', 'other frame': 'not map_frame',
    'zero width': 'is empty', 'zero height': 'is empty', 'over the cap': 'more than the cap',
    'data length': 'data has', 'resolution': 'resolution', 'origin position': 'origin position',
    'orientation not finite': 'orientation is not finite',
    'not a unit quaternion': 'not a unit quaternion', 'tilted': 'tilted',
    'rotated': 'rotated maps are not supported', 'cell value': 'occupancy values must be',
}


@st.composite
def occupancy_messages(draw) -> tuple[OccupancyGridMsg, str | None]:
    """A message and its defect (None: valid; 'arbitrary': fields of any value)."""
    defect = draw(st.sampled_from([None, 'arbitrary', *GRID_DEFECTS]))
    width, height = draw(st.integers(1, 12)), draw(st.integers(1, 12))
    msg = OccupancyGridMsg()
    msg.header.frame_id = 'map'
    msg.info.width, msg.info.height = width, height
    msg.info.resolution = draw(st.floats(1e-3, 10.0))
    msg.data = array.array('b', draw(st.lists(st.integers(-1, 100), min_size=width * height,
                                              max_size=width * height)))
    o = msg.info.origin
    o.position.x, o.position.y = draw(small), draw(small)
    o.orientation.w = 1.0
    if defect == 'empty frame':
        msg.header.frame_id = ''
    elif defect == 'other frame':
        msg.header.frame_id = draw(st.sampled_from(['odom', 'map ', 'base_link']))
    elif defect == 'zero width':
        msg.info.width = 0
    elif defect == 'zero height':
        msg.info.height = 0
    elif defect == 'over the cap':
        msg.info.width, msg.info.height = draw(st.tuples(st.integers(4001, 2**32 - 1),
                                                          st.integers(4001, 2**32 - 1)))
    elif defect == 'data length':
        msg.data.extend([0] * draw(st.integers(1, 5)))
    elif defect == 'resolution':
        msg.info.resolution = draw(st.one_of(not_finite, st.floats(-10, 1e-7)))
    elif defect == 'origin position':
        setattr(o.position, draw(st.sampled_from('xyz')), draw(not_finite))
    elif defect == 'orientation not finite':
        setattr(o.orientation, draw(st.sampled_from('xyzw')), draw(not_finite))
    elif defect == 'not a unit quaternion':
        o.orientation.w = draw(st.one_of(st.floats(0, 0.99), st.floats(1.01, 100)))
    elif defect == 'tilted':
        angle = draw(st.floats(0.01, math.pi - 0.01))
        setattr(o.orientation, draw(st.sampled_from('xy')), math.sin(angle / 2))
        o.orientation.w = math.cos(angle / 2)
    elif defect == 'rotated':
        yaw = draw(st.floats(0.01, 2 * math.pi - 0.01))
        o.orientation.z, o.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    elif defect == 'cell value':
        msg.data[draw(st.integers(0, width * height - 1))] = draw(st.one_of(
            st.integers(-128, -2), st.integers(101, 127)))
    elif defect == 'arbitrary':
        msg.header.frame_id = draw(st.sampled_from(['map', '', 'odom']))
        msg.info.width, msg.info.height = draw(st.integers(0, 2**32 - 1)), draw(st.integers(0, 2**32 - 1))
        msg.data = array.array('b', draw(st.binary(max_size=40)))
        msg.info.resolution = draw(floats32)
        o.position.x, o.position.y, o.position.z = (draw(st.floats()) for _ in range(3))
        o.orientation.x, o.orientation.y, o.orientation.z, o.orientation.w = (
            draw(st.floats()) for _ in range(4))
    return msg, defect


#: Polygon-map defects and the words of the refusal.
POLYGON_DEFECTS = {
    'empty frame': 'empty header.frame_id', 'other frame': 'not map_frame',
    'boundary of 2 vertices': 'needs at least 3', 'hole of 2 vertices': 'needs at least 3',
    'self-intersecting boundary': 'not a simple polygon', 'hole outside': 'not inside',
    'holes intersect': 'intersect', 'source off the boundary': 'does not lie on the boundary',
    'sink off the boundary': 'does not lie on the boundary', 'vertex not finite': 'not finite',
    'source touches a hole': 'touches hole', 'source meets sink': 'must be disjoint',
    'zero-length sink': 'zero length', 'over the vertex cap': 'more than the cap',
}
#: The vertex cap the fuzz validates against (the node's is much larger).
FUZZ_VERTEX_CAP = 60


@st.composite
def polygon_messages(draw) -> tuple[PolygonMap, str | None]:
    """A W x H rectangle with up to 4 disjoint square holes in a row, source and sink on the left
    and right sides; then at most one defect (see :data:`POLYGON_DEFECTS`)."""
    defect = draw(st.sampled_from([None, 'arbitrary', *POLYGON_DEFECTS]))
    w, h = draw(st.floats(6, 20)), draw(st.floats(4, 10))
    msg = PolygonMap()
    msg.header.frame_id = 'map'
    msg.boundary = polygon([(0, 0), (w, 0), (w, h), (0, h)])
    count = draw(st.integers(1 if defect in ('hole outside', 'holes intersect',
                                             'source touches a hole') else 0, 4))
    step = (w - 2) / max(count, 1)
    side = min(step * 0.6, h / 3)
    holes = [[(1 + i * step, h / 2 - side / 2), (1 + i * step + side, h / 2 - side / 2),
              (1 + i * step + side, h / 2 + side / 2), (1 + i * step, h / 2 + side / 2)]
             for i in range(count)]
    source = [(0.0, h * 0.2), (0.0, h * 0.8)]
    sink = [(w, h * 0.2), (w, h * 0.8)]
    if defect == 'empty frame':
        msg.header.frame_id = ''
    elif defect == 'other frame':
        msg.header.frame_id = 'odom'
    elif defect == 'boundary of 2 vertices':
        msg.boundary = polygon([(0, 0), (w, 0)])
    elif defect == 'hole of 2 vertices':
        holes.append([(w / 2, 0.5), (w / 2 + 0.5, 0.5)])
    elif defect == 'self-intersecting boundary':
        msg.boundary = polygon([(0, 0), (w, h), (w, 0), (0, h)])
    elif defect == 'hole outside':
        holes[0] = [(x + w + 5, y) for x, y in holes[0]]
    elif defect == 'holes intersect':
        holes.append([(x + side / 2, y + side / 4) for x, y in holes[0]])
    elif defect == 'source off the boundary':
        source[0] = (draw(st.floats(0.5, w - 0.5)), h / 2)
    elif defect == 'sink off the boundary':
        sink[1] = (draw(st.floats(0.5, w - 0.5)), 0.3 * h)
    elif defect == 'vertex not finite':
        which = draw(st.sampled_from(['boundary', 'source', 'sink']))
        if which == 'boundary':
            msg.boundary = polygon([(0, 0), (draw(not_finite), 0), (w, h), (0, h)])
        else:
            (source if which == 'source' else sink)[0] = (draw(not_finite), 1.0)
    elif defect == 'source touches a hole':
        holes[0] = [(0.0, h * 0.4), (side, h * 0.4), (side, h * 0.6), (0.0, h * 0.6)]
    elif defect == 'source meets sink':
        source, sink = [(0.0, h * 0.2), (0.0, h * 0.8)], [(0.0, h * 0.8), (0.0, h * 0.9)]
    elif defect == 'zero-length sink':
        sink = [(w, h / 2), (w, h / 2)]
    elif defect == 'over the vertex cap':
        holes += [[(w / 2 + 0.01 * i, 0.2), (w / 2 + 0.01 * i + 0.005, 0.2),
                   (w / 2 + 0.01 * i, 0.3)] for i in range(FUZZ_VERTEX_CAP // 3)]
    msg.holes = [polygon(hole) for hole in holes]
    msg.source_a, msg.source_b = (Point(x=float(x), y=float(y), z=0.0) for x, y in source)
    msg.sink_a, msg.sink_b = (Point(x=float(x), y=float(y), z=0.0) for x, y in sink)
    if defect == 'arbitrary':
        def ring(max_size):
            return polygon(draw(st.lists(st.tuples(st.one_of(small, floats32),
                                                   st.one_of(small, floats32)), max_size=max_size)))
        msg.boundary = ring(8)
        msg.holes = [ring(6) for _ in range(draw(st.integers(0, 3)))]
        msg.source_a, msg.source_b, msg.sink_a, msg.sink_b = (
            Point(x=float(draw(st.one_of(small, floats32))),
                  y=float(draw(st.one_of(small, floats32))), z=0.0) for _ in range(4))
    return msg, defect


FUZZ = settings(max_examples=3000, deadline=None, derandomize=True,
                suppress_health_check=list(HealthCheck))


@FUZZ
@given(occupancy_messages())
def test_fuzz_occupancy_grid_validation(case):
    msg, defect = case
    event(f'defect: {defect}')
    if defect is None:
        grid = occupancy_grid_from_msg(msg, map_frame='map')
        assert grid.data.size == msg.info.width * msg.info.height
        assert grid.data.ravel().tolist() == list(msg.data)
        return
    try:
        grid = occupancy_grid_from_msg(msg, map_frame='map')
    except InvalidMapError as exc:
        assert defect == 'arbitrary' or GRID_DEFECTS[defect] in str(exc), (defect, str(exc))
        return
    assert defect == 'arbitrary', f'{defect} was accepted'
    assert grid.data.size == msg.info.width * msg.info.height


@FUZZ
@given(polygon_messages())
def test_fuzz_polygon_map_validation(case):
    msg, defect = case
    event(f'defect: {defect}')
    if defect is None:
        env = polygon_environment_from_msg(msg, map_frame='map', max_vertices=FUZZ_VERTEX_CAP)
        assert len(env.holes) == len(msg.holes) and env.free_space.area > 0
        return
    try:
        env = polygon_environment_from_msg(msg, map_frame='map', max_vertices=FUZZ_VERTEX_CAP)
    except InvalidMapError as exc:
        assert defect == 'arbitrary' or POLYGON_DEFECTS[defect] in str(exc), (defect, str(exc))
        return
    assert defect == 'arbitrary', f'{defect} was accepted'
    assert env.free_space.area > 0
