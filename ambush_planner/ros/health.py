"""What the node reports on ``/diagnostics``: its health as plain statuses (no ROS).

The node keeps a :class:`Health` record up to date (maps accepted and rejected, solves, the run
log, the mission, the draws) and :func:`statuses` turns it into one status per part — ``map``,
``solver``, ``run log``, ``mission``, ``draws`` — each with a level (``OK``, ``WARN``,
``ERROR``, ``STALE``: diagnostic_msgs' levels), a one-line message and key/value pairs, which
:mod:`ambush_planner.ros.diagnostics` publishes at 1 Hz. Times are monotonic seconds.
"""
from __future__ import annotations

import threading
from dataclasses import dataclass, field

#: diagnostic_msgs/DiagnosticStatus levels.
OK, WARN, ERROR, STALE = 0, 1, 2, 3
#: A map older than this (s) is reported as stale: WARN while a mission drives on it.
MAP_STALE_AFTER = 60.0
#: Free space below this (bytes) in the log directory is a warning.
LOW_DISK = 100 * 2**20


@dataclass(frozen=True)
class Status:
    """One part's status: ``level`` (OK, WARN, ERROR, STALE), a message, key/value pairs."""

    name: str
    level: int
    message: str
    values: tuple[tuple[str, str], ...] = ()


@dataclass
class Health:
    """The node's running record of its health; every ``note_*`` is thread safe."""

    log_enabled: bool = True
    seed: int = -1
    map_kind: str = ''
    map_size: str = ''
    map_received: float | None = None
    maps_accepted: int = 0
    maps_rejected: int = 0
    last_rejection: str = ''
    reward_all_zero: bool = False
    plans: int = 0
    last_plan_seconds: float | None = None
    stopped: int = 0                 # plans whose solve the time limit stopped
    timeouts: int = 0
    failures: int = 0
    last_failure: str = ''
    log_failures: int = 0
    log_error: str = ''
    log_free_bytes: int | None = None
    mission: str = ''
    mission_state: str = 'IDLE'
    mission_message: str = ''
    replans: int = 0
    queued: dict[str, int] = field(default_factory=dict)
    _lock: threading.Lock = field(default_factory=threading.Lock, repr=False, compare=False)

    def note_map(self, kind: str, size: str, now: float) -> None:
        with self._lock:
            self.map_kind, self.map_size, self.map_received = kind, size, now
            self.maps_accepted += 1

    def note_rejected(self, reason: str) -> None:
        with self._lock:
            self.maps_rejected += 1
            self.last_rejection = reason

    def note_rewards(self, all_zero: bool) -> None:
        with self._lock:
            self.reward_all_zero = all_zero

    def note_plan(self, seconds: float, stopped: bool = False) -> None:
        """A plan was made in ``seconds``; ``stopped``: the time limit stopped its solve."""
        with self._lock:
            self.plans += 1
            self.stopped += stopped
            self.last_plan_seconds = seconds

    def note_solve_failed(self, timeout: bool, message: str) -> None:
        with self._lock:
            if timeout:
                self.timeouts += 1
            else:
                self.failures += 1
            self.last_failure = message

    def note_log(self, error: str, free_bytes: int | None) -> None:
        """A record was written (``error`` empty) or failed (``error`` says why)."""
        with self._lock:
            if error:
                self.log_failures += 1
            self.log_error, self.log_free_bytes = error, free_bytes

    def note_mission(self, mission_id: str, state: str, message: str, replans: int) -> None:
        with self._lock:
            self.mission, self.mission_state = mission_id, state
            self.mission_message, self.replans = message, replans


def statuses(health: Health, now: float, active: bool = True) -> list[Status]:
    """The statuses of ``health`` at monotonic time ``now``; ``active``: whether the node is
    serving (an inactive node reports every part as STALE)."""
    with health._lock:
        h = Health(**{k: v for k, v in vars(health).items() if k != '_lock'})
    parts = [_map(h, now), _solver(h), _run_log(h), _mission(h), _draws(h)]
    if not active:
        parts = [Status(p.name, STALE, f'inactive (not serving); {p.message}', p.values)
                 for p in parts]
    return parts


