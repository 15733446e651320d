"""Replay in the core: the shipped log reproduces; changed logs are caught, check by check."""
from __future__ import annotations

import dataclasses

import pytest
from rclpy.serialization import deserialize_message, serialize_message
from nav_msgs.msg import OccupancyGrid as OccupancyGridMsg
from nav_msgs.msg import Path

from ambush_planner.ros.conversions import occupancy_grid_msg
from ambush_planner.runlog import read_log
from ambush_planner.runlog.replay import Outcome, Report, compare, replay
from ambush_planner.sampled import SampledGameSettings

from ..ros.maps import TOP_ROADBLOCK, corridor_map
from .helpers import SHIPPED, SHIPPED_CHECK, copy_session, exact_on_shipped_cpu, rewrite


@pytest.fixture(scope='module')
def shipped_report():
    return replay(read_log(SHIPPED))


def failed(report) -> set[tuple[str, str, str]]:
    return {(r.kind, r.ident, c.name) for r in report.reports for c in r.checks if not c.ok}


@exact_on_shipped_cpu
def test_the_shipped_log_reproduces(shipped_report):
    report = shipped_report
    assert report.ok and report.mismatches == 0, failed(report)
    assert len(report.plans) == 5 and len(report.dispatches) == 7   # see tests/cli/test_log_info.py
    assert report.draws is not None and report.draws.ok      # seeded: draws redone
    names = {c.name for r in report.plans for c in r.checks}
    assert {'map digest', 'value', 'guaranteed value', 'routes', 'ambush sites'} <= names


def first_plan_file(session):
    return next(session.glob('*_plan_0001-*.mcap'))


def test_a_changed_map_fails_its_digest_and_its_replay(tmp_path):
    session = copy_session(tmp_path / 'log')
    # Only the bottom corridor left (2.5 m = 2.5 R wide): RED's two discs across it meet every
    # route and two routes more than 2R apart fit in it, so 1/2 where the log says 1/4.
    closed = serialize_message(occupancy_grid_msg(corridor_map(closed=True,
                                                               blocks=(TOP_ROADBLOCK,))))
    rewrite(first_plan_file(session), lambda topic, data: closed if topic == '/map' else data)
    report = replay(read_log(session))
    plan_id = report.plans[0].ident
    assert {('plan', plan_id, 'map digest'), ('plan', plan_id, 'value')} <= failed(report)
    assert report.plans[0].info['replayed_value'] == pytest.approx(0.5)


def test_a_changed_map_cell_that_does_not_change_the_plan_still_fails_the_digest(tmp_path):
    session = copy_session(tmp_path / 'log')

    def one_cell(topic: str, data: bytes) -> bytes:
        if topic != '/map':
            return data
        msg = deserialize_message(data, OccupancyGridMsg)
        msg.data[0] = 0 if msg.data[0] else 1
        return serialize_message(msg)

    rewrite(first_plan_file(session), one_cell)
    report = replay(read_log(session), check=SHIPPED_CHECK)
    assert failed(report) == {('plan', report.plans[0].ident, 'map digest')}


def with_first_dispatch_moved(session):
    """``session`` with a pose of its first dispatched path moved 1 m off its route."""
    def moved(topic: str, data: bytes) -> bytes:
        msg = deserialize_message(data, Path)
        msg.poses[1].pose.position.y += 1.0
        return serialize_message(msg)

    rewrite(next(session.glob('*_dispatch_000001.mcap')), moved)
    return session


def test_a_dispatched_path_outside_the_support_is_caught(tmp_path):
    session = with_first_dispatch_moved(copy_session(tmp_path / 'log'))
    assert ('dispatch', '1', "path in the plan's support") in failed(replay(read_log(session)))


def test_a_dispatch_without_its_plan_is_a_mismatch(tmp_path):
    session = copy_session(tmp_path / 'log')
    first_plan_file(session).unlink()
    report = replay(read_log(session))
    assert ('dispatch', '1', 'plan logged') in failed(report)
    assert any('draws were not redone' in n for n in report.notes)


