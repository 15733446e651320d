"""The fault suite: bad maps, bad requests, load, killed clients and signals, on a real node
over DDS. The node must answer every call with its error code and keep serving."""
from __future__ import annotations

import json
import select
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from ambush_planner_msgs.action import ComputeRoute
from ambush_planner_msgs.srv import DispatchRoute, PlanRoute
from nav_msgs.msg import Path as PathMsg
from nav_msgs.srv import GetPlan

from ambush_planner.progress import STARTED
from ambush_planner.ros.conversions import occupancy_grid_msg
from ambush_planner.ros.domain import local_ros_env

from .harness import wait_for_map
from .maps import GOAL, OPTIMUM, START, corridor_map
from .missions import Vehicle
from .test_compute_route import SLOW, Goals
from .test_node import (NODE, PARAMETERS, MapPublisher, plan_request, plan_when_map_arrives,
                        pose)

ROOT = Path(__file__).resolve().parents[2]
E = PlanRoute.Response


def peak_rss_mib(pid: int) -> float:
    """Peak resident memory (VmHWM) of a live process, MiB."""
    for line in Path(f'/proc/{pid}/status').read_text().splitlines():
        if line.startswith('VmHWM:'):
            return int(line.split()[1]) / 1024
    raise RuntimeError('no VmHWM')


@pytest.fixture
def planner(start_node, client):
    node = start_node(parameters=PARAMETERS)
    maps = MapPublisher(client)
    maps.publish(occupancy_grid_msg(corridor_map()))
    assert plan_when_map_arrives(client, plan_request()).error_code == E.NONE
    return node, client, maps


# --- maps ----------------------------------------------------------------------------------
def test_a_rejected_map_keeps_the_last_good_one(planner):
    node, client, maps = planner
    bad = occupancy_grid_msg(corridor_map(closed=True))
    bad.info.resolution = float('nan')
    tilted = occupancy_grid_msg(corridor_map(closed=True))
    tilted.info.origin.orientation.x = 0.7
    short = occupancy_grid_msg(corridor_map(closed=True))
    short.info.width += 1
    for count, (msg, words) in enumerate([(bad, 'resolution'), (tilted, 'not a unit quaternion'),
                                          (short, 'data has')], start=1):
        maps.publish(msg)         # one at a time: the latched topic keeps only the last
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and node.output().count('rejected map') < count:
            time.sleep(0.05)
        assert node.output().count('rejected map') == count
        assert words in node.output().splitlines()[-1] or words in node.output()
    response = client.call(PlanRoute, f'{NODE}/plan_route', plan_request())
    assert response.error_code == E.NONE
    assert response.distribution.game_value == pytest.approx(OPTIMUM, abs=1e-7)   # old map
    assert node.process.poll() is None


# --- requests ------------------------------------------------------------------------------
@pytest.mark.parametrize('request_args, code, words', [
    (dict(start=(-5.0, 5.0)), E.START_OUTSIDE_MAP, 'start'),
    (dict(goal=(15.0, 50.0)), E.GOAL_OUTSIDE_MAP, 'goal'),
    (dict(start=(8.0, 3.0)), E.START_OCCUPIED, 'start'),
    (dict(goal=(8.0, 7.0)), E.GOAL_OCCUPIED, 'goal'),
    (dict(frame='odom'), E.TF_ERROR, 'odom'),
    (dict(radius=-1.0), E.INVALID_REQUEST, 'ambush_radius'),
    (dict(radius=float('nan')), E.INVALID_REQUEST, 'ambush_radius'),
    (dict(radius=500.0), E.INVALID_REQUEST, 'larger than the map'),
    (dict(k=1000), E.INVALID_REQUEST, 'num_ambushes'),
    (dict(start=(float('inf'), 1.0)), E.INVALID_REQUEST, 'not finite'),
])
def test_bad_requests_get_their_error_code(planner, request_args, code, words):
    node, client, _ = planner
    response = client.call(PlanRoute, f'{NODE}/plan_route', plan_request(**request_args))
    assert response.error_code == code, response.error_msg
    assert words in response.error_msg
    assert node.process.poll() is None


