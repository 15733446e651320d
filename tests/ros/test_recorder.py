"""The node's run log over real DDS: recorded, replayed, read by rosbags, killed three ways."""
from __future__ import annotations

import json
import signal
import subprocess
import sys

import numpy as np
import pytest
import yaml
from ambush_planner_msgs.srv import DispatchRoute, PlanRoute
from rosbags.highlevel import AnyReader
from rosbags.typesys.msg import normalize_msgtype

from ambush_planner.cli import main
from ambush_planner.ros.conversions import occupancy_grid_msg, quaternion_from_yaw
from ambush_planner.ros.domain import DomainLease, local_ros_env
from ambush_planner.runlog import read_log, reindex
from ambush_planner.runlog.layout import (BAG_METADATA, OCCUPANCY_GRID, PATH, PLAN_ROUTE_EVENT,
                                          POLYGON_MAP, ROUTE_DISTRIBUTION)

from .harness import NodeProcess, RosClient
from .maps import (CORRIDOR_GOAL, CORRIDOR_RADIUS, CORRIDOR_START, OPTIMUM, corridor_map,
                   end_corridor_map)
from .scenario import LOGGED, run_scenario
from .test_node import NODE, MapPublisher, plan_request, plan_when_map_arrives


@pytest.fixture(scope='module')
def recorded(tmp_path_factory):
    """One run of the scenario, stopped with SIGINT: (session dir, what the client saw, node)."""
    tmp = tmp_path_factory.mktemp('recorded')
    with DomainLease() as lease:
        node = NodeProcess(lease.domain_id, tmp / 'node.log',
                           parameters={**LOGGED, 'log_dir': str(tmp / 'logs')})
        client = RosClient(lease.domain_id)
        try:
            seen = run_scenario(client)
        finally:
            client.close()
            node.stop(signal.SIGINT)
    (session,) = (tmp / 'logs').iterdir()
    return session, seen, node


def logged_node(start_node, tmp_path):
    return start_node(parameters={**LOGGED, 'log_dir': str(tmp_path / 'logs')})


def session_of(tmp_path):
    (session,) = (tmp_path / 'logs').iterdir()
    return session


def plan_dispatch_and_stop(node, client, grid, request, tmp_path):
    """One plan of ``request`` on ``grid`` and one dispatch of it, then SIGINT: (the answer,
    the plan's log entry, the session directory)."""
    MapPublisher(client).publish(occupancy_grid_msg(grid))
    planned = plan_when_map_arrives(client, request, timeout=60)
    assert planned.error_code == PlanRoute.Response.NONE, planned.error_msg
    client.call(DispatchRoute, f'{NODE}/dispatch',
                DispatchRoute.Request(plan_id=planned.distribution.plan_id))
    assert node.stop(signal.SIGINT) == 0, node.output()
    session = session_of(tmp_path)
    (logged,) = read_log(session).plans
    return planned, logged, session


def assert_replays_with_its_dispatch(session, capsys):
    assert main(['replay', str(session), '--json']) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc['mismatches'] == 0 and len(doc['dispatches']) == 1


def test_a_recorded_run_replays_with_zero_mismatches(recorded, capsys):
    session, seen, _ = recorded
    assert main(['replay', str(session), '--json']) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc['mismatches'] == 0
    assert len(doc['plans']) == len(seen.plan_ids)
    assert len(doc['dispatches']) == len(seen.dispatches)
    assert doc['draw_sequence']['ok']


def test_the_log_holds_every_plan_and_dispatch_the_client_saw(recorded):
    session, seen, _ = recorded
    log = read_log(session)
    assert {p.info.plan_id for p in log.plans} == seen.plan_ids
    assert [e.response.distribution.plan_id for e in log.exchanges
            if e.response.error_code == PlanRoute.Response.NONE] == [
        d.plan_id for d in seen.answered]
    # get_plan does not tell its caller the plan's id: the log does
    assert [d.info.plan_id if d.info.service != 'get_plan' else '' for d in log.dispatches] == [
        plan_id for plan_id, _ in seen.dispatches]
    for entry, (_, points) in zip(log.dispatches, seen.dispatches):
        assert np.array_equal([[p.pose.position.x, p.pose.position.y]
                               for p in entry.path.value.poses], points)


def test_the_log_records_the_site_rounds_each_plan_ran(recorded):
    log = read_log(recorded[0])
    rounds = {p.map.type: p.info.site_rounds for p in log.plans}
    assert rounds[OCCUPANCY_GRID] == 0              # off by default on occupancy grids
    assert rounds[POLYGON_MAP] >= 1                 # on for polygon maps; the count that ran


