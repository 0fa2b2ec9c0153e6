"""The gain scheduler's policies around :class:`GainSchedule` (ROS-free).

* :func:`schedule_settings` / :func:`guard_settings`: the core settings from the
  scheduler node's parameter values (scheduler_schema), with k_neg from the
  electromagnet model when ``actuator_model`` is 'electromagnet';
* :class:`GainPush`: when to send K_PPF to each controller (docs/scheduler.md, "How
  K_PPF reaches the controllers"): a lower gain at once to every controller, even with
  a request in flight; a rising gain at most every ``update_period_s`` after the last
  new gain (a resync of the same gain does not hold the next rise back); every
  ``resync_period_s`` again, so a restarted controller is corrected; an unanswered
  request is given up after ``request_timeout_s`` and sent again;
* :class:`GuardedSchedule`: the instability guard's cap on the schedule: a trip caps
  K_PPF at ``trip_gain_fraction`` of the gain at the trip, latched until an operator
  resets it; then the gain rises at the limited rate;
* :class:`TuningPlan`: the PPF tuning of the limit in force (issue 15, docs/tuning.md):
  with ``tuning: broadband`` the filter, damping and gain that minimise the 0-50 Hz
  vibration (strip_model.tuning.ScheduledTunings, computed off the node's thread), and
  what goes to the controllers with the gain in one request: the filter, the damping,
  the roll-tone rejection on (``tone_rejection``) with each channel's secondary-path
  table of the tuned loop; ``tuning: paper`` is the gain-only schedule (K = margin
  (K_crit - k_neg)), and switching to it from broadband puts the paper's controller
  back: 5 Hz / 0.7, tone rejection off, the default path;
* :func:`schedule_health`: level and message of the scheduler's status;
* :func:`check_settings`: the tension cross-check's rules (strip_model.tension_check,
  run in the node by :class:`~strip_model.tension_check.CrossCheckRunner`).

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
from .tension_check import TensionCheckSettings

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
                            magnet_negative_stiffness_n_per_m=k_neg,
                            tuning=values['tuning'])


def guard_settings(values: dict) -> GuardSettings:
    """GuardSettings from the scheduler's parameter values ('guard_' + field)."""
    return GuardSettings(**{f: values['guard_' + f] for f in (
        'window_s', 'smoothing_s', 'growth_windows', 'min_window_growth', 'growth_factor',
        'floor_m', 'excursion_limit_m', 'trip_gain_fraction')})


CHECK_FIELDS = ('enabled', 'window_s', 'tolerance', 'min_prominence', 'report_after_s',
                'period_s')


def check_settings(values: dict) -> TensionCheckSettings:
    """TensionCheckSettings from the scheduler's parameter values ('tension_check.' +
    field)."""
    return TensionCheckSettings(**{f: values['tension_check.' + f] for f in CHECK_FIELDS})


def settings_problem(values: dict) -> str:
    """'' when the settings can be built from ``values``, else why (k_neg of the
    electromagnet model can leave its range)."""
    try:
        schedule_settings(values)
        guard_settings(values)
        check_settings(values)
        if values.get('model_calibration_file'):
            from .calibration import load_calibration
            load_calibration(values['model_calibration_file'])
    except ValueError as exc:  # CalibrationError is a ValueError
        return str(exc)
    return ''


@dataclass
class LinkState:
    """What the scheduler knows of one controller: acknowledged and in-flight gains, and
    the tuning parameters (filter, damping, tone path tables) it accepted."""

    name: str
    acked: float | None = None  # last gain the controller accepted [N/m]
    pending: float | None = None  # gain of the request in flight [N/m]
    last_sent: float = -math.inf  # when the last request went out [s]
    last_new: float = -math.inf  # when the last request of a new gain went out [s]
    last_error: str = ''
    tuning_acked: dict | None = None  # {parameter: value} the controller accepted
    tuning_pending: dict | None = None  # sent with the gain in flight

    def tuning_to_send(self, wanted: dict | None) -> dict | None:
        """The tuning parameters to send with the next gain, or None when it has them."""
        if wanted is None or wanted == self.tuning_acked:
            return None
        return wanted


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
            link.tuning_acked = None  # a restarted controller gets the tuning again
            return False
        if link.last_error.endswith('not available'):
            link.last_error = ''
        return True

    def due(self, link: LinkState, k: float, now: float, falling: bool,
            tuning: dict | None = None) -> bool:
        """Send ``k`` [N/m] now?  A cut never waits, not even for a reply in flight.
        ``tuning``: parameters the controller does not have yet (a new tuning): they go
        at once with the gain, when no request is in flight."""
        known = link.pending if link.pending is not None else link.acked
        lower = known is not None and k < known - 1e-6
        differs = known is None or abs(known - k) > 1e-6
        if lower and falling:
            return True
        if link.pending is not None:
            return False
        if tuning is not None:
            return True
        return ((differs and now - link.last_new >= self.update_period_s)
                or now - link.last_sent >= self.resync_period_s)

    @staticmethod
    def sent(link: LinkState, k: float, now: float, tuning: dict | None = None) -> None:
        known = link.pending if link.pending is not None else link.acked
        if known is None or abs(known - k) > 1e-6:
            link.last_new = now
        link.pending = float(k)
        link.tuning_pending = tuning
        link.last_sent = now

    @staticmethod
    def replied(link: LinkState, value: float, accepted: bool, reason: str = '') -> str:
        """The controller answered the request for ``value`` (and the tuning sent with
        it); returns an error or ''."""
        link.pending = None
        tuning, link.tuning_pending = link.tuning_pending, None
        if accepted:
            link.acked = value
            if tuning is not None:
                link.tuning_acked = tuning
            link.last_error = ''
        else:
            link.last_error = f'{link.name} rejected k_ppf={value:.1f}: {reason}'
        return link.last_error

    @staticmethod
    def failed(link: LinkState, error) -> str:
        link.pending = None
        link.tuning_pending = None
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
        return self._capped(trip)

    def observe_block(self, w_m, t_s) -> tuple[GuardTrip, float, float] | None:
        """As :meth:`observe` for a block of samples (rows of w [m] at times t [s]):
        the guard's :meth:`InstabilityGuard.update_block`, the cap on a trip."""
        trip = self.guard.update_block(w_m, t_s)
        if trip is None:
            return None
        return self._capped(trip)

    def _capped(self, trip: GuardTrip) -> tuple[GuardTrip, float, float]:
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

    def reset_command(self) -> tuple[bool, str, bool]:
        """The operator's ``reset_guard`` (std_srvs/Trigger): (success, what was done,
        whether anything changed)."""
        reason = self.reset()
        if reason is None:
            return True, 'guard was not tripped', False
        return True, (f'guard reset (was: {reason}); K_PPF rises at '
                      f'{self.schedule.settings.rise_rate_n_per_m_s:g} N/m/s'), True


