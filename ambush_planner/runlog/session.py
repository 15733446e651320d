"""A session directory: one node run, one complete MCAP file per record (see the layout).

:class:`SessionWriter` is synchronous and single-threaded (the node calls it from one writer
thread). It numbers the files, adds the records every file carries, and on :meth:`close`
writes rosbag2's ``metadata.yaml`` listing them all, which makes the directory a rosbag2 bag
(``ros2 bag info``/``play``, rosbags). A session without ``metadata.yaml`` was not closed
cleanly (the node was killed); every ``.mcap`` in it is still complete, and
:func:`reindex` writes the missing ``metadata.yaml`` from them.
"""
from __future__ import annotations

import functools
import hashlib
import importlib.metadata
import os
import platform
import time
from collections.abc import Mapping, Sequence
from pathlib import Path

from mcap.reader import make_reader

from . import records
from .atomic import DIRECTORY_MODE
from .bag_metadata import FileSummary, TopicSummary, write_metadata_yaml
from .definitions import MessageDefinitions
from .errors import RunLogError, UnreadableLogError
from .layout import (FILE_EXTENSION, FILE_RECORD, FORMAT_VERSION, SESSION, SESSION_RECORD,
                     VERSIONS_RECORD, file_name)
from .mcap_file import LogMessage, write_mcap
from .qos import parse_profiles
from .reader import read_file

#: Python distributions whose versions every file records.
DISTRIBUTIONS = ('ambush_planner', 'numpy', 'scipy', 'shapely', 'networkx', 'mcap',
                 'mcap-ros2-support', 'ros-rclpy', 'ros-rmw-fastrtps-cpp')


