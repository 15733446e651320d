"""Missions over real DDS: the node in its own process, the vehicle and the operator here."""
from __future__ import annotations

import time

import numpy as np
import pytest
from ambush_planner_msgs.msg import MissionState
from ambush_planner_msgs.srv import CancelMission, DispatchRoute, PlanRoute
from nav_msgs.srv import GetPlan
from rcl_interfaces.srv import SetParameters
from rclpy.parameter import Parameter
from visualization_msgs.msg import Marker, MarkerArray

from ambush_planner.geometry import turning_radius
from ambush_planner.occupancy import OccupancyGrid
from ambush_planner.ros.conversions import occupancy_grid_msg, path_points
from ambush_planner.routes import with_point_count
from ambush_planner.runlog.reader import read_log
from ambush_planner.sampled.maneuvers import ARC_STEP

from .harness import LATCHED, wait_for_map
from .maps import GOAL, OPTIMUM, RESOLUTION, START, corridor_map, crosses, in_free_space
from .missions import NODE, PARAMETERS, MapStream, Vehicle
from .test_node import MapPublisher, plan_request, pose

S = MissionState


def start_mission(start_node, client, **parameters):
    """A node (``parameters`` over the missions' defaults) on the three-corridor map and a
    vehicle at START that was sent to GOAL and has its first path."""
    node = start_node(parameters={**PARAMETERS, **parameters})
    stream = MapStream(client)
    stream.publish()
    van = Vehicle(client)
    van.wait_until_heard(START)
    van.go_to(GOAL)
    van.wait_for_paths(1)
    return node, stream, van


@pytest.fixture
def mission(start_node, client):
    """A node on the three-corridor map and a vehicle at START that was sent to GOAL."""
    node, stream, van = start_mission(start_node, client)
    return node, client, stream, van


def close_corridor_of(path: np.ndarray) -> tuple[OccupancyGrid, tuple[float, float, float, float]]:
    """The corridor map with the corridor that ``path`` takes at x = 8 m closed (x in [7, 9])."""
    grid = corridor_map()
    y = path[np.argmin(np.abs(path[:, 0] - 8.0)), 1]
    y0, y1 = (0.0, 2.5) if y < 2.5 else (4.0, 6.0) if y < 6.0 else (7.5, 10.0)
    box = (7.0, 9.0, y0, y1)
    data = np.array(grid.data)
    data[int(y0 / RESOLUTION):int(y1 / RESOLUTION), int(7 / RESOLUTION):int(9 / RESOLUTION)] = 100
    return OccupancyGrid(data=data, resolution=grid.resolution, frame_id='map'), box


def test_a_goal_starts_a_mission_from_the_vehicle_pose_and_arrival_ends_it(mission):
    _, client, _, van = mission
    path = van.paths[0][1]
    # The plan starts at the vehicle's pose and ends at the goal, in free space.
    assert np.allclose(path[0], START) and np.allclose(path[-1], GOAL)
    assert in_free_space(corridor_map(), path)
    state = van.wait_for_state(S.DRIVING)
    assert state.mission_id and state.plan_id and state.replans == 0
    # The route is one of the routes of the plan published for the mission.
    assert client.spin_until(lambda: any(d.plan_id == state.plan_id for d in van.distributions))
    d = next(d for d in van.distributions if d.plan_id == state.plan_id)
    assert any(np.allclose(with_point_count(path_points(r.path), len(path)), path)
               for r in d.routes)
    # Dense enough for a controller: poses about a graph spacing (0.5 m) apart, or closer.
    assert np.hypot(*np.diff(path, axis=0).T).max() <= 0.5 * 1.5
    assert d.game_value == pytest.approx(OPTIMUM, abs=1e-7)     # from START (maps.py)
    # ~/markers (latched) draws that plan: a line per route, as wide as its probability times
    # R, a disc of radius R per RED site, and the safe zones at its ends.
    markers = []
    client.node.create_subscription(MarkerArray, f'{NODE}/markers', markers.append, LATCHED)
    assert client.spin_until(lambda: markers), 'nothing on ~/markers'
    shown = {}
    for m in markers[-1].markers[1:]:                            # after the DELETEALL
        shown.setdefault(m.ns, []).append(m)
    routes, sites = shown['routes'], shown['ambush_sites']
    assert markers[-1].markers[0].action == Marker.DELETEALL and len(shown['safe_zones']) == 2
    assert len(routes) == len(d.routes) and len(sites) == len(d.ambush_strategy)
    for line, route in zip(routes, d.routes):
        ends = path_points(route.path)[[0, -1]]
        assert [[q.x, q.y] for q in (line.points[0], line.points[-1])] == ends.tolist()
        assert line.scale.x == pytest.approx(max(0.02, route.probability * d.ambush_radius))
    for disc, site in zip(sites, d.ambush_strategy):
        assert (disc.pose.position.x, disc.pose.position.y) == (site.position.x, site.position.y)
        assert disc.scale.x == pytest.approx(2 * d.ambush_radius)
    van.at(GOAL + np.array([0.5, 0.0]))                          # within goal_tolerance (1 m)
    done = van.wait_for_state(S.SUCCEEDED)
    assert done.mission_id == state.mission_id


