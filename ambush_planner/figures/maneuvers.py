"""The maneuver lattice's motion primitives, drawn from one lattice point: one panel for an
axis heading and one for a diagonal, with the other headings' primitives faint (they are the
same maneuvers rotated and mirrored). Agg canvas, no pyplot."""
from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..sampled.maneuvers import TURN_FACTOR, motion_primitives
from .sampled import ROUTE_COLOUR, save_png


def save_primitives(path: str | Path, n: int = 1, dpi: int = 110) -> None:
    """The primitives of turn size ``n`` (radius ``n (1 + sqrt 2)`` steps), in lattice steps."""
    primitives = motion_primitives(n)
    fig = Figure(figsize=(8.0, 4.2))
    FigureCanvasAgg(fig)
    reach = max(max(abs(c) for c in p.offset) for p in primitives) + 0.5
    for panel, heading in enumerate((0, 1)):
        ax = fig.add_subplot(1, 2, panel + 1)
        span = np.arange(-int(reach), int(reach) + 1)
        xs, ys = np.meshgrid(span, span)
        ax.scatter(xs.ravel(), ys.ravel(), s=4, c='#b0b0b0', zorder=1)
        for p in primitives:
            mine = p.start == heading
            ax.plot(p.points[:, 0], p.points[:, 1], color=ROUTE_COLOUR if mine else '#d0d0d0',
                    linewidth=2.2 if mine else 0.8, zorder=3 if mine else 2)
            if mine:
                ax.scatter(*p.points[1:-1].T, s=8, c='black', zorder=4)
        ax.set_aspect('equal')
        ax.set_xlim(-reach, reach)
        ax.set_ylim(-reach, reach)
        ax.tick_params(labelsize=7)
        ax.set_title(f'heading {45 * heading}°: straight, 45° left, 45° right\n(turn radius '
                     f'{n * TURN_FACTOR:.3g} steps; dots: polyline vertices)', fontsize=8)
    fig.tight_layout()
    save_png(fig, path, dpi)
