"""Files that appear complete or not at all: write ``NAME.part``, fsync, rename, fsync the dir.

Group commit: the files written inside one :func:`group_commit` block (in one thread) are
made durable together when it ends — one ``syncfs`` of their file system (each file fsync'ed
where ``syncfs`` is missing), then every rename, then one fsync of each directory — instead
of two fsyncs per file. A file of the group is complete on disk under its final name only
when the block has ended without error.

After a crash (or a power cut, thanks to the fsyncs) a file under its final name is always
complete; a ``.part`` file is one that was being written when the process died. Files are
created readable by their owner only (0600): run logs hold every realized route. A write that
fails (a full disk, say) removes its ``.part`` file and raises
:class:`~ambush_planner.runlog.errors.LogWriteError` naming the file and the free space.
"""
from __future__ import annotations

import ctypes
import os
import shutil
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO, Any

from .errors import LogWriteError
from .layout import PARTIAL_SUFFIX

#: Permissions of run-log files and directories: the owner's only.
FILE_MODE = 0o600
DIRECTORY_MODE = 0o700


_group = threading.local()


@contextmanager
def atomic_file(path: Path, mode: str = 'wb') -> Iterator[IO[Any]]:
    """Open ``path.part`` for writing; on success make it ``path`` (at the end of the
    :func:`group_commit` block it is written in, if any), on an error remove it (an OSError
    becomes a :class:`LogWriteError`)."""
    partial = path.with_name(path.name + PARTIAL_SUFFIX)
    group: list[tuple[Path, Path]] | None = getattr(_group, 'files', None)
    try:
        fd = os.open(partial, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, FILE_MODE)
        with os.fdopen(fd, mode) as stream:
            yield stream
            stream.flush()
            if group is None:
                os.fsync(stream.fileno())
        if group is None:
            os.replace(partial, path)
            fsync_directory(path.parent)
        else:
            group.append((partial, path))
    except BaseException as exc:
        _remove(partial)
        if isinstance(exc, OSError):
            raise write_error(path, exc) from None
        raise


@contextmanager
def group_commit() -> Iterator[None]:
    """Make the files written in this block (by this thread) durable together at its end
    (see the module docstring); raises :class:`LogWriteError` if that fails, and then none of
    them is left under its final name."""
    files: list[tuple[Path, Path]] = []
    _group.files = files
    try:
        yield
    except BaseException:
        for partial, _ in files:
            _remove(partial)
        raise
    finally:
        _group.files = None
    if not files:
        return
    try:
        _sync([partial for partial, _ in files])
        for partial, path in files:
            os.replace(partial, path)
        for directory in {path.parent for _, path in files}:
            fsync_directory(directory)
    except OSError as exc:
        for partial, path in files:
            _remove(partial)
            _remove(path)
        raise write_error(files[0][1], exc) from None


def _sync(paths: list[Path]) -> None:
    """Flush ``paths`` to disk: one ``syncfs`` of their file system, else an fsync each."""
    fd = os.open(paths[0], os.O_RDONLY)
    try:
        if _syncfs is not None and _syncfs(fd) == 0:
            return
    finally:
        os.close(fd)
    for path in paths:
        fd = os.open(path, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def _load_syncfs():
    try:
        return ctypes.CDLL('libc.so.6', use_errno=True).syncfs
    except (OSError, AttributeError):
        return None


_syncfs = _load_syncfs()


def _remove(path: Path) -> None:
    try:
        path.unlink(missing_ok=True)
    except OSError:
        pass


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