def _map(h: Health, now: float) -> Status:
    values = (('accepted', str(h.maps_accepted)), ('rejected', str(h.maps_rejected)),
              ('kind', h.map_kind or 'none'), ('size', h.map_size),
              ('age (s)', '' if h.map_received is None else f'{now - h.map_received:.1f}'),
              ('last rejection', h.last_rejection),
              ('reward map all zero', 'yes' if h.reward_all_zero else 'no'))
    if h.map_received is None:
        return Status('map', WARN, 'no map received yet', values)
    if h.reward_all_zero:
        return Status('map', WARN, 'the reward map is zero everywhere: every plan has value 0 '
                                   'and one route', values)
    age = now - h.map_received
    if age > MAP_STALE_AFTER and h.mission_state in ('PLANNING', 'DRIVING'):
        return Status('map', WARN, f'no new map for {age:.0f} s while a mission drives', values)
    if h.last_rejection and h.maps_rejected:
        return Status('map', OK, f'{h.map_kind} {h.map_size}; last rejected map: '
                                 f'{h.last_rejection}', values)
    return Status('map', OK, f'{h.map_kind} {h.map_size}', values)


def _solver(h: Health) -> Status:
    values = (('plans', str(h.plans)),
              ('last plan (s)', '' if h.last_plan_seconds is None else f'{h.last_plan_seconds:.3f}'),
              ('stopped by the time limit', str(h.stopped)),
              ('timeouts', str(h.timeouts)), ('failures', str(h.failures)),
              ('last failure', h.last_failure),
              *((f'queued ({lane})', str(n)) for lane, n in sorted(h.queued.items())))
    if h.timeouts or h.failures:
        return Status('solver', WARN, f'{h.timeouts} timeouts, {h.failures} failures; last: '
                                      f'{h.last_failure}', values)
    if h.stopped:
        return Status('solver', WARN, f'{h.plans} plans, {h.stopped} stopped by '
                                      'solver_time_limit (the best routes found)', values)
    return Status('solver', OK, f'{h.plans} plans', values)


def _run_log(h: Health) -> Status:
    free = '' if h.log_free_bytes is None else f'{h.log_free_bytes / 2**20:.1f}'
    values = (('enabled', 'yes' if h.log_enabled else 'no'), ('failures', str(h.log_failures)),
              ('last error', h.log_error), ('free space (MiB)', free))
    if not h.log_enabled:
        return Status('run log', WARN, 'run log disabled (log_dir is empty): decisions are not '
                                       'recorded', values)
    if h.log_error:
        return Status('run log', ERROR, f'failing: {h.log_error}; routes are refused '
                                        '(LOG_FAILED) until records can be written', values)
    if h.log_free_bytes is not None and h.log_free_bytes < LOW_DISK:
        return Status('run log', WARN, f'low disk space: {free} MiB free', values)
    return Status('run log', OK, 'writing', values)


def _mission(h: Health) -> Status:
    values = (('mission', h.mission), ('state', h.mission_state), ('replans', str(h.replans)),
              ('message', h.mission_message))
    if h.mission_state == 'FAILED':
        return Status('mission', ERROR, f'{h.mission} failed: {h.mission_message}', values)
    if h.mission_message.startswith('replan failed'):
        return Status('mission', WARN, f'{h.mission}: {h.mission_message}', values)
    return Status('mission', OK, f'{h.mission} {h.mission_state}' if h.mission else 'no mission',
                  values)


def _draws(h: Health) -> Status:
    values = (('seed', str(h.seed)),)
    if h.seed >= 0:
        return Status('draws', WARN, f'route draws are seeded ({h.seed}): they are predictable; '
                                     'set seed to -1 (OS entropy) in deployment', values)
    return Status('draws', OK, 'OS entropy', values)
