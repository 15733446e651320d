"""The sampled plan's guarantee: the exposure of its routes to an ambush *anywhere* on the map
(:mod:`ambush_planner.exposure`), with RED's rewards and safe zones of the plan (metres, map
frame). It knows nothing of the LP's sites: the sampled game is held to the same evaluator
as every other plan.
"""
from __future__ import annotations

import numpy as np
from shapely.geometry import Polygon

from ..exposure import Exposure, exposure, route_exposure
from .sites import RewardField

#: What :attr:`SampledPlan.guarantee` holds: ``value`` the sound bound, ``attained`` an
#: actual ambush point's take (see :class:`~ambush_planner.exposure.Exposure`).
Guarantee = Exposure

__all__ = ['Guarantee', 'continuous_guarantee', 'route_exposure']


def continuous_guarantee(routes: list[tuple[float, np.ndarray]], rewards: RewardField,
                         region: Polygon, radius: float, spacing: float,
                         num_ambushes: int = 1) -> Guarantee:
    """Bracket RED's best continuous reply to ``routes`` ``(probability, polyline (N, 2))``
    with ``num_ambushes`` ambushes of reach ``radius`` (m) in ``region``; cells are refined
    down to side ``spacing`` (m) at most."""
    return exposure(routes, radius, region, rewards, min_spacing=spacing,
                    num_ambushes=num_ambushes)
