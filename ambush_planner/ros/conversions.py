"""Message <-> core conversion, in one place, tested without DDS.

Reading messages (map, polygon map, poses, paths) works on the fields alone, so the readers live
in :mod:`ambush_planner.runlog.messages` and serve both rclpy messages and the decoded messages
of a run log; this module re-exports them and adds the writers.

Frames: every pose and point is in the map frame (``map_frame`` parameter, default ``map``),
metres; orientations are yaw about +z as unit quaternions.
"""
from __future__ import annotations

import array
import math
import struct
from collections.abc import Sequence

import numpy as np
from ambush_planner_msgs.msg import (AmbushSite, MissionState, PolygonMap, RouteDistribution,
                                     WeightedRoute)
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point, Point32, Polygon, Pose, PoseStamped, Quaternion
from nav_msgs.msg import OccupancyGrid as OccupancyGridMsg
from nav_msgs.msg import Path
from rclpy.serialization import serialize_message
from std_msgs.msg import ColorRGBA, Header
from visualization_msgs.msg import Marker, MarkerArray

from ..occupancy import OccupancyGrid
from ..polygon import PolygonEnvironment
from ..runlog.messages import path_points, pose_xy, pose_yaw
from ..sampled import SampledPlan
from .mission import Mission

#: Where a message's header stamp starts in its CDR bytes (after the encapsulation header),
#: and its layout (little-endian int32 seconds, uint32 nanoseconds).
CDR_STAMP = 4
STAMP = struct.Struct('<iI')

__all__ = ['markers_msg', 'mission_state_msg', 'occupancy_grid_msg', 'path_msg', 'path_points',
           'polygon_map_msg', 'pose_stamped', 'pose_xy', 'pose_yaw', 'quaternion_from_yaw',
           'route_distribution_msg']


def quaternion_from_yaw(yaw: float) -> Quaternion:
    return Quaternion(x=0.0, y=0.0, z=math.sin(yaw / 2.0), w=math.cos(yaw / 2.0))


def pose_stamped(xy: Sequence[float], frame_id: str, stamp: Time | None = None) -> PoseStamped:
    """A pose at ``xy`` (m) facing +x."""
    pose = PoseStamped(header=Header(frame_id=frame_id, stamp=stamp or Time()))
    pose.pose.position.x, pose.pose.position.y = float(xy[0]), float(xy[1])
    pose.pose.orientation.w = 1.0
    return pose


def mission_state_msg(mission: Mission, frame_id: str, stamp: Time | None = None) -> MissionState:
    """The published state of ``mission``."""
    goal = pose_stamped(mission.goal, frame_id, stamp)
    return MissionState(header=goal.header, mission_id=mission.mission_id,
                        state=int(mission.state), goal=goal, plan_id=mission.plan_id,
                        replans=mission.replans, error_code=mission.error_code,
                        message=mission.message)



# --- maps --------------------------------------------------------------------------------------
def occupancy_grid_msg(grid: OccupancyGrid, stamp: Time | None = None) -> OccupancyGridMsg:
    msg = OccupancyGridMsg()
    msg.header = Header(frame_id=grid.frame_id, stamp=stamp or Time())
    msg.info.map_load_time = stamp or Time()
    msg.info.resolution = float(grid.resolution)
    msg.info.width = grid.width
    msg.info.height = grid.height
    msg.info.origin = Pose()
    msg.info.origin.position.x, msg.info.origin.position.y = map(float, grid.origin[:2])
    msg.info.origin.orientation = quaternion_from_yaw(grid.origin[2])
    msg.data = array.array('b', grid.data.tobytes())
    return msg


def polygon_map_msg(env: PolygonEnvironment, frame_id: str, stamp: Time | None = None) -> PolygonMap:
    doc = env.to_dict()

    def polygon(points: Sequence[Sequence[float]]) -> Polygon:
        return Polygon(points=[Point32(x=float(x), y=float(y), z=0.0) for x, y in points])

    def point(p: Sequence[float]) -> Point:
        return Point(x=float(p[0]), y=float(p[1]), z=0.0)

    return PolygonMap(header=Header(frame_id=frame_id, stamp=stamp or Time()),
                      boundary=polygon(doc['boundary']), holes=[polygon(h) for h in doc['holes']],
                      source_a=point(doc['source'][0]), source_b=point(doc['source'][1]),
                      sink_a=point(doc['sink'][0]), sink_b=point(doc['sink'][1]))


# --- routes ------------------------------------------------------------------------------------
def path_msg(points: np.ndarray, frame_id: str, stamp: Time | None = None) -> Path:
    """A ``nav_msgs/Path`` through ``points`` (N x 2, metres), each pose facing the next point."""
    points = np.asarray(points, dtype=float)
    header = Header(frame_id=frame_id, stamp=stamp or Time())
    if len(points) > 1:
        steps = np.diff(points, axis=0)
        yaws = np.arctan2(steps[:, 1], steps[:, 0])
        yaws = np.append(yaws, yaws[-1])
    else:
        yaws = np.zeros(len(points))
    poses = []
    for (x, y), yaw in zip(points, yaws):
        pose = PoseStamped(header=header)
        pose.pose.position.x, pose.pose.position.y = float(x), float(y)
        pose.pose.orientation = quaternion_from_yaw(float(yaw))
        poses.append(pose)
    return Path(header=header, poses=poses)


