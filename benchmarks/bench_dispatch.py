"""Dispatch throughput and latency of the node under many clients, with the run log on and off.

For each configuration the benchmark starts ``ambush_planner_node`` in its own process on a
private ROS domain, publishes the three-corridor test map, plans once, then runs
``--processes`` client processes of ``--clients`` client nodes each, every client calling
``~/dispatch`` in a loop for ``--seconds``. It prints, per configuration, the dispatches
answered per second and the latency percentiles, and the ratio of the p99 with the log on to
the p99 with it off (both measured in this run). ``--background`` adds, beside the clients, a
stream of heavy maps and plans (a fine grid, re-planned on every map) to show that dispatches
do not wait for them.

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


def client_process(args: argparse.Namespace) -> None:
    """One process of ``args.clients`` client nodes dispatching in a loop; prints one JSON line
    with every latency (s) and the number of calls not answered within the timeout."""
    import rclpy
    from ambush_planner_msgs.srv import DispatchRoute
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor

    from ambush_planner.ros.client_warm_up import warm_up
    from tests.ros.load_client import CLIENT_QOS

    context = Context()
    rclpy.init(context=context)
    latencies: list[float] = []
    lost = [0]
    lock = threading.Lock()
    start = threading.Barrier(args.clients)

    def loop(index: int) -> None:
        node = rclpy.create_node(f'dispatch_client_{index}', context=context)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        client = node.create_client(DispatchRoute, f'{NODE}/dispatch', qos_profile=CLIENT_QOS)
        client.wait_for_service(timeout_sec=60)
        warm_up(executor, client, DispatchRoute.Request(plan_id='warm-up'))
        start.wait()
        mine = []
        deadline = time.monotonic() + args.seconds
        while time.monotonic() < deadline:
            t0 = time.monotonic()
            future = client.call_async(DispatchRoute.Request(plan_id=args.plan_id))
            executor.spin_until_future_complete(future, timeout_sec=30)
            if future.done() and future.result().error_code == 0:
                mine.append(time.monotonic() - t0)
            else:
                with lock:
                    lost[0] += 1
        with lock:
            latencies.extend(mine)
        executor.shutdown()
        node.destroy_node()

    threads = [threading.Thread(target=loop, args=(i,)) for i in range(args.clients)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    rclpy.try_shutdown(context=context)
    print(json.dumps({'latencies': latencies, 'lost': lost[0]}))


def run_configuration(log_on: bool, args: argparse.Namespace) -> dict:
    from ambush_planner.ros.conversions import occupancy_grid_msg
    from ambush_planner.ros.domain import DomainLease, local_ros_env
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
            cmd = [sys.executable, __file__, 'client', '--clients', str(args.clients),
                   '--seconds', str(args.seconds), '--plan-id', plan_id]
            procs = [subprocess.Popen(cmd, env=local_ros_env(lease.domain_id), cwd=ROOT,
                                      stdout=subprocess.PIPE, text=True)
                     for _ in range(args.processes)]
            if background:
                background.start()
            profiler = subprocess.Popen(
                ['py-spy', 'record', '--pid', str(node.pid), '--duration', str(int(args.seconds)),
                 '--format', 'raw', '--threads', '-o', f'{args.profile}/{"on" if log_on else "off"}.txt'],
                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) if args.profile else None
            results = [json.loads(p.communicate(timeout=600)[0].strip().splitlines()[-1])
                       for p in procs]
            stop.set()
            if profiler is not None:
                profiler.wait(60)
            if background:
                background.join()
        finally:
            client.close()
            node.stop()
    latencies = np.array([x for r in results for x in r['latencies']])
    return {'answered': latencies.size, 'lost': sum(r['lost'] for r in results),
            'per_second': latencies.size / args.seconds,
            'p50': float(np.percentile(latencies, 50)) if latencies.size else float('nan'),
            'p99': float(np.percentile(latencies, 99)) if latencies.size else float('nan'),
            'max': float(latencies.max()) if latencies.size else float('nan')}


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
    rows = {}
    for log_on in (False, True):
        rows[log_on] = run_configuration(log_on, args)
    clients = args.processes * args.clients
    print(f'{clients} clients ({args.processes} processes), {args.seconds:g} s each'
          + (', heavy maps and plans beside' if args.background else ''))
    print('run log   dispatches/s   p50 (ms)   p99 (ms)   max (ms)   lost')
    for log_on, r in rows.items():
        print(f'{"on " if log_on else "off":9} {r["per_second"]:12.0f} {1e3 * r["p50"]:10.1f} '
              f'{1e3 * r["p99"]:10.1f} {1e3 * r["max"]:10.1f} {r["lost"]:6d}')
    print(f'p99 with the log on / off: {rows[True]["p99"] / rows[False]["p99"]:.2f}')


if __name__ == '__main__':
    main()
