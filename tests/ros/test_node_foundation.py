"""The node answers over DDS, from another process, with the custom service types."""
from ambush_planner_msgs.srv import DispatchRoute, PlanRoute


def test_plan_route_before_any_map_answers_no_map(start_node, client):
    node = start_node()
    response = client.call(PlanRoute, '/ambush_planner/plan_route', PlanRoute.Request())
    assert node.process.poll() is None, node.output()
    assert response.error_code == PlanRoute.Response.NO_MAP
    assert 'map' in response.error_msg


def test_dispatch_before_any_plan_answers_no_plan(start_node, client):
    start_node()
    response = client.call(DispatchRoute, '/ambush_planner/dispatch', DispatchRoute.Request())
    assert response.error_code == DispatchRoute.Response.NO_PLAN
    assert response.error_msg
