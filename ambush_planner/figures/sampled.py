"""Figures of the sampled game (metres, map frame), with the Agg canvas (no pyplot state).

- :func:`draw_plan`: like the paper's Fig. 8: the map, the graph (thin grey), BLUE's routes
  as handed out (blue, width proportional to each route's probability), RED's sites as discs
  of radius R shaded by their probability, start and goal; RED's blocking chain (a lower
  bound, :mod:`~ambush_planner.sampled.chain_bound`) as dashed purple discs when given.
- :func:`save_study_figures`: the paper's Figs. 9 and 10 from the study's rows.
"""
from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection, PatchCollection
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from ..continuous.chains import BlockingChain
from ..occupancy import OccupancyGrid
from ..polygon import PolygonEnvironment
from ..sampled.planner import SampledPlan
from .continuous import ROUTE_COLOUR, draw_environment

RED_COLOUR = '#d62728'
GRAPH_COLOUR = '#c8c8c8'
CHAIN_COLOUR = '#4a148c'
#: Graphs with more edges than this are drawn without their unused edges (too dense to see).
MAX_DRAWN_EDGES = 40_000


def save_png(fig: Figure, path: str | Path, dpi: int) -> None:
    """Write ``fig`` as a palette PNG (a few times smaller than matplotlib's RGBA output)."""
    from PIL import Image
    buffer = io.BytesIO()
    fig.savefig(buffer, format='png', dpi=dpi)
    buffer.seek(0)
    with Image.open(buffer) as image:
        image.convert('RGB').quantize(colors=128, method=Image.Quantize.MEDIANCUT).save(
            path, optimize=True)


def draw_map(ax: Axes, world: PolygonEnvironment | OccupancyGrid) -> None:
    """The polygon environment, or the occupancy grid (black occupied, grey unknown)."""
    if isinstance(world, PolygonEnvironment):
        draw_environment(ax, world)
        return
    data = world.data.astype(float)
    shade = np.where(data < 0, 0.8, 1.0 - np.clip(data, 0, 100) / 100.0)
    x0, y0, x1, y1 = world.bounds
    ax.imshow(shade, cmap='gray', vmin=0, vmax=1, origin='lower', extent=(x0, x1, y0, y1),
              interpolation='nearest')
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect('equal')
    ax.tick_params(labelsize=7)


def draw_plan(ax: Axes, result: SampledPlan, world: PolygonEnvironment | OccupancyGrid,
              title: str | None = None, chain: BlockingChain | None = None) -> None:
    """One solved plan on its map (see the module docstring), with RED's blocking ``chain``
    (dashed discs) if given."""
    draw_map(ax, world)
    gg = result.game_graph
    graph = result.graph
    if graph.num_edges <= MAX_DRAWN_EDGES:
        ax.add_collection(LineCollection(graph.xy[graph.edges], colors=GRAPH_COLOUR,
                                         linewidths=0.3, zorder=2))
    radius = result.settings.ambush_radius
    if result.red:
        top = max(s.probability for s in result.red)
        discs = [Circle((s.x, s.y), radius) for s in result.red]
        alphas = [0.08 + 0.45 * s.probability / top for s in result.red]
        ax.add_collection(PatchCollection(discs, facecolors=[(0.84, 0.15, 0.16, a) for a in alphas],
                                          edgecolors=[(0.84, 0.15, 0.16, min(1.0, 2 * a))
                                                      for a in alphas],
                                          linewidths=0.6, zorder=3))
        ax.scatter([s.x for s in result.red], [s.y for s in result.red], s=6, c=RED_COLOUR,
                   zorder=4)
    if result.routes:                   # the routes handed out (smoothed, if they were)
        top = max(r.probability for r in result.routes)
        ax.add_collection(LineCollection([r.points for r in result.routes], colors=ROUTE_COLOUR,
                                         linewidths=[0.4 + 4.0 * r.probability / top
                                                     for r in result.routes],
                                         capstyle='round', joinstyle='round', zorder=5))
    if chain is not None and chain.length:
        ax.add_collection(PatchCollection([Circle(tuple(c), chain.radius) for c in chain.centres],
                                          facecolors='none', edgecolors=CHAIN_COLOUR,
                                          linestyles='--', linewidths=1.5, zorder=6))
    for vertex, marker, label in ((gg.start_vertex, 'o', 'start'), (gg.goal_vertex, 's', 'goal')):
        if vertex is not None:
            x, y = graph.xy[vertex]
            ax.scatter([x], [y], marker=marker, s=40, c='#2ca02c', edgecolors='black', zorder=6)
            ax.annotate(label, (x, y), xytext=(4, 4), textcoords='offset points', fontsize=7)
    solver = 'exact routes' if result.result is None else f'LP {result.lp_value:.3f}'
    ax.set_title(title or (f'{graph.kind}, |V| = {result.num_vertices}: value '
                           f'{result.value:.3f} (ambush anywhere), {solver}'), fontsize=8)


