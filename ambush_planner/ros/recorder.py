"""The node's recorder: writes its run log, one session directory, one MCAP file per record.

What is written, and where, is :mod:`ambush_planner.runlog.layout`. The node calls
:class:`Recorder` from its callbacks; every call only queues a job and returns a
:class:`concurrent.futures.Future` that is done once the file is on disk (synced and renamed),
or has the exception that kept it off the disk. One writer thread runs the jobs in call order,
so when a record's future is done, every record queued before it is done too
(:meth:`Recorder.flushed` waits for all). Group commit: the writer takes every job queued so far
(up to :data:`MAX_GROUP`), writes their files and makes them durable with one sync
(:func:`~ambush_planner.runlog.atomic.group_commit`) before their futures are set, so many
concurrent answers share one flush. :meth:`Recorder.close` drains the queue and writes
``metadata.yaml``.

Messages are serialised to CDR with ``rclpy.serialization.serialize_message``, the bytes
rosbag2 records.
"""
from __future__ import annotations

import dataclasses
import threading
import time
from collections import deque
from collections.abc import Callable, Mapping
from concurrent.futures import Future
from typing import TYPE_CHECKING, Any

from ambush_planner_msgs.srv import PlanRoute
from builtin_interfaces.msg import Time
from rclpy.node import Node
from rclpy.serialization import serialize_message

from ..polygon import PolygonEnvironment
from ..runlog import layout, records
from ..runlog.atomic import atomic_file, free_space, group_commit
from ..runlog.errors import RunLogError
from ..runlog.layout import Topics
from ..runlog.mcap_file import LogMessage
from ..runlog.messages import map_digest
from ..runlog.qos import LATCHED, RELIABLE
from ..runlog.session import SessionWriter, new_session_directory, software_versions
from .mission import Mission
from .plan_store import StoredPlan

if TYPE_CHECKING:
    from ..runlog.qos import Qos


#: Most jobs made durable by one sync.
MAX_GROUP = 256
#: The probe written while records fail (removed at once), and its size: one page.
PROBE_FILE, PROBE_BYTES = 'probe', 4096


def resolved_topics(node: Node) -> Topics:
    """The names the node really uses (namespace and remappings applied)."""
    return Topics(map=node.resolve_topic_name('map'),
                  polygon_map=node.resolve_topic_name('polygon_map'),
                  reward_map=node.resolve_topic_name('reward_map'),
                  route_distribution=node.resolve_topic_name('~/route_distribution'),
                  dispatched_path=node.resolve_topic_name('~/dispatched_path'),
                  plan_route_events=node.resolve_service_name('~/plan_route')
                  + layout.SERVICE_EVENT_SUFFIX)


def _time(ns: int) -> Time:
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


class NullRecorder:
    """What the node uses when ``log_dir`` is empty: every record is "written" at once."""

    directory = None
    #: Why the last record failed ('' when the last one was written).
    error = ''

    @staticmethod
    def free_space() -> int | None:
        """Bytes free in the log directory (None: no log, or unknown)."""
        return None

    @staticmethod
    def _done() -> Future:
        future: Future = Future()
        future.set_result(None)
        return future

    def plan(self, stored: StoredPlan, parameters: Mapping[str, Any]) -> Future:
        return self._done()

    def plan_route(self, request: Any, response: Any, received_ns: int) -> Future:
        return self._done()

    def dispatched(self, stored: StoredPlan, index: int, path: bytes, requested_plan_id: str,
                   service: str, mission_id: str = '', seed: int = -1) -> Future:
        return self._done()

    def mission(self, mission: Mission, event: str, stopped: bool, stamp_ns: int) -> Future:
        return self._done()

    def flushed(self) -> Future:
        return self._done()

    def probe(self) -> None:
        pass

    def close(self) -> None:
        pass


