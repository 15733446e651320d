"""RED's blocking chains with a point start and goal: exact counts on maps where they are
derivable, the geometric check, and the bound they give every plan."""
from fractions import Fraction

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Polygon, box

from ambush_planner.continuous.chains import (BlockingChain, _ChainGraph, blocking_chain,
                                              free_path, ring_floor)
from ambush_planner.continuous.separation import discs_separate_points
from ambush_planner.environments import (corridor, corridor_with_hole, random_environment,
                                         rasterize)
from ambush_planner.errors import NoPathError
from ambush_planner.free_space import GridFreeSpace
from ambush_planner.sampled.chain_bound import free_polygon

R = 0.5


def _grid_free(env, resolution=0.05):
    grid = rasterize(env, resolution).grid
    space = GridFreeSpace(grid.free_mask(), grid.resolution, grid.origin[:2])
    return free_polygon(space), box(*grid.bounds)


def test_a_corridor_two_and_a_half_diameters_high_takes_three_discs():
    # Height 2.5 = 5R. Two discs cannot join the walls (one within R of the top, y >= 2, the
    # other of the bottom, y <= 0.5: more than 2R apart), nor close a corner around the start
    # (from the left wall below its safe disc, y <= 0.36, to the top, y >= 2, in one step
    # of 2R); a ring needs ring_floor = 6. Three discs across the corridor separate.
    env = corridor(10, 2.5)
    start, goal = (0.05, 1.25), (9.95, 1.25)
    chain = blocking_chain(env.free_space, start, goal, R, 2 * R)
    assert chain.separated and chain.length == 3
    assert chain.lower_bound == Fraction(1, 3)
    free, region = _grid_free(env)
    on_grid = blocking_chain(free, start, goal, R, 2 * R, red_region=region)
    assert on_grid.separated and on_grid.length == 3


def test_the_straight_chains_of_a_hole_close_gaps_of_exactly_two_r():
    # The hole leaves gaps of exactly 2R above and below: one disc each, touching both sides
    # (Section III's exact multiples), so the two discs cut the corridor: l_R = 2 as in the
    # segment game. One disc cannot close both gaps, 4 m apart.
    env = corridor_with_hole(10, 6, (4, 1, 6, 5))
    chain = blocking_chain(env.free_space, (0.05, 3.0), (9.95, 3.0), R, 2 * R)
    assert chain.separated and chain.length == 2
    assert sorted(np.round(chain.centres[:, 1], 9)) == [0.5, 5.5]


def test_far_from_every_wall_a_ring_around_the_start_is_the_cheapest_chain():
    # Safe radius 1.5R: neighbours of a ring span at most 2 asin(2/3) = 83.6 degrees of the
    # turn around the start, so a ring takes 5 discs, and 5 at radius 1.5R are 0.88 m < 2R
    # apart. Every chain through the walls, 4.25 m or more from the safe discs, costs more.
    env = corridor(20, 20)
    assert ring_floor(R, 1.5 * R) == 5 and ring_floor(R, 2 * R) == 6
    chain = blocking_chain(env.free_space, (7.0, 10.0), (13.0, 10.0), R, 1.5 * R)
    assert chain.separated and chain.length == 5
    distances = np.linalg.norm(chain.centres - (7.0, 10.0), axis=1)
    assert distances.min() >= 1.5 * R and distances.max() < 1.5 * R + 2 * R


def test_a_chain_short_of_one_disc_does_not_separate():
    env = corridor(10, 2.5)
    start, goal = np.array([0.05, 1.25]), np.array([9.95, 1.25])
    chain = blocking_chain(env.free_space, start, goal, R, 2 * R)
    assert discs_separate_points(env.free_space, chain.centres, R, start, goal)
    for k in range(chain.length):
        rest = np.delete(chain.centres, k, axis=0)
        assert not discs_separate_points(env.free_space, rest, R, start, goal)
    assert BlockingChain(chain.centres[:2], R, False).lower_bound == 0


def test_the_path_the_parity_is_counted_on_stays_in_the_free_space():
    env = corridor_with_hole(10, 6, (3, 0.5, 7, 5.5))
    path = free_path(env.free_space, np.array([0.05, 3.0]), np.array([9.95, 3.0]))
    assert env.free_space.buffer(1e-9).contains(path)
    assert path.coords[0] == (0.05, 3.0) and path.coords[-1] == (9.95, 3.0)


