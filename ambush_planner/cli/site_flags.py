"""The flags of the site and vertex generation on polygon maps, shared by ``sample`` and ``study``."""
from __future__ import annotations

import argparse


def add_site_generation_flags(p: argparse.ArgumentParser, *, on: str, rounds: str) -> None:
    """Add ``--gap-sites``, ``--offsets`` and ``--site-rounds`` (all default None: the settings'
    own default). ``on`` and ``rounds`` say in the help when the first two are on and how many
    rounds run by default."""
    p.add_argument('--gap-sites', action=argparse.BooleanOptionalAction, default=None,
                   help=f"RED's sites C_ik on the gaps between obstacles (default: {on})")
    p.add_argument('--offsets', action=argparse.BooleanOptionalAction, default=None,
                   help="graph vertices on the obstacles' offset curves at 2R multiples "
                        f'(default: {on})')
    p.add_argument('--site-rounds', type=int, metavar='N',
                   help='rounds of RED site generation where the routes are exposed '
                        f'(default: {rounds}; 0: none)')
