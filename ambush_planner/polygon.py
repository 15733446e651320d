"""Polygonal environments (Section III): a boundary polygon with holes, a source and a sink segment.

Coordinates are metres in the map frame. Free space is the boundary polygon minus the holes.
The source and the sink are segments lying on the boundary; BLUE crosses from source to sink.
*Top* and *Bottom* (Definition III.2) are the two boundary chains between them: Top runs
counter-clockwise from the sink to the source, Bottom clockwise (with the source on the left
and the sink on the right, Top is the upper chain).

JSON format (every CLI command taking a polygon map)::

    {"boundary": [[x, y], ...], "holes": [[[x, y], ...], ...],
     "source": [[x, y], [x, y]], "sink": [[x, y], [x, y]]}
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np
import shapely
from shapely.geometry import LineString, MultiLineString, Point, Polygon
from shapely.geometry.polygon import orient
from shapely.ops import linemerge, substring

from .checks import read_json
from .errors import InvalidMapError

#: Distance (metres) within which a source/sink segment counts as lying on the boundary.
ON_BOUNDARY_TOLERANCE = 1e-6
#: Largest number of vertices accepted in one environment (boundary and holes together).
MAX_VERTICES = 100_000


@dataclass(frozen=True, eq=False)
class PolygonEnvironment:
    """A validated polygonal environment; build it with :meth:`from_dict` or the constructor."""

    boundary: Polygon                 # exterior only, counter-clockwise
    holes: tuple[Polygon, ...]        # each counter-clockwise, inside the boundary, disjoint
    source: LineString                # a segment (or a polyline) along the boundary
    sink: LineString                  # the same, disjoint from the source

    def __post_init__(self) -> None:
        object.__setattr__(self, 'boundary', orient(Polygon(self.boundary.exterior), 1.0))
        holes = shapely.polygons(shapely.get_exterior_ring(np.array(self.holes, dtype=object)))
        object.__setattr__(self, 'holes', tuple(shapely.orient_polygons(holes)))
        _validate(self)

    # --- construction and file format -------------------------------------------------------
    @classmethod
    def from_dict(cls, data: Any) -> PolygonEnvironment:
        """From the JSON document (see the module docstring); raises InvalidMapError."""
        if not isinstance(data, dict):
            raise InvalidMapError('a polygon environment is a JSON object with "boundary", '
                                  '"holes", "source" and "sink"')
        missing = [key for key in ('boundary', 'source', 'sink') if key not in data]
        if missing:
            raise InvalidMapError(f'polygon environment lacks {", ".join(missing)}')
        boundary = _ring(data['boundary'], 'boundary')
        holes = data.get('holes', [])
        if not isinstance(holes, list):
            raise InvalidMapError('"holes" must be a list of polygons')
        if len(data['boundary']) + sum(len(h) if isinstance(h, list) else 0 for h in holes) > MAX_VERTICES:
            raise InvalidMapError(f'polygon environment has more than {MAX_VERTICES} vertices')
        return cls(boundary=boundary,
                   holes=_holes(holes),
                   source=_segment(data['source'], 'source'),
                   sink=_segment(data['sink'], 'sink'))

    def to_dict(self) -> dict:
        def ring(p: Polygon) -> list:
            return [list(c) for c in p.exterior.coords[:-1]]
        return {'boundary': ring(self.boundary), 'holes': [ring(h) for h in self.holes],
                'source': [list(c) for c in self.source.coords],
                'sink': [list(c) for c in self.sink.coords]}

    @classmethod
    def from_json(cls, path: str | Path) -> PolygonEnvironment:
        return cls.from_dict(read_json(path, InvalidMapError))

    def to_json(self, path: str | Path) -> None:
        Path(path).write_text(json.dumps(self.to_dict(), indent=1) + '\n')

    # --- derived geometry -------------------------------------------------------------------
    @cached_property
    def free_space(self) -> Polygon:
        """The region BLUE may drive in: boundary minus holes (a Polygon or MultiPolygon)."""
        return shapely.difference(self.boundary, shapely.union_all(self.holes)) if self.holes \
            else self.boundary

    @cached_property
    def top(self) -> LineString:
        """Boundary chain counter-clockwise from the sink to the source (Definition III.2)."""
        return self._chain(self._interval(self.sink)[1], self._interval(self.source)[0])

    @cached_property
    def bottom(self) -> LineString:
        """Boundary chain clockwise from the sink to the source (stored source -> sink, CCW)."""
        return self._chain(self._interval(self.source)[1], self._interval(self.sink)[0])

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(min_x, min_y, max_x, max_y) of the boundary."""
        return self.boundary.bounds

    def boundary_piece(self, segment: LineString) -> LineString:
        """The part of the boundary ring covered by ``segment`` (the source or the sink), in the
        ring's own coordinates (the segment may lie slightly off the ring)."""
        return self._chain(*self._interval(segment))

    def _ring_line(self) -> LineString:
        return LineString(self.boundary.exterior.coords)

    def _interval(self, segment: LineString) -> tuple[float, float]:
        """Arc-length interval ``(start, end)`` the segment covers on the CCW ring (a polyline
        along the ring: between its ends, the shorter way round)."""
        ring = self._ring_line()
        a, b = (ring.project(Point(c)) for c in (segment.coords[0], segment.coords[-1]))
        length = ring.length
        if (b - a) % length > (a - b) % length:   # traversed CCW the segment runs b -> a
            a, b = b, a
        return a, b

    def _chain(self, start: float, end: float) -> LineString:
        """The part of the CCW ring from arc length ``start`` to ``end`` (wrapping past 0)."""
        ring = self._ring_line()
        if end >= start:
            return substring(ring, start, end)
        parts = [substring(ring, start, ring.length), substring(ring, 0.0, end)]
        merged = linemerge(MultiLineString([p for p in parts if p.length > 0]))
        return merged if isinstance(merged, LineString) else LineString(
            list(parts[0].coords) + list(parts[1].coords)[1:])


