"""Missions: drive the vehicle from where it is to a goal, and replan as the maps change.

Pure Python (no rclpy), so it is tested on its own; the node feeds it poses, goals and map
changes and publishes what it decides. Positions are map-frame metres; times are seconds of
a monotonic clock the caller chooses.

- :class:`Mission`: one trip to a goal. It keeps the trajectory the vehicle has driven since
  the mission started (its poses, one every :data:`TRACK_SPACING` x R) and the route it is
  driving, ends on arrival within ``goal_tolerance``, and gives the safe zones of a plan from
  the vehicle's position (:meth:`Mission.start_zones`).
- :class:`ReplanThrottle`: *throttle, never debounce*. A change starts its replan at once,
  unless a replan is running (then as soon as it ends) or one started less than
  :data:`REPLAN_INTERVAL` ago. A stream of changes therefore replans back to back, each
  replan planned on the latest maps, instead of postponing the replan until the stream stops.
- :func:`route_blocked`: whether a map blocks the rest of a route (when a replan fails, the
  vehicle keeps its route only if nothing blocks it).

The safe zones of a plan from mid-route (the game's reasoning is in ``docs/vehicle.md``): RED
set its ambush before the vehicle left and the vehicle has not been caught, so the ambush is
not within R of any point the vehicle has been. Poses come as samples: every kept pose is
within ``s`` of the polyline through the kept poses, where ``s`` is the larger of the keeping
spacing and the largest jump between two consecutive poses; so every point within ``R - s``
of that polyline is within R of a place the vehicle has been, and RED gets no reward there.
The depot keeps its disc (RED could not set up there when the vehicle left), and the goal
keeps its own (the planner adds it).
"""
from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field

import numpy as np
from shapely.geometry import LineString, Point

from ..occupancy import OccupancyGrid
from ..polygon import PolygonEnvironment
from ..sampled import SafeZone, SampledGameSettings

#: Least time (s) between the starts of two replans of one mission.
REPLAN_INTERVAL = 0.25
#: A pose is kept in the driven trajectory when it is this many R from the last kept one.
TRACK_SPACING = 1 / 8


class MissionState(enum.IntEnum):
    """A mission's state (the values of ``ambush_planner_msgs/MissionState``)."""

    IDLE = 0
    PLANNING = 1
    DRIVING = 2
    SUCCEEDED = 3
    CANCELED = 4
    PREEMPTED = 5
    FAILED = 6


ACTIVE = (MissionState.PLANNING, MissionState.DRIVING)