def test_no_path_between_start_and_goal(start_node, client):
    start_node(parameters=PARAMETERS)
    grid = corridor_map()
    data = np.array(grid.data)
    data[:, int(11.5 / grid.resolution):int(12 / grid.resolution)] = 100      # a wall across
    walled = type(grid)(data=data, resolution=grid.resolution, origin=grid.origin)
    MapPublisher(client).publish(occupancy_grid_msg(walled))
    response = plan_when_map_arrives(client, plan_request())
    assert response.error_code == E.NO_VALID_PATH, response.error_msg


def test_plan_before_any_map_and_dispatch_before_any_plan(start_node, client):
    start_node(parameters=PARAMETERS)
    assert client.call(PlanRoute, f'{NODE}/plan_route', plan_request()).error_code == E.NO_MAP
    d = client.call(DispatchRoute, f'{NODE}/dispatch', DispatchRoute.Request())
    assert d.error_code == DispatchRoute.Response.NO_PLAN
    u = client.call(DispatchRoute, f'{NODE}/dispatch', DispatchRoute.Request(plan_id='x'))
    assert u.error_code == DispatchRoute.Response.NO_PLAN


def test_a_solve_past_the_time_limit_is_a_timeout(start_node, client):
    # Slow by construction: a 0.02 m graph on the 16 x 10 m map has 400,000 vertices, whose
    # graph alone no machine builds in 0.5 s.
    start_node(parameters=dict(PARAMETERS, graph_spacing=0.02, solver_time_limit=0.5))
    MapPublisher(client).publish(occupancy_grid_msg(corridor_map(scale=2)))
    started = time.monotonic()
    response = plan_when_map_arrives(client, plan_request(), timeout=60)
    assert response.error_code == E.TIMEOUT, response.error_msg
    assert '0.5 s' in response.error_msg
    assert time.monotonic() - started < 60


# --- the realization stays with whoever drew it ------------------------------------------------
def test_queries_never_publish_a_path_only_missions_do(planner):
    _, client, _ = planner
    paths = []
    client.node.create_subscription(PathMsg, f'{NODE}/dispatched_path', paths.append, 10)
    d = client.call(PlanRoute, f'{NODE}/plan_route', plan_request(start=(1.0, 1.0)))
    client.call(DispatchRoute, f'{NODE}/dispatch',
                DispatchRoute.Request(plan_id=d.distribution.plan_id))
    client.call(GetPlan, f'{NODE}/get_plan', GetPlan.Request(start=pose((1.0, 9.0)),
                                                             goal=pose((15.0, 5.0))))
    client.spin_until(lambda: False, timeout=2.0)
    assert paths == []
    van = Vehicle(client)                       # the same subscription hears a mission's route
    van.wait_until_heard((1.0, 5.0))
    van.go_to((15.0, 5.0))
    assert client.spin_until(lambda: paths, timeout=30)


# --- load ----------------------------------------------------------------------------------
def test_fifty_clients_in_parallel_are_all_answered(planner, domain_id, record_property):
    node, _, _ = planner
    processes = [subprocess.Popen(
        [sys.executable, '-m', 'tests.ros.load_client', '--clients', '10', '--seconds', '15'],
        cwd=ROOT, env=local_ros_env(domain_id), stdout=subprocess.PIPE, text=True)
        for _ in range(5)]
    reports = [json.loads(p.communicate(timeout=300)[0].strip().splitlines()[-1])
               for p in processes]
    calls = sum(r['calls'] for r in reports)
    answered = sum(r['answered'] for r in reports)
    codes: dict[str, int] = {}
    for r in reports:
        for key, n in r['codes'].items():
            codes[key] = codes.get(key, 0) + n
    peak = peak_rss_mib(node.pid)
    summary = (f'50 clients, 15 s: {calls} calls, {answered} answered, codes {codes}, '
               f'slowest {max(r["max_latency"] for r in reports):.2f} s, node peak RSS {peak:.0f} MiB, '
               f'warm-up retries {sum(r["warmup_retries"] for r in reports)}, '
               f'lost: {[x for r in reports for x in r["lost"]]}')
    print(summary)
    record_property('load', summary)
    assert calls > 0 and answered == calls, summary
    assert set(codes) <= {'plan:0', 'dispatch:0'}, summary
    assert peak < 1024
    assert node.process.poll() is None


