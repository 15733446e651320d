"""Session directories of complete MCAP files in rosbag2's layout: writing, reading, crashes."""
from __future__ import annotations

import pytest
import yaml
from mcap.reader import make_reader
from rclpy.serialization import serialize_message
from rosbags.highlevel import AnyReader

from ambush_planner.ros.conversions import occupancy_grid_msg, path_msg
from ambush_planner.runlog import LATCHED, RELIABLE, LogMessage, SessionWriter, read_file, reindex
from ambush_planner.runlog.atomic import atomic_file
from ambush_planner.runlog.errors import LogWriteError, RunLogError, UnreadableLogError
from ambush_planner.runlog.layout import BAG_METADATA, DISPATCH, OCCUPANCY_GRID, PATH, PLAN
from ambush_planner.runlog.reader import log_paths
from ambush_planner.runlog.records import SessionInfo
from ambush_planner.runlog.session import new_session_directory, software_versions

from ..disk import fill, make_room
from ..ros.maps import corridor_map
from .helpers import copy_session, run_cli

T0 = 1_700_000_000_000_000_000


def messages() -> list[LogMessage]:
    grid = serialize_message(occupancy_grid_msg(corridor_map()))
    path = serialize_message(path_msg([[1.0, 5.0], [15.0, 5.0]], 'map'))
    return [LogMessage('/map', OCCUPANCY_GRID, LATCHED, grid, T0, T0),
            LogMessage('/ambush_planner/dispatched_path', PATH, RELIABLE, path, T0 + 10, T0 + 10)]


@pytest.fixture
def session(tmp_path):
    directory = new_session_directory(tmp_path / 'logs', '/ambush_planner', T0)
    writer = SessionWriter(directory, SessionInfo('/ambush_planner', T0, 7), software_versions())
    writer.start({}, T0)
    map_message, path_message = messages()
    writer.write(PLAN, 'p1', [map_message], {}, T0 + 1)
    writer.write(DISPATCH, '000001', [path_message], {}, T0 + 11)
    writer.close(T0 + 20)
    return directory


def test_files_are_numbered_complete_and_listed_in_metadata_yaml(session):
    names = sorted(p.name for p in session.iterdir())
    assert names == ['000000_session.mcap', '000001_plan_p1.mcap', '000002_dispatch_000001.mcap',
                     BAG_METADATA]
    info = yaml.safe_load((session / BAG_METADATA).read_text())['rosbag2_bagfile_information']
    assert info['version'] == 9 and info['storage_identifier'] == 'mcap'
    assert info['relative_file_paths'] == names[:3]
    assert info['message_count'] == 2
    assert info['starting_time'] == {'nanoseconds_since_epoch': T0}
    assert info['duration'] == {'nanoseconds': 10}
    topics = {t['topic_metadata']['name']: t for t in info['topics_with_message_count']}
    grid = topics['/map']['topic_metadata']
    assert grid['type'] == OCCUPANCY_GRID and grid['serialization_format'] == 'cdr'
    assert grid['offered_qos_profiles'][0]['durability'] == 'transient_local'
    assert grid['type_description_hash'].startswith('RIHS01_')
    assert info['custom_data']['ambush_planner.closed'] == 'clean'


def test_each_file_is_in_rosbag2s_mcap_layout(session):
    with open(session / '000001_plan_p1.mcap', 'rb') as stream:
        reader = make_reader(stream)
        assert reader.get_header().profile == 'ros2'
        summary = reader.get_summary()
        (schema,) = summary.schemas.values()
        (channel,) = summary.channels.values()
        records = {m.name: m.metadata for m in reader.iter_metadata()}
    assert schema.name == OCCUPANCY_GRID and schema.encoding == 'ros2msg'
    assert b'MSG: nav_msgs/MapMetaData' in schema.data
    assert channel.message_encoding == 'cdr'
    (qos,) = yaml.safe_load(channel.metadata['offered_qos_profiles'])
    assert (qos['history'], qos['depth'], qos['reliability'], qos['durability']) == \
        ('keep_last', 1, 'reliable', 'transient_local')
    assert channel.metadata['topic_type_hash'].startswith('RIHS01_')
    bag = yaml.safe_load(records['rosbag2']['serialized_metadata'])
    assert bag['relative_file_paths'] == ['000001_plan_p1.mcap'] and bag['message_count'] == 1


