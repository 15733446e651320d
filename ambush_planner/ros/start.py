"""``ambush_planner_node``'s entry point: a SIGINT or SIGTERM while the node's modules are
still loading ends the process at once with status 0 (nothing is open yet); once they have
loaded, either signal raises :class:`KeyboardInterrupt` in the main thread, which
:func:`ambush_planner.ros.node.main` turns into a clean shutdown.

This module imports nothing heavy, so its handlers are in place before numpy, scipy or rclpy
load (seconds on a busy computer). A crash in native code (a fatal signal) prints every
thread's Python stack to stderr (:mod:`faulthandler`), so the node's log says where."""
from __future__ import annotations

import faulthandler
import os
import signal


def _exit_now(signum: int, frame: object) -> None:
    os._exit(0)


def _interrupt(signum: int, frame: object) -> None:
    raise KeyboardInterrupt


def main(args: list[str] | None = None) -> None:
    faulthandler.enable()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, _exit_now)
    from .node import main as node_main        # noqa: PLC0415 - after the handlers, on purpose
    # From here both signals stop the node as an interrupt does (node.main shuts down cleanly).
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, _interrupt)
    node_main(args)


if __name__ == '__main__':
    main()
