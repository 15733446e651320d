"""Fail closed, over real DDS: a route whose record cannot be written is refused (LOG_FAILED)
and the node recovers by itself; abandoned solves stop; nothing on the wire tells which route
was drawn; a seed set at run time takes effect; the SROS2 policy covers every endpoint the
running node has; memory comes back after large inputs."""
from __future__ import annotations

import math
import os
import signal

import numpy as np
import pytest
from ambush_planner_msgs.srv import DispatchRoute, PlanRoute
from geometry_msgs.msg import Point32
from nav_msgs.srv import GetPlan
from rcl_interfaces.srv import SetParameters
from rclpy.parameter import Parameter
from rclpy.serialization import serialize_message

from ambush_planner.environments import paper_example
from ambush_planner.memory import resident_bytes
from ambush_planner.polygon import MAX_VERTICES
from ambush_planner.ros.conversions import occupancy_grid_msg, path_points, polygon_map_msg
from ambush_planner.routes import sample_index, with_point_count
from ambush_planner.runlog.reader import read_log

from ..disk import fill, make_room
from ..test_sros2_policy import rules
from .harness import DiagnosticsListener, level
from .maps import OPTIMUM, corridor_map
from .test_compute_route import children
from .test_node import (NODE, PARAMETERS, MapPublisher, plan_request, plan_when_map_arrives,
                        pose)

E = PlanRoute.Response
D = DispatchRoute.Response


def dispatch(client, plan_id: str) -> DispatchRoute.Response:
    return client.call(DispatchRoute, f'{NODE}/dispatch', DispatchRoute.Request(plan_id=plan_id))


def set_parameter(client, name: str, value) -> None:
    request = SetParameters.Request(parameters=[Parameter(name, value=value).to_parameter_msg()])
    result = client.call(SetParameters, f'{NODE}/set_parameters', request).results[0]
    assert result.successful, result.reason


def route_of(path, distribution) -> int:
    """The index of the distribution's route that ``path`` realizes."""
    points = path_points(path)
    matches = [i for i, r in enumerate(distribution.routes)
               if np.allclose(with_point_count(path_points(r.path), len(points)), points)]
    assert len(matches) == 1, matches
    return matches[0]


# --- records that cannot be written --------------------------------------------------------------
def test_a_full_disk_refuses_every_route_and_the_node_recovers_by_itself(start_node, client,
                                                                        small_disk):
    node = start_node(parameters={**PARAMETERS, 'log_dir': str(small_disk / 'logs')})
    diagnostics = DiagnosticsListener(client)
    MapPublisher(client).publish(occupancy_grid_msg(corridor_map()))
    planned = plan_when_map_arrives(client, plan_request())
    assert planned.error_code == E.NONE, planned.error_msg
    plan_id = planned.distribution.plan_id
    assert dispatch(client, plan_id).error_code == D.NONE

    fill(small_disk)
    refused = dispatch(client, plan_id)
    assert refused.error_code == D.LOG_FAILED, refused.error_msg
    assert 'not handed out' in refused.error_msg and 'MiB free' in refused.error_msg
    assert len(refused.path.poses) == 0
    other = client.call(PlanRoute, f'{NODE}/plan_route', plan_request(start=(1.0, 1.0)))
    assert other.error_code == E.LOG_FAILED, other.error_msg
    assert other.distribution.plan_id == '' and len(other.distribution.routes) == 0
    nav2 = client.call(GetPlan, f'{NODE}/get_plan', GetPlan.Request(start=pose((1.0, 9.0)),
                                                                     goal=pose((15.0, 5.0))))
    assert len(nav2.plan.poses) == 0
    log = diagnostics.latest(client, lambda s: level(s['run log']) == 2)['run log']
    assert 'LOG_FAILED' in log.message
    assert {v.key for v in log.values} >= {'free space (MiB)', 'last error'}

    make_room(small_disk)                        # nobody calls: the node finds out by itself
    diagnostics.latest(client, lambda s: level(s['run log']) < 2, timeout=30)   # (disk is small)
    again = dispatch(client, plan_id)
    assert again.error_code == D.NONE, again.error_msg
    assert node.stop() == 0
    assert 'Traceback' not in node.output()
    # What the log holds is exactly what was handed out: two dispatches, one plan.
    session, = (small_disk / 'logs').iterdir()
    recorded = read_log(session)
    assert [d.info.plan_id for d in recorded.dispatches] == [plan_id, plan_id]
    assert [p.info.plan_id for p in recorded.plans] == [plan_id]
    assert (session / 'metadata.yaml').exists()


