"""The node over real DDS: node and client in separate processes."""
from __future__ import annotations

import time

import numpy as np
import pytest
from ambush_planner_msgs.msg import PolygonMap
from ambush_planner_msgs.srv import DispatchRoute, PlanRoute
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid as OccupancyGridMsg
from nav_msgs.srv import GetPlan
from rcl_interfaces.srv import SetParameters
from rclpy.parameter import Parameter
from scipy.stats import chisquare

from ambush_planner.continuous.cut import ambush_cut
from ambush_planner.environments import paper_example
from ambush_planner.geometry import turning_radius
from ambush_planner.routes import with_point_count
from ambush_planner.ros.conversions import (occupancy_grid_msg, path_points, polygon_map_msg,
                                            pose_stamped, quaternion_from_yaw)
from ambush_planner.sampled.maneuvers import ARC_STEP

from .harness import LATCHED, DiagnosticsListener, RosClient
from .maps import (CORRIDOR_GOAL, CORRIDOR_RADIUS, CORRIDOR_START, GOAL, OPTIMUM, RADIUS,
                   ROADBLOCK, START, corridor_map, crosses, end_corridor_map, in_free_space)

NODE = '/ambush_planner'
#: A coarse graph keeps these solves well under a second: three corridors, three routes.
PARAMETERS = {'ambush_radius': RADIUS, 'graph_spacing': 0.5, 'ambush_spacing': 0.5,
              'seed': 12345, 'log_dir': ''}


def pose(xy, frame='map') -> PoseStamped:
    return pose_stamped(xy, frame)


def plan_request(start=START, goal=GOAL, frame='map', radius=0.0, k=0,
                 length_ratio=0.0) -> PlanRoute.Request:
    return PlanRoute.Request(start=pose(start, frame), goal=pose(goal, frame),
                             ambush_radius=float(radius), num_ambushes=k,
                             max_length_ratio=float(length_ratio))


class MapPublisher:
    def __init__(self, client, topic='map', msg_type=OccupancyGridMsg):
        self.client = client
        self.pub = client.node.create_publisher(msg_type, topic, LATCHED)

    def publish(self, msg):
        self.pub.publish(msg)


def plan_when_map_arrives(client, request, timeout=20.0) -> PlanRoute.Response:
    """Plan, retrying while the (latched) map has not reached the node yet."""
    deadline = time.monotonic() + timeout
    while True:
        response = client.call(PlanRoute, f'{NODE}/plan_route', request)
        if response.error_code != PlanRoute.Response.NO_MAP or time.monotonic() > deadline:
            return response
        time.sleep(0.1)


@pytest.fixture
def planner(start_node, client):
    node = start_node(parameters=PARAMETERS)
    maps = MapPublisher(client)
    maps.publish(occupancy_grid_msg(corridor_map()))
    return node, client, maps


def test_plan_route_returns_a_certified_distribution(planner):
    _, client, _ = planner
    response = plan_when_map_arrives(client, plan_request())
    assert response.error_code == PlanRoute.Response.NONE, response.error_msg
    d = response.distribution
    probabilities = np.array([r.probability for r in d.routes])
    assert probabilities.sum() == pytest.approx(1.0, abs=1e-9)
    assert d.game_value == pytest.approx(OPTIMUM, abs=1e-7)      # derived in maps.py
    # RED's four-disc ring of maps.py only touches (the chain search keeps a margin), so the
    # plan is not proven: the certificate's lower bound is RED's best chain found (across the
    # three corridors, at most two discs each), which is RED's strategy.
    n = len(d.ambush_strategy)
    assert 4 < n <= 6 and d.certificate_gap == pytest.approx(d.game_value - 1 / n, abs=1e-9)
    assert [s.probability for s in d.ambush_strategy] == pytest.approx([1 / n] * n)
    assert d.guaranteed_value >= d.game_value
    assert d.num_vertices > 0 and d.num_edges > 0 and d.num_ambush_sites > 0
    assert d.ambush_radius == RADIUS and d.num_ambushes == 1
    assert d.header.frame_id == 'map' and d.plan_id
    assert sum(s.probability for s in d.ambush_strategy) == pytest.approx(1.0, abs=1e-6)
    for route in d.routes:
        points = path_points(route.path)
        assert np.allclose(points[0], START) and np.allclose(points[-1], GOAL)


