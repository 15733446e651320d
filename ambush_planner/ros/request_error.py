"""How a request the node cannot serve is answered: an error code and a message; the checks
every plan request passes before any solve.

The codes are ``PlanRoute``'s (they mirror Nav2's ``ComputePathToPose``); ``ComputeRoute``'s
result and ``MissionState`` use the same values.
"""
from __future__ import annotations

import math
from typing import Any

from ambush_planner_msgs.srv import PlanRoute

from . import conversions
from .parameters import MAX_AMBUSHES

from ..errors import (GoalOccupiedError, GoalOutsideMapError, InvalidGameError, InvalidMapError,
                      InvalidSettingsError, NoPathError, SolverTimeout, StartOccupiedError,
                      StartOutsideMapError)

E = PlanRoute.Response
ERROR_CODES: list[tuple[type[Exception], int]] = [
    (StartOutsideMapError, E.START_OUTSIDE_MAP), (GoalOutsideMapError, E.GOAL_OUTSIDE_MAP),
    (StartOccupiedError, E.START_OCCUPIED), (GoalOccupiedError, E.GOAL_OCCUPIED),
    (SolverTimeout, E.TIMEOUT), (NoPathError, E.NO_VALID_PATH),
    (InvalidSettingsError, E.INVALID_REQUEST), (InvalidMapError, E.INVALID_REQUEST),
    (InvalidGameError, E.INVALID_REQUEST),
]


class RequestError(Exception):
    """A request the node answers with ``code`` and a message instead of a plan."""

    def __init__(self, code: int, message: str) -> None:
        super().__init__(message)
        self.code = code


def error_code_of(exc: BaseException) -> int:
    """The error code of a core exception (``UNKNOWN`` for any other)."""
    for kind, code in ERROR_CODES:
        if isinstance(exc, kind):
            return code
    return E.UNKNOWN


def check_pose(pose: Any, name: str, map_frame: str) -> tuple[float, float]:
    """The position (m) of a request's ``PoseStamped``, which must be in ``map_frame`` (there
    is no tf in this stack) with a finite position and orientation."""
    frame = pose.header.frame_id
    if frame != map_frame:
        raise RequestError(E.TF_ERROR, f'{name} is in frame {frame!r} but the map is in '
                                       f'{map_frame!r}; transform it first (no tf in this stack)')
    x, y = conversions.pose_xy(pose)
    if not (math.isfinite(x) and math.isfinite(y)):
        raise RequestError(E.INVALID_REQUEST, f'{name} position is not finite')
    q = pose.pose.orientation
    if not all(math.isfinite(v) for v in (q.x, q.y, q.z, q.w)):
        raise RequestError(E.INVALID_REQUEST, f'{name} orientation is not finite (the maneuver '
                                              'lattice starts along it; other graphs ignore it, '
                                              'but a NaN or Inf is a broken request)')
    return x, y


def check_game(radius: float, k: int, defaults: tuple[float, int],
               bounds: tuple[float, float, float, float]) -> tuple[float, int]:
    """A request's R (m) and k, with 0 meaning the ``defaults`` (the node's parameters),
    checked against the map's ``bounds``."""
    if not math.isfinite(radius) or radius < 0:
        raise RequestError(E.INVALID_REQUEST, f'ambush_radius must be > 0 m (0 = the node '
                                              f'parameter), got {radius}')
    radius, k = radius or defaults[0], k or defaults[1]
    if k > MAX_AMBUSHES:
        raise RequestError(E.INVALID_REQUEST, f'num_ambushes = {k} is more than {MAX_AMBUSHES}')
    x0, y0, x1, y1 = bounds
    if radius > max(x1 - x0, y1 - y0):
        raise RequestError(E.INVALID_REQUEST, f'ambush_radius {radius} m is larger than the map '
                                              f'({x1 - x0:.3g} x {y1 - y0:.3g} m)')
    return radius, k


def check_length_ratio(ratio: float) -> float | None:
    """A request's length budget (a multiple of the shortest path), or None for 0 (the node's
    ``max_length_ratio`` parameter)."""
    if not math.isfinite(ratio) or (ratio != 0 and ratio < 1):
        raise RequestError(E.INVALID_REQUEST, f'max_length_ratio must be >= 1 (0 = the node '
                                              f'parameter), got {ratio}')
    return float(ratio) if ratio else None


def log_failed_message(what: str, error: BaseException) -> str:
    """The message of a ``LOG_FAILED`` answer: ``what`` was not handed out, and why."""
    return f'the {what} could not be recorded in the run log, so it is not handed out: {error}'
