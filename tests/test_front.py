"""The length budget (one LP row, a Lagrangian certificate) and the exact Pareto front."""
import dataclasses

import numpy as np
import pytest

from ambush_planner import (InvalidGameError, NoPathError, certify, pareto_front, solve,
                            solve_lp, solve_uniform)
from ambush_planner.certificate import shortest_path_costs
from ambush_planner.fast import solve_fast

from .budgets import lengthy_grid, two_roads, two_roads_value


@pytest.mark.parametrize('budget', [1.0, 1.25, 1.5, 2.0, 2.5, 10.0])
@pytest.mark.parametrize('method', ['lp', 'fast'])
def test_two_roads_value_under_a_budget_is_derived_by_hand(budget, method):
    game = dataclasses.replace(two_roads(), max_length=budget)
    result = solve(game, method)
    assert result.value == pytest.approx(two_roads_value(budget), abs=1e-9)
    assert result.certificate.closes()
    assert game.expected_length(result.flow) <= budget + 1e-9
    # The length price is minus the slope of the value in the budget: 1/2 per metre while it
    # binds, 0 past the breakpoint, anything between at the breakpoint (a subgradient).
    if budget == 2.0:
        assert -1e-9 <= result.length_price <= 0.5 + 1e-9
    else:
        assert result.length_price == pytest.approx(0.5 if budget < 2.0 else 0.0, abs=1e-9)


def test_the_auto_method_does_not_take_theorem_ii3_under_a_budget():
    game = dataclasses.replace(two_roads(), max_length=1.5)
    assert solve(game).value == pytest.approx(0.75)
    assert solve(dataclasses.replace(game, max_length=None)).method == 'uniform'
    with pytest.raises(InvalidGameError, match='length budget'):
        solve_uniform(game)


def test_a_budget_below_the_shortest_path_has_no_route():
    game = dataclasses.replace(two_roads(), max_length=0.5)
    for method in ('lp', 'fast'):
        with pytest.raises(NoPathError, match='length budget'):
            solve(game, method)


@pytest.mark.parametrize('kwargs, match', [
    ({'max_length': 2.0}, 'needs arc_lengths'),
    ({'arc_lengths': np.ones(3)}, '3 entries'),
    ({'arc_lengths': np.array([1.0, -1.0, 0.0, 0.0])}, 'non-negative'),
    ({'arc_lengths': np.array([1.0, np.nan, 0.0, 0.0])}, 'finite'),
    ({'max_length': float('inf')}, 'finite'),
    ({'max_length': -1.0}, '>= 0'),
])
def test_lengths_and_budgets_are_validated(kwargs, match):
    game = two_roads() if match != 'needs arc_lengths' else \
        dataclasses.replace(two_roads(), arc_lengths=None)
    with pytest.raises(InvalidGameError, match=match):
        dataclasses.replace(game, **kwargs)


def test_the_certificate_refuses_a_flow_over_the_budget_and_its_lower_bound_is_sound():
    game = dataclasses.replace(two_roads(), max_length=1.5)
    long_road = np.array([0.0, 1.0, 0.0, 1.0])
    assert certify(game, long_road, np.array([0, 0.5, 0.5, 0])).upper == float('inf')
    optimum = solve_lp(game).value
    rng = np.random.default_rng(5)
    for _ in range(50):            # any RED strategy and price bound the value from below
        red = rng.dirichlet(np.ones(game.num_sites))
        price = float(rng.uniform(0, 2))
        assert certify(game, solve_lp(game).flow, red, price).lower <= optimum + 1e-12


@pytest.mark.parametrize('rewards, k', [('random', 1), ('uniform', 1), ('random', 2)])
def test_the_value_falls_as_the_budget_grows_and_the_fast_solver_matches_the_lp(rewards, k):
    game = lengthy_grid(cells=24, sites=16, rewards=rewards, num_ambushes=k)
    shortest = shortest_path_costs(game, game.arc_lengths)[game.sink]
    unbudgeted = solve_lp(game).value
    values = []
    for ratio in (1.0, 1.03, 1.1, 1.25, 1.6, 100.0):
        budgeted = dataclasses.replace(game, max_length=ratio * shortest)
        fast, reference = solve_fast(budgeted), solve_lp(budgeted)
        assert fast.certificate.closes(), fast.certificate
        assert fast.value == pytest.approx(reference.value, rel=1e-7, abs=1e-9)
        assert budgeted.expected_length(fast.flow) <= ratio * shortest * (1 + 1e-9)
        values.append(fast.value)
    assert all(a >= b - 1e-9 for a, b in zip(values, values[1:]))
    assert values[-1] == pytest.approx(unbudgeted, rel=1e-7)     # beta = infinity: no budget


def test_the_front_of_two_roads_is_its_two_breakpoints():
    front = pareto_front(two_roads())
    assert front.exact
    assert front.shortest_length == 1.0
    assert [(p.max_length, p.value) for p in front.points] == [
        pytest.approx((1.0, 1.0)), pytest.approx((2.0, 0.5))]


@pytest.mark.parametrize('rewards', ['random', 'uniform'])
def test_the_front_is_convex_its_chords_are_optimal_and_its_ends_are_the_extremes(rewards):
    game = lengthy_grid(cells=24, sites=16, rewards=rewards)
    front = pareto_front(game)
    points = front.points
    assert front.exact and len(points) >= 2
    shortest = shortest_path_costs(game, game.arc_lengths)[game.sink]
    assert points[0].max_length == pytest.approx(shortest)
    on_shortest = solve_lp(dataclasses.replace(game, max_length=shortest)).value
    assert points[0].value == pytest.approx(on_shortest, rel=1e-7)
    assert points[-1].value == pytest.approx(solve_lp(game).value, rel=1e-7)
    lengths = [p.max_length for p in points]
    values = [p.value for p in points]
    assert lengths == sorted(lengths) and all(a > b for a, b in zip(values, values[1:]))
    slopes = np.diff(values) / np.diff(lengths)
    assert np.all(np.diff(slopes) > 0)                         # strictly convex: breakpoints
    for a, b in zip(points, points[1:]):                       # linear between breakpoints
        for t in (0.25, 0.5):
            budget = a.max_length + t * (b.max_length - a.max_length)
            value = solve_lp(dataclasses.replace(game, max_length=budget)).value
            assert value == pytest.approx(a.value + t * (b.value - a.value), abs=1e-8)
    # Beyond the last breakpoint the budget no longer binds.
    past = solve_lp(dataclasses.replace(game, max_length=1.01 * points[-1].max_length))
    assert past.value == pytest.approx(points[-1].value, rel=1e-7)


def test_a_front_cut_short_says_so_and_needs_lengths():
    game = lengthy_grid(cells=24, sites=16, rewards='random')
    short = pareto_front(game, max_solves=3)
    assert not short.exact and short.solves == 3
    with pytest.raises(InvalidGameError, match='lengths'):
        pareto_front(dataclasses.replace(game, arc_lengths=None))
    with pytest.raises(InvalidGameError, match='max_solves'):
        pareto_front(game, max_solves=1)
