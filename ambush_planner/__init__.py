"""ambush_planner: BLUE's optimal randomized route against an ambushing RED.

The pure core (no ROS imports): games, solvers, certificates, routes. The ROS 2 node lives in
:mod:`ambush_planner.ros`, which is never imported from here.
The names below are loaded on first use, so that importing a subpackage (the node's entry
point, the run-log reader) does not load the solvers.
"""
import importlib
from typing import Any

#: Public name -> the module that defines it.
_EXPORTS = {
    'certify': 'certificate',
    'AmbushPlannerError': 'errors', 'InvalidGameError': 'errors', 'NoPathError': 'errors',
    'SolverError': 'errors', 'SolverTimeout': 'errors',
    'FastOptions': 'fast', 'WarmStart': 'fast', 'solve_fast': 'fast',
    'FrontPoint': 'front', 'ParetoFront': 'front', 'pareto_front': 'front',
    'AmbushGame': 'game',
    'solve_lp': 'lp',
    'network_game': 'network', 'read_node_link': 'network', 'vertex_game': 'network',
    'CERTIFICATE_TOLERANCE': 'result', 'Certificate': 'result', 'GameResult': 'result',
    'Route': 'routes', 'RouteDistribution': 'routes', 'decompose_flow': 'routes',
    'solve': 'solvers',
    'min_vertex_cut': 'uniform', 'solve_uniform': 'uniform',
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    if name not in _EXPORTS:
        raise AttributeError(f'module {__name__!r} has no attribute {name!r}')
    value = getattr(importlib.import_module(f'.{_EXPORTS[name]}', __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))
