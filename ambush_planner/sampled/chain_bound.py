"""A lower bound on the game with a point start and goal, from RED's blocking chains.

:func:`chain_bound` runs :func:`~ambush_planner.continuous.chains.blocking_chain` on a map as
the planner sees it (:func:`~ambush_planner.sampled.world.make_world`: obstacles inflated by
the vehicle radius, RED anywhere in the map's region outside the safe discs of
``safe_radius_m``). With ``k`` ambushes and uniform rewards, no route distribution concedes
less than ``min(1, k / n)`` against an ambush anywhere: the exposure of every plan on that map
is at least that (the exposure evaluator measures it independently), and a plan whose
exposure meets it is optimal. Metres, map frame.
"""
from __future__ import annotations

from fractions import Fraction

import shapely
from shapely.geometry import MultiPolygon, Polygon

from ..continuous.chains import BlockingChain, blocking_chain
from ..free_space import FreeSpace, GridFreeSpace, PolygonFreeSpace
from .settings import SampledGameSettings
from .world import Map, make_world

#: Free cells are grown by this fraction of a cell, so cells meeting at a corner join (the
#: planner counts them connected) and the free polygon holds every route the grid allows.
CORNER_JOIN = 1e-8


def chain_bound(world: Map, settings: SampledGameSettings, start: tuple[float, float],
                goal: tuple[float, float]) -> BlockingChain:
    """RED's blocking chain between ``start`` and ``goal`` on ``world`` under ``settings``
    (ambush radius, safe radius, vehicle radius, occupancy thresholds)."""
    w = make_world(world, settings)
    s, t = w.locate(start, 'start'), w.locate(goal, 'goal')
    return blocking_chain(free_polygon(w.space), tuple(s), tuple(t), settings.ambush_radius,
                          settings.safe_radius_m(at_pose=True), red_region=w.region)


def bound_value(chain: BlockingChain, num_ambushes: int = 1) -> Fraction:
    """``min(1, k / n)``: what ``k`` ambushes on the chain's points guarantee (0 unchecked)."""
    return min(Fraction(1), num_ambushes * chain.lower_bound)


def free_polygon(space: FreeSpace) -> Polygon | MultiPolygon:
    """Where BLUE may drive, as a polygon: a polygon map's free region, a grid's free cells."""
    if isinstance(space, GridFreeSpace):
        grow = CORNER_JOIN * space.resolution
        return shapely.simplify(space.polygon(grow), 10 * grow)
    assert isinstance(space, PolygonFreeSpace)
    return space.region
