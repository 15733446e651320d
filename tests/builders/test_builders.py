"""One suite over every graph builder and both free-space kinds (like networkx's flow tests):
vertices free, every edge free along its whole segment (checked independently), canonical
edges, seeded reproducibility, connectivity where the free space is connected."""
from __future__ import annotations

import math

import networkx as nx
import numpy as np
import pytest
import shapely
from shapely.geometry import LineString

from ambush_planner.builders import BUILDERS, GraphSpec, build_graph
from ambush_planner.environments import corridor_with_hole, paper_example
from ambush_planner.free_space import GridFreeSpace, PolygonFreeSpace
from ambush_planner.occupancy import OccupancyGrid

SPECS = {
    'grid': GraphSpec('grid', spacing=0.6),
    'prm': GraphSpec('prm', num_samples=300),
    'rrg': GraphSpec('rrg', num_samples=400, step=1.0),
}


def polygon_space() -> PolygonFreeSpace:
    return PolygonFreeSpace.from_environment(paper_example())


def grid_space() -> GridFreeSpace:
    data = np.zeros((40, 60), dtype=np.int8)       # 12 x 8 m at 0.2 m
    data[10:30, 20:25] = 100                        # a wall with gaps above and below
    data[0:8, 40:42] = 100
    grid = OccupancyGrid(data, 0.2, (-1.0, 2.0, 0.0))
    return GridFreeSpace(grid.free_mask(), grid.resolution, grid.origin[:2])


SPACES = {'polygon': polygon_space, 'grid': grid_space}


def independent_segment_free(space, a, b) -> np.ndarray:
    """A check that shares no code with the builders: shapely covers / dense sampling."""
    if isinstance(space, PolygonFreeSpace):
        lines = shapely.linestrings(np.stack([a, b], axis=1))
        return shapely.covers(space.region, lines) & ~shapely.intersects(
            shapely.boundary(space.region), lines)
    steps = np.linspace(0, 1, 400)
    pts = a[:, None, :] + steps[None, :, None] * (b - a)[:, None, :]
    return space.contains(pts.reshape(-1, 2)).reshape(a.shape[0], -1).all(axis=1)


@pytest.fixture(params=sorted(BUILDERS))
def kind(request):
    return request.param


@pytest.fixture(params=sorted(SPACES))
def space(request):
    return SPACES[request.param]()


def test_every_builder_is_registered():
    assert set(BUILDERS) == {'grid', 'prm', 'rrg'} == set(SPECS)


def test_vertices_and_whole_edges_are_free(kind, space):
    graph = build_graph(space, SPECS[kind], np.random.default_rng(1), root=space.sample(
        np.random.default_rng(2), 1)[0])
    assert graph.kind == kind and graph.num_vertices > 50 and graph.num_edges > graph.num_vertices
    assert space.contains(graph.xy).all()
    a, b = graph.xy[graph.edges[:, 0]], graph.xy[graph.edges[:, 1]]
    assert independent_segment_free(space, a, b).all()
    # Canonical: u < v, unique.
    assert (graph.edges[:, 0] < graph.edges[:, 1]).all()
    assert np.unique(graph.edges, axis=0).shape == graph.edges.shape


def test_graph_is_connected_where_free_space_is(kind, space):
    graph = build_graph(space, SPECS[kind], np.random.default_rng(3), root=space.sample(
        np.random.default_rng(4), 1)[0])
    g = nx.Graph(list(map(tuple, graph.edges)))
    largest = max(nx.connected_components(g), key=len)
    assert len(largest) >= 0.9 * graph.num_vertices


def test_seeded_builds_are_reproducible(kind):
    space = polygon_space()
    graphs = [build_graph(space, SPECS[kind], np.random.default_rng(7), root=np.array([0.5, 5.0]))
              for _ in range(2)]
    assert np.array_equal(graphs[0].xy, graphs[1].xy)
    assert np.array_equal(graphs[0].edges, graphs[1].edges)


def test_grid_is_eight_connected_in_open_space():
    space = PolygonFreeSpace.from_environment(corridor_with_hole(hole=(4.0, 2.0, 4.5, 2.5)))
    graph = build_graph(space, GraphSpec('grid', spacing=1.0), np.random.default_rng(0))
    lengths = graph.edge_lengths()
    assert np.allclose(np.unique(lengths.round(9)), [1.0, math.sqrt(2)])
    degree = np.bincount(graph.edges.ravel(), minlength=graph.num_vertices)
    assert degree.max() == 8


