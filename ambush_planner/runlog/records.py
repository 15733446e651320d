"""The run log's own MCAP metadata records: typed, and flat so Foxglove shows them as tables.

A record is a ``str -> str`` map (MCAP metadata). Each field is one key: a ``str`` field is
stored as is, any other as JSON (floats round-trip exactly). Record names are in
:mod:`~ambush_planner.runlog.layout`.
"""
from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass
from typing import Any, TypeVar

from .errors import UnreadableLogError

R = TypeVar('R')


@dataclass(frozen=True)
class FileInfo:
    """Every file: its kind (see the layout), the layout version, the session it belongs to
    and its sequence number in that session."""

    kind: str
    format: int
    session: str
    sequence: int


@dataclass(frozen=True)
class SessionInfo:
    """The node run: fully qualified node name, start time (ns), and ``dispatch_seed``, the
    seed of the node's route draws (the ``seed`` parameter at start-up; None = OS entropy)."""

    node: str
    started_ns: int
    dispatch_seed: int | None


@dataclass(frozen=True)
class PlanInfo:
    """What one published plan was computed from.

    ``settings``: the :class:`~ambush_planner.sampled.SampledGameSettings` fields (``seed`` is
    the world's graph seed). ``start``/``goal``: map-frame metres. ``time_limit``: the node's
    ``solver_time_limit`` (s; the solve had ``SOLVE_SHARE`` of it). ``map_topic`` and
    ``reward_topic`` name the channels of this file that hold the map and the reward map
    (``''``: no reward layer); ``*_sha256`` are
    :func:`~ambush_planner.runlog.messages.map_digest` of the maps the node planned on.
    ``world_version``/``reward_version`` count accepted maps in the session. ``solver``: the
    method that solved it (``GameResult.method``: ``uniform``, ``fast``, ``lp:highs-ds``, ...).
    ``start_zones``: the safe zones ``plan()`` had in place of the start's disc, each
    ``{"points": [[x, y], ...], "radius": r}`` (None: the start's disc); ``mission_id``: the
    mission the plan was for (``''``: a query); ``site_rounds``: the site rounds the plan ran
    (fewer than the settings allow when the time limit stopped them); ``start_heading``: the
    direction (rad) the vehicle faced at the start, on the maneuver lattice (None: free);
    ``stopped_after``: the fast solver's rounds when the time limit stopped it (None: solved to
    optimality; 0: the continuous game's routes, the LP's not used: the time limit ran out
    before they were finished); ``exact_steps``: the steps the routes between poses ran when
    the time limit cut them (None: all they needed); ``smoothed_routes``: the LP's routes
    smoothed (the most probable) when the time limit cut smoothing (None: all that were).
    Logs written before these fields read as None and ``''``.
    """

    plan_id: str
    stored_ns: int
    world_version: int
    map_topic: str
    map_sha256: str
    reward_version: int
    reward_topic: str
    reward_sha256: str
    start: list[float] | None
    goal: list[float] | None
    time_limit: float
    settings: dict[str, Any]
    solver: str
    start_zones: list[dict[str, Any]] | None = None
    mission_id: str = ''
    site_rounds: int | None = None
    start_heading: float | None = None
    stopped_after: int | None = None
    exact_steps: int | None = None
    smoothed_routes: int | None = None


@dataclass(frozen=True)
class DispatchInfo:
    """One realized route: ``draw`` is its 1-based number among the session's draws (the order
    the node drew them in); ``route_index`` indexes the plan's routes (most probable first);
    ``requested_plan_id`` is what the caller asked for; ``service`` is ``dispatch``,
    ``get_plan``, ``compute_route`` (returned to their caller) or ``mission`` (published on
    ``~/dispatched_path`` for mission ``mission_id``). ``seed``: the ``seed`` parameter when the
route was drawn (-1: OS entropy; None in logs that predate the field: the session's seed); a
change of it starts a new stream of draws."""

    draw: int
    plan_id: str
    requested_plan_id: str
    route_index: int
    probability: float
    service: str
    mission_id: str = ''
    seed: int | None = None


@dataclass(frozen=True)
class MissionInfo:
    """A mission's step: ``event`` is the state it entered (``PLANNING``, ``DRIVING``,
    ``SUCCEEDED``, ``CANCELED``, ``PREEMPTED``, ``FAILED``) or ``REPLAN_FAILED``; ``goal`` and
    ``position`` (the vehicle's latest) are map-frame metres; ``plan_id`` is the plan of the
    route the vehicle drives; ``replans`` counts the routes sent after the first; ``stopped``:
    an empty path was published (the vehicle stops)."""

    mission_id: str
    event: str
    stamp_ns: int
    goal: list[float]
    position: list[float]
    plan_id: str
    replans: int
    error_code: int
    message: str
    stopped: bool


@dataclass(frozen=True)
class ExchangeInfo:
    """One service call: the resolved service name, its sequence number in the session, the
    error code of the response and the plan it returned (``''`` on an error)."""

    service: str
    sequence: int
    error_code: int
    plan_id: str


def encode(record: Any) -> dict[str, str]:
    """The MCAP metadata map of a record dataclass."""
    out = {}
    for f in dataclasses.fields(record):
        value = getattr(record, f.name)
        out[f.name] = value if f.type == 'str' else json.dumps(value)
    return out


def decode(cls: type[R], data: dict[str, str], where: str) -> R:
    """A record dataclass from its metadata map; ``where`` names the file in errors."""
    values = {}
    for f in dataclasses.fields(cls):  # type: ignore[arg-type]
        if f.name not in data and f.default is not dataclasses.MISSING:
            continue                                  # added since: its default
        if f.name not in data:
            raise UnreadableLogError(f'{where}: record {cls.__name__} lacks {f.name!r} (not a '
                                     'run log of this version of ambush_planner?)')
        raw = data[f.name]
        try:
            values[f.name] = raw if f.type == 'str' else json.loads(raw)
        except ValueError:
            raise UnreadableLogError(f'{where}: {cls.__name__}.{f.name} is not valid JSON: '
                                     f'{raw[:60]!r}') from None
    return cls(**values)


def encode_values(values: dict[str, Any]) -> dict[str, str]:
    """A free-form ``name -> JSON`` record (parameters)."""
    return {name: json.dumps(value) for name, value in values.items()}


def decode_values(data: dict[str, str], where: str) -> dict[str, Any]:
    try:
        return {name: json.loads(raw) for name, raw in data.items()}
    except ValueError:
        raise UnreadableLogError(f'{where}: a parameter value is not valid JSON') from None
