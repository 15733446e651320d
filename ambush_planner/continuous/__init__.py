"""The continuous ambush game on polygonal environments (Section III).

``solve_continuous(env, R)`` gives the exact value ``1 / l_R`` from an ambush-minimal cut of the
critical graph, RED's ambush points on the cut and BLUE's routes pairwise more than ``2R``
apart, both checked geometrically.

- :mod:`.cut`: the critical graph and its ambush-minimal cut;
- :mod:`.routes`: BLUE's separated routes;
- :mod:`.separation`: the geometric checks of both strategies;
- :mod:`.game`: the game itself, :func:`solve_continuous`.
"""
from .cut import AmbushCut, ambush_count, ambush_cut, check_radius, critical_graph
from .game import ContinuousGameResult, ambush_points, solve_continuous
from .routes import separated_routes
from .separation import RouteCheck, SeparationReport, check_routes, discs_separate

__all__ = ['AmbushCut', 'ContinuousGameResult', 'RouteCheck', 'SeparationReport', 'ambush_count',
           'ambush_cut', 'ambush_points', 'check_radius', 'check_routes', 'critical_graph',
           'discs_separate', 'separated_routes', 'solve_continuous']
