"""The result every solver returns: value, BLUE's flow and routes, RED's strategy, a certificate."""
from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np

from .routes import RouteDistribution

#: A solve is optimal when its certificate closes to this absolute gap.
CERTIFICATE_TOLERANCE = 1e-7


@dataclass(frozen=True)
class Certificate:
    """Bounds on the game value computed from the strategies alone, independently of the solver.

    ``upper``: what RED's best reply gets against BLUE's flow (sum of the k largest loads).
    ``lower``: what BLUE's best reply (a shortest path under arc costs ``D^T q``) pays against
    RED's strategy. The game value lies in ``[lower, upper]``.
    """

    upper: float
    lower: float

    @property
    def gap(self) -> float:
        return self.upper - self.lower

    def closes(self, tolerance: float = CERTIFICATE_TOLERANCE) -> bool:
        return self.gap <= tolerance


@dataclass(frozen=True, eq=False)
class GameResult:
    """An optimal (or certified near-optimal) solution of an :class:`~ambush_planner.game.AmbushGame`.

    ``value`` is the solver's optimum: the expected reward of RED (with uniform unit rewards, the
    probability that BLUE is ambushed). ``flow[e]`` is BLUE's probability of using arc ``e``
    (cycle-free: the edge marginals of ``routes``). ``red[k]`` is the probability that site ``k``
    holds an ambush (sums to ``num_ambushes``). ``exact_value`` and ``kappa`` are set by solvers
    that know the value exactly (Theorem II.3: ``k / kappa``). ``length_price`` is the dual of a
    length budget (value per metre of expected route length; 0 without one).
    """

    value: float
    flow: np.ndarray
    red: np.ndarray
    routes: RouteDistribution
    certificate: Certificate
    method: str
    solve_seconds: float
    num_ambushes: int = 1
    kappa: int | None = None
    exact_value: Fraction | None = None
    stats: dict = field(default_factory=dict)
    length_price: float = 0.0

    @property
    def red_distribution(self) -> np.ndarray:
        """RED's marginals normalised to sum to 1 (for k = 1, RED's mixed strategy itself)."""
        total = self.red.sum()
        return self.red / total if total > 0 else self.red
