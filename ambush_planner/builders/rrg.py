"""RRG (Algorithm 2 of the paper, Karaman and Frazzoli), grown from a root.

Each iteration draws a free sample ``x_rand``, steers from its nearest vertex by at most
``step`` (eta) to ``x_new``, and if that segment is free adds ``x_new`` joined to the nearest
vertex and to every vertex within ``min(gamma_RRG (log |V| / |V|)^(1/2), eta)`` by a free
segment. ``gamma_RRG`` is above the bound of Theorem VI.2.

The growth is sequential (each nearest-vertex query sees the vertices added before); the
KD-tree is rebuilt every few hundred vertices, the newest ones are searched by brute force,
and the extra ``Near`` edges, which do not steer the growth, are checked in one batch.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree

from ..errors import InvalidSettingsError
from ..free_space import FreeSpace
from .graph import GAMMA_FACTOR, MAX_VERTICES, RoadGraph, connection_radius, gamma_star


class _GrowingPoints:
    """Nearest and radius queries on a growing point set: a KD-tree plus a brute-force tail."""

    def __init__(self, capacity: int, root: np.ndarray) -> None:
        self.xy = np.empty((capacity, 2))
        self.xy[0] = root
        self.count = 1
        self._tree = cKDTree(self.xy[:1])
        self._indexed = 1

    def add(self, point: np.ndarray) -> int:
        index = self.count
        self.xy[index] = point
        self.count += 1
        if self.count - self._indexed > max(256, int(4 * math.sqrt(self.count))):
            self._tree = cKDTree(self.xy[:self.count])
            self._indexed = self.count
        return index

    def nearest(self, point: np.ndarray) -> int:
        dist, best = self._tree.query(point)
        tail = self.xy[self._indexed:self.count]
        if tail.shape[0]:
            d = np.hypot(*(tail - point).T)
            j = int(np.argmin(d))
            if d[j] < dist:
                return self._indexed + j
        return int(best)

    def within(self, point: np.ndarray, radius: float) -> np.ndarray:
        found = np.asarray(self._tree.query_ball_point(point, radius), dtype=np.int64)
        tail = self.xy[self._indexed:self.count]
        near_tail = np.flatnonzero(np.hypot(*(tail - point).T) <= radius) + self._indexed
        return np.concatenate([found, near_tail])


def rrg_graph(space: FreeSpace, num_samples: int, rng: np.random.Generator, *,
              root: np.ndarray | None, step: float, gamma_factor: float = GAMMA_FACTOR
              ) -> RoadGraph:
    """RRG with ``num_samples`` iterations from ``root`` (vertex 0; default: a free sample)."""
    if num_samples > MAX_VERTICES:
        raise InvalidSettingsError(f'num_samples = {num_samples} exceeds {MAX_VERTICES}')
    if not (step > 0 and math.isfinite(step)):
        raise InvalidSettingsError(f'the RRG step must be a finite length > 0, got {step!r}')
    if gamma_factor <= 1:
        raise InvalidSettingsError(f'gamma_factor must be > 1, got {gamma_factor}')
    samples = space.sample(rng, num_samples)
    if root is None:
        root, samples = samples[0], samples[1:]
    gamma = gamma_factor * gamma_star(space.area)
    points = _GrowingPoints(samples.shape[0] + 1, np.reshape(root, 2))
    tree_edges: list[tuple[int, int]] = []
    near_tails: list[np.ndarray] = []
    near_heads: list[int] = []
    for x_rand in samples:
        nearest = points.nearest(x_rand)
        x_near = points.xy[nearest]
        offset = x_rand - x_near
        distance = math.hypot(offset[0], offset[1])
        x_new = x_rand if distance <= step else x_near + offset * (step / distance)
        if not space.segments_free(x_near[None], x_new[None])[0]:
            continue
        radius = min(connection_radius(gamma, points.count), step)
        near = points.within(x_new, radius)
        new = points.add(x_new)
        tree_edges.append((nearest, new))
        near_tails.append(near)
        near_heads.append(new)
    xy = points.xy[:points.count].copy()
    counts = np.array([n.size for n in near_tails], dtype=np.int64)
    tails = np.concatenate(near_tails) if near_tails else np.zeros(0, dtype=np.int64)
    heads = np.repeat(np.array(near_heads, dtype=np.int64), counts)
    free = space.segments_free(xy[tails], xy[heads])
    edges = np.vstack([np.array(tree_edges, dtype=np.int64).reshape(-1, 2),
                       np.column_stack([tails[free], heads[free]])])
    radius = min(connection_radius(gamma, points.count), step)
    return RoadGraph(xy=xy, edges=edges, spacing=radius, kind='rrg')
