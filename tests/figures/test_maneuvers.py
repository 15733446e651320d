"""The motion primitives figure of the maneuver lattice."""
from __future__ import annotations

from ambush_planner.figures.maneuvers import save_primitives


def test_primitives_figure_is_written(tmp_path):
    path = tmp_path / 'primitives.png'
    save_primitives(path, n=2)
    assert path.read_bytes()[:4] == b'\x89PNG' and path.stat().st_size > 10_000
