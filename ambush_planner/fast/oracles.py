"""The two global oracles that certify a restricted master against the whole game.

- BLUE's best reply to RED's marginals ``q``: a shortest source-sink path under the arc costs
  ``D^T q`` (Dijkstra on the full graph). Its cost is a lower bound on the game value.
- RED's best reply to BLUE's flow ``p``: the sites with the largest loads ``D p``; the sum of
  the k largest is an upper bound, and sites loaded above the master's ``z`` are its
  violated rows.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import dijkstra

from ..errors import NoPathError
from ..game import AmbushGame


@dataclass(frozen=True)
class BestPath:
    """BLUE's best reply: its cost and its arcs, source to sink."""

    cost: float
    arcs: np.ndarray


class ShortestPaths:
    """Dijkstra from the source on the game's graph, reused across cost vectors.

    The CSR graph keeps one entry per distinct ``(tail, head)`` pair (self-loops dropped); with
    parallel arcs, each pair costs its cheapest arc and reports that arc.
    """

    def __init__(self, game: AmbushGame) -> None:
        self._game = game
        n = game.num_vertices
        keep = np.flatnonzero(game.tails != game.heads)
        keys = game.tails[keep] * n + game.heads[keep]
        order = np.argsort(keys, kind='stable')
        arcs, keys = keep[order], keys[order]
        first = np.ones(keys.size, dtype=bool)
        first[1:] = keys[1:] != keys[:-1]
        self._keys = keys[first]                          # sorted distinct pairs = CSR order
        self._pair_of_arc = np.cumsum(first) - 1          # for ``arcs`` (sorted by pair)
        self._arcs_by_pair = arcs
        self._pair_arc = arcs[first]                      # representative arc of each pair
        self._parallel = bool(self._keys.size != arcs.size)
        tails = self._keys // n
        indptr = np.searchsorted(tails, np.arange(n + 1))
        # Explicit zeros stay in the matrix and count as zero-cost arcs for csgraph.
        self._graph = sp.csr_matrix((np.zeros(self._keys.size), self._keys % n, indptr),
                                    shape=(n, n))

    def best_reply(self, arc_costs: np.ndarray) -> BestPath:
        """The cheapest source-sink path under ``arc_costs`` (clipped at 0). Raises NoPathError."""
        g = self._game
        costs = np.maximum(np.asarray(arc_costs, dtype=float), 0.0)
        pair_arc = self._pair_arc
        if self._parallel:
            by_pair = costs[self._arcs_by_pair]
            cheapest = np.lexsort((by_pair, self._pair_of_arc))
            first = np.ones(cheapest.size, dtype=bool)
            first[1:] = self._pair_of_arc[cheapest[1:]] != self._pair_of_arc[cheapest[:-1]]
            pair_arc = self._arcs_by_pair[cheapest[first]]
        self._graph.data[:] = costs[pair_arc]
        dist, pred = dijkstra(self._graph, directed=True, indices=g.source,
                              return_predecessors=True)
        if not np.isfinite(dist[g.sink]):
            raise NoPathError('there is no path from the source to the sink')
        vertices = [g.sink]
        while vertices[-1] != g.source:
            vertices.append(int(pred[vertices[-1]]))
        walk = np.asarray(vertices[::-1], dtype=np.int64)
        path = pair_arc[np.searchsorted(self._keys, walk[:-1] * g.num_vertices + walk[1:])]
        return BestPath(cost=float(dist[g.sink]), arcs=path)


def top_k_sum(loads: np.ndarray, k: int) -> float:
    """Sum of the ``k`` largest entries (RED's best reply value on site loads)."""
    if loads.size == 0:
        return 0.0
    if k >= loads.size:
        return float(loads.sum())
    return float(np.partition(loads, loads.size - k)[-k:].sum())


def overloaded_sites(loads: np.ndarray, level: float, exclude: np.ndarray,
                     limit: int) -> np.ndarray:
    """Up to ``limit`` sites loaded above ``level`` and not in ``exclude`` (a mask), most loaded first."""
    candidates = np.flatnonzero((loads > level) & ~exclude)
    if candidates.size > limit:
        candidates = candidates[np.argpartition(-loads[candidates], limit - 1)[:limit]]
    return candidates[np.argsort(-loads[candidates], kind='stable')]
