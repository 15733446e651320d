"""Files that appear complete or not at all: write ``NAME.part``, fsync, rename, fsync the dir.

After a crash (or a power cut, thanks to the fsyncs) a file under its final name is always
complete; a ``.part`` file is one that was being written when the process died.
"""
from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO, Any

from .layout import PARTIAL_SUFFIX


@contextmanager
def atomic_file(path: Path, mode: str = 'wb') -> Iterator[IO[Any]]:
    """Open ``path.part`` for writing; on success make it ``path``, on an error remove it."""
    partial = path.with_name(path.name + PARTIAL_SUFFIX)
    try:
        with open(partial, mode) as stream:
            yield stream
            stream.flush()
            os.fsync(stream.fileno())
    except BaseException:
        partial.unlink(missing_ok=True)
        raise
    os.replace(partial, path)
    fsync_directory(path.parent)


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
