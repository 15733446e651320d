"""Logged messages to core maps without ROS: the same maps as the node's conversions."""
from __future__ import annotations

import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message

from ambush_planner.environments import paper_example
from ambush_planner.errors import InvalidMapError
from ambush_planner.ros import conversions, validation
from ambush_planner.runlog import MessageDefinitions, messages
from ambush_planner.runlog.layout import OCCUPANCY_GRID, PATH, POLYGON_MAP
from ambush_planner.runlog.reader import decode

from ..ros.maps import corridor_map


def decoded(type_name: str, msg):
    return decode(type_name, serialize_message(msg), MessageDefinitions().full_text(type_name))


def received(msg):
    """``msg`` as a subscriber gets it (through CDR: float32 fields rounded)."""
    return deserialize_message(serialize_message(msg), type(msg))


def test_occupancy_grids_equal_the_nodes_conversion():
    msg = conversions.occupancy_grid_msg(corridor_map(closed=True))
    msg.info.origin.position.x, msg.info.origin.position.y = -3.25, 1.5
    ours = messages.occupancy_grid(decoded(OCCUPANCY_GRID, msg))
    nodes = validation.occupancy_grid_from_msg(received(msg))
    assert np.array_equal(ours.data, nodes.data) and ours.data.dtype == nodes.data.dtype
    assert (ours.resolution, ours.origin, ours.frame_id) == \
        (nodes.resolution, nodes.origin, nodes.frame_id)


def test_polygon_maps_equal_the_nodes_conversion():
    msg = conversions.polygon_map_msg(paper_example(), 'map')
    ours = messages.polygon_environment(decoded(POLYGON_MAP, msg))
    assert ours.to_dict() == validation.polygon_environment_from_msg(received(msg)).to_dict()


def test_paths_give_their_points():
    points = np.array([[1.0, 5.0], [2.5, 5.25], [15.0, 5.0]])
    msg = conversions.path_msg(points, 'map')
    assert np.array_equal(messages.path_points(decoded(PATH, msg)), conversions.path_points(msg))


def test_a_bad_origin_is_an_invalid_map():
    msg = conversions.occupancy_grid_msg(corridor_map())
    msg.info.origin.orientation.w = 0.5
    with pytest.raises(InvalidMapError, match='unit quaternion'):
        messages.occupancy_grid(decoded(OCCUPANCY_GRID, msg))
