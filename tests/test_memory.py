"""A process's resident size, and giving freed memory back."""
import os

from ambush_planner.memory import release_memory, resident_bytes


def test_resident_bytes_reads_this_process_and_another():
    mine = resident_bytes()
    assert mine > 2**20 and abs(resident_bytes(os.getpid()) - mine) < 2**26
    assert resident_bytes(1) is None or resident_bytes(1) > 0
    assert resident_bytes(2**22 + 12345) is None                    # no such process


def test_freed_memory_goes_back_to_the_os():
    before = resident_bytes()
    held = [bytes([i % 256]) * 64 for i in range(1_000_000)]       # ~100 MB of small objects
    grown = resident_bytes()
    assert grown > before + 50 * 2**20
    del held
    release_memory()
    assert resident_bytes() < grown - 40 * 2**20
