"""The node's QoS profiles, in one place (rclpy's; the run log's serialised form is
:mod:`ambush_planner.runlog.qos`).

- :data:`LATCHED`: maps, distributions, markers, the mission state: reliable, transient local,
  depth 1 (map_server's convention: a late subscriber gets the latest).
- :data:`EVERY`: for a monitor of a latched topic that wants every message, not only the latest
  (depth 10).
- :data:`RELIABLE`: paths and goals (depth 10, volatile).
- :data:`SERVICES`: services keep the last 1000 requests and responses: the default (10) drops
  them when many clients call at once; keeping all blocks the response writer instead.
"""
from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
EVERY = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                   durability=DurabilityPolicy.TRANSIENT_LOCAL)
RELIABLE = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
SERVICES = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000,
                      reliability=ReliabilityPolicy.RELIABLE)
