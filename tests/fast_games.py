"""Small sampled-style games for the fast-solver tests: an 8-connected grid with rectangular
holes over a 10 x 10 m map, ambush sites on a lattice, the paper's node capture rule."""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.spatial import cKDTree

from ambush_planner.game import AmbushGame

SIDE = 10.0
HOLES = ((2.5, 4.5, 1.5, 5.5), (6.0, 8.0, 5.5, 7.5), (5.0, 7.0, 1.0, 3.0))


def grid_game(cells: int, sites: int, *, radius: float = 1.3, holes=HOLES, num_ambushes: int = 1,
              rewards: str = 'uniform', seed: int = 0, start=(0.5, 5.0),
              goal=(9.5, 5.0)) -> AmbushGame:
    """The grid game; sites within ``radius`` of the source/sink vertex get reward 0."""
    h = SIDE / cells
    centres = (np.arange(cells) + 0.5) * h
    x, y = np.meshgrid(centres, centres)
    free = np.ones(x.shape, dtype=bool)
    for x0, x1, y0, y1 in holes:
        free &= ~((x >= x0) & (x <= x1) & (y >= y0) & (y <= y1))
    index = np.full(free.shape, -1, dtype=np.int64)
    index[free] = np.arange(int(free.sum()))
    rows, cols = np.nonzero(free)
    xy = np.column_stack([x[free], y[free]])
    tails, heads = [], []
    for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
        r2, c2 = rows + dr, cols + dc
        ok = (r2 >= 0) & (r2 < cells) & (c2 >= 0) & (c2 < cells)
        ok[ok] = free[r2[ok], c2[ok]]
        u, v = index[rows[ok], cols[ok]], index[r2[ok], c2[ok]]
        tails += [u, v]
        heads += [v, u]
    tails, heads = np.concatenate(tails), np.concatenate(heads)
    step = SIDE / sites
    lattice = (np.arange(sites) + 0.5) * step
    sx, sy = np.meshgrid(lattice, lattice)
    site_xy = np.column_stack([sx.ravel(), sy.ravel()])
    tree = cKDTree(xy)
    source, sink = int(tree.query(start)[1]), int(tree.query(goal)[1])
    if rewards == 'uniform':
        alpha = np.ones(len(site_xy))
    else:
        alpha = np.random.default_rng(seed).uniform(0.5, 1.5, len(site_xy))
    for terminal in (source, sink):
        alpha[np.linalg.norm(site_xy - xy[terminal], axis=1) <= radius] = 0.0
    pairs = tree.query_ball_point(site_xy, radius)
    zone = sp.csr_matrix((np.ones(sum(map(len, pairs))),
                          (np.repeat(np.arange(len(site_xy)), [len(p) for p in pairs]),
                           np.concatenate([np.asarray(p, dtype=np.int64) for p in pairs]))),
                         shape=(len(site_xy), len(xy)))
    entered = zone[:, heads] - zone[:, heads].multiply(zone[:, tails])
    capture = sp.diags(alpha) @ entered
    capture.eliminate_zeros()
    return AmbushGame(num_vertices=len(xy), tails=tails, heads=heads, source=source, sink=sink,
                      capture=capture, num_ambushes=num_ambushes, vertex_xy=xy, site_xy=site_xy)
