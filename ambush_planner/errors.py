"""Error types of ambush_planner. Every message says what was wrong and what to do."""


class AmbushPlannerError(Exception):
    """Base class: bad input or an unsolvable request, reported to the user as is."""


class InvalidGameError(AmbushPlannerError, ValueError):
    """The game is malformed: bad indices, negative or NaN rewards, k < 1, ..."""


class NoPathError(AmbushPlannerError):
    """There is no path from the source to the sink."""


class SolverError(AmbushPlannerError):
    """The LP solver failed or did not prove optimality."""


class SolverTimeout(SolverError):
    """The solve exceeded its time limit. ``best``: the best solution found before it (a
    :class:`~ambush_planner.result.GameResult` whose certificate brackets the optimum, not
    closed), or None when there was none."""

    def __init__(self, message: str, best: object | None = None) -> None:
        super().__init__(message)
        self.best = best


class SolveCancelled(SolverError):
    """The solve was stopped before it finished (a cancelled or preempted request)."""


class InvalidMapError(AmbushPlannerError, ValueError):
    """A map (occupancy grid or polygon environment) is malformed; the message says why."""


class StartOutsideMapError(AmbushPlannerError):
    """The start lies outside the map."""


class GoalOutsideMapError(AmbushPlannerError):
    """The goal lies outside the map."""


class StartOccupiedError(AmbushPlannerError):
    """The start lies in an obstacle (after inflation by the vehicle radius)."""


class GoalOccupiedError(AmbushPlannerError):
    """The goal lies in an obstacle (after inflation by the vehicle radius)."""


class InvalidSettingsError(AmbushPlannerError, ValueError):
    """A planner setting is out of range (e.g. a non-positive ambush radius); the message says which."""