@dataclass
class Mission:
    """One trip from the vehicle's position at ``origin`` to ``goal`` (see the module docstring).

    ``ambush_radius`` and ``num_ambushes`` are the game's R (m) and k for every plan of the
    mission; ``depot_radius`` the safe radius (m) its first plan had around ``origin``.
    ``route`` is the realization the vehicle drives (``(N, 2)``), ``plan_id`` its plan;
    ``throttle`` says when its next replan may start.
    """

    mission_id: str
    goal: tuple[float, float]
    origin: tuple[float, float]
    ambush_radius: float
    num_ambushes: int
    goal_tolerance: float
    depot_radius: float
    state: MissionState = MissionState.PLANNING
    plan_id: str = ''
    route: np.ndarray | None = None
    replans: int = 0
    error_code: int = 0
    message: str = ''
    driven: list[tuple[float, float]] = field(default_factory=list)
    position: tuple[float, float] = (math.nan, math.nan)
    largest_step: float = 0.0        # the largest jump between two consecutive poses (m)
    throttle: ReplanThrottle = field(default_factory=lambda: ReplanThrottle())

    def __post_init__(self) -> None:
        self.driven = [self.origin]
        self.position = self.origin

    @property
    def active(self) -> bool:
        return self.state in ACTIVE

    @property
    def spacing(self) -> float:
        """How far apart the kept poses of the driven trajectory are (m)."""
        return TRACK_SPACING * self.ambush_radius

    def record(self, xy: tuple[float, float]) -> bool:
        """A new vehicle pose; returns whether it is within ``goal_tolerance`` of the goal."""
        xy = (float(xy[0]), float(xy[1]))
        self.largest_step = max(self.largest_step, math.dist(xy, self.position))
        self.position = xy
        if math.dist(xy, self.driven[-1]) >= self.spacing:
            self.driven.append(xy)
        return math.dist(xy, self.goal) <= self.goal_tolerance

    def start_zones(self) -> tuple[SafeZone, ...]:
        """The safe zones of a plan from the vehicle's position: the depot's disc and the
        driven trajectory with radius ``R - s`` (see the module docstring)."""
        track = self.driven + ([self.position] if self.position != self.driven[-1] else [])
        margin = max(self.spacing, self.largest_step)
        return (SafeZone.along([self.origin], self.depot_radius),
                SafeZone.along(track, max(0.0, self.ambush_radius - margin)))

    def drive(self, plan_id: str, route: np.ndarray, replan: bool) -> None:
        """The vehicle was sent ``route`` of plan ``plan_id``."""
        self.plan_id, self.route = plan_id, np.asarray(route, dtype=float)
        self.state = MissionState.DRIVING
        self.error_code, self.message = 0, ''
        if replan:
            self.replans += 1

    def end(self, state: MissionState, message: str = '', error_code: int = 0) -> None:
        self.state, self.message, self.error_code = state, message, error_code

    def remaining_route(self) -> np.ndarray | None:
        """The part of ``route`` ahead of the vehicle: from the point of the route nearest to
        its position on (``None`` before the first route)."""
        if self.route is None:
            return None
        if len(self.route) < 2:
            return self.route
        line = LineString(self.route)
        along = line.project(Point(self.position))
        lengths = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(self.route, axis=0),
                                                                  axis=1))])
        later = self.route[lengths > along]
        here = np.asarray(line.interpolate(along).coords[0])
        return np.vstack([here, later]) if len(later) else here.reshape(1, 2)


class ReplanThrottle:
    """When a replan may start (see the module docstring): call :meth:`changed` on every
    change, :meth:`started` and :meth:`finished` around every replan, and start one whenever
    :meth:`due` says so."""

    def __init__(self, interval: float = REPLAN_INTERVAL) -> None:
        self.interval = interval
        self._changed_at: float | None = None
        self._running = False
        self._last_start = -math.inf

    @property
    def pending(self) -> bool:
        """Whether a change waits for its replan."""
        return self._changed_at is not None

    def changed(self, now: float) -> None:
        if self._changed_at is None:
            self._changed_at = now

    def due(self, now: float) -> bool:
        return (self._changed_at is not None and not self._running
                and now - self._last_start >= self.interval)

    def started(self, now: float) -> None:
        """A replan starts on the maps as they are now: it covers every change so far."""
        self._running, self._last_start, self._changed_at = True, now, None

    def finished(self) -> None:
        self._running = False


def route_blocked(world_map: OccupancyGrid | PolygonEnvironment, points: np.ndarray,
                  settings: SampledGameSettings) -> bool:
    """Whether ``points`` (a polyline, m) leaves the free space of ``world_map`` for a vehicle
    of ``settings.vehicle_radius`` (occupancy threshold and unknown cells as ``settings``)."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    if isinstance(world_map, PolygonEnvironment):
        free = world_map.free_space
        if settings.vehicle_radius > 0:
            free = free.buffer(-settings.vehicle_radius)
        return not free.covers(LineString(points) if len(points) > 1 else Point(points[0]))
    free = world_map.free_mask(settings.occupied_threshold, settings.unknown_is_occupied,
                               settings.vehicle_radius)
    dense = _densify(points, world_map.resolution / 2)
    row, col = world_map.world_to_cell(dense[:, 0], dense[:, 1])
    inside = (row >= 0) & (row < world_map.height) & (col >= 0) & (col < world_map.width)
    return not (inside.all() and free[row, col].all())


def _densify(points: np.ndarray, step: float) -> np.ndarray:
    """Points at most ``step`` apart along the polyline ``points``."""
    out = [points[:1]]
    for a, b in zip(points[:-1], points[1:]):
        n = max(1, int(math.ceil(float(np.linalg.norm(b - a)) / step)))
        out.append(a + np.linspace(0.0, 1.0, n + 1)[1:, None] * (b - a))
    return np.concatenate(out)
