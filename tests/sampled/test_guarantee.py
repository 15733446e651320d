"""The continuous guarantee: it brackets RED's best reply with an ambush anywhere on the map."""
from __future__ import annotations

import numpy as np
import pytest
from shapely.geometry import Point, box

from ambush_planner.geometry import point_segment_distance
from ambush_planner.occupancy import OccupancyGrid
from ambush_planner.sampled import RewardField, continuous_guarantee

REGION = box(-5, -10, 15, 10)
UNIFORM = RewardField(layer=None)


def line(*points) -> np.ndarray:
    return np.array(points, dtype=float)


def best_reply_by_sampling(routes, field, radius, points) -> float:
    """max alpha(x) P(x) over the given points (a lower bound on the continuous best reply)."""
    alpha = field.at(points)
    load = np.zeros(points.shape[0])
    for p, pts in routes:
        d = np.min([point_segment_distance(points, a[None], b[None])
                    for a, b in zip(pts[:-1], pts[1:])], axis=0)
        load += p * (d <= radius)
    return float((alpha * load).max())


def test_one_route_is_always_caught():
    g = continuous_guarantee([(1.0, line((0, 0), (10, 0)))], UNIFORM, REGION, 1.0, 1 / 32)
    assert g.value == pytest.approx(1.0) and g.attained == pytest.approx(1.0)
    assert abs(g.worst[1]) <= 1.0


@pytest.mark.parametrize('gap, expected', [(2.2, 0.5), (1.9, 1.0), (2.05, 0.5)])
def test_two_parallel_routes(gap, expected):
    routes = [(0.5, line((0, 0), (10, 0))), (0.5, line((0, gap), (10, gap)))]
    g = continuous_guarantee(routes, UNIFORM, REGION, 1.0, 1 / 64)
    assert g.attained == pytest.approx(expected)
    assert g.attained <= g.value <= expected + 1e-3


def test_safe_zone_around_a_shared_start():
    """Two routes leaving one start point diverge by 53 degrees: within R of both only near
    the start. A safe zone of 3 m around it leaves RED one route at a time."""
    routes = [(0.5, line((0, 0), (10, 5))), (0.5, line((0, 0), (10, -5)))]
    open_start = continuous_guarantee(routes, UNIFORM, REGION, 1.0, 1 / 32)
    assert open_start.value == pytest.approx(1.0)
    guarded = RewardField(layer=None, safe=((Point(0, 0), 3.0),))
    g = continuous_guarantee(routes, guarded, REGION, 1.0, 1 / 32)
    assert g.attained == pytest.approx(0.5)
    assert g.value <= 0.5 + 1e-3


def test_reward_layer_takes_the_largest_reward_nearby_and_k_multiplies():
    data = np.zeros((20, 20), dtype=np.int8)
    data[10, 15] = 80                       # cell x in [15, 16), y in [10, 11) at 1 m cells
    region = box(0, 0, 20, 20)
    layer = RewardField(layer=OccupancyGrid(data, 1.0, (0.0, 0.0, 0.0)), region=region)
    routes = [(1.0, line((1, 11.5), (19, 11.5)))]
    g = continuous_guarantee(routes, layer, region, 1.0, 1 / 32)
    assert g.value == pytest.approx(0.8, abs=1e-3) and g.attained == pytest.approx(0.8)
    g2 = continuous_guarantee(routes, layer, region, 1.0, 1 / 32, num_ambushes=2)
    assert g2.value == pytest.approx(2 * g.value)
    # Off the layer (but on the map) rewards are 1, the worst case.
    wide = RewardField(layer=layer.layer, region=box(0, 0, 30, 20))
    assert continuous_guarantee([(1.0, line((1, 11.5), (29, 11.5)))], wide, box(0, 0, 30, 20),
                                1.0, 1 / 32).attained == pytest.approx(1.0)


def test_bound_holds_against_dense_random_ambushes():
    rng = np.random.default_rng(11)
    routes = []
    for _ in range(6):
        pts = np.cumsum(rng.normal(size=(8, 2)), axis=0) + [0.0, rng.uniform(-6, 6)]
        routes.append((1.0, pts))
    probs = rng.dirichlet(np.ones(6))
    routes = [(float(p), pts) for p, (_, pts) in zip(probs, routes)]
    field = RewardField(layer=None, safe=((Point(routes[0][1][0]), 0.7),))
    g = continuous_guarantee(routes, field, REGION, 0.8, 0.8 / 32)
    samples = rng.uniform([-5, -10], [15, 10], size=(40000, 2))
    sampled = best_reply_by_sampling(routes, field, 0.8, samples)
    assert sampled <= g.value + 1e-12
    assert g.attained <= g.value
    # The attained value is an actual ambush point's.
    assert best_reply_by_sampling(routes, field, 0.8, np.array([g.worst])) == \
        pytest.approx(g.attained)
    # Refining further can only tighten the bracket.
    fine = continuous_guarantee(routes, field, REGION, 0.8, 0.8 / 128)
    assert g.attained <= fine.attained <= fine.value <= g.value + 1e-12


def test_no_routes_no_reward():
    g = continuous_guarantee([], UNIFORM, REGION, 1.0, 0.1)
    assert g.value == 0.0 and g.worst is None
