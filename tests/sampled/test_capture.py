"""The capture matrix (6): both rules on hand cases, against a brute-force oracle, and the
node rule's optimism on a two-route example."""
from __future__ import annotations

import numpy as np
import pytest

from ambush_planner.builders import GraphSpec, RoadGraph, build_graph
from ambush_planner.environments import corridor, rectangle
from ambush_planner.game import AmbushGame
from ambush_planner.geometry import point_segment_distance
from ambush_planner.sampled import SampledGameSettings, make_world
from ambush_planner.sampled.capture import capture_matrix
from ambush_planner.sampled.terminals import GameGraph, attach_terminals
from ambush_planner.solvers import solve


def line_graph() -> GameGraph:
    """Vertices 0 = (1, 5) and 1 = (9, 5), both arcs, and a virtual source 2 entering vertex 0."""
    xy = np.array([[1.0, 5.0], [9.0, 5.0]])
    return GameGraph(graph=RoadGraph(xy=xy, edges=np.array([[0, 1]]), spacing=8.0, kind='grid'),
                     points=xy, num_vertices=3, tails=np.array([0, 1, 2]),
                     heads=np.array([1, 0, 0]), seg_a=np.array([0, 1, 0]),
                     seg_b=np.array([1, 0, 0]), tail_virtual=np.array([False, False, True]),
                     source=2, sink=1, start_vertex=0, goal_vertex=1)


@pytest.mark.parametrize('site, segment, nodes', [
    # (site, arcs captured under the segment rule, under the node rule); arcs 0->1, 1->0, S->0
    ((5.0, 5.9), [1, 1, 0], [0, 0, 0]),       # the edge passes within R between its ends
    ((1.5, 5.0), [0, 1, 1], [0, 1, 1]),       # vertex 0 inside: entered from 1 and at departure
    ((9.0, 6.0), [1, 0, 0], [1, 0, 0]),       # R exactly (closed disc) around vertex 1
    ((5.0, 7.0), [0, 0, 0], [0, 0, 0]),       # 2 m away from everything
])
def test_rules_on_one_edge(site, segment, nodes):
    gg = line_graph()
    for rule, expected in (('segment', segment), ('nodes', nodes)):
        d = capture_matrix(gg, np.array([site]), np.array([0.5]), 1.0, rule)
        assert d.shape == (1, 3)
        assert d.toarray()[0].tolist() == [0.5 * e for e in expected], rule


def brute_force(gg: GameGraph, sites: np.ndarray, alpha: np.ndarray, radius: float,
                rule: str) -> np.ndarray:
    d = np.zeros((sites.shape[0], gg.num_arcs))
    for e in range(gg.num_arcs):
        a, b = gg.points[gg.seg_a[e]], gg.points[gg.seg_b[e]]
        for k, s in enumerate(sites):
            tail_in = not gg.tail_virtual[e] and np.linalg.norm(a - s) <= radius
            if rule == 'nodes':       # arcs into a virtual sink catch nothing
                reached = gg.heads[e] < gg.graph.num_vertices and np.linalg.norm(b - s) <= radius
            else:
                reached = point_segment_distance(s, a, b) <= radius
            d[k, e] = alpha[k] if reached and not tail_in else 0.0
    return d


@pytest.mark.parametrize('spec', [GraphSpec('prm', num_samples=40),
                                  GraphSpec('grid', spacing=0.25)])   # arcs much shorter than R
@pytest.mark.parametrize('rule', ['segment', 'nodes'])
def test_matches_brute_force_on_a_random_graph(rule, spec):
    env = corridor(6.0, 4.0)
    settings = SampledGameSettings(ambush_radius=0.7)
    world = make_world(env, settings)
    rng = np.random.default_rng(3)
    graph = build_graph(world.space, spec, rng)
    gg = attach_terminals(world, graph, None, None)
    count = 60 if spec.kind == 'prm' else 25
    sites = rng.uniform([-0.5, -0.5], [6.5, 4.5], size=(count, 2))
    alpha = rng.uniform(0.1, 1.0, count)
    d = capture_matrix(gg, sites, alpha, 0.7, rule)
    assert np.allclose(d.toarray(), brute_force(gg, sites, alpha, 0.7, rule))