def test_a_client_killed_mid_call_does_not_disturb_the_node(start_node, client, domain_id):
    node = start_node(parameters=dict(PARAMETERS, graph_spacing=0.15))
    MapPublisher(client).publish(occupancy_grid_msg(corridor_map(scale=2)))
    victim = subprocess.Popen(
        [sys.executable, '-m', 'tests.ros.load_client', '--clients', '3', '--seconds', '30',
         '--announce'], cwd=ROOT, env=local_ros_env(domain_id), stdout=subprocess.PIPE,
        text=True)
    # Killed just after it sent a plan_route call on the fine map (a solve of seconds): the
    # call is in flight, its answer goes to a client that is gone.
    ready, _, _ = select.select([victim.stdout], [], [], 180)
    assert ready and victim.stdout.readline().strip() == 'in flight'
    victim.send_signal(signal.SIGKILL)
    victim.wait()
    response = plan_when_map_arrives(client, plan_request(start=(1.0, 9.0)), timeout=120)
    assert response.error_code == E.NONE, response.error_msg
    d = client.call(DispatchRoute, f'{NODE}/dispatch',
                    DispatchRoute.Request(plan_id=response.distribution.plan_id))
    assert d.error_code == DispatchRoute.Response.NONE
    assert node.process.poll() is None


# --- signals -------------------------------------------------------------------------------
@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM])
def test_a_signal_during_start_up_exits_cleanly(start_node, client, sig):
    # Once while the modules load (nothing open yet), once just after configure opened the run
    # log and started the solver processes: both exit 0, without a traceback.
    loading = start_node(parameters=PARAMETERS)
    assert client.spin_until(lambda: 'numpy' in Path(f'/proc/{loading.pid}/maps').read_text(), 60)
    assert loading.stop(sig, timeout=30) == 0, loading.output()
    assert 'Traceback' not in loading.output()
    configured = start_node(parameters={**PARAMETERS, 'log_dir': ''})
    assert client.spin_until(lambda: 'configured' in configured.output(), 60)
    assert configured.stop(sig, timeout=30) == 0, configured.output()
    assert 'Traceback' not in configured.output()


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM])
def test_a_signal_during_a_solve_exits_cleanly_and_a_restart_serves_again(
        start_node, client, sig, tmp_path):
    node = start_node(parameters={**SLOW, 'log_dir': str(tmp_path / 'logs')})
    maps = MapPublisher(client)
    maps.publish(occupancy_grid_msg(corridor_map(scale=2)))
    wait_for_map(client, NODE)
    goals, feedback = Goals(client), []
    goals.send(ComputeRoute.Goal(start=pose(START), goal=pose(GOAL), use_start=True), feedback)
    # The action's feedback says when the solve has left the queue: a signal now meets it.
    assert client.spin_until(lambda: any(f.stage == STARTED for f in feedback), 60)
    started = time.monotonic()
    code = node.stop(sig, timeout=30)
    assert code == 0, node.output()
    assert time.monotonic() - started < 30
    assert 'Traceback' not in node.output()
    session, = (tmp_path / 'logs').iterdir()
    assert (session / 'metadata.yaml').exists()                 # the log was closed
    restarted = start_node(parameters=PARAMETERS)
    maps.publish(occupancy_grid_msg(corridor_map()))
    response = plan_when_map_arrives(client, plan_request())
    assert response.error_code == E.NONE, response.error_msg
    assert restarted.process.poll() is None
