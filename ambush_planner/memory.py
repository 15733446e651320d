"""A process's resident memory, and giving freed memory back to the operating system (Linux).

Python and glibc keep freed memory for reuse: after one large message or solve a process stays
at its peak size. :func:`release_memory` collects garbage and asks glibc to return free pages
(``malloc_trim``); :func:`resident_bytes` reads a process's resident set size.
"""
from __future__ import annotations

import ctypes
import gc
import os

_PAGE = os.sysconf('SC_PAGE_SIZE') if hasattr(os, 'sysconf') else 4096


def resident_bytes(pid: int | None = None) -> int | None:
    """Resident set size of process ``pid`` (default: this one) in bytes; None if unknown."""
    try:
        with open(f'/proc/{pid or os.getpid()}/statm', encoding='ascii') as statm:
            return int(statm.read().split()[1]) * _PAGE
    except (OSError, ValueError, IndexError):
        return None


def release_memory() -> None:
    """Collect garbage and return free heap pages to the OS (a no-op without glibc)."""
    gc.collect()
    try:
        ctypes.CDLL('libc.so.6').malloc_trim(0)
    except (OSError, AttributeError):
        pass