def test_node_rule_is_optimistic_where_edges_jump_over_zones():
    """A 2 m corridor with R = 1 has l_R = 1 (value 1): every path passes within R of a point
    of the cut. Two routes with staggered vertices: no site is within R of a vertex of both,
    so the node rule values the game at 1/2; the segment rule sees the truth."""
    env = rectangle(12.0, 2.0)
    world = make_world(env, SampledGameSettings(ambush_radius=1.0))
    low = [[x, 0.2] for x in (0.5, 4.5, 8.5)]
    high = [[x, 1.8] for x in (2.5, 6.5, 10.5)]
    edges = [(0, 1), (1, 2), (3, 4), (4, 5)]
    # Spacing 3.6: the first and last vertex of each route join the source / sink segment.
    graph = RoadGraph(xy=np.array(low + high), edges=np.array(edges), spacing=3.6, kind='grid')
    gg = attach_terminals(world, graph, None, None)
    values = {}
    sites = np.array([[x, y] for x in np.arange(0, 12.01, 0.25) for y in np.arange(0, 2.01, 0.25)])
    for rule in ('nodes', 'segment'):
        d = capture_matrix(gg, sites, np.ones(len(sites)), 1.0, rule)
        game = AmbushGame(num_vertices=gg.num_vertices, tails=gg.tails, heads=gg.heads,
                          source=gg.source, sink=gg.sink, capture=d[d.getnnz(axis=1) > 0])
        values[rule] = solve(game, 'lp').value
    assert values['nodes'] == pytest.approx(0.5)
    assert values['segment'] == pytest.approx(1.0)


def _general(gg, sites, rewards, radius):
    """D by the general KD-tree rule alone, for comparison with the stencils."""
    import scipy.sparse as sp

    from ambush_planner.sampled.capture import TIE_TOLERANCE, _entering_pairs
    arc, site = _entering_pairs(gg, np.arange(gg.num_arcs), sites, radius * (1 + TIE_TOLERANCE),
                                'segment')
    d = sp.csr_matrix((np.asarray(rewards, dtype=float)[site], (site, arc)),
                      shape=(sites.shape[0], gg.num_arcs))
    d.eliminate_zeros()
    d.sort_indices()
    return d


@pytest.mark.parametrize('case', ['demo city robust', 'demo city plain', 'corridors R 1.3',
                                  'polygon offsets', 'other spacing'])
def test_stencils_give_the_general_rules_matrix_entry_for_entry(case):
    """Grid arcs on a site lattice of the same step take the stencils; the rest the KD-tree
    rule; the matrix must be the general rule's exactly (same entries, same values)."""
    from ambush_planner.demo_map import demo_map
    from ambush_planner.environments import paper_example
    from ambush_planner.sampled.capture import _stencil_pairs
    from ambush_planner.sampled.planner import build
    from ambush_planner.sampled.sites import ambush_sites

    from ..ros.maps import GOAL, START, corridor_map
    grid, meta = demo_map()
    city = dict(start=tuple(meta['start']), goal=tuple(meta['goal']))
    world, ends, settings = {
        'demo city robust': (grid, city, SampledGameSettings(ambush_radius=4.0)),
        'demo city plain': (grid, city, SampledGameSettings(ambush_radius=4.0, robust=False)),
        'corridors R 1.3': (corridor_map(), dict(start=START, goal=GOAL),
                            SampledGameSettings(ambush_radius=1.3)),
        'polygon offsets': (paper_example(), {}, SampledGameSettings(ambush_radius=1.0, seed=0)),
        'other spacing': (grid, city, SampledGameSettings(ambush_radius=4.0, graph_spacing=0.9)),
    }[case]
    built = build(world, settings, **ends)
    s, gg = built.settings, built.game_graph
    sites = ambush_sites(built.world.region, s.ambush_spacing_m, s.ambush_sampling,
                         np.random.default_rng(0), s.site_margin_m)
    rewards = built.rewards.site_rewards(sites, s.site_margin_m)
    fast = capture_matrix(gg, sites, rewards, s.reach_m)
    general = _general(gg, sites, rewards, s.reach_m)
    assert fast.nnz == general.nnz > 0 and abs(fast - general).nnz == 0
    stencils = _stencil_pairs(gg, sites, s.reach_m * (1 + 1e-9))
    covered = 0 if stencils is None else int(stencils[0].sum())
    if case == 'other spacing':
        assert covered == 0                        # 0.9 m against sites every 4/3 m
    else:                                          # most grid arcs took the stencils
        assert covered >= (0.25 if case == 'polygon offsets' else 0.9) * gg.num_arcs
