import numpy as np

from ambush_planner.demo_map import demo_map


def test_shipped_demo_city_reads_and_has_free_depot_and_bank():
    grid, meta = demo_map()
    assert (grid.width, grid.height, grid.resolution) == (120, 80, 0.5)
    assert grid.frame_id == meta['frame_id'] == 'map'
    assert meta['ambush_radius'] == 4.0
    for key in ('start', 'goal'):
        x, y = meta[key]
        assert grid.values_at(np.array([x]), np.array([y]))[0] == 0
