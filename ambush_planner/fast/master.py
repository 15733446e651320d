"""The restricted master: the reference LP (``lp.py``) on a subset of arcs and of site rows.

Same formulation and sign conventions as :func:`~ambush_planner.lp.solve_lp`:

    minimise k z + sum(u)  s.t.  D[S', E'] p - z - u <= 0,  A[:, E'] p = b,  p, u >= 0, z free

over the arcs ``E'`` and the sites ``S'`` added so far (``u`` exists only for ``k > 1``), and
under a length budget the row ``l[E']^T p <= L`` (its dual: the length price). A
vertex row is created when the first arc touching the vertex arrives. Rows and columns are
only ever added, so HiGHS re-solves from the previous basis (presolve off): new site rows keep
the basis dual feasible, new arcs keep it primal feasible. The master's optimum extends to the
full LP's when no site outside ``S'`` is overloaded and no arc outside ``E'`` prices out, which
:mod:`ambush_planner.fast.solver` checks with the global oracles.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ..errors import SolverError, SolverTimeout
from ..game import AmbushGame
from .highs import INF, failed, hit_time_limit, is_optimal, new_highs, status_text


#: The first solve of a master with more columns than this runs HiGHS's presolve (on a large
#: seed it folds the routes' chains of arcs away; re-solves keep it off for the basis).
PRESOLVE_ABOVE = 5_000
#: HiGHS's ``simplex_dual_edge_weight_strategy`` values: let HiGHS choose (dual steepest edge,
#: switching to Devex when it is too costly), and Devex.
PRICING_CHOOSE, PRICING_DEVEX = -1, 1
#: Re-solves after one that took fewer simplex iterations than this, or than this share of
#: the master's rows, are priced with Devex.
DEVEX_BELOW, DEVEX_ROW_SHARE = 300, 0.25


@dataclass(frozen=True)
class MasterSolution:
    """An optimum of the restricted master, spread back onto the full game's arcs and sites.

    ``flow`` has one entry per arc of the game (0 off ``E'``); ``red`` one per site (HiGHS's
    row duals, sign-flipped, 0 off ``S'``). ``z`` is the k-th largest restricted load.
    ``length_price``: the dual of the length budget (value per metre; 0 without one).
    """

    objective: float
    z: float
    flow: np.ndarray
    red: np.ndarray
    simplex_iterations: int
    seconds: float
    length_price: float = 0.0


class RestrictedMaster:
    """The LP restricted to the arcs and site rows added so far (see the module docstring)."""

    def __init__(self, game: AmbushGame, *, tolerance: float) -> None:
        self._game = game
        self._by_arc = game.capture.tocsc()
        self._by_site = game.capture.tocsr()
        self._supply = game.supply()
        self._highs = new_highs(tolerance=tolerance)
        self._vertex_row = np.full(game.num_vertices, -1, dtype=np.int64)
        self._site_row = np.full(game.num_sites, -1, dtype=np.int64)
        self._arc_col = np.full(game.num_arcs, -1, dtype=np.int64)
        self._site_slack_col = np.full(game.num_sites, -1, dtype=np.int64)
        self._arcs: list[np.ndarray] = []
        self._sites: list[np.ndarray] = []
        self._num_rows = 0
        self._num_cols = 0
        self._last_iterations: int | None = None
        self._add_columns(np.array([-INF]), np.array([INF]), np.array([float(game.num_ambushes)]))
        self._budget_row = -1
        if game.budgeted:
            self._budget_row = int(self._add_rows(np.array([-INF]), np.array([game.max_length]),
                                                  sp.csr_matrix((1, self._num_cols)))[0])

    # --- what is in the master -----------------------------------------------------------
    @property
    def by_arc(self) -> sp.csc_matrix:
        """The game's capture matrix in CSC form (shared with the oracles)."""
        return self._by_arc

    @property
    def arcs(self) -> np.ndarray:
        return np.concatenate(self._arcs) if self._arcs else np.zeros(0, dtype=np.int64)

    @property
    def sites(self) -> np.ndarray:
        return np.concatenate(self._sites) if self._sites else np.zeros(0, dtype=np.int64)

    @property
    def arc_mask(self) -> np.ndarray:
        """True for the arcs whose column is in the master."""
        return self._arc_col >= 0

    @property
    def site_mask(self) -> np.ndarray:
        """True for the sites whose row is in the master."""
        return self._site_row >= 0

    @property
    def num_arcs(self) -> int:
        return int(sum(a.size for a in self._arcs))

    @property
    def num_sites(self) -> int:
        return int(sum(s.size for s in self._sites))

    # --- growing it ----------------------------------------------------------------------
    def add_arcs(self, arcs: np.ndarray) -> int:
        """Add the arcs not yet in the master (self-loops never help BLUE: skipped). Returns how many."""
        g = self._game
        arcs = np.unique(np.asarray(arcs, dtype=np.int64))
        arcs = arcs[(self._arc_col[arcs] < 0) & (g.tails[arcs] != g.heads[arcs])]
        if arcs.size == 0:
            return 0
        ends = np.unique(np.concatenate([g.tails[arcs], g.heads[arcs]]))
        fresh = ends[self._vertex_row[ends] < 0]
        if fresh.size:
            self._vertex_row[fresh] = self._num_rows + np.arange(fresh.size)
            b = self._supply[fresh]
            self._add_rows(b, b, sp.csr_matrix((fresh.size, self._num_cols)))
        sub = self._by_arc[:, arcs]
        site_rows = self._site_row[sub.indices]
        in_master = site_rows >= 0
        sub_cols = np.repeat(np.arange(arcs.size), np.diff(sub.indptr))[in_master]
        rows = [self._vertex_row[g.tails[arcs]], self._vertex_row[g.heads[arcs]],
                site_rows[in_master]]
        cols = [np.arange(arcs.size), np.arange(arcs.size), sub_cols]
        vals = [np.ones(arcs.size), -np.ones(arcs.size), sub.data[in_master]]
        if self._budget_row >= 0:
            assert g.arc_lengths is not None
            rows.append(np.full(arcs.size, self._budget_row))
            cols.append(np.arange(arcs.size))
            vals.append(g.arc_lengths[arcs])
        rows, cols, vals = np.concatenate(rows), np.concatenate(cols), np.concatenate(vals)
        entries = sp.csc_matrix((vals, (rows, cols)), shape=(self._num_rows, arcs.size))
        self._arc_col[arcs] = self._add_columns(np.zeros(arcs.size), np.full(arcs.size, INF),
                                                np.zeros(arcs.size), entries)
        self._arcs.append(arcs)
        return int(arcs.size)

    def add_sites(self, sites: np.ndarray) -> int:
        """Add the rows of the sites not yet in the master (with their slack ``u`` if k > 1)."""
        sites = np.unique(np.asarray(sites, dtype=np.int64))
        sites = sites[self._site_row[sites] < 0]
        if sites.size == 0:
            return 0
        n = sites.size
        if self._game.num_ambushes > 1:
            self._site_slack_col[sites] = self._add_columns(np.zeros(n), np.full(n, INF), np.ones(n))
        sub = self._by_site[sites]
        arc_cols = self._arc_col[sub.indices]
        in_master = arc_cols >= 0
        sub_rows = np.repeat(np.arange(n), np.diff(sub.indptr))[in_master]
        rows = [sub_rows, np.arange(n)]
        cols = [arc_cols[in_master], np.zeros(n, dtype=np.int64)]
        vals = [sub.data[in_master], -np.ones(n)]
        if self._game.num_ambushes > 1:
            rows.append(np.arange(n))
            cols.append(self._site_slack_col[sites])
            vals.append(-np.ones(n))
        entries = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                                shape=(n, self._num_cols))
        self._site_row[sites] = self._add_rows(np.full(n, -INF), np.zeros(n), entries)
        self._sites.append(sites)
        return n

    # --- solving -------------------------------------------------------------------------
    def solve(self, time_limit: float | None = None) -> MasterSolution:
        """Re-solve from the current basis. Raises SolverTimeout / SolverError.

        Pricing: HiGHS's default (dual steepest edge) unless the previous re-solve took fewer
        than :data:`DEVEX_BELOW` iterations or :data:`DEVEX_ROW_SHARE` of the rows, then
        Devex. Steepest edge needs fewer iterations but HiGHS recomputes its weights exactly
        after new rows: ~0.1 s per re-solve on a 50k-vertex game even when it then takes five
        iterations (Devex: ~0.01 s); in the hard regime re-solves take thousands of
        iterations, and Devex throughout made a replan 3× slower. See docs/solver.md.
        """
        highs = self._highs
        short = self._last_iterations is not None and self._last_iterations < max(
            DEVEX_BELOW, DEVEX_ROW_SHARE * self._num_rows)
        highs.setOptionValue('simplex_dual_edge_weight_strategy',
                             PRICING_DEVEX if short else PRICING_CHOOSE)
        first = self._last_iterations is None
        highs.setOptionValue('presolve', 'on' if first and self._num_cols > PRESOLVE_ABOVE
                             else 'off')
        # HiGHS's time limit counts its run time over all calls on this instance.
        limit = INF if time_limit is None else highs.getRunTime() + float(time_limit)
        highs.setOptionValue('time_limit', limit)
        started = time.perf_counter()
        highs.run()
        seconds = time.perf_counter() - started
        if hit_time_limit(highs):
            raise SolverTimeout(f'the restricted master did not finish within {time_limit:.3g} s')
        if not is_optimal(highs):
            raise SolverError(f'HiGHS did not solve the restricted master: {status_text(highs)}')
        solution = highs.getSolution()
        x = np.asarray(solution.col_value)
        duals = np.asarray(solution.row_dual)
        flow = np.zeros(self._game.num_arcs)
        arcs = self.arcs
        flow[arcs] = np.maximum(x[self._arc_col[arcs]], 0.0)
        red = np.zeros(self._game.num_sites)
        sites = self.sites
        red[sites] = np.clip(-duals[self._site_row[sites]], 0.0, 1.0)
        price = max(-float(duals[self._budget_row]), 0.0) if self._budget_row >= 0 else 0.0
        info = highs.getInfo()
        self._last_iterations = int(info.simplex_iteration_count)
        return MasterSolution(objective=float(info.objective_function_value), z=float(x[0]),
                              flow=flow, red=red,
                              simplex_iterations=int(info.simplex_iteration_count),
                              seconds=seconds, length_price=price)

    def reset_basis(self) -> None:
        """Forget the basis: the next :meth:`solve` starts from scratch (a numerical last resort)."""
        self._highs.clearSolver()
        self._last_iterations = None

    # --- HiGHS plumbing ------------------------------------------------------------------
    def _add_columns(self, lower: np.ndarray, upper: np.ndarray, cost: np.ndarray,
                     entries: sp.csc_matrix | None = None) -> np.ndarray:
        n = lower.size
        if entries is None:
            entries = sp.csc_matrix((self._num_rows, n))
        self._check(self._highs.addCols(n, cost, lower, upper, *_packed(entries)), 'addCols')
        first = self._num_cols
        self._num_cols += n
        return first + np.arange(n)

    def _add_rows(self, lower: np.ndarray, upper: np.ndarray, entries: sp.csr_matrix) -> np.ndarray:
        n = lower.size
        self._check(self._highs.addRows(n, lower, upper, *_packed(entries)), 'addRows')
        first = self._num_rows
        self._num_rows += n
        return first + np.arange(n)

    @staticmethod
    def _check(status: object, what: str) -> None:
        if failed(status):
            raise SolverError(f'HiGHS {what} failed with status {status}')


def _packed(entries: sp.csr_matrix | sp.csc_matrix) -> tuple:
    """``(nnz, starts, indices, values)`` of a compressed matrix, as HiGHS's add calls take them."""
    return (int(entries.nnz), entries.indptr[:-1].astype(np.int32),
            entries.indices.astype(np.int32), entries.data.astype(float))
