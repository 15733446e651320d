"""Safe zones a caller gives in place of the start's disc (a plan from mid-route)."""
from __future__ import annotations

import numpy as np
import pytest

from ambush_planner.errors import InvalidSettingsError
from ambush_planner.occupancy import OccupancyGrid
from ambush_planner.sampled import SafeZone, SampledGameSettings, plan

R = 1.5
START, GOAL = (1.0, 5.0), (9.0, 5.0)
#: From the start up to the north corridor (y in [7.5, 10]), along it, and down to the goal.
NORTH_LOOP = [(1.0, 5.0), (1.0, 9.0), (9.0, 9.0), (9.0, 5.0)]


def two_ways_round() -> OccupancyGrid:
    """10 x 10 m, a wall x in [4.5, 5.5], y in [2.5, 7.5]: a north and a south corridor 5 m
    (more than 2R) apart."""
    data = np.zeros((40, 40), dtype=np.int8)
    data[10:30, 18:22] = 100
    return OccupancyGrid(data=data, resolution=0.25)


SETTINGS = SampledGameSettings(ambush_radius=R, graph_spacing=0.5, seed=0)


def test_two_corridors_give_one_half_with_the_default_start_disc():
    # Two corridors more than 2R apart: no site reaches both, BLUE splits evenly.
    assert plan(two_ways_round(), SETTINGS, start=START, goal=GOAL).value == pytest.approx(0.5,
                                                                                         abs=1e-9)


def test_a_zone_covering_one_corridor_makes_it_free():
    # No reward within 2R of the north loop: a site with reward is more than 2R from it, so a
    # route within R of the loop (the grid follows it to within half a spacing) is out of every
    # rewarded site's reach. BLUE drives north and RED gets nothing: value 0 exactly.
    zone = SafeZone.along(NORTH_LOOP, 2 * R)
    result = plan(two_ways_round(), SETTINGS, start=START, goal=GOAL, start_zones=[zone])
    assert result.value == pytest.approx(0.0, abs=1e-9)
    assert all(route.points[:, 1].max() > 7.5 for route in result.routes)     # all go north


def test_start_zones_replace_the_start_disc_and_the_goal_keeps_its_own():
    # The zone is one point far from the start, so the start has no safe disc: RED may stand
    # beside it. With the default disc (2R) sites there have no reward.
    far = SafeZone.along([(5.0, 9.5)], 0.1)
    with_disc = plan(two_ways_round(), SETTINGS, start=START, goal=GOAL)
    without = plan(two_ways_round(), SETTINGS, start=START, goal=GOAL, start_zones=[far])
    near_start = [s for s in without.red if np.hypot(s.x - START[0], s.y - START[1]) < 2 * R]
    assert near_start and without.value > with_disc.value
    assert not [s for s in with_disc.red if np.hypot(s.x - START[0], s.y - START[1]) < 2 * R]
    # the goal's disc stays: no rewarded RED site within 2R - R/3 of it (site lattice R/3)
    assert all(np.hypot(s.x - GOAL[0], s.y - GOAL[1]) >= 2 * R - R / 3 for s in without.red)


@pytest.mark.parametrize('points, radius', [([], 1.0), ([(0.0, float('nan'))], 1.0),
                                            ([(0.0, 0.0)], -1.0)])
def test_bad_zones_are_refused(points, radius):
    with pytest.raises(InvalidSettingsError, match='safe zone'):
        SafeZone.along(points, radius)


def test_zones_are_hashable_values():
    a = SafeZone.along(np.array(NORTH_LOOP), R)
    assert a == SafeZone.along(NORTH_LOOP, R) and hash(a) == hash(SafeZone.along(NORTH_LOOP, R))
