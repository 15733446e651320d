"""Bring-up as an integrator does it: the node started with the installed parameter file."""
from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from ambush_planner_msgs.srv import PlanRoute

from ambush_planner.ros.conversions import occupancy_grid_msg
from ambush_planner.ros.parameters import PARAMETER_FILE

from .maps import corridor_map
from .test_node import MapPublisher, plan_request, plan_when_map_arrives

ROOT = Path(__file__).resolve().parents[2]


def parameter_file(tmp_path: Path, **changes: object) -> Path:
    """The installed parameter file with ``changes`` written in as YAML would have them."""
    doc = yaml.safe_load((ROOT / PARAMETER_FILE).read_text())
    doc['/**']['ros__parameters'].update(changes)
    path = tmp_path / 'ambush_planner.yaml'
    path.write_text(yaml.safe_dump(doc))
    return path


def test_the_node_starts_from_the_parameter_file_with_an_integer_for_a_float(start_node, client,
                                                                             tmp_path):
    # ambush_radius: 1 is an integer where the default is a float; rclpy alone would refuse it.
    params = parameter_file(tmp_path, ambush_radius=1, graph_spacing=0.5, ambush_spacing=0.5,
                            seed=12345)
    assert 'ambush_radius: 1\n' in params.read_text()
    start_node(args=['--ros-args', '--params-file', str(params)])
    MapPublisher(client).publish(occupancy_grid_msg(corridor_map()))
    response = plan_when_map_arrives(client, plan_request())          # radius 0: the parameter
    assert response.error_code == PlanRoute.Response.NONE, response.error_msg
    d = response.distribution
    assert d.ambush_radius == 1.0
    assert d.game_value == pytest.approx(1 / 3, abs=1e-7)     # three corridors, as in test_node
