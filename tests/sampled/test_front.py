"""The front and the length budget on the demo city: three east-west streets more than 2R apart.

Each street has its own ambush disc that meets no other street, so mixing the streets with
probabilities ``p1, p2, p3`` (shortest street first) is worth ``max(p)`` to RED. Minimising
``max(p)`` at expected length ``sum(p L)`` gives breakpoints at ``p = (1, 0, 0)``,
``(1/2, 1/2, 0)`` and ``(1/3, 1/3, 1/3)``: values 1, 1/2 and 1/3, linear between.
"""
from __future__ import annotations

import pytest

from ambush_planner.demo_map import demo_map
from ambush_planner.sampled import SampledGameSettings, plan, plan_front


@pytest.fixture(scope='module')
def city():
    grid, meta = demo_map()
    return grid, dict(start=tuple(meta['start']), goal=tuple(meta['goal'])), meta['ambush_radius']


@pytest.fixture(scope='module')
def front(city):
    grid, ends, radius = city
    return plan_front(grid, SampledGameSettings(ambush_radius=radius), **ends)


def test_the_demo_city_front_has_the_three_streets_breakpoints(front, city):
    grid, ends, radius = city
    assert front.exact
    assert [p.lp_value for p in front.plans] == pytest.approx([1, 1 / 2, 1 / 3], abs=1e-9)
    assert [p.value for p in front.plans] == pytest.approx([1, 1 / 2, 1 / 3], abs=1e-9)
    assert [len(p.routes) for p in front.plans] == [1, 2, 3]
    budgets = list(front.budgets)
    assert budgets[0] == pytest.approx(front.shortest_length, rel=1e-9)
    assert budgets == sorted(budgets)
    # The routes handed out (smoothed) drive no more than their budget.
    assert all(p.expected_length <= b * (1 + 1e-9) for p, b in zip(front.plans, budgets))
    # The right end is the unbudgeted optimum, at no more driving than the unbudgeted LP
    # plan's graph routes.
    unbudgeted = plan(grid, SampledGameSettings(ambush_radius=radius, exact_routes=False),
                      **ends)
    assert front.plans[-1].value == pytest.approx(unbudgeted.value, abs=1e-9)
    assert budgets[-1] <= unbudgeted.game.expected_length(unbudgeted.result.flow) + 1e-9
    assert unbudgeted.shortest_length == pytest.approx(front.shortest_length)


@pytest.mark.parametrize('ratio', [1.0, 1.1, 1.2, 1.3])
def test_a_budgeted_plan_lies_on_the_front(front, city, ratio):
    grid, ends, radius = city
    budgeted = plan(grid, SampledGameSettings(ambush_radius=radius, max_length_ratio=ratio),
                    **ends)
    budget = ratio * budgeted.shortest_length
    assert budgeted.expected_length <= budget * (1 + 1e-9)
    assert budgeted.certificate.closes()
    points = [(b, p.lp_value) for p, b in zip(front.plans, front.budgets)]
    budget = max(budget, points[0][0])               # equal but for rounding at ratio 1
    if budget >= points[-1][0]:
        on_front = points[-1][1]
    else:
        (a, va), (b, vb) = next((p, q) for p, q in zip(points, points[1:])
                                if p[0] <= budget <= q[0])
        on_front = va + (budget - a) / (b - a) * (vb - va)
    assert budgeted.lp_value == pytest.approx(on_front, abs=1e-8)
    assert budgeted.value >= budgeted.lp_value - 1e-9      # robust: the LP bounds it from above
