"""The sampled continuous ambush game (Section IV) on polygon maps and occupancy grids.

``plan(world, settings, start=..., goal=...)`` builds a graph over the map, RED's ambush sites
with circular reach zones, the capture matrix (6), solves the LP and returns a
:class:`SampledPlan` with BLUE's routes in map metres and a continuous guarantee.
"""
from .front import SampledFront, plan_front
from .guarantee import Guarantee, continuous_guarantee
from .planner import (AmbushSite, PlannedRoute, SampledGame, SampledPlan, build, finish_plan, plan,
                      plan_built, refine_sites)
from .settings import CAPTURE_RULES, SITE_SAMPLINGS, SampledGameSettings
from .sites import RewardField, SafeZone, ambush_sites
from .world import World, make_world

__all__ = ['AmbushSite', 'CAPTURE_RULES', 'Guarantee', 'PlannedRoute', 'RewardField',
           'SITE_SAMPLINGS', 'SafeZone', 'SampledFront', 'SampledGame', 'SampledGameSettings',
           'SampledPlan', 'World', 'ambush_sites', 'build', 'continuous_guarantee', 'finish_plan',
           'make_world', 'plan', 'plan_built', 'plan_front', 'refine_sites']
