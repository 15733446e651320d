"""``ambush_planner_node``'s entry point: a SIGINT or SIGTERM while the node's modules are
still loading ends the process at once with status 0 (nothing is open yet); from
``rclpy.init`` on, the node's own handlers take over (:func:`ambush_planner.ros.node.main`).

This module imports nothing heavy, so its handlers are in place before numpy, scipy or rclpy
load (seconds on a busy computer). A crash in native code (a fatal signal) prints every
thread's Python stack to stderr (:mod:`faulthandler`), so the node's log says where."""
from __future__ import annotations

import faulthandler
import os
import signal


def _exit_now(signum: int, frame: object) -> None:
    os._exit(0)


def main(args: list[str] | None = None) -> None:
    faulthandler.enable()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, _exit_now)
    from .node import main as node_main        # noqa: PLC0415 - after the handlers, on purpose
    # rclpy's handlers chain to the ones they replace: give them Python's defaults.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    node_main(args)


if __name__ == '__main__':
    main()
