"""Figures of the continuous game (Agg, no display)."""
import json
from importlib.resources import files

from ambush_planner.continuous.cut import critical_graph
from ambush_planner.continuous.game import solve_continuous
from ambush_planner.environments import hole_touching_top, paper_example
from ambush_planner.figures.continuous import figure, save_figure
from ambush_planner.polygon import PolygonEnvironment


def test_figure_panels_and_file(tmp_path):
    env = paper_example()
    graph = critical_graph(env)
    result = solve_continuous(env, 1.3, graph=graph)
    fig = figure(result, graph)
    left, right = fig.axes
    assert '$l_{1.3} = 5$' in left.get_title()
    assert 'optimal' in right.get_title()
    assert len(right.patches) >= len(result.ambush_points)   # one disc per ambush point
    path = tmp_path / 'fig.png'
    save_figure(result, path, graph)
    assert 1_000 < path.stat().st_size < 200_000


def test_figure_without_routes_or_graph(tmp_path):
    result = solve_continuous(hole_touching_top(), 1.0, routes=False)
    fig = figure(result)
    assert '0 of 2 routes found' in fig.axes[1].get_title()
    save_figure(result, tmp_path / 'fig.png')


def test_shipped_example_is_the_paper_example():
    text = files('ambush_planner').joinpath('data/polygon_paper_example.json').read_text()

    assert PolygonEnvironment.from_dict(json.loads(text)).to_dict() == paper_example().to_dict()
