"""How a request the node cannot serve is answered: an error code and a message.

The codes are ``PlanRoute``'s (they mirror Nav2's ``ComputePathToPose``); ``ComputeRoute``'s
result and ``MissionState`` use the same values.
"""
from __future__ import annotations

from ambush_planner_msgs.srv import PlanRoute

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
