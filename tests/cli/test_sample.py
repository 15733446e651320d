"""``ambush-planner sample``: JSON and text output, figures, both map kinds, exit code 2."""
from __future__ import annotations

import json
import math
from pathlib import Path
from importlib.resources import files

import pytest

from ambush_planner.cli import main
from ambush_planner.environments import corridor
from ambush_planner.sampled.maneuvers import ARC_STEP

DEMO = str(files('ambush_planner') / 'data' / 'demo_city.yaml')
CITY = ['--radius', '4', '--start', '3,20', '--goal', '57,20', '--seed', '0']


def test_json_document_on_the_demo_city(capsys, tmp_path):
    plot = tmp_path / 'city.png'
    assert main(['sample', DEMO, *CITY, '--json', '--plot', str(plot)]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert {'value', 'guaranteed_value', 'num_vertices', 'num_edges', 'num_ambush_sites',
            'solve_seconds', 'routes', 'red', 'certificate'} <= set(doc)
    # Exactly 1/3, what the node hands out on the same map (one set of defaults): three
    # east-west streets more than 2R = 8 m apart join the depot to the bank, no ambush disc
    # meets two of them, and one RED site per street meets every route.
    assert doc['value'] == pytest.approx(1 / 3, abs=1e-9)
    assert doc['guaranteed_value'] == doc['value']
    assert sum(r['probability'] for r in doc['routes']) == pytest.approx(1.0)
    assert all(r['points'][0] == [3.0, 20.0] and r['points'][-1] == [57.0, 20.0]
               for r in doc['routes'])
    assert sum(r['probability'] for r in doc['red']) == pytest.approx(1.0)
    assert {'x', 'y', 'probability'} <= set(doc['red'][0])
    assert doc['certificate']['gap'] <= 1e-7
    assert plot.stat().st_size > 10_000 and plot.read_bytes()[:4] == b'\x89PNG'


def test_the_lower_bound_proves_the_demo_city_plan_optimal(capsys):
    # One disc across each of the three east-west streets (each at most 2R wide, blocks
    # between them) cuts every route: no plan concedes less than 1/3, and the plan's 1/3
    # against an ambush anywhere meets it.
    assert main(['sample', DEMO, *CITY, '--lower-bound', '--json']) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc['lower_bound']['value'] == pytest.approx(1 / 3, abs=1e-12)
    assert len(doc['lower_bound']['chain']) == 3
    assert doc['value'] == pytest.approx(doc['lower_bound']['value'], abs=1e-9)
    assert main(['sample', DEMO, *CITY, '--lower-bound']) == 0
    assert "lower bound: 0.333333 (RED's blocking chain of 3 discs; value / bound = 1)" \
        in capsys.readouterr().out


@pytest.mark.parametrize('extra, message', [
    ([], '--lower-bound needs --start and --goal'),
    (['--rewards', 'REWARDS'], '--lower-bound holds for uniform rewards'),
])
def test_the_lower_bound_refuses_what_it_cannot_bound(capsys, tmp_path, extra, message):
    path = tmp_path / 'corridor.json'
    path.write_text(json.dumps(corridor(10, 6).to_dict()))
    if extra:
        rewards = tmp_path / 'rewards.yaml'
        (tmp_path / 'rewards.pgm').write_bytes(b'P5 2 2 255\n' + bytes([255] * 4))
        rewards.write_text('image: rewards.pgm\nresolution: 5\norigin: [0, 0, 0]\n'
                           'negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.2\n')
        extra = ['--start', '1,3', '--goal', '9,3', '--rewards', str(rewards)]
    assert main(['sample', str(path), '--radius', '1', '--lower-bound', *extra]) == 2
    assert message in capsys.readouterr().err


def test_text_summary_on_a_polygon_map_with_prm(capsys, tmp_path):
    path = tmp_path / 'corridor.json'
    corridor(8.0, 4.0).to_json(path)
    assert main(['sample', str(path), '--radius', '0.8', '--graph', 'prm', '--nodes', '200',
                 '--seed', '3', '--capture', 'nodes', '--no-offsets', '--site-rounds', '0']) == 0
    out = capsys.readouterr().out
    assert 'prm graph: 201 vertices' in out and 'value against an ambush anywhere:' in out \
        and 'LP value' in out
    assert 'BLUE routes' in out and 'RED ambush sites' in out and 'site rounds' not in out


def test_polygon_maps_get_offsets_gap_sites_and_site_rounds_by_default(capsys, tmp_path):
    path = tmp_path / 'corridor.json'
    corridor(8.0, 4.0).to_json(path)
    base = ['sample', str(path), '--radius', '0.8', '--spacing', '0.8', '--json']
    assert main(base) == 0
    default = json.loads(capsys.readouterr().out)
    assert main([*base, '--no-offsets', '--no-gap-sites', '--site-rounds', '0']) == 0
    plain = json.loads(capsys.readouterr().out)
    assert default['settings']['offset_spacing'] == pytest.approx(0.2)
    assert default['settings']['gap_sites'] and default['settings']['offset_vertices']
    assert default['settings']['site_rounds'] == 16 and plain['settings']['site_rounds'] == 0
    assert default['num_vertices'] > plain['num_vertices'] == 10 * 5
    assert default['num_ambush_sites'] > plain['num_ambush_sites']
    assert plain['site_rounds'] == 0 and plain['rounds_seconds'] == 0
    # l_R = ceil(4 / 1.6) = 3: the offsets give BLUE three routes 2R apart.
    assert default['value'] == pytest.approx(1 / 3)
    assert default['guarantee_attained'] == pytest.approx(1 / 3)


def test_nodes_sets_the_grid_spacing(capsys, tmp_path):
    path = tmp_path / 'corridor.json'
    corridor(8.0, 4.0).to_json(path)
    assert main(['sample', str(path), '--radius', '1', '--nodes', '128', '--json',
                 '--no-offsets']) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc['settings']['graph_spacing'] == pytest.approx(0.5)
    assert doc['num_vertices'] == 16 * 8


def test_the_maneuver_lattice_reports_its_turning_radius(capsys):
    assert main(['sample', DEMO, *CITY, '--graph', 'lattice', '--min-turning-radius', '6',
                 '--json']) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc['settings']['graph_type'] == 'lattice'
    assert doc['settings']['min_turning_radius'] == 6.0 and not doc['settings']['smoothing']
    assert doc['value'] == pytest.approx(1 / 3, abs=1e-9)        # the streets allow 6 m turns
    assert main(['sample', DEMO, *CITY, '--graph', 'lattice', '--min-turning-radius', '6']) == 0
    assert 'maneuver lattice: turning radius 6 m' in capsys.readouterr().out


def test_a_start_heading_is_where_the_lattice_routes_leave_to(capsys):
    lattice = ['--graph', 'lattice', '--min-turning-radius', '4']
    assert main(['sample', DEMO, *CITY, *lattice, '--start-heading', '0', '--json']) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc['value'] >= 1 / 3 - 1e-9
    for route in doc['routes']:                  # eastwards, within half an arc step
        (x0, y0), (x1, y1) = route['points'][:2]
        assert abs(math.atan2(y1 - y0, x1 - x0)) <= ARC_STEP / 2 + 1e-9
    # Facing the depot yard's west wall, 1 m away, with 4 m turns: no way out forward.
    assert main(['sample', DEMO, *CITY, *lattice, '--start-heading', '180']) == 2
    assert 'facing 180 degrees' in capsys.readouterr().err


@pytest.mark.parametrize('extra, message', [
    (['--radius', '0'], 'ambush_radius must be > 0'),
    (['--radius', '4', '--start', '3;20', '--goal', '57,20'], '--start must be X,Y'),
    (['--radius', '4', '--start', '30,30', '--goal', '57,20'], 'start (30.000, 30.000) lies in'),
    (['--radius', '4', '--start', '3,20', '--goal', '99,20'], 'goal (99.000, 20.000) lies outside'),
    (['--radius', '4'], 'give both start and goal'),
    (['--radius', '4', '--graph', 'lattice', '--min-turning-radius', '-1'],
     'min_turning_radius must be > 0'),
])
def test_bad_input_exits_2_with_a_message(capsys, extra, message):
    assert main(['sample', DEMO, *extra]) == 2
    assert message in capsys.readouterr().err


def test_missing_map_file(capsys, tmp_path):
    assert main(['sample', str(tmp_path / 'none.yaml'), '--radius', '1']) == 2
    assert 'cannot read' in capsys.readouterr().err


@pytest.mark.parametrize('kind', ['polygon', 'grid'])
def test_the_cli_plans_what_the_core_plans_with_its_defaults(capsys, tmp_path, kind):
    """One set of defaults: ``sample MAP --radius R --seed S`` gives the core's plan for
    ``SampledGameSettings(ambush_radius=R, seed=S)``: same settings, value and routes."""
    import numpy as np
    from ambush_planner.occupancy import OccupancyGrid
    from ambush_planner.sampled import SampledGameSettings, plan
    if kind == 'polygon':
        path = tmp_path / 'corridor.json'
        corridor(8.0, 4.0).to_json(path)
        world, terminals, extra = corridor(8.0, 4.0), {}, []
    else:
        path = Path(__file__).resolve().parents[2] / 'ambush_planner' / 'data' / 'demo_city.yaml'
        world, terminals = OccupancyGrid.from_yaml(path), {'start': (3.0, 20.0), 'goal': (57.0, 20.0)}
        extra = ['--start', '3,20', '--goal', '57,20']
    radius = 0.8 if kind == 'polygon' else 4.0
    assert main(['sample', str(path), '--radius', str(radius), '--seed', '0', '--json']
                + extra) == 0
    doc = json.loads(capsys.readouterr().out)
    core = plan(world, SampledGameSettings(ambush_radius=radius, seed=0), **terminals)
    assert doc['value'] == pytest.approx(core.value, abs=1e-12)
    assert (doc['exact'] is None) == (core.exact is None)
    if core.result is None:                       # the exact routes: no LP solved
        assert doc['lp_value'] is None
    else:
        assert doc['lp_value'] == pytest.approx(core.lp_value, abs=1e-12)
    assert doc['settings']['robust'] == core.settings.robust
    assert doc['settings']['site_rounds'] == core.settings.site_rounds
    assert len(doc['routes']) == len(core.routes)
    for mine, theirs in zip(doc['routes'], core.routes):
        assert mine['probability'] == pytest.approx(theirs.probability, abs=1e-12)
        assert np.allclose(mine['points'], theirs.points)


def test_a_long_plan_reports_its_stages_on_stderr(capsys):
    from ambush_planner.cli.sample import stderr_progress
    from ambush_planner.progress import SITE_ROUND, Progress
    stderr_progress(quiet=0.0)(Progress(SITE_ROUND, 3, detail='120 sites'))
    stderr_progress(quiet=1e9)(Progress(SITE_ROUND, 4, detail='130 sites'))
    err = capsys.readouterr().err
    assert f'{SITE_ROUND} 3: 120 sites' in err and '130 sites' not in err
