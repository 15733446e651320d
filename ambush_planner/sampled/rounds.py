"""RED's site generation: new sites where BLUE's routes are exposed, and the LP solved again.

The LP only knows RED's sampled sites. Its optimum is degenerate, and BLUE's optimal route
distribution may pass two routes within R of a point that no site occupies: the LP value is
then optimistic for BLUE, the continuous guarantee is not. After a solve, :func:`exposed_points`
looks for points where one ambush gets more than the value: the midpoints of every two
routes' closest approaches within ``2R`` (sought from points every :data:`CANDIDATE_SPACING`
R along each route) and the guarantee's worst point. Those whose exposure ``alpha(x) P(x)``
beats ``value / k`` become sites (:func:`add_sites`) and the LP is solved again — a
constraint generation for the continuous game on this graph. RED may ambush anywhere, so a
round only adds what RED could use anyway: the value never decreases, and when no point
beats it, BLUE's routes are as good against the sampled-plus-found sites as the value says.

A round's work is bounded: candidates closer than :data:`CANDIDATE_CELL` R are one candidate
(the first found) before any is measured, so at most one per cell of the map is measured
however many routes there are; and the search of route pairs ends at a deadline, the points
found by then being measured as usual (every site a round adds is still one that beats the
value).
"""
from __future__ import annotations

import dataclasses
import time

import numpy as np
import scipy.sparse as sp
import shapely

from ..game import AmbushGame
from .capture import capture_matrix
from ..exposure import route_exposure
from .offsets import resample

#: Closest approaches are sought from points this far apart (in units of R) along each route.
CANDIDATE_SPACING = 0.25
#: Candidates closer than this (in units of R) are merged, the most exposed kept.
CANDIDATE_MERGE = 1 / 16
#: Candidates in one cell of this side (in units of R) are one candidate before measuring.
CANDIDATE_CELL = CANDIDATE_MERGE / 4
#: Candidates are merged by cell once this many are waiting (or more than are kept).
PENDING_MERGE = 1 << 16
#: At most this many new sites per round (the most exposed first).
MAX_NEW_SITES = 256
#: A point beats the value when its exposure exceeds ``value / k`` by this (relative) much.
ROUND_TOLERANCE = 1e-6


def exposed_points(routes: list[tuple[float, np.ndarray]], worst: tuple[float, float] | None,
                   value: float, num_ambushes: int, radius: float, rewards_at, region,
                   deadline: float | None = None) -> np.ndarray:
    """Points of ``region`` whose exposure to ``routes`` (``(probability, polyline)``) beats
    ``value / num_ambushes``, most exposed first, at most :data:`MAX_NEW_SITES` (see the
    module docstring). ``rewards_at(xy)`` gives a site's reward at each point; the search of
    route pairs ends at ``deadline`` (a ``time.perf_counter()`` instant; None: never)."""
    found = _Candidates(CANDIDATE_CELL * radius)
    if worst is not None:
        found.add(np.asarray(worst, dtype=float).reshape(-1, 2))
    lines = [shapely.linestrings(pts) if len(pts) > 1 else shapely.points(pts[0])
             for _, pts in routes]
    for i, (_, pts) in enumerate(routes[:-1]):
        if deadline is not None and time.perf_counter() >= deadline:
            break
        samples = shapely.points(resample(pts, CANDIDATE_SPACING * radius))
        for other in lines[i + 1:]:
            near = shapely.shortest_line(samples, other)
            near = near[shapely.length(near) <= 2 * radius * (1 + 1e-9)]
            if near.size:
                found.add(shapely.get_coordinates(near).reshape(-1, 2, 2).mean(axis=1))
    points = found.points()
    points = points[shapely.intersects_xy(region, points[:, 0], points[:, 1])]
    if points.shape[0] == 0:
        return points
    exposure = rewards_at(points) * route_exposure(routes, points, radius)
    beats = exposure > value / num_ambushes * (1 + ROUND_TOLERANCE) + ROUND_TOLERANCE
    points, exposure = points[beats], exposure[beats]
    order = np.argsort(-exposure, kind='stable')
    return _first_per_cell(points[order], CANDIDATE_MERGE * radius)[:MAX_NEW_SITES]


def _first_per_cell(points: np.ndarray, side: float) -> np.ndarray:
    """The first of ``points`` in each cell of side ``side`` (m), in their order."""
    _, first = np.unique(np.floor(points / side).astype(np.int64), axis=0, return_index=True)
    return points[np.sort(first)]


class _Candidates:
    """Candidate points, one per cell of side ``side`` (m): the first found in it, in the
    order found."""

    def __init__(self, side: float) -> None:
        self._side = side
        self._kept = np.zeros((0, 2))
        self._pending: list[np.ndarray] = []
        self._num_pending = 0

    def add(self, points: np.ndarray) -> None:
        self._pending.append(points)
        self._num_pending += points.shape[0]
        if self._num_pending > max(PENDING_MERGE, self._kept.shape[0]):
            self._merge()

    def points(self) -> np.ndarray:
        self._merge()
        return self._kept

    def _merge(self) -> None:
        if not self._pending:
            return
        self._kept = _first_per_cell(np.concatenate([self._kept, *self._pending]), self._side)
        self._pending, self._num_pending = [], 0


def add_sites(game: AmbushGame, game_graph, points: np.ndarray, rewards: np.ndarray,
              radius: float, rule: str) -> AmbushGame:
    """``game`` with sites at ``points`` (rewards ``rewards``, reach ``radius``) appended;
    sites that catch nothing are left out."""
    capture = capture_matrix(game_graph, points, rewards, radius, rule)
    used = (rewards > 0) & (capture.getnnz(axis=1) > 0)
    assert game.site_xy is not None
    return dataclasses.replace(game, capture=sp.vstack([game.capture, capture[used]]).tocsr(),
                               site_xy=np.vstack([game.site_xy, points[used]]))
