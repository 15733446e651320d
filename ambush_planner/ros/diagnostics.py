"""``/diagnostics`` at 1 Hz: the node's :mod:`~ambush_planner.ros.health` as
``diagnostic_msgs/DiagnosticArray``, one status per part, named ``<node>: <part>`` (what
diagnostic_aggregator and rqt_robot_monitor group by). Published from configure to cleanup,
so a fleet monitor also sees an inactive planner (its parts STALE)."""
from __future__ import annotations

import time
from collections.abc import Callable

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.callback_groups import CallbackGroup
from rclpy.node import Node

from .health import Health, statuses
from .qos import RELIABLE

TOPIC = '/diagnostics'
PERIOD = 1.0


def diagnostic_array(health: Health, node_name: str, stamp, now: float,
                     active: bool) -> DiagnosticArray:
    """The message of one report (``stamp``: a builtin_interfaces/Time)."""
    array = DiagnosticArray()
    array.header.stamp = stamp
    for s in statuses(health, now, active):
        array.status.append(DiagnosticStatus(
            level=bytes([s.level]), name=f'{node_name}: {s.name}', message=s.message,
            hardware_id=node_name, values=[KeyValue(key=k, value=v) for k, v in s.values]))
    return array


class Diagnostics:
    """Publishes ``health`` on ``/diagnostics`` every second; ``active()`` says whether the
    node serves; ``refresh()`` is called before each report (e.g. to read queue lengths)."""

    def __init__(self, node: Node, health: Health, active: Callable[[], bool],
                 refresh: Callable[[], None], group: CallbackGroup) -> None:
        self._node, self._health, self._active, self._refresh = node, health, active, refresh
        self._publisher = node.create_publisher(DiagnosticArray, TOPIC, RELIABLE)
        self._timer = node.create_timer(PERIOD, self.report, callback_group=group)

    def report(self) -> None:
        self._refresh()
        self._publisher.publish(diagnostic_array(
            self._health, self._node.get_fully_qualified_name(),
            self._node.get_clock().now().to_msg(), time.monotonic(), self._active()))

    def destroy(self) -> None:
        self._node.destroy_timer(self._timer)
        self._node.destroy_publisher(self._publisher)
