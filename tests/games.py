"""Small games shared by the core tests, and a test-only oracle."""
from __future__ import annotations

import itertools

import networkx as nx
import numpy as np
from scipy.optimize import linprog

#: The paper's Fig. 1 network: value 1/2, RED 1/2 on vertices 5 and 6.
FIG1_EDGES = [(1, 2), (1, 3), (1, 4), (2, 5), (2, 6), (3, 5), (3, 6), (4, 5), (4, 6), (5, 7), (6, 7)]


def fig1_graph() -> nx.DiGraph:
    return nx.DiGraph(FIG1_EDGES)


def random_graph(rng: np.random.Generator, directed: bool) -> tuple[nx.Graph, int, int]:
    """A random connected-enough graph on 5..9 nodes with a path from 0 to n-1."""
    while True:
        n = int(rng.integers(5, 10))
        p = float(rng.uniform(0.25, 0.6))
        seed = int(rng.integers(2**31))
        g = nx.gnp_random_graph(n, p, seed=seed, directed=directed)
        if nx.has_path(g, 0, n - 1) and not g.has_edge(0, n - 1):
            return g, 0, n - 1


def path_matrix_game_value(graph: nx.Graph, source, sink, rewards: dict, k: int = 1) -> float:
    """Oracle: the game as a matrix game, BLUE over every simple s-t path, RED over k-subsets.

    Independent of the flow LP: solved as the LP of BLUE's mixed strategy over explicit paths.
    """
    paths = list(nx.all_simple_paths(graph, source, sink))
    nodes = list(graph.nodes)
    # Loads: a path "enters" every vertex on it but the source.
    m = np.array([[rewards[v] if v in path[1:] else 0.0 for v in nodes] for path in paths])
    subsets = list(itertools.combinations(range(len(nodes)), k))
    payoff = np.array([[m[i, list(s)].sum() for s in subsets] for i in range(len(paths))])
    n_paths = len(paths)
    # minimise v  s.t.  payoff^T x <= v, sum x = 1, x >= 0
    c = np.r_[np.zeros(n_paths), 1.0]
    a_ub = np.c_[payoff.T, -np.ones(len(subsets))]
    res = linprog(c, A_ub=a_ub, b_ub=np.zeros(len(subsets)),
                  A_eq=np.r_[np.ones(n_paths), 0.0][None, :], b_eq=[1.0],
                  bounds=[(0, None)] * n_paths + [(None, None)], method='highs')
    assert res.status == 0
    return float(res.fun)
