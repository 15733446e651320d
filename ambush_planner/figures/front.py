"""The Pareto front figure: the ambush probability against the expected route length (m), and
the plans of its breakpoints on the map. Agg canvas, no pyplot."""
from __future__ import annotations

from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..occupancy import OccupancyGrid
from ..polygon import PolygonEnvironment
from ..sampled import SampledFront
from .sampled import ROUTE_COLOUR, draw_plan, save_png

#: Breakpoint plans drawn on the map beside the front, at most.
MAX_MAPS = 4


def save_front(front: SampledFront, path: str | Path, *,
               world: PolygonEnvironment | OccupancyGrid | None = None, title: str = '',
               dpi: int = 110) -> None:
    """The front (left) and, with ``world``, up to :data:`MAX_MAPS` breakpoints' plans."""
    shown = _spread(len(front.plans), MAX_MAPS) if world is not None else []
    fig = Figure(figsize=(4.8 + 3.6 * len(shown), 3.8))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1 + len(shown), 1)
    budgets = list(front.budgets)
    ax.plot(budgets, [p.lp_value for p in front.plans], '-o', color=ROUTE_COLOUR, ms=4,
            label='optimum (LP, exact breakpoints)' if front.exact else 'optimum (LP)')
    ax.plot(budgets, [p.value for p in front.plans], 'x', color='black', ms=6,
            label='against an ambush anywhere')
    ax.axvline(front.shortest_length, color='grey', lw=0.8, ls='--')
    ax.annotate('shortest path', (front.shortest_length, ax.get_ylim()[1]), fontsize=7,
                xytext=(3, -10), textcoords='offset points', color='grey')
    for i in shown:
        p = front.plans[i]
        ax.annotate(f'{chr(65 + shown.index(i))}', (budgets[i], p.lp_value), fontsize=8,
                    xytext=(5, 4), textcoords='offset points')
    ax.set_xlabel('budget on the expected route length (m)')
    ax.set_ylabel('probability of being ambushed')
    ax.set_title(title or 'risk against driving length', fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    for column, i in enumerate(shown):
        p = front.plans[i]
        draw_plan(fig.add_subplot(1, 1 + len(shown), 2 + column), p, world,  # type: ignore[arg-type]
                  f'{chr(65 + column)}: budget {budgets[i]:.1f} m '
                  f'({budgets[i] / front.shortest_length:.2f} x), drives {p.expected_length:.1f}'
                  f' m, value {p.value:.3f}')
    fig.tight_layout()
    save_png(fig, path, dpi)


def _spread(count: int, most: int) -> list[int]:
    """Up to ``most`` indices spread over ``0 .. count-1``, both ends included."""
    if count <= most:
        return list(range(count))
    return sorted({round(i * (count - 1) / (most - 1)) for i in range(most)})
