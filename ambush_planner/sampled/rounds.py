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
"""
from __future__ import annotations

import dataclasses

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
#: At most this many new sites per round (the most exposed first).
MAX_NEW_SITES = 256
#: A point beats the value when its exposure exceeds ``value / k`` by this (relative) much.
ROUND_TOLERANCE = 1e-6


def exposed_points(routes: list[tuple[float, np.ndarray]], worst: tuple[float, float] | None,
                   value: float, num_ambushes: int, radius: float, rewards_at, region
                   ) -> np.ndarray:
    """Points of ``region`` whose exposure to ``routes`` (``(probability, polyline)``) beats
    ``value / num_ambushes``, most exposed first, at most :data:`MAX_NEW_SITES` (see the
    module docstring). ``rewards_at(xy)`` gives a site's reward at each point."""
    candidates = [np.asarray(worst, dtype=float).reshape(-1, 2)] if worst is not None else []
    lines = [shapely.linestrings(pts) if len(pts) > 1 else shapely.points(pts[0])
             for _, pts in routes]
    for i, (_, pts) in enumerate(routes[:-1]):
        samples = shapely.points(resample(pts, CANDIDATE_SPACING * radius))
        for other in lines[i + 1:]:
            near = shapely.shortest_line(samples, other)
            near = near[shapely.length(near) <= 2 * radius * (1 + 1e-9)]
            if near.size:
                candidates.append(shapely.get_coordinates(near).reshape(-1, 2, 2).mean(axis=1))
    if not candidates:
        return np.zeros((0, 2))
    points = np.concatenate(candidates)
    points = points[shapely.intersects_xy(region, points[:, 0], points[:, 1])]
    if points.shape[0] == 0:
        return points
    exposure = rewards_at(points) * route_exposure(routes, points, radius)
    beats = exposure > value / num_ambushes * (1 + ROUND_TOLERANCE) + ROUND_TOLERANCE
    points, exposure = points[beats], exposure[beats]
    order = np.argsort(-exposure, kind='stable')
    points = points[order]
    cell = np.floor(points / (CANDIDATE_MERGE * radius)).astype(np.int64)
    _, first = np.unique(cell, axis=0, return_index=True)
    return points[np.sort(first)][:MAX_NEW_SITES]


def add_sites(game: AmbushGame, game_graph, points: np.ndarray, rewards: np.ndarray,
              radius: float, rule: str) -> AmbushGame:
    """``game`` with sites at ``points`` (rewards ``rewards``, reach ``radius``) appended;
    sites that catch nothing are left out."""
    capture = capture_matrix(game_graph, points, rewards, radius, rule)
    used = (rewards > 0) & (capture.getnnz(axis=1) > 0)
    assert game.site_xy is not None
    return dataclasses.replace(game, capture=sp.vstack([game.capture, capture[used]]).tocsr(),
                               site_xy=np.vstack([game.site_xy, points[used]]))
