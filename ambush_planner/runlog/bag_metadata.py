"""rosbag2 bag metadata (version 9): ``metadata.yaml`` and each file's ``rosbag2`` record.

The mapping of ``convert<rosbag2_storage::BagMetadata>::encode``
(``rosbag2_storage/include/rosbag2_storage/yaml.hpp``): version, storage identifier, duration,
starting time, message count, topics with message counts (name, type, serialization format,
offered QoS profiles, type description hash), compression, relative file paths, per-file
information, custom data and ROS distribution.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .atomic import atomic_file
from .layout import BAG_METADATA
from .qos import Qos, dump_yaml

VERSION = 9


@dataclass(frozen=True)
class TopicSummary:
    """A topic of a file as the bag metadata lists it."""

    name: str
    type: str
    qos: tuple[Qos, ...]
    type_hash: str
    message_count: int


@dataclass(frozen=True)
class FileSummary:
    """A file as the bag metadata lists it: path, topics, first log time and duration (ns)."""

    path: Path
    topics: tuple[TopicSummary, ...]
    starting_time_ns: int
    duration_ns: int

    @property
    def message_count(self) -> int:
        return sum(t.message_count for t in self.topics)


def _topic(topic: TopicSummary, count: int, with_service_hashes: bool) -> dict[str, Any]:
    # rosbags (the pure-Python reader) names service types pkg/srv/msg/Name and so computes
    # another hash for them than ROS 2 does; a bag listing the real one cannot be opened with
    # rosbags at all. metadata.yaml (which rosbags reads) leaves service-type hashes empty, as
    # rosbag2 does for a type it has no hash of; the MCAP channels keep them.
    hide = not with_service_hashes and '/srv/' in topic.type
    return {'topic_metadata': {'name': topic.name, 'type': topic.type,
                               'serialization_format': 'cdr',
                               'offered_qos_profiles': [q.as_dict() for q in topic.qos],
                               'type_description_hash': '' if hide else topic.type_hash},
            'message_count': count}


def bag_metadata(files: Sequence[FileSummary], *, ros_distro: str,
                 custom_data: Mapping[str, str] | None = None, base: Path | None = None,
                 with_service_hashes: bool = True) -> dict[str, Any]:
    """The BagMetadata of ``files`` (paths relative to ``base``, default each file's directory)."""
    counts: dict[str, int] = {}
    topics: dict[str, TopicSummary] = {}
    for f in files:
        for t in f.topics:
            topics.setdefault(t.name, t)
            counts[t.name] = counts.get(t.name, 0) + t.message_count
    with_messages = [f for f in files if f.message_count] or list(files)
    start = min((f.starting_time_ns for f in with_messages), default=0)
    end = max((f.starting_time_ns + f.duration_ns for f in with_messages), default=0)

    def relative(path: Path) -> str:
        return str(path.relative_to(base)) if base is not None else path.name

    return {
        'version': VERSION,
        'storage_identifier': 'mcap',
        'duration': {'nanoseconds': end - start},
        'starting_time': {'nanoseconds_since_epoch': start},
        'message_count': sum(counts.values()),
        'topics_with_message_count': [_topic(t, counts[name], with_service_hashes)
                                      for name, t in topics.items()],
        'compression_format': '',
        'compression_mode': '',
        'relative_file_paths': [relative(f.path) for f in files],
        'files': [{'path': relative(f.path),
                   'starting_time': {'nanoseconds_since_epoch': f.starting_time_ns},
                   'duration': {'nanoseconds': f.duration_ns},
                   'message_count': f.message_count} for f in files],
        'custom_data': dict(custom_data or {}),
        'ros_distro': ros_distro,
    }


def dump(metadata: Mapping[str, Any]) -> str:
    return dump_yaml(dict(metadata))


def write_metadata_yaml(directory: Path, files: Sequence[FileSummary], *, ros_distro: str,
                        custom_data: Mapping[str, str]) -> Path:
    """Write ``directory/metadata.yaml`` listing ``files`` (atomically: temp file + rename)."""
    document = {'rosbag2_bagfile_information': bag_metadata(
        files, ros_distro=ros_distro, custom_data=custom_data, base=directory,
        with_service_hashes=False)}
    path = directory / BAG_METADATA
    with atomic_file(path, 'w') as stream:
        stream.write(dump(document))
    return path
