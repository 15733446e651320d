"""Occupancy grids: message semantics, map_server YAML + image reading, masks, coordinates."""
from __future__ import annotations

import math

import numpy as np
import pytest
from PIL import Image

from ambush_planner.errors import InvalidMapError
from ambush_planner.occupancy import OccupancyGrid


def write_map(tmp_path, pixels: np.ndarray, *, mode: str = 'trinary', negate: int = 0,
              image: str = 'map.pgm', extra: str = '', img_mode: str = 'L'):
    """Write ``pixels`` (image rows: top first) and a YAML next to it; return the YAML path."""
    Image.fromarray(pixels.astype(np.uint8), mode=img_mode).save(tmp_path / image)
    path = tmp_path / 'map.yaml'
    path.write_text(f'image: {image}\nresolution: 0.5\norigin: [1.0, -2.0, 0.0]\n'
                    f'negate: {negate}\noccupied_thresh: 0.65\nfree_thresh: 0.196\n'
                    f'mode: {mode}\n{extra}')
    return path


def test_from_flat_is_row_major_with_row_zero_at_the_bottom():
    grid = OccupancyGrid.from_flat(3, 2, 0.5, (1.0, 2.0, 0.0), [0, 100, -1, 0, 0, 50], 'world')
    assert grid.data.tolist() == [[0, 100, -1], [0, 0, 50]]
    assert grid.frame_id == 'world' and grid.width == 3 and grid.height == 2
    assert grid.bounds == (1.0, 2.0, 2.5, 3.0)
    # Cell (row 0, col 1) covers x in [1.5, 2), y in [2, 2.5).
    assert grid.values_at(np.array([1.7]), np.array([2.2])).tolist() == [100]
    assert grid.world_to_cell(1.7, 2.7) == (1, 1)
    assert grid.cell_to_world(1, 2) == (2.25, 2.75)


def test_from_flat_accepts_unsigned_bytes_as_int8():
    grid = OccupancyGrid.from_flat(2, 1, 1.0, (0, 0, 0), np.array([255, 100], dtype=np.uint8))
    assert grid.data.tolist() == [[-1, 100]]


@pytest.mark.parametrize('kwargs, match', [
    (dict(width=2, height=2, data=[0, 0, 0]), 'has 3 values'),
    (dict(width=1, height=1, data=[101]), 'must be -1'),
    (dict(width=1, height=1, data=[0], resolution=0.0), 'resolution'),
    (dict(width=1, height=1, data=[0], resolution=float('nan')), 'resolution'),
    (dict(width=1, height=1, data=[0], origin=(0, 0, 0.3)), 'rotated'),
    (dict(width=0, height=1, data=[]), 'at least 1 x 1'),
])
def test_from_flat_rejects_bad_messages(kwargs, match):
    args = dict(resolution=1.0, origin=(0.0, 0.0, 0.0)) | kwargs
    with pytest.raises(InvalidMapError, match=match):
        OccupancyGrid.from_flat(args['width'], args['height'], args['resolution'], args['origin'],
                                args['data'])


def test_full_turn_yaw_is_accepted():
    grid = OccupancyGrid(np.zeros((1, 1), dtype=np.int8), 1.0, (0.0, 0.0, 2 * math.pi))
    assert grid.origin == (0.0, 0.0, 0.0)


def test_contains_is_half_open_and_vectorised():
    grid = OccupancyGrid(np.zeros((2, 4), dtype=np.int8), 0.5, (1.0, 1.0, 0.0))
    assert grid.contains(1.0, 1.0) is True
    assert grid.contains(3.0, 1.5) is False            # x = 1 + 4 * 0.5 is past the last cell
    assert grid.contains(np.array([1.1, 0.9]), np.array([1.9, 1.5])).tolist() == [True, False]


def test_yaml_trinary_flips_rows_and_applies_thresholds(tmp_path):
    # Image top row first: occupied black (0), free white (254), unknown grey (205).
    pixels = np.array([[0, 254, 205], [254, 254, 0]])
    grid = OccupancyGrid.from_yaml(write_map(tmp_path, pixels))
    assert grid.data.tolist() == [[0, 0, 100], [100, 0, -1]]     # row 0 = bottom image row
    assert grid.resolution == 0.5 and grid.origin == (1.0, -2.0, 0.0)


def test_yaml_negate_swaps_black_and_white(tmp_path):
    grid = OccupancyGrid.from_yaml(write_map(tmp_path, np.array([[0, 255]]), negate=1))
    assert grid.data.tolist() == [[0, 100]]


def test_yaml_scale_mode_interpolates_between_thresholds(tmp_path):
    # occ = 1 - v/255: v = 128 -> 0.498, scaled (0.498 - 0.196) / (0.65 - 0.196) * 100 = 67.
    grid = OccupancyGrid.from_yaml(write_map(tmp_path, np.array([[128, 0, 255]]), mode='scale'))
    assert grid.data.tolist() == [[67, 100, 0]]


def test_yaml_raw_mode_copies_values(tmp_path):
    grid = OccupancyGrid.from_yaml(write_map(tmp_path, np.array([[0, 42, 100, 200]]), mode='raw'))
    assert grid.data.tolist() == [[0, 42, 100, -1]]


def test_yaml_colour_png_averages_channels(tmp_path):
    rgb = np.zeros((1, 2, 3), dtype=np.uint8)
    rgb[0, 1] = (254, 254, 254)
    grid = OccupancyGrid.from_yaml(write_map(tmp_path, rgb, image='map.png', img_mode='RGB'))
    assert grid.data.tolist() == [[100, 0]]


@pytest.mark.parametrize('text, match', [
    ('image: missing.pgm\nresolution: 1\norigin: [0, 0, 0]\n', 'does not exist'),
    ('resolution: 1\norigin: [0, 0, 0]\n', 'lacks image'),
    ('image: a.pgm\nresolution: 1\norigin: [0, 0]\n', 'origin'),
    ('image: a.pgm\nresolution: 1\norigin: [0, 0, 0]\nmode: fancy\n', 'mode'),
    ('image: a.pgm\nresolution: 1\norigin: [0, 0, 0]\nfree_thresh: 0.9\n', 'free_thresh'),
    (': : :', 'YAML'),
])
def test_yaml_errors_are_clear(tmp_path, text, match):
    path = tmp_path / 'bad.yaml'
    path.write_text(text)
    with pytest.raises(InvalidMapError, match=match):
        OccupancyGrid.from_yaml(path)


def test_masks_threshold_unknown_and_inflation():
    data = np.zeros((7, 7), dtype=np.int8)
    data[3, 3] = 100
    data[0, 0] = -1
    data[6, 6] = 60
    grid = OccupancyGrid(data, 1.0)
    assert grid.occupied_mask(65, True).sum() == 2
    assert grid.occupied_mask(50, False).sum() == 2            # 100 and 60, not the unknown
    assert grid.free_mask(65, False)[0, 0]
    inflated = grid.free_mask(65, False, vehicle_radius=1.0)
    # Cells whose centre lies within 1 m + half a cell of the obstacle cell's centre.
    blocked = {(int(r), int(c)) for r, c in zip(*np.nonzero(~inflated))}
    assert blocked == {(3 + dr, 3 + dc) for dr in (-1, 0, 1) for dc in (-1, 0, 1)
                       if math.hypot(dr, dc) <= 1.5}
    with pytest.raises(InvalidMapError, match='vehicle_radius'):
        grid.free_mask(vehicle_radius=-1)
    with pytest.raises(InvalidMapError, match='occupied_threshold'):
        grid.occupied_mask(occupied_threshold=0)