@pytest.mark.parametrize('change, check', [
    (lambda o: {'routes': [(p + 1e-6, pts) for p, pts in o.routes]}, 'routes'),
    (lambda o: {'game_sites': o.game_sites + 1}, 'game sites')])
def test_compare_sees_a_changed_probability_or_game(change, check):
    log = read_log(SHIPPED)
    logged = Outcome.of_message(log.plans[0].distribution.value)
    report = Report('plan', 'x', '')
    compare(report, logged, dataclasses.replace(logged, **change(logged)))
    assert [c.name for c in report.checks if not c.ok] == [check]


def test_a_plan_replays_with_the_site_rounds_it_ran():
    """The node's time limit may stop RED's site rounds early: the log records how many ran,
    and replay (which applies no time limit) runs that many."""
    from ambush_planner.runlog.layout import POLYGON_MAP
    from ambush_planner.runlog.replay import inputs_key, resolve, world_of
    from ambush_planner.runlog import messages

    polygon = next(p for p in read_log(SHIPPED).plans if p.map.type == POLYGON_MAP)
    assert polygon.info.site_rounds >= 2
    cut = dataclasses.replace(polygon, info=dataclasses.replace(polygon.info, site_rounds=1))
    replayed = resolve(cut, world_of(cut), messages.occupancy_grid(cut.rewards.value))
    assert replayed.site_rounds == 1
    assert replayed.num_ambush_sites < polygon.distribution.value.num_ambush_sites
    assert inputs_key(cut) != inputs_key(polygon)                 # not one cached re-solve


def test_a_plan_replays_with_the_routes_its_time_limit_let_it_smooth():
    """The node's time limit may cut the smoothing of the LP's routes: the log records how
    many were smoothed, and replay smooths as many."""
    from ambush_planner.runlog.replay import inputs_key, resolve, world_of
    from ambush_planner.runlog import messages

    grid = next(p for p in read_log(SHIPPED).plans
                if p.info.solver == 'fast' and p.info.start_zones is None)
    assert grid.info.smoothed_routes is None              # the shipped plans smoothed all
    cut = dataclasses.replace(grid, info=dataclasses.replace(grid.info, smoothed_routes=1))
    rewards = None if cut.rewards is None else messages.occupancy_grid(cut.rewards.value)
    replayed = resolve(cut, world_of(cut), rewards)
    assert replayed.smoothed_routes == 1
    assert inputs_key(cut) != inputs_key(grid)                    # not one cached re-solve


def test_a_lattice_plan_is_replayed_on_the_lattice_with_its_turning_radius_and_heading():
    """A plan logged with ``graph_type: lattice`` is solved again on the maneuver lattice
    with the logged turning radius and start heading, not on today's default graph."""
    import numpy as np

    from ambush_planner.geometry import turning_radius
    from ambush_planner.runlog.replay import inputs_key, resolve, settings_of, world_of
    from ambush_planner.sampled.maneuvers import ARC_STEP

    grid_plan = read_log(SHIPPED).plans[0]                # the three-corridor map, R = 1 m
    settings = dict(grid_plan.info.settings, graph_type='lattice', min_turning_radius=1.5)
    entry = dataclasses.replace(grid_plan, info=dataclasses.replace(
        grid_plan.info, settings=settings, start_heading=np.pi / 2))
    assert settings_of(entry).min_turning_radius == 1.5
    replayed = resolve(entry, world_of(entry), None)
    assert replayed.graph.kind == 'lattice'
    assert min(turning_radius(r.points) for r in replayed.routes) >= 1.5 * (1 - 1e-9)
    for route in replayed.routes:                         # leaving north, as logged
        step = route.points[1] - route.points[0]
        assert abs(np.arctan2(step[1], step[0]) - np.pi / 2) <= ARC_STEP / 2 + 1e-9
    free = dataclasses.replace(entry, info=dataclasses.replace(entry.info, start_heading=None))
    assert inputs_key(free) != inputs_key(entry)