def test_poses_at_a_corridor_s_ends_get_the_exact_routes_proven_by_red_s_chain(start_node,
                                                                               client):
    """Start and goal 0.05 m from the ends of a corridor 5R high: the plan is the three routes
    between poses at exactly 1/3 (the corridor's optimum, derived in tests/ros/maps.py), the
    certificate closed by RED's chain of three discs, which is RED's strategy."""
    start_node(parameters={'ambush_radius': CORRIDOR_RADIUS, 'seed': 12345, 'log_dir': ''})
    grid = end_corridor_map()
    MapPublisher(client).publish(occupancy_grid_msg(grid))
    response = plan_when_map_arrives(client, plan_request(CORRIDOR_START, CORRIDOR_GOAL))
    assert response.error_code == PlanRoute.Response.NONE, response.error_msg
    d = response.distribution
    assert d.game_value == pytest.approx(1 / 3, abs=1e-9) and d.certificate_gap <= 1e-9
    assert [r.probability for r in d.routes] == pytest.approx([1 / 3] * 3)
    assert [s.probability for s in d.ambush_strategy] == pytest.approx([1 / 3] * 3)
    for route in d.routes:
        points = path_points(route.path)
        assert np.allclose(points[0], CORRIDOR_START) and np.allclose(points[-1], CORRIDOR_GOAL)
        assert in_free_space(grid, points)


def test_dispatches_follow_the_distribution_and_stay_in_free_space(planner):
    _, client, _ = planner
    d = plan_when_map_arrives(client, plan_request()).distribution
    routes = [path_points(r.path) for r in d.routes]
    grid = corridor_map()
    counts = np.zeros(len(routes))
    for _ in range(200):
        response = client.call(DispatchRoute, f'{NODE}/dispatch',
                               DispatchRoute.Request(plan_id=d.plan_id))
        assert response.error_code == DispatchRoute.Response.NONE, response.error_msg
        assert response.plan_id == d.plan_id
        points = path_points(response.path)
        assert response.path.header.frame_id == 'map'
        assert np.allclose(points[0], START) and np.allclose(points[-1], GOAL)
        assert in_free_space(grid, points)
        # The path is its route with points added on its segments (one size for every draw).
        index = next(i for i, r in enumerate(routes)
                     if np.allclose(with_point_count(r, len(points)), points))
        assert response.probability == pytest.approx(d.routes[index].probability)
        counts[index] += 1
    expected = 200 * np.array([r.probability for r in d.routes])
    assert chisquare(counts, expected).pvalue > 1e-3


def test_dispatched_paths_face_along_the_route(planner):
    _, client, _ = planner
    d = plan_when_map_arrives(client, plan_request()).distribution
    path = client.call(DispatchRoute, f'{NODE}/dispatch',
                       DispatchRoute.Request(plan_id=d.plan_id)).path
    p0, p1 = path.poses[0].pose, path.poses[1].pose
    yaw = 2 * np.arctan2(p0.orientation.z, p0.orientation.w)
    step = np.array([p1.position.x - p0.position.x, p1.position.y - p0.position.y])
    assert np.allclose([np.cos(yaw), np.sin(yaw)], step / np.linalg.norm(step), atol=1e-6)


def test_a_plan_after_a_closure_avoids_it(planner):
    _, client, maps = planner
    first = plan_when_map_arrives(client, plan_request()).distribution
    assert any(crosses(path_points(r.path), ROADBLOCK) for r in first.routes)
    maps.publish(occupancy_grid_msg(corridor_map(closed=True)))
    deadline = time.monotonic() + 30
    new = first
    while new.plan_id == first.plan_id and time.monotonic() < deadline:   # the map arrives
        new = client.call(PlanRoute, f'{NODE}/plan_route', plan_request()).distribution
    assert new.game_value == pytest.approx(OPTIMUM, abs=1e-7)      # two corridors left: maps.py
    assert not any(crosses(path_points(r.path), ROADBLOCK) for r in new.routes)
    grid = corridor_map(closed=True)
    assert all(in_free_space(grid, path_points(r.path)) for r in new.routes)


def test_dispatch_by_plan_id_and_unknown_plan(planner):
    _, client, _ = planner
    d = plan_when_map_arrives(client, plan_request()).distribution
    named = client.call(DispatchRoute, f'{NODE}/dispatch', DispatchRoute.Request(plan_id=d.plan_id))
    assert named.error_code == DispatchRoute.Response.NONE and named.plan_id == d.plan_id
    unknown = client.call(DispatchRoute, f'{NODE}/dispatch', DispatchRoute.Request(plan_id='nope'))
    assert unknown.error_code == DispatchRoute.Response.UNKNOWN_PLAN
    assert 'nope' in unknown.error_msg


