"""Occupancy grids with ``nav_msgs/OccupancyGrid`` semantics, read from map_server YAML files.

Conventions (those of the message, so the ROS node converts without reinterpreting):

- ``data[row, col]`` is an int8: ``-1`` unknown, ``0`` free ... ``100`` occupied. Row 0 is the
  *bottom* of the map (smallest y), column 0 its left (smallest x); the message's flat
  ``data`` is ``data.ravel()`` (row-major).
- ``resolution`` is the side of a cell in metres; ``origin = (x, y, yaw)`` is the map-frame
  pose of the *corner* of cell (0, 0). Only ``yaw = 0`` is supported (rotated maps raise
  :class:`~ambush_planner.errors.InvalidMapError`).
- World coordinates are metres in the map frame ``frame_id``: cell ``(row, col)`` covers
  ``[x0 + col*res, x0 + (col+1)*res) x [y0 + row*res, y0 + (row+1)*res)``.

:meth:`OccupancyGrid.from_yaml` follows nav2_map_server's ``map_io``: a pixel's occupancy is
``(255 - v) / 255`` (``v / 255`` with ``negate``), averaged over colour channels; modes
``trinary`` (default), ``scale`` and ``raw``; the image's top row becomes the map's last row.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy import ndimage

from .checks import finite_float
from .errors import InvalidMapError

#: Cells at or above this value count as occupied unless told otherwise (0..100).
DEFAULT_OCCUPIED_THRESHOLD = 65
#: Largest map accepted, in cells (guards against a corrupt header allocating gigabytes).
MAX_CELLS = 100_000_000
MAP_MODES = ('trinary', 'scale', 'raw')


@dataclass(frozen=True, eq=False)
class OccupancyGrid:
    """A validated occupancy grid (see the module docstring for the conventions)."""

    data: np.ndarray                        # (height, width) int8, row 0 = bottom
    resolution: float                       # metres per cell
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0)   # corner of cell (0, 0), map frame
    frame_id: str = 'map'

    def __post_init__(self) -> None:
        data = np.asarray(self.data)
        if data.ndim != 2 or data.shape[0] < 1 or data.shape[1] < 1:
            raise InvalidMapError(f'occupancy data must be a non-empty 2-D array, got shape {data.shape}')
        if data.size > MAX_CELLS:
            raise InvalidMapError(f'the map has {data.size} cells, more than {MAX_CELLS}')
        if not np.issubdtype(data.dtype, np.integer):
            raise InvalidMapError(f'occupancy data must be integers, got {data.dtype}')
        if data.size and (data.min() < -1 or data.max() > 100):
            raise InvalidMapError('occupancy values must be -1 (unknown) or 0..100, '
                                  f'got values in [{data.min()}, {data.max()}]')
        data = np.ascontiguousarray(data, dtype=np.int8)
        data.setflags(write=False)
        object.__setattr__(self, 'data', data)
        res = finite_float(self.resolution, 'resolution', InvalidMapError)
        if res <= 0:
            raise InvalidMapError(f'resolution must be > 0 m/cell, got {self.resolution!r}')
        object.__setattr__(self, 'resolution', res)
        if len(self.origin) != 3:
            raise InvalidMapError(f'origin must be (x, y, yaw), got {self.origin!r}')
        origin = tuple(finite_float(v, f'origin[{i}]', InvalidMapError)
                       for i, v in enumerate(self.origin))
        if abs(math.remainder(origin[2], 2 * math.pi)) > 1e-9:
            raise InvalidMapError(f'rotated maps are not supported (origin yaw = {origin[2]} rad); '
                                  'republish the map with yaw 0')
        object.__setattr__(self, 'origin', (origin[0], origin[1], 0.0))
        object.__setattr__(self, 'frame_id', str(self.frame_id))

    # --- construction -----------------------------------------------------------------------
    @classmethod
    def from_flat(cls, width: int, height: int, resolution: float,
                  origin: Sequence[float], data: Sequence[int] | np.ndarray,
                  frame_id: str = 'map') -> OccupancyGrid:
        """From a message's fields: ``data`` row-major, ``width * height`` values."""
        width, height = int(width), int(height)
        if width < 1 or height < 1:
            raise InvalidMapError(f'map size must be at least 1 x 1 cells, got {width} x {height}')
        flat = np.asarray(data)
        if flat.size != width * height:
            raise InvalidMapError(f'map data has {flat.size} values but width x height = '
                                  f'{width} x {height} = {width * height}')
        if flat.dtype == np.uint8:               # int8 bytes delivered as unsigned
            flat = flat.view(np.int8)
        return cls(data=flat.reshape(height, width), resolution=resolution,
                   origin=tuple(origin), frame_id=frame_id)

    @classmethod
    def from_yaml(cls, path: str | Path, frame_id: str = 'map') -> OccupancyGrid:
        """Read a map_server YAML file and its image (PGM, PNG, ... via Pillow)."""
        import yaml
        path = Path(path)
        try:
            meta = yaml.safe_load(path.read_text())
        except OSError as exc:
            raise InvalidMapError(f'cannot read {path}: {exc.strerror}') from None
        except yaml.YAMLError as exc:
            raise InvalidMapError(f'{path} is not valid YAML: {exc}') from None
        if not isinstance(meta, dict):
            raise InvalidMapError(f'{path} is not a map_server YAML file (no mapping)')
        missing = [k for k in ('image', 'resolution', 'origin') if k not in meta]
        if missing:
            raise InvalidMapError(f'{path} lacks {", ".join(missing)}')
        image = Path(str(meta['image']))
        if not image.is_absolute():
            image = path.parent / image
        mode = str(meta.get('mode', 'trinary')).lower()
        if mode not in MAP_MODES:
            raise InvalidMapError(f'{path}: mode must be one of {MAP_MODES}, got {mode!r}')
        occ = finite_float(meta.get('occupied_thresh', 0.65), 'occupied_thresh', InvalidMapError)
        free = finite_float(meta.get('free_thresh', 0.25), 'free_thresh', InvalidMapError)
        if not 0 <= free < occ <= 1:
            raise InvalidMapError(f'{path}: need 0 <= free_thresh < occupied_thresh <= 1, got '
                                  f'{free} and {occ}')
        origin = meta['origin']
        if not isinstance(origin, (list, tuple)) or len(origin) != 3:
            raise InvalidMapError(f'{path}: origin must be [x, y, yaw], got {origin!r}')
        data = image_to_occupancy(image, negate=bool(meta.get('negate', 0)), mode=mode,
                                  occupied_thresh=occ, free_thresh=free)
        return cls(data=data, resolution=meta['resolution'], origin=tuple(origin),
                   frame_id=frame_id)

    # --- geometry ---------------------------------------------------------------------------
    @property
    def height(self) -> int:
        return int(self.data.shape[0])

    @property
    def width(self) -> int:
        return int(self.data.shape[1])

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(min_x, min_y, max_x, max_y) of the map in metres."""
        x0, y0, _ = self.origin
        return x0, y0, x0 + self.width * self.resolution, y0 + self.height * self.resolution

    def world_to_cell(self, x: np.ndarray | float, y: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
        """``(row, col)`` integer indices of the cells containing ``(x, y)`` (may lie outside)."""
        x0, y0, _ = self.origin
        col = np.floor((np.asarray(x, dtype=float) - x0) / self.resolution).astype(np.int64)
        row = np.floor((np.asarray(y, dtype=float) - y0) / self.resolution).astype(np.int64)
        return row, col

    def cell_to_world(self, row: np.ndarray | int, col: np.ndarray | int) -> tuple[np.ndarray, np.ndarray]:
        """Map-frame ``(x, y)`` of the centres of cells ``(row, col)``."""
        x0, y0, _ = self.origin
        return (x0 + (np.asarray(col, dtype=float) + 0.5) * self.resolution,
                y0 + (np.asarray(row, dtype=float) + 0.5) * self.resolution)

    def contains(self, x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray | bool:
        """Whether ``(x, y)`` lies on the map (vectorised; a bool for scalars)."""
        row, col = self.world_to_cell(x, y)
        inside = (row >= 0) & (row < self.height) & (col >= 0) & (col < self.width)
        return bool(inside) if np.ndim(inside) == 0 else inside

    def values_at(self, x: np.ndarray, y: np.ndarray, outside: int = -1) -> np.ndarray:
        """Cell values at the points (``outside`` for points off the map)."""
        row, col = self.world_to_cell(x, y)
        inside = (row >= 0) & (row < self.height) & (col >= 0) & (col < self.width)
        values = np.full(np.shape(row), outside, dtype=np.int16)
        values[inside] = self.data[row[inside], col[inside]]
        return values

    # --- masks ------------------------------------------------------------------------------
    def occupied_mask(self, occupied_threshold: int = DEFAULT_OCCUPIED_THRESHOLD,
                      unknown_is_occupied: bool = True) -> np.ndarray:
        """Cells that are obstacles: value >= ``occupied_threshold``, and unknown ones if asked."""
        threshold = check_threshold(occupied_threshold)
        occupied = self.data >= threshold
        if unknown_is_occupied:
            occupied |= self.data < 0
        return occupied

    def free_mask(self, occupied_threshold: int = DEFAULT_OCCUPIED_THRESHOLD,
                  unknown_is_occupied: bool = True, vehicle_radius: float = 0.0) -> np.ndarray:
        """Cells a vehicle of radius ``vehicle_radius`` (m) may stand in.

        A cell is blocked when it is occupied or its centre lies within ``vehicle_radius`` of an
        occupied cell (cell-centre distance minus half a cell, as nav2's inflation measures it).
        """
        radius = finite_float(vehicle_radius, 'vehicle_radius', InvalidMapError)
        if radius < 0:
            raise InvalidMapError(f'vehicle_radius must be >= 0 m, got {vehicle_radius!r}')
        occupied = self.occupied_mask(occupied_threshold, unknown_is_occupied)
        if radius == 0 or not occupied.any():
            return ~occupied
        distance = ndimage.distance_transform_edt(~occupied) * self.resolution
        return distance > radius + 0.5 * self.resolution


def check_threshold(threshold: int) -> int:
    """Validate an occupancy threshold (an integer 1..100)."""
    if isinstance(threshold, bool) or not isinstance(threshold, (int, np.integer)) \
            or not 1 <= threshold <= 100:
        raise InvalidMapError(f'occupied_threshold must be an integer in 1..100, got {threshold!r}')
    return int(threshold)


def image_to_occupancy(image: Path, *, negate: bool, mode: str, occupied_thresh: float,
                       free_thresh: float) -> np.ndarray:
    """Occupancy values (int8, row 0 = bottom) of a map image, as nav2_map_server reads it."""
    from PIL import Image, UnidentifiedImageError
    try:
        with Image.open(image) as img:
            img.load()
            has_alpha = img.mode in ('RGBA', 'LA', 'PA') or 'transparency' in img.info
            rgba = np.asarray(img.convert('RGBA'), dtype=float)
            bands = len(img.getbands())
    except FileNotFoundError:
        raise InvalidMapError(f'map image {image} does not exist') from None
    except (OSError, UnidentifiedImageError) as exc:
        raise InvalidMapError(f'cannot read map image {image}: {exc}') from None
    channels = rgba[..., :1] if bands <= 2 else rgba[..., :3]
    shade = channels.mean(axis=-1) / 255.0
    occ = shade if negate else 1.0 - shade
    out = np.full(shade.shape, -1, dtype=np.int8)
    if mode == 'raw':
        value = np.rint(shade * 255.0)
        valid = (value >= 0) & (value <= 100)
        out[valid] = value[valid].astype(np.int8)
    else:
        out[occ > occupied_thresh] = 100
        out[occ < free_thresh] = 0
        if mode == 'scale':
            between = (occ >= free_thresh) & (occ <= occupied_thresh)
            out[between] = np.rint((occ[between] - free_thresh)
                                   / (occupied_thresh - free_thresh) * 100.0).astype(np.int8)
            if has_alpha:
                out[rgba[..., 3] < 255] = -1
    return np.flipud(out)

