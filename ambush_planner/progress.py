"""Progress of a long plan, reported while it runs: what a caller shows as feedback.

:func:`~ambush_planner.sampled.plan` and :func:`~ambush_planner.solvers.solve` take an optional
``progress`` callable and call it with a :class:`Progress` at each stage. Reports are
picklable (they cross the solver process's pipe) and cheap: a callback must return quickly,
the solve waits for it.
"""
from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple

#: The solve left its queue and started (reported by the caller that runs it, not by ``plan``).
STARTED = 'started'
#: The graph, terminals, ambush sites and capture matrix are built (``detail`` gives sizes).
GRAPH_BUILT = 'graph_built'
#: One master/oracle round of the fast solver: the bounds the oracles proved so far.
SOLVER_ROUND = 'solver_round'
#: The fast solver could not finish and hands the game to the one-shot LP, which reports
#: nothing until it ends (``detail`` says why, and how long it may take).
FALLBACK = 'fallback'
#: A game (the first one, or a site round's) is solved: ``upper`` and ``lower`` are the
#: certificate's bounds.
SOLVED = 'solved'
#: A site round added sites where the routes were exposed; its game is solved next.
SITE_ROUND = 'site_round'
STAGES = (STARTED, GRAPH_BUILT, SOLVER_ROUND, FALLBACK, SOLVED, SITE_ROUND)


class Progress(NamedTuple):
    """One report: ``stage`` (one of :data:`STAGES`), ``round`` (1-based within the stage's
    loop, 0 when there is none), the bounds on the game value known so far (``nan``: none),
    and a short human-readable ``detail``."""

    stage: str
    round: int = 0
    upper: float = math.nan
    lower: float = math.nan
    detail: str = ''


#: What receives the reports.
ProgressCallback = Callable[[Progress], None]
