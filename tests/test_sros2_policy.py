"""The shipped SROS2 policy: only the vehicle's enclave may dispatch and read the realized path."""
import xml.etree.ElementTree as ET
from pathlib import Path

POLICY = Path(__file__).resolve().parents[1] / 'resource' / 'sros2' / 'ambush_planner.policy.xml'
DISPATCH, PATH = 'ambush_planner/dispatch', 'ambush_planner/dispatched_path'
GET_PLAN = 'ambush_planner/get_plan'          # returns a realization too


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
    for enclave, t in table.items():
        if enclave != '/cit/vehicle':
            assert not allowed(t, 'request', DISPATCH), enclave
            assert not allowed(t, 'request', GET_PLAN), enclave
            assert not allowed(t, 'subscribe', PATH), enclave


def test_the_planner_serves_and_publishes_them():
    planner = rules()['/cit/ambush_planner']
    for service in ('plan_route', 'dispatch', 'get_plan'):
        assert allowed(planner, 'reply', f'ambush_planner/{service}')
    for topic in ('route_distribution', 'dispatched_path', 'markers'):
        assert allowed(planner, 'publish', f'ambush_planner/{topic}')
    assert allowed(planner, 'subscribe', 'map')


def test_the_operator_sees_the_distribution_only():
    operator = rules()['/cit/operator']
    assert allowed(operator, 'subscribe', 'ambush_planner/route_distribution')
    assert operator[('request', DISPATCH)] == 'DENY'
    assert operator[('subscribe', PATH)] == 'DENY'
