"""The shipped SROS2 policy: only the vehicle's enclave may draw or read a realized path and
steer missions."""
import xml.etree.ElementTree as ET
from pathlib import Path

POLICY = Path(__file__).resolve().parents[1] / 'resource' / 'sros2' / 'ambush_planner.policy.xml'
DISPATCH, PATH = 'ambush_planner/dispatch', 'ambush_planner/dispatched_path'
GET_PLAN = 'ambush_planner/get_plan'          # returns a realization too
COMPUTE_ROUTE = 'ambush_planner/compute_route'  # the action's result holds one too
GOAL, CANCEL = 'goal_pose', 'ambush_planner/cancel_mission'     # they steer the vehicle


def rules() -> dict[str, dict[tuple[str, str], str]]:
    """enclave -> {(kind, fully qualified name): 'ALLOW' | 'DENY'}; ~ is the node's namespace."""
    root = ET.parse(POLICY).getroot()
    assert root.tag == 'policy' and root.get('version') == '0.2.0'
    out = {}
    for enclave in root.find('enclaves').findall('enclave'):
        table = {}
        for profile in enclave.find('profiles').findall('profile'):
            assert profile.get('ns') and profile.get('node')
            node = profile.get('node')
            for group in profile:
                assert group.tag in ('topics', 'services', 'actions')
                for kind, verdict in group.attrib.items():
                    assert verdict in ('ALLOW', 'DENY')
                    for item in group:
                        name = item.text.strip()
                        name = f'{node}/{name[2:]}' if name.startswith('~/') else name
                        table[(kind, name)] = verdict
        out[enclave.get('path')] = table
    return out


def allowed(table, kind, name) -> bool:
    return table.get((kind, name)) == 'ALLOW'


def test_only_the_vehicle_dispatches_and_reads_the_realization():
    table = rules()
    assert allowed(table['/cit/vehicle'], 'request', DISPATCH)
    assert allowed(table['/cit/vehicle'], 'subscribe', PATH)
    assert allowed(table['/cit/vehicle'], 'request', GET_PLAN)
    assert allowed(table['/cit/vehicle'], 'call', COMPUTE_ROUTE)
    for enclave, t in table.items():
        if enclave != '/cit/vehicle':
            assert not allowed(t, 'request', DISPATCH), enclave
            assert not allowed(t, 'request', GET_PLAN), enclave
            assert not allowed(t, 'call', COMPUTE_ROUTE), enclave
            assert not allowed(t, 'subscribe', PATH), enclave


def test_only_the_vehicle_starts_and_cancels_missions():
    table = rules()
    assert allowed(table['/cit/vehicle'], 'publish', GOAL)
    assert allowed(table['/cit/vehicle'], 'request', CANCEL)
    assert allowed(table['/cit/vehicle'], 'publish', 'vehicle_pose')
    for enclave, t in table.items():
        if enclave not in ('/cit/vehicle', '/cit/ambush_planner'):
            assert not allowed(t, 'publish', GOAL), enclave
            assert not allowed(t, 'request', CANCEL), enclave


def test_the_planner_serves_and_publishes_them():
    planner = rules()['/cit/ambush_planner']
    for service in ('plan_route', 'dispatch', 'get_plan', 'cancel_mission'):
        assert allowed(planner, 'reply', f'ambush_planner/{service}')
    for topic in ('route_distribution', 'dispatched_path', 'markers', 'mission_state'):
        assert allowed(planner, 'publish', f'ambush_planner/{topic}')
    assert allowed(planner, 'execute', COMPUTE_ROUTE)
    for topic in ('map', 'vehicle_pose', 'goal_pose'):
        assert allowed(planner, 'subscribe', topic)


def test_the_operator_sees_the_distribution_only():
    operator = rules()['/cit/operator']
    assert allowed(operator, 'subscribe', 'ambush_planner/route_distribution')
    assert operator[('request', DISPATCH)] == 'DENY'
    assert operator[('subscribe', PATH)] == 'DENY'
    assert operator[('call', COMPUTE_ROUTE)] == 'DENY'
    assert allowed(operator, 'subscribe', 'ambush_planner/mission_state')
