"""Write one complete MCAP file in rosbag2's layout, atomically.

rosbag2's MCAP storage (``rosbag2_storage_mcap/src/mcap_storage.cpp``): profile ``ros2``; one
schema per type, encoding ``ros2msg`` with the complete definition; one channel per topic,
message encoding ``cdr``, metadata ``offered_qos_profiles`` (YAML) and ``topic_type_hash``
(RIHS01); and a metadata record ``rosbag2`` whose ``serialized_metadata`` is the bag metadata
YAML. Chunks are zstd-compressed (rosbag2's ``zstd_fast`` preset; maps compress well).

Files are written with :func:`~ambush_planner.runlog.atomic.atomic_file`: a ``.mcap`` file is
always complete.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from mcap.writer import CompressionType, Writer

from . import bag_metadata
from .atomic import atomic_file
from .bag_metadata import FileSummary, TopicSummary
from .definitions import MessageDefinitions
from .layout import ROSBAG2_RECORD
from .qos import Qos, profiles_yaml

#: Chunk size (bytes): larger than a typical plan file, so one chunk per file.
CHUNK_SIZE = 4 << 20


@dataclass(frozen=True)
class LogMessage:
    """One message: topic, type (``pkg/msg/Name``), offered QoS, CDR bytes, times (ns)."""

    topic: str
    type: str
    qos: Qos
    data: bytes
    log_time_ns: int
    publish_time_ns: int


def summarize(path: Path, messages: Sequence[LogMessage], definitions: MessageDefinitions,
              empty_time_ns: int) -> FileSummary:
    """The summary of a file holding ``messages`` (``empty_time_ns``: its time if none)."""
    topics: dict[str, TopicSummary] = {}
    for m in messages:
        t = topics.get(m.topic)
        topics[m.topic] = TopicSummary(m.topic, m.type, (m.qos,), definitions.type_hash(m.type),
                                       (t.message_count if t else 0) + 1)
    times = [m.log_time_ns for m in messages] or [empty_time_ns]
    return FileSummary(path=path, topics=tuple(topics.values()), starting_time_ns=min(times),
                       duration_ns=max(times) - min(times))


def write_mcap(path: Path, messages: Sequence[LogMessage],
               records: Mapping[str, Mapping[str, str]], definitions: MessageDefinitions, *,
               library: str, written_ns: int, ros_distro: str) -> FileSummary:
    """Write ``messages`` (in log-time order) and metadata ``records`` to ``path`` atomically
    (see the module docstring); the ``rosbag2`` record describes this file alone."""
    ordered = sorted(messages, key=lambda m: m.log_time_ns)
    summary = summarize(path, ordered, definitions, written_ns)
    with atomic_file(path) as stream:
        writer = Writer(stream, chunk_size=CHUNK_SIZE, compression=CompressionType.ZSTD)
        writer.start(profile='ros2', library=library)
        schemas: dict[str, int] = {}
        channels: dict[str, int] = {}
        for m in ordered:
            if m.type not in schemas:
                schemas[m.type] = writer.register_schema(
                    name=m.type, encoding='ros2msg',
                    data=definitions.full_text(m.type).encode())
            if m.topic not in channels:
                channels[m.topic] = writer.register_channel(
                    topic=m.topic, message_encoding='cdr', schema_id=schemas[m.type],
                    metadata={'offered_qos_profiles': profiles_yaml((m.qos,)),
                              'topic_type_hash': definitions.type_hash(m.type)})
            writer.add_message(channels[m.topic], log_time=m.log_time_ns, data=m.data,
                               publish_time=m.publish_time_ns)
        for name, record in records.items():
            writer.add_metadata(name, dict(record))
        serialized = bag_metadata.dump(bag_metadata.bag_metadata([summary], ros_distro=ros_distro))
        writer.add_metadata(ROSBAG2_RECORD, {'serialized_metadata': serialized})
        writer.finish()
    return summary

