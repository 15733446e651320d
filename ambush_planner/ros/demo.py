"""The main job on the shipped demo map (``scripts/demo``).

Starts ``ambush_planner_node`` in its own process on a private ROS domain, publishes the demo
city district (a depot and a bank, ``ambush_planner/data/demo_city.*``) on ``map``, calls
``~/plan_route`` once and ``~/dispatch`` a few times over DDS and prints the game value and the
routes' probabilities. Then a mission: a simulated van (:class:`SimulatedVan`, driven by this
client) publishes ``vehicle_pose`` while it follows ``~/dispatched_path`` to the bank; a street
ahead of it closes mid-route (a new ``map``), the van halts, the node replans from the van's
position and the van drives the new route. It draws both to PNGs and leaves the node's MCAP run
log.
"""
from __future__ import annotations

import argparse
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import rclpy
from ambush_planner_msgs.msg import MissionState
from ambush_planner_msgs.srv import DispatchRoute, PlanRoute
from geometry_msgs.msg import PoseStamped, PoseWithCovarianceStamped
from nav_msgs.msg import OccupancyGrid as OccupancyGridMsg
from nav_msgs.msg import Path as PathMsg
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor

from ..demo_map import demo_map
from ..figures.demo import MissionTrace, Site, save_distribution_figure, save_mission_figure
from ..geometry import polyline_length
from ..occupancy import OccupancyGrid
from .client_warm_up import settle
from .conversions import occupancy_grid_msg, path_points, pose_stamped
from .domain import DomainLease, local_ros_env
from .qos import EVERY, LATCHED

NODE = '/ambush_planner'
#: The simulated van: its speed (m/s), how often it publishes its pose (s), where (x, m) the
#: street ahead closes, and the x range (m) of the closure.
SPEED, POSE_PERIOD = 4.0, 0.1
CLOSE_AT_X, CLOSURE_X = 12.0, (28.0, 31.0)


class SimulatedVan:
    """A point vehicle that drives along the last route it was given at ``SPEED`` (no
    dynamics); ``halted`` stops it where it is."""

    def __init__(self, position) -> None:
        self.position = np.asarray(position, dtype=float)
        self.route: np.ndarray | None = None
        self.halted = False
        self.trail = [self.position.copy()]

    def follow(self, route: np.ndarray) -> None:
        self.route, self.halted = (route if len(route) else None), False

    def step(self, dt: float) -> None:
        """Move ``SPEED * dt`` metres along the route (from its point nearest the van)."""
        if self.route is None or self.halted:
            return
        left = SPEED * dt
        route = self.route
        nearest = int(np.argmin(np.linalg.norm(route - self.position, axis=1)))
        ahead = route[nearest:]
        if nearest + 1 < len(route) and np.dot(route[nearest + 1] - route[nearest],
                                                self.position - route[nearest]) > 0:
            ahead = route[nearest + 1:]          # already past the nearest point
        for target in ahead:
            gap = float(np.linalg.norm(target - self.position))
            if gap >= left:
                self.position = self.position + (target - self.position) * (left / max(gap, 1e-12))
                break
            self.position, left = target.astype(float), left - gap
        self.trail.append(self.position.copy())


def closure_ahead(grid: OccupancyGrid, route: np.ndarray) -> tuple[OccupancyGrid, tuple]:
    """The demo map with the street that ``route`` takes at x in ``CLOSURE_X`` closed across
    its whole width; returns the closed map and the closure box (x0, x1, y0, y1)."""
    x0, x1 = CLOSURE_X
    middle = route[np.argmin(np.abs(route[:, 0] - (x0 + x1) / 2))]
    free = grid.free_mask()
    row, col = grid.world_to_cell(np.array([middle[0]]), np.array([middle[1]]))
    row, col = int(row[0]), int(col[0])
    low, high = row, row
    while low > 0 and free[low - 1, col]:
        low -= 1
    while high + 1 < grid.height and free[high + 1, col]:
        high += 1
    y0, y1 = grid.origin[1] + low * grid.resolution, grid.origin[1] + (high + 1) * grid.resolution
    data = np.array(grid.data)
    c0, c1 = int(round((x0 - grid.origin[0]) / grid.resolution)), \
        int(round((x1 - grid.origin[0]) / grid.resolution))
    data[low:high + 1, c0:c1] = 100
    closed = OccupancyGrid(data=data, resolution=grid.resolution, origin=grid.origin,
                           frame_id=grid.frame_id)
    return closed, (x0, x1, y0, y1)