class PathTemplate:
    """A route's ``nav_msgs/Path`` built and serialised once: a draw only sets the header's
    stamp (the poses keep a zero stamp: the header's applies), in the message and in its CDR
    bytes alike, so every realization of a route costs no conversion of its poses."""

    def __init__(self, points: np.ndarray, frame_id: str) -> None:
        self.frame_id = frame_id
        self.poses = path_msg(points, frame_id).poses
        self._cdr = serialize_message(Path(header=Header(frame_id=frame_id), poses=self.poses))

    def message(self, stamp: Time) -> Path:
        """The path stamped ``stamp`` (its poses are shared: do not modify them)."""
        return Path(header=Header(frame_id=self.frame_id, stamp=stamp), poses=self.poses)

    def serialized(self, stamp: Time) -> bytes:
        """``serialize_message(self.message(stamp))``: the stamp written into the bytes (CDR:
        a 4-byte encapsulation header, then ``header.stamp.sec``, ``header.stamp.nanosec``)."""
        return self._cdr[:CDR_STAMP] + STAMP.pack(stamp.sec, stamp.nanosec) \
            + self._cdr[CDR_STAMP + STAMP.size:]


def route_distribution_msg(plan: SampledPlan, plan_id: str, frame_id: str,
                           stamp: Time | None = None) -> RouteDistribution:
    """The published form of a plan: BLUE's weighted routes and RED's sites (no realization)."""
    stamp = stamp or Time()
    settings = plan.settings
    return RouteDistribution(
        header=Header(frame_id=frame_id, stamp=stamp), plan_id=plan_id,
        game_value=float(plan.value), guaranteed_value=float(plan.guaranteed_value),
        certificate_gap=float(plan.certificate.gap), num_ambushes=int(settings.num_ambushes),
        ambush_radius=float(settings.ambush_radius),
        routes=[WeightedRoute(probability=float(r.probability),
                              path=path_msg(r.points, frame_id, stamp)) for r in plan.routes],
        ambush_strategy=[AmbushSite(position=Point(x=s.x, y=s.y, z=0.0),
                                    radius=float(settings.ambush_radius), reward=s.reward,
                                    probability=s.probability) for s in plan.red],
        num_vertices=int(plan.num_vertices), num_edges=int(plan.num_edges),
        num_ambush_sites=int(plan.num_ambush_sites),
        solve_time=float(plan.build_seconds + plan.solve_seconds),
        expected_length=plan.expected_length, shortest_length=float(plan.shortest_length),
        max_length_ratio=float(settings.max_length_ratio))


#: Marker colours (r, g, b): BLUE's routes, RED's sites, the guarded start/goal zones.
BLUE, RED, GREEN = (0.1, 0.35, 1.0), (0.9, 0.1, 0.1), (0.1, 0.7, 0.2)


def _color(rgb: tuple[float, float, float], alpha: float) -> ColorRGBA:
    return ColorRGBA(r=rgb[0], g=rgb[1], b=rgb[2], a=float(alpha))


def markers_msg(plan: SampledPlan, frame_id: str, stamp: Time | None = None) -> MarkerArray:
    """RViz/Foxglove markers: routes (width proportional to probability), RED's sites as discs of
    radius R (opacity proportional to probability), the safe zones at start and goal."""
    stamp = stamp or Time()
    header = Header(frame_id=frame_id, stamp=stamp)
    radius = float(plan.settings.ambush_radius)
    markers = [Marker(header=header, action=Marker.DELETEALL)]
    for i, route in enumerate(plan.routes):
        m = Marker(header=header, ns='routes', id=i, type=Marker.LINE_STRIP, action=Marker.ADD)
        m.pose.orientation.w = 1.0
        m.scale.x = max(0.02, float(route.probability) * radius)
        m.color = _color(BLUE, 0.9)
        m.points = [Point(x=float(x), y=float(y), z=0.05) for x, y in route.points]
        markers.append(m)
    top = max((s.probability for s in plan.red), default=1.0)
    for i, site in enumerate(plan.red):
        m = Marker(header=header, ns='ambush_sites', id=i, type=Marker.CYLINDER, action=Marker.ADD)
        m.pose.position = Point(x=site.x, y=site.y, z=0.01)
        m.pose.orientation.w = 1.0
        m.scale.x = m.scale.y = 2 * radius
        m.scale.z = 0.02
        m.color = _color(RED, 0.05 + 0.6 * site.probability / top)
        markers.append(m)
    if plan.routes:
        safe = float(plan.settings.safe_radius_m(at_pose=True))
        ends = (plan.routes[0].points[0], plan.routes[0].points[-1])
        for i, (x, y) in enumerate(ends):
            m = Marker(header=header, ns='safe_zones', id=i, type=Marker.CYLINDER,
                       action=Marker.ADD)
            m.pose.position = Point(x=float(x), y=float(y), z=0.0)
            m.pose.orientation.w = 1.0
            m.scale.x = m.scale.y = max(2 * safe, 0.01)
            m.scale.z = 0.01
            m.color = _color(GREEN, 0.3)
            markers.append(m)
    return MarkerArray(markers=markers)