def test_a_replay_on_other_sources_says_so(monkeypatch):
    import ambush_planner.runlog.replay as replay_module
    log = read_log(SHIPPED)
    logged = log.files[0].versions['ambush_planner_source']
    now = dict(replay_module.software_versions(), ambush_planner_source='0' * 16)
    monkeypatch.setattr(replay_module, 'software_versions', lambda: now)
    assert any(f'ambush_planner_source {logged} -> {"0" * 16}' in n
               for n in replay_module.notes(log))


def test_settings_a_log_predates_replay_as_that_version_ran_them():
    """Logs recorded before gap sites, offset vertices and site rounds existed replay with
    them off (what the recording version did), not with today's polygon-map defaults."""
    from types import SimpleNamespace

    from ambush_planner import AmbushPlannerError
    from ambush_planner.runlog.replay import LEGACY_SETTINGS, settings_of

    def entry(ran=None, **settings):                 # ran: the site rounds the log records
        return SimpleNamespace(info=SimpleNamespace(settings=settings, site_rounds=ran))

    old = settings_of(entry(ambush_radius=1.0))
    assert (old.gap_sites, old.offset_vertices, old.site_rounds) == (False, False, 0)
    assert not old.gap_sites_on(True) and old.site_rounds_for(True) == 0
    new = settings_of(entry(ambush_radius=1.0, gap_sites=None, offset_vertices=None,
                            site_rounds=None))
    assert new.gap_sites_on(True) and new.offset_vertices_on(True) and new.site_rounds_for(True)
    assert set(LEGACY_SETTINGS) <= set(SampledGameSettings.__dataclass_fields__)
    assert settings_of(entry(ran=2, ambush_radius=1.0, site_rounds=None)).site_rounds == 2
    with pytest.raises(AmbushPlannerError, match='does not know'):
        settings_of(entry(ambush_radius=1.0, future_setting=1))


def test_draws_are_redone_per_seed_stream_as_the_node_drew_them():
    import numpy as np
    from types import SimpleNamespace

    from ambush_planner.routes import sample_index
    from ambush_planner.runlog.records import DispatchInfo
    from ambush_planner.runlog.replay import replay_draws

    probabilities = np.array([0.5, 0.3, 0.2])
    replayed = {'p': probabilities}
    # The node: seed 7 for 5 draws (the session's, not recorded per draw in older logs),
    # then seed 9 set at run time for 5, then OS entropy for 2, then 7 again for 3.
    streams = [(None, 5), (9, 5), (-1, 2), (7, 3)]
    entries, draw = [], 0
    for seed, n in streams:
        rng = np.random.default_rng(7 if seed is None else seed) if seed != -1 else None
        for _ in range(n):
            draw += 1
            index = sample_index(probabilities, rng) if rng else 0
            entries.append(SimpleNamespace(info=DispatchInfo(
                draw=draw, plan_id='p', requested_plan_id='p', route_index=index,
                probability=float(probabilities[index]), service='dispatch', seed=seed)))
    report = replay_draws(entries, 7, replayed)
    assert report.ok, report
    assert report.checks[0].detail.startswith('13 draws')       # the two from entropy skipped
    wrong = entries[7].info
    entries[7] = SimpleNamespace(info=DispatchInfo(**{**wrong.__dict__,
                                                      'route_index': (wrong.route_index + 1) % 3}))
    assert not replay_draws(entries, 7, replayed).ok


# --- the equivalent check ------------------------------------------------------------------------
OLDER = SHIPPED.parent / 'run_log_v1'      # recorded by an older version; kept unchanged