def tuning_parameters(tuning, tones, tone_rejection: bool = True) -> dict:
    """The controller parameters of a tuning: filter, damping, ``tone.enabled`` and,
    with the tone rejectors' path tables of each channel (``tones``, one ToneSettings per
    channel on one grid), the flat ``tone.path_*`` tables (channel 1 first).  Without
    tables the tone rejection stays off (the constant default path is not stable at
    every tone)."""
    out = {'filter_frequency_hz': float(tuning.filter_frequency_hz),
           'filter_damping': float(tuning.filter_damping),
           'tone.enabled': bool(tone_rejection and tones)}
    if tones:
        out['tone.path_freqs_hz'] = list(tones[0].path_freqs_hz)
        out['tone.path_gain_m_per_n'] = [float(v) for t in tones for v in t.path_gain_m_per_n]
        out['tone.path_phase_rad'] = [float(v) for t in tones for v in t.path_phase_rad]
    return out


def paper_parameters() -> dict:
    """What ``tuning: paper`` puts back on the controllers after a broadband tuning: the
    paper's filter (section 5.2: 5 Hz, 0.7), no tone rejection, the default path."""
    from .controller_schema import CONTROLLER_SCHEMA, TONE_PATH_TABLES
    from .tuning import PAPER_DAMPING, PAPER_FILTER_HZ
    defaults = CONTROLLER_SCHEMA.defaults()
    return {'filter_frequency_hz': PAPER_FILTER_HZ, 'filter_damping': PAPER_DAMPING,
            'tone.enabled': False,
            **{name: defaults[name] for name in ('tone.path_freqs_hz',) + TONE_PATH_TABLES}}


class TuningPlan:
    """The PPF tuning of the limit in force (module docstring); ROS-free.

    ``wanted()`` -> the arguments of ``tunings.compute`` for the limit in use (None when
    nothing is to compute: ``tuning: paper``, no stable gain, or already in force);
    ``apply(args, result)`` puts a computed (Tuning, tones) in force when it still fits
    the limit (else it is stale and ignored; returns the event text or '');
    ``parameters()`` -> the controller parameters to send with the gain (None: the
    controllers keep theirs).
    """

    def __init__(self, schedule: GainSchedule, tunings, tone_rejection: bool = True):
        self.schedule = schedule
        self.tunings = tunings  # strip_model.tuning.ScheduledTunings
        self.tone_rejection = tone_rejection
        self._tones = None
        self.in_force: tuple | None = None  # compute arguments of the tuning in force
        self._broadband_sent = False

    def wanted(self) -> tuple | None:
        s = self.schedule
        if s.settings.tuning != 'broadband' or s.k_crit_true <= 0:
            return None
        args = (s.params, s.limit.tension_n, s.k_crit_true, s.settings.margin, 'broadband')
        if args == self.in_force and s.tuning is not None:
            return None
        return args

    def apply_cached(self) -> str:
        """Apply the wanted tuning from the cache at once (a fall); '' when not cached."""
        args = self.wanted()
        hit = None if args is None else self.tunings.cached(*args)
        return '' if hit is None else self.apply(args, hit)

    def apply(self, args: tuple, result) -> str:
        tuning, tones = result
        if args != self.wanted() and args != self.in_force:
            return ''  # computed for a limit no longer in use
        self.schedule.apply_tuning(tuning)
        if self.schedule.tuning is not tuning:
            return ''  # stale for the schedule (another bound or method)
        self.in_force = args
        self._tones = tones
        self._broadband_sent = True
        event = (f'broadband tuning at {tuning.tension_n:.0f} N: {tuning.filter_frequency_hz:.2f}'
                 f' Hz / {tuning.filter_damping:.2f} / {tuning.k_ppf:.0f} N/m '
                 f'({tuning.predicted_broadband_db:+.1f} dB 0-50 Hz)')
        self.schedule.event = event
        return event

    def parameters(self) -> dict | None:
        """The tuning parameters the controllers should have (with the gain), or None."""
        tuning = self.schedule.tuning
        if self.schedule.settings.tuning == 'broadband':
            return None if tuning is None else tuning_parameters(tuning, self._tones,
                                                                 self.tone_rejection)
        if self._broadband_sent:  # back to the paper: its filter, no tone rejection
            self.in_force = None
            return paper_parameters()
        return None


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
