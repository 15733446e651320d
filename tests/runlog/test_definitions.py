"""Complete message definitions as rosbag2 writes them, and their type hashes."""
from __future__ import annotations

import pytest
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from ambush_planner.runlog.definitions import (DELIMITER, MessageDefinitions, dependencies,
                                               split_service)
from ambush_planner.runlog.errors import DefinitionNotFoundError
from ambush_planner.runlog.layout import (OCCUPANCY_GRID, PATH, PLAN_ROUTE_EVENT, POLYGON_MAP,
                                          ROUTE_DISTRIBUTION)

MESSAGE_TYPES = [OCCUPANCY_GRID, POLYGON_MAP, ROUTE_DISTRIBUTION, PATH]


@pytest.fixture(scope='module')
def definitions():
    return MessageDefinitions()


def sections(text: str) -> list[tuple[str, str]]:
    """``(name, text)`` of each definition in a full text (the first has name '')."""
    parts = text.split('\n' + DELIMITER)
    out = [('', parts[0])]
    for part in parts[1:]:
        header, _, body = part.partition('\n')
        assert header.startswith('MSG: ')
        out.append((header[len('MSG: '):], body))
    return out


def test_full_text_is_the_msg_then_each_dependency_once_depth_first_in_sorted_order(definitions):
    text = definitions.full_text(OCCUPANCY_GRID)
    parts = sections(text)
    own = (definitions.share_dir('nav_msgs') / 'msg' / 'OccupancyGrid.msg').read_text()
    assert parts[0][1] == own
    # MapMetaData < std_msgs/Header; Time is written under MapMetaData and not again for Header.
    assert [name for name, _ in parts[1:]] == [
        'nav_msgs/MapMetaData', 'builtin_interfaces/Time', 'geometry_msgs/Pose',
        'geometry_msgs/Point', 'geometry_msgs/Quaternion', 'std_msgs/Header']
    assert DELIMITER == '=' * 80 + '\n'


@pytest.mark.parametrize('type_name', MESSAGE_TYPES)
def test_rosbags_parses_the_text_and_gets_the_ros_type_hash(definitions, type_name):
    store = get_typestore(Stores.EMPTY)
    store.register(get_types_from_msg(definitions.full_text(type_name), type_name))
    expected = definitions.type_hash(type_name)
    assert expected.startswith('RIHS01_')
    assert store.hash_rihs01(type_name) == expected    # the same fields, types and names


def test_the_service_event_is_rosidls_implicit_message(definitions):
    parts = dict(sections(definitions.full_text(PLAN_ROUTE_EVENT)))
    assert parts[''] == ('service_msgs/ServiceEventInfo info\n'
                         'ambush_planner_msgs/PlanRoute_Request[<=1] request\n'
                         'ambush_planner_msgs/PlanRoute_Response[<=1] response\n')
    srv = (definitions.share_dir('ambush_planner_msgs') / 'srv' / 'PlanRoute.srv').read_text()
    request, response = split_service(srv)
    assert parts['ambush_planner_msgs/PlanRoute_Request'] == request
    assert parts['ambush_planner_msgs/PlanRoute_Response'] == response
    assert 'ambush_planner_msgs/RouteDistribution' in parts
    assert definitions.type_hash(PLAN_ROUTE_EVENT).startswith('RIHS01_')


def test_dependencies_skip_comments_constants_and_primitives():
    text = ('# a comment naming Foo bar\nuint8 MODE=1\nPose pose  # trailing words\n'
            'geometry_msgs/Point[] points\nstd_msgs/Header[<=3] headers\nstring<=5 name\n'
            'float64[9] covariance\n')
    assert dependencies(text, 'geometry_msgs') == ['geometry_msgs/Point', 'geometry_msgs/Pose',
                                                   'std_msgs/Header']


def test_a_package_not_in_the_index_is_a_clear_error(tmp_path):
    with pytest.raises(DefinitionNotFoundError, match='nope_msgs.*ament index'):
        MessageDefinitions(prefixes=[tmp_path]).full_text('nope_msgs/msg/Thing')
    assert MessageDefinitions(prefixes=[tmp_path]).type_hash('nope_msgs/msg/Thing') == ''


def test_a_type_without_a_definition_file_is_a_clear_error(definitions):
    with pytest.raises(DefinitionNotFoundError, match='NoSuchType'):
        definitions.full_text('nav_msgs/msg/NoSuchType')
