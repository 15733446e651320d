"""Replay run logs in a test suite: a regression test of the planner against recorded runs.

    from ambush_planner.testing import replay_log

    def test_the_field_logs_still_hold():
        replay_log('tests/data/van_07_monday').assert_equivalent()

:func:`replay_log` re-solves every plan of a run log (a session directory, a file, or a
directory of sessions) with the installed planner and checks it with the ``equivalent`` check
by default (:mod:`ambush_planner.runlog.replay`): same or better value and guarantee, a closed
certificate, every dispatch a valid draw of its logged plan. ``check='exact'`` asks for the
same routes, bit for bit (same sources, versions and CPU kernels).
"""
from __future__ import annotations

from pathlib import Path

from .runlog import read_log
from .runlog.replay import ReplayReport, replay

__all__ = ['ReplayReport', 'replay_log']


def replay_log(path: str | Path, check: str = 'equivalent') -> ReplayReport:
    """The replay report of the run log at ``path`` (raises
    :class:`~ambush_planner.runlog.errors.UnreadableLogError` for an unreadable one)."""
    return replay(read_log(path), check=check)
