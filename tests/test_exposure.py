"""The exposure evaluator: exact on arrangements of route neighbourhoods, sound everywhere, and
the continuous game's and the sampled plan's routes held to it on polygon maps."""
from __future__ import annotations

import numpy as np
import pytest
from shapely.geometry import Point, box

from ambush_planner.continuous.cut import ambush_cut
from ambush_planner.continuous.game import solve_continuous
from ambush_planner.environments import random_environment
from ambush_planner import exposure as exposure_module
from ambush_planner.exposure import exposure, route_exposure
from ambush_planner.sampled import RewardField, SampledGameSettings, plan

REGION = box(-5, -10, 15, 10)


def line(*points) -> np.ndarray:
    return np.array(points, dtype=float)


@pytest.mark.parametrize('gap, expected', [(2.0, 1.0), (2.0 + 1e-3, 0.5), (2.0 - 1e-3, 1.0),
                                           (2.0 + 2e-4, 0.5), (3.0, 0.5)])
def test_two_parallel_routes_exactly(gap, expected):
    """Two routes of 1/2 each, ``gap`` apart, R = 1: the points between them are within R of
    both exactly when gap <= 2R (closed discs), including gap = 2R where that set is a line."""
    routes = [(0.5, line((0, 0), (10, 0))), (0.5, line((0, gap), (10, gap)))]
    e = exposure(routes, 1.0, REGION)
    assert e.settled
    assert e.attained == pytest.approx(expected, abs=1e-12)
    assert e.value == pytest.approx(expected, abs=1e-9)


def test_three_routes_meeting_at_one_point_only():
    """Three routes through the vertices of an equilateral triangle of circumradius R: only its
    centre is within R of all three (a set of measure zero)."""
    centre = np.array([5.0, 0.0])
    angles = np.pi / 2 + 2 * np.pi / 3 * np.arange(3)
    tips = centre + np.column_stack([np.cos(angles), np.sin(angles)])
    routes = [(1 / 3, line(centre + 3 * (t - centre), t)) for t in tips]
    e = exposure(routes, 1.0, REGION)
    assert e.attained >= 2 / 3 - 1e-12
    assert e.value >= 1.0 - 1e-12                 # sound: the centre gets all three
    assert route_exposure(routes, centre[None], 1.0 + 1e-9)[0] == pytest.approx(1.0)


def test_safe_zone_is_excluded_and_k_multiplies():
    routes = [(0.5, line((0, 0), (10, 5))), (0.5, line((0, 0), (10, -5)))]
    guarded = RewardField(layer=None, safe=((Point(0, 0), 3.0),))
    e = exposure(routes, 1.0, REGION, guarded)
    assert e.settled and e.attained == pytest.approx(0.5) and e.value == pytest.approx(0.5)
    assert exposure(routes, 1.0, REGION, guarded, num_ambushes=2).value == pytest.approx(1.0)
    assert exposure(routes, 1.0, REGION).value == pytest.approx(1.0)


def test_sound_against_dense_random_ambushes():
    rng = np.random.default_rng(5)
    probs = rng.dirichlet(np.ones(5))
    routes = [(float(p), np.cumsum(rng.normal(size=(9, 2)), axis=0) + [0.0, rng.uniform(-4, 4)])
              for p in probs]
    e = exposure(routes, 0.8, REGION)
    points = rng.uniform([-5, -10], [15, 10], size=(200_000, 2))
    assert route_exposure(routes, points, 0.8).max() <= e.value + 1e-12
    assert e.attained <= e.value
    assert e.settled and e.value - e.attained <= 1e-9


def test_many_overlapping_routes_are_measured_in_bounded_batches(monkeypatch):
    # Sixty routes over the same strip: every cell near it weighs every route's segments. In
    # batches of at most 5,000 candidate pairs (instead of millions) the measure is the same.
    rng = np.random.default_rng(9)
    routes = [(1 / 60, np.column_stack([np.linspace(0, 10, 40), rng.uniform(-0.3, 0.3, 40)]))
              for _ in range(60)]
    whole = exposure(routes, 0.8, REGION)
    monkeypatch.setattr(exposure_module, 'MAX_PAIRS', 5_000)
    batched = exposure(routes, 0.8, REGION)
    assert (batched.value, batched.attained, batched.worst) == \
        (whole.value, whole.attained, whole.worst)


