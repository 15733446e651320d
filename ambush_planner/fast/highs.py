"""The HiGHS instance behind the restricted master, from the ``highspy`` package.

``highspy`` (pinned in ``requirements.txt``, declared in ``package.xml``) is HiGHS's public
Python interface: incremental models (``addCols``/``addRows``) and re-solves from the previous
basis. This file is the only place that imports it.
"""
from __future__ import annotations

from typing import Any

from ..errors import SolverError

try:
    import highspy
except ImportError as exc:  # pragma: no cover - depends on the installed packages
    highspy = None
    _IMPORT_ERROR: ImportError | None = exc
else:
    _IMPORT_ERROR = None

#: HiGHS's infinity, for unbounded row and column bounds.
INF: float = float(highspy.kHighsInf) if highspy is not None else float('inf')


def new_highs(*, tolerance: float) -> Any:
    """A silent HiGHS instance set up for repeated dual/primal simplex re-solves.

    Presolve is off (it would discard the basis that makes re-solves cheap; the master turns
    it on for the first solve of a large seed); ``tolerance`` is HiGHS's primal and dual
    feasibility tolerance.
    """
    if highspy is None:
        raise SolverError(f'the fast solver needs the highspy package, which failed to import: '
                          f"{_IMPORT_ERROR}; install the version pinned in requirements.txt "
                          "or use method='lp'")
    highs = highspy.Highs()
    for name, value in (('output_flag', False), ('presolve', 'off'),
                        ('primal_feasibility_tolerance', tolerance),
                        ('dual_feasibility_tolerance', tolerance)):
        highs.setOptionValue(name, value)
    return highs


def is_optimal(highs: Any) -> bool:
    return highs.getModelStatus() == highspy.HighsModelStatus.kOptimal


def hit_time_limit(highs: Any) -> bool:
    return highs.getModelStatus() == highspy.HighsModelStatus.kTimeLimit


def failed(status: Any) -> bool:
    """True when a HiGHS call returned ``kError`` (``kWarning`` is fine)."""
    return status == highspy.HighsStatus.kError


def status_text(highs: Any) -> str:
    return highs.modelStatusToString(highs.getModelStatus())
