"""What a run log holds: file kinds, message types, QoS profiles, metadata record names.

A *session* is one run of the node: a directory ``<log_dir>/<node>_<UTC start>_<pid>/`` of
MCAP files, each written completely and then renamed into place (see
:mod:`~ambush_planner.runlog.session`). Files are named ``<sequence>_<kind>[_<id>].mcap``, the
6-digit sequence number giving the order in which they were written:

- ``session``: the start of the run (parameters, dispatch seed, software versions; no messages);
- ``plan``: one plan the node published: the map (and reward map) it was computed on, the
  ``RouteDistribution``, and what :func:`~ambush_planner.sampled.plan` was called with;
- ``plan_route``: one ``~/plan_route`` call: its request and response as service events;
- ``dispatch``: one realized route: the ``nav_msgs/Path`` (published on ``~/dispatched_path``
  for a mission, returned to the caller otherwise) and which route of which plan it is;
- ``mission``: one step of a mission (started, driving, ended, a failed replan).

Every file also carries the session, versions and file records, so each can be read alone.
Times are nanoseconds of the node's clock (system time unless ``use_sim_time``).
"""
from __future__ import annotations

from dataclasses import dataclass

#: Version of this layout, in the ``ambush_planner.file`` record of every file.
FORMAT_VERSION = 1
FILE_EXTENSION = '.mcap'
#: Suffix of a file being written; it is renamed to ``.mcap`` once complete and on disk.
PARTIAL_SUFFIX = '.part'
#: rosbag2's bag metadata file, written when the session is closed cleanly.
BAG_METADATA = 'metadata.yaml'

SESSION, PLAN, PLAN_ROUTE, DISPATCH, MISSION = ('session', 'plan', 'plan_route', 'dispatch',
                                               'mission')
KINDS = (SESSION, PLAN, PLAN_ROUTE, DISPATCH, MISSION)

OCCUPANCY_GRID = 'nav_msgs/msg/OccupancyGrid'
POLYGON_MAP = 'ambush_planner_msgs/msg/PolygonMap'
ROUTE_DISTRIBUTION = 'ambush_planner_msgs/msg/RouteDistribution'
PATH = 'nav_msgs/msg/Path'
PLAN_ROUTE_EVENT = 'ambush_planner_msgs/srv/PlanRoute_Event'

#: ``service_msgs/msg/ServiceEventInfo`` event types the node logs (server side).
REQUEST_RECEIVED, RESPONSE_SENT = 1, 2
#: Suffix of a service's event topic (``RCL_SERVICE_INTROSPECTION_TOPIC_POSTFIX``).
SERVICE_EVENT_SUFFIX = '/_service_event'

#: MCAP metadata record names.
FILE_RECORD = 'ambush_planner.file'
SESSION_RECORD = 'ambush_planner.session'
VERSIONS_RECORD = 'ambush_planner.versions'
PARAMETERS_RECORD = 'ambush_planner.parameters'
PLAN_RECORD = 'ambush_planner.plan'
DISPATCH_RECORD = 'ambush_planner.dispatch'
EXCHANGE_RECORD = 'ambush_planner.exchange'
MISSION_RECORD = 'ambush_planner.mission'
ROSBAG2_RECORD = 'rosbag2'


@dataclass(frozen=True)
class Topics:
    """The resolved names of the logged topics (defaults: node ``/ambush_planner``, no
    namespace or remapping; the node logs the names it actually uses)."""

    map: str = '/map'
    polygon_map: str = '/polygon_map'
    reward_map: str = '/reward_map'
    route_distribution: str = '/ambush_planner/route_distribution'
    dispatched_path: str = '/ambush_planner/dispatched_path'
    plan_route_events: str = '/ambush_planner/plan_route' + SERVICE_EVENT_SUFFIX


def file_name(sequence: int, kind: str, ident: str = '') -> str:
    """``000012_plan_0003-1a2b3c4d.mcap``: the sequence number orders the files of a session."""
    if kind not in KINDS:
        raise ValueError(f'unknown run-log file kind {kind!r}')
    safe = ''.join(c if c.isalnum() or c in '-_' else '-' for c in ident)
    return f'{sequence:06d}_{kind}' + (f'_{safe}' if safe else '') + FILE_EXTENSION