def test_get_plan_answers_nav2_style(planner):
    _, client, _ = planner
    plan_when_map_arrives(client, plan_request())
    response = client.call(GetPlan, f'{NODE}/get_plan',
                           GetPlan.Request(start=pose(START), goal=pose(GOAL), tolerance=0.0))
    points = path_points(response.plan)
    assert len(points) >= 2 and response.plan.header.frame_id == 'map'
    assert np.allclose(points[0], START) and np.allclose(points[-1], GOAL)
    assert in_free_space(corridor_map(), points)


def test_get_plan_moves_an_obstructed_goal_within_its_tolerance(planner):
    node, client, _ = planner
    plan_when_map_arrives(client, plan_request())
    inside = (8.0, 3.5)               # in the southern building (y 2.5-4): its north wall 0.5 m away

    def get_plan(tolerance):
        return client.call(GetPlan, f'{NODE}/get_plan', GetPlan.Request(
            start=pose(START), goal=pose(inside), tolerance=tolerance)).plan

    assert len(get_plan(0.0).poses) == 0
    assert len(get_plan(0.3).poses) == 0                          # no free point that close
    assert 'goal' in node.output() and 'tolerance of 0.3 m' in node.output()
    points = path_points(get_plan(1.0))
    end = points[-1]
    # The nearest free point: just north of the wall at y = 4 (cells of 0.25 m).
    assert abs(end[0] - inside[0]) < 1e-9 and 4.0 <= end[1] <= 4.0 + 0.25
    assert in_free_space(corridor_map(), points) and np.allclose(points[0], START)


def test_draws_from_os_entropy_differ_between_runs_and_follow_the_distribution(start_node,
                                                                             domain_id):
    # seed = -1 (deployment): two runs of the node on one map plan the same distribution (a
    # grid graph: no sampling) but draw different sequences; each follows the probabilities.
    sequences = []
    for run in range(2):
        node = start_node(parameters={**PARAMETERS, 'seed': -1})
        client = RosClient(domain_id, name=f'entropy_{run}')    # its own first-call warm-up
        MapPublisher(client).publish(occupancy_grid_msg(corridor_map()))
        d = plan_when_map_arrives(client, plan_request(), timeout=60).distribution
        routes = [path_points(r.path) for r in d.routes]
        drawn = []
        for _ in range(100):
            points = path_points(client.call(DispatchRoute, f'{NODE}/dispatch',
                                             DispatchRoute.Request(plan_id=d.plan_id)).path)
            drawn.append(next(i for i, r in enumerate(routes)
                              if np.allclose(with_point_count(r, len(points)), points)))
        counts = np.bincount(drawn, minlength=len(routes))
        assert chisquare(counts, 100 * np.array([r.probability for r in d.routes])).pvalue > 1e-3
        sequences.append(drawn)
        client.close()
        assert node.stop() == 0
    # Equal by chance with probability < max_p^100 (the largest route probability is < 1).
    assert sequences[0] != sequences[1]


def test_requests_in_another_frame_are_rejected(planner):
    _, client, _ = planner
    plan_when_map_arrives(client, plan_request())
    response = client.call(PlanRoute, f'{NODE}/plan_route', plan_request(frame='odom'))
    assert response.error_code == PlanRoute.Response.TF_ERROR
    assert "'odom'" in response.error_msg and "'map'" in response.error_msg


def test_request_radius_and_ambushes_override_the_parameters(planner):
    _, client, _ = planner
    response = plan_when_map_arrives(client, plan_request(radius=1.0, k=2))
    assert response.error_code == PlanRoute.Response.NONE, response.error_msg
    d = response.distribution
    assert d.num_ambushes == 2 and d.game_value == pytest.approx(2 * OPTIMUM, abs=1e-7)
    assert sum(s.probability for s in d.ambush_strategy) == pytest.approx(2.0, abs=1e-6)


def test_a_length_budget_bounds_the_expected_length_and_a_bad_one_is_refused(planner):
    """With a budget of the shortest path only the shortest paths are left, and they all run
    down the middle corridor, which one ambush covers: value 1. Without one: the optimum
    (tests/ros/maps.py)."""
    _, client, _ = planner
    tight = plan_when_map_arrives(client, plan_request(length_ratio=1.0))
    assert tight.error_code == PlanRoute.Response.NONE, tight.error_msg
    d = tight.distribution
    assert d.game_value == pytest.approx(1.0, abs=1e-7) and d.max_length_ratio == 1.0
    # The budget bounds the graph routes; the routes handed out (smoothed) drive no more.
    assert 0 < d.expected_length <= d.shortest_length * (1 + 1e-9)
    free = plan_when_map_arrives(client, plan_request()).distribution
    assert free.game_value == pytest.approx(OPTIMUM, abs=1e-7) and free.max_length_ratio == 0.0
    assert free.expected_length > free.shortest_length == pytest.approx(d.shortest_length)
    for ratio in (0.5, float('nan'), float('inf')):
        bad = plan_when_map_arrives(client, plan_request(length_ratio=ratio))
        assert bad.error_code == PlanRoute.Response.INVALID_REQUEST
        assert 'max_length_ratio' in bad.error_msg


