"""The main job on the shipped demo map (``scripts/demo``).

Starts ``ambush_planner_node`` in its own process on a private ROS domain, publishes the demo
city district (a depot and a bank, ``ambush_planner/data/demo_city.*``) on ``map``, calls
``~/plan_route`` once and ``~/dispatch`` a few times over DDS, prints the game value and the
routes' probabilities, draws the distribution to a PNG and leaves the node's MCAP run log.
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
from ambush_planner_msgs.msg import RouteDistribution
from ambush_planner_msgs.srv import DispatchRoute, PlanRoute
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid as OccupancyGridMsg
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from ..demo_map import demo_map
from ..occupancy import OccupancyGrid
from .client_warm_up import settle
from .conversions import occupancy_grid_msg, path_points
from .domain import DomainLease, local_ros_env

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
NODE = '/ambush_planner'


def _pose(xy) -> PoseStamped:
    pose = PoseStamped()
    pose.header.frame_id = 'map'
    pose.pose.position.x, pose.pose.position.y = map(float, xy)
    pose.pose.orientation.w = 1.0
    return pose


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


def save_figure(grid: OccupancyGrid, distribution: RouteDistribution, dispatched: list[np.ndarray],
                meta: dict, path: Path) -> None:
    """The map, BLUE's routes (width proportional to probability), RED's reach discs (shade
    proportional to probability) and the dispatched paths."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection, PatchCollection
    from matplotlib.patches import Circle

    x0, y0, x1, y1 = grid.bounds
    fig, ax = plt.subplots(figsize=(10, 10 * (y1 - y0) / (x1 - x0) + 0.8))
    occupied = grid.occupied_mask().astype(float) + 0.45 * (grid.data < 0)
    ax.imshow(occupied, origin='lower', extent=(x0, x1, y0, y1), cmap='Greys', vmin=0, vmax=1.6)
    sites = distribution.ambush_strategy
    if sites:
        top = max(s.probability for s in sites)
        discs = [Circle((s.position.x, s.position.y), s.radius) for s in sites]
        ax.add_collection(PatchCollection(discs, facecolor='red', edgecolor='none',
                                          alpha=None, array=None,
                                          color=[(0.85, 0.1, 0.1, 0.05 + 0.45 * s.probability / top)
                                                 for s in sites]))
    routes = distribution.routes
    top = max((r.probability for r in routes), default=1.0)
    ax.add_collection(LineCollection([path_points(r.path) for r in routes],
                                     linewidths=[0.4 + 5.0 * r.probability / top for r in routes],
                                     colors=(0.1, 0.3, 1.0, 0.75), capstyle='round'))
    for points in dispatched:
        ax.plot(points[:, 0], points[:, 1], color='orange', lw=1.2, ls='--')
    for key, marker in (('start', 's'), ('goal', '*')):
        x, y = meta[key]
        ax.plot(x, y, marker, color='green', ms=14, mec='k')
        ax.annotate(meta.get(f'{key}_name', key), (x, y), xytext=(6, 6),
                    textcoords='offset points', fontsize=11, weight='bold')
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect('equal')
    ax.set_xlabel('x (m)')
    ax.set_ylabel('y (m)')
    ax.set_title(f'value {distribution.game_value:.4f} (P[ambushed]), R = '
                 f'{distribution.ambush_radius:g} m, {len(routes)} routes, '
                 f'{len(sites)} RED sites; dashed: dispatched')
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def run(out: Path, dispatches: int, radius: float | None, timeout: float) -> int:
    grid, meta = demo_map()
    radius = radius or float(meta['ambush_radius'])
    out.mkdir(parents=True, exist_ok=True)
    log_dir = out / 'logs'
    x0, y0, x1, y1 = grid.bounds
    print(f'ambush_planner demo: city district {x1 - x0:g} x {y1 - y0:g} m, '
          f'{meta["start_name"]} {tuple(meta["start"])} -> {meta["goal_name"]} '
          f'{tuple(meta["goal"])}, ambush reach R = {radius:g} m')
    with DomainLease() as lease:
        print(f'[1/5] starting ambush_planner_node (ROS_DOMAIN_ID={lease.domain_id}, '
              'localhost discovery)')
        node_log = open(out / 'node.log', 'w')
        node = subprocess.Popen(
            [sys.executable, '-m', 'ambush_planner.ros.node', '--ros-args',
             '-p', f'ambush_radius:={radius}', '-p', f"log_dir:='{log_dir}'"],
            env=local_ros_env(lease.domain_id), stdout=node_log, stderr=subprocess.STDOUT)
        client = Client(lease.domain_id)
        try:
            print('[2/5] publishing the demo map on /map (transient local)')
            publisher = client.node.create_publisher(OccupancyGridMsg, 'map', LATCHED)
            publisher.publish(occupancy_grid_msg(grid, client.node.get_clock().now().to_msg()))
            print('[3/5] calling ~/plan_route ...', flush=True)
            started = time.monotonic()
            request = PlanRoute.Request(start=_pose(meta['start']), goal=_pose(meta['goal']))
            while True:
                response = client.call(PlanRoute, f'{NODE}/plan_route', request, timeout)
                if response.error_code != PlanRoute.Response.NO_MAP or \
                        time.monotonic() - started > timeout:
                    break
                time.sleep(0.1)
            if response.error_code != PlanRoute.Response.NONE:
                print(f'plan_route failed (code {response.error_code}): {response.error_msg}',
                      file=sys.stderr)
                return 1
            d = response.distribution
            print(f'      plan {d.plan_id} in {time.monotonic() - started:.1f} s: '
                  f'{d.num_vertices} vertices, {d.num_edges} edges, {d.num_ambush_sites} sites')
            print(f'      game value {d.game_value:.4f}: the probability that RED ambushes BLUE '
                  f'(certificate gap {d.certificate_gap:.1e}); against an ambush anywhere on '
                  f'the map at most {d.guaranteed_value:.4f}')
            shown = min(10, len(d.routes))
            print(f'      BLUE: {len(d.routes)} routes; the {shown} most probable:')
            for i, route in enumerate(d.routes[:shown]):
                points = path_points(route.path)
                length = float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum())
                print(f'        route {i + 1:3d}: p = {route.probability:.4f}, {length:6.1f} m')
            print(f'      RED: {len(d.ambush_strategy)} ambush sites with positive probability')
            print(f'[4/5] dispatching {dispatches} realized paths (drawn from OS entropy):')
            dispatched = []
            for _ in range(dispatches):
                r = client.call(DispatchRoute, f'{NODE}/dispatch', DispatchRoute.Request(), timeout)
                points = path_points(r.path)
                dispatched.append(points)
                print(f'        path with p = {r.probability:.4f}, {len(points)} poses')
            figure = out / 'distribution.png'
            save_figure(grid, d, dispatched, meta, figure)
        finally:
            client.close()
            node.send_signal(signal.SIGINT)
            try:
                node.wait(30)
            except subprocess.TimeoutExpired:
                node.kill()
            node_log.close()
    logs = sorted(log_dir.rglob('*.mcap')) if log_dir.exists() else []
    print(f'[5/5] figure: {figure}')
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
