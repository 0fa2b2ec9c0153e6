"""The gain scheduler's policies around :class:`GainSchedule` (ROS-free).

* :func:`schedule_settings` / :func:`guard_settings`: the core settings from the
  scheduler node's parameter values (scheduler_schema), with k_neg from the
  electromagnet model when ``actuator_model`` is 'electromagnet';
* :class:`GainPush`: when to send K_PPF to each controller (docs/scheduler.md, "How
  K_PPF reaches the controllers"): a lower gain at once to every controller, even with
  a request in flight; a rising gain at most every ``update_period_s``; every
  ``resync_period_s`` again, so a restarted controller is corrected; an unanswered
  request is given up after ``request_timeout_s`` and sent again;
* :class:`GuardedSchedule`: the instability guard's cap on the schedule: a trip caps
  K_PPF at ``trip_gain_fraction`` of the gain at the trip, latched until an operator
  resets it; then the gain rises at the limited rate;
* :func:`schedule_health`: level and message of the scheduler's status.

Times are seconds of a monotonic clock (sending) or of the node clock (the guard's
sample stamps), given as numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .actuator import electromagnet_negative_stiffness
from .health import ERROR, OK, WARN
from .guard import GuardSettings, GuardTrip, InstabilityGuard
from .schedule import Decision, GainSchedule, ScheduleSettings

REQUEST_TIMEOUT_S = 3.0
"""Wall time before an unanswered parameter request is given up and sent again [s]."""


def schedule_settings(values: dict) -> ScheduleSettings:
    """ScheduleSettings from the scheduler's parameter values (raises ValueError)."""
    if values['actuator_model'] == 'electromagnet':
        k_neg = electromagnet_negative_stiffness(
            bias_current_a=values['magnet_bias_current_a'],
            nominal_gap_m=values['magnet_nominal_gap_m'],
            static_force_n=values['magnet_static_force_n'])
    else:
        k_neg = values['magnet_negative_stiffness_n_per_m']
    return ScheduleSettings(margin=values['margin'], tension_min_n=values['tension_min_n'],
                            tension_max_n=values['tension_max_n'],
                            rise_rate_n_per_m_s=values['rise_rate_n_per_m_s'],
                            rise_deadband_n=values['rise_deadband_n'],
                            rise_hold_s=values['rise_hold_s'],
                            magnet_negative_stiffness_n_per_m=k_neg)


def guard_settings(values: dict) -> GuardSettings:
    """GuardSettings from the scheduler's parameter values ('guard_' + field)."""
    return GuardSettings(**{f: values['guard_' + f] for f in (
        'window_s', 'smoothing_s', 'growth_windows', 'min_window_growth', 'growth_factor',
        'floor_m', 'excursion_limit_m', 'trip_gain_fraction')})


def settings_problem(values: dict) -> str:
    """'' when both settings can be built from ``values``, else why (k_neg of the
    electromagnet model can leave its range)."""
    try:
        schedule_settings(values)
        guard_settings(values)
        if values.get('model_calibration_file'):
            from .calibration import load_calibration
            load_calibration(values['model_calibration_file'])
    except ValueError as exc:  # CalibrationError is a ValueError
        return str(exc)
    return ''


@dataclass
class LinkState:
    """What the scheduler knows of one controller: acknowledged and in-flight gains."""

    name: str
    acked: float | None = None  # last gain the controller accepted [N/m]
    pending: float | None = None  # gain of the request in flight [N/m]
    last_sent: float = -math.inf  # when the last request went out [s]
    last_error: str = ''