def test_the_log_holds_the_mission_its_routes_and_the_replan_s_safe_zones(recorded):
    session, seen, _ = recorded
    log = read_log(session)
    events = [m.info.event for m in log.missions]
    assert events == ['PLANNING', 'DRIVING', 'DRIVING', 'CANCELED']
    assert {m.info.mission_id for m in log.missions} == {log.missions[0].info.mission_id}
    assert log.missions[-1].info.stopped and log.missions[2].info.replans == 1
    mission_plans = [p for p in log.plans if p.info.mission_id]
    assert [p.info.plan_id for p in mission_plans] == [d.plan_id for d in seen.published]
    first, replan = mission_plans
    assert first.info.start_zones is None                 # from the depot: its disc
    depot, driven = replan.info.start_zones               # from mid-route: depot and track
    assert depot['points'] == [[1.0, 5.0]] and len(driven['points']) > 2
    assert replan.info.start == driven['points'][-1]      # the track ends where it replans
    assert [d.info.service for d in log.dispatches if d.info.mission_id] == ['mission'] * 2


def test_sigint_leaves_a_complete_log(recorded):
    session, _, node = recorded
    assert node.process.returncode == 0, node.output()
    meta = yaml.safe_load((session / BAG_METADATA).read_text())['rosbag2_bagfile_information']
    assert meta['custom_data']['ambush_planner.closed'] == 'clean'
    assert meta['relative_file_paths'] == sorted(p.name for p in session.glob('*.mcap'))
    assert not list(session.glob('*.part'))


def test_rosbags_reads_every_message_back_with_its_type(recorded):
    session, seen, _ = recorded
    meta = yaml.safe_load((session / BAG_METADATA).read_text())['rosbag2_bagfile_information']
    counts = {t['topic_metadata']['name']: t['message_count']
              for t in meta['topics_with_message_count']}
    expected = {'/map': OCCUPANCY_GRID, '/polygon_map': POLYGON_MAP,
                '/reward_map': OCCUPANCY_GRID, '/ambush_planner/route_distribution':
                ROUTE_DISTRIBUTION, '/ambush_planner/dispatched_path': PATH,
                '/ambush_planner/plan_route/_service_event': PLAN_ROUTE_EVENT}
    read: dict[str, int] = {}
    with AnyReader([session]) as reader:
        assert {c.topic: c.msgtype for c in reader.connections} == expected
        for connection, _, raw in reader.messages():
            # rosbags names service types pkg/srv/msg/Name (its own convention)
            name = connection.msgtype if '/srv/' not in connection.msgtype \
                else normalize_msgtype(connection.msgtype)
            msg = reader.deserialize(raw, name)
            assert msg.__msgtype__ == name
            read[connection.topic] = read.get(connection.topic, 0) + 1
            if connection.topic == '/ambush_planner/dispatched_path':
                assert msg.header.frame_id == 'map' and len(msg.poses) >= 2
    assert read == counts
    assert counts['/ambush_planner/dispatched_path'] == len(seen.dispatches)
    assert counts['/ambush_planner/route_distribution'] == len(seen.plan_ids)


def test_sigterm_leaves_a_complete_log(start_node, client, tmp_path):
    node = logged_node(start_node, tmp_path)
    MapPublisher(client).publish(occupancy_grid_msg(corridor_map()))
    planned = plan_when_map_arrives(client, plan_request())
    assert planned.error_code == PlanRoute.Response.NONE
    client.call(DispatchRoute, f'{NODE}/dispatch',
                DispatchRoute.Request(plan_id=planned.distribution.plan_id))
    assert node.stop(signal.SIGTERM) == 0, node.output()
    session = session_of(tmp_path)
    meta = yaml.safe_load((session / BAG_METADATA).read_text())['rosbag2_bagfile_information']
    assert meta['custom_data']['ambush_planner.closed'] == 'clean'
    log = read_log(session)
    assert len(log.plans) == 1 and len(log.dispatches) == 1 and log.closed
    assert main(['replay', str(session)]) == 0


def test_a_lattice_plan_with_a_heading_is_logged_and_replays_with_zero_mismatches(
        start_node, client, tmp_path, capsys):
    """graph_type lattice: the MCAP plan record holds the start pose's heading, and replay
    re-solves on the lattice from that heading, reproducing the plan and its dispatch."""
    node = start_node(parameters={**LOGGED, 'log_dir': str(tmp_path / 'logs'),
                                  'graph_type': 'lattice', 'min_turning_radius': 1.0})
    request = plan_request()
    request.start.pose.orientation = quaternion_from_yaw(np.pi / 2)
    _, logged, session = plan_dispatch_and_stop(node, client, corridor_map(), request, tmp_path)
    assert logged.info.settings['graph_type'] == 'lattice'
    assert logged.info.start_heading == pytest.approx(np.pi / 2)
    assert_replays_with_its_dispatch(session, capsys)


def test_an_exact_plan_between_poses_is_logged_and_replays_with_zero_mismatches(
        start_node, client, tmp_path, capsys):
    """The exact routes between poses (no LP: solver ``continuous``) are logged like every plan
    and replay to the same routes, RED's chain and dispatch."""
    node = start_node(parameters={**LOGGED, 'log_dir': str(tmp_path / 'logs'),
                                  'ambush_radius': CORRIDOR_RADIUS})
    _, logged, session = plan_dispatch_and_stop(
        node, client, end_corridor_map(), plan_request(CORRIDOR_START, CORRIDOR_GOAL), tmp_path)
    assert logged.info.solver == 'continuous'
    assert_replays_with_its_dispatch(session, capsys)


