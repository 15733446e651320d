"""A recorded run of the real node: what ``tests/ros/test_recorder.py`` records and replays, and
what made the shipped log ``tests/data/run_log/``.

Regenerate the shipped log (small: keep it under 200 KB) with::

    .venv/bin/python -m tests.ros.scenario tests/data/run_log

The run: the three-corridor map and a plan; dispatches of it by id; a plan for k = 2 and one
dispatch of it; a Nav2 ``get_plan``; a mission (a vehicle pose, a goal: the node plans and
publishes a route); the vehicle moves and a reward map arrives (the node replans from the
vehicle's pose, with the driven path as a safe zone); the mission is cancelled; a polygon map and
a plan on it, dispatched. The node is stopped with SIGINT.
"""
from __future__ import annotations

import argparse
import shutil
import signal
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from ambush_planner_msgs.msg import MissionState, PolygonMap, RouteDistribution
from ambush_planner_msgs.srv import CancelMission, DispatchRoute, PlanRoute
from nav_msgs.srv import GetPlan
from rcl_interfaces.msg import Log

from ambush_planner.environments import paper_example
from ambush_planner.occupancy import OccupancyGrid
from ambush_planner.ros.conversions import occupancy_grid_msg, polygon_map_msg
from ambush_planner.ros.domain import DomainLease

from .harness import LATCHED, NodeProcess, RosClient
from .maps import corridor_map
from .missions import Vehicle
from .test_node import NODE, PARAMETERS, MapPublisher, plan_request, plan_when_map_arrives, pose

#: The node's parameters in the scenario (PARAMETERS of test_node, with a run log), with a time
#: limit no busy test machine reaches: a live node the log is played into then runs the site
#: rounds the logging node ran (the log records them; offline replay runs that many).
LOGGED = {**{key: value for key, value in PARAMETERS.items() if key != 'log_dir'},
          'solver_time_limit': 600.0}


@dataclass
class Recorded:
    """What the client saw: the plans ``~/plan_route`` answered, the mission's plans the node
    published, and the realized paths it received (plan id, path points; ``get_plan``'s plan
    id is not told to its caller: ``''``)."""

    answered: list[RouteDistribution] = field(default_factory=list)
    published: list[RouteDistribution] = field(default_factory=list)
    dispatches: list[tuple[str, np.ndarray]] = field(default_factory=list)

    @property
    def plan_ids(self) -> set[str]:
        """The plans the client knows by id (all but get_plan's)."""
        return {d.plan_id for d in self.answered + self.published}


def points_of(path) -> np.ndarray:
    return np.array([[p.pose.position.x, p.pose.position.y] for p in path.poses])


def reward_map() -> OccupancyGrid:
    """Rewards 0..100 on the corridor map: the north corridor is worth more to RED."""
    grid = corridor_map()
    data = np.full(grid.data.shape, 40, dtype=np.int8)
    data[int(7.5 / grid.resolution):, :] = 100
    return OccupancyGrid(data=data, resolution=grid.resolution, origin=grid.origin,
                         frame_id='map')


def polygon_terminals(env) -> tuple[np.ndarray, np.ndarray]:
    """A start and goal just inside the source and sink segments of ``env``."""
    x0, y0, x1, y1 = env.bounds
    centre = np.array([(x0 + x1) / 2, (y0 + y1) / 2])
    ends = []
    for segment in (env.source, env.sink):
        p = np.asarray(segment.interpolate(0.5, normalized=True).coords[0])
        ends.append(p + 0.3 * (centre - p) / np.linalg.norm(centre - p))
    return ends[0], ends[1]