def test_an_older_versions_log_is_equivalent_under_the_current_planner():
    # The older version handed out another decomposition of the optimal flow: not the same
    # routes (exact fails), as good a plan (equivalent holds).
    exact = replay(read_log(OLDER))
    assert any(c.name == 'routes' and not c.ok for p in exact.plans for c in p.checks)
    report = replay(read_log(OLDER), check='equivalent')
    report.assert_equivalent()
    assert {p.info['verdict'] for p in report.plans} <= {'same', 'better'}
    assert all(c.name != 'routes' for p in report.plans for c in p.checks)   # not compared


def tampered_value(session, factor: float):
    """``session`` with its first plan's published value and guarantee scaled by ``factor``."""
    from ambush_planner_msgs.msg import RouteDistribution

    def scaled(topic: str, data: bytes) -> bytes:
        if not topic.endswith('route_distribution'):
            return data
        msg = deserialize_message(data, RouteDistribution)
        msg.game_value *= factor
        msg.guaranteed_value *= factor
        return serialize_message(msg)

    rewrite(first_plan_file(session), scaled)
    return session


def test_a_log_whose_value_was_lowered_fails_both_checks(tmp_path):
    # A logged value below what the planner can prove: the current plan looks worse.
    session = tampered_value(copy_session(tmp_path / 'log'), 0.9)
    ident = replay(read_log(session)).plans[0].ident
    assert ('plan', ident, 'value') in failed(replay(read_log(session)))
    equivalent = replay(read_log(session), check='equivalent')
    assert ('plan', ident, 'value no worse') in failed(equivalent)
    assert equivalent.plans[0].info['verdict'] == 'worse'
    with pytest.raises(AssertionError, match='value no worse'):
        equivalent.assert_equivalent()


def test_a_log_whose_value_was_raised_is_reported_better(tmp_path):
    session = tampered_value(copy_session(tmp_path / 'log'), 1.5)
    equivalent = replay(read_log(session), check='equivalent')
    # The plan passes (better); its plan_route call no longer matches the tampered plan.
    assert equivalent.plans[0].info['verdict'] == 'better' and equivalent.plans[0].ok


def test_a_tampered_draw_fails_both_checks(tmp_path):
    session = with_first_dispatch_moved(copy_session(tmp_path / 'log'))
    for check in ('exact', 'equivalent'):
        assert ('dispatch', '1', "path in the plan's support") in failed(
            replay(read_log(session), check=check))


def test_the_pytest_helper_works_from_a_plain_test_file(tmp_path):
    import subprocess
    import sys
    test = tmp_path / 'test_field_logs.py'
    test.write_text('from ambush_planner.testing import replay_log\n\n\n'
                    'def test_the_field_log_still_holds():\n'
                    f'    replay_log({str(OLDER)!r}).assert_equivalent()\n')
    run = subprocess.run([sys.executable, '-m', 'pytest', '-q', '-p', 'no:cacheprovider',
                          str(test)], cwd=tmp_path, capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    assert '1 passed' in run.stdout


def test_a_replayed_plan_no_better_than_logged_must_be_proven_as_far(tmp_path):
    # The shipped first plan's certificate is open (its four routes are the optimum, but RED's
    # ring only touches: tests/ros/maps.py). Logged as closed, a replay at the same value
    # would prove less than the log claims: it fails; logged at a higher value it is better,
    # and the open gap is no loss.
    from ambush_planner_msgs.msg import RouteDistribution

    def closed(topic: str, data: bytes) -> bytes:
        if not topic.endswith('route_distribution'):
            return data
        msg = deserialize_message(data, RouteDistribution)
        msg.certificate_gap = 0.0
        return serialize_message(msg)

    session = copy_session(tmp_path / 'log')
    rewrite(first_plan_file(session), closed)
    report = replay(read_log(session), check='equivalent')
    assert ('plan', report.plans[0].ident, 'certificate no looser') in failed(report)
    assert report.plans[0].info['verdict'] == 'same'
    better = replay(read_log(tampered_value(session, 1.5)), check='equivalent')
    assert better.plans[0].info['verdict'] == 'better' and better.plans[0].ok
