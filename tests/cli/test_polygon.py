"""``ambush-planner polygon``: output, figure and bad input (exit code 2)."""
import json

import pytest

from ambush_planner.cli import main
from ambush_planner.environments import corridor_with_hole, paper_example


@pytest.fixture
def paper_json(tmp_path):
    path = tmp_path / 'paper.json'
    paper_example().to_json(path)
    return path


def write(tmp_path, doc):
    path = tmp_path / 'env.json'
    path.write_text(json.dumps(doc))
    return path


def test_json_output(paper_json, capsys):
    assert main(['polygon', str(paper_json), '--radius', '1.3', '--json']) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc['l_R'] == 5 and doc['value'] == 0.2 and doc['value_fraction'] == '1/5'
    assert doc['separation_ok'] is True and doc['optimal'] is True
    assert len(doc['ambush_points']) == 5 and len(doc['blue_routes']) == 5
    assert doc['routes_found'] == 5 and doc['min_route_separation'] > 2.6
    assert doc['cut_counts'] == [3, 2] and doc['cut_nodes'] == ['top', '2', 'bottom']
    assert all(len(seg) == 2 and all(len(p) == 2 for p in seg) for seg in doc['cut'])
    assert all(len(p) == 2 for route in doc['blue_routes'] for p in route)


def test_text_output_and_plot(tmp_path, capsys):
    env = tmp_path / 'corridor.json'
    corridor_with_hole(10, 6, (4, 2, 6, 3)).to_json(env)
    png = tmp_path / 'out.png'
    assert main(['polygon', str(env), '-R', '0.5', '--plot', str(png)]) == 0
    out = capsys.readouterr().out
    assert 'l_R = 5' in out and 'game value: 1/5' in out and 'optimal (both strategies checked): yes' in out
    assert png.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'


def test_no_routes(paper_json, capsys):
    assert main(['polygon', str(paper_json), '--radius', '1.3', '--no-routes', '--json']) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc['blue_routes'] == [] and doc['optimal'] is False and doc['separation_ok'] is True


@pytest.mark.parametrize('radius', ['0', '-1', 'nan', 'inf', '-0.0'])
def test_bad_radius(paper_json, capsys, radius):
    assert main(['polygon', str(paper_json), f'--radius={radius}']) == 2
    assert 'radius R must be a finite number > 0' in capsys.readouterr().err


GOOD = {'boundary': [[0, 0], [10, 0], [10, 6], [0, 6]], 'holes': [],
        'source': [[0, 0], [0, 6]], 'sink': [[10, 0], [10, 6]]}


@pytest.mark.parametrize('change, message', [
    ({'boundary': [[0, 0], [10, 6], [10, 0], [0, 6]]}, 'not a simple polygon'),
    ({'holes': [[[1, 1], [2, 2], [2, 1], [1, 2]]]}, 'hole 0 is not a simple polygon'),
    ({'holes': [[[8, 1], [12, 1], [12, 2]]]}, 'not inside the boundary'),
    ({'source': [[1, 1], [1, 5]]}, 'source segment does not lie on the boundary'),
    ({'sink': [[0, 0], [0, 3]]}, 'must be disjoint'),
    ({'source': [[0, 0]]}, 'source must be a segment'),
    ({'boundary': [[0, 0], [1, 'x'], [0, 1]]}, 'two numbers'),
])
def test_bad_environment(tmp_path, capsys, change, message):
    path = write(tmp_path, {**GOOD, **change})
    assert main(['polygon', str(path), '--radius', '1']) == 2
    err = capsys.readouterr().err
    assert err.startswith('ambush-planner polygon: error:') and message in err


def test_missing_or_broken_file(tmp_path, capsys):
    assert main(['polygon', str(tmp_path / 'nope.json'), '--radius', '1']) == 2
    assert 'cannot read' in capsys.readouterr().err
    broken = tmp_path / 'broken.json'
    broken.write_text('{"boundary": ')
    assert main(['polygon', str(broken), '--radius', '1']) == 2
    assert 'not valid JSON' in capsys.readouterr().err


def test_closed_environment(tmp_path, capsys):
    path = write(tmp_path, {**GOOD, 'holes': [[[4, 0], [6, 0], [6, 6], [4, 6]]]})
    assert main(['polygon', str(path), '--radius', '1']) == 2
    assert 'no passage from source to sink' in capsys.readouterr().err


def test_radius_is_required(paper_json, capsys):
    with pytest.raises(SystemExit) as exc:
        main(['polygon', str(paper_json)])
    assert exc.value.code == 2
