"""Helpers of the mission tests: a client that plays the vehicle and watches what it receives."""
from __future__ import annotations

import time

import numpy as np
from ambush_planner_msgs.msg import MissionState, RouteDistribution
from geometry_msgs.msg import PoseStamped, PoseWithCovarianceStamped
from nav_msgs.msg import OccupancyGrid as OccupancyGridMsg
from nav_msgs.msg import Path

from ambush_planner.ros.conversions import (occupancy_grid_msg, path_points, pose_stamped,
                                            quaternion_from_yaw)
from ambush_planner.ros.qos import EVERY

from .harness import LATCHED, RosClient
from .maps import corridor_map, densify

NODE = '/ambush_planner'
#: A coarse graph keeps these solves well under a second: three corridors, three routes.
PARAMETERS = {'ambush_radius': 1.0, 'graph_spacing': 0.5, 'ambush_spacing': 0.5,
              'seed': 12345, 'log_dir': ''}


class Vehicle:
    """The vehicle's side of a planner ``node`` (a name like ``/ambush_planner``): it publishes
    poses and goals and records the paths, states and distributions it receives, each path with
    the monotonic time it arrived."""

    def __init__(self, client: RosClient, node: str = NODE, namespace: str = '',
                 pose_topic: str = 'vehicle_pose') -> None:
        self.client = client
        self.paths: list[tuple[float, np.ndarray]] = []
        self.states: list[MissionState] = []
        self.distributions: list[RouteDistribution] = []
        self.yaw = 0.0                      # the heading its poses report (rad)
        n = client.node
        n.create_subscription(Path, f'{node}/dispatched_path', self._on_path, 10)
        n.create_subscription(MissionState, f'{node}/mission_state', self.states.append, EVERY)
        n.create_subscription(RouteDistribution, f'{node}/route_distribution',
                              self.distributions.append, LATCHED)
        self._pose = n.create_publisher(PoseWithCovarianceStamped, f'{namespace}/{pose_topic}', 10)
        self._goal = n.create_publisher(PoseStamped, f'{namespace}/goal_pose', 10)

    def _on_path(self, msg: Path) -> None:
        self.paths.append((time.monotonic(), path_points(msg)))

    def at(self, xy) -> None:
        msg = PoseWithCovarianceStamped()
        msg.header.frame_id = 'map'
        msg.pose.pose.position.x, msg.pose.pose.position.y = map(float, xy)
        msg.pose.pose.orientation = quaternion_from_yaw(self.yaw)
        self._pose.publish(msg)

    def wait_until_heard(self, xy, timeout: float = 30.0) -> None:
        """Publish the pose until the node is up (its latched state arrived) and has it."""
        assert self.client.spin_until(lambda: self.states, timeout), 'no mission_state'
        assert self.client.spin_until(lambda: self._pose.get_subscription_count() > 0, timeout)
        for _ in range(5):                  # best effort on the node's side: send a few
            self.at(xy)
            self.client.spin_until(lambda: False, 0.05)

    def go_to(self, xy, frame='map') -> None:
        assert self.client.spin_until(lambda: self._goal.get_subscription_count() > 0, 30)
        self._goal.publish(pose_stamped(xy, frame))

    def wait_for_paths(self, count: int, timeout: float = 30.0) -> np.ndarray:
        assert self.client.spin_until(lambda: len(self.paths) >= count, timeout), \
            f'{len(self.paths)} paths received, expected {count}'
        return self.paths[count - 1][1]

    def wait_for_state(self, state: int, replans: int | None = None,
                       timeout: float = 30.0) -> MissionState:
        """The latest mission state once it is ``state`` (with ``replans``, if given)."""
        def reached() -> bool:
            return bool(self.states) and self.states[-1].state == state and (
                replans is None or self.states[-1].replans == replans)
        assert self.client.spin_until(reached, timeout), \
            f'states {[(s.state, s.replans) for s in self.states][-5:]}, expected {state}'
        return self.states[-1]

    def drive_along(self, path: np.ndarray, until_x: float, step: float = 0.1) -> np.ndarray:
        """Publish poses along ``path`` every ``step`` m up to the first point with x >=
        ``until_x``; returns the last position."""
        position = path[0]
        for position in densify(path, step):
            self.at(position)
            self.client.spin_until(lambda: False, 0.005)
            if position[0] >= until_x:
                break
        return np.asarray(position)


class MapStream:
    """Publishes maps on ``map`` at a fixed rate from the test's own executor loop."""

    def __init__(self, client: RosClient, topic: str = 'map') -> None:
        self.client = client
        self.pub = client.node.create_publisher(OccupancyGridMsg, topic, LATCHED)
        self.grid = corridor_map()

    def publish(self) -> None:
        self.pub.publish(occupancy_grid_msg(self.grid, self.client.node.get_clock().now().to_msg()))