# --- abandoned solves ------------------------------------------------------------------------------
def test_solves_whose_callers_were_answered_stop_and_free_the_queue(start_node, client):
    # Every plan on this fine graph runs into the 3 s limit (the LP alone: the routes between
    # poses would be a plan within it, some of the time); twelve distinct ones queue up. Their
    # callers are answered TIMEOUT at most limit + slack (8 s) after they asked; the solves still
    # queued or running then are stopped. Had they gone on, ten more would run to their limit
    # (over 30 s, with a fresh solver process after each): a light request right after, with a
    # 10 s limit (15 s with the slack), would time out behind them. Here it is served.
    start_node(parameters=dict(PARAMETERS, graph_spacing=0.05, ambush_spacing=0.05,
                               solver_time_limit=3.0, exact_routes=False))
    MapPublisher(client).publish(occupancy_grid_msg(corridor_map(scale=4)))
    assert plan_when_map_arrives(client, plan_request(start=(1.0, 4.5))).error_code == E.TIMEOUT
    service = client.client(PlanRoute, f'{NODE}/plan_route')
    pending = [service.call_async(plan_request(start=(1.0, 4.0 + 0.1 * i))) for i in range(12)]
    assert client.spin_until(lambda: all(f.done() for f in pending), timeout=120)
    assert {f.result().error_code for f in pending} == {E.TIMEOUT}
    for name, value in (('graph_spacing', 0.5), ('ambush_spacing', 0.5),
                        ('solver_time_limit', 10.0), ('exact_routes', True)):
        set_parameter(client, name, value)
    light = client.call(PlanRoute, f'{NODE}/plan_route', plan_request())
    assert light.error_code == E.NONE, light.error_msg
    assert light.distribution.game_value == pytest.approx(OPTIMUM, abs=1e-7)


# --- side channels -------------------------------------------------------------------------------
def test_every_dispatched_path_of_a_plan_has_one_size_on_the_wire(start_node, client):
    start_node(parameters=PARAMETERS)
    MapPublisher(client).publish(occupancy_grid_msg(corridor_map()))
    planned = plan_when_map_arrives(client, plan_request())
    d = planned.distribution
    assert len({len(r.path.poses) for r in d.routes}) > 1        # the routes differ in points
    paths = [dispatch(client, d.plan_id).path for _ in range(30)]
    assert len({route_of(p, d) for p in paths}) > 1
    assert len({len(serialize_message(p)) for p in paths}) == 1


def test_a_seed_set_at_run_time_starts_its_stream_of_draws(start_node, client):
    start_node(parameters=PARAMETERS)
    MapPublisher(client).publish(occupancy_grid_msg(corridor_map()))
    d = plan_when_map_arrives(client, plan_request()).distribution
    probabilities = np.array([r.probability for r in d.routes])
    for seed in (777, 4242):
        set_parameter(client, 'seed', seed)
        rng = np.random.default_rng(seed)
        expected = [sample_index(probabilities, rng) for _ in range(20)]
        drawn = [route_of(dispatch(client, d.plan_id).path, d) for _ in range(20)]
        assert drawn == expected, seed