class Recorder(NullRecorder):
    """Writes the node's records in the background (see the module docstring).

    ``clock`` gives the node's time in ns; ``on_written`` is called once the futures of a group
    of files are set (the node wakes the coroutines waiting for their record); ``on_error``
    gets a message when a file could not be written.
    """

    def __init__(self, writer: SessionWriter, topics: Topics, clock: Callable[[], int],
                 on_written: Callable[[], None], on_error: Callable[[str], None]) -> None:
        self._writer = writer
        self._topics = topics
        self._clock = clock
        self._on_written = on_written
        self._on_error = on_error
        self._lock = threading.Condition()
        self._jobs: deque[tuple[Callable[[], object], Future]] = deque()
        self._draws = 0
        self._exchanges = 0
        self._missions = 0
        self._closed = False
        self.error = ''
        self._thread = threading.Thread(target=self._write_loop, name='run-log', daemon=True)
        self._thread.start()

    @property
    def directory(self):
        return self._writer.directory

    def free_space(self) -> int | None:
        return free_space(self._writer.directory)

    @classmethod
    def open(cls, node: Node, log_dir: str, *, dispatch_seed: int | None,
             parameters: Mapping[str, Any], on_written: Callable[[], None],
             on_error: Callable[[str], None]) -> Recorder:
        """Create the session directory under ``log_dir`` and write its ``session`` file
        (synchronously: a log that cannot be written stops the node at start-up)."""
        now = node.get_clock().now().nanoseconds
        name = node.get_fully_qualified_name()
        versions = software_versions()
        writer = SessionWriter(new_session_directory(log_dir, name, now),
                               records.SessionInfo(node=name, started_ns=now,
                                                   dispatch_seed=dispatch_seed),
                               versions)
        writer.start({layout.PARAMETERS_RECORD: records.encode_values(dict(parameters))}, now)
        return cls(writer, resolved_topics(node), lambda: node.get_clock().now().nanoseconds,
                   on_written, on_error)

    # --- records ---------------------------------------------------------------------------
    def plan(self, stored: StoredPlan, parameters: Mapping[str, Any]) -> Future:
        """A plan about to be published: its maps, its distribution, its inputs."""
        now = self._clock()
        parameters = dict(parameters)
        return self._submit(lambda: self._write_plan(stored, parameters, now))

    def plan_route(self, request: Any, response: Any, received_ns: int) -> Future:
        """A ``~/plan_route`` call, as REQUEST_RECEIVED and RESPONSE_SENT service events."""
        now = self._clock()
        with self._lock:
            self._exchanges += 1
            sequence = self._exchanges
        return self._submit(lambda: self._write_exchange(request, response, received_ns, now,
                                                         sequence))

    def dispatched(self, stored: StoredPlan, index: int, path: bytes, requested_plan_id: str,
                   service: str, mission_id: str = '', seed: int = -1) -> Future:
        """A realized route about to be published or returned (``path``: its
        ``nav_msgs/Path``, serialised); call it in the order routes are drawn (the node holds
        its lock), which numbers the draws; ``seed``: the draws' seed parameter (-1: OS
        entropy)."""
        now = self._clock()
        with self._lock:
            self._draws += 1
            info = records.DispatchInfo(
                draw=self._draws, plan_id=stored.plan_id, requested_plan_id=requested_plan_id,
                route_index=int(index), probability=float(stored.routes[index].probability),
                service=service, mission_id=mission_id, seed=int(seed))
        return self._submit(lambda: self._write_dispatch(info, path, now))

    def mission(self, mission: Mission, event: str, stopped: bool, stamp_ns: int) -> Future:
        """A step of ``mission`` (see :class:`~ambush_planner.runlog.records.MissionInfo`):
        ``event`` names it, ``stopped``: the vehicle was sent an empty path."""
        info = records.MissionInfo(
            mission_id=mission.mission_id, event=event, stamp_ns=stamp_ns,
            goal=list(mission.goal), position=list(mission.position), plan_id=mission.plan_id,
            replans=mission.replans, error_code=mission.error_code, message=mission.message,
            stopped=stopped)
        with self._lock:
            self._missions += 1
            sequence = self._missions
        return self._submit(lambda: self._writer.write(
            layout.MISSION, f'{info.mission_id}_{sequence:06d}', [],
            {layout.MISSION_RECORD: records.encode(info)}, info.stamp_ns))

    def flushed(self) -> Future:
        """Done once every record queued so far is on disk."""
        return self._submit(lambda: None, record=False)

    def probe(self) -> None:
        """While records fail: try a small write (not a record), so that :attr:`error`
        clears by itself once the disk has room again."""
        if self.error:
            self._submit(self._write_probe)

    def _write_probe(self) -> None:
        path = self._writer.directory / PROBE_FILE
        with atomic_file(path) as stream:
            stream.write(b'\0' * PROBE_BYTES)
        path.unlink()

    def close(self) -> None:
        """Write what is queued, then ``metadata.yaml``; later records are refused."""
        with self._lock:
            if self._closed:
                return
            self._closed = True
            self._lock.notify_all()
        self._thread.join()
        try:
            self._writer.close(time.time_ns())
        except RunLogError as exc:
            self._on_error(f'run log: the session was not closed: {exc} (`ambush-planner '
                           f'log-info --reindex {self.directory}` writes its metadata later)')

    # --- internals -------------------------------------------------------------------------
    def _submit(self, job: Callable[[], object], record: bool = True) -> Future:
        """Queue ``job``; a ``record`` job's outcome sets :attr:`error`."""
        future: Future = Future()
        if record:
            future.add_done_callback(self._done)
        with self._lock:
            if not self._closed:
                self._jobs.append((job, future))
                self._lock.notify_all()
                return future
        future.set_exception(RunLogError('the run log is closed'))
        self._wake()
        return future

    def _write_loop(self) -> None:
        """The writer thread: groups of queued jobs, each group made durable by one sync."""
        while True:
            with self._lock:
                while not self._jobs and not self._closed:
                    self._lock.wait()
                if not self._jobs:
                    return                              # closed and drained
                group = [self._jobs.popleft() for _ in range(min(len(self._jobs), MAX_GROUP))]
            self._run_group(group)

    def _run_group(self, group: list[tuple[Callable[[], object], Future]]) -> None:
        outcomes: list[BaseException | None] = []
        listed = len(self._writer.files)
        try:
            with group_commit():
                for job, _ in group:
                    try:
                        job()
                        outcomes.append(None)
                    except Exception as exc:  # noqa: BLE001 - handed to the job's future
                        outcomes.append(exc)
        except Exception as exc:  # noqa: BLE001 - the sync failed: no file of the group stays
            del self._writer.files[listed:]
            outcomes = [exc] * len(group)
        for (_, future), error in zip(group, outcomes):
            if error is None:
                future.set_result(None)
            else:
                future.set_exception(error)
        self._wake()                # once per group: its waiters find their records done

    def _wake(self) -> None:
        try:
            self._on_written()
        except Exception:  # noqa: BLE001 - a wake-up after rclpy shut down: nobody waits
            pass

    def _done(self, future: Future) -> None:
        exc = future.exception()
        if exc is not None:
            self.error = str(exc)
            self._on_error(f'run log: a record was not written: {type(exc).__name__}: {exc}')
        else:
            self.error = ''

    def _message(self, topic: str, type_name: str, msg: Any, stamp_ns: int,
                 qos: Qos = RELIABLE) -> LogMessage:
        """``msg`` (a message, or its CDR bytes) as a log message stamped ``stamp_ns``."""
        data = msg if isinstance(msg, bytes) else serialize_message(msg)
        return LogMessage(topic=topic, type=type_name, qos=qos, data=data,
                          log_time_ns=stamp_ns, publish_time_ns=stamp_ns)

    def _write_plan(self, stored: StoredPlan, parameters: dict[str, Any], now: int) -> None:
        inputs = stored.inputs
        world = inputs.world
        polygon = isinstance(world.map, PolygonEnvironment)
        map_topic = self._topics.polygon_map if polygon else self._topics.map
        map_type = layout.POLYGON_MAP if polygon else layout.OCCUPANCY_GRID
        messages = [self._message(map_topic, map_type, world.message, world.received_ns, LATCHED),
                    self._message(self._topics.route_distribution, layout.ROUTE_DISTRIBUTION,
                                  stored.message, now, LATCHED)]
        reward_topic = reward_sha = ''
        if inputs.reward_message is not None and inputs.rewards is not None:
            reward_msg, reward_ns = inputs.reward_message
            messages.append(self._message(self._topics.reward_map, layout.OCCUPANCY_GRID,
                                          reward_msg, reward_ns, LATCHED))
            reward_topic, reward_sha = self._topics.reward_map, map_digest(inputs.rewards)
        info = records.PlanInfo(
            plan_id=stored.plan_id, stored_ns=now, world_version=world.version,
            map_topic=map_topic, map_sha256=map_digest(world.map),
            reward_version=inputs.reward_version, reward_topic=reward_topic,
            reward_sha256=reward_sha, start=list(inputs.start), goal=list(inputs.goal),
            time_limit=float(inputs.time_limit), settings=dataclasses.asdict(inputs.settings),
            solver=stored.method, site_rounds=stored.site_rounds, mission_id=inputs.mission_id,
            start_heading=inputs.start_heading, stopped_after=stored.stopped_after,
            exact_steps=stored.exact_steps, smoothed_routes=stored.smoothed_routes,
            start_zones=None if inputs.start_zones is None else [
                {'points': [list(p) for p in zone.points], 'radius': zone.radius}
                for zone in inputs.start_zones])
        self._writer.write(layout.PLAN, stored.plan_id, messages, {
            layout.PLAN_RECORD: records.encode(info),
            layout.PARAMETERS_RECORD: records.encode_values(parameters)}, now)

    def _write_exchange(self, request: Any, response: Any, received_ns: int, sent_ns: int,
                        sequence: int) -> None:
        events = []
        for event_type, stamp in ((layout.REQUEST_RECEIVED, received_ns),
                                  (layout.RESPONSE_SENT, sent_ns)):
            event = PlanRoute.Event()
            event.info.event_type = event_type
            event.info.stamp = _time(stamp)
            event.info.sequence_number = sequence
            if event_type == layout.REQUEST_RECEIVED:
                event.request = [request]
            else:
                event.response = [response]
            events.append(self._message(self._topics.plan_route_events, layout.PLAN_ROUTE_EVENT,
                                        event, stamp))
        ok = response.error_code == PlanRoute.Response.NONE
        info = records.ExchangeInfo(
            service=self._topics.plan_route_events[:-len(layout.SERVICE_EVENT_SUFFIX)],
            sequence=sequence, error_code=int(response.error_code),
            plan_id=response.distribution.plan_id if ok else '')
        self._writer.write(layout.PLAN_ROUTE, f'{sequence:06d}', events,
                           {layout.EXCHANGE_RECORD: records.encode(info)}, sent_ns)

    def _write_dispatch(self, info: records.DispatchInfo, path: bytes, now: int) -> None:
        message = self._message(self._topics.dispatched_path, layout.PATH, path, now)
        self._writer.write(layout.DISPATCH, f'{info.draw:06d}', [message],
                           {layout.DISPATCH_RECORD: records.encode(info)}, now)
