"""Run real nodes in their own processes and call them over DDS from the test process."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor

from ambush_planner.ros.client_warm_up import settle
from ambush_planner.ros.domain import DomainLease, local_ros_env
from ambush_planner.ros.qos import LATCHED

__all__ = ['DiagnosticsListener', 'DomainLease', 'LATCHED', 'NodeProcess', 'RosClient', 'level',
           'wait_for_map']



class NodeProcess:
    """A node started as ``python -m MODULE --ros-args ...`` in its own process."""

    def __init__(self, domain_id: int, log_path: Path, module: str = 'ambush_planner.ros.start',
                 parameters: dict[str, object] | None = None, args: list[str] | None = None,
                 env: dict[str, str] | None = None) -> None:
        cmd = [sys.executable, '-m', module] + list(args or [])
        if parameters:
            cmd.append('--ros-args')
            for name, value in parameters.items():
                cmd += ['-p', f'{name}:={_param(value)}']
        self.log_path = log_path
        self._log = open(log_path, 'w')
        self.process = subprocess.Popen(cmd, env=local_ros_env(domain_id, **(env or {})),
                                        stdout=self._log, stderr=subprocess.STDOUT)

    @property
    def pid(self) -> int:
        return self.process.pid

    def output(self) -> str:
        if not self._log.closed:
            self._log.flush()
        return self.log_path.read_text()

    def stop(self, sig: int = signal.SIGINT, timeout: float = 20.0) -> int:
        """Send ``sig`` and wait; returns the exit code (kills after ``timeout``)."""
        if self.process.poll() is None:
            self.process.send_signal(sig)
            try:
                self.process.wait(timeout)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        self._log.close()
        return self.process.returncode


def _param(value: object) -> str:
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, str):                  # a YAML single-quoted string, '' included
        return "'" + value.replace("'", "''") + "'"
    return str(value)


class RosClient:
    """A client node in the test process, on its own context and domain."""

    def __init__(self, domain_id: int, name: str = 'test_client') -> None:
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node(f'{name}_{os.getpid()}', context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._clients: dict[tuple[type, str], object] = {}
        self._settled: set[tuple[type, str]] = set()

    def client(self, srv_type: type, name: str):
        key = (srv_type, name)
        if key not in self._clients:
            self._clients[key] = self.node.create_client(srv_type, name)
        return self._clients[key]

    def wait_for_service(self, srv_type: type, name: str, timeout: float = 30.0) -> None:
        client = self.client(srv_type, name)
        deadline = time.monotonic() + timeout
        while not client.service_is_ready():
            if time.monotonic() > deadline:
                raise TimeoutError(f'service {name} did not appear within {timeout} s')
            self.executor.spin_once(timeout_sec=0.1)
        if (srv_type, name) not in self._settled:     # see ambush_planner.ros.client_warm_up
            settle(self.executor)
            self._settled.add((srv_type, name))

    def call(self, srv_type: type, name: str, request, timeout: float = 60.0):
        """Call a service and return its response (waits for the service first)."""
        self.wait_for_service(srv_type, name, timeout)
        future = self.client(srv_type, name).call_async(request)
        self.executor.spin_until_future_complete(future, timeout_sec=timeout)
        if not future.done():
            raise TimeoutError(f'no answer from {name} within {timeout} s')
        return future.result()

    def spin_until(self, predicate, timeout: float = 30.0) -> bool:
        deadline = time.monotonic() + timeout
        while not predicate():
            if time.monotonic() > deadline:
                return False
            self.executor.spin_once(timeout_sec=0.05)
        return True

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


class DiagnosticsListener:
    """The node's ``/diagnostics`` reports, as the client receives them."""

    def __init__(self, client) -> None:
        self.arrays: list[DiagnosticArray] = []
        client.node.create_subscription(DiagnosticArray, '/diagnostics', self.arrays.append, 10)

    def latest(self, client, predicate=lambda statuses: True, timeout: float = 30.0,
               node: str = '') -> dict:
        """The statuses of the first report (of ``node``, a fully qualified name, if given)
        received after this call for which ``predicate`` holds (``{part: DiagnosticStatus}``)."""
        seen = len(self.arrays)
        found: dict = {}

        def arrived() -> bool:
            for array in self.arrays[seen:]:
                if node and not any(s.hardware_id == node for s in array.status):
                    continue
                statuses = {s.name.split(': ', 1)[1]: s for s in array.status}
                if predicate(statuses):
                    found.update(statuses)
                    return True
            return False
        assert client.spin_until(arrived, timeout), 'no matching /diagnostics report'
        return found




def level(status) -> int:
    """A DiagnosticStatus level as an int (rclpy gives a byte)."""
    return status.level[0] if isinstance(status.level, bytes) else int(status.level)


def wait_for_map(client, node: str, timeout: float = 30.0) -> None:
    """Until ``node`` (fully qualified) reports on /diagnostics that it holds a map."""
    DiagnosticsListener(client).latest(client, lambda s: level(s['map']) == 0, timeout, node)
