"""Read run logs without ROS: MCAP via ``mcap``, CDR via ``mcap_ros2`` (no rclpy).

:func:`read_log` takes one ``.mcap`` file or a session directory and returns its plans,
``plan_route`` exchanges and dispatches with the decoded messages. Anything that is not a
complete run-log file raises :class:`~ambush_planner.runlog.errors.UnreadableLogError`; in a
session directory, ``.part`` files (being written when the node died) are listed, not read.
"""
from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass, field
from io import BytesIO
from pathlib import Path
from typing import Any

from mcap.reader import make_reader
from mcap.records import Schema
from mcap_ros2.decoder import DecoderFactory

from . import records
from .errors import UnreadableLogError
from .layout import (BAG_METADATA, DISPATCH, DISPATCH_RECORD, EXCHANGE_RECORD, FILE_EXTENSION,
                     FILE_RECORD, FORMAT_VERSION, KINDS, MISSION, MISSION_RECORD,
                     PARAMETERS_RECORD, PARTIAL_SUFFIX, PATH,
                     PLAN, PLAN_RECORD, PLAN_ROUTE, PLAN_ROUTE_EVENT, REQUEST_RECEIVED,
                     RESPONSE_SENT, ROUTE_DISTRIBUTION, SESSION_RECORD, VERSIONS_RECORD)

MAGIC = b'\x89MCAP0\r\n'
#: ``Name_Request`` etc.: service-part type names, which mcap_ros2's parser rejects.
SERVICE_PART = re.compile(r'\b([A-Z][A-Za-z0-9]*)_(Request|Response|Event)\b')


class _Decoders(DecoderFactory):
    """mcap_ros2's CDR decoders, for service types too.

    mcap_ros2 parses schemas with rosidl_adapter, which accepts only ``[A-Z][A-Za-z0-9]*``
    type names, not rosidl's implicit ``PlanRoute_Request``; renaming ``X_Request`` to
    ``XRequest`` in the schema text changes nothing in the CDR layout.
    """

    def decoder_for(self, message_encoding: str, schema: Schema | None):
        if schema is None:
            return super().decoder_for(message_encoding, schema)
        key = (message_encoding, schema.name, schema.encoding, schema.data)
        if key not in _DECODERS:               # every file repeats its schemas: parse once
            if SERVICE_PART.search(schema.name):
                schema = Schema(id=schema.id, name=SERVICE_PART.sub(r'\1\2', schema.name),
                                encoding=schema.encoding,
                                data=SERVICE_PART.sub(r'\1\2', schema.data.decode()).encode())
            _DECODERS[key] = super().decoder_for(message_encoding, schema)
        return _DECODERS[key]


#: Decoders by (message encoding, schema name, schema encoding, schema text).
_DECODERS: dict[tuple, Any] = {}


def decode(type_name: str, data: bytes, schema_text: str) -> Any:
    """One CDR message of ``type_name`` decoded with its ``ros2msg`` schema text."""
    schema = Schema(id=1, name=type_name, encoding='ros2msg', data=schema_text.encode())
    return _Decoders().decoder_for('cdr', schema)(data)


@dataclass(frozen=True)
class Message:
    """One decoded message: topic, type, log time (ns), the decoded object and its CDR bytes."""

    topic: str
    type: str
    log_time_ns: int
    value: Any
    data: bytes


@dataclass(frozen=True)
class LogFile:
    """One complete run-log file: its records and messages."""

    path: Path
    info: records.FileInfo
    session: records.SessionInfo
    versions: dict[str, str]
    metadata: dict[str, dict[str, str]]
    messages: list[Message]

    def record(self, cls: type, name: str) -> Any:
        if name not in self.metadata:
            raise UnreadableLogError(f'{self.path}: a {self.info.kind} file without its {name} '
                                     'record')
        return records.decode(cls, self.metadata[name], str(self.path))

    def on_topic(self, topic: str) -> list[Message]:
        return [m for m in self.messages if m.topic == topic]

    def of_type(self, type_name: str) -> list[Message]:
        return [m for m in self.messages if m.type == type_name]

    def only(self, messages: list[Message], what: str) -> Message:
        if len(messages) != 1:
            raise UnreadableLogError(f'{self.path}: expected one {what}, found {len(messages)}')
        return messages[0]


