"""Bring-up as an integrator does it: the node started with the installed parameter file."""
from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from ambush_planner_msgs.srv import DispatchRoute, PlanRoute
from lifecycle_msgs.msg import Transition
from lifecycle_msgs.srv import ChangeState, GetState

from ambush_planner.ros.conversions import occupancy_grid_msg
from ambush_planner.ros.parameters import PARAMETER_FILE

from ..disk import fill
from .maps import OPTIMUM, corridor_map
from .harness import DiagnosticsListener, level
from .test_node import NODE, PARAMETERS, MapPublisher, plan_request, plan_when_map_arrives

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
    assert d.game_value == pytest.approx(OPTIMUM, abs=1e-7)   # derived in maps.py


# --- the lifecycle, driven as a lifecycle manager drives it -----------------------------------
def change_state(client, transition: int) -> bool:
    request = ChangeState.Request()
    request.transition.id = transition
    return client.call(ChangeState, f'{NODE}/change_state', request, timeout=60).success


def state_of(client) -> str:
    return client.call(GetState, f'{NODE}/get_state', GetState.Request()).current_state.label


def serves(client, name: str) -> bool:
    return client.client(PlanRoute, name).service_is_ready()


def test_a_lifecycle_manager_configures_activates_deactivates_and_cleans_up(start_node, client):
    start_node(parameters={**PARAMETERS, 'autostart': False})
    diagnostics = DiagnosticsListener(client)
    assert client.spin_until(lambda: client.client(ChangeState, f'{NODE}/change_state')
                             .service_is_ready(), 30)
    assert state_of(client) == 'unconfigured'
    assert not serves(client, f'{NODE}/plan_route')
    assert change_state(client, Transition.TRANSITION_CONFIGURE)
    assert state_of(client) == 'inactive'
    # Configured but inactive: /diagnostics already reports, every part STALE; nothing served.
    statuses = diagnostics.latest(client)
    assert set(statuses) == {'map', 'solver', 'run log', 'mission', 'draws'}
    assert all(level(s) == 3 for s in statuses.values())
    assert not serves(client, f'{NODE}/plan_route')

    assert change_state(client, Transition.TRANSITION_ACTIVATE)
    assert state_of(client) == 'active'
    MapPublisher(client).publish(occupancy_grid_msg(corridor_map()))
    response = plan_when_map_arrives(client, plan_request())
    assert response.error_code == PlanRoute.Response.NONE, response.error_msg
    plan_id = response.distribution.plan_id
    statuses = diagnostics.latest(client, lambda s: level(s['map']) == 0)
    assert statuses['solver'].message.startswith('1 plans')
    assert level(statuses['draws']) == 1                    # seeded draws are predictable

    assert change_state(client, Transition.TRANSITION_DEACTIVATE)
    assert state_of(client) == 'inactive'
    assert client.spin_until(lambda: not serves(client, f'{NODE}/plan_route'), 30)
    # Activated again it serves the plans it kept.
    assert change_state(client, Transition.TRANSITION_ACTIVATE)
    again = client.call(DispatchRoute, f'{NODE}/dispatch', DispatchRoute.Request(plan_id=plan_id))
    assert again.error_code == DispatchRoute.Response.NONE and again.plan_id == plan_id

    assert change_state(client, Transition.TRANSITION_DEACTIVATE)
    assert change_state(client, Transition.TRANSITION_CLEANUP)
    assert state_of(client) == 'unconfigured'
    assert change_state(client, Transition.TRANSITION_UNCONFIGURED_SHUTDOWN)
    assert state_of(client) == 'finalized'


def test_configure_fails_with_the_reason_and_the_node_stays_unconfigured(start_node, client):
    node = start_node(parameters={**PARAMETERS, 'autostart': False, 'ambush_radius': -2.0})
    assert client.spin_until(lambda: client.client(ChangeState, f'{NODE}/change_state')
                             .service_is_ready(), 30)
    assert not change_state(client, Transition.TRANSITION_CONFIGURE)
    assert state_of(client) == 'unconfigured'
    assert 'cannot configure: parameter ambush_radius' in node.output()
    assert 'Traceback' not in node.output()


def test_autostart_on_a_full_disk_exits_with_a_message_not_a_traceback(start_node, small_disk):
    fill(small_disk)
    node = start_node(parameters={**PARAMETERS, 'log_dir': str(small_disk / 'logs')})
    code = node.process.wait(60)
    out = node.output()
    assert code == 1, out
    assert 'cannot configure' in out and 'No space left on device' in out, out
    assert 'Traceback' not in out
