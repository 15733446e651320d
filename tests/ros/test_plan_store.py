"""The node's plan store forgets its oldest plans by count and by total graph size."""
from collections import OrderedDict
from types import SimpleNamespace

from ambush_planner.ros.node import plans_to_forget


def store(*sizes: int) -> OrderedDict:
    return OrderedDict((f'{i:04d}', SimpleNamespace(plan_id=f'{i:04d}',
                                                    plan=SimpleNamespace(num_vertices=n)))
                       for i, n in enumerate(sizes))


def forgotten(plans, **bounds) -> list[str]:
    return [p.plan_id for p in plans_to_forget(plans, **bounds)]


def test_nothing_is_forgotten_within_the_bounds():
    assert forgotten(store(10, 20, 30), max_plans=3, max_vertices=60) == []


def test_the_oldest_go_first_by_count():
    assert forgotten(store(1, 1, 1, 1), max_plans=2, max_vertices=100) == ['0000', '0001']


def test_the_oldest_go_first_by_size():
    assert forgotten(store(50, 40, 30, 20), max_plans=10, max_vertices=60) == ['0000', '0001']


def test_the_newest_plan_is_kept_even_when_it_alone_is_too_large():
    assert forgotten(store(5, 500), max_plans=10, max_vertices=100) == ['0000']
    assert forgotten(store(500), max_plans=10, max_vertices=100) == []