def software_versions() -> dict[str, str]:
    """Versions of Python and of the distributions that make a plan (``''``: not installed),
    ``ambush_planner_source``: a digest of the package's sources, which changes with the code
    even when the version number does not, and ``cpu``: :func:`cpu_kernels` (a replay notes
    each that differs)."""
    versions = {'python': platform.python_version()}
    for name in DISTRIBUTIONS:
        try:
            versions[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            versions[name] = ''
    versions['ambush_planner_source'] = source_digest()
    versions['cpu'] = cpu_kernels()
    return versions


def cpu_kernels() -> str:
    """The machine and the vector extensions numpy dispatches to on this CPU, e.g.
    ``x86_64 X86_V3 X86_V4``: numpy and its BLAS choose kernels by CPU, and another kernel may
    round differently, so a degenerate LP may settle on another optimal vertex."""
    try:
        from numpy._core import _multiarray_umath as umath
        found = [name for name in umath.__cpu_dispatch__ if umath.__cpu_features__.get(name)]
    except (ImportError, AttributeError):        # numpy's layout changed: the machine alone
        found = []
    return ' '.join([platform.machine(), *found])


@functools.cache
def source_digest() -> str:
    """:func:`tree_digest` of the installed ``ambush_planner`` package."""
    return tree_digest(Path(__file__).resolve().parent.parent)


def tree_digest(root: Path) -> str:
    """The first 16 hex digits of the SHA-256 of every ``.py`` file under ``root`` (relative
    paths and contents, in sorted order)."""
    digest = hashlib.sha256()
    for path in sorted(root.rglob('*.py')):
        digest.update(path.relative_to(root).as_posix().encode() + b'\0')
        digest.update(path.read_bytes() + b'\0')
    return digest.hexdigest()[:16]


def ros_distro() -> str:
    return os.environ.get('ROS_DISTRO', '')


def new_session_directory(log_dir: str | Path, node_name: str, started_ns: int) -> Path:
    """Create ``<log_dir>/<node>_<UTC start>_<pid>/`` (``~`` expanded; parents created), readable
    by its owner only."""
    root = Path(log_dir).expanduser()
    try:
        root.mkdir(parents=True, exist_ok=True, mode=DIRECTORY_MODE)
    except OSError as exc:
        raise RunLogError(f'cannot create the log directory {root}: {exc.strerror} (set the '
                          'log_dir parameter to a writable directory, or to "" to disable '
                          'logging)') from None
    stamp = time.strftime('%Y%m%dT%H%M%SZ', time.gmtime(started_ns / 1e9))
    base = f'{node_name.strip("/").replace("/", "_") or "node"}_{stamp}_{os.getpid()}'
    for attempt in range(1, 1000):
        directory = root / (base if attempt == 1 else f'{base}-{attempt}')
        try:
            directory.mkdir(mode=DIRECTORY_MODE)
            directory.chmod(DIRECTORY_MODE)          # whatever the umask
            return directory
        except FileExistsError:
            continue
        except OSError as exc:
            raise RunLogError(f'cannot create the session directory {directory}: '
                              f'{exc.strerror}') from None
    raise RunLogError(f'cannot find a free session directory name under {root}')


class SessionWriter:
    """Writes the files of one session in ``directory`` (see the module docstring)."""

    def __init__(self, directory: Path, session: records.SessionInfo,
                 versions: Mapping[str, str], definitions: MessageDefinitions | None = None,
                 library: str = '') -> None:
        self.directory = directory
        self.session = session
        self.versions = dict(versions)
        self.definitions = definitions or MessageDefinitions()
        self.library = library or f'ambush_planner {self.versions.get("ambush_planner", "")}'
        self.files: list[FileSummary] = []
        self._sequence = 0
        self._closed = False

    @property
    def name(self) -> str:
        return self.directory.name

    def write(self, kind: str, ident: str, messages: Sequence[LogMessage],
              extra: Mapping[str, Mapping[str, str]], now_ns: int) -> Path:
        """Write one file of ``kind`` with ``messages`` and the ``extra`` metadata records."""
        if self._closed:
            raise RunLogError(f'session {self.directory} is closed')
        path = self.directory / file_name(self._sequence, kind, ident)
        common = {FILE_RECORD: records.encode(records.FileInfo(kind, FORMAT_VERSION, self.name,
                                                                self._sequence)),
                  SESSION_RECORD: records.encode(self.session),
                  VERSIONS_RECORD: dict(self.versions)}
        summary = write_mcap(path, messages, {**common, **extra}, self.definitions,
                             library=self.library, written_ns=now_ns, ros_distro=ros_distro())
        self._sequence += 1
        self.files.append(summary)
        return path

    def start(self, parameters: Mapping[str, Mapping[str, str]], now_ns: int) -> Path:
        """Write the ``session`` file (no messages)."""
        return self.write(SESSION, '', [], parameters, now_ns)

    def close(self, now_ns: int) -> Path:
        """Write ``metadata.yaml`` (the session was closed cleanly); no file may follow."""
        self._closed = True
        return write_metadata_yaml(self.directory, self.files, ros_distro=ros_distro(),
                                   custom_data=closing_data(self.session, now_ns, 'clean'))


def closing_data(session: records.SessionInfo, ended_ns: int, how: str) -> dict[str, str]:
    """``custom_data`` of ``metadata.yaml``: how the session ended (``clean`` or ``reindexed``)."""
    return {'ambush_planner.node': session.node, 'ambush_planner.closed': how,
            'ambush_planner.started_ns': str(session.started_ns),
            'ambush_planner.ended_ns': str(ended_ns)}


def file_summary(path: Path) -> FileSummary:
    """The summary of an existing run-log MCAP file (from its summary section)."""
    read_file(path)                                  # raises if the file is not complete
    with open(path, 'rb') as stream:
        summary = make_reader(stream).get_summary()
    if summary is None or summary.statistics is None:
        raise UnreadableLogError(f'{path}: the MCAP file has no summary section')
    stats = summary.statistics
    topics = []
    for channel_id, channel in summary.channels.items():
        schema = summary.schemas.get(channel.schema_id)
        qos = parse_profiles(channel.metadata.get('offered_qos_profiles', ''))
        topics.append(TopicSummary(channel.topic, schema.name if schema else '', qos,
                                   channel.metadata.get('topic_type_hash', ''),
                                   stats.channel_message_counts.get(channel_id, 0)))
    start = stats.message_start_time if stats.message_count else path.stat().st_mtime_ns
    return FileSummary(path, tuple(topics), start,
                       stats.message_end_time - start if stats.message_count else 0)


def reindex(directory: Path) -> Path:
    """Write ``metadata.yaml`` for every complete ``.mcap`` of a session (after a crash)."""
    paths = sorted(directory.glob('*' + FILE_EXTENSION))
    if not paths:
        raise RunLogError(f'{directory}: no {FILE_EXTENSION} files to index')
    summaries = [file_summary(p) for p in paths]
    session = read_file(paths[0]).session
    ended = max(s.starting_time_ns + s.duration_ns for s in summaries)
    return write_metadata_yaml(directory, summaries, ros_distro=ros_distro(),
                               custom_data=closing_data(session, ended, 'reindexed'))

