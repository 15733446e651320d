"""One front end for every solver: ``solve(game, method=...)`` returns a :class:`GameResult`."""
from __future__ import annotations

from collections.abc import Callable

from .errors import InvalidGameError
from .fast import FastOptions, solve_fast
from .game import AmbushGame
from .lp import solve_lp
from .progress import ProgressCallback
from .result import GameResult
from .uniform import solve_uniform, uniform_reward


def _fast(game: AmbushGame, time_limit: float | None, progress: ProgressCallback | None,
          stop_after: int | None) -> GameResult:
    return solve_fast(game, time_limit=time_limit, progress=progress,
                      options=None if stop_after is None else FastOptions(stop_after=stop_after))


def _auto(game: AmbushGame, time_limit: float | None, progress: ProgressCallback | None = None,
          stop_after: int | None = None) -> GameResult:
    if uniform_reward(game) is not None and not game.budgeted:
        try:
            return solve_uniform(game)
        except InvalidGameError:              # k > kappa: the exact LP optimum decides
            pass
    return _fast(game, time_limit, progress, stop_after)


#: Each method takes the game, the time limit (s), a progress callback and the rounds after
#: which to stop (only ``fast`` has rounds, reports them and stops after them; the others are
#: one step).
METHODS: dict[str, Callable[[AmbushGame, float | None, ProgressCallback | None, int | None],
                            GameResult]] = {
    'auto': _auto,
    'fast': _fast,
    'lp': lambda game, time_limit, progress, stop_after: solve_lp(game, time_limit=time_limit),
    'uniform': lambda game, time_limit, progress, stop_after: solve_uniform(game),
}


def solve(game: AmbushGame, method: str = 'auto', *, time_limit: float | None = None,
          progress: ProgressCallback | None = None, stop_after: int | None = None) -> GameResult:
    """Solve ``game``. Methods: ``auto`` (uniform fast path where it applies, else ``fast``),
    ``fast`` (the LP's optimum by a restricted master and global oracles, certified),
    ``lp`` (the one-shot LP (5), the reference), ``uniform`` (Theorem II.3, exact; not under a
    length budget).
    ``progress`` receives the fast solver's rounds (:mod:`~ambush_planner.progress`).
    ``stop_after``: the fast solver stops after this many rounds as its time limit would
    (raising SolverTimeout with the best solution found: replay of a stopped solve)."""
    try:
        solver = METHODS[method]
    except KeyError:
        raise InvalidGameError(f'unknown method {method!r}; choose from {sorted(METHODS)}') from None
    return solver(game, time_limit, progress, stop_after)
