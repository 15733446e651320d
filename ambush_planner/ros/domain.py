"""A private ROS_DOMAIN_ID for demos and tests, so parallel runs on one host never cross-talk."""
from __future__ import annotations

import fcntl
import os
import random
from pathlib import Path
from typing import IO

#: Fast DDS maps domain d to UDP ports 7400 + 250 d + ...; ids up to 232 are valid.
DOMAIN_IDS = range(1, 230)


class DomainLease:
    """An exclusive ROS_DOMAIN_ID on this host, held by a file lock until :meth:`release`."""

    def __init__(self, lock_dir: str | Path | None = None) -> None:
        lock_dir = Path(lock_dir or os.environ.get('TMPDIR', '/tmp'))
        for candidate in random.sample(list(DOMAIN_IDS), len(DOMAIN_IDS)):
            handle = open(lock_dir / f'ambush_planner_domain_{candidate}.lock', 'w')
            try:
                fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                handle.close()
                continue
            self.domain_id = candidate
            self._handle: IO[str] | None = handle
            return
        raise RuntimeError('no free ROS_DOMAIN_ID on this host')

    def release(self) -> None:
        if self._handle is not None:
            self._handle.close()
            self._handle = None

    def __enter__(self) -> DomainLease:
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()


def local_ros_env(domain_id: int, **extra: str) -> dict[str, str]:
    """This process's environment with ``domain_id`` and localhost-only discovery."""
    env = dict(os.environ)
    env.update(ROS_DOMAIN_ID=str(domain_id), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
               PYTHONUNBUFFERED='1', RCUTILS_COLORIZED_OUTPUT='0')
    env.pop('ROS_STATIC_PEERS', None)
    env.update(extra)
    return env