def test_no_chain_when_no_path_joins_the_start_and_the_goal():
    free = box(0, 0, 4, 6).union(box(6, 0, 10, 6))     # a wall across the corridor
    with pytest.raises(NoPathError):
        blocking_chain(free, (1.0, 3.0), (9.0, 3.0), R, 2 * R)


def test_without_a_safe_zone_one_disc_on_the_start_catches_every_route():
    chain = blocking_chain(corridor(10, 6).free_space, (1.0, 3.0), (9.0, 3.0), R, 0.0)
    assert chain.length == 1 and chain.lower_bound == 1
    assert np.linalg.norm(chain.centres[0] - (1.0, 3.0)) <= R


def _straight_chains_one_pair_at_a_time(graph, allowed, max_discs):
    """The straight chains as a loop over obstacle pairs and their segments finds them: the
    cheapest allowed chain of each parity per pair (fewest discs, then shortest, ties to the
    first found), keyed in the order a chain of each was first found."""
    from ambush_planner.continuous.cut import ambush_count
    best = {}
    for i, obstacle in enumerate(graph.obstacles):
        ring = np.asarray(obstacle.exterior.coords)
        edges = shapely.linestrings(np.stack([ring[:-1], ring[1:]], axis=1))
        for j, other in enumerate(graph.obstacles):
            target = other.exterior if j == 0 else other
            if j == i or (max_discs is not None and shapely.distance(
                    obstacle.exterior if i == 0 else obstacle, target)
                    > 2 * graph.radius * max_discs):
                continue
            ends = shapely.get_coordinates(shapely.shortest_line(edges, target))
            ends = np.unique(ends.reshape(-1, 4), axis=0).reshape(-1, 2, 2)
            for (p, q), flip in zip(ends, graph._odd(ends[:, 0], ends[:, 1])):
                length = float(np.linalg.norm(q - p))
                count = max(1, ambush_count(length, graph.radius))
                key = (min(i, j), max(i, j), bool(flip))
                if (max_discs is not None and count > max_discs) or (
                        key in best and best[key][:2] <= (count, length)):
                    continue
                centres = p + (np.arange(count)[:, None] + 0.5) / count * (q - p)
                if allowed(centres).all():
                    best[key] = (count, length, centres)
    return best


@pytest.mark.parametrize('max_discs', [None, 2, 4])
@pytest.mark.parametrize('seed', [3, 11])
def test_straight_chains_are_those_a_loop_over_obstacle_pairs_finds(seed, max_discs):
    # All pairs' segments are measured at once; the chains, their costs and the order they
    # enter the graph in (which settles ties in the cheapest walk) are the loop's.
    env = random_environment(np.random.default_rng(seed), num_holes=8)
    free, region = _grid_free(env)
    part = free if isinstance(free, Polygon) else max(free.geoms, key=lambda g: g.area)
    obstacles = [Polygon(part.exterior)] + [Polygon(r) for r in part.interiors]
    s, t = np.array([0.3, 3.0]), np.array([9.7, 3.0])
    points = np.array([[5.0, 3.0]])

    def allowed(xy):
        return shapely.intersects_xy(region, xy[:, 0], xy[:, 1]) & (xy[:, 0] > 1.5)

    graph = _ChainGraph(obstacles, points, R, LineString([s, t]))
    before = len(graph.tails)
    graph.add_straight_chains(allowed, max_discs)
    expected = _straight_chains_one_pair_at_a_time(graph, allowed, max_discs)
    added = list(zip(np.concatenate(graph.tails[before:]).tolist(),
                     np.concatenate(graph.heads[before:]).tolist(),
                     np.concatenate(graph.costs[before:]).tolist(),
                     np.concatenate(graph.odd[before:]).tolist())) if expected else []
    assert added == [(i, j, float(c), flip) for (i, j, flip), (c, _, _) in expected.items()]
    for (i, j, flip), (_, _, centres) in expected.items():
        assert np.array_equal(graph.chains[(i, j, flip)], centres)
        assert np.array_equal(graph.chains[(j, i, flip)], centres)
    assert len(graph.chains) == 2 * len(expected) and len(expected) > 3