def test_the_reader_decodes_what_was_written(session):
    f = read_file(session / '000001_plan_p1.mcap')
    assert f.info.kind == PLAN and f.info.sequence == 1 and f.session.dispatch_seed == 7
    (m,) = f.messages
    assert m.type == OCCUPANCY_GRID and m.log_time_ns == T0
    assert list(m.value.data) == corridor_map().data.ravel().tolist()


def test_rosbags_reads_the_session_as_a_rosbag2_bag(session):
    with AnyReader([session]) as reader:
        types = {c.topic: c.msgtype for c in reader.connections}
        assert types == {'/map': OCCUPANCY_GRID, '/ambush_planner/dispatched_path': PATH}
        decoded = [(c.topic, reader.deserialize(raw, c.msgtype))
                   for c, _, raw in reader.messages()]
    assert decoded[0][1].info.width == corridor_map().width
    assert decoded[1][1].poses[-1].pose.position.x == 15.0


def test_a_truncated_file_is_unreadable_with_a_clear_message(session):
    path = session / '000001_plan_p1.mcap'
    path.write_bytes(path.read_bytes()[:-40])
    with pytest.raises(UnreadableLogError, match='000001_plan_p1.mcap.*truncated'):
        read_file(path)


@pytest.mark.parametrize('data, message', [(b'not an mcap at all', 'not an MCAP file'),
                                           (b'', 'not an MCAP file')])
def test_other_files_are_unreadable(tmp_path, data, message):
    path = tmp_path / 'x.mcap'
    path.write_bytes(data)
    with pytest.raises(UnreadableLogError, match=message):
        read_file(path)


def test_an_mcap_file_that_is_not_a_run_log_is_named_so(tmp_path):
    from mcap.writer import Writer
    path = tmp_path / 'other.mcap'
    with open(path, 'wb') as stream:
        writer = Writer(stream)
        writer.start()
        writer.finish()
    with pytest.raises(UnreadableLogError, match='not an ambush_planner run log'):
        read_file(path)


def test_a_failed_write_leaves_nothing(tmp_path):
    with pytest.raises(RuntimeError):
        with atomic_file(tmp_path / 'f.mcap') as stream:
            stream.write(b'half')
            raise RuntimeError('disk full')
    assert list(tmp_path.iterdir()) == []


def test_a_killed_session_has_complete_files_and_reindex_restores_the_bag(session):
    (session / BAG_METADATA).unlink()
    (session / '000003_dispatch_000002.mcap.part').write_bytes(b'\x89MCAP0\r\nhalf')
    files, partial, closed = log_paths(session)
    assert closed is False and [p.name for p in partial] == ['000003_dispatch_000002.mcap.part']
    assert len(files) == 3
    reindex(session)
    info = yaml.safe_load((session / BAG_METADATA).read_text())['rosbag2_bagfile_information']
    assert info['custom_data']['ambush_planner.closed'] == 'reindexed'
    assert info['message_count'] == 2 and len(info['relative_file_paths']) == 3
    with AnyReader([session]) as reader:
        assert len(list(reader.messages())) == 2


def test_session_directories_are_unique(tmp_path):
    a = new_session_directory(tmp_path, '/ns/ambush_planner', T0)
    b = new_session_directory(tmp_path, '/ns/ambush_planner', T0)
    assert a != b and a.name.startswith('ns_ambush_planner_') and b.name.endswith('-2')


def test_an_unusable_log_dir_is_a_clear_error(tmp_path):
    (tmp_path / 'file').write_text('')
    with pytest.raises(RunLogError, match='log_dir'):
        new_session_directory(tmp_path / 'file' / 'logs', '/ambush_planner', T0)


