"""Figures of the main job (``scripts/demo``), metres in the map frame, Agg canvas (no pyplot).

- :func:`save_distribution_figure`: the map, BLUE's routes (width proportional to probability),
  RED's reach discs (shade proportional to probability) and the dispatched draws.
- :func:`save_mission_figure`: a mission that met a closure: the route first sent, the part the
  vehicle drove, the closure, where it replanned and the new route.

Inputs are plain data (arrays and tuples), not messages, so these run without ROS.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection, PatchCollection
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Rectangle

from ..occupancy import OccupancyGrid
from .sampled import draw_map, save_png

DPI = 110


@dataclass(frozen=True)
class Site:
    """One of RED's sites: position (m), reach R (m), probability."""

    x: float
    y: float
    radius: float
    probability: float


@dataclass(frozen=True)
class MissionTrace:
    """What a mission did: ``first`` (the route first sent), ``driven`` (the vehicle's poses
    up to the replan), ``closure`` ``(x0, x1, y0, y1)``, ``new`` (the route sent after it) and
    ``after`` (the poses driven on it)."""

    first: np.ndarray
    driven: np.ndarray
    closure: tuple[float, float, float, float]
    new: np.ndarray
    after: np.ndarray


def _figure(grid: OccupancyGrid) -> tuple[Figure, Axes]:
    x0, y0, x1, y1 = grid.bounds
    fig = Figure(figsize=(10, 10 * (y1 - y0) / (x1 - x0) + 0.8))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    draw_map(ax, grid)
    ax.set_xlabel('x (m)')
    ax.set_ylabel('y (m)')
    return fig, ax


def _terminals(ax: Axes, meta: dict) -> None:
    for key, marker in (('start', 's'), ('goal', '*')):
        x, y = meta[key]
        ax.plot(x, y, marker, color='green', ms=14, mec='k', zorder=6)
        ax.annotate(meta.get(f'{key}_name', key), (x, y), xytext=(6, 6),
                    textcoords='offset points', fontsize=11, weight='bold')


def save_distribution_figure(grid: OccupancyGrid, routes: Sequence[tuple[float, np.ndarray]],
                             sites: Sequence[Site], dispatched: Sequence[np.ndarray], meta: dict,
                             title: str, path: str | Path) -> None:
    """``routes``: (probability, points) pairs; ``dispatched``: the drawn paths (dashed)."""
    fig, ax = _figure(grid)
    if sites:
        top = max(s.probability for s in sites)
        ax.add_collection(PatchCollection(
            [Circle((s.x, s.y), s.radius) for s in sites], edgecolor='none',
            facecolor=[(0.85, 0.1, 0.1, 0.05 + 0.45 * s.probability / top) for s in sites]))
    top = max((p for p, _ in routes), default=1.0)
    ax.add_collection(LineCollection([points for _, points in routes],
                                     linewidths=[0.4 + 5.0 * p / top for p, _ in routes],
                                     colors=(0.1, 0.3, 1.0, 0.75), capstyle='round'))
    for points in dispatched:
        ax.plot(points[:, 0], points[:, 1], color='orange', lw=1.2, ls='--')
    _terminals(ax, meta)
    ax.set_title(title)
    fig.tight_layout()
    save_png(fig, path, DPI)


def save_mission_figure(grid: OccupancyGrid, trace: MissionTrace, meta: dict, title: str,
                        path: str | Path) -> None:
    """The mission of ``trace`` on ``grid`` (the map before the closure; see the module
    docstring)."""
    fig, ax = _figure(grid)
    x0, x1, y0, y1 = trace.closure
    ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, facecolor=(0.85, 0.1, 0.1, 0.55),
                           edgecolor='darkred', hatch='xx', lw=1.5, zorder=4,
                           label='street closed mid-route'))
    ax.plot(trace.first[:, 0], trace.first[:, 1], color='0.45', lw=1.5, ls='--', zorder=3,
            label='route first sent')
    ax.plot(trace.driven[:, 0], trace.driven[:, 1], color='black', lw=3.5, zorder=5,
            label='driven before the closure')
    ax.plot(trace.new[:, 0], trace.new[:, 1], color=(0.1, 0.3, 1.0), lw=2.0, zorder=5,
            label='new route, from where the van was')
    if len(trace.after):
        ax.plot(trace.after[:, 0], trace.after[:, 1], color='black', lw=1.0, ls=':', zorder=6,
                label='driven after the replan')
    x, y = trace.driven[-1]
    ax.plot(x, y, 'o', color='orange', ms=11, mec='k', zorder=7, label='van at the replan')
    _terminals(ax, meta)
    ax.legend(loc='lower center', fontsize=9, ncol=3, framealpha=0.9)
    ax.set_title(title)
    fig.tight_layout()
    save_png(fig, path, DPI)
