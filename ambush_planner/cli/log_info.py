"""``ambush-planner log-info LOG``: what a run log holds (plans, values, dispatches, time span).

``LOG`` is a session directory or one ``.mcap`` file of it (or a directory of sessions: a
fleet's day). Per plan it counts the draws of each route and tests them against the route
probabilities (chi-square, once the plan has enough draws), flagging a stream of draws that
does not follow its distribution. ``--reindex`` writes the session's
``metadata.yaml`` again from its files (after the node was killed), which makes it a rosbag2
bag for ``ros2 bag`` and rosbags.
"""
from __future__ import annotations

import argparse
import time
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np
from scipy.stats import chisquare

from ..runlog import read_log, records, reindex
from ..runlog.layout import OCCUPANCY_GRID, PARAMETERS_RECORD
from ..runlog.reader import PlanEntry, RunLog
from .output import print_json


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        'log-info', help='summarize a run log (MCAP session directory or file)',
        description='Summarize a run log of the ambush_planner node: its session, the plans '
                    'with their values, the plan_route calls, the dispatches and the time span.')
    p.add_argument('log', metavar='LOG', help='a session directory or one of its .mcap files')
    p.add_argument('--json', action='store_true', help='print one JSON object')
    p.add_argument('--reindex', action='store_true',
                   help='(re)write the session\'s metadata.yaml from its .mcap files first')
    p.set_defaults(run=run)


