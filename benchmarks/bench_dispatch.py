"""Dispatch throughput and latency of the node under many clients, with the run log on and off.

For each configuration the benchmark starts ``ambush_planner_node`` in its own process on a
private ROS domain, publishes the three-corridor test map, plans once, then runs
``--processes`` client processes of ``--clients`` client nodes each, every client keeping one
``~/dispatch`` call in flight for ``--seconds``. The reference, in the same run and with the
same clients, is a server that does nothing (an rclpy node answering ``DispatchRoute`` with an
empty response): what rclpy and the middleware allow on this machine. It prints, per
configuration, the dispatches answered per second, their share of the reference's and the
latency percentiles, and the ratio of the p99 with the log on to the p99 with it off.
``--background`` adds, beside the clients, a stream of heavy maps and plans (a fine grid,
re-planned on every map) to show that dispatches do not wait for them.

Run: ``.venv/bin/python benchmarks/bench_dispatch.py [--processes 5 --clients 10 --seconds 15]``
(``--profile DIR`` also records the node with py-spy, in py-spy's raw format).
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))                     # the tests' maps and node harness

NODE = '/ambush_planner'
PARAMETERS = {'ambush_radius': 1.0, 'graph_spacing': 0.5, 'ambush_spacing': 0.5}
#: Seconds a call may wait for its answer before it counts as lost.
CALL_TIMEOUT = 30.0


def client_process(args: argparse.Namespace) -> None:
    """One process of ``args.clients`` client nodes on one executor, each keeping one dispatch
    in flight (the next call leaves when the answer arrives); prints one JSON line with every
    latency (s) and the number of calls not answered within the timeout."""
    import rclpy
    from ambush_planner_msgs.srv import DispatchRoute
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor

    from ambush_planner.ros.client_warm_up import warm_up
    from tests.ros.load_client import CLIENT_QOS

    context = Context()
    rclpy.init(context=context)
    executor = SingleThreadedExecutor(context=context)
    # lean client nodes (no parameter services, no rosout): the clients' own cost stays small
    nodes = [rclpy.create_node(f'dispatch_client_{i}', context=context,
                               start_parameter_services=False, enable_rosout=False)
             for i in range(args.clients)]
    clients = []
    for node in nodes:
        executor.add_node(node)
        client = node.create_client(DispatchRoute, f'{NODE}/dispatch', qos_profile=CLIENT_QOS)
        client.wait_for_service(timeout_sec=60)
        warm_up(executor, client, DispatchRoute.Request(plan_id='warm-up'))
        clients.append(client)
    latencies: list[float] = []
    lost = [0]
    in_flight: dict = {}
    deadline = time.monotonic() + args.seconds
    request = DispatchRoute.Request(plan_id=args.plan_id)

    def call(client) -> None:
        future = client.call_async(request)
        in_flight[client] = (future, time.monotonic())
        future.add_done_callback(lambda f, c=client: answered(c, f))

    def answered(client, future) -> None:
        _, sent = in_flight.pop(client)
        if future.result() is not None and future.result().error_code == 0:
            latencies.append(time.monotonic() - sent)
        else:
            lost[0] += 1
        if time.monotonic() < deadline:
            call(client)

    for client in clients:
        call(client)
    while in_flight and time.monotonic() < deadline + CALL_TIMEOUT:
        executor.spin_once(timeout_sec=0.1)
    lost[0] += len(in_flight)            # not answered within the timeout
    executor.shutdown()
    for node in nodes:
        node.destroy_node()
    rclpy.try_shutdown(context=context)
    print(json.dumps({'latencies': latencies, 'lost': lost[0]}))


def reference_server() -> None:
    """A node answering ``/ambush_planner/dispatch`` at once with an empty response (error
    code 0; the node's service QoS), on a single-threaded executor; prints ``ready`` once it
    serves."""
    import rclpy
    from ambush_planner_msgs.srv import DispatchRoute
    from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor

    from ambush_planner.ros.qos import SERVICES

    rclpy.init()
    node = rclpy.create_node('dispatch_reference')
    node.create_service(DispatchRoute, f'{NODE}/dispatch', lambda request, response: response,
                        qos_profile=SERVICES)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    print('ready', flush=True)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        rclpy.try_shutdown()


def run_clients(domain_id: int, plan_id: str, args: argparse.Namespace) -> list[dict]:
    """The client processes, started together; their JSON results."""
    from ambush_planner.ros.domain import local_ros_env

    cmd = [sys.executable, __file__, 'client', '--clients', str(args.clients),
           '--seconds', str(args.seconds), '--plan-id', plan_id]
    procs = [subprocess.Popen(cmd, env=local_ros_env(domain_id), cwd=ROOT,
                              stdout=subprocess.PIPE, text=True)
             for _ in range(args.processes)]
    return [json.loads(p.communicate(timeout=600)[0].strip().splitlines()[-1]) for p in procs]


def statistics(results: list[dict], seconds: float) -> dict:
    latencies = np.array([x for r in results for x in r['latencies']])
    return {'answered': latencies.size, 'lost': sum(r['lost'] for r in results),
            'per_second': latencies.size / seconds,
            'p50': float(np.percentile(latencies, 50)) if latencies.size else float('nan'),
            'p99': float(np.percentile(latencies, 99)) if latencies.size else float('nan'),
            'max': float(latencies.max()) if latencies.size else float('nan')}


def run_reference(args: argparse.Namespace) -> dict:
    from ambush_planner.ros.domain import DomainLease, local_ros_env

    with DomainLease() as lease:
        server = subprocess.Popen([sys.executable, __file__, 'reference'],
                                  env=local_ros_env(lease.domain_id), cwd=ROOT,
                                  stdout=subprocess.PIPE, text=True)
        try:
            server.stdout.readline()
            results = run_clients(lease.domain_id, 'reference', args)
        finally:
            server.terminate()
            server.wait(30)
    return statistics(results, args.seconds)


def run_configuration(log_on: bool, args: argparse.Namespace) -> dict:
    from ambush_planner.ros.conversions import occupancy_grid_msg
    from ambush_planner.ros.domain import DomainLease
    from ambush_planner_msgs.srv import PlanRoute
    from tests.ros.harness import NodeProcess, RosClient
    from tests.ros.maps import corridor_map
    from tests.ros.test_node import MapPublisher, plan_request, plan_when_map_arrives

    with DomainLease() as lease, tempfile.TemporaryDirectory() as tmp:
        log_dir = str(Path(tmp) / 'logs') if log_on else ''
        node = NodeProcess(lease.domain_id, Path(tmp) / 'node.log',
                           parameters={**PARAMETERS, 'log_dir': log_dir})
        client = RosClient(lease.domain_id, 'bench')
        try:
            maps = MapPublisher(client)
            maps.publish(occupancy_grid_msg(corridor_map()))
            response = plan_when_map_arrives(client, plan_request(), timeout=60)
            assert response.error_code == PlanRoute.Response.NONE, response.error_msg
            plan_id = response.distribution.plan_id
            stop = threading.Event()
            background = threading.Thread(target=heavy_maps, args=(maps, client, stop)) \
                if args.background else None
            if background:
                background.start()
            profiler = subprocess.Popen(
                ['py-spy', 'record', '--pid', str(node.pid), '--duration', str(int(args.seconds)),
                 '--format', 'raw', '--threads', '-o', f'{args.profile}/{"on" if log_on else "off"}.txt'],
                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) if args.profile else None
            results = run_clients(lease.domain_id, plan_id, args)
            stop.set()
            if profiler is not None:
                profiler.wait(60)
            if background:
                background.join()
        finally:
            client.close()
            node.stop()
    return statistics(results, args.seconds)


def heavy_maps(maps, client, stop: threading.Event) -> None:
    """Publish a fine version of the map every second and plan on it, until ``stop``."""
    from ambush_planner.ros.conversions import occupancy_grid_msg
    from ambush_planner_msgs.srv import PlanRoute
    from tests.ros.maps import corridor_map
    from tests.ros.test_node import plan_request

    scale = 8
    while not stop.is_set():
        maps.publish(occupancy_grid_msg(corridor_map(closed=scale % 2 == 0, scale=scale)))
        try:
            client.call(PlanRoute, f'{NODE}/plan_route', plan_request(radius=0.3), timeout=60)
        except TimeoutError:
            pass
        scale = 9 if scale == 8 else 8


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    sub = parser.add_subparsers(dest='command')
    child = sub.add_parser('client')
    child.add_argument('--clients', type=int, required=True)
    child.add_argument('--seconds', type=float, required=True)
    child.add_argument('--plan-id', required=True)
    sub.add_parser('reference')
    parser.add_argument('--processes', type=int, default=5)
    parser.add_argument('--clients', type=int, default=10, help='client nodes per process')
    parser.add_argument('--seconds', type=float, default=15.0)
    parser.add_argument('--profile', metavar='DIR',
                        help='record the node with py-spy (pip install py-spy) into DIR')
    parser.add_argument('--background', action='store_true',
                        help='heavy maps and plans beside the dispatches')
    args = parser.parse_args()
    if args.command == 'client':
        client_process(args)
        return
    if args.command == 'reference':
        reference_server()
        return
    reference = run_reference(args)
    rows = {'reference': reference}
    for log_on in (False, True):
        rows['on' if log_on else 'off'] = run_configuration(log_on, args)
    clients = args.processes * args.clients
    print(f'{clients} clients ({args.processes} processes), {args.seconds:g} s each'
          + (', heavy maps and plans beside' if args.background else ''))
    print('server      run log   dispatches/s   of reference   p50 (ms)   p99 (ms)   max (ms)'
          '   lost')
    for name, r in rows.items():
        server = 'do-nothing' if name == 'reference' else 'node'
        log = '-' if name == 'reference' else name
        print(f'{server:11} {log:7} {r["per_second"]:14.0f} '
              f'{r["per_second"] / reference["per_second"]:14.2f} {1e3 * r["p50"]:10.1f} '
              f'{1e3 * r["p99"]:10.1f} {1e3 * r["max"]:10.1f} {r["lost"]:6d}')
    print(f'p99 with the log on / off: {rows["on"]["p99"] / rows["off"]["p99"]:.2f}')


if __name__ == '__main__':
    main()
