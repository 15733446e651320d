"""``ambush-planner replay --publish``: play a run log into a live node and compare its answers.

As ``ros2 bag play`` does: the logged maps (and reward maps) are published on their logged
topics, as the logged CDR bytes, with the logged (transient-local) QoS, and the logged
``~/plan_route`` requests are sent to the node again (``--publish-service-requests``), in
log-time order and with the logged gaps scaled by ``rate``. Each answer is compared with the
logged one: the same error code and, for a plan, the same value, routes, probabilities and
ambush sites (plan ids and stamps differ). Replans and dispatches are not replayed (the node
replans by itself; draws are random).

Timing, as with ``ros2 bag play``: a map is waited for until every subscriber has acknowledged
it, then for at least ``MAP_SETTLE`` seconds before the next request, so that the node has
taken it. The node must run with the logged parameters (``ambush-planner log-info``).
"""
from __future__ import annotations

import importlib
import time
from dataclasses import dataclass
from typing import Any

import rclpy
from ambush_planner_msgs.srv import PlanRoute
from rclpy.context import Context
from rclpy.duration import Duration
from rclpy.executors import SingleThreadedExecutor
from rclpy.serialization import deserialize_message

from ..runlog.definitions import split_type_name
from ..runlog.errors import RunLogError
from ..runlog.layout import PLAN_ROUTE_EVENT, REQUEST_RECEIVED
from ..runlog.reader import ExchangeEntry, Message, RunLog
from ..runlog.replay import Outcome, Report, ReplayReport, compare, notes
from .client_warm_up import refused_plan_request, warm_up
from .qos import LATCHED

#: Seconds between publishing a map and the next request (the node converts the map).
MAP_SETTLE = 0.25


@dataclass(frozen=True)
class Event:
    """One thing to play: a map message, or a logged request."""

    time_ns: int
    map: Message | None = None
    call: ExchangeEntry | None = None


def message_class(type_name: str) -> type:
    package, namespace, name = split_type_name(type_name)
    return getattr(importlib.import_module(f'{package}.{namespace}'), name)


def timeline(log: RunLog) -> list[Event]:
    """The maps the plans were computed on (each version once) and the requests, in log-time
    order."""
    events, seen = [], set()
    for entry in log.plans:
        for m, version in ((entry.map, entry.info.world_version),
                           (entry.rewards, entry.info.reward_version)):
            if m is not None and (m.topic, version) not in seen:
                seen.add((m.topic, version))
                events.append(Event(m.log_time_ns, map=m))
    events += [Event(e.received_ns, call=e) for e in log.exchanges]
    return sorted(events, key=lambda e: e.time_ns)


def waits(events: list[Event], rate: float) -> list[float]:
    """Seconds to wait before each event: the logged gap from the one before, divided by
    ``rate`` (0: no waiting); the first event is played at once."""
    if rate < 0:
        raise ValueError(f'the playback rate must be >= 0, not {rate:g}')
    if rate == 0:
        return [0.0] * len(events)
    times = [e.time_ns for e in events]
    return [(b - a) / 1e9 / rate for a, b in zip(times[:1] + times[:-1], times)]


def logged_request(entry: ExchangeEntry) -> PlanRoute.Request:
    """The request of a logged call, as an rclpy message (from its CDR bytes)."""
    for m in entry.file.of_type(PLAN_ROUTE_EVENT):
        if m.value.info.event_type == REQUEST_RECEIVED:
            return deserialize_message(m.data, PlanRoute.Event).request[0]
    raise RunLogError(f'{entry.file.path}: no request event')


class Player:
    """A client node on its own context (domain from ``ROS_DOMAIN_ID``)."""

    def __init__(self, timeout: float) -> None:
        self.timeout = timeout
        self.context = Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node('ambush_planner_log_player', context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._publishers: dict[str, Any] = {}
        self._clients: dict[str, Any] = {}

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)

    def _until(self, predicate, what: str) -> None:
        deadline = time.monotonic() + self.timeout
        while not predicate():
            if time.monotonic() > deadline:
                raise RunLogError(f'--publish: {what} within {self.timeout:g} s (is the node '
                                  'running, in this ROS_DOMAIN_ID?)')
            self.executor.spin_once(timeout_sec=0.05)

    def sleep(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=min(0.05, max(0.0, end - time.monotonic())))

    def publish_map(self, message: Message) -> None:
        pub = self._publishers.get(message.topic)
        if pub is None:
            pub = self.node.create_publisher(message_class(message.type), message.topic, LATCHED)
            self._publishers[message.topic] = pub
            self._until(lambda: pub.get_subscription_count() > 0,
                        f'no subscriber to {message.topic}')
        pub.publish(message.data)                           # the logged CDR bytes
        pub.wait_for_all_acked(Duration(seconds=self.timeout))
        self.sleep(MAP_SETTLE)

    def call(self, service: str, request: PlanRoute.Request) -> PlanRoute.Response:
        client = self._clients.get(service)
        if client is None:
            client = self._clients[service] = self.node.create_client(PlanRoute, service)
            self._until(client.service_is_ready, f'service {service} did not appear')
            try:                                    # see client_warm_up
                warm_up(self.executor, client, refused_plan_request())
            except TimeoutError as exc:
                raise RunLogError(f'--publish: {exc}') from None
        future = client.call_async(request)
        self._until(future.done, f'no answer from {service}')
        return future.result()


def compare_call(entry: ExchangeEntry, live: PlanRoute.Response) -> Report:
    logged = entry.response
    report = Report('live', str(entry.info.sequence), entry.file.path.name)
    if not report.check('error code', live.error_code == logged.error_code,
                        f'logged {logged.error_code}, live {live.error_code} '
                        f'({live.error_msg[:80]})'):
        return report
    if logged.error_code == 0:
        compare(report, Outcome.of_message(logged.distribution),
                Outcome.of_message(live.distribution), label='live')
        report.info['summary'] = (f'value {live.distribution.game_value:.9g}, '
                                  f'{len(live.distribution.routes)} routes')
    else:
        report.info['summary'] = f'error {live.error_code}'
    return report


def publish(log: RunLog, *, rate: float = 1.0, timeout: float = 60.0) -> ReplayReport:
    """Play ``log`` into the live node and compare (see the module docstring)."""
    report = ReplayReport(source=str(log.source), mode='live')
    events = timeline(log)
    pauses = waits(events, rate)
    player = Player(timeout)
    try:
        for event, pause in zip(events, pauses):
            player.sleep(pause)                           # the logged gap, after the last action
            if event.map is not None:
                player.publish_map(event.map)
            else:
                call = event.call
                live = player.call(call.info.service, logged_request(call))
                report.calls.append(compare_call(call, live))
    finally:
        player.close()
    report.notes = notes(log) + ['published into the live node: maps and plan_route requests '
                                 '(replans and dispatches are not replayed)']
    return report
