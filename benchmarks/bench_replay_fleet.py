"""Replay of a fleet's day: ten vans' run logs (plans and dispatches) checked in one call.

A day is generated with the node's own recorder (no ROS graph needed): ``--vans`` sessions,
each with ``--plans`` plans on the three-corridor test map (start and goal from a few depots and
banks, R 1 m, k 1 or 2: the same inputs recur across vans, as the same routes do in a fleet)
and ``--dispatches`` seeded draws. Then ``replay(check='equivalent')`` reads every session and
re-solves every plan, once per distinct input. It prints the sizes, the time to write the day,
the replay time against the ``--goal`` (default 60 s) and the ratio of replay time to the time
of solving each distinct plan once (the floor: what the replay cannot avoid).

Run: ``.venv/bin/python benchmarks/bench_replay_fleet.py [--vans 10 --plans 10 --dispatches 1000]``
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))                     # the tests' corridor map


def write_day(root: Path, vans: int, plans: int, dispatches: int) -> None:
    """``vans`` session directories under ``root``, written by the node's recorder."""
    from ambush_planner.ros import conversions
    from ambush_planner.ros.plan_store import PlanInputs, ReceivedMap, StoredPlan
    from ambush_planner.ros.recorder import Recorder
    from ambush_planner.runlog import records
    from ambush_planner.runlog.layout import Topics
    from ambush_planner.runlog.messages import map_digest
    from ambush_planner.runlog.session import (SessionWriter, new_session_directory,
                                               software_versions)
    from ambush_planner.sampled import SampledGameSettings, plan
    from tests.ros.maps import corridor_map

    grid = corridor_map()
    message = conversions.occupancy_grid_msg(grid)
    received = ReceivedMap(map=grid, version=1, seed=7, message=message, received_ns=0,
                           digest=map_digest(grid))
    depots, banks = [(1.0, 5.0), (1.0, 1.0), (1.0, 9.0)], [(15.0, 5.0), (15.0, 1.0)]
    parameters = {'ambush_radius': 1.0, 'graph_spacing': 0.5, 'ambush_spacing': 0.5}
    solved: dict = {}
    rng = np.random.default_rng(0)
    for van in range(vans):
        now = time.time_ns()
        name = f'/van_{van:02d}/ambush_planner'
        writer = SessionWriter(new_session_directory(root, name, now),
                               records.SessionInfo(node=name, started_ns=now, dispatch_seed=van),
                               software_versions())
        writer.start({}, now)
        recorder = Recorder(writer, Topics(), time.time_ns, lambda: None, print)
        draws = np.random.default_rng(van)
        stored_plans = []
        for p in range(plans):
            start, goal = depots[p % 3], banks[(p + van) % 2]
            k = 1 + (p % 4 == 3)
            settings = SampledGameSettings(ambush_radius=1.0, num_ambushes=k, graph_spacing=0.5,
                                           ambush_spacing=0.5, seed=7)
            key = (start, goal, k)
            if key not in solved:
                solved[key] = plan(grid, settings, start=start, goal=goal)
            sampled = solved[key]
            inputs = PlanInputs(world_version=1, reward_version=0, start=start, goal=goal,
                                settings=settings, time_limit=60.0, world=received)
            msg = conversions.route_distribution_msg(sampled, f'{p + 1:04d}-van{van:02d}', 'map')
            stored = StoredPlan.of(msg.plan_id, inputs, msg, sampled)
            recorder.plan(stored, parameters)
            stored_plans.append(stored)
        for _ in range(dispatches):
            stored = stored_plans[int(rng.integers(len(stored_plans)))]
            index = stored.sample_index(draws)
            path = conversions.path_msg(stored.routes[index].points, 'map')
            recorder.dispatched(stored, index, path, stored.plan_id, 'dispatch', seed=-1)
        recorder.close()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--vans', type=int, default=10)
    parser.add_argument('--plans', type=int, default=10)
    parser.add_argument('--dispatches', type=int, default=1000)
    parser.add_argument('--goal', type=float, default=60.0, help='replay time to meet (s)')
    args = parser.parse_args()
    from ambush_planner.runlog import read_log
    from ambush_planner.runlog.replay import replay, resolve, world_of

    with tempfile.TemporaryDirectory() as directory:
        root = Path(directory)
        started = time.perf_counter()
        write_day(root, args.vans, args.plans, args.dispatches)
        written = time.perf_counter() - started
        started = time.perf_counter()
        log = read_log(root)
        read = time.perf_counter() - started
        started = time.perf_counter()
        report = replay(log, check='equivalent')
        replayed = time.perf_counter() - started
        distinct = {}
        for entry in log.plans:
            distinct.setdefault((tuple(entry.info.start), tuple(entry.info.goal),
                                 entry.info.settings['num_ambushes']), entry)
        started = time.perf_counter()
        for entry in distinct.values():
            resolve(entry, world_of(entry), None)
        floor = time.perf_counter() - started
    print(f'{args.vans} vans: {len(log.plans)} plans ({len(distinct)} distinct), '
          f'{len(log.dispatches)} dispatches, {len(log.files)} files')
    print(f'write the day        {written:8.2f} s')
    print(f'read the logs        {read:8.2f} s')
    print(f'replay (equivalent)  {read + replayed:8.2f} s  (goal {args.goal:g} s: '
          f'{"met" if read + replayed <= args.goal else "NOT met"}), '
          f'{"equivalent" if report.ok else f"{report.mismatches} failed checks"}')
    print(f'solve each distinct plan once: {floor:.2f} s; replay / that floor: '
          f'{replayed / floor:.2f}')


if __name__ == '__main__':
    main()
