"""A sparse optimum: a basic optimal BLUE distribution over few routes.

An optimal flow, decomposed, can spread over hundreds of routes differing by a few cells
(the degenerate games of uniform threat have a continuum of optimal BLUE strategies). This
module keeps the routes and solves the *route LP* over them,

    minimise k z + sum(u)  s.t.  L lam - z - u <= 0,  sum(lam) = 1,  lam, u >= 0, z free,

where ``L[s, r]`` is the load route ``r`` puts on site ``s`` (``u`` only for k > 1; under a
length budget also ``sum(len_r lam_r) <= L``, with ``len_r`` the route's length), by primal
simplex from the slack basis, then by dual simplex over the routes the first vertex kept (on a
3,000-vertex uniform-threat game: 489 routes -> 191 -> 94, where one dual simplex pass alone
keeps 116 and takes twice as long). The routes' current mixture is feasible, so the optimum is
the same value; the simplex answer is a *vertex* of the optimal face, and a vertex mixes at most
as many routes as it has linearly independent tight constraints: at most one plus the number of
sites whose load reaches the bound (``z``; for k > 1 the sites at or above ``z``). When RED's
optimal marginals are positive on every such site (a dual non-degenerate optimum) this is RED's
support size plus one. No bound in RED's support alone holds in general: RED's optimum can be
one site that every route crosses while BLUE needs many routes to keep the other sites below the
value.

RED's marginals are left as they are; the certificate is recomputed on the new distribution,
and if it does not close (numerical trouble) the original distribution is kept. A distribution
that was not optimal (a solve the time limit stopped) is kept only if the route LP's is no
worse: its RED best reply (the value then) is at most the original's.
"""
from __future__ import annotations

import dataclasses
import time

import numpy as np
import scipy.sparse as sp

from ..certificate import certify
from ..game import AmbushGame
from ..result import GameResult
from ..routes import Route, RouteDistribution
from .highs import INF, failed, is_optimal, new_highs

#: Loads and route weights at or below this count as zero (HiGHS works to ~1e-10).
ZERO = 1e-9
#: HiGHS's ``simplex_strategy`` values.
SIMPLEX_DUAL, SIMPLEX_PRIMAL = 1, 4


def route_loads(game: AmbushGame, routes: RouteDistribution) -> sp.csr_matrix:
    """``L[s, r]``: the (weighted) load route ``r`` alone puts on site ``s``."""
    cols = np.concatenate([np.full(r.arcs.size, i) for i, r in enumerate(routes)]) \
        if len(routes) else np.zeros(0, dtype=np.int64)
    arcs = np.concatenate([r.arcs for r in routes]) if len(routes) else np.zeros(0, dtype=np.int64)
    incidence = sp.csc_matrix((np.ones(arcs.size), (arcs, cols)),
                              shape=(game.num_arcs, len(routes)))
    return (game.capture @ incidence).tocsr()


def tight_sites(game: AmbushGame, flow: np.ndarray, tolerance: float = 1e-7) -> int:
    """Sites whose load under ``flow`` reaches the k-th largest load (within ``tolerance``)."""
    loads = game.loads(flow)
    if loads.size == 0:
        return 0
    k = min(game.num_ambushes, loads.size)
    level = float(np.partition(loads, loads.size - k)[loads.size - k])
    return int(np.count_nonzero(loads >= level - tolerance))


