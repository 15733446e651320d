"""The node's health record -> /diagnostics statuses (pure: no DDS)."""
from ambush_planner.ros.health import ERROR, OK, STALE, WARN, Health, statuses


def parts(health: Health, now: float = 100.0, active: bool = True) -> dict:
    return {s.name: s for s in statuses(health, now, active)}


def test_a_fresh_node_has_no_map_and_reports_every_part():
    p = parts(Health())
    assert set(p) == {'map', 'solver', 'run log', 'mission', 'draws'}
    assert p['map'].level == WARN and p['map'].message == 'no map received yet'
    assert p['solver'].level == OK and p['mission'].message == 'no mission'


def test_a_map_a_plan_and_a_mission_are_ok():
    h = Health()
    h.note_map('map', '64 x 40 cells of 0.25 m', now=90.0)
    h.note_plan(0.4)
    h.note_mission('mission-0001', 'DRIVING', '', 0)
    p = parts(h)
    assert all(s.level == OK for s in p.values()), p
    assert dict(p['map'].values)['age (s)'] == '10.0'
    assert dict(p['solver'].values)['last plan (s)'] == '0.400'


def test_a_failing_run_log_is_an_error_and_clears_when_records_are_written_again():
    h = Health()
    h.note_log('cannot write x.mcap: No space left on device (0.0 MiB free)', 0)
    p = parts(h)['run log']
    assert p.level == ERROR and 'LOG_FAILED' in p.message
    assert dict(p.values)['free space (MiB)'] == '0.0' and dict(p.values)['failures'] == '1'
    h.note_log('', 50 * 2**20)
    p = parts(h)['run log']
    assert p.level == WARN and 'low disk space' in p.message          # 50 MiB < 100 MiB
    h.note_log('', 500 * 2**20)
    assert parts(h)['run log'].level == OK


def test_warnings_say_what_is_wrong():
    h = Health(log_enabled=False, seed=7)
    h.note_map('map', 'x', now=0.0)
    h.note_rewards(all_zero=True)
    h.note_solve_failed(timeout=True, message='no plan within 60 s')
    p = parts(h)
    assert p['map'].level == WARN and 'zero everywhere' in p['map'].message
    assert p['solver'].level == WARN and '1 timeouts' in p['solver'].message
    assert p['run log'].level == WARN and 'disabled' in p['run log'].message
    assert p['draws'].level == WARN and 'predictable' in p['draws'].message


def test_a_plan_the_time_limit_stopped_warns():
    h = Health()
    h.note_plan(0.4)
    h.note_plan(2.1, stopped=True)
    p = parts(h)['solver']
    assert p.level == WARN and '1 stopped by solver_time_limit' in p.message
    assert dict(p.values)['stopped by the time limit'] == '1'


def test_a_stale_map_warns_only_while_a_mission_drives():
    h = Health()
    h.note_map('map', 'x', now=0.0)
    assert parts(h, now=1000.0)['map'].level == OK
    h.note_mission('mission-0002', 'DRIVING', '', 1)
    assert parts(h, now=1000.0)['map'].level == WARN
    h.note_mission('mission-0002', 'FAILED', 'no route', 1)
    assert parts(h)['mission'].level == ERROR


def test_an_inactive_node_reports_every_part_stale():
    assert {s.level for s in statuses(Health(), 0.0, active=False)} == {STALE}
