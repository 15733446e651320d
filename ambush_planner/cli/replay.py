"""``ambush-planner replay LOG``: prove that a run log reproduces, plan by plan.

Offline (default, no ROS needed): every logged plan is solved again in the pure core from the
logged map(s) and settings and compared with what the node published; every ``~/plan_route``
response and every dispatched route is checked against its plan (see
:mod:`ambush_planner.runlog.replay`). ``--publish``: play the logged maps and ``~/plan_route``
requests into a live node, as ``ros2 bag play`` would, and compare its answers with the logged
ones (start the node with the logged parameters first).

``--check equivalent``: a log recorded by another version passes when every plan re-solved now
has the same or a better value and guarantee and a closed certificate, and every dispatch was a
valid draw of its logged plan (the routes themselves may differ).

Exit codes: 0 reproduced (or equivalent), 1 a mismatch (or worse), 2 an unreadable or
truncated log.
"""
from __future__ import annotations

import argparse
import sys

from ..errors import InvalidSettingsError
from ..runlog import read_log
from ..runlog.replay import CHECKS, Report, ReplayReport, replay
from .output import print_json


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        'replay', help='re-solve every plan of a run log and check it reproduces',
        description='Re-solve every plan of a run log (MCAP session directory or file) in the '
                    'pure core and check value, routes, probabilities and dispatched paths. '
                    'Exit 0: reproduced; 1: a mismatch; 2: unreadable or truncated log.')
    p.add_argument('log', metavar='LOG', help='a session directory or one of its .mcap files')
    p.add_argument('--check', choices=CHECKS, default='exact',
                   help='exact (default): the same routes, bit for bit; equivalent: the same '
                        'or a better value and guarantee, a closed certificate, valid draws')
    p.add_argument('--json', action='store_true', help='print one JSON object')
    p.add_argument('--publish', action='store_true',
                   help='play the logged maps and plan_route requests into a live node (ROS 2) '
                        'and compare its answers with the logged ones')
    p.add_argument('--rate', type=float, default=1.0, metavar='R',
                   help='with --publish: playback rate of the logged timing (0 = no waiting); '
                        'default 1')
    p.add_argument('--timeout', type=float, default=60.0, metavar='S',
                   help='with --publish: seconds to wait for the node and for each answer')
    p.set_defaults(run=run)


def print_report(report: ReplayReport) -> None:
    if report.mode == 'live':
        print(f'replay of {report.source} into the live node: {len(report.calls)} plan_route '
              'calls')
    else:
        print(f'replay of {report.source}: {len(report.plans)} plans, {len(report.calls)} '
              f'plan_route calls, {len(report.dispatches)} dispatches')
    for r in report.reports:
        print(_line(r))
        for c in r.checks:
            if not c.ok:
                print(f'    MISMATCH {c.name}' + (f': {c.detail}' if c.detail else ''))
    for note in report.notes:
        print(f'note: {note}')
    if report.check == 'equivalent':
        verdicts = [r.info.get('verdict') for r in report.plans]
        print(f'result: {"equivalent" if report.ok else "NOT equivalent"} '
              f'({verdicts.count("same")} plans the same, {verdicts.count("better")} better, '
              f'{verdicts.count("worse")} worse; {report.mismatches} failed check(s))')
        return
    print('result: ' + ('reproduced, no mismatch' if report.ok else
                        f'{report.mismatches} mismatch(es)'))


def _line(r: Report) -> str:
    status = 'ok' if r.ok else 'MISMATCH'
    if r.kind == 'plan':
        verdict = f' ({r.info["verdict"]})' if 'verdict' in r.info else ''
        return (f'  plan {r.ident}: value {r.info["value"]:.9g}, {r.info["routes"]} routes: '
                f'{status}{verdict}')
    if r.kind == 'plan_route':
        what = (f'plan {r.info["plan_id"]}' if r.info['error_code'] == 0 else
                f'error {r.info["error_code"]} ({r.info.get("error_msg", "")[:60]})')
        return f'  plan_route call {r.ident}: {what}: {status}'
    if r.kind == 'dispatch':
        return (f'  dispatch {r.ident} ({r.info["service"]}): route {r.info["route_index"]} of '
                f'plan {r.info["plan_id"]} (p = {r.info["probability"]:.6g}): {status}')
    if r.kind == 'live':
        return f'  live plan_route call {r.ident}: {r.info.get("summary", "")}: {status}'
    return f'  {r.kind} {r.ident}: ' + '; '.join(c.detail for c in r.checks) + f': {status}'


def run(args: argparse.Namespace) -> int:
    log = read_log(args.log)
    if args.publish:
        if not (args.rate >= 0 and args.timeout > 0):
            raise InvalidSettingsError(f'--rate must be >= 0 and --timeout > 0 (got --rate '
                                       f'{args.rate:g}, --timeout {args.timeout:g})')
        from ..ros.log_player import publish               # rclpy only for --publish
        report = publish(log, rate=args.rate, timeout=args.timeout)
    else:
        report = replay(log, progress=None if args.json else
                        (lambda text: print(text, file=sys.stderr)), check=args.check)
    if args.json:
        print_json(report.as_dict())
    else:
        print_report(report)
    return 0 if report.ok else 1
