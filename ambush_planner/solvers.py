"""One front end for every solver: ``solve(game, method=...)`` returns a :class:`GameResult`."""
from __future__ import annotations

from collections.abc import Callable

from .errors import InvalidGameError
from .fast import solve_fast
from .game import AmbushGame
from .lp import solve_lp
from .progress import ProgressCallback
from .result import GameResult
from .uniform import solve_uniform, uniform_reward


def _auto(game: AmbushGame, time_limit: float | None,
          progress: ProgressCallback | None = None) -> GameResult:
    if uniform_reward(game) is not None and not game.budgeted:
        try:
            return solve_uniform(game)
        except InvalidGameError:              # k > kappa: the exact LP optimum decides
            pass
    return solve_fast(game, time_limit=time_limit, progress=progress)


#: Each method takes the game, the time limit (s) and a progress callback (only ``fast``
#: reports rounds; the others are one step).
METHODS: dict[str, Callable[[AmbushGame, float | None, ProgressCallback | None], GameResult]] = {
    'auto': _auto,
    'fast': lambda game, time_limit, progress: solve_fast(game, time_limit=time_limit,
                                                          progress=progress),
    'lp': lambda game, time_limit, progress: solve_lp(game, time_limit=time_limit),
    'uniform': lambda game, time_limit, progress: solve_uniform(game),
}


def solve(game: AmbushGame, method: str = 'auto', *, time_limit: float | None = None,
          progress: ProgressCallback | None = None) -> GameResult:
    """Solve ``game``. Methods: ``auto`` (uniform fast path where it applies, else ``fast``),
    ``fast`` (the LP's optimum by a restricted master and global oracles, certified),
    ``lp`` (the one-shot LP (5), the reference), ``uniform`` (Theorem II.3, exact; not under a
    length budget).
    ``progress`` receives the fast solver's rounds (:mod:`~ambush_planner.progress`)."""
    try:
        solver = METHODS[method]
    except KeyError:
        raise InvalidGameError(f'unknown method {method!r}; choose from {sorted(METHODS)}') from None
    return solver(game, time_limit, progress)
