"""Offered QoS profiles in rosbag2's serialisation (bag metadata version 9).

rosbag2 records, per topic, the QoS profiles the publishers offered, as YAML: in an MCAP
channel's ``offered_qos_profiles`` metadata a YAML *string*, in ``metadata.yaml`` a YAML list
(``rosbag2_storage/src/rosbag2_storage/qos.cpp``). Policies are the ``rmw_qos_*_to_str`` names;
durations are ``{sec, nsec}``, and an unspecified one is what Fast DDS reports for it,
``RMW_DURATION_INFINITE``. ``ros2 bag play`` offers these profiles again, so transient-local
topics (maps, distributions) latch on replay.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any

import yaml

#: ``RMW_DURATION_INFINITE``.
INFINITE = {'sec': 9223372036, 'nsec': 854775807}
HISTORIES = ('keep_last', 'keep_all', 'unknown')
RELIABILITIES = ('reliable', 'best_effort', 'unknown')
DURABILITIES = ('volatile', 'transient_local', 'unknown')


@dataclass(frozen=True)
class Qos:
    """One QoS profile: history (``keep_last`` with ``depth``), reliability, durability;
    deadline, lifespan and liveliness lease unspecified, liveliness automatic."""

    depth: int = 10
    reliability: str = 'reliable'
    durability: str = 'volatile'
    history: str = 'keep_last'

    def __post_init__(self) -> None:
        for value, allowed in ((self.history, HISTORIES), (self.reliability, RELIABILITIES),
                               (self.durability, DURABILITIES)):
            if value not in allowed:
                raise ValueError(f'QoS policy {value!r} is not one of {", ".join(allowed)}')

    def as_dict(self) -> dict[str, Any]:
        """The profile as rosbag2 (``convert<Rosbag2QoS>::encode``, version 9) writes it."""
        return {'history': self.history, 'depth': self.depth, 'reliability': self.reliability,
                'durability': self.durability, 'deadline': dict(INFINITE),
                'lifespan': dict(INFINITE), 'liveliness': 'automatic',
                'liveliness_lease_duration': dict(INFINITE),
                'avoid_ros_namespace_conventions': False}


#: Maps and distributions: reliable, transient local, depth 1.
LATCHED = Qos(depth=1, durability='transient_local')
#: Paths and service events: reliable, volatile, depth 10.
RELIABLE = Qos(depth=10)


def dump_yaml(data: Any) -> str:
    """Block-style YAML in the key order given (as rosbag2's yaml-cpp writes it); libyaml's
    emitter when PyYAML has it (50 times faster than the pure-Python one)."""
    dumper = getattr(yaml, 'CSafeDumper', yaml.SafeDumper)
    return yaml.dump(data, Dumper=dumper, sort_keys=False, default_flow_style=False,
                     width=1 << 30)


@functools.lru_cache(maxsize=64)
def profiles_yaml(profiles: tuple[Qos, ...]) -> str:
    """The ``offered_qos_profiles`` channel metadata string (a few distinct ones: cached)."""
    return dump_yaml([p.as_dict() for p in profiles]) if profiles else ''


def parse_profiles(text: str) -> tuple[Qos, ...]:
    """The profiles of an ``offered_qos_profiles`` string (``()`` if it is empty or not ours)."""
    try:
        items = yaml.safe_load(text) or []
        return tuple(Qos(depth=int(i['depth']), reliability=i['reliability'],
                         durability=i['durability'], history=i['history']) for i in items)
    except (yaml.YAMLError, KeyError, TypeError, ValueError):
        return ()
