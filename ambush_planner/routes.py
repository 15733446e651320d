"""From BLUE's probability flow to routes: flow decomposition and drawing a realized path.

A *route* is BLUE's mixed strategy (a distribution over paths); a *path* is one realization.
Decomposition removes the flow's cycles (they only add load), so the routes' edge marginals are
the cycle-free part of the flow, and their probabilities sum to 1.
"""
from __future__ import annotations

import secrets
from dataclasses import dataclass

import numpy as np

#: Arc flows at or below this are treated as zero (HiGHS's solutions carry ~1e-12 noise).
FLOW_TOLERANCE = 1e-10


@dataclass(frozen=True, eq=False)
class Route:
    """One source-sink path of the distribution: its vertices, its arcs, its probability."""

    vertices: np.ndarray
    arcs: np.ndarray
    probability: float


def sample_index(probabilities: np.ndarray, rng: np.random.Generator | None = None) -> int:
    """Index of a route drawn with ``probabilities`` (one per route, summing to ~1).

    ``rng=None`` draws from OS entropy (deployment); pass a seeded Generator in tests and replay.
    """
    if len(probabilities) == 0:
        raise ValueError('cannot sample from an empty route distribution')
    if rng is None:
        rng = np.random.default_rng(secrets.randbits(128))
    cumulative = np.cumsum(probabilities)
    index = int(np.searchsorted(cumulative / cumulative[-1], rng.random(), side='right'))
    return min(index, len(probabilities) - 1)


@dataclass(frozen=True, eq=False)
class RouteDistribution:
    """BLUE's mixed strategy as weighted paths, most probable first; probabilities sum to 1."""

    routes: tuple[Route, ...]

    def __len__(self) -> int:
        return len(self.routes)

    def __iter__(self):
        return iter(self.routes)

    def __getitem__(self, index: int) -> Route:
        return self.routes[index]

    @property
    def probabilities(self) -> np.ndarray:
        return np.array([r.probability for r in self.routes])

    def arc_marginals(self, num_arcs: int) -> np.ndarray:
        """Probability that the realized path uses each arc (the cycle-free flow)."""
        flow = np.zeros(num_arcs)
        for route in self.routes:
            np.add.at(flow, route.arcs, route.probability)
        return flow

    def sample_index(self, rng: np.random.Generator | None = None) -> int:
        """Index of a route drawn with its probability (see :func:`sample_index`)."""
        return sample_index(self.probabilities, rng)

    def sample(self, rng: np.random.Generator | None = None) -> Route:
        """A realized path drawn with its probability (see :meth:`sample_index`)."""
        return self.routes[self.sample_index(rng)]


class _ResidualFlow:
    """The flow still to decompose, with each vertex's outgoing arcs (flow below ``tolerance``
    counts as zero)."""

    def __init__(self, num_vertices: int, tails: np.ndarray, heads: np.ndarray,
                 flow: np.ndarray, tolerance: float) -> None:
        self.f = np.where(np.asarray(flow, dtype=float) > tolerance, flow, 0.0).astype(float)
        self.heads, self.tolerance = heads, tolerance
        order = np.argsort(tails, kind='stable')
        starts = np.searchsorted(tails[order], np.arange(num_vertices + 1))
        self.out_arcs = [order[starts[v]:starts[v + 1]] for v in range(num_vertices)]

    def best_out(self, v: int) -> int:
        """The arc out of ``v`` carrying the most flow, or -1 if none carries any."""
        arcs = self.out_arcs[v]
        if arcs.size == 0:
            return -1
        best = arcs[int(np.argmax(self.f[arcs]))]
        return int(best) if self.f[best] > self.tolerance else -1

    def subtract(self, arcs: list[int]) -> float:
        """Take the bottleneck of ``arcs`` off each of them; returns it."""
        f = self.f
        amount = float(f[arcs].min())
        f[arcs] -= amount
        f[arcs] = np.where(f[arcs] > self.tolerance, f[arcs], 0.0)
        return amount

    def walk(self, source: int, sink: int) -> list[int]:
        """Arcs of a path from ``source`` to ``sink`` along the largest flow, cancelling the
        cycles met on the way and dropping dead-end residue; empty if the sink is not reached."""
        vertices, arcs, position = [source], [], {source: 0}
        while vertices[-1] != sink:
            arc = self.best_out(vertices[-1])
            if arc < 0:                       # dead end: drop the residue that led here
                if not arcs:
                    return []
                self.f[arcs[-1]] = 0.0
                del position[vertices.pop()]
                arcs.pop()
                continue
            head = int(self.heads[arc])
            if head in position:              # a cycle: cancel it and walk on from its start
                start = position[head]
                self.subtract(arcs[start:] + [arc])
                for v in vertices[start + 1:]:
                    del position[v]
                del vertices[start + 1:], arcs[start:]
                continue
            position[head] = len(vertices)
            vertices.append(head)
            arcs.append(arc)
        return arcs


