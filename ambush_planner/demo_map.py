"""The shipped demo map: a 60 x 40 m city district with a cash depot and a bank.

``ambush_planner/data/demo_city.{yaml,pgm}`` is the occupancy grid (0.5 m cells, origin at the
south-west corner, map frame, metres); ``demo_city.json`` its sidecar: ``start`` (the depot)
and ``goal`` (the bank) in metres, their names and the ambush radius R (m) of the demo.
"""
from __future__ import annotations

import json
from importlib import resources

from .occupancy import OccupancyGrid


def demo_map() -> tuple[OccupancyGrid, dict]:
    """The shipped demo occupancy grid and its sidecar (start, goal, names, radius)."""
    data = resources.files('ambush_planner') / 'data'
    with resources.as_file(data / 'demo_city.yaml') as yaml_path:
        grid = OccupancyGrid.from_yaml(yaml_path)
    return grid, json.loads((data / 'demo_city.json').read_text())
