"""Games with arc lengths for the length-budget tests, and the value of one derived by hand."""
from __future__ import annotations

import dataclasses

import numpy as np

from ambush_planner import AmbushGame
from ambush_planner.network import vertex_game

from .fast_games import grid_game


def two_roads(short: float = 1.0, long: float = 3.0) -> AmbushGame:
    """Source 0 to sink 3 by a short road through vertex 1 or a long one through vertex 2
    (reward 1 each; lengths in m on the arcs leaving the source, 0 on the last ones).

    A budget L in [short, (short + long) / 2] lets BLUE take the long road with probability
    ``p = (L - short) / (long - short)``: the value is ``max(1 - p, p) = 1 - p`` (slope
    ``-1 / (long - short)``), until p = 1/2 at ``L = (short + long) / 2``; flat from there.
    """
    tails, heads = np.array([0, 0, 1, 2]), np.array([1, 2, 3, 3])
    game = vertex_game(4, tails, heads, 0, 3, np.array([0.0, 1.0, 1.0, 0.0]))
    return dataclasses.replace(game, arc_lengths=np.array([short, long, 0.0, 0.0]))


def two_roads_value(budget: float, short: float = 1.0, long: float = 3.0) -> float:
    """The value of :func:`two_roads` under the budget (derived in its docstring)."""
    p = min((budget - short) / (long - short), 0.5)
    return 1.0 - p


def lengthy_grid(**kwargs) -> AmbushGame:
    """:func:`~tests.fast_games.grid_game` with the arcs' Euclidean lengths (m)."""
    game = grid_game(**kwargs)
    xy = game.vertex_xy
    return dataclasses.replace(game, arc_lengths=np.linalg.norm(xy[game.heads] - xy[game.tails],
                                                                axis=1))
