"""The lower bound from RED's blocking chains on maps as the planner sees them, and the plans
it bounds."""
from fractions import Fraction

import numpy as np
import pytest

from ambush_planner.environments import corridor, random_environment, rasterize
from ambush_planner.errors import StartOccupiedError
from ambush_planner.sampled import SampledGameSettings, plan
from ambush_planner.sampled.chain_bound import bound_value, chain_bound

R = 0.5


def test_the_vehicle_radius_narrows_what_the_chain_must_close():
    # A corridor 2.5 m high takes 3 discs of radius 0.5 across it. Inflated by a 0.3 m
    # vehicle, the free corridor is 1.9 m high: two discs, within R of each wall (y <= 0.8,
    # y >= 1.7), are at most 2R apart, and one cannot reach both walls.
    env = corridor(10, 2.5)
    start, goal = (0.4, 1.25), (9.6, 1.25)
    plain = chain_bound(env, SampledGameSettings(ambush_radius=R), start, goal)
    inflated = chain_bound(env, SampledGameSettings(ambush_radius=R, vehicle_radius=0.3),
                           start, goal)
    assert (plain.length, plain.separated) == (3, True)
    assert (inflated.length, inflated.separated) == (2, True)
    assert bound_value(inflated) == Fraction(1, 2)
    assert bound_value(inflated, num_ambushes=3) == 1           # k >= n: every route caught
    with pytest.raises(StartOccupiedError):
        chain_bound(env, SampledGameSettings(ambush_radius=R, vehicle_radius=0.5), start, goal)


@pytest.mark.parametrize('environment', [2, 3, 7])
def test_no_plan_concedes_less_than_the_chain_bound(environment):
    """The bound holds for every route distribution, so the independent evaluator's exposure
    of a default plan (and its guarantee) is never below it."""
    env = random_environment(np.random.default_rng([2024, environment]))
    grid = rasterize(env, 0.1).grid
    start, goal = (0.15, 3.0), (9.85, 3.0)
    settings = SampledGameSettings(ambush_radius=0.8, seed=0)
    chain = chain_bound(grid, settings, start, goal)
    assert chain.separated and chain.length >= 2
    result = plan(grid, settings, start=start, goal=goal)
    assert result.guarantee.attained >= float(bound_value(chain)) - 1e-9
    assert result.value >= result.guarantee.attained - 1e-12


def test_cells_meeting_at_a_corner_leave_a_passage_one_disc_closes():
    # A wall across the grid, made of two columns that meet only at one corner point: the
    # start and goal are joined through that point alone, so one disc on it cuts every route
    # (bound 1), and no chain costs nothing.
    from ambush_planner.occupancy import OccupancyGrid
    data = np.zeros((20, 40), dtype=np.int8)
    data[:10, 20] = 100
    data[10:, 21] = 100                       # cells (9, 20) and (10, 21) touch at (5.25, 2.5)
    grid = OccupancyGrid(data=data, resolution=0.25)
    chain = chain_bound(grid, SampledGameSettings(ambush_radius=R), (1.0, 2.5), (9.0, 2.5))
    assert chain.separated and chain.length == 1
    assert np.linalg.norm(chain.centres[0] - (5.25, 2.5)) <= R
    assert bound_value(chain) == 1
