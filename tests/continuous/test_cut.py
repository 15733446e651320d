"""Critical graph, ambush counts and ambush-minimal cuts (Section III.A-B)."""
import math
from fractions import Fraction

import pytest
from shapely.geometry import Point

from ambush_planner.continuous.cut import (BOTTOM, TOP, TOUCH_TOLERANCE, ambush_count,
                                           ambush_cut, check_radius, critical_graph,
                                           edge_segment, shortest_cut_path)
from ambush_planner.environments import (corridor, corridor_with_hole, hole_touching_top,
                                         paper_example, rectangle, two_holes_in_series)
from ambush_planner.errors import InvalidGameError, NoPathError


# --- ambush counts ---------------------------------------------------------------------------
@pytest.mark.parametrize('length, radius, count', [
    (6.0, 1.0, 3),            # exact multiple: 3 closed discs of radius 1 cover 6 m
    (6.0, 0.5, 6),
    (6.0, 1.3, 3),            # 2.31 -> 3
    (5.2, 1.3, 2),            # exactly 2 * 2.6
    (5.2000001, 1.3, 3),      # just above: one more ambush
    (0.1, 5.0, 1),            # any open gap needs one ambush
    (0.0, 1.0, 0),            # touching
    (TOUCH_TOLERANCE, 1.0, 0),
])
def test_ambush_count(length, radius, count):
    assert ambush_count(length, radius) == count


def test_ambush_count_exact_multiple_despite_rounding():
    # 0.1 * 3 / (2 * 0.05) is 3.0000000000000004 in floating point: naive ceil says 4.
    length = 0.1 * 3
    assert math.ceil(length / (2 * 0.05)) == 4
    assert ambush_count(length, 0.05) == 3


@pytest.mark.parametrize('radius', [0.0, -1.0, math.nan, math.inf, -math.inf, 'abc', None])
def test_bad_radius(radius):
    with pytest.raises(InvalidGameError, match='radius'):
        check_radius(radius)
    with pytest.raises(InvalidGameError):
        ambush_cut(corridor(), radius)


def test_bad_length():
    with pytest.raises(InvalidGameError):
        ambush_count(-1.0, 1.0)
    with pytest.raises(InvalidGameError):
        ambush_count(math.nan, 1.0)


# --- the critical graph ----------------------------------------------------------------------
def test_critical_graph_is_complete_with_closest_segments():
    env = paper_example()
    graph = critical_graph(env)
    h = len(env.holes)
    assert set(graph.nodes) == {TOP, BOTTOM, *range(h)}
    assert graph.number_of_edges() == (h + 2) * (h + 1) // 2
    for u, v, data in graph.edges(data=True):
        a, b = graph.nodes[u]['geometry'], graph.nodes[v]['geometry']
        assert data['length'] == pytest.approx(a.distance(b), abs=1e-12)
        segment = edge_segment(graph, u, v)
        assert a.distance(Point(segment.coords[0])) < 1e-9
        assert b.distance(Point(segment.coords[-1])) < 1e-9
        assert segment.length == pytest.approx(data['length'], abs=1e-12)


def test_corridor_top_bottom_edge():
    graph = critical_graph(corridor(10, 6))
    assert graph.edges[TOP, BOTTOM]['length'] == 6.0


def test_continuous_minimal_cut():
    # Mitchell's cut (least Euclidean length) in a corridor with a hole: through the hole.
    graph = critical_graph(corridor_with_hole(10, 6, (4, 2, 6, 3)))
    assert shortest_cut_path(graph) == [TOP, 0, BOTTOM]


# --- ambush-minimal cuts with known answers --------------------------------------------------
@pytest.mark.parametrize('height, radius, l_r', [
    (6.0, 1.0, 3), (6.0, 0.5, 6), (6.0, 1.5, 2), (6.0, 3.0, 1), (6.0, 1.3, 3), (6.0, 2.9, 2),
    (6.0, 100.0, 1), (0.1 * 3, 0.05, 3),
])
def test_corridor(height, radius, l_r):
    cut = ambush_cut(corridor(1.0, height), radius)
    assert cut.l_R == l_r
    assert cut.value == Fraction(1, l_r)
    assert cut.path == (TOP, BOTTOM)
    assert cut.counts == (l_r,)
    assert cut.holes == ()


