"""The graph type every builder returns, and the PRM*/RRG connection-radius constant."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: Largest graph a builder makes (vertices); beyond it the LP would not be solvable anyway.
MAX_VERTICES = 2_000_000
#: gamma_PRM = gamma_RRG = this factor times the bound of Theorems VI.1 / VI.2.
GAMMA_FACTOR = 1.1


@dataclass(frozen=True)
class GraphSpec:
    """Which graph to build: ``kind`` ('grid'|'prm'|'rrg'), grid ``spacing`` (m), PRM*/RRG
    ``num_samples``, RRG Steer ``step`` eta (m), and ``gamma_factor`` (> 1) times the bound."""

    kind: str
    spacing: float = 1.0
    num_samples: int = 1000
    step: float = 1.0
    gamma_factor: float = GAMMA_FACTOR


@dataclass(frozen=True, eq=False)
class RoadGraph:
    """An undirected graph in the plane: ``xy[i]`` (metres, map frame) of vertex ``i``,
    ``edges[e] = (u, v)`` with ``u < v`` (unique, no loops). ``spacing`` (m) is the distance
    at which neighbours connect (grid step, PRM*/RRG radius); ``kind`` the builder's name."""

    xy: np.ndarray
    edges: np.ndarray
    spacing: float
    kind: str

    def __post_init__(self) -> None:
        xy = np.ascontiguousarray(self.xy, dtype=float).reshape(-1, 2)
        edges = canonical_edges(np.asarray(self.edges, dtype=np.int64).reshape(-1, 2))
        if edges.size and edges.max() >= xy.shape[0]:
            raise ValueError('edge endpoints must be vertex indices')
        object.__setattr__(self, 'xy', xy)
        object.__setattr__(self, 'edges', edges)

    @property
    def num_vertices(self) -> int:
        return int(self.xy.shape[0])

    @property
    def num_edges(self) -> int:
        return int(self.edges.shape[0])

    def edge_lengths(self) -> np.ndarray:
        return np.linalg.norm(self.xy[self.edges[:, 1]] - self.xy[self.edges[:, 0]], axis=1)

    def with_vertices(self, xy: np.ndarray, edges: np.ndarray) -> RoadGraph:
        """This graph plus vertices ``xy`` (numbered from ``num_vertices``) and ``edges``."""
        return RoadGraph(xy=np.vstack([self.xy, np.asarray(xy, dtype=float).reshape(-1, 2)]),
                         edges=np.vstack([self.edges, np.asarray(edges, dtype=np.int64).reshape(-1, 2)]),
                         spacing=self.spacing, kind=self.kind)


def canonical_edges(pairs: np.ndarray) -> np.ndarray:
    """Undirected edges as unique ``(min, max)`` rows without self-loops, sorted."""
    pairs = np.sort(np.asarray(pairs, dtype=np.int64).reshape(-1, 2), axis=1)
    pairs = pairs[pairs[:, 0] != pairs[:, 1]]
    if not pairs.size:
        return pairs
    width = np.int64(pairs[:, 1].max()) + 1         # (u, v) -> u * width + v keeps the order
    key = np.sort(pairs[:, 0] * width + pairs[:, 1])
    key = key[np.concatenate([[True], key[1:] != key[:-1]])]
    return np.column_stack([key // width, key % width])


def gamma_star(free_area: float, dimension: int = 2) -> float:
    """The bound ``2 (1 + 1/d)^(1/d) (mu(X_free) / zeta_d)^(1/d)`` of Theorems VI.1 and VI.2."""
    zeta = math.pi ** (dimension / 2) / math.gamma(dimension / 2 + 1)
    return 2.0 * (1 + 1 / dimension) ** (1 / dimension) * (free_area / zeta) ** (1 / dimension)


def connection_radius(gamma: float, count: int, dimension: int = 2) -> float:
    """``gamma (log n / n)^(1/d)`` (0 for n <= 1)."""
    if count <= 1:
        return 0.0
    return gamma * (math.log(count) / count) ** (1 / dimension)
