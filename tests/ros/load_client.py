"""A load-generating client process: N client nodes, each planning and dispatching in a loop.

Run by the fault suite as ``python -m tests.ros.load_client --clients N --seconds S`` with
ROS_DOMAIN_ID set; prints one JSON line: calls made, calls answered, error codes, latencies
(with ``--announce``, first a line ``in flight`` once a measured plan_route call is sent).
Every call has its own timeout, so an unanswered call is counted, never waited on forever.

Each client first makes one cheap warm-up call per service, retried until answered
(:mod:`ambush_planner.ros.client_warm_up`: a new client's first response can be dropped
while discovery is under way); the retries are reported as ``warmup_retries``, and the
measured calls start after discovery has finished.
"""
from __future__ import annotations

import argparse
import json
import sys
import threading
import time
from collections import Counter

import rclpy
from ambush_planner_msgs.srv import DispatchRoute, PlanRoute
from geometry_msgs.msg import PoseStamped
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor

from ambush_planner.ros.client_warm_up import refused_plan_request, warm_up
from ambush_planner.ros.qos import SERVICES

NODE = '/ambush_planner'
#: Every client of a service receives every client's responses and picks its own: with the
#: default depth of 10, a burst of other clients' responses evicts its own before it is taken.
CLIENT_QOS = SERVICES
#: Start/goal pairs of the three-corridor test map (tests/ros/maps.py): a few distinct solves.
REQUESTS = [((1.0, 5.0), (15.0, 5.0)), ((1.0, 1.0), (15.0, 9.0)), ((1.0, 9.0), (15.0, 1.0))]


def pose(xy) -> PoseStamped:
    p = PoseStamped()
    p.header.frame_id = 'map'
    p.pose.position.x, p.pose.position.y = xy
    p.pose.orientation.w = 1.0
    return p


class Stats:
    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.calls = 0
        self.answered = 0
        self.codes: Counter[str] = Counter()
        self.max_latency = 0.0
        self.lost: list[str] = []
        self.warmup_retries = 0

    def record(self, kind: str, code: int | None, latency: float, where: str = '') -> None:
        with self.lock:
            self.calls += 1
            if code is None:
                self.lost.append(f'{kind} {where}')
            else:
                self.answered += 1
                self.codes[f'{kind}:{code}'] += 1
            self.max_latency = max(self.max_latency, latency)


def client_loop(context: Context, index: int, seconds: float, timeout: float, stats: Stats,
                announce: threading.Event | None = None) -> None:
    node = rclpy.create_node(f'load_client_{index}', context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    plan = node.create_client(PlanRoute, f'{NODE}/plan_route', qos_profile=CLIENT_QOS)
    dispatch = node.create_client(DispatchRoute, f'{NODE}/dispatch', qos_profile=CLIENT_QOS)
    plan.wait_for_service(timeout_sec=30)
    dispatch.wait_for_service(timeout_sec=30)
    retries = (warm_up(executor, plan, refused_plan_request())
               + warm_up(executor, dispatch, DispatchRoute.Request(plan_id='warm-up')))
    with stats.lock:
        stats.warmup_retries += retries

    count = 0

    def call(kind: str, client, request):
        nonlocal count
        count += 1
        t0 = time.monotonic()
        future = client.call_async(request)
        if announce is not None and kind == 'plan' and not announce.is_set():
            announce.set()
            print('in flight', flush=True)           # a plan_route call was just sent
        executor.spin_until_future_complete(future, timeout_sec=timeout)
        code = future.result().error_code if future.done() else None
        stats.record(kind, code, time.monotonic() - t0, f'client {index} call {count}')
        return future.result() if future.done() else None

    deadline = time.monotonic() + seconds
    turn = index
    while time.monotonic() < deadline:
        start, goal = REQUESTS[turn % len(REQUESTS)]
        turn += 1
        planned = call('plan', plan, PlanRoute.Request(start=pose(start), goal=pose(goal)))
        plan_id = planned.distribution.plan_id if planned is not None else 'lost'
        for _ in range(3):
            call('dispatch', dispatch, DispatchRoute.Request(plan_id=plan_id))
    executor.shutdown()
    node.destroy_node()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument('--clients', type=int, default=10)
    parser.add_argument('--seconds', type=float, default=20.0)
    parser.add_argument('--timeout', type=float, default=120.0)
    parser.add_argument('--announce', action='store_true',
                        help="print 'in flight' when the first measured plan_route call is sent")
    args = parser.parse_args(argv)
    announce = threading.Event() if args.announce else None
    context = Context()
    rclpy.init(context=context)
    stats = Stats()
    threads = [threading.Thread(target=client_loop,
                                args=(context, i, args.seconds, args.timeout, stats, announce))
               for i in range(args.clients)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    rclpy.try_shutdown(context=context)
    print(json.dumps({'calls': stats.calls, 'answered': stats.answered,
                      'codes': dict(stats.codes), 'max_latency': stats.max_latency,
                      'lost': stats.lost, 'warmup_retries': stats.warmup_retries}))
    return 0


if __name__ == '__main__':
    sys.exit(main())
