"""The 8-connected grid: lattice points of step ``spacing`` in free space, each joined to its
eight neighbours when the segment between them is free."""
from __future__ import annotations

import numpy as np

from ..errors import InvalidSettingsError
from ..free_space import FreeSpace
from ..geometry import lattice, lattice_shape
from .graph import MAX_VERTICES, RoadGraph

#: (row, column) steps to the right, up, up-right and up-left neighbours.
NEIGHBOUR_STEPS = ((0, 1), (1, 0), (1, 1), (1, -1))


def grid_graph(space: FreeSpace, spacing: float) -> RoadGraph:
    """The 8-connected grid of step ``spacing`` (m), centred in the free space's bounds."""
    rows, cols = lattice_shape(space.bounds, spacing)
    if rows * cols > MAX_VERTICES:
        raise InvalidSettingsError(f'a grid of step {spacing:g} m has {rows * cols} points, more '
                                   f'than {MAX_VERTICES}; use a larger graph_spacing')
    points = lattice(space.bounds, spacing)
    free = space.contains(points).reshape(rows, cols)
    index = np.full((rows, cols), -1, dtype=np.int64)
    index[free] = np.arange(int(free.sum()))
    pairs = []
    for dr, dc in NEIGHBOUR_STEPS:
        r0, r1 = max(0, -dr), rows - max(0, dr)
        c0, c1 = max(0, -dc), cols - max(0, dc)
        u = index[r0:r1, c0:c1]
        v = index[r0 + dr:r1 + dr, c0 + dc:c1 + dc]
        both = (u >= 0) & (v >= 0)
        pairs.append(np.column_stack([u[both], v[both]]))
    edges = np.concatenate(pairs)
    xy = points[free.ravel()]
    edges = edges[space.segments_free(xy[edges[:, 0]], xy[edges[:, 1]])]
    return RoadGraph(xy=xy, edges=edges, spacing=float(spacing), kind='grid')
