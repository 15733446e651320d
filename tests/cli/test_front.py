"""``ambush-planner front``: the demo city's three breakpoints as JSON, CSV, a figure and text;
``sample --max-length-ratio`` keeps the budget and reports the lengths."""
from __future__ import annotations

import csv
import json
from importlib.resources import files

import pytest

from ambush_planner.cli import main

DEMO = str(files('ambush_planner') / 'data' / 'demo_city.yaml')
CITY = ['--radius', '4', '--start', '3,20', '--goal', '57,20']


def test_json_csv_and_figure_of_the_demo_city_front(capsys, tmp_path):
    plot, table = tmp_path / 'front.png', tmp_path / 'front.csv'
    assert main(['front', DEMO, *CITY, '--json', '--plot', str(plot), '--csv', str(table)]) == 0
    doc = json.loads(capsys.readouterr().out)
    points = doc['points']
    # Three streets more than 2R apart (tests/sampled/test_front.py derives the values).
    assert [p['value'] for p in points] == pytest.approx([1, 1 / 2, 1 / 3], abs=1e-9)
    assert points[0]['max_length'] == pytest.approx(doc['shortest_length'])
    assert points[0]['length_ratio'] == pytest.approx(1.0)
    assert all(p['expected_length'] <= p['max_length'] * (1 + 1e-9) for p in points)
    assert doc['exact'] is True
    with table.open() as f:
        rows = list(csv.DictReader(f))
    assert [float(r['expected_length']) for r in rows] == \
        pytest.approx([p['expected_length'] for p in points])
    assert plot.read_bytes()[:4] == b'\x89PNG'


def test_text_front_and_a_budgeted_sample(capsys):
    assert main(['front', DEMO, *CITY]) == 0
    out = capsys.readouterr().out
    assert 'exact breakpoints' in out and '0.333333' in out
    assert main(['sample', DEMO, *CITY, '--max-length-ratio', '1.1', '--json']) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc['expected_length'] <= 1.1 * doc['shortest_length'] * (1 + 1e-9)
    assert 1 / 3 < doc['value'] < 1
    assert doc['settings']['max_length_ratio'] == 1.1
    assert main(['sample', DEMO, *CITY]) == 0
    assert 'expected route length' in capsys.readouterr().out


def test_bad_budget_and_solve_count_exit_2(capsys):
    assert main(['sample', DEMO, *CITY, '--max-length-ratio', '0.9']) == 2
    assert 'max_length_ratio' in capsys.readouterr().err
    assert main(['front', DEMO, *CITY, '--max-solves', '1']) == 2
    assert 'max_solves' in capsys.readouterr().err