def decompose_flow(num_vertices: int, tails: np.ndarray, heads: np.ndarray,
                   source: int, sink: int, flow: np.ndarray,
                   tolerance: float = FLOW_TOLERANCE) -> RouteDistribution:
    """Decompose a unit source-sink flow into weighted simple paths, cancelling its cycles.

    Walks from the source along the largest remaining flow; a cycle met on the way is cancelled,
    a path reaching the sink is peeled off with its bottleneck. Flow residue that cannot reach the
    sink (solver noise below ``tolerance`` scale) is dropped, and probabilities are renormalised.
    """
    residual = _ResidualFlow(num_vertices, tails, heads, flow, tolerance)
    found: dict[tuple[int, ...], float] = {}
    while residual.best_out(source) >= 0:
        arcs = residual.walk(source, sink)
        if arcs:
            key = tuple(arcs)
            found[key] = found.get(key, 0.0) + residual.subtract(arcs)
    total = sum(found.values())
    if total <= 0:
        return RouteDistribution(())
    routes = [Route(vertices=np.concatenate([[source], heads[list(key)]]).astype(np.int64),
                    arcs=np.array(key, dtype=np.int64), probability=amount / total)
              for key, amount in found.items()]
    routes.sort(key=lambda r: (-r.probability, tuple(r.vertices)))
    return RouteDistribution(tuple(routes))


def with_point_count(points: np.ndarray, count: int) -> np.ndarray:
    """The polyline ``points`` (N x 2) with points added on its segments until it has ``count``
    (the same curve: added points are equally spaced inside the longest segments, more in
    longer ones); unchanged when it already has ``count`` or more. Deterministic."""
    points = np.asarray(points, dtype=float)
    extra = count - len(points)
    if extra <= 0 or len(points) < 2:
        return points
    lengths = np.hypot(*np.diff(points, axis=0).T)
    share = lengths / lengths.sum() * extra if lengths.sum() > 0 else \
        np.eye(len(lengths))[0] * extra
    added = np.floor(share).astype(int)
    remainder = extra - int(added.sum())
    added[np.argsort(-(share - added), kind='stable')[:remainder]] += 1
    pieces = []
    for a, b, n in zip(points[:-1], points[1:], added):
        t = np.arange(n + 1)[:, None] / (n + 1)
        pieces.append(a + t * (b - a))
    pieces.append(points[-1:])
    return np.concatenate(pieces)


def equal_point_counts(polylines: list[np.ndarray],
                       spacing: float | None = None) -> list[np.ndarray]:
    """Every polyline with as many points as the longest (see :func:`with_point_count`): the
    realized paths of one plan then serialize to the same size, so their size on the wire
    does not tell which route was drawn. With ``spacing`` (m), at least as many as the longest
    polyline needs for points about ``spacing`` apart (a controller follows dense paths)."""
    count = max((len(p) for p in polylines), default=0)
    if spacing is not None and spacing > 0 and polylines:
        longest = max(float(np.hypot(*np.diff(p, axis=0).T).sum()) if len(p) > 1 else 0.0
                      for p in polylines)
        count = max(count, int(np.ceil(longest / spacing)) + 1)
    return [with_point_count(p, count) for p in polylines]
