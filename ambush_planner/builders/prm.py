"""PRM* (Algorithm 1 of the paper, Karaman and Frazzoli): ``n`` uniform free samples, each
joined to every sample within ``gamma_PRM (log n / n)^(1/2)`` by a free segment, with
``gamma_PRM`` above the bound of Theorem VI.1."""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from ..errors import InvalidSettingsError
from ..free_space import FreeSpace
from .graph import GAMMA_FACTOR, MAX_VERTICES, RoadGraph, connection_radius, gamma_star


def prm_graph(space: FreeSpace, num_samples: int, rng: np.random.Generator, *,
              root: np.ndarray | None = None, gamma_factor: float = GAMMA_FACTOR) -> RoadGraph:
    """PRM* with ``num_samples`` samples (plus ``root``, vertex 0, when given)."""
    if num_samples > MAX_VERTICES:
        raise InvalidSettingsError(f'num_samples = {num_samples} exceeds {MAX_VERTICES}')
    if gamma_factor <= 1:
        raise InvalidSettingsError(f'gamma_factor must be > 1, got {gamma_factor}')
    samples = space.sample(rng, num_samples)
    xy = samples if root is None else np.vstack([np.reshape(root, (1, 2)), samples])
    radius = connection_radius(gamma_factor * gamma_star(space.area), xy.shape[0])
    edges = cKDTree(xy).query_pairs(radius, output_type='ndarray').astype(np.int64)
    edges = edges[space.segments_free(xy[edges[:, 0]], xy[edges[:, 1]])]
    return RoadGraph(xy=xy, edges=edges, spacing=radius, kind='prm')