@pytest.mark.parametrize('radius, l_r, counts', [
    (0.5, 5, (3, 2)),       # 3 + 2 beats the direct ceil(6/1) = 6
    (1.0, 3, (2, 1)),       # 2 + 1 ties ceil(6/2) = 3: the shorter cut (5 m) wins
    (1.5, 2, (1, 1)),       # 1 + 1 ties ceil(6/3) = 2 (exact multiples all round)
    (0.75, 4, (2, 2)),      # 2 + 2 ties ceil(6/1.5) = 4 (exact multiples all round)
    (0.4, 7, (4, 3)),       # 3.75 -> 4, 2.5 -> 3: 7 beats ceil(7.5) = 8
])
def test_corridor_with_one_hole(radius, l_r, counts):
    cut = ambush_cut(corridor_with_hole(10, 6, (4, 2, 6, 3)), radius)
    assert cut.l_R == l_r
    assert cut.value == Fraction(1, l_r)
    assert cut.counts == counts
    assert cut.path == (TOP, 0, BOTTOM) and cut.holes == (0,)
    assert [s.length for s in cut.segments] == [3.0, 2.0]
    assert cut.length == 5.0


@pytest.mark.parametrize('radius, l_r', [(0.5, 5), (0.25, 9), (1.0, 3), (2.0, 2)])
def test_two_holes_in_series(radius, l_r):
    env = two_holes_in_series(10, 6, gaps=(1.0, 1.5, 2.0))
    cut = ambush_cut(env, radius)
    assert cut.l_R == l_r
    if radius <= 1.0:
        assert cut.path == (TOP, 1, 0, BOTTOM)
        assert cut.holes == (1, 0)
        assert [s.length for s in cut.segments] == [2.0, 1.5, 1.0]


@pytest.mark.parametrize('radius, l_r', [(0.5, 3), (1.0, 2), (1.5, 1), (1.4, 2), (3.0, 1)])
def test_hole_touching_top(radius, l_r):
    cut = ambush_cut(hole_touching_top(10, 6, (4, 3, 6, 6)), radius)
    assert cut.l_R == l_r
    assert cut.path == (TOP, 0, BOTTOM)
    assert cut.counts[0] == 0 and cut.segments[0].length == 0.0


def test_hole_touching_top_at_a_vertex():
    env = rectangle(10, 6, [[[4, 2], [6, 2], [5, 6]]])
    cut = ambush_cut(env, 0.5)
    assert (cut.path, cut.counts, cut.l_R) == ((TOP, 0, BOTTOM), (0, 2), 2)


def test_closed_free_space_raises():
    env = rectangle(10, 6, [[[4, 0], [6, 0], [6, 6], [4, 6]]])    # a wall from Bottom to Top
    with pytest.raises(NoPathError, match='no passage'):
        ambush_cut(env, 1.0)


@pytest.mark.parametrize('radius, l_r', [(0.5, 9), (1.0, 5), (1.3, 5), (2.0, 3)])
def test_paper_example(radius, l_r):
    cut = ambush_cut(paper_example(), radius)
    assert cut.l_R == l_r and cut.value == Fraction(1, l_r)


def test_cut_segments_are_ordered_top_to_bottom_and_inside():
    env = paper_example()
    graph = critical_graph(env)
    for radius in (0.5, 1.0, 1.3, 2.0):
        cut = ambush_cut(env, radius, graph)
        nodes = [graph.nodes[n]['geometry'] for n in cut.path]
        for segment, a, b in zip(cut.segments, nodes, nodes[1:]):
            assert a.distance(Point(segment.coords[0])) < 1e-9
            assert b.distance(Point(segment.coords[-1])) < 1e-9
            assert env.boundary.buffer(1e-9).covers(segment)


def test_l_r_monotone_in_radius():
    env = paper_example()
    values = [ambush_cut(env, r).l_R for r in (0.2, 0.3, 0.5, 0.8, 1.0, 1.3, 1.7, 2.5, 4.0, 20.0)]
    assert values == sorted(values, reverse=True)
    assert values[-1] == 1