def test_prm_radius_is_above_the_theorem_bound():
    space = polygon_space()
    graph = build_graph(space, GraphSpec('prm', num_samples=500), np.random.default_rng(0))
    n = graph.num_vertices
    # Theorem VI.1 in the plane (d = 2, zeta_2 = pi): gamma_PRM > 2 (3/2)^(1/2) (mu / pi)^(1/2),
    # with mu the free area: the boundary's area minus the holes' (they are disjoint).
    env = paper_example()
    mu = env.boundary.area - sum(hole.area for hole in env.holes)
    bound = 2 * math.sqrt(1.5) * math.sqrt(mu / math.pi) * math.sqrt(math.log(n) / n)
    assert graph.spacing > bound
    assert graph.edge_lengths().max() <= graph.spacing


def test_rrg_grows_from_the_root_by_steps_of_at_most_eta():
    space = polygon_space()
    root = np.array([0.5, 5.0])
    graph = build_graph(space, GraphSpec('rrg', num_samples=300, step=0.8),
                        np.random.default_rng(0), root=root)
    assert np.array_equal(graph.xy[0], root)
    assert graph.edge_lengths().max() <= 0.8 + 1e-9
    # Every vertex but the root joins an earlier vertex (the tree edge from its nearest).
    earlier = np.zeros(graph.num_vertices, dtype=bool)
    earlier[graph.edges[:, 1]] = True
    assert earlier[1:].all()


def test_polygon_segment_check_blocks_crossing_and_grazing():
    space = PolygonFreeSpace.from_environment(corridor_with_hole())     # hole [4,6] x [2,3]
    a = np.array([[1.0, 2.5], [1.0, 1.0], [1.0, 3.0], [5.0, 2.5]])
    b = np.array([[9.0, 2.5], [9.0, 1.0], [9.0, 3.0], [5.0, 2.6]])
    # Through the hole; free below; along the hole's top side (touching); inside the hole.
    assert space.segments_free(a, b).tolist() == [False, True, False, False]


def test_polygon_inflation_shrinks_free_space():
    env = corridor_with_hole()
    space = PolygonFreeSpace.from_environment(env, vehicle_radius=0.5)
    assert not space.contains(np.array([[5.0, 1.7]]))[0]       # 0.3 m below the hole
    assert space.contains(np.array([[5.0, 1.4]]))[0]
    assert math.isclose(space.area, env.free_space.buffer(-0.5).area)


def test_grid_supercover_matches_dense_sampling():
    rng = np.random.default_rng(5)
    free = rng.random((30, 30)) > 0.15
    space = GridFreeSpace(free, 0.25, (2.0, -1.0))
    a = rng.uniform([2.0, -1.0], [9.5, 6.5], size=(3000, 2))
    b = a + rng.normal(scale=0.6, size=a.shape)
    fast = space.segments_free(a, b)
    steps = np.linspace(0, 1, 2001)
    pts = a[:, None, :] + steps[None, :, None] * (b - a)[:, None, :]
    dense = space.contains(pts.reshape(-1, 2)).reshape(a.shape[0], -1).all(axis=1)
    # Dense sampling can only miss blocked cells (a clipped corner), never invent them.
    assert (fast <= dense).all()
    assert np.mean(fast == dense) > 0.995