@dataclass(frozen=True)
class PlanEntry:
    """A published plan: what it was computed from, the maps, the distribution message."""

    file: LogFile
    info: records.PlanInfo
    parameters: dict[str, Any]
    map: Message
    rewards: Message | None
    distribution: Message


@dataclass(frozen=True)
class ExchangeEntry:
    """One ``~/plan_route`` call: the request and the response (decoded), their times (ns)."""

    file: LogFile
    info: records.ExchangeInfo
    request: Any
    response: Any
    received_ns: int
    sent_ns: int


@dataclass(frozen=True)
class DispatchEntry:
    """One realized route: which route of which plan, and the published path."""

    file: LogFile
    info: records.DispatchInfo
    path: Message


@dataclass(frozen=True)
class MissionEntry:
    """One step of a mission."""

    file: LogFile
    info: records.MissionInfo


@dataclass
class RunLog:
    """The contents of a file or a session directory, in file order."""

    source: Path
    files: list[LogFile] = field(default_factory=list)
    plans: list[PlanEntry] = field(default_factory=list)
    exchanges: list[ExchangeEntry] = field(default_factory=list)
    dispatches: list[DispatchEntry] = field(default_factory=list)
    missions: list[MissionEntry] = field(default_factory=list)
    #: ``.part`` files: being written when the node stopped (a crash), not read.
    partial: list[Path] = field(default_factory=list)
    #: Whether the session has ``metadata.yaml`` (closed cleanly); None for a single file.
    closed: bool | None = None

    @property
    def sessions(self) -> list[str]:
        return sorted({f.info.session for f in self.files})

    @property
    def dispatch_seed(self) -> int | None:
        seeds = {f.session.dispatch_seed for f in self.files}
        return seeds.pop() if len(seeds) == 1 else None


def read_file(path: Path) -> LogFile:
    """Read and decode one run-log file (raises UnreadableLogError)."""
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise UnreadableLogError(f'{path}: cannot be read: {exc.strerror}') from None
    if not data.startswith(MAGIC):
        raise UnreadableLogError(f'{path}: not an MCAP file')
    if not data.endswith(MAGIC):
        raise UnreadableLogError(f'{path}: the MCAP file is truncated (it does not end with the '
                                 'MCAP footer): it was cut short or not completely written')
    try:
        reader = make_reader(BytesIO(data), validate_crcs=True, decoder_factories=[_Decoders()])
        metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
        messages = [Message(channel.topic, schema.name if schema else '', message.log_time,
                            value, message.data)
                    for schema, channel, message, value in reader.iter_decoded_messages()]
    except Exception as exc:  # noqa: BLE001 - any failure to parse the bytes: unreadable
        raise UnreadableLogError(f'{path}: the MCAP file is corrupt or truncated '
                                 f'({type(exc).__name__}: {exc})') from None
    if FILE_RECORD not in metadata:
        raise UnreadableLogError(f'{path}: an MCAP file, but not an ambush_planner run log '
                                 f'(no {FILE_RECORD} record)')
    info = records.decode(records.FileInfo, metadata[FILE_RECORD], str(path))
    if info.format > FORMAT_VERSION or info.kind not in KINDS:
        raise UnreadableLogError(f'{path}: run-log format {info.format} ({info.kind!r}) is newer '
                                 'than this ambush_planner reads; update ambush_planner')
    session = records.decode(records.SessionInfo, metadata.get(SESSION_RECORD, {}), str(path))
    return LogFile(path=path, info=info, session=session,
                   versions=dict(metadata.get(VERSIONS_RECORD, {})), metadata=metadata,
                   messages=messages)