def save_plans(plans: Sequence[SampledPlan], world: PolygonEnvironment | OccupancyGrid,
               path: str | Path, *, columns: int = 3, titles: Sequence[str] | None = None,
               width: float = 4.2, dpi: int = 110,
               chains: Sequence[BlockingChain | None] | None = None) -> None:
    """Several plans of one map side by side (e.g. increasing densities, as in Fig. 8), each
    with its blocking chain from ``chains`` if given."""
    rows = (len(plans) + columns - 1) // columns
    x0, y0, x1, y1 = world.bounds
    aspect = (y1 - y0) / max(x1 - x0, 1e-9)
    fig = Figure(figsize=(width * min(columns, len(plans)), width * aspect * rows + 0.4 * rows))
    FigureCanvasAgg(fig)
    for i, result in enumerate(plans):
        ax = fig.add_subplot(rows, min(columns, len(plans)), i + 1)
        draw_plan(ax, result, world, None if titles is None else titles[i],
                  None if chains is None else chains[i])
    fig.tight_layout()
    save_png(fig, path, dpi)


def save_study_figures(rows: list[dict], out_dir: str | Path, dpi: int = 100) -> list[Path]:
    """``fig9_example.png`` (value vs |V| on the example) and ``fig10_random.png`` (value * l_R
    vs density on the random environments); returns the paths written."""
    out_dir = Path(out_dir)
    written = []
    example = [r for r in rows if r['part'] == 'example']
    if example:
        l_r = int(example[0]['l_R'])
        written.append(_study_figure(
            example, 'value', 1 / l_r, f'continuous value 1/l_R = 1/{l_r}', 'sampled game value',
            f'example environment, R = {_radius(example)}', out_dir / 'fig9_example.png', dpi))
    random_rows = [r for r in rows if r['part'] == 'random']
    if random_rows:
        count = len({int(r['environment']) for r in random_rows})
        written.append(_study_figure(
            random_rows, 'ratio', 1.0, 'within 5 %', 'value x l_R',
            f'{count} random environments, R = {_radius(random_rows)}',
            out_dir / 'fig10_random.png', dpi))
    return written


def save_variant_figure(variants: dict[str, list[dict]], path: str | Path,
                        dpi: int = 100) -> Path:
    """Per builder (columns) and density: the fraction of the random environments whose value
    is within 5 % of ``1/l_R`` (top) and whose exposure to an ambush anywhere (the guarantee's
    attained value) is at most 5 % above it (bottom), one line per study variant."""
    from ..sampled.study import summarise
    fig = Figure(figsize=(9, 5.5))
    FigureCanvasAgg(fig)
    summaries = {name: summarise(rows) for name, rows in variants.items()}
    for col, builder in enumerate(('grid', 'rrg')):
        for row, (field, ylabel) in enumerate((('within', 'value within 5 % of 1/l_R'),
                                               ('attained_within',
                                                'exposure at most 5 % above 1/l_R'))):
            ax = fig.add_subplot(2, 2, 2 * row + col + 1)
            for name, levels in summaries.items():
                levels = [s for s in levels if s.builder == builder]
                if not levels:
                    continue
                x = [s.density for s in levels]
                ax.plot(x, [100 * getattr(s, field) for s in levels], 'o-', markersize=3,
                        linewidth=1, label=name)
            ax.axhline(90, color=RED_COLOUR, linestyle='--', linewidth=1)
            ax.set_xscale('log')
            ax.set_ylim(-5, 105)
            ax.tick_params(labelsize=7)
            ax.set_ylabel(ylabel + ' (%)', fontsize=7)
            ax.set_xlabel('grid spacing R/x: x' if builder == 'grid' else 'RRG samples',
                          fontsize=7)
            ax.set_title('8-connected grid' if builder == 'grid' else 'RRG', fontsize=8)
            if row == 0 and col == 0:
                ax.legend(fontsize=6)
    fig.tight_layout()
    save_png(fig, path, dpi)
    return Path(path)


