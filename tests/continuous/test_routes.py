"""BLUE's greedy uppermost routes, pairwise more than 2R apart."""
import numpy as np
import pytest
from shapely.geometry import LineString, Point

import ambush_planner.continuous.routes as separated
from ambush_planner.continuous.cut import TOUCH_TOLERANCE, ambush_cut, closed_gaps, critical_graph
from ambush_planner.continuous.game import solve_continuous
from ambush_planner.continuous.routes import neighbourhood, separated_routes, upper_chain
from ambush_planner.continuous.separation import check_routes
from ambush_planner.environments import corridor, paper_example, random_environment, rectangle


def test_routes_are_top_to_bottom_and_in_free_space():
    env = paper_example()
    result = solve_continuous(env, 1.3)
    routes = result.blue_routes
    # Ordered Top -> Bottom: start points go down the (vertical) source.
    starts = [r.coords[0][1] for r in routes]
    assert starts == sorted(starts, reverse=True)
    free = env.free_space.buffer(1e-6)
    assert all(free.covers(r) for r in routes)
    assert all(env.source.distance(Point(r.coords[0])) < 1e-6 for r in routes)
    assert all(env.sink.distance(Point(r.coords[-1])) < 1e-6 for r in routes)


def test_first_route_hugs_top():
    env = corridor(10, 6)
    route = upper_chain(env, env.free_space)
    assert route.equals(LineString([(0, 6), (10, 6)]))


def test_neighbourhood_contains_the_open_neighbourhood():
    route = LineString([(0, 0), (3, 0), (3, 3), (6, 1)])
    area = neighbourhood(route, 1.0, route.buffer(5))
    assert route.distance(area.boundary) >= 1.0 - 1e-9


@pytest.mark.parametrize('seed', range(2))
def test_random_environments_at_exact_multiples(seed):
    """Radii making a critical-graph edge an exact multiple of 2R (RED's discs touch on it)."""
    rng = np.random.default_rng(2000 + seed)
    for _ in range(10):
        env = random_environment(rng, num_holes=int(rng.integers(1, 6)))
        graph = critical_graph(env)
        lengths = sorted(d['length'] for *_, d in graph.edges(data=True))
        length = lengths[int(rng.integers(len(lengths)))]
        for multiple in (1, 2, 3):
            result = solve_continuous(env, length / (2 * multiple), graph=graph)
            assert result.separation_ok and result.optimal, (env.to_dict(), length, multiple)


@pytest.mark.parametrize('excess, l_r', [(1e-3, 4), (1e-6, 4), (1e-8, 4), (1e-10, 3), (0.0, 3)])
def test_tight_corridor_near_an_exact_multiple(excess, l_r):
    """Height 2R (3 + excess): 4 routes fit (spacing 2R (1 + excess/3) > 2R) down to excesses
    the count's MULTIPLE_TOLERANCE treats as 0; RED and BLUE agree on both sides of it."""
    result = solve_continuous(corridor(10, 3 + excess), 0.5)
    assert result.l_R == l_r and result.routes_found == l_r and result.optimal


def test_routes_avoid_a_closed_gap():
    """A hole touching Top at one vertex closes the passage above it: no route may squeeze
    through the touching point (route 1 would, hugging Top, if the gap were not closed)."""
    env = rectangle(10, 6, [[[4, 2], [6, 2], [5, 6]]])
    routes = separated_routes(env, 0.5, 3)
    assert len(routes) == 2                     # both below the hole: l_R = ceil(2 / 1) = 2
    assert all(r.distance(Point(5, 6)) > TOUCH_TOLERANCE / 2 for r in routes)
    middle = LineString([(5, 0), (5, 6)])
    assert all(r.intersection(middle).bounds[3] <= 2.0 for r in routes)   # under the hole
    gaps = closed_gaps(critical_graph(env))
    assert check_routes(env, routes, 0.5, gaps).ok
    along_top = LineString([(0, 6), (10, 6)])           # through the touching point
    assert check_routes(env, [along_top], 0.5).valid == (True,)
    assert check_routes(env, [along_top], 0.5, gaps).valid == (False,)


def test_dense_lines_fall_back_on_per_segment_buffers(monkeypatch):
    """With 256 segments per quarter circle GEOS cuts the buffer of a long, dense route by a
    few per cent; the per-segment fallback keeps the construction exact."""
    calls = []
    original = separated._capsules
    monkeypatch.setattr(separated, '_capsules', lambda *a: calls.append(a) or original(*a))
    rng = np.random.default_rng(1002)
    env = random_environment(rng, num_holes=int(rng.integers(1, 7)))
    l_r = ambush_cut(env, 0.15).l_R
    routes = separated_routes(env, 0.15, l_r, quad_segs=256)
    assert calls and len(routes) == l_r and check_routes(env, routes, 0.15).ok
