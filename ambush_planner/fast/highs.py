"""The HiGHS instance behind the restricted master: the solver that scipy bundles.

scipy (pinned in ``requirements.txt``) ships HiGHS's full pybind11 interface as
``scipy.optimize._highspy._core`` — the same ``Highs`` class that the ``highspy`` wheel
wraps — so incremental models and warm-started re-solves need no extra dependency. It is a
private scipy module: this file is the only place that imports it, and says what to do if a
scipy upgrade moves it.
"""
from __future__ import annotations

from typing import Any

from ..errors import SolverError

try:
    from scipy.optimize._highspy import _core
except ImportError as exc:  # pragma: no cover - depends on the installed scipy
    _core = None
    _IMPORT_ERROR: ImportError | None = exc
else:
    _IMPORT_ERROR = None

#: HiGHS's infinity, for unbounded row and column bounds.
INF: float = float(_core.kHighsInf) if _core is not None else float('inf')


def new_highs(*, tolerance: float) -> Any:
    """A silent HiGHS instance set up for repeated dual/primal simplex re-solves.

    Presolve is off (it would discard the basis that makes re-solves cheap); ``tolerance`` is
    HiGHS's primal and dual feasibility tolerance.
    """
    if _core is None:
        raise SolverError('the fast solver needs the HiGHS interface that scipy bundles '
                          f'(scipy.optimize._highspy._core), which failed to import: {_IMPORT_ERROR}; '
                          "install the scipy version pinned in requirements.txt or use method='lp'")
    highs = _core._Highs()
    for name, value in (('output_flag', False), ('presolve', 'off'),
                        ('primal_feasibility_tolerance', tolerance),
                        ('dual_feasibility_tolerance', tolerance)):
        highs.setOptionValue(name, value)
    return highs


def is_optimal(highs: Any) -> bool:
    return highs.getModelStatus() == _core.HighsModelStatus.kOptimal


def hit_time_limit(highs: Any) -> bool:
    return highs.getModelStatus() == _core.HighsModelStatus.kTimeLimit


def failed(status: Any) -> bool:
    """True when a HiGHS call returned ``kError`` (``kWarning`` is fine)."""
    return status == _core.HighsStatus.kError


def status_text(highs: Any) -> str:
    return highs.modelStatusToString(highs.getModelStatus())