def test_a_mission_on_the_maneuver_lattice_leaves_the_way_the_vehicle_faces(start_node, client):
    """graph_type lattice: the mission's route starts along the heading of the vehicle's
    pose (north here, within half an arc step) and turns at radius >= min_turning_radius."""
    start_node(parameters={**PARAMETERS, 'graph_type': 'lattice', 'min_turning_radius': 1.0})
    MapStream(client).publish()
    van = Vehicle(client)
    van.yaw = np.pi / 2
    van.wait_until_heard(START)
    van.go_to(GOAL)
    van.wait_for_paths(1, timeout=60)
    path = van.paths[0][1]
    assert np.allclose(path[[0, -1]], [START, GOAL])
    step = path[1] - path[0]
    assert abs(np.arctan2(step[1], step[0]) - np.pi / 2) <= ARC_STEP / 2 + 1e-6
    assert turning_radius(path) >= 1.0 * (1 - 1e-6)


def test_a_map_stream_replans_from_the_vehicle_around_a_closure_within_a_second(mission):
    _, client, stream, van = mission
    first = van.paths[0][1]
    closed, box = close_corridor_of(first)
    assert crosses(first, box)                                   # the closure is ahead of it
    client.node.create_timer(0.2, stream.publish)                # 5 Hz, unchanged for now
    position = van.drive_along(first, until_x=4.0)               # short of the buildings
    client.spin_until(lambda: False, 1.0)                        # the stream runs a while
    assert len(van.paths) == 1                                   # unchanged maps: no replan
    stream.grid = closed                                         # the closure, still at 5 Hz
    client.spin_until(lambda: False, 0.0)
    closed_at = time.monotonic()
    stream.publish()
    after = len(van.paths)
    assert client.spin_until(lambda: len(van.paths) > after, timeout=30)
    arrived, new = van.paths[after]
    print(f'new path {arrived - closed_at:.3f} s after the closure')
    # The promise (replan within 1 s of the change): the replan starts at the next tick
    # (50 ms) as the throttle allows one every 0.25 s and none is running, and a plan on
    # this coarse map takes ~0.2 s in a warm solver process; 1 s covers a loaded machine.
    assert arrived - closed_at < 1.0, f'new path {arrived - closed_at:.2f} s after the closure'
    assert np.linalg.norm(new[0] - position) <= 1.0               # from where the van is
    assert np.allclose(new[-1], GOAL)
    client.spin_until(lambda: False, 1.5)                        # more of the stream
    for _, path in van.paths[after:]:
        assert not crosses(path, box) and in_free_space(closed, path)
    assert len(van.paths) >= 2
    van.wait_for_state(S.DRIVING, replans=len(van.paths) - 1)


def test_a_republished_unchanged_map_triggers_nothing(mission, start_node):
    node, client, stream, van = mission
    for _ in range(10):                                          # new stamps, same content
        stream.publish()
        client.spin_until(lambda: False, 0.1)
    stream.grid, _ = close_corridor_of(van.paths[0][1])
    stream.publish()                                             # one real change
    van.wait_for_paths(2)
    assert client.spin_until(lambda: 'map accepted (version 2)' in node.output(), 10)
    assert 'version 3' not in node.output()                      # the ten repeats: nothing
    van.wait_for_state(S.DRIVING, replans=1)


