"""Risk against driving length: the Pareto front of the game value over the length budget.

``v(L)``, the game value when BLUE's expected route length is at most ``L`` metres, is convex,
non-increasing and piecewise linear in ``L`` (the optimum of an LP whose right-hand side moves
along one row). It starts at ``L_min``, the shortest path's length, and is flat from the
smallest ``L`` at which it reaches the unbudgeted optimum ``v*``.

:func:`pareto_front` finds its breakpoints exactly by the non-inferior-set estimation of Cohon
(1978): every solve at ``L`` gives ``v(L)`` and a supporting line of slope ``-lambda`` (the
length price, the budget row's dual). Two neighbouring points' lines meet at ``L'``; if
``v(L')`` lies on them, ``v`` is linear on both sides of ``L'`` and ``L'`` is a breakpoint;
else ``L'`` splits the interval. Each breakpoint costs at most two solves. Between
neighbouring points the value is the chord: mixing the two points' strategies drives the
mixed expected length at the mixed value (both are linear in the mixture).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from .certificate import shortest_path_costs
from .errors import InvalidGameError, NoPathError
from .game import AmbushGame
from .result import GameResult
from .solvers import solve

#: Values within this (absolute, or relative above 1) of a supporting line count as on it.
FRONT_TOLERANCE = 1e-7
#: Solves :func:`pareto_front` makes at most by default (both ends included).
MAX_FRONT_SOLVES = 100


@dataclass(frozen=True, eq=False)
class FrontPoint:
    """One point of the front: the budget ``max_length`` (m), the game's optimum ``value``
    there, the length price ``-dv/dL`` (a subgradient; value per metre) and the solution."""

    max_length: float
    value: float
    length_price: float
    result: GameResult


@dataclass(frozen=True, eq=False)
class ParetoFront:
    """``points``: by increasing budget, from the shortest path's length (``shortest_length``,
    m) to the smallest budget at which the value reaches the unbudgeted optimum. ``exact``:
    every segment between neighbouring points was proved linear (False when ``max_solves``
    ran out first; the chords then are achievable values, not necessarily optimal ones)."""

    points: tuple[FrontPoint, ...]
    shortest_length: float
    exact: bool
    solves: int


def pareto_front(game: AmbushGame, *, method: str = 'auto', time_limit: float | None = None,
                 max_solves: int = MAX_FRONT_SOLVES) -> ParetoFront:
    """The exact front of ``game``'s value against BLUE's expected route length (its
    ``arc_lengths``; its own ``max_length`` is ignored). ``method`` and ``time_limit`` (s, per
    solve) go to :func:`~ambush_planner.solvers.solve`. Raises NoPathError (no source-sink path)
    and InvalidGameError (no arc lengths, or ``max_solves`` below 2)."""
    if game.arc_lengths is None:
        raise InvalidGameError('the front needs the arcs\' lengths (game.arc_lengths)')
    if isinstance(max_solves, bool) or not isinstance(max_solves, int) or max_solves < 2:
        raise InvalidGameError(f'max_solves must be an integer >= 2, got {max_solves!r}')
    free = dataclasses.replace(game, max_length=None)
    shortest = float(shortest_path_costs(free, free.arc_lengths)[free.sink])
    if shortest == float('inf'):
        raise NoPathError('there is no path from the source to the sink')

    def at(budget: float | None) -> FrontPoint:
        solved = solve(dataclasses.replace(free, max_length=budget), method, time_limit=time_limit)
        length = free.expected_length(solved.flow) if budget is None else budget
        return FrontPoint(length, solved.value, solved.length_price, solved)

    best = at(None)
    first = at(shortest)
    solves = 2
    if _on(first.value, best.value) or best.max_length <= first.max_length:
        return ParetoFront((first,), shortest, True, solves)
    best = dataclasses.replace(best, length_price=0.0)
    points, pending, exact = [first], [(first, best)], True
    while pending:
        left, right = pending.pop()
        if left.length_price <= right.length_price or _on(left.value, right.value):
            points.append(right)          # one line through both (or flat): nothing between
            continue
        meet = ((left.value - right.value + left.length_price * left.max_length
                 - right.length_price * right.max_length)
                / (left.length_price - right.length_price))
        if not left.max_length < meet < right.max_length:
            points.append(right)
            continue
        if solves >= max_solves:
            exact = False
            points.append(right)
            continue
        middle = at(meet)
        solves += 1
        line = left.value - left.length_price * (meet - left.max_length)
        if _on(middle.value, line):       # a breakpoint: linear on both sides
            points += [middle, right]
        else:
            pending += [(middle, right), (left, middle)]
    points.sort(key=lambda p: p.max_length)
    return ParetoFront(_to_knee(points, best.value), shortest, exact, solves)


def _on(value: float, line: float) -> bool:
    """Whether ``value`` equals ``line`` within :data:`FRONT_TOLERANCE`."""
    return abs(value - line) <= FRONT_TOLERANCE * max(1.0, abs(line))


def _to_knee(points: list[FrontPoint], optimum: float) -> tuple[FrontPoint, ...]:
    """The breakpoints: the points up to the first that reaches the unbudgeted ``optimum`` (the
    rest are flat), without repeated budgets and without points on their neighbours' chord."""
    kept: list[FrontPoint] = []
    for point in points:
        if kept and point.max_length <= kept[-1].max_length:
            continue
        while len(kept) >= 2 and _on(kept[-1].value, _chord(kept[-2], point, kept[-1].max_length)):
            kept.pop()
        kept.append(point)
        if _on(point.value, optimum):
            break
    return tuple(kept)


def _chord(a: FrontPoint, b: FrontPoint, length: float) -> float:
    """The value at budget ``length`` on the chord from ``a`` to ``b``."""
    t = (length - a.max_length) / (b.max_length - a.max_length)
    return a.value + t * (b.value - a.value)
