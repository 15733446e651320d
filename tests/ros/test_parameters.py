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


#: Each planning parameter, a value other than its default, the core setting it sets and how.
PLANNING = {
    'graph_type': ('prm', 'graph_type', 'prm'),
    'graph_spacing': (0.7, 'graph_spacing', 0.7),
    'min_turning_radius': (2.5, 'min_turning_radius', 2.5),
    'num_samples': (500, 'num_samples', 500),
    'ambush_spacing': (0.3, 'ambush_spacing', 0.3),
    'capture': ('nodes', 'capture', 'nodes'),
    'safe_radius': (3.0, 'safe_radius', 3.0),
    'gap_sites': ('on', 'gap_sites', True),
    'offset_vertices': ('off', 'offset_vertices', False),
    'site_rounds': (4, 'site_rounds', 4),
    'robust': ('on', 'robust', True),
    'max_length_ratio': (1.2, 'max_length_ratio', 1.2),
    'smoothing': (False, 'smoothing', False),
    'exact_routes': (False, 'exact_routes', False),
    'vehicle_radius': (0.4, 'vehicle_radius', 0.4),
    'occupied_threshold': (50, 'occupied_threshold', 50),
    'unknown_is_occupied': (False, 'unknown_is_occupied', False),
}
#: The parameters that act on the node rather than on a plan's settings, and the test over DDS
#: that shows each one's effect.
NODE_LEVEL = {
    'ambush_radius': ('test_node.py',
                      'test_request_radius_and_ambushes_override_the_parameters'),
    'num_ambushes': ('test_node.py',
                     'test_request_radius_and_ambushes_override_the_parameters'),
    'seed': ('test_node.py',
             'test_draws_from_os_entropy_differ_between_runs_and_follow_the_distribution'),
    'replan_on_map_update': (
        'test_mission_control.py',
        'test_with_replan_on_map_update_off_a_changed_map_is_not_replanned_on'),
    'goal_tolerance': ('test_mission_control.py',
                       'test_a_goal_starts_a_mission_from_the_vehicle_pose_and_arrival_ends_it'),
    'vehicle_pose_topic': ('test_mission_control.py',
                           'test_vehicle_pose_topic_names_where_the_pose_comes_from'),
    'log_dir': ('test_recorder.py',
                'test_an_unusable_log_dir_stops_the_node_with_a_clear_message'),
    'solver_time_limit': ('test_faults.py',
                          'test_a_solve_past_the_time_limit_is_a_timeout'),
    'map_frame': ('test_node.py',
                  'test_requests_in_another_frame_are_rejected'),
    'max_map_cells': ('test_node.py',
                      'test_a_map_over_max_map_cells_is_refused_and_a_smaller_one_kept'),
    'autostart': ('test_bringup.py',
                  'test_a_lifecycle_manager_configures_activates_deactivates_and_cleans_up'),
}


@pytest.mark.parametrize('name', sorted(PLANNING))
def test_each_planning_parameter_sets_its_core_setting(parameters, name):
    value, field, expected = PLANNING[name]
    assert value != SPECS[name].default
    before = settings(parameters)
    after = settings(parameters, **{name: value})
    assert getattr(after, field) == expected != getattr(before, field)
    changed = {f for f in before.__dataclass_fields__ if getattr(before, f) != getattr(after, f)}
    assert changed == {field}


def test_every_parameter_has_a_test_of_its_effect():
    assert set(PLANNING) | set(NODE_LEVEL) == set(SPECS)
    here = Path(__file__).parent
    for name, where in NODE_LEVEL.items():
        file, test = where
        assert f'def {test}(' in (here / file).read_text(), f'{name}: {file}::{test} is gone'
