"""The node's plan store: slim plans, the oldest forgotten first by count and by route points."""
import dataclasses
import gc
from collections import OrderedDict
from types import SimpleNamespace

import numpy as np

from ambush_planner.occupancy import OccupancyGrid
from ambush_planner.ros.plan_store import StoredPlan, plans_to_forget
from ambush_planner.sampled import SampledGameSettings, plan


def store(*sizes: int) -> OrderedDict:
    return OrderedDict((f'{i:04d}', SimpleNamespace(plan_id=f'{i:04d}', num_points=n))
                       for i, n in enumerate(sizes))


def forgotten(plans, **bounds) -> list[str]:
    return [p.plan_id for p in plans_to_forget(plans, **bounds)]


def test_nothing_is_forgotten_within_the_bounds():
    assert forgotten(store(10, 20, 30), max_plans=3, max_points=60) == []


def test_the_oldest_go_first_by_count():
    assert forgotten(store(1, 1, 1, 1), max_plans=2, max_points=100) == ['0000', '0001']


def test_the_oldest_go_first_by_size():
    assert forgotten(store(50, 40, 30, 20), max_plans=10, max_points=60) == ['0000', '0001']


def test_the_newest_plan_is_kept_even_when_it_alone_is_too_large():
    assert forgotten(store(5, 500), max_plans=10, max_points=100) == ['0000']
    assert forgotten(store(500), max_plans=10, max_points=100) == []


def test_a_stored_plan_keeps_the_routes_but_not_the_graph_and_lp():
    data = np.zeros((40, 40), dtype=np.int8)
    data[10:30, 18:22] = 100                               # a wall in the middle: two ways round
    grid = OccupancyGrid(data=data, resolution=0.25)
    sampled = plan(grid, SampledGameSettings(ambush_radius=1.5, graph_spacing=0.5, seed=0,
                                             exact_routes=False),     # a plan with an LP
                   start=(1.0, 5.0), goal=(9.0, 5.0))
    message = SimpleNamespace(plan_id='0001')              # the node's RouteDistribution
    stored = StoredPlan.of('0001', SimpleNamespace(), message, sampled)
    assert stored.solved() is sampled
    expected = ([r.probability for r in sampled.routes], sampled.value, sampled.result.method)
    draws = [sampled.result.routes.sample_index(np.random.default_rng(s)) for s in range(20)]
    del sampled
    gc.collect()
    assert stored.solved() is None                         # the graph and LP are gone
    assert ([r.probability for r in stored.routes], stored.value, stored.method) == expected
    assert [stored.sample_index(np.random.default_rng(s)) for s in range(20)] == draws
    assert stored.num_points == sum(len(r.points) for r in stored.routes) > 0


def test_a_stored_plan_keeps_what_its_replay_needs():
    # How far the time limit let each stage go: the run log records it from the stored plan.
    data = np.zeros((40, 40), dtype=np.int8)
    sampled = plan(OccupancyGrid(data=data, resolution=0.25),
                   SampledGameSettings(ambush_radius=1.5, graph_spacing=0.5, seed=0),
                   start=(1.0, 5.0), goal=(9.0, 5.0))
    cut = dataclasses.replace(sampled, site_rounds=2, stopped_after=5, exact_steps=3,
                              smoothed_routes=1)
    stored = StoredPlan.of('0001', SimpleNamespace(), SimpleNamespace(plan_id='0001'), cut)
    assert (stored.site_rounds, stored.stopped_after, stored.exact_steps,
            stored.smoothed_routes) == (2, 5, 3, 1)


def test_a_dispatched_path_and_its_record_are_one_message_whatever_the_stamp():
    """A route's path is built once; each draw sets only the header stamp, in the message
    handed out and in the bytes logged, which are that message serialised."""
    from builtin_interfaces.msg import Time
    from rclpy.serialization import deserialize_message, serialize_message
    from nav_msgs.msg import Path

    points = np.array([[0.0, 0.0], [1.0, 0.5], [2.0, 2.0], [3.5, 2.0]])
    stored = StoredPlan(plan_id='0001', inputs=SimpleNamespace(), message=None, value=0.5,
                        method='fast', routes=(SimpleNamespace(points=points, probability=1.0),),
                        solved=lambda: None)
    template = stored.path_template(0, 'map')
    assert stored.path_template(0, 'map') is template           # built once per frame
    assert stored.path_template(0, 'odom') is not template
    for stamp in (Time(), Time(sec=1_765_000_000, nanosec=999_999_999), Time(sec=-5, nanosec=7)):
        message = template.message(stamp)
        assert template.serialized(stamp) == serialize_message(message)
        back = deserialize_message(template.serialized(stamp), Path)
        assert (back.header.stamp.sec, back.header.stamp.nanosec) == (stamp.sec, stamp.nanosec)
        assert back.header.frame_id == 'map'
        assert [(p.pose.position.x, p.pose.position.y) for p in back.poses] == \
            [tuple(p) for p in points]
