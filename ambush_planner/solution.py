"""Turn a solver's raw optimum into a :class:`GameResult`: routes, cycle-free flow, certificate."""
from __future__ import annotations

import time
from fractions import Fraction

import numpy as np

from .certificate import certify, feasible_red
from .game import AmbushGame
from .result import GameResult
from .routes import decompose_flow


def finish(game: AmbushGame, value: float, flow: np.ndarray, red: np.ndarray, *, method: str,
           started: float, kappa: int | None = None, exact_value: Fraction | None = None,
           stats: dict | None = None, length_price: float = 0.0) -> GameResult:
    """Decompose ``flow`` into routes and certify the routes' marginals against ``red`` (and
    the length budget's price ``length_price``, value per metre)."""
    routes = decompose_flow(game.num_vertices, game.tails, game.heads,
                            game.source, game.sink, flow)
    clean_flow = routes.arc_marginals(game.num_arcs)
    red = feasible_red(game, red)
    return GameResult(value=value, flow=clean_flow, red=red, routes=routes,
                      certificate=certify(game, clean_flow, red, length_price), method=method,
                      solve_seconds=time.perf_counter() - started,
                      num_ambushes=game.num_ambushes, kappa=kappa, exact_value=exact_value,
                      stats=dict(stats or {}), length_price=float(length_price))