def test_a_non_finite_orientation_is_refused(start_node, client):
    start_node(parameters=PARAMETERS)
    MapPublisher(client).publish(occupancy_grid_msg(corridor_map()))
    assert plan_when_map_arrives(client, plan_request()).error_code == E.NONE
    for value in (math.nan, math.inf):
        request = plan_request()
        request.goal.pose.orientation.z = value
        response = client.call(PlanRoute, f'{NODE}/plan_route', request)
        assert response.error_code == E.INVALID_REQUEST
        assert 'goal orientation is not finite' in response.error_msg


# --- the SROS2 policy against the running node ----------------------------------------------------
def test_the_sros2_policy_allows_every_endpoint_the_running_node_has(start_node, client):
    start_node(parameters=PARAMETERS)
    client.wait_for_service(PlanRoute, f'{NODE}/plan_route')
    graph = client.node
    wanted = f'{NODE}/compute_route/_action/send_goal'

    def endpoints():
        return {'reply': graph.get_service_names_and_types_by_node('ambush_planner', '/'),
                'publish': graph.get_publisher_names_and_types_by_node('ambush_planner', '/'),
                'subscribe': graph.get_subscriber_names_and_types_by_node('ambush_planner',
                                                                          '/')}
    assert client.spin_until(lambda: any(n == wanted for n, _ in endpoints()['reply']), 30)
    assert client.spin_until(lambda: any(n == '/diagnostics' for n, _ in
                                         endpoints()['publish']), 30)
    policy = rules()['/cit/ambush_planner']
    missing = []
    for kind, names in endpoints().items():
        for name, _ in names:
            name = name.lstrip('/')
            if '/_action/' in name:
                rule = ('execute', name.split('/_action/')[0])
            else:
                rule = (kind, name)
            if policy.get(rule) != 'ALLOW':
                missing.append(rule)
    assert not missing, missing


# --- memory ----------------------------------------------------------------------------------------
def solver_process(pid: int, lane: str) -> int:
    """The pid of node ``pid``'s solver process of ``lane``."""
    return next(child for child, name in children(pid).items() if name == f'ap-{lane}')


def test_memory_comes_back_after_a_huge_map_and_a_large_solve(start_node, client):
    node = start_node(parameters=PARAMETERS)
    maps = MapPublisher(client)
    maps.publish(occupancy_grid_msg(corridor_map()))
    assert plan_when_map_arrives(client, plan_request()).error_code == E.NONE
    baseline = resident_bytes(node.pid)
    solver = solver_process(node.pid, 'queries')
    solver_baseline = resident_bytes(solver)
    # A polygon map of 500,000 vertices, over the cap: rejected after it was received.
    huge = polygon_map_msg(paper_example(), 'map')
    huge.boundary.points = [Point32(x=float(math.cos(t)), y=float(math.sin(t)))
                            for t in np.linspace(0, 2 * np.pi, 5 * MAX_VERTICES)]
    polygons = MapPublisher(client, 'polygon_map', type(huge))
    polygons.publish(huge)
    assert client.spin_until(lambda: 'rejected polygon_map' in node.output(), 60)
    assert client.spin_until(lambda: resident_bytes(node.pid) <= 1.2 * baseline, 30), \
        (resident_bytes(node.pid), baseline)
    # A larger solve (a finer graph on the same map): its plan stays in the node's store, the
    # solver child comes back.
    set_parameter(client, 'graph_spacing', 0.3)
    set_parameter(client, 'ambush_spacing', 0.3)
    large = client.call(PlanRoute, f'{NODE}/plan_route', plan_request(start=(1.0, 9.0)),
                        timeout=120)
    assert large.error_code == E.NONE, large.error_msg
    solver_now = solver_process(node.pid, 'queries')
    assert resident_bytes(solver_now) <= 1.2 * solver_baseline, \
        (solver_now, solver, resident_bytes(solver_now), solver_baseline)
    assert node.process.poll() is None
    os.kill(node.pid, signal.SIGINT)
    assert node.process.wait(30) == 0
