"""The fast exact solver: restricted master + global oracles, seeded or warm-started.

``solve_fast(game)`` returns the one-shot LP's optimum (:func:`~ambush_planner.lp.solve_lp`),
certified the same way, in a fraction of its time on large sampled games; see
docs/solver.md for the method and the benchmark.
"""
from .solver import FastOptions, solve_fast
from .warm_start import WarmStart

__all__ = ['FastOptions', 'WarmStart', 'solve_fast']
