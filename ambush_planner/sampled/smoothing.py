"""Routes a van can drive: shortcut and chamfer each route inside the free space, never letting
it enter an ambush zone of the game more often than the route it replaces.

Why the promise holds for the smoothed routes: the LP's load of site ``s`` is the sum over
BLUE's routes of the route's probability times the number of times it *enters* the zone of
``s`` (the capture rule on its segments: a segment within the reach of ``s`` whose tail is
outside it, or with the ``nodes`` rule a segment ending inside whose tail is outside), times
``alpha_s``; the segment rule also counts what a vehicle driving the route meets, so it is
checked under either rule. A replacement that enters no zone more often than the part it
replaces lowers or keeps every load, so the LP's optimum still bounds what RED gets on the
game's sites — and, for robust plans (zones grown by the site lattice's covering radius), what
an ambush anywhere gets. The guarantee is computed again on the smoothed routes by the
exposure evaluator, which knows nothing of the smoothing; the planner
(:func:`~ambush_planner.sampled.planner.prefer_lower_guarantee`) hands out the smoothed routes
only if their guarantee is no higher than the graph routes'.

Two passes, on each route's polyline (metres, map frame), ends kept:

1. *shortcuts*: from each kept point, the farthest later point (within :data:`WINDOW`) whose
   straight segment is free and passes the zone check replaces the points between;
2. *chamfers*: a corner whose heading turns by more than :data:`MAX_TURN_DEG` is cut by a
   segment between its legs (at :data:`CHAMFER_FRACTIONS` of the shorter leg), which halves
   the turn; repeated so that a U-turn becomes four moderate turns. Asked to (``swing``), a
   corner that cannot be cut (an obstacle fills it) is swung wide instead: its legs extended
   past it and joined.

The continuous game's separated routes are smoothed the same way under a
:class:`SeparationCheck` (no new segment within 2R of another route) instead of the zones,
and routes between poses under an :class:`AreaCheck` (no new segment in another route's
reach).
"""
from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import numpy as np
import shapely
from scipy.spatial import cKDTree

from ..geometry import points_within, segments_near_points, without_repeats
from .capture import TIE_TOLERANCE

#: A turn of more than this (degrees of heading change; an angle under 100 degrees between
#: consecutive segments) is chamfered.
MAX_TURN_DEG = 80.0
#: Shortcuts reach at most this many points ahead (longer ones come from a second pass).
WINDOW = 48
#: Free shortcuts zone-checked at once, the farthest first (the farthest allowed one wins).
ZONE_BATCH = 8
#: Passes of each kind.
SHORTCUT_PASSES, CHAMFER_PASSES = 2, 4
#: Chamfer set-backs tried, as fractions of the shorter leg, the largest first.
CHAMFER_FRACTIONS = (0.45, 0.3, 0.2, 0.12, 0.06)


