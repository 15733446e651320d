"""A map as the sampled game sees it: where BLUE drives, where RED may stand, the terminals.

Built from a :class:`~ambush_planner.polygon.PolygonEnvironment` or an
:class:`~ambush_planner.occupancy.OccupancyGrid`. Metres, map frame.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely
from scipy import ndimage
from shapely.geometry import LineString, Point, Polygon, box

from ..errors import (GoalOccupiedError, GoalOutsideMapError, InvalidMapError,
                      StartOccupiedError, StartOutsideMapError)
from ..free_space import FreeSpace, GridFreeSpace, PolygonFreeSpace
from ..occupancy import OccupancyGrid
from ..polygon import PolygonEnvironment
from .settings import SampledGameSettings

Map = PolygonEnvironment | OccupancyGrid


@dataclass(frozen=True, eq=False)
class World:
    """``space``: where BLUE may drive (obstacles inflated by the vehicle radius).
    ``leg_space``: what the legs from the source/sink segments to the graph are checked
    against (the uninflated free space: the vehicle enters through the segment).
    ``region``: where RED may stand, obstacles included (the boundary polygon or the grid's
    rectangle). ``source``/``sink``: the polygon map's segments (None for grids)."""

    map: Map
    space: FreeSpace
    leg_space: FreeSpace
    region: Polygon
    source: LineString | None
    sink: LineString | None
    frame_id: str

    def locate(self, point: tuple[float, float] | None, role: str) -> np.ndarray | None:
        """``point`` as an array after checking it is on the map and free (role: start|goal)."""
        if point is None:
            return None
        try:
            xy = np.array([float(point[0]), float(point[1])])
        except (TypeError, ValueError, IndexError):
            raise InvalidMapError(f'the {role} must be (x, y) in metres, got {point!r}') from None
        outside, occupied = ((StartOutsideMapError, StartOccupiedError) if role == 'start'
                             else (GoalOutsideMapError, GoalOccupiedError))
        if not np.all(np.isfinite(xy)) or not shapely.intersects_xy(self.region, *xy):
            x0, y0, x1, y1 = self.region.bounds
            raise outside(f'the {role} ({xy[0]:.3f}, {xy[1]:.3f}) lies outside the map '
                          f'([{x0:g}, {x1:g}] x [{y0:g}, {y1:g}] m in frame {self.frame_id!r})')
        if not self.space.contains(xy[None])[0]:
            raise occupied(f'the {role} ({xy[0]:.3f}, {xy[1]:.3f}) lies in an obstacle or within '
                           'the vehicle radius of one')
        return xy

    def nearest_free(self, point: tuple[float, float], tolerance: float,
                     step: float) -> np.ndarray | None:
        """The free point on the map nearest to ``point`` within ``tolerance`` (m), searched on
        a lattice of ``step`` (m) around it (``point`` itself first); None if there is none."""
        xy = np.asarray(point, dtype=float)
        n = int(np.ceil(tolerance / step))
        offsets = np.arange(-n, n + 1) * step
        grid = np.stack(np.meshgrid(offsets, offsets), axis=-1).reshape(-1, 2)
        grid = grid[np.hypot(grid[:, 0], grid[:, 1]) <= tolerance]
        candidates = xy + grid[np.argsort(np.hypot(grid[:, 0], grid[:, 1]), kind='stable')]
        inside = shapely.intersects_xy(self.region, candidates[:, 0], candidates[:, 1])
        candidates = candidates[inside]
        free = self.space.contains(candidates) if len(candidates) else np.zeros(0, bool)
        return candidates[np.argmax(free)] if free.any() else None

    def connected(self, a: np.ndarray, b: np.ndarray) -> bool:
        """Whether free points ``a`` and ``b`` lie in one connected part of the free space."""
        if isinstance(self.space, GridFreeSpace):
            labels, _ = ndimage.label(self.space.free, structure=np.ones((3, 3)))
            cells = [((p - self.space.origin) // self.space.resolution).astype(int) for p in (a, b)]
            return bool(labels[cells[0][1], cells[0][0]] == labels[cells[1][1], cells[1][0]])
        assert isinstance(self.space, PolygonFreeSpace)
        for part in shapely.get_parts(self.space.region):
            if part.covers(Point(a)):
                return bool(part.covers(Point(b)))
        return False


#: Most lattice points :func:`relaxed_goal` examines.
MAX_GOAL_CANDIDATES = 40_000


def relaxed_goal(world: Map, settings: SampledGameSettings, goal: tuple[float, float],
                 tolerance: float) -> tuple[float, float]:
    """``goal`` if it is free, else the nearest free point within ``tolerance`` (m) of it, as
    Nav2's ``GetPlan`` tolerance relaxes an obstructed goal; raises the goal's error (outside
    the map, occupied) when there is none."""
    space = make_world(world, settings)
    try:
        space.locate(goal, 'goal')
        return goal
    except (GoalOutsideMapError, GoalOccupiedError):
        if tolerance <= 0:
            raise
        fine = world.resolution / 2 if isinstance(world, OccupancyGrid) else tolerance / 50
        step = max(fine, 2 * tolerance / np.sqrt(MAX_GOAL_CANDIDATES))
        found = space.nearest_free(goal, tolerance, step)
        if found is None:
            raise
        return float(found[0]), float(found[1])


def make_world(world: Map, settings: SampledGameSettings) -> World:
    """The :class:`World` of a polygon environment or an occupancy grid under ``settings``."""
    if isinstance(world, OccupancyGrid):
        mask = world.free_mask(settings.occupied_threshold, settings.unknown_is_occupied,
                               settings.vehicle_radius)
        space = GridFreeSpace(mask, world.resolution, world.origin[:2])
        return World(map=world, space=space, leg_space=space, region=box(*world.bounds),
                     source=None, sink=None, frame_id=world.frame_id)
    if isinstance(world, PolygonEnvironment):
        space = PolygonFreeSpace.from_environment(world, settings.vehicle_radius)
        legs = PolygonFreeSpace(world.free_space) if settings.vehicle_radius > 0 else space
        return World(map=world, space=space, leg_space=legs, region=world.boundary,
                     source=world.source, sink=world.sink, frame_id='map')
    raise InvalidMapError(f'a map must be a PolygonEnvironment or an OccupancyGrid, got '
                          f'{type(world).__name__}')
