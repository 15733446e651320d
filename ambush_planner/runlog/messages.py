"""Logged (decoded) messages to core objects, without ROS.

These read fields only, so they serve both the decoded messages of :mod:`mcap_ros2` and rclpy's
messages (:mod:`ambush_planner.ros.conversions` re-exports them); ``tests/runlog/test_messages.py``
checks both kinds give equal maps.
:func:`map_digest` identifies a map by content, for the run log's records.
"""
from __future__ import annotations

import hashlib
import json
import math
from typing import Any

import numpy as np

from ..errors import InvalidMapError
from ..occupancy import OccupancyGrid
from ..polygon import PolygonEnvironment


#: Tolerance on the norm of a unit quaternion and on its roll/pitch components.
UNIT_TOLERANCE = 1e-3


def yaw(q: Any, what: str = 'orientation') -> float:
    """Yaw (rad) of a planar unit quaternion; InvalidMapError names ``what`` when it is not
    finite, not of unit norm, or tilted (roll or pitch)."""
    values = (q.x, q.y, q.z, q.w)
    if not all(math.isfinite(v) for v in values):
        raise InvalidMapError(f'{what} is not finite: {values}')
    norm = math.sqrt(sum(v * v for v in values))
    if abs(norm - 1.0) > UNIT_TOLERANCE:
        raise InvalidMapError(f'{what} is not a unit quaternion (norm {norm:.6g})')
    if abs(q.x) > UNIT_TOLERANCE or abs(q.y) > UNIT_TOLERANCE:
        raise InvalidMapError(f'{what} is tilted (roll or pitch): only a yaw is supported')
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def occupancy_grid(msg: Any) -> OccupancyGrid:
    """A core grid from a decoded ``nav_msgs/OccupancyGrid``."""
    info = msg.info
    data = np.asarray(msg.data, dtype=np.int8)
    return OccupancyGrid.from_flat(info.width, info.height, info.resolution,
                                   (info.origin.position.x, info.origin.position.y,
                                    yaw(info.origin.orientation, 'map origin orientation')), data,
                                   frame_id=msg.header.frame_id)


def polygon_environment(msg: Any) -> PolygonEnvironment:
    """A core polygon environment from a decoded ``ambush_planner_msgs/PolygonMap``."""
    def ring(polygon: Any) -> list[list[float]]:
        return [[float(p.x), float(p.y)] for p in polygon.points]

    def xy(p: Any) -> list[float]:
        return [float(p.x), float(p.y)]

    return PolygonEnvironment.from_dict({
        'boundary': ring(msg.boundary), 'holes': [ring(h) for h in msg.holes],
        'source': [xy(msg.source_a), xy(msg.source_b)], 'sink': [xy(msg.sink_a), xy(msg.sink_b)]})


def pose_xy(pose: Any) -> tuple[float, float]:
    """Map-frame position (m) of a decoded ``geometry_msgs/PoseStamped``."""
    return float(pose.pose.position.x), float(pose.pose.position.y)


def pose_yaw(pose: Any) -> float:
    """Yaw (rad, counter-clockwise from +x) of a decoded ``geometry_msgs/PoseStamped`` (or
    any message with ``pose.orientation``): the heading the quaternion turns +x to in the
    plane, for a quaternion of any norm (0 for the zero quaternion)."""
    q = pose.pose.orientation
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), q.w * q.w + q.x * q.x - q.y * q.y - q.z * q.z)


def path_points(path: Any) -> np.ndarray:
    """The ``(N, 2)`` points (m) of a decoded ``nav_msgs/Path``."""
    return np.array([pose_xy(p) for p in path.poses], dtype=float).reshape(-1, 2)


def map_digest(world_map: OccupancyGrid | PolygonEnvironment) -> str:
    """SHA-256 of a core map's content (not of its CDR bytes: the serializer leaves alignment
    padding uninitialised, so equal messages can differ in bytes)."""
    if isinstance(world_map, OccupancyGrid):
        header = json.dumps([world_map.width, world_map.height, world_map.resolution,
                             list(world_map.origin), world_map.frame_id])
        return hashlib.sha256(header.encode() + world_map.data.tobytes()).hexdigest()
    return hashlib.sha256(json.dumps(world_map.to_dict(), sort_keys=True).encode()).hexdigest()
