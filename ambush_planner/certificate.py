"""Certify a pair of strategies independently of the solver that produced them.

Upper bound: RED's best reply to BLUE's flow (the k largest loads). Lower bound: BLUE's best
reply to RED's marginals, a shortest source-sink path under arc costs ``D^T q`` (Dijkstra).
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import dijkstra

from .game import AmbushGame
from .result import Certificate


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


def blue_best_reply_value(game: AmbushGame, red: np.ndarray) -> float:
    """Cost of BLUE's best reply (a shortest source-sink path) against RED's marginals ``red``."""
    q = feasible_red(game, red)
    return float(shortest_path_costs(game, game.arc_costs(q))[game.sink])


def certify(game: AmbushGame, flow: np.ndarray, red: np.ndarray) -> Certificate:
    """Bounds ``lower <= value <= upper`` from BLUE's unit flow and RED's marginals."""
    return Certificate(upper=red_best_reply_value(game, flow),
                       lower=blue_best_reply_value(game, red))
