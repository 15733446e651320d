"""``ambush-planner study --quick``: rows, summary, figures, progress and resuming."""
from __future__ import annotations

import csv
import json

import pytest

from ambush_planner.cli import main
from ambush_planner.sampled.study import StudyConfig, Study


def test_quick_study_writes_csv_summary_and_figures(tmp_path, capsys):
    out = tmp_path / 'study'
    assert main(['study', '--quick', '--out', str(out)]) == 0
    captured = capsys.readouterr()
    rows = list(csv.DictReader(open(out / 'study.csv')))
    expected = len(list(Study(StudyConfig.quick(), out / 'x.csv').runs()))
    assert len(rows) == expected == 10
    assert captured.err.count('\n') >= expected and '[1/10]' in captured.err
    summary = json.loads((out / 'summary.json').read_text())
    assert {level['builder'] for level in summary['levels']} == {'grid', 'rrg'}
    assert set(summary['converged']) == {'grid', 'rrg'}
    # The continuous guarantee is never below 1/l_R where the graph joined source and sink.
    assert all(float(r['guaranteed_ratio']) >= 1 - 1e-9 for r in rows
               if r['guaranteed_ratio'] != 'nan')
    # A row's time is its whole plan: at least the build and the solve it reports.
    assert all(float(r['seconds']) >= float(r['build_seconds']) + float(r['solve_seconds'])
               for r in rows)
    for name in ('fig9_example.png', 'fig10_random.png'):
        assert (out / name).read_bytes()[:4] == b'\x89PNG'
    assert 'within 5 %' in captured.out
    # Resuming a finished study runs nothing new.
    assert main(['study', '--quick', '--out', str(out), '--resume']) == 0
    assert '[1/' not in capsys.readouterr().err
    assert len(list(csv.DictReader(open(out / 'study.csv')))) == expected


def test_study_options_are_validated(tmp_path, capsys):
    assert main(['study', '--quick', '--out', str(tmp_path), '--grid-divisors', '1,x']) == 2
    assert '--grid-divisors' in capsys.readouterr().err
    assert main(['study', '--quick', '--out', str(tmp_path), '--environments', '0']) == 2


def test_the_exactness_study_writes_rows_a_figure_and_a_table(capsys, tmp_path):
    """One environment at R = 1.2 m: a polygon plan and its rasterized grid's (between poses
    near the sides, and inside), each with its value bracketed (guarantee / exposure within
    5 %) and the polygon's exposure exactly 1/l_R."""
    import csv
    from ambush_planner.cli import main
    assert main(['study', '--exactness', '--environments', '1', '--radii', '1.2',
                 '--out', str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert 'polygon' in out and 'grid' in out and 'inside' in out
    with open(tmp_path / 'exactness.csv', newline='') as f:
        rows = {r['map']: r for r in csv.DictReader(f)}
    assert set(rows) == {'polygon', 'grid', 'inside'}
    assert float(rows['polygon']['exposure_ratio']) == pytest.approx(1.0, abs=1e-9)
    for row in rows.values():
        assert 1.0 - 1e-12 <= float(row['guarantee_ratio']) <= 1.05
        # RED's chain is a proven lower bound: no plan's exposure falls below it
        assert float(row['bound_ratio']) >= 1.0 - 1e-9
    assert float(rows['polygon']['chain']) == float(rows['polygon']['l_R'])
    assert (tmp_path / 'exactness.png').read_bytes()[:4] == b'\x89PNG'


def test_the_exactness_study_runs_one_map_kind_and_refuses_others(tmp_path):
    import csv
    from ambush_planner.cli import main
    assert main(['study', '--exactness', '--environments', '1', '--radii', '1.2',
                 '--maps', 'grid', '--out', str(tmp_path)]) == 0
    with open(tmp_path / 'exactness.csv', newline='') as f:
        assert [r['map'] for r in csv.DictReader(f)] == ['grid']
    assert main(['study', '--exactness', '--maps', 'grids', '--out', str(tmp_path)]) == 2
