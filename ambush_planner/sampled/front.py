"""The Pareto front of a sampled game: the ambush probability against the expected route length.

The front is computed on the LP (:func:`~ambush_planner.front.pareto_front`) of the game that
the unbudgeted plan ends with (its site rounds included), so that its right end is that plan's
optimum. Every breakpoint is then finished like any plan: routes in metres and the guarantee
against an ambush anywhere, the value a user reads first. Mixing the plans of two neighbouring
breakpoints with weights ``t`` and ``1 - t`` gives the mixed expected length, and against an
ambush anywhere at most the mixed guarantee (the exposure at every point is linear in the
mixture): the chords between breakpoints are achievable.
"""
from __future__ import annotations

import dataclasses
import time
from collections.abc import Sequence
from dataclasses import dataclass

from ..front import MAX_FRONT_SOLVES, pareto_front
from ..occupancy import OccupancyGrid
from .planner import SampledPlan, build, finish_plan, plan_built
from .settings import DEFAULT_TIME_LIMIT, SampledGameSettings
from .sites import SafeZone
from .world import Map


@dataclass(frozen=True, eq=False)
class SampledFront:
    """``plans``: one finished plan per breakpoint, from the shortest path
    (``shortest_length``, m) to the unbudgeted optimum, by increasing budget; ``budgets[i]``
    (m) bounds the expected length of plan ``i``'s graph routes (the LP's front; its routes as
    handed out, smoothed, drive ``plans[i].expected_length``, no more).
    ``exact``: every segment between them was proved linear; ``solves``: LPs solved;
    ``seconds``: the whole computation. ``unbudgeted``: the plan without a budget (its value
    is the last point's; it may drive further on average: the LP's optimum is not unique)."""

    plans: tuple[SampledPlan, ...]
    budgets: tuple[float, ...]
    shortest_length: float
    exact: bool
    solves: int
    seconds: float
    unbudgeted: SampledPlan


def plan_front(world: Map, settings: SampledGameSettings, *,
               start: tuple[float, float] | None = None, goal: tuple[float, float] | None = None,
               rewards: OccupancyGrid | None = None, method: str = 'auto',
               time_limit: float | None = DEFAULT_TIME_LIMIT,
               start_zones: Sequence[SafeZone] | None = None,
               max_solves: int = MAX_FRONT_SOLVES,
               start_heading: float | None = None) -> SampledFront:
    """The front of ``world``'s sampled game (arguments as :func:`~ambush_planner.sampled.plan`;
    ``settings.max_length_ratio`` is ignored). ``time_limit`` (s) bounds the unbudgeted plan
    and each of the front's solves."""
    started = time.perf_counter()
    free = dataclasses.replace(settings, max_length_ratio=0.0)
    built = build(world, free, start=start, goal=goal, rewards=rewards, start_zones=start_zones,
                  start_heading=start_heading)
    unbudgeted = plan_built(built, method=method, time_limit=time_limit)
    built = dataclasses.replace(built, game=unbudgeted.game)
    front = pareto_front(unbudgeted.game, method=method, time_limit=time_limit,
                         max_solves=max_solves)
    plans = tuple(finish_plan(built, point.result) for point in front.points)
    return SampledFront(plans=plans, budgets=tuple(p.max_length for p in front.points),
                        shortest_length=front.shortest_length, exact=front.exact,
                        solves=front.solves + 1, seconds=time.perf_counter() - started,
                        unbudgeted=unbudgeted)
