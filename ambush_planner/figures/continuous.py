"""Figures of the continuous game, like the paper's Figs. 4, 5 and 7 (metres, map frame).

Left panel: the environment, its critical graph (grey) and the ambush-minimal cut (red) with
each segment's ambush count ``ceil(|s|/2R)``. Right panel: the optimal strategies, RED's discs
of radius ``R`` on the dashed cut and BLUE's routes, each labelled with its probability.
Uses :class:`matplotlib.figure.Figure` with the Agg canvas directly (no pyplot state).
"""
from __future__ import annotations

from pathlib import Path

import networkx as nx
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.patches import Circle
from matplotlib.patches import Polygon as PolygonPatch
from shapely.geometry import LineString

from ..continuous.cut import AmbushCut
from ..continuous.game import ContinuousGameResult
from ..polygon import PolygonEnvironment

SOURCE_COLOUR = '#4fa3e0'
SINK_COLOUR = '#12407a'
HOLE_COLOUR = '#8c8c8c'
CUT_COLOUR = '#d62728'
ROUTE_COLOUR = '#1f5fbf'


def draw_environment(ax: Axes, env: PolygonEnvironment) -> None:
    """Boundary (black), holes (grey, numbered), source (light blue) and sink (dark blue)."""
    ax.add_patch(PolygonPatch(list(env.boundary.exterior.coords), closed=True, fill=False,
                              edgecolor='black', linewidth=1.2))
    for i, hole in enumerate(env.holes):
        ax.add_patch(PolygonPatch(list(hole.exterior.coords), closed=True, facecolor=HOLE_COLOUR,
                                  edgecolor='#555555', linewidth=0.8))
        c = hole.representative_point()
        ax.annotate(str(i), (c.x, c.y), ha='center', va='center', fontsize=7, color='white')
    for segment, colour, label in ((env.source, SOURCE_COLOUR, 's'), (env.sink, SINK_COLOUR, 't')):
        xs, ys = segment.xy
        ax.plot(xs, ys, color=colour, linewidth=4, solid_capstyle='butt', zorder=3)
        mid = segment.interpolate(0.5, normalized=True)
        ax.annotate(label, (mid.x, mid.y), xytext=(-10 if label == 's' else 6, 0),
                    textcoords='offset points', fontsize=10, color=colour, va='center')
    min_x, min_y, max_x, max_y = env.bounds
    pad = 0.04 * max(max_x - min_x, max_y - min_y)
    ax.set_xlim(min_x - pad, max_x + pad)
    ax.set_ylim(min_y - pad, max_y + pad)
    ax.set_aspect('equal')
    ax.tick_params(labelsize=7)
    ax.set_xlabel('x [m]', fontsize=7)
    ax.set_ylabel('y [m]', fontsize=7)


def _label_counts(ax: Axes, cut: AmbushCut, ratios: bool = False) -> None:
    """Each cut segment's ambush count (and, with ``ratios``, ``|s|/2R`` as in Fig. 7)."""
    for segment, count in zip(cut.segments, cut.counts):
        mid = segment.interpolate(0.5, normalized=True)
        text = f'{segment.length / (2 * cut.radius):.2f} \u2192 {count}' if ratios else f'{count}'
        ax.annotate(text, (mid.x, mid.y), xytext=(5, 3), textcoords='offset points',
                    fontsize=8, color=CUT_COLOUR, fontweight='bold', zorder=6,
                    bbox={'boxstyle': 'round,pad=0.15', 'fc': 'white', 'ec': 'none', 'alpha': 0.8})


def _segments(lines: list[LineString]) -> list[list[tuple[float, float]]]:
    return [list(s.coords) for s in lines if s.length > 0]


def draw_critical_graph(ax: Axes, graph: nx.Graph, cut: AmbushCut) -> None:
    """Critical-graph edges (thin grey) and the ambush-minimal cut (thick red, with counts)."""
    ax.add_collection(LineCollection(_segments([d['segment'] for *_, d in graph.edges(data=True)]),
                                     colors='#9a9a9a', linewidths=0.6, zorder=2))
    ax.add_collection(LineCollection(_segments(list(cut.segments)), colors=CUT_COLOUR,
                                     linewidths=2.2, zorder=4))
    _label_counts(ax, cut)
    ax.set_title(f'critical graph, ambush-minimal cut: $l_{{{cut.radius:g}}} = {cut.l_R}$',
                 fontsize=9)


def draw_strategies(ax: Axes, result: ContinuousGameResult) -> None:
    """RED's discs (probability 1/l_R each) on the dashed cut, BLUE's routes (1/routes each)."""
    cut = result.cut
    ax.add_collection(LineCollection(_segments(list(cut.segments)), colors=CUT_COLOUR,
                                     linewidths=1.2, linestyles='--', zorder=4))
    _label_counts(ax, cut, ratios=True)
    for x, y in result.ambush_points:
        ax.add_patch(Circle((x, y), result.radius, facecolor=CUT_COLOUR, alpha=0.18,
                            edgecolor=CUT_COLOUR, linewidth=0.8, zorder=3))
        ax.plot([x], [y], marker='x', color=CUT_COLOUR, markersize=4, zorder=5)
    for route in result.blue_routes:
        xs, ys = route.xy
        ax.plot(xs, ys, color=ROUTE_COLOUR, linewidth=1.4, zorder=4)
    blue = f'1/{result.routes_found}' if result.routes_found else '-'
    status = 'optimal' if result.optimal else f'{result.routes_found} of {result.l_R} routes found'
    ax.set_title(f'R = {result.radius:g}: RED {len(result.ambush_points)} ambushes at 1/{result.l_R}'
                 f', BLUE {result.routes_found} routes at {blue} ({status})', fontsize=9)


def figure(result: ContinuousGameResult, graph: nx.Graph | None = None) -> Figure:
    """The two-panel figure of ``result`` (``graph``: its critical graph, to show it)."""
    env = result.env
    min_x, min_y, max_x, max_y = env.bounds
    aspect = (max_y - min_y) / max(max_x - min_x, 1e-9)
    fig = Figure(figsize=(11, max(2.5, 5.2 * aspect + 0.9)), layout='constrained')
    FigureCanvasAgg(fig)
    left, right = fig.subplots(1, 2)
    for ax in (left, right):
        draw_environment(ax, env)
    if graph is not None:
        draw_critical_graph(left, graph, result.cut)
    draw_strategies(right, result)
    return fig


def save_figure(result: ContinuousGameResult, path: str | Path, graph: nx.Graph | None = None,
                dpi: int = 110) -> None:
    """Write :func:`figure` of ``result`` to ``path`` (PNG unless the suffix says otherwise)."""
    figure(result, graph).savefig(path, dpi=dpi)
