"""Validation of incoming map messages: every check runs before anything large is allocated.

The checks Nav2 added to its map handling after real crashes: NaN/Inf anywhere, a non-unit or
non-planar orientation, an empty frame, a tiny resolution, zero width or height, a cell count
above the cap (checked on the header, before the data is touched), a data length that does not
match. A message that fails raises :class:`~ambush_planner.errors.InvalidMapError` with the
reason; nothing else escapes (the fuzz test in ``tests/ros/test_validation.py`` holds us to it).
"""
from __future__ import annotations

import math

from ambush_planner_msgs.msg import PolygonMap
from geometry_msgs.msg import Pose
from nav_msgs.msg import OccupancyGrid as OccupancyGridMsg

from ..errors import AmbushPlannerError, InvalidMapError
from ..occupancy import OccupancyGrid
from ..polygon import MAX_VERTICES, PolygonEnvironment
from ..runlog import messages

#: Default cap on the cells of an accepted occupancy grid (the ``max_map_cells`` parameter).
DEFAULT_MAX_CELLS = 16_000_000
#: Smallest accepted resolution (m/cell).
MIN_RESOLUTION = 1e-6


def check_frame(frame_id: str, expected: str | None, what: str) -> None:
    if not frame_id:
        raise InvalidMapError(f'{what} has an empty header.frame_id')
    if expected is not None and frame_id != expected:
        raise InvalidMapError(f'{what} is in frame {frame_id!r}, not map_frame {expected!r} '
                              '(no tf in this stack)')


def check_origin(origin: Pose) -> float:
    """The yaw (rad) of a map origin, which must be finite, planar and a unit quaternion."""
    p = origin.position
    if not all(math.isfinite(v) for v in (p.x, p.y, p.z)):
        raise InvalidMapError(f'map origin position is not finite: ({p.x}, {p.y}, {p.z})')
    return messages.yaw(origin.orientation, 'map origin orientation')


def occupancy_grid_from_msg(msg: OccupancyGridMsg, *, map_frame: str | None = None,
                            max_cells: int = DEFAULT_MAX_CELLS,
                            what: str = 'map') -> OccupancyGrid:
    """A validated core grid from a ``nav_msgs/OccupancyGrid``; raises InvalidMapError."""
    check_frame(msg.header.frame_id, map_frame, what)
    info = msg.info
    width, height = int(info.width), int(info.height)
    if width == 0 or height == 0:
        raise InvalidMapError(f'{what} is empty: width {width}, height {height}')
    cells = width * height                      # Python ints: no overflow
    if cells > max_cells:
        raise InvalidMapError(f'{what} has {width} x {height} = {cells} cells, more than the cap '
                              f'of {max_cells}')
    if len(msg.data) != cells:
        raise InvalidMapError(f'{what} data has {len(msg.data)} values, but width x height = '
                              f'{cells}')
    resolution = float(info.resolution)
    if not math.isfinite(resolution) or resolution < MIN_RESOLUTION:
        raise InvalidMapError(f'{what} resolution {resolution!r} m/cell is not finite or below '
                              f'{MIN_RESOLUTION:g}')
    check_origin(info.origin)
    return messages.occupancy_grid(msg)


def polygon_environment_from_msg(msg: PolygonMap, *, map_frame: str | None = None,
                                 max_vertices: int = MAX_VERTICES) -> PolygonEnvironment:
    """A validated core environment from an ``ambush_planner_msgs/PolygonMap``."""
    check_frame(msg.header.frame_id, map_frame, 'polygon_map')
    count = len(msg.boundary.points) + sum(len(h.points) for h in msg.holes)
    if count > max_vertices:
        raise InvalidMapError(f'polygon_map has {count} vertices, more than the cap of '
                              f'{max_vertices}')
    if len(msg.boundary.points) < 3:
        raise InvalidMapError(f'polygon_map boundary has {len(msg.boundary.points)} vertices, '
                              'needs at least 3')
    for i, hole in enumerate(msg.holes):
        if len(hole.points) < 3:
            raise InvalidMapError(f'polygon_map hole {i} has {len(hole.points)} vertices, needs '
                                  'at least 3')
    try:
        return messages.polygon_environment(msg)
    except AmbushPlannerError:
        raise
    except (ValueError, TypeError, ArithmeticError) as exc:   # shapely on degenerate input
        raise InvalidMapError(f'polygon_map is not a valid environment: {exc}') from None
