"""Certify a pair of strategies independently of the solver that produced them.

Upper bound: RED's best reply to BLUE's flow (the k largest loads). Lower bound: BLUE's best
reply to RED's marginals, a shortest source-sink path under arc costs ``D^T q`` (Dijkstra).

Under a length budget ``l^T p <= L`` the upper bound holds only for a flow within the budget
(else it is infinite), and the lower bound is Lagrangian: for any ``lambda >= 0`` every flow
within the budget pays at least ``min_path (D^T q + lambda l) - lambda L``.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import dijkstra

from .game import AmbushGame
from .result import Certificate

#: A flow keeps the length budget L when its expected length is at most L (1 + this).
LENGTH_TOLERANCE = 1e-9


def red_best_reply_value(game: AmbushGame, flow: np.ndarray) -> float:
    """Sum of the ``k`` largest site loads under ``flow``: what RED's best reply gets."""
    loads = game.loads(flow)
    k = game.num_ambushes
    if loads.size == 0:
        return 0.0
    if k >= loads.size:
        return float(loads.sum())
    return float(np.partition(loads, loads.size - k)[-k:].sum())


def feasible_red(game: AmbushGame, red: np.ndarray) -> np.ndarray:
    """Project RED's marginals onto ``0 <= q <= 1, sum(q) <= k`` (a dominated feasible strategy)."""
    q = np.clip(np.nan_to_num(np.asarray(red, dtype=float)), 0.0, 1.0)
    total = q.sum()
    if total > game.num_ambushes:
        q *= game.num_ambushes / total
    return q


def shortest_path_costs(game: AmbushGame, arc_costs: np.ndarray) -> np.ndarray:
    """Cost of the cheapest path from the source to every vertex under non-negative arc costs."""
    costs = np.maximum(np.asarray(arc_costs, dtype=float), 0.0)
    n = game.num_vertices
    # Parallel arcs: keep the cheapest (a CSR matrix would sum them).
    order = np.lexsort((costs, game.heads, game.tails))
    t, h, c = game.tails[order], game.heads[order], costs[order]
    first = np.ones(t.size, dtype=bool)
    first[1:] = (t[1:] != t[:-1]) | (h[1:] != h[:-1])
    # Explicit zeros stay in the matrix and count as zero-cost arcs for csgraph.
    graph = sp.csr_matrix((c[first], (t[first], h[first])), shape=(n, n))
    return dijkstra(graph, directed=True, indices=game.source)


def blue_best_reply_value(game: AmbushGame, red: np.ndarray, length_price: float = 0.0) -> float:
    """Cost of BLUE's best reply (a shortest source-sink path) against RED's marginals ``red``;
    under a length budget, the Lagrangian bound with the price ``length_price`` (value per m)."""
    q = feasible_red(game, red)
    if not game.budgeted:
        return float(shortest_path_costs(game, game.arc_costs(q))[game.sink])
    price = max(float(length_price), 0.0) if np.isfinite(length_price) else 0.0
    cheapest = float(shortest_path_costs(game, game.arc_costs(q, price))[game.sink])
    return cheapest - price * float(game.max_length)  # type: ignore[arg-type]


def fits_budget(game: AmbushGame, length: float) -> bool:
    """Whether an expected route length ``length`` (m) keeps the game's length budget (always,
    without one)."""
    if not game.budgeted:
        return True
    budget = float(game.max_length)  # type: ignore[arg-type]
    return length <= budget + LENGTH_TOLERANCE * max(1.0, budget)


def within_budget(game: AmbushGame, flow: np.ndarray) -> bool:
    """Whether ``flow`` keeps the game's length budget (always, without one)."""
    return not game.budgeted or fits_budget(game, game.expected_length(flow))


def certify(game: AmbushGame, flow: np.ndarray, red: np.ndarray,
            length_price: float = 0.0) -> Certificate:
    """Bounds ``lower <= value <= upper`` from BLUE's unit flow and RED's marginals (and, under
    a length budget, its price ``length_price``)."""
    upper = red_best_reply_value(game, flow) if within_budget(game, flow) else float('inf')
    return Certificate(upper=upper, lower=blue_best_reply_value(game, red, length_price))
