"""Fixtures for tests over real DDS: a private domain, node processes, a client."""
from __future__ import annotations

import pytest

from .harness import DomainLease, NodeProcess, RosClient


@pytest.fixture
def domain_id():
    lease = DomainLease()
    yield lease.domain_id
    lease.release()


@pytest.fixture
def start_node(domain_id, tmp_path):
    """``start_node(parameters=..., ...)`` starts a node process; all are stopped at teardown."""
    started: list[NodeProcess] = []

    def start(**kwargs) -> NodeProcess:
        log = tmp_path / f'node_{len(started)}.log'
        # Run logs go to the test's own directory unless a test says otherwise.
        kwargs['parameters'] = {'log_dir': str(tmp_path / 'run_logs'), **kwargs.get('parameters', {})}
        node = NodeProcess(domain_id, log, **kwargs)
        started.append(node)
        return node

    yield start
    for node in started:
        node.stop()
        print(f'--- {node.log_path} ---\n{node.output()}')   # shown when the test fails


@pytest.fixture
def client(domain_id):
    c = RosClient(domain_id)
    yield c
    c.close()