def _ring(points: Any, name: str) -> Polygon:
    if not isinstance(points, list) or len(points) < 3:
        raise InvalidMapError(f'{name} needs at least 3 vertices [[x, y], ...]')
    coords = [_point(p, f'{name} vertex {i}') for i, p in enumerate(points)]
    polygon = Polygon(coords)
    if not polygon.is_valid or polygon.area <= 0:
        reason = shapely.is_valid_reason(polygon)
        raise InvalidMapError(f'{name} is not a simple polygon ({reason})')
    return polygon


def _holes(rings: list) -> tuple[Polygon, ...]:
    """Every hole at once (vectorised); on a defect, the message of :func:`_ring` for it."""
    if not rings:
        return ()
    coords: list = []
    for i, points in enumerate(rings):
        if not isinstance(points, list) or len(points) < 3:
            _ring(points, f'hole {i}')                      # raises with the reason
        coords.extend(points)
    try:
        xy = np.array(coords, dtype=float)
        valid = xy.ndim == 2 and xy.shape[1] == 2 and bool(np.isfinite(xy).all())
    except (TypeError, ValueError):
        valid = False
    if valid:
        counts = [len(points) for points in rings]
        polygons = shapely.polygons(shapely.linearrings(xy, indices=np.repeat(
            np.arange(len(rings)), counts)))
        valid = bool((shapely.is_valid(polygons) & (shapely.area(polygons) > 0)).all())
    if not valid:
        return tuple(_ring(points, f'hole {i}') for i, points in enumerate(rings))
    return tuple(polygons)


def _segment(points: Any, name: str) -> LineString:
    if not isinstance(points, list) or len(points) != 2:
        raise InvalidMapError(f'{name} must be a segment [[x, y], [x, y]]')
    a, b = (_point(p, f'{name} end {i}') for i, p in enumerate(points))
    if a == b:
        raise InvalidMapError(f'{name} segment has zero length')
    return LineString([a, b])


def _point(p: Any, name: str) -> tuple[float, float]:
    if not isinstance(p, (list, tuple)) or len(p) != 2:
        raise InvalidMapError(f'{name} must be [x, y], got {p!r}')
    try:
        x, y = float(p[0]), float(p[1])
    except (TypeError, ValueError):
        raise InvalidMapError(f'{name} must be two numbers, got {p!r}') from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise InvalidMapError(f'{name} is not finite: {p!r}')
    return x, y


def _validate(env: PolygonEnvironment) -> None:
    """Every check at once over all holes (vectorised, a spatial index for the pairs): a map of
    tens of thousands of holes validates in well under a second."""
    rings = np.array([env.boundary, *env.holes], dtype=object)
    bad = ~shapely.is_valid(rings) | (shapely.area(rings) <= 0)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        name = 'boundary' if i == 0 else f'hole {i - 1}'
        raise InvalidMapError(f'{name} is not a simple polygon ({shapely.is_valid_reason(rings[i])})')
    holes = rings[1:]
    outside = ~shapely.contains(env.boundary, holes)
    if outside.any():
        raise InvalidMapError(f'hole {int(np.flatnonzero(outside)[0])} is not inside the boundary')
    if holes.size > 1:
        pairs = shapely.STRtree(holes).query(holes, predicate='intersects')
        pairs = pairs[:, pairs[0] < pairs[1]]
        if pairs.size:
            j, i = (int(v) for v in pairs[:, np.lexsort((pairs[0], pairs[1]))[0]])
            raise InvalidMapError(f'holes {j} and {i} intersect')
    ring = env._ring_line()
    near_ring = ring.buffer(ON_BOUNDARY_TOLERANCE)
    for name, seg in (('source', env.source), ('sink', env.sink)):
        if not near_ring.contains(seg):
            raise InvalidMapError(f'the {name} segment does not lie on the boundary')
        touching = np.flatnonzero(shapely.distance(holes, seg) <= ON_BOUNDARY_TOLERANCE) \
            if holes.size else []
        if len(touching):
            raise InvalidMapError(f'the {name} segment touches hole {int(touching[0])}')
    if env.source.distance(env.sink) <= ON_BOUNDARY_TOLERANCE:
        raise InvalidMapError('the source and sink segments must be disjoint')
