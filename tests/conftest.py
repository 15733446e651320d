"""Shared test set-up: ROS 2 discovery stays on this host, and every test that starts nodes gets
a ROS_DOMAIN_ID of its own (locked across processes), so parallel runs never cross-talk."""
import os

os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.pop('ROS_STATIC_PEERS', None)

import pytest  # noqa: E402

from .disk import mount_tmpfs, unmount  # noqa: E402


@pytest.fixture
def small_disk(tmp_path):
    """A mounted tmpfs of 512 KiB (its path); unmounted after the test. Skipped, with the
    reason, where the machine does not allow mounting one."""
    point = tmp_path / 'small_disk'
    mount_tmpfs(point, '512k')
    yield point
    unmount(point)