def test_routes_that_share_their_pieces_are_measured_as_one():
    # Two routes exactly 2R apart (the maximum 1 on the line between them only), each driven
    # by thirty routes of 1/60: the same measure as the two at 1/2. Near a cell, the sixty
    # routes have two kinds of pieces, so their witness points are those of the two kinds'
    # three pairs (the pair's midpoint between them, and a point on each), each tried once.
    pair = [(0.5, line((0, 0), (10, 0))), (0.5, line((0, 2), (10, 2)))]
    copies = [(1 / 60, points) for _, points in pair for _ in range(30)]
    alone, shared = exposure(pair, 1.0, REGION), exposure(copies, 1.0, REGION)
    assert alone.value == pytest.approx(1.0) and alone.attained == pytest.approx(1.0)
    assert shared.value == pytest.approx(alone.value) and shared.worst == alone.worst
    assert shared.attained == pytest.approx(alone.attained)
    centres = np.array([[5.0, 1.0], [2.0, 1.0]])
    between, all_ = (exposure_module._witnesses(exposure_module._segments(routes, 0.25),
                                                centres, 1.0, 0.1) for routes in (pair, copies))
    assert len(between) == 2 and all(np.isclose(between[:, 1], 1.0))
    assert len(all_) <= 6 and len(np.unique(all_, axis=0)) == len(all_)
    assert all((all_ == point).all(axis=1).any() for point in between)


def test_witnesses_pair_only_the_most_probable_routes_when_there_are_many():
    # Forty distinct parallel routes 0.02 apart, the first the most probable: near a cell,
    # only the MAX_WITNESS_KINDS most probable are paired. Within 0.78 of each other, one
    # ambush between them catches all (exposure 1), found all the same.
    weights = np.arange(40, 0, -1, dtype=float)
    routes = [(float(w / weights.sum()), line((0, 0.02 * i), (10, 0.02 * i)))
              for i, w in enumerate(weights)]
    kept = exposure_module.MAX_WITNESS_KINDS
    points = exposure_module._witnesses(exposure_module._segments(routes, 0.25),
                                        np.array([[5.0, 0.4]]), 1.0, 0.1)
    assert 0 < len(points) <= kept * (kept - 1) // 2
    assert points[:, 1].max() <= 0.02 * (kept - 1) + 1e-9
    e = exposure(routes, 1.0, REGION)
    assert e.settled and e.value == pytest.approx(1.0) and e.attained == pytest.approx(1.0)


def test_witness_pairs_are_every_distinct_pair_of_kinds_in_the_order_first_found():
    # The pairs of piece sets the witnesses are tried for: those of two routes i < j, each
    # once, in the order of the first (i, j) that gives it, as a loop over all route pairs
    # finds them.
    rng = np.random.default_rng(7)
    for _ in range(200):
        kind = rng.integers(0, 6, size=int(rng.integers(0, 25))).tolist()
        naive = list(dict.fromkeys((kind[i], kind[j]) for i in range(len(kind))
                                   for j in range(i + 1, len(kind))))
        assert exposure_module._kind_pairs(kind) == naive


ENVIRONMENTS = [0, 1, 3, 5]


@pytest.mark.parametrize('index', ENVIRONMENTS)
def test_continuous_games_routes_have_exposure_one_over_l_r(index):
    """Theorem III.2's routes, l_R of them pairwise more than 2R apart with probability 1/l_R:
    no point of the map is within R of two, so the exposure is exactly 1/l_R."""
    env = random_environment(np.random.default_rng([2024, index]))
    game = solve_continuous(env, 0.8)
    assert game.optimal
    routes = [(1 / game.l_R, np.asarray(r.coords)) for r in game.blue_routes]
    e = exposure(routes, 0.8, env.free_space.envelope)
    assert e.settled
    assert e.attained == pytest.approx(1 / game.l_R, abs=1e-12)
    assert e.value == pytest.approx(1 / game.l_R, abs=1e-9)


@pytest.mark.parametrize('index', ENVIRONMENTS)
def test_sampled_plans_exposure_is_one_over_l_r_and_its_guarantee_tight(index):
    """With the defaults, the sampled plan's exposure to an ambush anywhere is the continuous
    optimum 1/l_R (from the critical graph), and its guarantee is sound and tight."""
    env = random_environment(np.random.default_rng([2024, index]))
    radius = 0.8
    optimum = 1 / ambush_cut(env, radius).l_R
    result = plan(env, SampledGameSettings(ambush_radius=radius, seed=0))
    routes = [(r.probability, r.points) for r in result.routes]
    e = exposure(routes, radius, env.free_space.envelope)
    assert e.attained == pytest.approx(optimum, rel=1e-9)
    assert e.value <= optimum * 1.02
    g = result.guarantee
    assert g.value >= e.attained - 1e-12                     # sound
    assert g.value <= 1.05 * e.attained                      # tight