def test_the_maneuver_lattice_hands_out_paths_the_vehicle_can_turn(start_node, client):
    """graph_type lattice: every path handed out leaves the start along the start pose's
    orientation and turns at radius >= min_turning_radius; the certificate closes, and the
    value is not below the map's optimum (tests/ros/maps.py: no routes do better)."""
    turn = 1.0
    start_node(parameters={**PARAMETERS, 'graph_type': 'lattice', 'min_turning_radius': turn})
    MapPublisher(client).publish(occupancy_grid_msg(corridor_map()))
    for yaw in (0.0, np.pi / 2):
        request = plan_request()
        request.start.pose.orientation = quaternion_from_yaw(yaw)
        response = plan_when_map_arrives(client, request, timeout=60)
        assert response.error_code == PlanRoute.Response.NONE, response.error_msg
        d = response.distribution
        assert OPTIMUM - 1e-7 <= d.game_value <= 1 + 1e-7 and d.certificate_gap <= 1e-7
        paths = [path_points(r.path) for r in d.routes]
        paths.append(path_points(client.call(DispatchRoute, f'{NODE}/dispatch',
                                             DispatchRoute.Request(plan_id=d.plan_id)).path))
        for points in paths:
            assert turning_radius(points) >= turn * (1 - 1e-6)
            assert np.allclose(points[[0, -1]], [START, GOAL])
            step = points[1] - points[0]
            assert abs(np.arctan2(step[1], step[0]) - yaw) <= ARC_STEP / 2 + 1e-6


def test_parameters_are_validated_on_set(planner):
    _, client, _ = planner

    def set_param(name, value):
        parameter = Parameter(name, value=value).to_parameter_msg()   # typed by the value
        request = SetParameters.Request(parameters=[parameter])
        return client.call(SetParameters, f'{NODE}/set_parameters', request).results[0]

    bad = set_param('graph_type', 'voronoi')
    assert not bad.successful and 'voronoi' in bad.reason
    assert not set_param('ambush_radius', -1.0).successful
    assert not set_param('map_frame', 'odom').successful          # read-only
    assert set_param('graph_type', 'prm').successful
    assert set_param('graph_type', 'lattice').successful
    assert not set_param('min_turning_radius', -1.0).successful
    switch = set_param('gap_sites', 'maybe')
    assert not switch.successful and 'auto, on, off' in switch.reason
    assert not set_param('site_rounds', -2).successful
    assert not set_param('max_length_ratio', 0.5).successful        # 0 or >= 1
    assert set_param('max_length_ratio', 1.5).successful


def solver_values(statuses: dict) -> dict:
    return {v.key: v.value for v in statuses['solver'].values}


def test_equal_requests_get_one_plan_and_a_repeat_the_stored_one(planner):
    """Plans are deterministic given their inputs: equal requests sent at once get one plan,
    and a later equal request is answered from the plan store (no new plan)."""
    _, client, _ = planner
    diagnostics = DiagnosticsListener(client)
    first = plan_when_map_arrives(client, plan_request())
    assert first.error_code == PlanRoute.Response.NONE, first.error_msg
    service = client.client(PlanRoute, f'{NODE}/plan_route')
    burst = [service.call_async(plan_request(k=2)) for _ in range(3)]
    assert client.spin_until(lambda: all(f.done() for f in burst), 120)
    answers = [f.result() for f in burst]
    assert all(a.error_code == PlanRoute.Response.NONE for a in answers)
    assert len({a.distribution.plan_id for a in answers}) == 1
    assert answers[0].distribution.plan_id != first.distribution.plan_id
    assert answers[0].distribution.game_value == pytest.approx(2 * OPTIMUM, abs=1e-7)
    again = client.call(PlanRoute, f'{NODE}/plan_route', plan_request())
    assert again.distribution.plan_id == first.distribution.plan_id
    assert again.distribution.routes == first.distribution.routes
    diagnostics.latest(client)                       # a report made after every answer:
    assert solver_values(diagnostics.latest(client))['plans'] == '2'


