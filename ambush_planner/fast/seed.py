"""A cheap approximate phase that seeds the restricted master: multiplicative weights.

RED's weights grow exponentially with the cumulative load of each site; BLUE best-replies to
them with a Dijkstra path. A few rounds send BLUE's replies through the corridors the optimal
flow uses and pile RED's weight on the sites that will be tight: their union is the master's
first arc set, the most loaded sites of BLUE's average flow its first rows. Under a length
budget BLUE replies to ``D^T q + lambda l`` instead, with a price ``lambda`` that grows while
the replies are longer than the budget and shrinks while they are shorter, so that the seed's
paths are the kind the budgeted optimum mixes. The seed only decides where the exact phase
starts, never what it proves.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ..game import AmbushGame
from .oracles import ShortestPaths

#: Under a length budget L the seed's price grows by ``exp(PRICE_STEP * (length - L) / L)``
#: after each reply of that length (chosen on the solver benchmark's instances).
PRICE_STEP = 2.0


@dataclass(frozen=True)
class Seed:
    """Arcs and sites to start the master with."""

    arcs: np.ndarray
    sites: np.ndarray


def multiplicative_weights(game: AmbushGame, paths: ShortestPaths, by_arc: sp.csc_matrix, *,
                           rounds: int, num_sites: int) -> Seed:
    """``rounds`` rounds of multiplicative weights (RED) against Dijkstra best replies (BLUE).

    RED plays one ambush in this phase whatever k is (a seed needs no more). The step is
    ``2 ln(s) / (rounds * max reward)``, so a site loaded by every reply ends up ``s^2`` times
    heavier than one never loaded (BLUE's replies priced by length under a budget: see the
    module docstring). ``by_arc`` is ``game.capture`` in CSC form. Returns BLUE's
    reply arcs and the ``num_sites`` sites most loaded by BLUE's average flow (ties broken by
    index).
    """
    d = game.capture
    s = game.num_sites
    rewarded = game.site_rewards > 0
    if not rewarded.any():
        first = paths.best_reply(np.zeros(game.num_arcs))
        return Seed(arcs=first.arcs, sites=np.arange(min(s, max(num_sites, game.num_ambushes))))
    step = 2.0 * np.log(max(s, 2)) / (max(rounds, 1) * float(game.site_rewards.max()))
    cumulative = np.zeros(s)
    replies = []
    budget = game.max_length
    price = 1.0 / budget if budget else 0.0        # value per metre: ~1 over the budget
    for _ in range(max(rounds, 1)):
        weights = np.where(rewarded, np.exp(step * (cumulative - cumulative.max())), 0.0)
        q = weights / weights.sum()
        reply = paths.best_reply(game.arc_costs(q, price))
        if budget:
            length = float(game.arc_lengths[reply.arcs].sum())  # type: ignore[index]
            price *= float(np.exp(PRICE_STEP * (length - budget) / budget))
        replies.append(reply.arcs)
        cumulative += np.asarray(by_arc[:, reply.arcs].sum(axis=1)).ravel()
    average = cumulative / len(replies)
    count = min(s, max(num_sites, game.num_ambushes))
    order = np.lexsort((np.arange(s), -average))
    return Seed(arcs=np.unique(np.concatenate(replies)), sites=order[:count])