def log_paths(source: Path) -> tuple[list[Path], list[Path], bool | None]:
    """The complete files, the ``.part`` files and whether the session was closed cleanly."""
    if source.is_file():
        return [source], [], None
    if not source.is_dir():
        raise UnreadableLogError(f'{source}: no such file or directory')
    files = sorted(source.glob('*' + FILE_EXTENSION))
    partial = sorted(source.glob('*' + FILE_EXTENSION + PARTIAL_SUFFIX))
    if not files and not partial:
        raise UnreadableLogError(f'{source}: not a run-log session (no {FILE_EXTENSION} files, '
                                 'and no session directories in it)')
    return files, partial, (source / BAG_METADATA).is_file()


def session_directories(source: Path) -> list[Path]:
    """The session directories directly under ``source`` (a fleet's logs), if it holds no
    run-log file itself."""
    if not source.is_dir() or any(source.glob('*' + FILE_EXTENSION + '*')):
        return []
    return sorted(p for p in source.iterdir() if p.is_dir() and
                  any(p.glob('*' + FILE_EXTENSION + '*')))


def read_log(source: str | Path) -> RunLog:
    """Read a run-log file, a session directory, or a directory of session directories (the
    sessions' entries in session-name order; ``closed``: every session was)."""
    source = Path(source)
    sessions = session_directories(source)
    if sessions:
        log = RunLog(source=source, closed=True)
        for directory in sessions:
            part = read_log(directory)
            for name in ('files', 'plans', 'exchanges', 'dispatches', 'missions', 'partial'):
                getattr(log, name).extend(getattr(part, name))
            log.closed = log.closed and bool(part.closed)
        return log
    paths, partial, closed = log_paths(source)
    log = RunLog(source=source, partial=partial, closed=closed)
    for path in paths:
        f = read_file(path)
        log.files.append(f)
        _add(log, f)
    return log


def _add(log: RunLog, f: LogFile) -> None:
    if f.info.kind == PLAN:
        info = f.record(records.PlanInfo, PLAN_RECORD)
        log.plans.append(PlanEntry(
            file=f, info=info,
            parameters=records.decode_values(f.metadata.get(PARAMETERS_RECORD, {}), str(f.path)),
            map=f.only(f.on_topic(info.map_topic), f'map on {info.map_topic}'),
            rewards=(f.only(f.on_topic(info.reward_topic), f'reward map on {info.reward_topic}')
                     if info.reward_topic else None),
            distribution=f.only(f.of_type(ROUTE_DISTRIBUTION), 'RouteDistribution')))
    elif f.info.kind == PLAN_ROUTE:
        events = f.of_type(PLAN_ROUTE_EVENT)
        request = f.only([e for e in events if e.value.info.event_type == REQUEST_RECEIVED
                          and e.value.request], 'request event')
        response = f.only([e for e in events if e.value.info.event_type == RESPONSE_SENT
                           and e.value.response], 'response event')
        log.exchanges.append(ExchangeEntry(
            file=f, info=f.record(records.ExchangeInfo, EXCHANGE_RECORD),
            request=request.value.request[0], response=response.value.response[0],
            received_ns=request.log_time_ns, sent_ns=response.log_time_ns))
    elif f.info.kind == DISPATCH:
        log.dispatches.append(DispatchEntry(
            file=f, info=f.record(records.DispatchInfo, DISPATCH_RECORD),
            path=f.only(f.of_type(PATH), 'dispatched Path')))
    elif f.info.kind == MISSION:
        log.missions.append(MissionEntry(file=f, info=f.record(records.MissionInfo,
                                                               MISSION_RECORD)))


def iter_messages(log: RunLog) -> Iterable[Message]:
    """Every message of the log, in log-time order."""
    return sorted((m for f in log.files for m in f.messages), key=lambda m: m.log_time_ns)