def iso(ns: int) -> str:
    """UTC time of a nanosecond timestamp, to the millisecond."""
    seconds = time.strftime('%Y-%m-%dT%H:%M:%S', time.gmtime(ns // 1_000_000_000))
    return f'{seconds}.{ns // 1_000_000 % 1000:03d}Z'


def map_description(entry: PlanEntry) -> str:
    msg = entry.map.value
    if entry.map.type == OCCUPANCY_GRID:
        return (f'{entry.info.map_topic} v{entry.info.world_version}: {msg.info.width} x '
                f'{msg.info.height} cells of {msg.info.resolution:g} m')
    return (f'{entry.info.map_topic} v{entry.info.world_version}: polygon map, '
            f'{len(msg.boundary.points)} boundary vertices, {len(msg.holes)} holes')


def start_parameters(log: RunLog) -> dict[str, Any]:
    """The node's parameters in the first file that has them (the session file)."""
    for f in log.files:
        if PARAMETERS_RECORD in f.metadata:
            return records.decode_values(f.metadata[PARAMETERS_RECORD], str(f.path))
    return {}


#: Fewest expected draws per bin of the chi-square test (routes below it are pooled), and the
#: p-value below which a plan's draws are flagged.
MIN_EXPECTED, FLAG_P = 5.0, 1e-3


def draw_test(counts: np.ndarray, probabilities: np.ndarray) -> float | None:
    """The chi-square p-value of ``counts`` (draws per route) against ``probabilities``, routes
    expecting fewer than MIN_EXPECTED draws pooled; None when there are too few draws."""
    expected = counts.sum() * probabilities / probabilities.sum()
    small = expected < MIN_EXPECTED
    observed = np.append(counts[~small], counts[small].sum())
    wanted = np.append(expected[~small], expected[small].sum())
    keep = wanted > 0
    if keep.sum() < 2 or wanted[keep].min() < MIN_EXPECTED:
        return None
    return float(chisquare(observed[keep], wanted[keep]).pvalue)


def draws(entry: PlanEntry, drawn: list[int]) -> dict[str, Any]:
    """The draws of one plan: per route, and the chi-square test."""
    probabilities = np.array([r.probability for r in entry.distribution.value.routes])
    counts = np.bincount(drawn, minlength=len(probabilities))[:len(probabilities)]
    p_value = draw_test(counts, probabilities) if len(probabilities) else None
    return {'draws_per_route': counts.tolist(), 'draw_test_p': p_value,
            'draws_follow_distribution': None if p_value is None else p_value >= FLAG_P}


def summary(log: RunLog) -> dict[str, Any]:
    """The JSON document of ``log-info``."""
    times = [m.log_time_ns for f in log.files for m in f.messages]
    first = log.files[0] if log.files else None
    dispatched = Counter(d.info.plan_id for d in log.dispatches)
    drawn: dict[str, list[int]] = {}
    for d in log.dispatches:
        drawn.setdefault(d.info.plan_id, []).append(d.info.route_index)
    errors = Counter(int(e.response.error_code) for e in log.exchanges
                     if e.response.error_code != 0)
    return {
        'source': str(log.source),
        'sessions': log.sessions,
        'node': first.session.node if first else None,
        'started': iso(first.session.started_ns) if first else None,
        'closed_cleanly': log.closed,
        'files': len(log.files),
        'partial_files': [p.name for p in log.partial],
        'time_span': {'first': iso(min(times)), 'last': iso(max(times)),
                      'seconds': (max(times) - min(times)) / 1e9} if times else None,
        'dispatch_seed': log.dispatch_seed,
        'parameters': start_parameters(log),
        'versions': first.versions if first else {},
        'plans': [{'plan_id': p.info.plan_id, 'file': p.file.path.name,
                   'value': p.distribution.value.game_value,
                   'guaranteed_value': p.distribution.value.guaranteed_value,
                   'routes': len(p.distribution.value.routes),
                   'ambush_sites': len(p.distribution.value.ambush_strategy),
                   'map': map_description(p), 'reward_map': bool(p.info.reward_topic),
                   'start': p.info.start, 'goal': p.info.goal,
                   'ambush_radius': p.info.settings.get('ambush_radius'),
                   'num_ambushes': p.info.settings.get('num_ambushes'),
                   'graph_type': p.info.settings.get('graph_type'),
                   'graph_seed': p.info.settings.get('seed'), 'solver': p.info.solver,
                   'site_rounds': p.info.site_rounds,
                   'dispatches': dispatched.get(p.info.plan_id, 0),
                   **draws(p, drawn.get(p.info.plan_id, []))} for p in log.plans],
        'plan_route_calls': len(log.exchanges),
        'plan_route_errors': {str(code): n for code, n in sorted(errors.items())},
        'dispatches': len(log.dispatches),
        'dispatches_by_service': dict(Counter(d.info.service for d in log.dispatches)),
        'missions': {mission_id: [m.info.event for m in log.missions
                                  if m.info.mission_id == mission_id]
                     for mission_id in dict.fromkeys(m.info.mission_id for m in log.missions)},
    }


def print_summary(doc: dict[str, Any]) -> None:
    closed = {True: 'closed cleanly', False: 'not closed cleanly (no metadata.yaml)',
              None: 'one file'}[doc['closed_cleanly']]
    print(f'run log {doc["source"]}: {closed}')
    print(f'  node {doc["node"]}, session {", ".join(doc["sessions"])}, started {doc["started"]}')
    span = doc['time_span']
    if span:
        print(f'  messages from {span["first"]} to {span["last"]} ({span["seconds"]:.3f} s)')
    print(f'  {doc["files"]} files' + (f', {len(doc["partial_files"])} partial (being written '
                                       'when the node stopped)' if doc['partial_files'] else ''))
    seed = doc['dispatch_seed']
    print('  route draws: ' + (f'seeded ({seed})' if seed is not None else 'OS entropy'))
    print('  parameters: ' + ', '.join(f'{k}={v!r}' for k, v in doc['parameters'].items()))
    print('  versions: ' + ', '.join(f'{k} {v}' for k, v in doc['versions'].items() if v))
    print(f'plans: {len(doc["plans"])}')
    for p in doc['plans']:
        print(f'  {p["plan_id"]}  value {p["value"]:.9g} (guaranteed {p["guaranteed_value"]:.6g})'
              f'  {p["routes"]} routes, {p["ambush_sites"]} ambush sites, dispatched '
              f'{p["dispatches"]}x')
        print(f'      {p["map"]}{" + reward map" if p["reward_map"] else ""}; start {p["start"]}, '
              f'goal {p["goal"]}, R {p["ambush_radius"]:g} m, k {p["num_ambushes"]}, '
              f'{p["graph_type"]} graph, seed {p["graph_seed"]}, solver {p["solver"]}'
              + (f', {p["site_rounds"]} site rounds' if p['site_rounds'] else ''))
        if p['draw_test_p'] is not None:
            verdict = 'follow' if p['draws_follow_distribution'] else 'DO NOT FOLLOW'
            print(f'      draws per route {p["draws_per_route"]}: they {verdict} the '
                  f'probabilities (chi-square p = {p["draw_test_p"]:.3g})')
    errors = ', '.join(f'{n} x code {c}' for c, n in doc['plan_route_errors'].items())
    print(f'plan_route calls: {doc["plan_route_calls"]}'
          + (f' (errors: {errors})' if errors else ''))
    by_service = ', '.join(f'{n} via {s}' for s, n in doc['dispatches_by_service'].items())
    print(f'dispatches: {doc["dispatches"]}' + (f' ({by_service})' if by_service else ''))
    print(f'missions: {len(doc["missions"])}')
    for mission_id, events in doc['missions'].items():
        print(f'  {mission_id}: {" -> ".join(events)}')


def run(args: argparse.Namespace) -> int:
    if args.reindex:
        path = reindex(Path(args.log))
        if not args.json:
            print(f'wrote {path}')
    doc = summary(read_log(args.log))
    if args.json:
        print_json(doc)
    else:
        print_summary(doc)
    return 0