def test_a_closed_session_takes_no_more_files(session):
    writer = SessionWriter(session, SessionInfo('/ambush_planner', T0, None), {})
    writer.close(T0)
    with pytest.raises(RunLogError, match='closed'):
        writer.write(PLAN, 'late', [], {}, T0)


def test_the_source_digest_changes_with_the_code(tmp_path):
    from ambush_planner.runlog.session import tree_digest
    (tmp_path / 'pkg').mkdir()
    (tmp_path / 'pkg' / 'a.py').write_text('x = 1\n')
    before = tree_digest(tmp_path)
    assert software_versions()['ambush_planner_source'] and len(before) == 16
    (tmp_path / 'pkg' / 'a.py').write_text('x = 2\n')
    assert tree_digest(tmp_path) != before
    (tmp_path / 'pkg' / 'a.py').write_text('x = 1\n')
    assert tree_digest(tmp_path) == before
    (tmp_path / 'pkg' / 'b.py').write_text('')
    assert tree_digest(tmp_path) != before


def test_run_logs_are_readable_by_their_owner_only(session):
    assert session.stat().st_mode & 0o777 == 0o700
    assert {p.stat().st_mode & 0o777 for p in session.iterdir()} == {0o600}


def test_a_full_disk_fails_the_write_with_the_reason_and_leaves_no_part_file(small_disk):
    directory = new_session_directory(small_disk / 'logs', '/ambush_planner', T0)
    writer = SessionWriter(directory, SessionInfo('/ambush_planner', T0, 7), software_versions())
    writer.start({}, T0)
    fill(small_disk)
    with pytest.raises(LogWriteError, match=r'No space left on device \(0\.0 MiB free\)'):
        writer.write(PLAN, 'p1', [messages()[0]], {}, T0 + 1)
    assert sorted(p.name for p in directory.iterdir()) == ['000000_session.mcap']
    make_room(small_disk)
    writer.write(PLAN, 'p1', [messages()[0]], {}, T0 + 1)     # room again: it writes
    assert read_file(directory / '000001_plan_p1.mcap').info.kind == PLAN


def test_reindex_on_a_full_disk_says_so_without_a_traceback(session, small_disk, capsys):
    copy = copy_session(small_disk / 'log', session)
    (copy / BAG_METADATA).unlink()
    fill(small_disk)
    code, out, err = run_cli(capsys, 'log-info', str(copy), '--reindex')
    assert code == 2 and out == ''
    assert err.startswith('ambush-planner log-info: error: cannot write') and 'MiB free' in err
    assert 'Traceback' not in err and len(err.strip().splitlines()) == 1


def test_a_group_commit_shows_its_files_only_once_they_are_all_durable(tmp_path):
    from ambush_planner.runlog.atomic import group_commit
    with group_commit():
        for name in ('a', 'b'):
            with atomic_file(tmp_path / name) as stream:
                stream.write(name.encode())
        assert sorted(p.name for p in tmp_path.iterdir()) == ['a.part', 'b.part']
    assert sorted(p.name for p in tmp_path.iterdir()) == ['a', 'b']
    assert (tmp_path / 'b').read_bytes() == b'b' and oct((tmp_path / 'a').stat().st_mode)[-3:] == '600'
    # A block that fails leaves none of its files.
    with pytest.raises(RuntimeError):
        with group_commit():
            with atomic_file(tmp_path / 'c') as stream:
                stream.write(b'c')
            raise RuntimeError('stop')
    assert sorted(p.name for p in tmp_path.iterdir()) == ['a', 'b']


def test_a_file_that_fails_in_a_group_leaves_the_others(tmp_path):
    from ambush_planner.runlog.atomic import group_commit
    with group_commit():
        with atomic_file(tmp_path / 'ok') as stream:
            stream.write(b'1')
        with pytest.raises(LogWriteError):
            with atomic_file(tmp_path / 'missing' / 'x') as stream:
                stream.write(b'2')
    assert [p.name for p in tmp_path.iterdir()] == ['ok']