def test_a_plan_the_time_limit_stopped_is_handed_out_logged_and_replayed_exactly(
        start_node, client, tmp_path, capsys):
    """Sites every R / 5 on a 0.25 m grid, the LP alone (no exact routes): on an idle core the
    fast solver's first round ends after 0.07 s and its 60th after 3.2 s (then the one-shot LP
    takes over, 13 s in all). A 2 s limit gives the solve 1.5 s, between the two on a busy
    machine too (load delays both), and the whole plan (build, stopped solve, guarantee) fits
    the 6 s the solver process has. The node hands out the best routes found (the certificate
    open), the plan record holds the solver's rounds, and replay stops there too: zero
    mismatches."""
    node = start_node(parameters={**LOGGED, 'log_dir': str(tmp_path / 'logs'),
                                  'graph_spacing': 0.25, 'ambush_spacing': 0.2,
                                  'capture': 'nodes', 'solver_time_limit': 2.0,
                                  'exact_routes': False})
    planned, logged, session = plan_dispatch_and_stop(node, client, corridor_map(),
                                                      plan_request(), tmp_path)
    distribution = planned.distribution
    assert distribution.certificate_gap > 1e-7
    assert distribution.game_value == distribution.guaranteed_value
    assert 'stopped the solver after' in node.output()
    assert logged.info.stopped_after >= 1
    assert_replays_with_its_dispatch(session, capsys)


def test_routes_between_poses_the_time_limit_cut_are_handed_out_logged_and_replayed_exactly(
        start_node, client, tmp_path, capsys):
    """A 10 ms limit on the three-corridor map: the first greedy run (which always runs) gives
    the four routes at the optimum, nothing more begins and no time is left for the LP. The
    node hands them out alone (no chain search: the certificate's lower bound 0), the record
    holds the one step and the LP's stop, and replay, without a clock, does the same."""
    node = start_node(parameters={**LOGGED, 'log_dir': str(tmp_path / 'logs'),
                                  'solver_time_limit': 0.01})
    planned, logged, session = plan_dispatch_and_stop(node, client, corridor_map(),
                                                      plan_request(), tmp_path)
    distribution = planned.distribution
    assert distribution.guaranteed_value == pytest.approx(OPTIMUM, abs=1e-9)
    assert distribution.certificate_gap == pytest.approx(OPTIMUM, abs=1e-9)
    assert len(distribution.routes) == 4
    assert 'left no time to solve the LP and finish its routes' in node.output()
    assert logged.info.solver == 'continuous'
    assert (logged.info.exact_steps, logged.info.stopped_after) == (1, 0)
    assert_replays_with_its_dispatch(session, capsys)


def test_sigkill_keeps_every_answered_plan_and_dispatch(start_node, client, tmp_path):
    node = logged_node(start_node, tmp_path)
    MapPublisher(client).publish(occupancy_grid_msg(corridor_map()))
    plans = [plan_when_map_arrives(client, plan_request()).distribution.plan_id,
             plan_when_map_arrives(client, plan_request(k=2)).distribution.plan_id]
    dispatched = [client.call(DispatchRoute, f'{NODE}/dispatch',
                              DispatchRoute.Request(plan_id=plans[-1])).plan_id
                  for _ in range(3)]
    node.process.kill()                               # at once: no chance to flush anything
    node.process.wait()
    session = session_of(tmp_path)
    assert not (session / BAG_METADATA).exists()
    log = read_log(session)                           # every .mcap file is complete
    assert log.closed is False
    assert [p.info.plan_id for p in log.plans] == plans
    assert [d.info.plan_id for d in log.dispatches] == dispatched
    assert [e.info.plan_id for e in log.exchanges if e.info.plan_id] == plans
    assert main(['replay', str(session)]) == 0
    reindex(session)
    with AnyReader([session]) as reader:
        assert sum(1 for _ in reader.messages()) == sum(len(f.messages) for f in log.files)


def test_publish_plays_the_log_into_a_live_node(recorded, start_node, domain_id):
    session, _, _ = recorded
    start_node(parameters={**LOGGED, 'log_dir': ''})
    done = subprocess.run([sys.executable, '-m', 'ambush_planner.cli', 'replay', str(session),
                           '--publish', '--rate', '4', '--json'], env=local_ros_env(domain_id),
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    doc = json.loads(done.stdout)
    assert doc['mode'] == 'live' and doc['ok']
    calls = doc['plan_route_calls']
    assert len(calls) == len(read_log(session).exchanges) and all(c['ok'] for c in calls)
    compared = [c for c in calls if any(check['name'] == 'routes' for check in c['checks'])]
    assert len(compared) == 3                             # the three plans plan_route answered


def test_an_unusable_log_dir_stops_the_node_with_a_clear_message(start_node, tmp_path):
    (tmp_path / 'not_a_dir').write_text('')
    node = start_node(parameters={**LOGGED, 'log_dir': str(tmp_path / 'not_a_dir' / 'logs')})
    assert node.process.wait(timeout=60) != 0
    assert 'cannot create the log directory' in node.output() and 'log_dir' in node.output()
