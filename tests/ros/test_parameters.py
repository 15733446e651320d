"""Node parameters -> core settings (an in-process node; no DDS traffic needed)."""
from pathlib import Path

import pytest
import rclpy
import yaml
from rclpy.parameter import Parameter

from ambush_planner.ros.parameters import (PARAMETER_DOC, PARAMETER_FILE, SPECS, NodeParameters,
                                           parameter_file, with_table)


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


@pytest.fixture
def overridden(client):
    """A node started with ``ambush_radius: 4`` (an integer where the default is a float), as
    a YAML parameter file or ``-p ambush_radius:=4`` gives it."""
    node = rclpy.create_node('overridden', context=client.context,
                             parameter_overrides=[Parameter('ambush_radius', value=4)])
    yield node, NodeParameters(node)
    node.destroy_node()


def test_an_integer_is_accepted_where_a_float_is_declared(overridden):
    node, params = overridden
    assert params['ambush_radius'] == 4.0 and isinstance(params['ambush_radius'], float)
    assert node.set_parameters([Parameter('solver_time_limit', value=7)])[0].successful
    assert params['solver_time_limit'] == 7.0


@pytest.mark.parametrize('name, value, words', [
    ('ambush_radius', 'four', 'not a number'), ('ambush_radius', True, 'not a number'),
    ('num_ambushes', 2.5, 'type'), ('robust', 1, 'type'),
    ('graph_type', 'maze', 'not one of'), ('ambush_radius', 0, 'outside'),
])
def test_a_value_of_the_wrong_type_or_range_is_refused_with_the_reason(overridden, name, value,
                                                                       words):
    node, params = overridden
    result = node.set_parameters([Parameter(name, value=value)])[0]
    assert not result.successful and words in result.reason
    assert params['ambush_radius'] == 4.0


def test_the_parameter_file_and_the_documented_table_come_from_the_declarations():
    # Regenerate both with: .venv/bin/python -m ambush_planner.ros.parameters
    root = Path(__file__).resolve().parents[2]
    assert (root / PARAMETER_FILE).read_text() == parameter_file()
    doc = (root / PARAMETER_DOC).read_text()
    assert with_table(doc) == doc
    declared = yaml.safe_load(parameter_file())['/**']['ros__parameters']
    assert declared == {name: spec.default for name, spec in SPECS.items()}


def test_the_node_defaults_are_the_cores():
    """One set of defaults: the parameters' defaults give exactly the core's default settings
    (pure: no node), and the node's time limit is the core's."""
    from ambush_planner.ros.parameters import settings_from
    from ambush_planner.sampled import SampledGameSettings
    from ambush_planner.sampled.settings import DEFAULT_TIME_LIMIT
    defaults = {name: spec.default for name, spec in SPECS.items()}
    radius = defaults['ambush_radius']
    assert settings_from(defaults, ambush_radius=radius, num_ambushes=defaults['num_ambushes'],
                         seed=None) == SampledGameSettings(ambush_radius=radius)
    assert defaults['solver_time_limit'] == DEFAULT_TIME_LIMIT
