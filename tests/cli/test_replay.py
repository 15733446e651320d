"""``ambush-planner replay``: the shipped log (recorded by the real node) replays in CI."""
from __future__ import annotations

import json
import subprocess
import sys

import pytest
from rclpy.serialization import serialize_message

from ambush_planner.ros.conversions import occupancy_grid_msg

from ..ros.maps import TOP_ROADBLOCK, corridor_map
from ..runlog.helpers import (SHIPPED, SHIPPED_CHECK, copy_session, exact_on_shipped_cpu,
                              rewrite, run_cli)


@exact_on_shipped_cpu
def test_the_shipped_log_replays_with_zero_mismatches(capsys):
    code, out, _ = run_cli(capsys, 'replay', str(SHIPPED), '--json')
    doc = json.loads(out)
    assert code == 0 and doc['ok'] and doc['mismatches'] == 0
    # five plans and seven draws (see tests/cli/test_log_info.py), the replan with its safe zones
    assert len(doc['plans']) == 5 and len(doc['plan_route_calls']) >= 3
    assert len(doc['dispatches']) == 7 and doc['draw_sequence']['ok']
    for plan in doc['plans']:
        assert plan['replayed_value'] == plan['value']             # bit for bit


def test_the_shipped_log_is_small():
    # ~200 kB: five plans and seven draws, each file with its schemas (256 KiB leaves room)
    assert sum(p.stat().st_size for p in SHIPPED.iterdir()) < 256 * 1024


@exact_on_shipped_cpu
def test_the_text_report_says_what_was_checked(capsys):
    code, out, _ = run_cli(capsys, 'replay', str(SHIPPED))
    assert code == 0
    assert out.count(': ok') >= 12 and out.strip().endswith('result: reproduced, no mismatch')


def test_a_single_plan_file_replays_on_its_own(capsys):
    plan_file = next(SHIPPED.glob('*_plan_0*.mcap'))
    code, out, _ = run_cli(capsys, 'replay', str(plan_file), '--check', SHIPPED_CHECK)
    assert code == 0 and '1 plans' in out


def test_a_log_whose_map_was_altered_exits_1(capsys, tmp_path):
    session = copy_session(tmp_path / 'log')
    # Only the bottom corridor left: 1/2 where the log says 1/4 (tests/runlog/test_replay.py).
    closed = serialize_message(occupancy_grid_msg(corridor_map(closed=True,
                                                               blocks=(TOP_ROADBLOCK,))))
    plan_file = next(session.glob('*_plan_0001-*.mcap'))
    rewrite(plan_file, lambda topic, data: closed if topic == '/map' else data)
    code, out, _ = run_cli(capsys, 'replay', str(session))
    assert code == 1
    assert 'MISMATCH map digest' in out and 'MISMATCH value: logged 0.25' in out
    assert 'mismatch(es)' in out.splitlines()[-1]


def test_a_truncated_file_exits_2_with_a_clear_message(capsys, tmp_path):
    session = copy_session(tmp_path / 'log')
    plan_file = next(session.glob('*_plan_0002-*.mcap'))
    plan_file.write_bytes(plan_file.read_bytes()[:len(plan_file.read_bytes()) // 2])
    code, out, err = run_cli(capsys, 'replay', str(session))
    assert code == 2 and out == ''
    assert f'{plan_file.name}: the MCAP file is truncated' in err
    assert 'Traceback' not in err


@pytest.mark.parametrize('content', [b'', b'garbage, not MCAP'])
def test_a_file_that_is_not_a_log_exits_2(capsys, tmp_path, content):
    path = tmp_path / 'x.mcap'
    path.write_bytes(content)
    code, _, err = run_cli(capsys, 'replay', str(path))
    assert code == 2 and 'not an MCAP file' in err


def test_a_missing_log_exits_2(capsys, tmp_path):
    code, _, err = run_cli(capsys, 'replay', str(tmp_path / 'nowhere'))
    assert code == 2 and 'no such file or directory' in err


def test_a_file_left_half_written_by_a_crash_is_noted_not_fatal(capsys, tmp_path):
    session = copy_session(tmp_path / 'log')
    (session / 'metadata.yaml').unlink()
    (session / '000099_dispatch_000099.mcap.part').write_bytes(b'\x89MCAP0\r\n')
    code, out, _ = run_cli(capsys, 'replay', str(session), '--check', SHIPPED_CHECK)
    assert code == 0
    assert 'note: 1 file(s) were being written' in out and 'not closed cleanly' in out


def test_offline_replay_does_not_import_rclpy():
    code = ('import sys\nfrom ambush_planner.cli import main\n'
            f'code = main(["replay", {str(SHIPPED)!r}, "--check", {SHIPPED_CHECK!r}])\n'
            'assert "rclpy" not in sys.modules, "rclpy was imported"\nsys.exit(code)\n')
    done = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr


def test_publish_waits_the_logged_gaps_divided_by_the_rate():
    """``--publish --rate R``: each map and request of the shipped log is played the logged gap
    after the one before, divided by R (0: no waiting)."""
    from ambush_planner.ros.log_player import timeline, waits
    from ambush_planner.runlog import read_log
    events = timeline(read_log(SHIPPED))
    times = [e.time_ns for e in events]
    assert len(events) >= 5 and times == sorted(times)
    gaps = [0.0] + [(b - a) / 1e9 for a, b in zip(times, times[1:])]
    assert waits(events, 1.0) == gaps
    assert waits(events, 4.0) == [g / 4 for g in gaps]
    assert waits(events, 0.0) == [0.0] * len(events)
    assert sum(waits(events, 0.5)) == pytest.approx((times[-1] - times[0]) / 1e9 * 2)
    with pytest.raises(ValueError, match='rate'):
        waits(events, -1.0)


@pytest.mark.parametrize('flags', [['--rate', '-1'], ['--timeout', '0']])
def test_publish_refuses_a_negative_rate_or_no_timeout(capsys, flags):
    code, _, err = run_cli(capsys, 'replay', str(SHIPPED), '--publish', *flags)
    assert code == 2 and '--rate must be >= 0 and --timeout > 0' in err