def _pose(xy) -> PoseStamped:
    return pose_stamped(xy, 'map')


class Client:
    """A client node on its own context, in the demo's domain."""

    def __init__(self, domain_id: int) -> None:
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node('ambush_planner_demo', context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._clients: dict[str, object] = {}

    def call(self, srv_type, name: str, request, timeout: float):
        deadline = time.monotonic() + timeout
        client = self._clients.get(name)
        if client is None:
            client = self.node.create_client(srv_type, name)
            while not client.service_is_ready():
                if time.monotonic() > deadline:
                    raise TimeoutError(f'{name} did not come up within {timeout:.0f} s')
                self.executor.spin_once(timeout_sec=0.1)
            settle(self.executor)                 # see client_warm_up: a first response
            self._clients[name] = client
        future = client.call_async(request)
        self.executor.spin_until_future_complete(future, timeout_sec=max(1.0, deadline - time.monotonic()))
        if not future.done():
            raise TimeoutError(f'no answer from {name} within {timeout:.0f} s')
        return future.result()

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


def drive_mission(client: Client, grid: OccupancyGrid, meta: dict, map_publisher,
                  timeout: float) -> MissionTrace:
    """The mission part of the demo (see the module docstring); prints what happens."""
    node = client.node
    van = SimulatedVan(meta['start'])
    paths: list[tuple[float, np.ndarray]] = []
    states: list[MissionState] = []
    node.create_subscription(PathMsg, f'{NODE}/dispatched_path',
                             lambda msg: paths.append((time.monotonic(), path_points(msg))), 10)
    node.create_subscription(MissionState, f'{NODE}/mission_state', states.append, EVERY)
    pose_pub = node.create_publisher(PoseWithCovarianceStamped, 'vehicle_pose', 10)
    goal_pub = node.create_publisher(PoseStamped, 'goal_pose', 10)

    poses_sent = []

    def publish_pose() -> None:
        van.step(POSE_PERIOD)
        poses_sent.append(van.position)
        msg = PoseWithCovarianceStamped()
        msg.header.frame_id = 'map'
        msg.header.stamp = node.get_clock().now().to_msg()
        msg.pose.pose.position.x, msg.pose.pose.position.y = map(float, van.position)
        msg.pose.pose.orientation.w = 1.0
        pose_pub.publish(msg)

    node.create_timer(POSE_PERIOD, publish_pose)

    def spin_until(predicate, what: str) -> None:
        deadline = time.monotonic() + timeout
        while not predicate():
            if time.monotonic() > deadline:
                raise TimeoutError(f'{what} within {timeout:.0f} s')
            client.executor.spin_once(timeout_sec=0.02)

    spin_until(lambda: goal_pub.get_subscription_count() > 0 and
               pose_pub.get_subscription_count() > 0, 'the node did not subscribe')
    spin_until(lambda: len(poses_sent) > 5, 'the van did not publish its pose')
    print(f'[5/7] mission: a simulated van at the {meta["start_name"]} publishes vehicle_pose '
          f'every {POSE_PERIOD:g} s; goal_pose = the {meta["goal_name"]}', flush=True)
    goal_pub.publish(_pose(meta['goal']))
    spin_until(lambda: paths, 'no route on ~/dispatched_path')
    first = paths[0][1]
    van.follow(first)
    print(f'      route received ({len(first)} poses); the van drives at {SPEED:g} m/s')
    spin_until(lambda: van.position[0] >= CLOSE_AT_X, 'the van did not drive')
    closed, box = closure_ahead(grid, first)
    van.halted = True
    driven = np.array(van.trail)
    closed_at = time.monotonic()
    map_publisher.publish(occupancy_grid_msg(closed, node.get_clock().now().to_msg()))
    print(f'[6/7] the street ahead closes at x {box[0]:g}-{box[1]:g} m, y {box[2]:g}-{box[3]:g} '
          f'm (a new map); the van halts at ({van.position[0]:.1f}, {van.position[1]:.1f})',
          flush=True)
    spin_until(lambda: len(paths) > 1, 'no new route after the closure')
    arrived, new = paths[1]
    print(f'      new route {arrived - closed_at:.2f} s after the closure, starting '
          f'{np.linalg.norm(new[0] - van.position):.2f} m from the van, around the closure')
    van.follow(new)
    mark = len(van.trail)
    spin_until(lambda: states and states[-1].state == MissionState.SUCCEEDED,
               'the van did not arrive')
    print(f'[7/7] arrived at the {meta["goal_name"]}: mission {states[-1].mission_id} '
          f'succeeded after {states[-1].replans} replan(s)')
    return MissionTrace(first=first, driven=driven, closure=box, new=new,
                        after=np.array(van.trail[mark:]).reshape(-1, 2))


def start_node(domain_id: int, radius: float, log_dir: Path, out: Path) -> subprocess.Popen:
    """``ambush_planner_node`` in its own process, its output in ``out / 'node.log'``."""
    with open(out / 'node.log', 'w') as node_log:
        return subprocess.Popen(
            [sys.executable, '-m', 'ambush_planner.ros.start', '--ros-args',
             '-p', f'ambush_radius:={radius}', '-p', f"log_dir:='{log_dir}'"],
            env=local_ros_env(domain_id), stdout=node_log, stderr=subprocess.STDOUT)


def stop_node(node: subprocess.Popen) -> None:
    """SIGINT (the node closes its run log), then SIGKILL after 30 s."""
    node.send_signal(signal.SIGINT)
    try:
        node.wait(30)
    except subprocess.TimeoutExpired:
        node.kill()


def plan_route(client: Client, meta: dict, timeout: float):
    """``~/plan_route`` from the demo's start to its goal, asked again while the node has no map
    yet; returns the response."""
    started = time.monotonic()
    request = PlanRoute.Request(start=_pose(meta['start']), goal=_pose(meta['goal']))
    while True:
        response = client.call(PlanRoute, f'{NODE}/plan_route', request, timeout)
        if response.error_code != PlanRoute.Response.NO_MAP or \
                time.monotonic() - started > timeout:
            return response
        time.sleep(0.1)


def print_plan(d, seconds: float) -> None:
    """The plan's value, size, most probable routes and RED's support."""
    print(f'      plan {d.plan_id} in {seconds:.1f} s: '
          f'{d.num_vertices} vertices, {d.num_edges} edges, {d.num_ambush_sites} sites')
    print(f'      value {d.game_value:.4f}: the probability that an ambush anywhere on the map '
          f'catches the van (LP certificate gap {d.certificate_gap:.1e})')
    print(f'      expected route length {d.expected_length:.1f} m against the shortest path\'s '
          f'{d.shortest_length:.1f} m (+{100 * (d.expected_length / d.shortest_length - 1):.0f} '
          f'%: the price of the randomization; `ambush-planner front` shows the trade-off)')
    shown = min(10, len(d.routes))
    print(f'      BLUE: {len(d.routes)} routes; the {shown} most probable:')
    for i, route in enumerate(d.routes[:shown]):
        points = path_points(route.path)
        length = polyline_length(points)
        print(f'        route {i + 1:3d}: p = {route.probability:.4f}, {length:6.1f} m')
    print(f'      RED: {len(d.ambush_strategy)} ambush sites with positive probability')


def dispatch(client: Client, plan_id: str, count: int, timeout: float) -> list[np.ndarray]:
    """``count`` calls of ``~/dispatch`` for ``plan_id``; the realized paths' points."""
    dispatched = []
    for _ in range(count):
        r = client.call(DispatchRoute, f'{NODE}/dispatch',
                        DispatchRoute.Request(plan_id=plan_id), timeout)
        points = path_points(r.path)
        dispatched.append(points)
        print(f'        path with p = {r.probability:.4f}, {len(points)} poses')
    return dispatched


def run(out: Path, dispatches: int, radius: float | None, timeout: float) -> int:
    grid, meta = demo_map()
    radius = radius or float(meta['ambush_radius'])
    out.mkdir(parents=True, exist_ok=True)
    log_dir = out / 'logs'
    figure, mission_figure = out / 'distribution.png', out / 'mission.png'
    x0, y0, x1, y1 = grid.bounds
    print(f'ambush_planner demo: city district {x1 - x0:g} x {y1 - y0:g} m, '
          f'{meta["start_name"]} {tuple(meta["start"])} -> {meta["goal_name"]} '
          f'{tuple(meta["goal"])}, ambush reach R = {radius:g} m')
    with DomainLease() as lease:
        print(f'[1/7] starting ambush_planner_node (ROS_DOMAIN_ID={lease.domain_id}, '
              'localhost discovery)')
        node = start_node(lease.domain_id, radius, log_dir, out)
        client = Client(lease.domain_id)
        try:
            print('[2/7] publishing the demo map on /map (transient local)')
            publisher = client.node.create_publisher(OccupancyGridMsg, 'map', LATCHED)
            publisher.publish(occupancy_grid_msg(grid, client.node.get_clock().now().to_msg()))
            print('[3/7] calling ~/plan_route ...', flush=True)
            started = time.monotonic()
            response = plan_route(client, meta, timeout)
            if response.error_code != PlanRoute.Response.NONE:
                print(f'plan_route failed (code {response.error_code}): {response.error_msg}',
                      file=sys.stderr)
                return 1
            d = response.distribution
            print_plan(d, time.monotonic() - started)
            print(f'[4/7] dispatching {dispatches} realized paths of plan {d.plan_id} '
                  '(drawn from OS entropy, returned to the caller):')
            dispatched = dispatch(client, d.plan_id, dispatches, timeout)
            save_distribution_figure(
                grid, [(r.probability, path_points(r.path)) for r in d.routes],
                [Site(s.position.x, s.position.y, s.radius, s.probability)
                 for s in d.ambush_strategy], dispatched, meta,
                f'value {d.game_value:.4f} (P[ambushed]), R = {d.ambush_radius:g} m, '
                f'{len(d.routes)} routes, {len(d.ambush_strategy)} RED sites; dashed: dispatched',
                figure)
            trace = drive_mission(client, grid, meta, publisher, timeout)
            save_mission_figure(grid, trace, meta, 'A mission: the street ahead closes, the '
                                'node replans from where the van is', mission_figure)
        finally:
            client.close()
            stop_node(node)
    logs = sorted(log_dir.rglob('*.mcap')) if log_dir.exists() else []
    print(f'      figures: {figure}, {mission_figure}')
    print(f'      node log: {out / "node.log"}')
    print(f'      MCAP run log: {log_dir} ({len(logs)} files)' if logs else
          f'      MCAP run log: {log_dir} (none written)')
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog='scripts/demo', description=__doc__.split('\n\n')[0])
    parser.add_argument('--out', type=Path, default=Path('out/demo'),
                        help='output directory (default out/demo)')
    parser.add_argument('--dispatches', type=int, default=5, help='paths to dispatch (default 5)')
    parser.add_argument('--radius', type=float, default=None,
                        help='ambush reach R in metres (default: the demo map\'s)')
    parser.add_argument('--timeout', type=float, default=120.0, help='seconds per service call')
    args = parser.parse_args(argv)
    return run(args.out.resolve(), args.dispatches, args.radius, args.timeout)


if __name__ == '__main__':
    sys.exit(main())