def test_grid_shortcuts_decide_as_the_supercover():
    # Thick obstacles and scattered cells; segments anywhere, on half cells, on grid lines and
    # diagonals through cell corners (where rounding decides which cells are touched).
    rng = np.random.default_rng(3)
    free = rng.random((60, 60)) > 0.01
    free[10:25, 10:25] = free[35:50, 5:20] = False
    space = GridFreeSpace(free, 0.5, (1.0, -2.0))
    n = 4000
    corner = np.array([1.0, -2.0]) + 0.5 * rng.integers(0, 60, size=(n, 2))
    steps = rng.integers(-12, 13, size=n)
    a = np.vstack([rng.uniform([1.0, -2.0], [31.0, 28.0], size=(n, 2)),
                   np.array([1.0, -2.0]) + 0.25 * rng.integers(0, 120, size=(n, 2)),
                   corner, corner])
    b = np.vstack([a[:n] + rng.normal(scale=4.0, size=(n, 2)),
                   a[n:2 * n] + 0.25 * rng.integers(-30, 31, size=(n, 2)),
                   corner + 0.5 * np.column_stack([steps, steps]),
                   corner + 0.5 * np.column_stack([steps, -steps])])
    u0, v0 = space._cells(a)
    u1, v1 = space._cells(b)
    # Both shortcuts decide many of these segments ...
    assert space._box_free(u0, v0, u1, v1).mean() > 0.2
    assert space._sample_blocked(u0, v0, u1, v1).mean() > 0.2
    # ... and every answer is the supercover's.
    assert np.array_equal(space.segments_free(a, b), space._supercover_free(u0, v0, u1, v1))


def test_grid_segment_check_catches_a_corner_clip():
    free = np.ones((3, 3), dtype=bool)
    free[1, 2] = False                                  # cell x in [2, 3), y in [1, 2)
    space = GridFreeSpace(free, 1.0)
    # From (1.5, 0.5) to (2.9, 2.9): clips the blocked cell's corner region.
    assert space.segments_free(np.array([[1.5, 0.5], [0.5, 0.5]]),
                               np.array([[2.6, 1.4], [0.5, 2.5]])).tolist() == [False, True]


def test_free_samples_are_uniform_over_free_space():
    space = grid_space()
    pts = space.sample(np.random.default_rng(0), 20000)
    assert space.contains(pts).all()
    # Left of the wall (x < 3) vs right: areas in proportion.
    left = np.mean(pts[:, 0] < 3.0)
    mask = space.free
    expected = mask[:, :20].sum() / mask.sum()
    assert abs(left - expected) < 0.02
    poly = polygon_space()
    pp = poly.sample(np.random.default_rng(0), 500)
    assert pp.shape == (500, 2) and poly.contains(pp).all()


def test_long_segments_are_checked_in_chunks(monkeypatch):
    import ambush_planner.free_space as fs
    monkeypatch.setattr(fs, 'CROSSINGS_PER_CHUNK', 50)
    free = np.ones((100, 100), dtype=bool)
    free[50, 50] = False
    space = GridFreeSpace(free, 1.0)
    a = np.array([[0.5, 2.5]] * 20 + [[0.5, 50.5]])
    b = np.array([[97.5, 99.5]] * 20 + [[99.5, 50.5]])
    assert LineString([a[0], b[0]]).distance(shapely.box(50, 50, 51, 51)) > 0
    assert space.segments_free(a, b).tolist() == [True] * 20 + [False]


def test_add_vertices_joins_free_points_by_free_edges():
    from ambush_planner.builders import add_vertices
    space = PolygonFreeSpace.from_environment(corridor_with_hole())
    graph = build_graph(space, GraphSpec('grid', spacing=1.0), np.random.default_rng(0))
    points = np.array([[4.9, 1.9], [5.1, 1.9], [5.0, 2.5],      # below the hole; inside it
                       [5.1, 1.9], [0.5, 0.5]])                 # a duplicate; a grid vertex
    more = add_vertices(graph, space, points, new_radius=0.3, link_radius=1.0)
    assert more.num_vertices == graph.num_vertices + 2
    assert np.allclose(more.xy[graph.num_vertices:], [[4.9, 1.9], [5.1, 1.9]])
    assert set(map(tuple, graph.edges.tolist())) <= set(map(tuple, more.edges.tolist()))
    new = more.edges[np.any(more.edges >= graph.num_vertices, axis=1)]
    assert [graph.num_vertices, graph.num_vertices + 1] in new.tolist()
    assert independent_segment_free(space, more.xy[new[:, 0]], more.xy[new[:, 1]]).all()
    lengths = np.linalg.norm(more.xy[new[:, 0]] - more.xy[new[:, 1]], axis=1)
    assert lengths.max() <= 1.0 + 1e-9 and more.kind == 'grid' and more.spacing == 1.0
    assert add_vertices(graph, space, np.zeros((0, 2)), new_radius=0.3, link_radius=1.0) is graph