def _study_figure(rows: list[dict], column: str, reference: float, label: str, ylabel: str,
                  title: str, path: Path, dpi: int) -> Path:
    """Two panels (grid, RRG) of box plots of ``column`` with a reference line."""
    fig = Figure(figsize=(8, 6))
    FigureCanvasAgg(fig)
    for i, builder in enumerate(('grid', 'rrg')):
        ax = fig.add_subplot(2, 1, i + 1)
        _boxes(ax, [r for r in rows if r['builder'] == builder], column, builder)
        ax.axhline(reference, color=RED_COLOUR, linestyle='--', linewidth=1)
        ax.axhspan(0.95 * reference, 1.05 * reference, color=RED_COLOUR, alpha=0.08,
                   label=label + ('' if column == 'ratio' else ' (band: 5 %)'))
        ax.plot([], [], 'D', color='black', markersize=3, label='mean (boxes: quartiles)')
        ax.set_ylabel(ylabel, fontsize=8)
        ax.set_title(f'{title}: {"8-connected grid" if builder == "grid" else "RRG"}', fontsize=9)
        ax.legend(fontsize=7)
    fig.tight_layout()
    save_png(fig, path, dpi)
    return path


def _boxes(ax: Axes, rows: list[dict], column: str, builder: str) -> None:
    """Box plots of ``column`` per density, labelled with the density and the mean |V|."""
    densities = sorted({float(r['density']) for r in rows})
    data, labels = [], []
    for d in densities:
        group = [r for r in rows if float(r['density']) == d and not np.isnan(float(r[column]))]
        if not group:                  # no graph of this density joined source and sink
            continue
        data.append([float(r[column]) for r in group])
        vertices = np.mean([int(r['num_vertices']) for r in group])
        labels.append((f'R/{d:g}' if builder == 'grid' else f'n={int(d)}') + f'\n|V|~{vertices:.0f}')
    if not data:
        return
    ax.boxplot(data, positions=np.arange(len(data)), widths=0.5, showmeans=True,
               meanprops={'marker': 'D', 'markersize': 3, 'markerfacecolor': 'black'},
               flierprops={'markersize': 3})
    ax.set_xticks(np.arange(len(data)), labels, fontsize=7)
    ax.tick_params(axis='y', labelsize=7)
    ax.set_xlabel('grid spacing and mean |V|' if builder == 'grid' else
                  'RRG samples and mean |V|', fontsize=8)


def _radius(rows: list[dict]) -> str:
    return f'{float(rows[0]["radius"]):g} m'


def save_exactness_figure(rows: list[dict], path: str | Path, dpi: int = 100) -> Path:
    """The exactness study (:func:`~ambush_planner.sampled.study.exactness_rows`): per plan,
    exposure / the polygon's optimum (top), exposure x RED's chain (the ratio to a proven
    bound of the plan's own map, middle) and guarantee / exposure (bottom), polygon maps and
    their rasterized grids (poses near the sides, and inside), one colour per R; the goals
    (1.02 and 1.05) dashed."""
    path = Path(path)
    fig = Figure(figsize=(8, 8.5))
    FigureCanvasAgg(fig)
    radii = sorted({float(r['radius']) for r in rows})
    colours = ['#1f77b4', '#ff7f0e', '#2ca02c', '#9467bd', '#8c564b']
    panels = (('exposure_ratio', 1.02, 'exposure / polygon optimum 1/l_R'),
              ('bound_ratio', 1.02, 'exposure x chain (>= exposure / optimum)'),
              ('guarantee_ratio', 1.05, 'guarantee / exposure'))
    for i, (column, goal, ylabel) in enumerate(panels):
        ax = fig.add_subplot(len(panels), 1, i + 1)
        for j, (kind, marker) in enumerate((('polygon', 'o'), ('grid', 's'), ('inside', '^'))):
            for k, radius in enumerate(radii):
                group = [r for r in rows if r['map'] == kind and float(r['radius']) == radius
                         and r.get(column) not in (None, '', 'nan')]
                x = [int(r['environment']) + 0.1 * (3 * j + k - 4) for r in group]
                ax.scatter(x, [float(r[column]) for r in group], s=12, marker=marker,
                           facecolors=colours[k % len(colours)] if kind == 'polygon' else 'none',
                           edgecolors=colours[k % len(colours)],
                           label=f'{kind}, R = {radius:g} m')
        ax.axhline(goal, color=RED_COLOUR, linestyle='--', linewidth=1, label=f'goal {goal:g}')
        ax.set_ylabel(ylabel, fontsize=8)
        ax.set_xlabel('environment', fontsize=8)
        ax.legend(fontsize=6, ncol=4)
    fig.tight_layout()
    save_png(fig, path, dpi)
    return path
