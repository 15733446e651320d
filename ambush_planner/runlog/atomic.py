"""Files that appear complete or not at all: write ``NAME.part``, fsync, rename, fsync the dir.

After a crash (or a power cut, thanks to the fsyncs) a file under its final name is always
complete; a ``.part`` file is one that was being written when the process died. Files are
created readable by their owner only (0600): run logs hold every realized route. A write that
fails (a full disk, say) removes its ``.part`` file and raises
:class:`~ambush_planner.runlog.errors.LogWriteError` naming the file and the free space.
"""
from __future__ import annotations

import os
import shutil
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO, Any

from .errors import LogWriteError
from .layout import PARTIAL_SUFFIX

#: Permissions of run-log files and directories: the owner's only.
FILE_MODE = 0o600
DIRECTORY_MODE = 0o700


@contextmanager
def atomic_file(path: Path, mode: str = 'wb') -> Iterator[IO[Any]]:
    """Open ``path.part`` for writing; on success make it ``path``, on an error remove it
    (an OSError becomes a :class:`LogWriteError`)."""
    partial = path.with_name(path.name + PARTIAL_SUFFIX)
    try:
        fd = os.open(partial, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, FILE_MODE)
        with os.fdopen(fd, mode) as stream:
            yield stream
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(partial, path)
        fsync_directory(path.parent)
    except BaseException as exc:
        try:
            partial.unlink(missing_ok=True)
        except OSError:
            pass
        if isinstance(exc, OSError):
            raise write_error(path, exc) from None
        raise


def write_error(path: Path, exc: OSError) -> LogWriteError:
    """The error of a failed write of ``path``: what failed, why, and the free space left."""
    return LogWriteError(f'cannot write {path}: {exc.strerror or exc} '
                         f'({free_space_text(path.parent)})')


def free_space(directory: Path) -> int | None:
    """Bytes free for ``directory``'s file system (None if it cannot be asked)."""
    try:
        return shutil.disk_usage(directory).free
    except OSError:
        return None


def free_space_text(directory: Path) -> str:
    free = free_space(directory)
    return 'free space unknown' if free is None else f'{free / 2**20:.1f} MiB free'


def fsync_directory(directory: Path) -> None:
    """Make a rename in ``directory`` durable (a no-op where directories cannot be opened)."""
    try:
        fd = os.open(directory, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    finally:
        os.close(fd)