def test_a_map_over_max_map_cells_is_refused_and_a_smaller_one_kept(start_node, client):
    """``max_map_cells``: the corridor map has 64 x 40 = 2,560 cells; under a cap of 2,000 it is
    refused (with the cap in the reason) and the node keeps serving the last good map."""
    start_node(parameters=dict(PARAMETERS, max_map_cells=2000))
    diagnostics = DiagnosticsListener(client)
    maps = MapPublisher(client)
    small = corridor_map()
    small = type(small)(data=small.data[:, :48].copy(), resolution=small.resolution,
                        frame_id='map')                       # 48 x 40 = 1,920 cells
    maps.publish(occupancy_grid_msg(small))
    diagnostics.latest(client, lambda s: s['map'].message.startswith('map 48 x 40'))
    maps.publish(occupancy_grid_msg(corridor_map()))
    statuses = diagnostics.latest(client, lambda s: 'rejected' in s['map'].message)
    assert 'more than the cap of 2000' in statuses['map'].message
    response = client.call(PlanRoute, f'{NODE}/plan_route',
                           plan_request(goal=(small.bounds[2] - 1.0, GOAL[1])))
    assert response.error_code == PlanRoute.Response.NONE, response.error_msg


def test_polygon_map_is_planned_on(start_node, client):
    start_node(parameters=PARAMETERS)
    env = paper_example()
    MapPublisher(client, 'polygon_map', PolygonMap).publish(polygon_map_msg(env, 'map'))
    (x0, y0, x1, y1) = env.bounds
    src = np.asarray(env.source.interpolate(0.5, normalized=True).coords[0])
    dst = np.asarray(env.sink.interpolate(0.5, normalized=True).coords[0])
    centre = np.array([(x0 + x1) / 2, (y0 + y1) / 2])
    start = src + 0.3 * (centre - src) / np.linalg.norm(centre - src)
    goal = dst + 0.3 * (centre - dst) / np.linalg.norm(centre - dst)
    response = plan_when_map_arrives(client, plan_request(start=start, goal=goal, radius=1.3))
    assert response.error_code == PlanRoute.Response.NONE, response.error_msg
    # The routes hold against an ambush anywhere: never below the continuous optimum 1/l_R
    # (the paper's example at R = 1.3 m has l_R = 5).
    d = response.distribution
    assert 1 / ambush_cut(env, 1.3).l_R - 1e-9 <= d.game_value <= 1
    assert ambush_cut(env, 1.3).l_R == 5 and d.certificate_gap <= 1e-7


def test_dispatch_is_answered_during_a_long_solve(start_node, client):
    # The long solve takes 10-20 s alone; on a loaded machine, niced, it may pass the default
    # 60 s limit, which is not what this test is about.
    start_node(parameters=dict(PARAMETERS, solver_time_limit=240.0))
    MapPublisher(client).publish(occupancy_grid_msg(corridor_map(scale=2)))
    coarse = plan_when_map_arrives(client, plan_request())          # a plan to dispatch from
    assert coarse.error_code == PlanRoute.Response.NONE, coarse.error_msg
    # A much finer graph and site lattice (about 40 000 vertices) make the next plan take
    # seconds; we dispatch while it runs.
    fine = SetParameters.Request(parameters=[
        Parameter(name, value=value).to_parameter_msg()
        for name, value in (('graph_spacing', 0.06), ('ambush_spacing', 0.25))])
    assert all(r.successful for r in
               client.call(SetParameters, f'{NODE}/set_parameters', fine).results)
    client.wait_for_service(DispatchRoute, f'{NODE}/dispatch')
    slow = client.client(PlanRoute, f'{NODE}/plan_route').call_async(plan_request())
    started = time.monotonic()
    latencies = []
    while not slow.done() and time.monotonic() - started < 300:
        t0 = time.monotonic()
        response = client.call(DispatchRoute, f'{NODE}/dispatch',
                               DispatchRoute.Request(plan_id=coarse.distribution.plan_id))
        latencies.append(time.monotonic() - t0)
        assert response.error_code == DispatchRoute.Response.NONE
        client.executor.spin_once(timeout_sec=0.05)
    solve_seconds = time.monotonic() - started
    assert slow.done() and slow.result().error_code == PlanRoute.Response.NONE
    # Five or more dispatches answered while the plan ran, each in a small fraction of the
    # solve's time (a dispatch that waited for the solve would take about as long as it).
    assert len(latencies) >= 5, f'{len(latencies)} dispatches in a {solve_seconds:.2f} s solve'
    assert max(latencies) < solve_seconds / 4, \
        f'slowest dispatch {max(latencies):.3f} s during a {solve_seconds:.2f} s solve'
