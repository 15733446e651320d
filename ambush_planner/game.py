"""The ambush game as a linear program's data: a directed graph, BLUE's unit flow, RED's sites.

Conventions (shared by every game in the package):

- Vertices are ``0 .. num_vertices-1``; arc ``e`` goes ``tails[e] -> heads[e]``.
- BLUE sends one unit of probability flow from ``source`` to ``sink``: ``p[e]`` is the
  probability that BLUE's path uses arc ``e``.
- ``capture[k, e]`` is RED's reward ``alpha_k`` when traversing arc ``e`` takes BLUE into
  the reach zone of site ``k`` (the matrix ``D`` of equations (1) and (6) of the paper),
  0 otherwise. ``capture @ p`` is the vector of weighted *loads* of the sites.
- RED places ``num_ambushes = k`` ambushes at distinct sites; the outcome is the sum of
  the loads of the sites chosen, so BLUE minimises the sum of the ``k`` largest loads.
  RED's mixed strategy is given by its marginals ``red[k]`` (probability that site ``k``
  holds an ambush; ``0 <= red <= 1``, ``sum(red) == k``).
- ``arc_lengths[e]`` (optional) is the length of arc ``e`` in metres; ``max_length`` (optional)
  is a budget L on BLUE's *expected* route length, ``sum_e arc_lengths[e] p[e] <= L``: one
  more row of the LP. Its dual ``lambda >= 0`` (value per metre) is the *length price*: BLUE's
  best reply then is a shortest path under ``D^T q + lambda * arc_lengths``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from .errors import InvalidGameError


@dataclass(frozen=True, eq=False)
class AmbushGame:
    """An ambush game ready to be solved (see the module docstring for conventions).

    ``vertex_sites`` is True when site ``j`` is vertex ``j`` and captures exactly the arcs
    entering it (the discrete game of Section II); the uniform-reward solver needs it.
    ``vertex_xy`` / ``site_xy`` are optional coordinates (metres, map frame) of vertices and
    sites; ``vertex_labels`` / ``site_labels`` optional names (networkx node ids).
    """

    num_vertices: int
    tails: np.ndarray
    heads: np.ndarray
    source: int
    sink: int
    capture: sp.csr_matrix
    num_ambushes: int = 1
    vertex_sites: bool = False
    vertex_xy: np.ndarray | None = None
    site_xy: np.ndarray | None = None
    vertex_labels: tuple | None = None
    site_labels: tuple | None = None
    arc_lengths: np.ndarray | None = None
    max_length: float | None = None
    site_rewards: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        tails = np.ascontiguousarray(self.tails, dtype=np.int64)
        heads = np.ascontiguousarray(self.heads, dtype=np.int64)
        capture = sp.csr_matrix(self.capture, dtype=np.float64)
        object.__setattr__(self, 'tails', tails)
        object.__setattr__(self, 'heads', heads)
        object.__setattr__(self, 'capture', capture)
        n = self.num_vertices
        if n < 2:
            raise InvalidGameError(f'a game needs at least 2 vertices, got {n}')
        if tails.shape != heads.shape or tails.ndim != 1:
            raise InvalidGameError('tails and heads must be 1-D arrays of the same length')
        if tails.size and (min(tails.min(), heads.min()) < 0 or max(tails.max(), heads.max()) >= n):
            raise InvalidGameError(f'arc endpoints must lie in 0..{n - 1}')
        if not (0 <= self.source < n and 0 <= self.sink < n):
            raise InvalidGameError(f'source and sink must lie in 0..{n - 1}')
        if self.source == self.sink:
            raise InvalidGameError('source and sink must differ')
        if capture.shape[1] != tails.size:
            raise InvalidGameError(
                f'capture has {capture.shape[1]} columns but the graph has {tails.size} arcs')
        if capture.nnz and not np.all(np.isfinite(capture.data)):
            raise InvalidGameError('capture rewards must be finite (no NaN or Inf)')
        if capture.nnz and capture.data.min() < 0:
            raise InvalidGameError('capture rewards must be non-negative')
        k = self.num_ambushes
        if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or k < 1:
            raise InvalidGameError(f'num_ambushes must be an integer >= 1, got {k!r}')
        if k > max(capture.shape[0], 1):
            raise InvalidGameError(
                f'num_ambushes = {k} exceeds the number of ambush sites ({capture.shape[0]})')
        self._check_lengths()
        # The reward of a site is the largest entry of its row (all entries are alpha_k).
        rewards = np.zeros(capture.shape[0])
        if capture.nnz:
            rewards = np.asarray(capture.max(axis=1).todense()).ravel()
        object.__setattr__(self, 'site_rewards', rewards)

    def _check_lengths(self) -> None:
        if self.arc_lengths is not None:
            lengths = np.ascontiguousarray(self.arc_lengths, dtype=np.float64)
            if lengths.shape != self.tails.shape:
                raise InvalidGameError(f'arc_lengths has {lengths.size} entries but the graph has '
                                       f'{self.tails.size} arcs')
            if lengths.size and not (np.all(np.isfinite(lengths)) and lengths.min() >= 0):
                raise InvalidGameError('arc lengths must be finite and non-negative (m)')
            object.__setattr__(self, 'arc_lengths', lengths)
        if self.max_length is not None:
            if self.arc_lengths is None:
                raise InvalidGameError('a length budget (max_length) needs arc_lengths')
            budget = self.max_length
            if isinstance(budget, bool) or not isinstance(budget, (int, float, np.floating)) \
                    or not np.isfinite(budget) or budget < 0:
                raise InvalidGameError(f'max_length must be a finite length >= 0 m, got {budget!r}')
            object.__setattr__(self, 'max_length', float(budget))

    @property
    def budgeted(self) -> bool:
        """Whether BLUE's expected route length is bounded (``max_length`` is set)."""
        return self.max_length is not None

    def expected_length(self, flow: np.ndarray) -> float:
        """BLUE's expected route length ``sum_e arc_lengths[e] flow[e]`` (m; needs arc_lengths)."""
        if self.arc_lengths is None:
            raise InvalidGameError('the game has no arc lengths')
        return float(self.arc_lengths @ flow)

    @property
    def num_arcs(self) -> int:
        return int(self.tails.size)

    @property
    def num_sites(self) -> int:
        return int(self.capture.shape[0])

    def loads(self, flow: np.ndarray) -> np.ndarray:
        """Weighted load ``D p`` of every site under BLUE's arc flow ``flow``."""
        return self.capture @ flow

    def arc_costs(self, red: np.ndarray, length_price: float = 0.0) -> np.ndarray:
        """Cost ``D^T q (+ lambda * arc_lengths)`` of each arc for BLUE facing RED's marginals
        ``red`` and, under a length budget, its price ``length_price`` (value per metre)."""
        costs = self.capture.T @ red
        if length_price and self.arc_lengths is not None:
            costs = costs + length_price * self.arc_lengths
        return costs

    def flow_matrix(self) -> sp.csr_matrix:
        """Node-arc incidence ``A`` (+1 at the tail, -1 at the head): ``A p = b`` is flow conservation."""
        m = self.num_arcs
        cols = np.concatenate([np.arange(m), np.arange(m)])
        rows = np.concatenate([self.tails, self.heads])
        vals = np.concatenate([np.ones(m), -np.ones(m)])
        return sp.csr_matrix((vals, (rows, cols)), shape=(self.num_vertices, m))

    def supply(self) -> np.ndarray:
        """Right-hand side ``b`` of ``A p = b``: +1 at the source, -1 at the sink."""
        b = np.zeros(self.num_vertices)
        b[self.source] = 1.0
        b[self.sink] = -1.0
        return b
