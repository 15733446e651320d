"""How long the node takes to validate the largest maps it accepts, against reading them.

Builds, at the node's caps, a polygon map of 33,124 triangular holes (99,375 vertices, under
``MAX_VERTICES``) and a 4,000 x 4,000-cell occupancy grid (16M cells, ``max_map_cells``), and
times, in one run, the ROS message -> core map conversion with every validation check
(``ambush_planner.ros.validation``) against a reference that reads the same message's numbers
into numpy without checking anything. Run: ``.venv/bin/python benchmarks/bench_validation.py``.
"""
from __future__ import annotations

import array
import time

import numpy as np
from ambush_planner_msgs.msg import PolygonMap
from geometry_msgs.msg import Point, Point32, Polygon
from nav_msgs.msg import OccupancyGrid as OccupancyGridMsg

from ambush_planner.ros.validation import occupancy_grid_from_msg, polygon_environment_from_msg

HOLES_PER_SIDE = 182               # 182^2 = 33,124 triangles of 3 vertices
GRID_CELLS = 4000                  # 4,000^2 = 16M cells


def polygon_map() -> PolygonMap:
    side = float(HOLES_PER_SIDE)
    msg = PolygonMap()
    msg.header.frame_id = 'map'
    msg.boundary = _polygon([(0, 0), (side, 0), (side, side), (0, side)])
    msg.holes = [_polygon([(i + 0.3, j + 0.3), (i + 0.7, j + 0.3), (i + 0.7, j + 0.7)])
                 for i in range(HOLES_PER_SIDE) for j in range(HOLES_PER_SIDE)]
    msg.source_a, msg.source_b = Point(x=0.0, y=0.1), Point(x=0.0, y=side - 0.1)
    msg.sink_a, msg.sink_b = Point(x=side, y=0.1), Point(x=side, y=side - 0.1)
    return msg


def _polygon(points) -> Polygon:
    return Polygon(points=[Point32(x=float(x), y=float(y), z=0.0) for x, y in points])


def grid_map() -> OccupancyGridMsg:
    msg = OccupancyGridMsg()
    msg.header.frame_id = 'map'
    msg.info.width = msg.info.height = GRID_CELLS
    msg.info.resolution = 0.5
    msg.info.origin.orientation.w = 1.0
    data = np.zeros(GRID_CELLS * GRID_CELLS, dtype=np.int8)
    data[::7] = 100
    msg.data = array.array('b', data.tobytes())
    return msg


def read_polygon(msg: PolygonMap) -> int:
    """The reference: every vertex of the message into one numpy array."""
    rings = [msg.boundary, *msg.holes]
    return np.array([(p.x, p.y) for ring in rings for p in ring.points]).size


def read_grid(msg: OccupancyGridMsg) -> int:
    return np.frombuffer(msg.data, dtype=np.int8).copy().size


def timed(function, *args, **kwargs) -> float:
    started = time.perf_counter()
    function(*args, **kwargs)
    return time.perf_counter() - started


def main() -> None:
    print('map                                  validate (s)  read (s)  ratio')
    polygon = polygon_map()
    check = timed(polygon_environment_from_msg, polygon, map_frame='map')
    read = timed(read_polygon, polygon)
    print(f'polygon map, {len(polygon.holes):,} holes{"":12} {check:10.3f}  {read:8.3f}  '
          f'{check / read:5.1f}')
    grid = grid_map()
    check = timed(occupancy_grid_from_msg, grid, map_frame='map')
    read = timed(read_grid, grid)
    print(f'occupancy grid, {GRID_CELLS} x {GRID_CELLS} cells{"":6} {check:10.3f}  {read:8.3f}  '
          f'{check / read:5.1f}')


if __name__ == '__main__':
    main()
