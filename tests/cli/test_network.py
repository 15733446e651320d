"""``ambush-planner network``: JSON output, readable summary, exit code 2 on bad input."""
import json
import subprocess
import sys

import networkx as nx
import pytest

from ambush_planner.cli import main

from ..games import fig1_graph


@pytest.fixture
def fig1_file(tmp_path):
    g = fig1_graph()
    g.graph.update(source=1, sink=7)
    path = tmp_path / 'fig1.json'
    path.write_text(json.dumps(nx.node_link_data(g, edges='edges')))
    return path


def test_json_output(fig1_file, capsys):
    assert main(['network', str(fig1_file), '--json']) == 0
    doc = json.loads(capsys.readouterr().out)
    assert set(doc) == {'value', 'kappa', 'blue', 'red', 'routes', 'certificate'}
    assert doc['value'] == pytest.approx(0.5, abs=1e-12)
    assert doc['kappa'] == 2
    assert {r['node']: r['probability'] for r in doc['red']} == pytest.approx({5: 0.5, 6: 0.5})
    assert sum(r['probability'] for r in doc['routes']) == pytest.approx(1.0)
    assert all(r['nodes'][0] == 1 and r['nodes'][-1] == 7 for r in doc['routes'])
    assert all(e['probability'] > 0 for e in doc['blue'])
    assert doc['certificate']['gap'] <= 1e-7


def test_lp_method_still_reports_kappa_for_uniform_rewards(fig1_file, capsys):
    assert main(['network', str(fig1_file), '--json', '--method', 'lp']) == 0
    assert json.loads(capsys.readouterr().out)['kappa'] == 2


def test_non_uniform_rewards_give_null_kappa(tmp_path, capsys):
    g = fig1_graph()
    nx.set_node_attributes(g, {3: 2.0}, 'reward')
    path = tmp_path / 'g.json'
    path.write_text(json.dumps(nx.node_link_data(g, edges='links')))
    assert main(['network', str(path), '--source', '1', '--sink', '7', '--json']) == 0
    assert json.loads(capsys.readouterr().out)['kappa'] is None


def test_readable_summary(fig1_file, capsys):
    assert main(['network', str(fig1_file), '--ambushes', '2']) == 0
    out = capsys.readouterr().out
    assert 'game value: 1 ' in out and 'BLUE routes' in out and 'RED' in out


@pytest.mark.parametrize('args, words', [
    (['--source', '99'], "source '99' is not a node"),
    (['--ambushes', '0'], '--ambushes must be >= 1'),
    (['--source', '7', '--sink', '1'], 'no path'),
])
def test_bad_input_exits_2_with_a_message(fig1_file, capsys, args, words):
    assert main(['network', str(fig1_file)] + args) == 2
    err = capsys.readouterr().err
    assert words in err and 'Traceback' not in err


def test_negative_and_nan_rewards_exit_2(tmp_path, capsys):
    for bad in (-1.0, float('nan')):
        g = fig1_graph()
        nx.set_node_attributes(g, {3: bad}, 'reward')
        path = tmp_path / 'bad.json'
        path.write_text(json.dumps(nx.node_link_data(g, edges='edges')))
        assert main(['network', str(path), '--source', '1', '--sink', '7']) == 2
        assert 'reward of node 3' in capsys.readouterr().err


def test_missing_source_attribute_exits_2(tmp_path, capsys):
    path = tmp_path / 'g.json'
    path.write_text(json.dumps(nx.node_link_data(fig1_graph(), edges='edges')))
    assert main(['network', str(path)]) == 2
    assert 'no --source given' in capsys.readouterr().err


def test_console_script_runs_as_a_process(fig1_file):
    out = subprocess.run([sys.executable, '-m', 'ambush_planner.cli', 'network', str(fig1_file),
                          '--json'], capture_output=True, text=True, check=True).stdout
    assert json.loads(out)['value'] == pytest.approx(0.5)
