"""The ``~/compute_route`` action over real DDS: feedback, result, cancel, preemption."""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest
from action_msgs.msg import GoalStatus
from ambush_planner_msgs.action import ComputeRoute
from ambush_planner_msgs.srv import DispatchRoute
from rclpy.action import ActionClient

from ambush_planner.progress import GRAPH_BUILT, SOLVED, SOLVER_ROUND, STARTED
from ambush_planner.routes import with_point_count
from ambush_planner.ros.conversions import occupancy_grid_msg, path_points

from .maps import GOAL, OPTIMUM, START, corridor_map
from .missions import NODE, PARAMETERS, Vehicle
from .test_node import MapPublisher, pose

R = ComputeRoute.Result
#: About 40 000 vertices: a solve of several seconds, long enough to cancel.
SLOW = dict(PARAMETERS, graph_spacing=0.06, ambush_spacing=0.25)


def children(pid: int) -> dict[int, str]:
    """The child processes of ``pid`` and their thread names."""
    out = {}
    for task in Path(f'/proc/{pid}/task').iterdir():
        for child in (task / 'children').read_text().split():
            try:
                out[int(child)] = Path(f'/proc/{child}/comm').read_text().strip()
            except FileNotFoundError:
                pass
    return out


class Goals:
    """An action client in the test's client node."""

    def __init__(self, client) -> None:
        self.client = client
        self.action = ActionClient(client.node, ComputeRoute, f'{NODE}/compute_route')
        assert client.spin_until(lambda: self.action.server_is_ready(), 30)
        client.spin_until(lambda: False, 1.0)      # let discovery settle (client_warm_up)

    def send(self, goal: ComputeRoute.Goal, feedback: list | None = None):
        future = self.action.send_goal_async(
            goal, feedback_callback=None if feedback is None else
            (lambda msg: feedback.append(msg.feedback)))
        assert self.client.spin_until(future.done, 30), 'goal not acknowledged'
        handle = future.result()
        assert handle.accepted
        return handle

    def result(self, handle, timeout: float = 120.0):
        future = handle.get_result_async()
        assert self.client.spin_until(future.done, timeout), 'no result'
        return future.result()


def route_goal(start=START, goal=GOAL, use_start=True, frame='map',
               length_ratio=0.0) -> ComputeRoute.Goal:
    return ComputeRoute.Goal(start=pose(start, frame), goal=pose(goal, frame),
                             use_start=use_start, max_length_ratio=float(length_ratio))


@pytest.fixture
def planner(start_node, client):
    node = start_node(parameters=PARAMETERS)
    MapPublisher(client).publish(occupancy_grid_msg(corridor_map()))
    return node, client, Goals(client)


def test_feedback_arrives_and_the_result_carries_a_path(planner):
    _, client, goals = planner
    feedback = []
    response = goals.result(goals.send(route_goal(), feedback))
    while response.result.error_code == R.NO_MAP:                 # the latched map is on its way
        response = goals.result(goals.send(route_goal(), feedback))
    result = response.result
    assert response.status == GoalStatus.STATUS_SUCCEEDED, result.error_msg
    assert result.error_code == R.NONE
    points = path_points(result.path)
    assert np.allclose(points[0], START) and np.allclose(points[-1], GOAL)
    assert any(np.allclose(with_point_count(path_points(r.path), len(points)), points)
               for r in result.distribution.routes)
    assert result.distribution.game_value == pytest.approx(OPTIMUM, abs=1e-7)
    stages = [f.stage for f in feedback]
    assert stages[:2] == [STARTED, GRAPH_BUILT] and 'vertices' in feedback[1].detail
    rounds = [f for f in feedback if f.stage == SOLVER_ROUND]
    assert rounds and all(f.lower_bound <= f.upper_bound + 1e-7 for f in rounds)
    # the last solved stage is the plan handed out: its bounds bracket the value (the LP's
    # rounds bound the LP on its sites; the exact routes between poses do better here)
    solved = [f for f in feedback if f.stage == SOLVED]
    assert solved and solved[-1].upper_bound == pytest.approx(result.distribution.game_value)
    assert solved[-1].lower_bound <= result.distribution.game_value \
        <= rounds[-1].lower_bound + 1e-7
    # a query: the plan is kept for dispatch by id
    drawn = client.call(DispatchRoute, f'{NODE}/dispatch',
                        DispatchRoute.Request(plan_id=result.distribution.plan_id))
    assert drawn.error_code == DispatchRoute.Response.NONE
    # the goal's length budget: the shortest path only (value 1; tests/ros/test_node.py)
    tight = goals.result(goals.send(route_goal(length_ratio=1.0))).result
    assert tight.error_code == R.NONE, tight.error_msg
    assert tight.distribution.game_value == pytest.approx(1.0, abs=1e-7)
    assert tight.distribution.expected_length <= tight.distribution.shortest_length * (1 + 1e-9)


