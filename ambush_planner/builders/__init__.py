"""Graph builders for the sampled ambush game: one interface, one graph type.

Every builder takes a :class:`~ambush_planner.free_space.FreeSpace`, a :class:`GraphSpec`, a
numpy Generator and an optional root point, and returns a :class:`RoadGraph`: vertex
coordinates (metres, map frame) and undirected edges, every edge collision-checked along its
whole segment. ``build_graph`` dispatches on ``spec.kind``:

- ``grid``: the 8-connected lattice of step ``spec.spacing`` (:mod:`.grid`);
- ``prm``: PRM* (Algorithm 1 of the paper) with ``spec.num_samples`` samples (:mod:`.prm`);
- ``rrg``: RRG (Algorithm 2) with ``spec.num_samples`` iterations and Steer step
  ``spec.step`` (:mod:`.rrg`), grown from the root.
"""
from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..errors import InvalidSettingsError
from ..free_space import FreeSpace
from .graph import GraphSpec, RoadGraph, canonical_edges, gamma_star
from .grid import grid_graph
from .prm import prm_graph
from .refine import add_vertices
from .rrg import rrg_graph

Builder = Callable[[FreeSpace, GraphSpec, np.random.Generator, 'np.ndarray | None'], RoadGraph]

BUILDERS: dict[str, Builder] = {
    'grid': lambda space, spec, rng, root: grid_graph(space, spec.spacing),
    'prm': lambda space, spec, rng, root: prm_graph(space, spec.num_samples, rng, root=root,
                                                    gamma_factor=spec.gamma_factor),
    'rrg': lambda space, spec, rng, root: rrg_graph(space, spec.num_samples, rng, root=root,
                                                    step=spec.step,
                                                    gamma_factor=spec.gamma_factor),
}
GRAPH_TYPES = tuple(BUILDERS)


def build_graph(space: FreeSpace, spec: GraphSpec, rng: np.random.Generator,
                root: np.ndarray | None = None) -> RoadGraph:
    """Build the graph ``spec`` asks for (see the module docstring)."""
    try:
        builder = BUILDERS[spec.kind]
    except KeyError:
        raise InvalidSettingsError(f'unknown graph type {spec.kind!r}; choose from '
                                   f'{", ".join(GRAPH_TYPES)}') from None
    return builder(space, spec, rng, None if root is None else np.asarray(root, dtype=float))


__all__ = ['BUILDERS', 'GRAPH_TYPES', 'GraphSpec', 'RoadGraph', 'add_vertices', 'build_graph',
           'canonical_edges', 'gamma_star', 'grid_graph', 'prm_graph', 'rrg_graph']
