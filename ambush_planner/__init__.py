"""ambush_planner: BLUE's optimal randomized route against an ambushing RED.

The pure core (no ROS imports): games, solvers, certificates, routes. The ROS 2 node lives in
:mod:`ambush_planner.ros`, which is never imported from here.
"""
from .certificate import certify
from .errors import (AmbushPlannerError, InvalidGameError, NoPathError, SolverError,
                     SolverTimeout)
from .fast import FastOptions, WarmStart, solve_fast
from .game import AmbushGame
from .lp import solve_lp
from .network import network_game, read_node_link, vertex_game
from .result import CERTIFICATE_TOLERANCE, Certificate, GameResult
from .routes import Route, RouteDistribution, decompose_flow
from .solve import solve
from .uniform import min_vertex_cut, solve_uniform

__all__ = [
    'CERTIFICATE_TOLERANCE', 'AmbushGame', 'AmbushPlannerError', 'Certificate', 'FastOptions',
    'GameResult', 'InvalidGameError', 'NoPathError', 'Route', 'RouteDistribution', 'SolverError',
    'SolverTimeout', 'WarmStart', 'certify', 'decompose_flow', 'min_vertex_cut', 'network_game',
    'read_node_link', 'solve', 'solve_fast', 'solve_lp', 'solve_uniform', 'vertex_game',
]