def sparsify(game: AmbushGame, result: GameResult, *, tolerance: float = 1e-10,
             time_limit: float | None = None) -> GameResult:
    """``result`` with BLUE's distribution replaced by a basic optimum of the route LP.

    ``time_limit`` (s) bounds the route LPs; past it the last distribution found stands.

    ``stats`` gains ``routes`` (the new count), ``routes_before``, ``red_support`` (sites with
    RED probability above :data:`ZERO`) and ``tight_sites`` (:func:`tight_sites` of the new
    flow). Returns ``result`` unchanged (with the stats) when the route LP cannot improve it.
    """
    routes = result.routes
    stats = dict(result.stats, routes_before=len(routes),
                 red_support=int(np.count_nonzero(result.red > ZERO)))
    sparse = routes
    deadline = None if time_limit is None else time.perf_counter() + float(time_limit)
    for strategy in (SIMPLEX_PRIMAL, SIMPLEX_DUAL):
        left = None if deadline is None else deadline - time.perf_counter()
        if len(sparse) < 2 or (left is not None and left <= 0):
            break
        chosen = _basic_mixture(game, sparse, tolerance, strategy, left)
        if chosen is None or np.count_nonzero(chosen) == len(sparse):
            break
        weights = chosen / chosen.sum()
        picked = sorted((Route(vertices=sparse[i].vertices, arcs=sparse[i].arcs,
                               probability=float(weights[i])) for i in np.flatnonzero(weights)),
                        key=lambda r: (-r.probability, tuple(r.vertices)))
        sparse = RouteDistribution(tuple(picked))
    if len(sparse) < len(routes):
        flow = sparse.arc_marginals(game.num_arcs)
        certificate = certify(game, flow, result.red, result.length_price)
        closed = result.certificate.closes()
        if certificate.closes() if closed else \
                certificate.upper <= result.certificate.upper + ZERO:
            stats.update(routes=len(sparse), tight_sites=tight_sites(game, flow))
            value = result.value if closed else min(result.value, certificate.upper)
            return dataclasses.replace(result, value=value, flow=flow, routes=sparse,
                                       certificate=certificate, stats=stats)
    stats.update(routes=len(routes), tight_sites=tight_sites(game, result.flow))
    return dataclasses.replace(result, stats=stats)


def _basic_mixture(game: AmbushGame, routes: RouteDistribution, tolerance: float,
                   strategy: int, time_limit: float | None) -> np.ndarray | None:
    """Route weights of a basic optimum of the route LP (None if HiGHS fails or runs out of
    ``time_limit`` s); zeros dropped to exactly 0."""
    loads = route_loads(game, routes)
    loads = loads[np.flatnonzero(loads.getnnz(axis=1) > 0)]
    n, s, k = len(routes), loads.shape[0], game.num_ambushes
    if s < k:
        return None
    highs = new_highs(tolerance=tolerance)
    highs.setOptionValue('solver', 'simplex')
    highs.setOptionValue('simplex_strategy', strategy)
    if time_limit is not None:
        highs.setOptionValue('time_limit', float(time_limit))
    # Columns: lam (n), z, u (s, when k > 1). Rows: the s site rows, sum(lam) = 1, and under a
    # length budget sum(len_r lam_r) <= L.
    slack = k > 1
    cost = np.concatenate([np.zeros(n), [float(k)], np.ones(s) if slack else []])
    lower = np.concatenate([np.zeros(n), [-INF], np.zeros(s) if slack else []])
    upper = np.full(cost.size, INF)
    blocks = [loads, -sp.csr_matrix(np.ones((s, 1)))]
    if slack:
        blocks.append(-sp.identity(s, format='csr'))
    stacked = [sp.hstack(blocks), sp.hstack([sp.csr_matrix(np.ones((1, n))),
                                             sp.csr_matrix((1, cost.size - n))])]
    row_lower = np.concatenate([np.full(s, -INF), [1.0]])
    row_upper = np.concatenate([np.zeros(s), [1.0]])
    if game.budgeted:
        assert game.arc_lengths is not None and game.max_length is not None
        lengths = np.array([game.arc_lengths[r.arcs].sum() for r in routes])
        stacked.append(sp.hstack([sp.csr_matrix(lengths[None, :]),
                                  sp.csr_matrix((1, cost.size - n))]))
        row_lower, row_upper = np.append(row_lower, -INF), np.append(row_upper, game.max_length)
    rows = sp.vstack(stacked, format='csc')
    if failed(highs.addCols(cost.size, cost, lower, upper, 0, np.zeros(cost.size, np.int32),
                            np.zeros(0, np.int32), np.zeros(0))):
        return None
    csr = rows.tocsr()
    if failed(highs.addRows(row_lower.size, row_lower, row_upper, int(csr.nnz),
                            csr.indptr[:-1].astype(np.int32), csr.indices.astype(np.int32),
                            csr.data.astype(float))):
        return None
    highs.run()
    if not is_optimal(highs):
        return None
    lam = np.asarray(highs.getSolution().col_value)[:n]
    lam = np.where(lam > ZERO, lam, 0.0)
    return lam if lam.sum() > 0 else None
