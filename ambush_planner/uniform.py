"""Uniform rewards, exactly (Theorem II.3): the value is ``k / kappa`` with ``kappa`` the min vertex cut.

For a vertex game (sites are vertices) whose rewards are one value ``c`` on every vertex but the
source and the sink (where they are 0), the min s-t vertex cut ``kappa`` equals the number of
vertex-disjoint s-t paths (Menger). BLUE's flow-equidistributed strategy uses ``kappa`` disjoint
paths with probability ``1/kappa`` each; RED's equidistributed strategy ambushes each cut vertex
with probability ``k/kappa``. The value is ``c * k / kappa`` for ``k <= kappa``. Max flow by
scipy's Dinic on the node-split graph.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import breadth_first_order, maximum_flow

from .errors import InvalidGameError, NoPathError
from .game import AmbushGame
from .result import GameResult
from .solution import finish


@dataclass(frozen=True)
class VertexCut:
    """A minimum s-t vertex cut and a maximum set of vertex-disjoint paths (as a 0/1 arc flow)."""

    kappa: int | None          # None: the source is adjacent to the sink (no vertex cut exists)
    cut: np.ndarray            # vertex indices of the cut
    path_flow: np.ndarray      # 1 on the arcs of kappa vertex-disjoint paths (or the direct arc)


def uniform_reward(game: AmbushGame) -> float | None:
    """The common reward ``c > 0`` if ``game`` is a vertex game with uniform rewards, else None."""
    if not game.vertex_sites:
        return None
    alpha = game.site_rewards
    entered = np.zeros(game.num_vertices, dtype=bool)
    entered[game.heads] = True
    inside = entered.copy()
    inside[[game.source, game.sink]] = False
    if alpha[game.sink] != 0 or not inside.any():
        return None
    values = alpha[inside]
    c = float(values[0])
    return c if c > 0 and np.all(values == c) else None


def min_vertex_cut(game: AmbushGame) -> VertexCut:
    """Min s-t vertex cut of the game's graph and a maximum family of vertex-disjoint paths."""
    n, m = game.num_vertices, game.num_arcs
    s, t = game.source, game.sink
    direct = np.flatnonzero((game.tails == s) & (game.heads == t))
    if direct.size:
        flow = np.zeros(m)
        flow[direct[0]] = 1.0
        return VertexCut(kappa=None, cut=np.array([], dtype=np.int64), path_flow=flow)
    # Node splitting: v_in = v, v_out = v + n; internal vertices get capacity 1.
    big = n + 1
    vertex_cap = np.ones(n, dtype=np.int32)
    vertex_cap[[s, t]] = big
    keep = game.tails != game.heads
    rows = np.concatenate([np.arange(n), game.tails[keep] + n])
    cols = np.concatenate([np.arange(n) + n, game.heads[keep]])
    caps = np.concatenate([vertex_cap, np.full(int(keep.sum()), big, dtype=np.int32)])
    graph = sp.csr_matrix((caps.astype(np.int32), (rows, cols)), shape=(2 * n, 2 * n))
    graph.sum_duplicates()
    result = maximum_flow(graph, s, t + n, method='dinic')
    kappa = int(result.flow_value)
    if kappa == 0:
        raise NoPathError('there is no path from the source to the sink')
    flow_matrix = sp.csr_matrix(result.flow)
    arc_flow = np.zeros(m)
    arc_flow[keep] = np.asarray(flow_matrix[game.tails[keep] + n, game.heads[keep]]).ravel()
    arc_flow = np.maximum(arc_flow, 0.0)
    # Residual reachability from the source gives the cut: v_in reached, v_out not.
    flow_coo = flow_matrix.tocoo()
    graph_coo = graph.tocoo()
    residual_forward = graph_coo.data - np.asarray(
        flow_matrix[graph_coo.row, graph_coo.col]).ravel() > 0
    backward = flow_coo.data > 0
    res_rows = np.concatenate([graph_coo.row[residual_forward], flow_coo.col[backward]])
    res_cols = np.concatenate([graph_coo.col[residual_forward], flow_coo.row[backward]])
    residual = sp.csr_matrix((np.ones(res_rows.size), (res_rows, res_cols)), shape=(2 * n, 2 * n))
    reached = np.zeros(2 * n, dtype=bool)
    reached[breadth_first_order(residual, s, directed=True, return_predecessors=False)] = True
    cut = np.flatnonzero(reached[:n] & ~reached[n:])
    if cut.size != kappa:
        raise AssertionError(f'min cut has {cut.size} vertices but the max flow is {kappa}')
    return VertexCut(kappa=kappa, cut=cut, path_flow=arc_flow)


def solve_uniform(game: AmbushGame) -> GameResult:
    """Exact solution by Theorem II.3; raises InvalidGameError where it does not apply."""
    started = time.perf_counter()
    if game.budgeted:
        raise InvalidGameError('the uniform solver does not take a length budget (Theorem II.3 '
                               'ignores lengths): use the fast solver or the LP')
    c = uniform_reward(game)
    if c is None:
        raise InvalidGameError('the uniform solver needs a vertex game with one reward on every '
                               'vertex but the source and the sink (where it is 0)')
    vc = min_vertex_cut(game)
    k = game.num_ambushes
    red = np.zeros(game.num_sites)
    if vc.kappa is None:                       # the direct arc s -> t: nothing to ambush
        red[np.argsort(game.site_rewards)[:k]] = 1.0
        return finish(game, 0.0, vc.path_flow, red, method='uniform', started=started,
                      exact_value=Fraction(0))
    if k > vc.kappa:
        raise InvalidGameError(f'the uniform solver needs num_ambushes <= kappa = {vc.kappa}')
    red[vc.cut] = k / vc.kappa
    exact = Fraction(c) * Fraction(k, vc.kappa)
    return finish(game, float(exact), vc.path_flow / vc.kappa, red, method='uniform',
                  started=started, kappa=vc.kappa, exact_value=exact)
