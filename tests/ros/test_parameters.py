"""Node parameters -> core settings (an in-process node; no DDS traffic needed)."""
import pytest
import rclpy
from rclpy.parameter import Parameter

from ambush_planner.ros.parameters import NodeParameters


@pytest.fixture
def parameters(client):
    node = rclpy.create_node('parameters_under_test', context=client.context)
    yield node, NodeParameters(node)
    node.destroy_node()


def settings(parameters, **values):
    node, params = parameters
    node.set_parameters([Parameter(name, value=value) for name, value in values.items()])
    return params.settings(ambush_radius=2.0, num_ambushes=1, seed=3)


def test_defaults_leave_the_map_kind_to_decide(parameters):
    s = settings(parameters)
    assert (s.gap_sites, s.offset_vertices, s.site_rounds) == (None, None, None)
    assert s.gap_sites_on(True) and not s.gap_sites_on(False)
    assert s.site_rounds_for(True) > 0 and s.site_rounds_for(False) == 0


def test_switches_and_rounds_are_passed_on(parameters):
    s = settings(parameters, gap_sites='off', offset_vertices='on', site_rounds=4)
    assert (s.gap_sites, s.offset_vertices, s.site_rounds) == (False, True, 4)
    assert not s.gap_sites_on(True) and s.offset_vertices_on(False)
    assert settings(parameters, site_rounds=0).site_rounds_for(True) == 0
