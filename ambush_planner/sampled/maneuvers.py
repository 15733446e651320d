"""Forward motion primitives of a vehicle with a minimum turning radius, on a square lattice.

Headings are the eight multiples of 45 degrees (index ``h``: angle ``h * pi / 4``, counter-
clockwise from +x). On a lattice of step ``s`` every heading has three primitives: one step
straight ahead (``s`` along an axis, ``s sqrt 2`` along a diagonal) and a 45-degree turn to
either side. A turn out of an axis heading is an arc of radius ``rho = n (1 + sqrt 2) s``
followed by a straight of ``(j sqrt 2 - n) s`` along the new heading, ending on the lattice
point ``(n + j, j)`` steps away (``j = ceil(n / sqrt 2)``); a turn out of a diagonal heading is
the same maneuver driven backwards and rotated (a straight, then the arc). The set is closed
under the square's eight symmetries and under reversal, so it treats every direction alike.

Arcs are polylines whose vertices lie on the circle, at most :data:`ARC_STEP` radians apart:
the circle through any three consecutive vertices of an arc has radius ``rho``, and a route
chained from primitives has curvature at most ``1 / rho`` everywhere. Lattice units (steps)
here; :mod:`~ambush_planner.sampled.lattice` scales them to metres.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: Headings of the lattice (multiples of 45 degrees), and the angle between two (rad).
NUM_HEADINGS = 8
HEADING_STEP = 2 * math.pi / NUM_HEADINGS
#: Largest angle (rad) an arc turns between two consecutive polyline vertices.
ARC_STEP = math.pi / 16
#: 1 + sqrt(2): a 45-degree turn of radius ``n * TURN_FACTOR`` steps lands on the lattice.
TURN_FACTOR = 1.0 + math.sqrt(2.0)
#: The four Dubins words with a straight in the middle: (first turn, last turn), +1 = left.
CSC_WORDS = ((1, 1), (-1, -1), (1, -1), (-1, 1))


@dataclass(frozen=True, eq=False)
class Primitive:
    """A maneuver from heading ``start`` at lattice point (0, 0) to heading ``end`` at lattice
    point ``offset`` (columns, rows); ``points`` is the polyline driven (steps, from (0, 0) to
    ``offset``)."""

    start: int
    end: int
    offset: tuple[int, int]
    points: np.ndarray

    @property
    def key(self) -> tuple[int, int, int, int]:
        return self.start, self.end, *self.offset


def heading_vector(heading: int | np.ndarray) -> np.ndarray:
    """Unit vector(s) of heading index ``heading``."""
    angle = np.asarray(heading) * HEADING_STEP
    return np.stack([np.cos(angle), np.sin(angle)], axis=-1)


def arc_points(origin: np.ndarray, direction: np.ndarray, curvature: float,
               length: float) -> np.ndarray:
    """The polyline of a circular arc (straight if ``curvature`` is 0) leaving ``origin`` along
    the unit ``direction`` with signed ``curvature`` (1/units, > 0 turning left) for ``length``
    units, its vertices on the circle at most :data:`ARC_STEP` rad apart."""
    turn = abs(curvature) * length
    count = max(1, math.ceil(turn / ARC_STEP - 1e-9))
    t = np.linspace(0.0, length, count + 1)
    normal = np.array([-direction[1], direction[0]])
    if curvature == 0.0:
        along, across = t, np.zeros_like(t)
    else:
        along = np.sin(curvature * t) / curvature
        across = (1.0 - np.cos(curvature * t)) / curvature
    return origin + along[:, None] * direction + across[:, None] * normal


def turn_steps(turning_radius: float, spacing: float) -> int:
    """``n``: the lattice's turns have radius ``n (1 + sqrt 2)`` steps; the ``n`` that makes
    the step nearest ``spacing`` for ``turning_radius`` (same units), at least 1."""
    return max(1, round(turning_radius / (TURN_FACTOR * spacing)))


def motion_primitives(n: int) -> tuple[Primitive, ...]:
    """The 24 primitives (3 per heading) of turn size ``n`` (radius ``n (1 + sqrt 2)`` steps)."""
    radius = n * TURN_FACTOR
    j = math.ceil(n / math.sqrt(2.0))
    arc = arc_points(np.zeros(2), np.array([1.0, 0.0]), 1.0 / radius, radius * math.pi / 4)
    left = np.vstack([arc, [[n + j, j]]])
    seeds = [Primitive(0, 0, (1, 0), np.array([[0.0, 0.0], [1.0, 0.0]])),
             Primitive(1, 1, (1, 1), np.array([[0.0, 0.0], [1.0, 1.0]])),
             Primitive(0, 1, (n + j, j), left)]
    found: dict[tuple[int, int, int, int], Primitive] = {}
    stack = list(seeds)
    while stack:
        primitive = stack.pop()
        if primitive.key in found:
            continue
        found[primitive.key] = primitive
        stack += [_rotated(primitive), _mirrored(primitive), _reversed(primitive)]
    return tuple(sorted(found.values(), key=lambda p: p.key))


def _rotated(p: Primitive) -> Primitive:
    """``p`` turned by 90 degrees counter-clockwise."""
    dx, dy = p.offset
    return Primitive((p.start + 2) % NUM_HEADINGS, (p.end + 2) % NUM_HEADINGS, (-dy, dx),
                     np.column_stack([-p.points[:, 1], p.points[:, 0]]))


def _mirrored(p: Primitive) -> Primitive:
    """``p`` reflected across the x axis."""
    dx, dy = p.offset
    return Primitive(-p.start % NUM_HEADINGS, -p.end % NUM_HEADINGS, (dx, -dy),
                     p.points * np.array([1.0, -1.0]))


def _reversed(p: Primitive) -> Primitive:
    """``p`` driven the other way (from its end, headings turned around)."""
    dx, dy = p.offset
    half = NUM_HEADINGS // 2
    return Primitive((p.end + half) % NUM_HEADINGS, (p.start + half) % NUM_HEADINGS, (-dx, -dy),
                     p.points[::-1] - p.points[-1])


def tangent_arc(point: np.ndarray, direction: np.ndarray, target: np.ndarray
                ) -> tuple[float, float] | None:
    """The circular arc leaving ``point`` along the unit ``direction`` that reaches ``target``:
    (signed curvature, length), or None when ``target`` is not ahead (the arc would turn by
    90 degrees or more) or coincides with ``point``."""
    d = np.asarray(target, dtype=float) - point
    chord = float(np.hypot(*d))
    ahead = float(direction @ d)
    if chord == 0.0 or ahead <= 0.0:
        return None
    sine = float(direction[0] * d[1] - direction[1] * d[0]) / chord
    half_turn = math.asin(max(-1.0, min(1.0, sine)))
    if abs(half_turn) < 1e-12:
        return 0.0, chord
    curvature = 2.0 * sine / chord
    return curvature, 2.0 * half_turn / curvature


def dubins_paths(start: np.ndarray, heading: float, end: np.ndarray, end_heading: float,
                 radius: float) -> list[tuple[float, np.ndarray]]:
    """The Dubins paths of the words LSL, RSR, LSR and RSL from the pose (``start``,
    ``heading``) to (``end``, ``end_heading``) (headings in rad, counter-clockwise from +x):
    a turn of ``radius``, a straight along the circles' common tangent, a turn of ``radius``.
    Each that exists, as (length, polyline from ``start`` to ``end``); a turn may be up to a
    full circle."""
    p0, p1 = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    u0 = np.array([math.cos(heading), math.sin(heading)])
    u1 = np.array([math.cos(end_heading), math.sin(end_heading)])
    paths = []
    for first, last in CSC_WORDS:
        c0 = p0 + first * radius * np.array([-u0[1], u0[0]])      # the turning circles' centres
        c1 = p1 + last * radius * np.array([-u1[1], u1[0]])
        d = c1 - c0
        distance, bearing = float(np.hypot(*d)), math.atan2(d[1], d[0])
        if first == last:                     # outer tangent, parallel to the centres' line
            straight, direction = distance, bearing
        elif distance >= 2 * radius:          # inner tangent, crossing between the circles
            straight = math.sqrt(distance * distance - 4 * radius * radius)
            direction = bearing + first * math.atan2(2 * radius, straight)
        else:
            continue
        turn0 = (first * (direction - heading)) % (2 * math.pi)
        turn1 = (last * (end_heading - direction)) % (2 * math.pi)
        u = np.array([math.cos(direction), math.sin(direction)])
        arc0 = arc_points(p0, u0, first / radius, turn0 * radius)
        arc1 = arc_points(arc0[-1] + straight * u, u, last / radius, turn1 * radius)
        points = np.vstack([arc0, arc1])
        points = points[np.concatenate([[True], np.hypot(*np.diff(points, axis=0).T)
                                        > 1e-12 * radius])]
        points[-1] = p1
        paths.append((radius * (turn0 + turn1) + straight, points))
    return paths
