"""``ambush-planner``: the command line of the pure core. One module per sub-command.

Exit codes: 0 success, 1 a check failed (e.g. replay mismatch), 2 bad input (clear message).
"""
from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from ..errors import AmbushPlannerError
from . import front, log_info, network, polygon, replay, sample, study

#: Sub-command modules; each has ``register(subparsers)`` that sets ``run`` on its parser.
COMMANDS = [network, polygon, sample, front, study, replay, log_info]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog='ambush-planner',
        description='Optimal randomized routes against an ambushing adversary '
                    '(Boidot, Marzuoli, Feron: ambush games).')
    subparsers = parser.add_subparsers(dest='command', required=True, metavar='COMMAND')
    for command in COMMANDS:
        command.register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.run(args) or 0)
    except AmbushPlannerError as exc:
        print(f'ambush-planner {args.command}: error: {exc}', file=sys.stderr)
        return 2
    except BrokenPipeError:                    # e.g. piped into `head`
        sys.stderr.close()
        return 0
    except KeyboardInterrupt:
        print('ambush-planner: interrupted', file=sys.stderr)
        return 130


if __name__ == '__main__':
    sys.exit(main())