class GainPush:
    """When to send K_PPF to each controller (module docstring)."""

    def __init__(self, update_period_s: float, resync_period_s: float,
                 request_timeout_s: float = REQUEST_TIMEOUT_S):
        self.update_period_s = update_period_s
        self.resync_period_s = resync_period_s
        self.request_timeout_s = request_timeout_s

    def overdue(self, link: LinkState, now: float) -> bool:
        """A request in flight for too long: give it up (the caller cancels it)."""
        if link.pending is None or now - link.last_sent <= self.request_timeout_s:
            return False
        link.pending = None
        link.last_error = (f'{link.name}: no reply to set k_ppf within '
                           f'{self.request_timeout_s:g} s; retrying')
        return True

    @staticmethod
    def available(link: LinkState, ready: bool) -> bool:
        """Record whether the controller's parameter service is there."""
        if not ready:
            link.last_error = f'{link.name}: parameter service not available'
            return False
        if link.last_error.endswith('not available'):
            link.last_error = ''
        return True

    def due(self, link: LinkState, k: float, now: float, falling: bool) -> bool:
        """Send ``k`` [N/m] now?  A cut never waits, not even for a reply in flight."""
        known = link.pending if link.pending is not None else link.acked
        lower = known is not None and k < known - 1e-6
        differs = known is None or abs(known - k) > 1e-6
        if lower and falling:
            return True
        if link.pending is not None:
            return False
        since = now - link.last_sent
        return (differs and since >= self.update_period_s) or since >= self.resync_period_s

    @staticmethod
    def sent(link: LinkState, k: float, now: float) -> None:
        link.pending = float(k)
        link.last_sent = now

    @staticmethod
    def replied(link: LinkState, value: float, accepted: bool, reason: str = '') -> str:
        """The controller answered the request for ``value``; returns an error or ''."""
        link.pending = None
        if accepted:
            link.acked = value
            link.last_error = ''
        else:
            link.last_error = f'{link.name} rejected k_ppf={value:.1f}: {reason}'
        return link.last_error

    @staticmethod
    def failed(link: LinkState, error) -> str:
        link.pending = None
        link.last_error = f'{link.name}: set k_ppf failed: {error}'
        return link.last_error


class GuardedSchedule:
    """A :class:`GainSchedule` under the instability guard's latched cap."""

    def __init__(self, schedule: GainSchedule, settings: GuardSettings):
        self.schedule = schedule
        self.guard = InstabilityGuard(settings)

    @property
    def tripped(self) -> bool:
        return self.guard.tripped

    def set_guard_settings(self, settings: GuardSettings) -> None:
        """New thresholds; a latched trip stays latched."""
        self.guard = InstabilityGuard(settings, trip=self.guard.trip)

    def observe(self, w_m, t_s: float) -> tuple[GuardTrip, float, float] | None:
        """One displacement sample [m] per channel at t [s]; on a new trip the gain is
        capped and (trip, gain before, cap) returned."""
        trip = self.guard.update(w_m, t_s)
        if trip is None:
            return None
        gain = self.schedule.k_applied
        cap = self.guard.settings.trip_gain_fraction * gain
        self.schedule.set_cap(cap)
        self.schedule.event = f'GUARD TRIP: {trip.reason}'
        return trip, gain, cap

    def reset(self) -> str | None:
        """Operator reset: the cap goes, the gain rises at the limited rate.  Returns the
        reason of the trip that was latched, or None when none was."""
        if not self.guard.tripped:
            return None
        reason = self.guard.trip.reason
        self.guard.reset()
        self.schedule.set_cap(None)
        self.schedule.event = 'guard reset by operator: gain rises at the limited rate'
        return reason


def schedule_health(decision: Decision, trip: GuardTrip | None, problems) -> tuple[int, str]:
    """(level, message): ERROR for a latched trip or when no stable gain exists (k_neg at
    or above K_crit); WARN for rejected inputs or controllers not taking the gain."""
    d = decision
    if trip is not None:
        return ERROR, f'GUARD TRIPPED: {trip.reason}'
    if d.k_crit_true <= 0:
        return ERROR, (f'no stable gain: k_neg {d.k_neg:.1f} N/m >= K_crit '
                       f'{d.k_crit:.1f} N/m; K_PPF 0')
    problems = [p for p in problems if p]
    if problems:
        return WARN, '; '.join(problems)
    return OK, (f'K_PPF {d.k_applied:.1f} N/m = {d.margin:g} x K_crit_true '
                f'{d.k_crit_true:.1f} N/m at {d.tension_used_n:.0f} N')
