"""The continuous game (Theorem III.2): RED's points, their barrier, BLUE's separated routes."""
from fractions import Fraction

import numpy as np
import pytest

from ambush_planner.continuous.cut import ambush_cut, critical_graph
from ambush_planner.continuous.game import ambush_points, red_separation, solve_continuous
from ambush_planner.continuous.routes import separated_routes
from ambush_planner.continuous.separation import discs_separate
from ambush_planner.environments import (corridor, corridor_with_hole, hole_touching_top,
                                         paper_example, random_environment, rectangle,
                                         two_holes_in_series)

HAND_BUILT = [
    ('corridor', corridor(10, 6), {0.5: 6, 1.0: 3, 1.3: 3, 1.5: 2, 2.0: 2}),
    ('corridor_with_hole', corridor_with_hole(10, 6, (4, 2, 6, 3)),
     {0.4: 7, 0.5: 5, 0.75: 4, 1.0: 3, 1.5: 2}),
    ('two_holes_in_series', two_holes_in_series(10, 6, gaps=(1.0, 1.5, 2.0)),
     {0.25: 9, 0.5: 5, 1.0: 3, 2.0: 2}),
    ('hole_touching_top', hole_touching_top(10, 6, (4, 3, 6, 6)), {0.5: 3, 1.0: 2, 1.5: 1}),
    ('hole_touching_top_at_a_vertex', rectangle(10, 6, [[[4, 2], [6, 2], [5, 6]]]),
     {0.5: 2, 1.0: 1}),
    ('exact_multiple_after_rounding', corridor(1.0, 0.1 * 3), {0.05: 3}),
    ('paper_example', paper_example(), {0.5: 9, 1.0: 5, 1.3: 5, 2.0: 3}),
]
CASES = [(name, env, r, l) for name, env, answers in HAND_BUILT for r, l in answers.items()]


@pytest.mark.parametrize('name, env, radius, l_r', CASES, ids=[f'{c[0]}-R{c[2]}' for c in CASES])
def test_hand_built_optimal(name, env, radius, l_r):
    result = solve_continuous(env, radius)
    assert result.l_R == l_r and result.value == Fraction(1, l_r)
    assert len(result.ambush_points) == l_r
    assert result.separation_ok
    assert result.routes_found == l_r and result.routes.ok
    assert result.routes.min_separation > 2 * radius
    assert result.blue_probability == Fraction(1, l_r)
    assert result.optimal and result.lower == result.upper == Fraction(1, l_r)
    # No more than l_R separated routes exist (Theorem III.1); the greedy agrees.
    assert len(separated_routes(env, radius, l_r + 1)) == l_r


def test_ambush_points_formula():
    cut = ambush_cut(corridor_with_hole(10, 6, (4, 2, 6, 3)), 0.5)
    (x_top, _), (x_bottom, _) = cut.segments[0].coords[0], cut.segments[1].coords[0]
    expected = [(x_top, 6 - 0.5), (x_top, 6 - 1.5), (x_top, 6 - 2.5),   # 3 m gap, n = 3
                (x_bottom, 2 - 0.5), (x_bottom, 2 - 1.5)]             # 2 m gap, n = 2
    np.testing.assert_allclose(ambush_points(cut), expected, atol=1e-12)


@pytest.mark.parametrize('height, radius, m', [(4.0, 1.0, 2), (6.0, 0.5, 6), (5.2, 1.3, 2)])
def test_exact_multiple_uses_ceil_points(height, radius, m):
    """|s| = 2R m: m closed discs (touching on the segment) separate, as ceil says; the paper's
    floor + 1 = m + 1 points would separate too but cost one ambush more than l_R counts."""
    env = corridor(10, height)
    cut = ambush_cut(env, radius)
    assert cut.l_R == m
    points = ambush_points(cut)
    assert len(points) == m
    assert red_separation(env, cut).separated
    # Tight: discs 0.1 % smaller than R no longer separate.
    assert not discs_separate(env, points, radius * 0.999).separated
    # And BLUE does realise m routes, e.g. for m = 2 one along each wall.
    result = solve_continuous(env, radius)
    assert result.routes_found == m and result.optimal


def test_removing_one_ambush_breaks_the_barrier():
    env = paper_example()
    cut = ambush_cut(env, 1.3)
    points = ambush_points(cut)
    for k in range(len(points)):
        assert not discs_separate(env, points[:k] + points[k + 1:], 1.3).separated


def test_fewer_routes_are_reported_honestly():
    env = paper_example()
    cut = ambush_cut(env, 1.3)
    result = solve_continuous(env, 1.3)
    partial = type(result)(env=env, radius=1.3, cut=cut, ambush_points=result.ambush_points,
                           separation=result.separation, blue_routes=result.blue_routes[:3],
                           routes=result.routes)
    assert partial.routes_found == 3 < partial.l_R
    assert not partial.optimal
    assert (partial.lower, partial.upper) == (Fraction(1, 5), Fraction(1, 3))


def test_no_routes_option():
    result = solve_continuous(corridor(10, 6), 1.0, routes=False)
    assert result.blue_routes == () and result.routes_found == 0
    assert result.upper == 1 and not result.optimal and result.separation_ok


RADII = (0.15, 0.3, 0.55, 0.9, 1.4, 2.2)


@pytest.mark.parametrize('seed', range(5))
def test_random_environments(seed):
    """10 seeded random environments per seed (50 in all), five radii each: RED's discs always
    separate; l_R is non-increasing in R; BLUE's greedy finds l_R separated routes."""
    rng = np.random.default_rng(1000 + seed)
    for _ in range(10):
        env = random_environment(rng, num_holes=int(rng.integers(1, 7)))
        graph = critical_graph(env)
        previous = None
        for radius in RADII:
            result = solve_continuous(env, radius, graph=graph)
            assert result.separation_ok, (env.to_dict(), radius)
            assert result.routes.ok and result.routes_found == result.l_R, (env.to_dict(), radius)
            assert result.optimal
            if radius == 0.55:      # and no (l_R + 1)-th separated route exists
                assert len(separated_routes(env, radius, result.l_R + 1)) == result.l_R
            if previous is not None:
                assert result.l_R <= previous
            previous = result.l_R