class ZoneCheck:
    """Counts how often a polyline enters the reach zones of the game's sites.

    ``radius``: the LP's reach (m; robust plans included); ``rule``: the game's capture rule,
    ``'segment'`` or ``'nodes'`` (:func:`~ambush_planner.sampled.capture.capture_matrix`).
    Entries are counted by the segment rule always (what a vehicle driving the route meets)
    and by the game's rule too when it is ``'nodes'`` (the LP's loads); a replacement must
    pass both.
    """

    #: A replacement may enter a zone as often as the part it replaces (see :class:`AreaCheck`).
    strict = False

    def __init__(self, sites: np.ndarray, radius: float, rule: str = 'segment') -> None:
        self._sites = np.asarray(sites, dtype=float).reshape(-1, 2)
        self._radius = radius * (1 + TIE_TOLERANCE)
        self._rules = ('segment',) if rule == 'segment' else ('segment', rule)
        self._tree = cKDTree(self._sites) if self._sites.shape[0] else None

    @property
    def num_codes(self) -> int:
        """How many distinct ``(rule, site)`` codes :meth:`entries` can return."""
        return len(self._rules) * self._sites.shape[0]

    def entries(self, tails: np.ndarray, heads: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The pairs ``(segment i, code c)`` where segment ``tails[i] -> heads[i]`` enters the
        zone of site ``c % num_sites`` by rule ``c // num_sites`` (its tail outside)."""
        segs, codes = [np.zeros(0, dtype=np.int64)], [np.zeros(0, dtype=np.int64)]
        if self._tree is None or tails.shape[0] == 0:
            return segs[0], codes[0]
        for index, rule in enumerate(self._rules):
            if rule == 'nodes':
                seg, site = points_within(heads, self._sites, self._radius, self._tree)
            else:
                seg, site = segments_near_points(tails, heads, self._sites, self._radius,
                                                 self._tree)
            inside = np.linalg.norm(tails[seg] - self._sites[site], axis=1) <= self._radius
            segs.append(seg[~inside])
            codes.append(site[~inside] + index * self._sites.shape[0])
        return np.concatenate(segs), np.concatenate(codes)

    def no_more_entries(self, old: np.ndarray, new: np.ndarray) -> bool:
        """Whether polyline ``new`` enters no zone more often than ``old`` (same end points)."""
        counts = [np.bincount(self.entries(line[:-1], line[1:])[1], minlength=self.num_codes)
                  for line in (old, new)]
        return bool(np.all(counts[1] <= counts[0]))


class _OneZone:
    """A check with one zone (code 0): a replacement may enter it no more often than the old
    line did."""

    num_codes = 1
    strict = False

    def entries(self, tails: np.ndarray, heads: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        raise NotImplementedError

    def no_more_entries(self, old: np.ndarray, new: np.ndarray) -> bool:
        """Whether polyline ``new`` enters the zone no more often (by segment) than ``old``."""
        return bool(self.entries(new[:-1], new[1:])[0].size
                    <= self.entries(old[:-1], old[1:])[0].size)


class SeparationCheck(_OneZone):
    """What smoothing one of BLUE's separated routes must keep: every segment farther than
    ``separation`` (m) from the ``others`` (polylines, m). The same interface as
    :class:`ZoneCheck`, with one zone: within ``separation`` of another route; a route that is
    separated enters it nowhere, so a replacement may not enter it either."""

    num_codes = 1

    def __init__(self, others: Sequence[np.ndarray], separation: float) -> None:
        self._others = shapely.multilinestrings(
            [shapely.linestrings(np.asarray(o, dtype=float)) for o in others]) if others else None
        if self._others is not None:
            shapely.prepare(self._others)
        self._separation = separation

    def entries(self, tails: np.ndarray, heads: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The segments ``tails[i] -> heads[i]`` within the separation of another route, code 0."""
        if self._others is None or tails.shape[0] == 0:
            return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
        segments = shapely.linestrings(np.stack([tails, heads], axis=1))
        near = np.flatnonzero(shapely.dwithin(segments, self._others, self._separation))
        return near.astype(np.int64), np.zeros(near.size, dtype=np.int64)


class AreaCheck(_OneZone):
    """What smoothing one of BLUE's routes between poses must keep: every new segment outside
    ``area`` (the other routes' reaches, :func:`~ambush_planner.continuous.point_routes.reach`).
    The same interface as :class:`ZoneCheck`, with one zone, ``area``, and ``strict``: no new
    segment may enter it, even where the old ones did (a route may touch another's reach as
    drawn, which is a little larger than the true one; a replacement must not go deeper)."""

    strict = True

    def __init__(self, area: shapely.Geometry) -> None:
        self._area = area
        shapely.prepare(self._area)

    def entries(self, tails: np.ndarray, heads: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The segments ``tails[i] -> heads[i]`` meeting the area, code 0."""
        if tails.shape[0] == 0 or self._area.is_empty:
            return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
        segments = shapely.linestrings(np.stack([tails, heads], axis=1))
        near = np.flatnonzero(shapely.intersects(self._area, segments))
        return near.astype(np.int64), np.zeros(near.size, dtype=np.int64)

    def no_more_entries(self, old: np.ndarray, new: np.ndarray) -> bool:
        """Whether polyline ``new`` stays outside the area."""
        return self.entries(new[:-1], new[1:])[0].size == 0


#: What a smoothed route must keep: the game's zones, or the other routes' separation or reach.
Zones = ZoneCheck | SeparationCheck | AreaCheck


class Space(Protocol):
    """Where a smoothed route may run (a :class:`~ambush_planner.free_space.FreeSpace` is one)."""

    def segments_free(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Whether each segment ``a[i] -> b[i]`` (m) lies where the route may run."""


def smooth_route(points: np.ndarray, space: Space, zones: Zones,
                 swing: bool = False) -> np.ndarray:
    """``points`` (``(N, 2)``, m) shortcut and chamfered (see the module docstring);
    ``swing``: a sharp corner that cannot be cut is rounded from outside instead (the legs
    extended past it by :data:`CHAMFER_FRACTIONS` of the shorter one and joined), which
    lengthens the route: for routes without a length budget."""
    line = without_repeats(np.asarray(points, dtype=float))
    for _ in range(SHORTCUT_PASSES):
        shorter = _shortcut(line, space, zones)
        if shorter.shape[0] == line.shape[0]:
            break
        line = shorter
    for _ in range(CHAMFER_PASSES):
        cut = _chamfer(line, space, zones, swing)
        if cut is None:
            break
        line = cut
    return line


def turn_angles(points: np.ndarray) -> np.ndarray:
    """The heading change (degrees, 0 = straight on) at each interior point of a polyline."""
    d = np.diff(without_repeats(np.asarray(points, dtype=float)), axis=0)
    if d.shape[0] < 2:
        return np.zeros(0)
    cross = d[:-1, 0] * d[1:, 1] - d[:-1, 1] * d[1:, 0]
    dot = np.einsum('ij,ij->i', d[:-1], d[1:])
    return np.degrees(np.abs(np.arctan2(cross, dot)))


def _shortcut(line: np.ndarray, space: Space, zones: Zones) -> np.ndarray:
    """One greedy pass: from each kept point, jump to the farthest allowed point ahead."""
    n = line.shape[0]
    if n < 3:
        return line
    own = _EntryIndex(line, zones)
    kept, i = [0], 0
    while i < n - 1:
        ahead = np.arange(i + 2, min(n, i + 1 + WINDOW))
        free = ahead[space.segments_free(np.repeat(line[i:i + 1], ahead.size, axis=0),
                                         line[ahead])]
        jump = i + 1
        for stop in range(free.size, 0, -ZONE_BATCH):   # the farthest free points first
            batch = free[max(stop - ZONE_BATCH, 0):stop]
            allowed = batch[own.no_more_entries(i, batch)]
            if allowed.size:
                jump = int(allowed.max())
                break
        i = jump
        kept.append(i)
    return line[kept]


class _EntryIndex:
    """The zone entries of a polyline's segments, to compare a jump ``i -> j`` with the
    segments ``i .. j-1`` it replaces."""

    def __init__(self, line: np.ndarray, zones: Zones) -> None:
        self._line, self._zones = line, zones
        seg, code = zones.entries(line[:-1], line[1:])
        self._width = np.int64(line.shape[0] + 1)
        self._keys = np.sort(code * self._width + seg)

    def no_more_entries(self, i: int, ends: np.ndarray) -> np.ndarray:
        """For each ``j`` in ``ends``: whether the segment ``i -> j`` enters no zone that the
        segments ``i .. j-1`` do not enter (a single segment enters a zone at most once)."""
        ok = np.ones(ends.size, dtype=bool)
        if ends.size == 0:
            return ok
        tails = np.repeat(self._line[i:i + 1], ends.size, axis=0)
        jump, code = self._zones.entries(tails, self._line[ends])
        if self._zones.strict:
            ok[jump] = False
            return ok
        before = (np.searchsorted(self._keys, code * self._width + ends[jump])
                  - np.searchsorted(self._keys, code * self._width + i))
        ok[jump[before < 1]] = False
        return ok


def _chamfer(line: np.ndarray, space: Space, zones: Zones,
             swing: bool = False) -> np.ndarray | None:
    """``line`` with its sharp corners cut (or swung, ``swing``) where allowed, or None if
    none could be."""
    sharp = np.flatnonzero(turn_angles(line) > MAX_TURN_DEG) + 1
    if sharp.size == 0:
        return None
    out, last, changed = [line[0]], 0, False
    for k in sharp:
        if k - 1 < last:                        # the previous cut used this corner's leg
            continue
        cut = _cut_corner(line[k - 1], line[k], line[k + 1], space, zones)
        if cut is None and swing:
            cut = _cut_corner(line[k - 1], line[k], line[k + 1], space, zones, swing=True)
        out.extend(line[last + 1:k])
        if cut is None:
            out.append(line[k])
        else:
            out.extend(cut)
            changed = True
        last = k
    out.extend(line[last + 1:])
    return without_repeats(np.array(out)) if changed else None


def _cut_corner(a: np.ndarray, corner: np.ndarray, b: np.ndarray, space: Space,
                zones: Zones, swing: bool = False) -> list[np.ndarray] | None:
    """Two points on the legs of ``a -> corner -> b`` whose segment replaces the corner; with
    ``swing``, on the legs extended past the corner (the turn split in two around its
    outside)."""
    u, v = a - corner, b - corner
    shorter = min(float(np.linalg.norm(u)), float(np.linalg.norm(v)))
    if shorter <= 0:
        return None
    u, v = u / np.linalg.norm(u), v / np.linalg.norm(v)
    if swing:
        u, v = -u, -v
    for fraction in CHAMFER_FRACTIONS:
        p, q = corner + fraction * shorter * u, corner + fraction * shorter * v
        # A cut lies on the legs, a swing leaves them: then all three segments are checked.
        tails, heads = (np.array([a, p, q]), np.array([p, q, b])) if swing else (p[None], q[None])
        if not space.segments_free(tails, heads).all():
            continue
        if zones.no_more_entries(np.array([a, corner, b]), np.array([a, p, q, b])):
            return [p, q]
    return None
