"""The one-shot LP of the paper (equation (5)) and its k-ambush extension, solved by HiGHS.

k = 1:  minimise z      s.t.  D p - 1 z <= 0,           A p = b, p >= 0.
k >= 1: minimise k z + sum(u)  s.t.  D p - 1 z - u <= 0,  A p = b, p >= 0, u >= 0, z free.

At the optimum z is the k-th largest load and u the excess of the larger ones, so the objective
is the sum of the k largest loads. RED's marginals are the duals of the ``D`` rows: they sum to
k (the dual of z) and are at most 1 (the dual of u). A length budget adds the row
``l^T p <= L``; its dual is the length price. This is the reference every faster solver is
measured against.
"""
from __future__ import annotations

import time

import numpy as np
import scipy.sparse as sp
from scipy.optimize import linprog

from .errors import NoPathError, SolverError, SolverTimeout
from .game import AmbushGame
from .result import GameResult
from .solution import finish

#: HiGHS tolerances tighter than its 1e-7 defaults, so certificates close to 1e-7.
HIGHS_TOLERANCES = {'primal_feasibility_tolerance': 1e-10, 'dual_feasibility_tolerance': 1e-10}


def solve_lp(game: AmbushGame, *, time_limit: float | None = None,
             method: str = 'highs-ds') -> GameResult:
    """Solve ``game`` by one LP (HiGHS dual simplex by default) and certify the result."""
    started = time.perf_counter()
    m, s, k = game.num_arcs, game.num_sites, game.num_ambushes
    d = game.capture
    extra = 1 if k == 1 else 1 + s                  # z, or z and u
    c = np.zeros(m + extra)
    c[m] = k
    c[m + 1:] = 1.0
    blocks = [d, -sp.csr_matrix(np.ones((s, 1)))]
    if k > 1:
        blocks.append(-sp.identity(s, format='csr'))
    a_ub = sp.hstack(blocks, format='csr')
    b_ub = np.zeros(s)
    if game.budgeted:
        lengths = sp.csr_matrix(np.concatenate([game.arc_lengths, np.zeros(extra)])[None, :])
        a_ub = sp.vstack([a_ub, lengths], format='csr')
        b_ub = np.append(b_ub, game.max_length)
    a_eq = sp.hstack([game.flow_matrix(), sp.csr_matrix((game.num_vertices, extra))], format='csr')
    options = dict(HIGHS_TOLERANCES)
    if time_limit is not None:
        options['time_limit'] = float(time_limit)
    bounds = np.zeros((m + extra, 2))
    bounds[:, 1] = np.inf
    bounds[m, 0] = -np.inf                           # z free: RED's marginals sum to exactly k
    res = linprog(c, A_ub=a_ub, b_ub=b_ub, A_eq=a_eq, b_eq=game.supply(),
                  bounds=bounds, method=method, options=options)
    if res.status == 2:
        if game.budgeted:
            raise NoPathError(f'no path from the source to the sink within the length budget '
                              f'{game.max_length:.6g} m')
        raise NoPathError('no path from the source to the sink')
    if res.status == 1 and 'time' in res.message.lower():
        raise SolverTimeout(f'the LP did not finish within {time_limit} s')
    if res.status != 0:
        raise SolverError(f'HiGHS did not solve the LP: {res.message}')
    flow = res.x[:m]
    duals = -res.ineqlin.marginals
    red, price = duals[:s], (float(duals[s]) if game.budgeted else 0.0)
    return finish(game, float(res.fun), flow, red, method=f'lp:{method}',
                  started=started, stats={'iterations': int(res.nit)}, length_price=price)
