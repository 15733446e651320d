"""Test helpers: the shipped log, copies of it, MCAP files rewritten with changes, CLI runs."""
from __future__ import annotations

import shutil
from collections.abc import Callable
from pathlib import Path

import pytest
from mcap.reader import make_reader
from mcap.writer import CompressionType, Writer

from ambush_planner.cli import main
from ambush_planner.runlog import read_log
from ambush_planner.runlog.session import cpu_kernels

SHIPPED = Path(__file__).resolve().parents[1] / 'data' / 'run_log'

#: Whether this CPU runs the vector kernels the shipped log was recorded with: replay is bit for
#: bit only there (an LP with several optimal flows may settle on another vertex elsewhere).
ON_SHIPPED_CPU = read_log(SHIPPED).files[0].versions.get('cpu') == cpu_kernels()
#: The check the shipped log passes on this CPU.
SHIPPED_CHECK = 'exact' if ON_SHIPPED_CPU else 'equivalent'
#: Marks a test of the bit-for-bit replay of the shipped log (``tests/ros/test_recorder.py``
#: checks it on any CPU, with a log recorded there).
exact_on_shipped_cpu = pytest.mark.skipif(
    not ON_SHIPPED_CPU, reason=f'the shipped log was recorded with other CPU kernels than '
    f'{cpu_kernels()!r}: re-record it with python -m tests.ros.scenario tests/data/run_log')


def run_cli(capsys, *argv: str) -> tuple[int, str, str]:
    """``ambush-planner ARGV...`` in this process: exit code, stdout, stderr."""
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def copy_session(dst: Path, src: Path = SHIPPED) -> Path:
    shutil.copytree(src, dst)
    return dst


def rewrite(path: Path, change: Callable[[str, bytes], bytes]) -> None:
    """Rewrite ``path`` record by record, each message's data replaced by ``change(topic,
    data)`` (schemas, channels, metadata and times kept)."""
    with open(path, 'rb') as stream:
        reader = make_reader(stream)
        header, summary = reader.get_header(), reader.get_summary()
        messages = [(c.id, m.log_time, m.publish_time, change(c.topic, m.data))
                    for _, c, m in reader.iter_messages(log_time_order=False)]
        metadata = [(m.name, dict(m.metadata)) for m in reader.iter_metadata()]
    with open(path, 'wb') as stream:
        writer = Writer(stream, compression=CompressionType.ZSTD)
        writer.start(profile=header.profile, library=header.library)
        schemas = {i: writer.register_schema(s.name, s.encoding, s.data)
                   for i, s in summary.schemas.items()}
        channels = {i: writer.register_channel(c.topic, c.message_encoding, schemas[c.schema_id],
                                               dict(c.metadata))
                    for i, c in summary.channels.items()}
        for channel, log_time, publish_time, data in messages:
            writer.add_message(channels[channel], log_time, data, publish_time)
        for name, record in metadata:
            writer.add_metadata(name, record)
        writer.finish()