def test_with_replan_on_map_update_off_a_changed_map_is_not_replanned_on(start_node, client,
                                                                         tmp_path):
    """The run log records each mission plan with the map version it was planned on: with
    ``replan_on_map_update`` off, the closure (map version 2) gets no plan; turned back on at
    run time, the next change (version 3, reopened) gets the replan."""
    logs = tmp_path / 'mission_logs'
    node, stream, van = start_mission(start_node, client, replan_on_map_update=False,
                                      log_dir=str(logs))
    stream.grid, _ = close_corridor_of(van.paths[0][1])
    stream.publish()
    assert client.spin_until(lambda: 'map accepted (version 2)' in node.output(), 30)
    request = SetParameters.Request(parameters=[
        Parameter('replan_on_map_update', value=True).to_parameter_msg()])
    assert client.call(SetParameters, f'{NODE}/set_parameters', request).results[0].successful
    stream.grid = corridor_map()
    stream.publish()
    van.wait_for_paths(2)
    van.wait_for_state(S.DRIVING, replans=1)
    # SIGINT while the mission drives: a clean exit, the mission's end recorded.
    assert node.stop() == 0 and 'Traceback' not in node.output(), node.output()
    log = read_log(logs)
    plans = [p.info for p in log.plans if p.info.mission_id]
    assert [p.world_version for p in plans] == [1, 3], [p.world_version for p in plans]
    assert log.missions[-1].info.event == 'CANCELED'


def test_vehicle_pose_topic_names_where_the_pose_comes_from(start_node, client):
    """``vehicle_pose_topic: amcl_pose`` (amcl's own topic): the node listens there, and the
    mission starts from the pose published there."""
    start_node(parameters={**PARAMETERS, 'vehicle_pose_topic': 'amcl_pose'})
    MapStream(client).publish()
    van = Vehicle(client, pose_topic='amcl_pose')
    van.wait_until_heard((1.0, 9.0))                             # the node subscribed to it
    van.go_to(GOAL)
    path = van.wait_for_paths(1)
    assert np.allclose(path[0], (1.0, 9.0)) and np.allclose(path[-1], GOAL)


def test_an_operator_query_changes_nothing_the_vehicle_receives(mission):
    _, client, stream, van = mission
    state = van.wait_for_state(S.DRIVING)
    # The mission's own distribution (latched) may arrive after its state: count from it.
    assert client.spin_until(lambda: any(d.plan_id == state.plan_id for d in van.distributions))
    published = len(van.distributions)
    # An operator's what-if plan (another start, R = 3 m: one route) and a Nav2 get_plan.
    what_if = client.call(PlanRoute, f'{NODE}/plan_route',
                          plan_request(start=(1.0, 9.0), goal=(15.0, 1.0), radius=3.0))
    assert what_if.error_code == PlanRoute.Response.NONE, what_if.error_msg
    drawn = client.call(DispatchRoute, f'{NODE}/dispatch',
                        DispatchRoute.Request(plan_id=what_if.distribution.plan_id))
    assert drawn.error_code == DispatchRoute.Response.NONE
    got = client.call(GetPlan, f'{NODE}/get_plan', GetPlan.Request(start=pose((1.0, 1.0)),
                                                                   goal=pose((15.0, 9.0))))
    assert len(got.plan.poses) >= 2
    # Nothing reached the vehicle: no path, no distribution, the same mission state.
    client.spin_until(lambda: False, 0.5)
    assert len(van.paths) == 1 and len(van.distributions) == published
    assert van.states[-1].plan_id == state.plan_id
    # An empty plan_id names no plan: the vehicle's route is not "the latest plan".
    empty = client.call(DispatchRoute, f'{NODE}/dispatch', DispatchRoute.Request())
    assert empty.error_code == DispatchRoute.Response.UNKNOWN_PLAN and 'empty' in empty.error_msg
    # The next replan is the mission's: from the vehicle, to its goal, with its R.
    stream.grid, _ = close_corridor_of(van.paths[0][1])
    stream.publish()
    new = van.wait_for_paths(2)
    assert np.allclose(new[0], START) and np.allclose(new[-1], GOAL)
    assert client.spin_until(lambda: len(van.distributions) > published)
    assert van.distributions[-1].ambush_radius == PARAMETERS['ambush_radius']


def test_cancel_stops_the_vehicle_and_a_new_goal_preempts(mission):
    _, client, _, van = mission
    first = van.wait_for_state(S.DRIVING)
    van.go_to((15.0, 9.0))                                       # a new goal: preempts
    van.wait_for_paths(2)
    states = {s.mission_id: s.state for s in van.states}
    assert states[first.mission_id] == S.PREEMPTED
    second = van.wait_for_state(S.DRIVING)
    assert second.mission_id != first.mission_id
    assert np.allclose(van.paths[1][1][-1], (15.0, 9.0))
    answer = client.call(CancelMission, f'{NODE}/cancel_mission', CancelMission.Request())
    assert answer.canceled and answer.mission_id == second.mission_id
    van.wait_for_paths(3)
    assert len(van.paths[2][1]) == 0                             # an empty path: stop
    assert van.wait_for_state(S.CANCELED).mission_id == second.mission_id
    again = client.call(CancelMission, f'{NODE}/cancel_mission', CancelMission.Request())
    assert not again.canceled


