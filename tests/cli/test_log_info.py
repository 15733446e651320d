"""``ambush-planner log-info``: a readable summary of a run log."""
from __future__ import annotations

import json

import pytest
import yaml

from ..ros.maps import OPTIMUM
from ..runlog.helpers import SHIPPED, copy_session, run_cli



def test_the_summary_counts_plans_values_and_dispatches(capsys):
    code, out, _ = run_cli(capsys, 'log-info', str(SHIPPED), '--json')
    doc = json.loads(out)
    assert code == 0 and doc['closed_cleanly'] is True and doc['node'] == '/ambush_planner'
    # The scenario (tests/ros/scenario.py): plans for k = 1 and k = 2, the mission's first plan
    # and its replan, the polygon plan (get_plan shares the k = 1 plan: the same inputs);
    # dispatches: two of the first plan, one each of the k = 2 and polygon plans, get_plan's
    # draw and the mission's two routes.
    assert len(doc['plans']) == 5 and doc['dispatches'] == 7
    assert doc['dispatches_by_service'] == {'dispatch': 4, 'get_plan': 1, 'mission': 2}
    assert sum(p['dispatches'] for p in doc['plans']) == 7
    assert list(doc['missions'].values()) == [['PLANNING', 'DRIVING', 'DRIVING', 'CANCELED']]
    # Values, in file order: from the corridor map's start one ambush gets the optimum 1/4
    # and two get 2/4 (tests/ros/maps.py; the first two plans, and the mission's first plan
    # from the same start); the polygon plan's routes hold against an ambush anywhere, so they
    # cannot beat the continuous optimum 1/l_R = 1/5 (the paper's example, R = 1.3 m,
    # l_R = 5). The replan from mid-route (its safe zone is the driven track) has no closed
    # form.
    values = [p['value'] for p in doc['plans']]
    assert values[:3] == pytest.approx([OPTIMUM, 2 * OPTIMUM, OPTIMUM], abs=1e-9)
    assert 1 / 5 - 1e-9 <= values[4] <= 1
    assert all(p['guaranteed_value'] == p['value'] for p in doc['plans'])
    assert doc['dispatch_seed'] == 12345 and doc['parameters']['graph_spacing'] == 0.5
    assert doc['time_span']['seconds'] > 0
    assert {p['map'].split(':')[0].split(' ')[0] for p in doc['plans']} == {'/map', '/polygon_map'}
    # Site rounds run on polygon maps only (their default); the log says how many ran.
    assert [bool(p['site_rounds']) for p in doc['plans']] == [False] * 4 + [True]


def test_the_text_summary_is_readable(capsys):
    code, out, _ = run_cli(capsys, 'log-info', str(SHIPPED))
    assert code == 0
    assert 'closed cleanly' in out and 'plans: 5' in out and 'dispatches: 7' in out
    assert 'missions: 1' in out and 'DRIVING -> CANCELED' in out
    assert 'route draws: seeded (12345)' in out


def test_reindex_makes_a_killed_session_a_bag_again(capsys, tmp_path):
    session = copy_session(tmp_path / 'log')
    (session / 'metadata.yaml').unlink()
    code, out, _ = run_cli(capsys, 'log-info', str(session))
    assert code == 0 and 'not closed cleanly' in out
    code, out, _ = run_cli(capsys, 'log-info', str(session), '--reindex')
    assert code == 0 and out.startswith(f'wrote {session / "metadata.yaml"}')
    meta = yaml.safe_load((session / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert meta['custom_data']['ambush_planner.closed'] == 'reindexed'
    assert len(meta['relative_file_paths']) == len(list(session.glob('*.mcap')))


def test_a_directory_of_sessions_is_read_whole(capsys, tmp_path):
    one = json.loads(run_cli(capsys, 'log-info', str(SHIPPED), '--json')[1])
    copy_session(tmp_path / 'logs' / 'van_a')
    copy_session(tmp_path / 'logs' / 'van_b')
    code, out, _ = run_cli(capsys, 'log-info', str(tmp_path / 'logs'), '--json')
    both = json.loads(out)
    assert code == 0 and both['dispatches'] == 2 * one['dispatches']
    assert len(both['plans']) == 2 * len(one['plans'])
    code, _, err = run_cli(capsys, 'log-info', str(tmp_path / 'logs' / 'van_a' / 'none'))
    assert code == 2 and 'no such file' in err


def test_the_draw_test_flags_a_stream_that_does_not_follow_its_distribution():
    import numpy as np

    from ambush_planner.cli.log_info import draw_test
    from ambush_planner.routes import sample_index
    probabilities = np.array([0.5, 0.3, 0.15, 0.05])
    rng = np.random.default_rng(3)
    fair = np.bincount([sample_index(probabilities, rng) for _ in range(1000)], minlength=4)
    assert draw_test(fair, probabilities) > 1e-3
    assert draw_test(np.array([1000, 0, 0, 0]), probabilities) < 1e-12      # always route 0
    assert draw_test(np.array([600, 200, 150, 50]), probabilities) < 1e-3   # biased
    assert draw_test(np.array([3, 2, 1, 0]), probabilities) is None         # too few draws
