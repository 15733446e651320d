"""A full disk for tests: a small tmpfs mounted for the test, filled to the last byte."""
from __future__ import annotations

import subprocess
from pathlib import Path

import pytest


def mount_tmpfs(point: Path, size: str) -> None:
    """Mount a tmpfs of ``size`` (e.g. '256k') on ``point``; skip the test, with the reason,
    where this machine does not allow it (mounting needs root or CAP_SYS_ADMIN)."""
    point.mkdir(parents=True, exist_ok=True)
    run = subprocess.run(['mount', '-t', 'tmpfs', '-o', f'size={size},mode=0755', 'tmpfs',
                          str(point)], capture_output=True, text=True)
    if run.returncode != 0:
        pytest.skip('cannot mount a small tmpfs here to fill a disk: '
                    f'{(run.stderr or run.stdout).strip() or "mount failed"}')


def unmount(point: Path) -> None:
    subprocess.run(['umount', '-l', str(point)], capture_output=True)


def fill(directory: Path) -> None:
    """Fill the file system of ``directory`` to the last byte (pages, then single bytes)."""
    for name, block in (('filler', 4096), ('filler-tail', 1)):
        with open(directory / name, 'wb', buffering=0) as stream:
            try:
                while True:
                    stream.write(b'\0' * block)
            except OSError:
                pass


def make_room(directory: Path) -> None:
    """Free what :func:`fill` took."""
    for name in ('filler', 'filler-tail'):
        (directory / name).unlink(missing_ok=True)