def run_scenario(client: RosClient, dispatches: int = 3) -> Recorded:
    """Drive a node that has just started (see the module docstring)."""
    seen = Recorded()
    logged: list[Log] = []               # the node's log lines: when it accepts a map
    client.node.create_subscription(Log, '/rosout', logged.append, 100)
    distributions: list[RouteDistribution] = []
    client.node.create_subscription(RouteDistribution, f'{NODE}/route_distribution',
                                    distributions.append, LATCHED)
    maps = MapPublisher(client)
    maps.publish(occupancy_grid_msg(corridor_map()))

    def dispatch(plan_id: str) -> None:
        response = client.call(DispatchRoute, f'{NODE}/dispatch',
                               DispatchRoute.Request(plan_id=plan_id))
        assert response.error_code == DispatchRoute.Response.NONE, response.error_msg
        seen.dispatches.append((response.plan_id, points_of(response.path)))

    known: set[str] = set()

    def planned(request: PlanRoute.Request) -> RouteDistribution:
        response = plan_when_map_arrives(client, request)
        assert response.error_code == PlanRoute.Response.NONE, response.error_msg
        seen.answered.append(response.distribution)
        known.add(response.distribution.plan_id)
        return response.distribution

    def published() -> RouteDistribution:
        """The next plan the node publishes that no answer has named (the mission's)."""
        assert client.spin_until(lambda: any(d.plan_id not in known for d in distributions),
                                 timeout=60), 'the node published no new plan'
        new = next(d for d in distributions if d.plan_id not in known)
        known.add(new.plan_id)
        return new

    first = planned(plan_request())
    for _ in range(dispatches):
        dispatch(first.plan_id)
    two = planned(plan_request(radius=1.0, k=2))
    dispatch(two.plan_id)
    path = client.call(GetPlan, f'{NODE}/get_plan',
                       GetPlan.Request(start=pose((1.0, 5.0)), goal=pose((15.0, 5.0))))
    assert path.plan.poses, 'get_plan returned no path'
    seen.dispatches.append(('', points_of(path.plan)))
    van = Vehicle(client)
    van.wait_until_heard((1.0, 5.0))
    van.go_to((15.0, 5.0))
    route = van.wait_for_paths(1)
    seen.published.append(published())
    seen.dispatches.append((seen.published[-1].plan_id, route))
    van.drive_along(route, until_x=4.0)
    MapPublisher(client, 'reward_map').publish(occupancy_grid_msg(reward_map()))
    route = van.wait_for_paths(2)
    seen.published.append(published())   # the replan from the vehicle's pose
    seen.dispatches.append((seen.published[-1].plan_id, route))
    client.call(CancelMission, f'{NODE}/cancel_mission', CancelMission.Request())
    van.wait_for_state(MissionState.CANCELED)
    env = paper_example()
    MapPublisher(client, 'polygon_map', PolygonMap).publish(polygon_map_msg(env, 'map'))
    assert client.spin_until(lambda: any('polygon_map accepted' in m.msg for m in logged),
                             timeout=30), 'the node did not accept the polygon map'
    start, goal = polygon_terminals(env)
    on_polygon = client.call(PlanRoute, f'{NODE}/plan_route', plan_request(start=start, goal=goal,
                                                                          radius=1.3))
    assert on_polygon.error_code == PlanRoute.Response.NONE, on_polygon.error_msg
    seen.answered.append(on_polygon.distribution)
    known.add(on_polygon.distribution.plan_id)
    dispatch(on_polygon.distribution.plan_id)
    return seen


def record(out: Path, dispatches: int = 2) -> None:
    """Record the scenario with a real node and copy its session directory to ``out``."""
    with tempfile.TemporaryDirectory() as tmp, DomainLease() as lease:
        logs = Path(tmp) / 'logs'
        node = NodeProcess(lease.domain_id, Path(tmp) / 'node.log',
                           parameters={**LOGGED, 'log_dir': str(logs)})
        client = RosClient(lease.domain_id)
        try:
            run_scenario(client, dispatches)
        finally:
            client.close()
            node.stop(signal.SIGINT)
        (session,) = logs.iterdir()
        if out.exists():
            shutil.rmtree(out)
        shutil.copytree(session, out)
    size = sum(p.stat().st_size for p in out.iterdir())
    print(f'{out}: {len(list(out.iterdir()))} files, {size / 1024:.0f} KiB')


if __name__ == '__main__':
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('out', type=Path)
    record(parser.parse_args().out)