def test_use_start_false_plans_from_the_vehicle_pose(planner):
    _, client, goals = planner
    plan_from = (1.0, 9.0)
    first = goals.result(goals.send(route_goal(start=(50.0, 50.0), use_start=False))).result
    assert first.error_code in (R.NO_VEHICLE_POSE, R.NO_MAP)
    van = Vehicle(client)
    van.wait_until_heard(plan_from)
    result = goals.result(goals.send(route_goal(start=(50.0, 50.0), use_start=False))).result
    assert result.error_code == R.NONE, result.error_msg
    assert np.allclose(path_points(result.path)[0], plan_from)
    assert van.paths == []                                        # a query: nothing to drive


def test_cancel_stops_the_solver_process_and_returns_canceled(start_node, client):
    node = start_node(parameters=SLOW)
    MapPublisher(client).publish(occupancy_grid_msg(corridor_map(scale=2)))
    goals = Goals(client)
    feedback = []
    handle = goals.send(route_goal(), feedback)
    # The solve has started: the action's solver process starts (at its first goal) and
    # builds a graph of about 40 000 vertices, whose LP then takes seconds more.
    assert client.spin_until(lambda: feedback, 60), 'no feedback'
    assert feedback[0].stage == STARTED

    def solver() -> list[int]:
        return [pid for pid, name in children(node.pid).items() if name == 'ap-action']

    assert client.spin_until(solver, 60), 'no solver process'
    (pid,) = solver()
    assert SOLVED not in [f.stage for f in feedback]                # still solving
    cancelled_at = time.monotonic()
    cancel = handle.cancel_goal_async()
    assert client.spin_until(cancel.done, 10)
    response = goals.result(handle)
    # Promise: within 1 s. The node sees the request at its next wake-up (at most 50 ms)
    # and kills the process at once; the rest is two DDS round trips on localhost.
    waited = time.monotonic() - cancelled_at
    print(f'cancelled and answered after {waited:.3f} s')
    assert waited < 1.0
    assert response.status == GoalStatus.STATUS_CANCELED
    assert response.result.error_code == R.CANCELED
    assert not Path(f'/proc/{pid}').exists()                      # stopped and reaped


def test_a_new_goal_preempts_the_running_one(start_node, client):
    start_node(parameters=SLOW)
    MapPublisher(client).publish(occupancy_grid_msg(corridor_map(scale=2)))
    goals = Goals(client)
    feedback = []
    first = goals.send(route_goal(), feedback)
    assert client.spin_until(lambda: feedback, 60), 'no feedback'     # started
    second = goals.send(route_goal(frame='odom'))                 # refused at once, but new
    old = goals.result(first, timeout=10)
    assert old.status == GoalStatus.STATUS_ABORTED
    assert old.result.error_code == R.CANCELED and 'preempted' in old.result.error_msg
    new = goals.result(second, timeout=10)
    assert new.result.error_code == R.TF_ERROR