def test_a_goal_in_another_frame_or_before_any_pose_fails_with_a_reason(start_node, client):
    start_node(parameters=PARAMETERS)
    MapStream(client).publish()
    van = Vehicle(client)
    assert client.spin_until(lambda: van.states, 30)
    van.go_to(GOAL)                                              # no pose yet
    failed = van.wait_for_state(S.FAILED)
    assert 'vehicle pose' in failed.message
    assert failed.error_code == PlanRoute.Response.INVALID_REQUEST
    van.wait_until_heard(START)
    van.go_to(GOAL, frame='odom')
    assert client.spin_until(lambda: van.states[-1].mission_id != failed.mission_id)
    again = van.wait_for_state(S.FAILED)
    assert "'odom'" in again.message and again.error_code == PlanRoute.Response.TF_ERROR
    assert van.paths == [] or all(len(p) == 0 for _, p in van.paths)   # only stops


def test_two_namespaced_planners_keep_independent_missions(start_node, client):
    # One stack per vehicle namespace, one map for both (remapped to the global /map).
    for ns in ('van1', 'van2'):
        start_node(parameters=PARAMETERS, args=['--ros-args', '-r', f'__ns:=/{ns}',
                                                '-r', 'map:=/map'])
    MapPublisher(client).publish(occupancy_grid_msg(corridor_map()))
    one = Vehicle(client, '/van1/ambush_planner', '/van1')
    two = Vehicle(client, '/van2/ambush_planner', '/van2')
    for ns in ('van1', 'van2'):                   # a goal before the map would fail the mission
        wait_for_map(client, f'/{ns}/ambush_planner')
    one.wait_until_heard(START)
    two.wait_until_heard((1.0, 9.0))
    one.go_to(GOAL)
    two.go_to((15.0, 1.0))
    a, b = one.wait_for_paths(1), two.wait_for_paths(1)
    assert np.allclose(a[0], START) and np.allclose(a[-1], GOAL)
    assert np.allclose(b[0], (1.0, 9.0)) and np.allclose(b[-1], (15.0, 1.0))
    answer = client.call(CancelMission, '/van1/ambush_planner/cancel_mission',
                         CancelMission.Request())
    assert answer.canceled
    one.wait_for_state(S.CANCELED)
    client.spin_until(lambda: False, 0.5)
    assert two.states[-1].state == S.DRIVING and len(two.paths) == 1


def test_a_replan_that_finds_no_route_fails_the_mission_and_stops_the_vehicle(mission):
    _, client, stream, van = mission
    grid = corridor_map()
    data = np.array(grid.data)
    data[:, int(11.5 / RESOLUTION):int(12 / RESOLUTION)] = 100       # a wall across the map
    stream.grid = OccupancyGrid(data=data, resolution=grid.resolution, frame_id='map')
    stream.publish()
    # No route to the goal, and the route being driven crosses the wall: the vehicle stops.
    van.wait_for_paths(2)
    assert len(van.paths[1][1]) == 0
    failed = van.wait_for_state(S.FAILED)
    assert failed.error_code == PlanRoute.Response.NO_VALID_PATH, failed.message


def test_a_replan_that_fails_keeps_the_vehicle_on_its_route_while_it_is_free(mission):
    _, client, _, van = mission
    # Every plan now times out (the LP alone: the routes between poses would be the plan within
    # any limit); a reward map (no obstacle) makes the mission replan.
    request = SetParameters.Request(parameters=[
        Parameter('solver_time_limit', value=0.001).to_parameter_msg(),
        Parameter('exact_routes', value=False).to_parameter_msg()])
    assert all(r.successful for r in client.call(
        SetParameters, f'{NODE}/set_parameters', request).results)
    rewards = corridor_map()
    MapPublisher(client, 'reward_map').publish(occupancy_grid_msg(OccupancyGrid(
        data=np.full(rewards.data.shape, 50, dtype=np.int8), resolution=rewards.resolution,
        frame_id='map')))
    assert client.spin_until(lambda: van.states[-1].error_code == PlanRoute.Response.TIMEOUT)
    state = van.states[-1]
    assert state.state == S.DRIVING and 'replan failed' in state.message
    client.spin_until(lambda: False, 0.5)
    assert len(van.paths) == 1                                    # the route stands
