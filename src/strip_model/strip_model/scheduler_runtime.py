"""What the gain_scheduler node does on its inputs, its timer and a parameter change,
ROS-free (the node only wires topics, services and timers to it; docs/scheduler.md).

* a tension reading (:meth:`SchedulerRuntime.on_tension`): a bad one is rejected,
  counted and logged (throttled), a fall lowers the gain at once to the cached
  conservative limit; a fall's or a rise's exact limit is computed at once when the
  geometry's model is built, and sent at once (else in the worker, applied on the timer:
  the nodes' EventsExecutor has no guard condition a worker could wake it with);
* a coil (:meth:`~SchedulerRuntime.on_coil`): checked, its model built in the worker;
* the gaps (:meth:`~SchedulerRuntime.on_gaps`): the tension cross-check and the
  instability guard; a trip cuts the gain and sends it at once;
* the timer (:meth:`~SchedulerRuntime.tick`, every 20 ms): finished jobs, the tuning,
  the cross-check's verdicts and its read of the first controller's filter settings
  (every 2 s), a rise whose hold has elapsed, the ramp;
* every change ends with a sending round (:class:`GainSender`) and the schedule's
  publication when :class:`StatusPacing` says so.

The node supplies: the executors (``submit`` per :data:`WORKERS` name), the controllers'
parameter clients (:class:`ControllerLinks`), the logger ``log(severity, text)``
(severity 'info', 'warn' or 'error'), ``publish()`` (the status on /strip/schedule) and
a monotonic ``wall_clock()`` [s] for sending and publishing; the node clock's time comes
in as numbers (ns or s).  Log lines of one kind that repeat (rejected tensions, refused
gains, the cross-check's errors and warnings) are throttled to one per 5 s.
"""

from __future__ import annotations

import math
from typing import Callable, Protocol

import numpy as np

from .calibration import load_calibration
from .params import StripParameters
from .schedule import GainSchedule, StabilityLimits
from .schedule_supervision import (GainPush, GuardedSchedule, LinkState, TuningPlan,
                                   check_settings, guard_settings, schedule_settings)
from .scheduler_work import (GainSender, LogThrottle, SchedulerWork, StatusPacing,
                             scheduled_tunings)
from .tension_check import CONTROLLER_SETTINGS, CrossCheckRunner

WORKERS = ('k_crit', 'k_crit_fill', 'tuning', 't_check')
"""The executors: K_crit jobs, the cache fill (never queued ahead of a job), the
broadband tunings (a coil's tuner takes seconds to build), the tension cross-check's
model and verdicts (20-300 ms each)."""
CONTROLS_PERIOD_S = 2.0
"""Wall time between reads of the first controller's filter settings [s]."""
LOG_THROTTLE_S = 5.0


class ControllerLinks(Protocol):
    """The controllers' parameter services, as the node's parameter clients."""

    def ready(self, name: str) -> bool:
        """The controller's parameter services are there."""

    def send(self, name: str, k: float, tuning: dict | None):
        """Set k_ppf (with ``tuning``: atomically with those parameters); a future of the
        SetParameters(Atomically) response."""

    def get_controls(self, name: str, names: list[str]):
        """A future of the GetParameters response for ``names`` (double values)."""


class SchedulerRuntime:
    """The gain scheduler node's logic (module docstring).  ``values``: the node's
    parameter values (scheduler_schema; the node's live dict), ``controllers``: their
    node names, ``gap_names``: the joint names of /strip/gaps, channel 1 first,
    ``reset_service``: the name of the guard's reset, for the trip's log line."""

    def __init__(self, values: dict, controllers: list[str], gap_names: list[str],
                 submit: dict, links: ControllerLinks, log: Callable[[str, str], None],
                 publish: Callable[[], None], wall_clock: Callable[[], float],
                 reset_service: str = 'reset_guard'):
        self.values = v = values
        self.gap_names = list(gap_names)
        self._links_io, self._log, self._publish, self._wall = links, log, publish, wall_clock
        self.reset_service = reset_service
        settings = schedule_settings(v)
        params = StripParameters(width_m=v['width_m'], thickness_m=v['thickness_m'])
        path = v['model_calibration_file']
        self.calibration = load_calibration(path) if path else None
        self.limits = StabilityLimits(v['tension_resolution_n'], calibration=self.calibration)
        self.schedule = GainSchedule(settings, params, self.limits)
        self.guarded = GuardedSchedule(self.schedule, guard_settings(v))
        self.problems: dict[str, str] = {}
        self.plan = TuningPlan(self.schedule, self._new_tunings(), v['tone_rejection'])
        self.work = SchedulerWork(self.schedule, self.plan, self._new_tunings,
                                  submit['k_crit'], submit['k_crit_fill'], submit['tuning'],
                                  self.problems)
        self.cross = CrossCheckRunner(check_settings(v), (settings.tension_min_n,
                                                          settings.tension_max_n),
                                      settings.magnet_negative_stiffness_n_per_m,
                                      submit['t_check'], params, self.schedule)
        self.links = [LinkState(n) for n in controllers]
        self.sender = GainSender(GainPush(v['update_period_s'], v['resync_period_s']),
                                 self.links, links.ready, links.send)
        self.pacing = StatusPacing()
        self._throttle = LogThrottle(LOG_THROTTLE_S)
        self._controls_future = None
        self._controls_asked = -math.inf
        self._last_ramp_ns: int | None = None
        self.rejected_tensions = 0
        self.guard_samples = 0
        self.ticks = 0
        self.work.fill_cache(v['precompute_step_n'])
        d = self.schedule.decision()
        self._say('info', f'gain scheduler for {controllers}: initial K_PPF {d.k_applied:.1f} '
                  f'N/m (margin {d.margin:g} x (K_crit {d.k_crit:.1f} - k_neg {d.k_neg:.1f}) '
                  f'N/m at the lowest tension {d.tension_used_n:.1f} N)')
        if self.calibration is not None:
            c = self.calibration
            self._say('info', f'model calibration {path}: negative stiffness '
                      f'{", ".join(f"{k:.0f}" for k in c.negative_stiffness_n_per_m)} N/m, '
                      f'tension reading scale {c.tension_reading_scale:.4f}, thickness '
                      f'scale {c.thickness_scale:.4f}')

    def _new_tunings(self):
        return scheduled_tunings(self.values['tuning_k_int'], self.schedule.k_neg)

    def _say(self, severity: str, text: str, throttle: str = '') -> None:
        """Log a line; one of kind ``throttle`` at most every LOG_THROTTLE_S (wall)."""
        if not throttle or self._throttle.allow(throttle, self._wall()):
            self._log(severity, text)

    def _says(self, logs) -> None:
        for severity, text in logs:
            self._say(severity, text)

    @property
    def wants_gaps(self) -> bool:
        """The guard or the tension cross-check needs /strip/gaps."""
        return bool(self.values['guard_enabled'] or self.cross.enabled)

    def counters(self) -> dict:
        """What the status reports beside the decision."""
        return {'rejected_tensions': self.rejected_tensions,
                'guard_samples': self.guard_samples,
                'model_calibration_file': self.values['model_calibration_file']}

    # --- parameters --------------------------------------------------------------------
    def set_parameters(self, changed: dict) -> None:
        """Parameters that changed ({name: value}; already in ``values``, validated)."""
        if not changed:
            return
        v, before = self.values, self.schedule.k_applied
        if 'model_calibration_file' in changed:  # validated by settings_problem
            path = v['model_calibration_file']
            self.calibration = load_calibration(path) if path else None
            self.schedule.set_calibration(self.calibration)  # limit at the tension in use
        self.schedule.set_settings(schedule_settings(v))
        self.plan.tone_rejection = v['tone_rejection']
        self.guarded.set_guard_settings(guard_settings(v))
        self.cross.set_settings(check_settings(v),
                                self.schedule.settings.magnet_negative_stiffness_n_per_m,
                                self.schedule)
        self.problems['tension_check'] = self.cross.problem
        self.schedule.event = 'parameters: ' + ', '.join(f'{k}={x}' for k, x in changed.items())
        self._say('info', self.schedule.event)
        self.send(falling=self.schedule.k_applied < before)

    # --- inputs ------------------------------------------------------------------------
    def on_tension(self, value, now_s: float) -> None:
        """A /strip/tension reading [N] at node time ``now_s`` [s]."""
        sched = self.schedule
        before = sched.k_applied
        kind, tension = sched.observe(value, now_s)
        if kind == 'reject':
            reason = sched.reject(value)
            self.rejected_tensions += 1
            self.problems['tension'] = reason
            self._say('error', reason, throttle='tension')
            self.send(falling=sched.k_applied < before)
            return
        self.problems.pop('tension', None)
        if self.cross.on_reading(float(value), now_s, sched):
            self.work.prefetch(float(value))  # computed while the check gathers data
        if kind == 'fall':
            sched.fall_at_once(tension)
            self.send(falling=sched.k_applied < before)
        if kind in ('fall', 'rise'):
            self._compute(kind, sched.params, tension)

    def _compute(self, kind: str, params, tension_n: float) -> None:
        """K_crit for (coil, tension): applied and sent at once when computed here."""
        if self.work.compute(kind, params, tension_n):
            before = self.schedule.k_applied
            self._says(self.work.collect_limits())
            self.send(falling=self.schedule.k_applied < before)

    def on_coil(self, data) -> None:
        """A /strip/coil message's data [width_m, thickness_m]."""
        data, sched = list(data), self.schedule
        try:
            if len(data) != 2:
                raise ValueError(f'/strip/coil must carry [width_m, thickness_m], got {data}')
            params = sched.coil_params(*data)
        except ValueError as exc:
            self.problems['coil'] = f'coil rejected: {exc}'
            self._say('error', self.problems['coil'] + '; keeping the model of '
                      f'{sched.params.width_m:g} m x {sched.params.thickness_m * 1e3:g} mm')
            return
        self.problems.pop('coil', None)
        if params == sched.params:
            return
        self._say('info', f'new coil {params.width_m:g} m x {params.thickness_m * 1e3:g} mm: '
                  'rebuilding the strip model')
        self._compute('coil', params, sched.limit.tension_n)
        self.cross.new_coil(params)

    def on_gaps(self, names, positions, stamp_s: float) -> bool:
        """A /strip/gaps sample (joint names, gaps [m]) stamped ``stamp_s`` [s]: the
        cross-check and the guard; True when the guard tripped (the gain is sent)."""
        if len(positions) != len(names):
            return False
        index = {n: i for i, n in enumerate(names)}
        w = np.full(len(self.gap_names), np.nan)
        for c, name in enumerate(self.gap_names):
            i = index.get(name)
            if i is not None:
                w[c] = self.values['nominal_gap_m'] - positions[i]
        self.cross.on_gap(w, stamp_s, self.schedule.k_applied)
        if not self.values['guard_enabled']:
            return False
        self.guard_samples += 1
        tripped = self.guarded.observe(w, stamp_s)
        if tripped is None:
            return False
        trip, gain, cap = tripped
        self._say('error', f'instability guard tripped: {trip.reason}; K_PPF cut from '
                  f'{gain:.1f} to {cap:.1f} N/m (latched; call {self.reset_service})')
        self.send(falling=True)
        return True

    # --- the timer ---------------------------------------------------------------------
    def tick(self, now_ns: int) -> None:
        """The 20 ms timer at node time ``now_ns`` [ns]."""
        self.ticks += 1
        now_s = now_ns * 1e-9
        before = self.schedule.k_applied
        self._says(self.work.collect_limits())
        self._says(self.work.update_tuning())
        self._run_check(now_s)
        kind, tension = self.schedule.tick(now_s)  # the hold runs on time
        if kind == 'rise':
            self._compute(kind, self.schedule.params, tension)
        if self._last_ramp_ns is not None and now_ns > self._last_ramp_ns:
            self.schedule.advance((now_ns - self._last_ramp_ns) * 1e-9)
        self._last_ramp_ns = now_ns
        self.send(falling=self.schedule.k_applied < before)

    def _run_check(self, now_s: float) -> None:
        """The tension cross-check: the controllers' settings, verdicts, their effect."""
        self._ask_controls(now_s)
        step = self.cross.poll(now_s, self.schedule)
        for severity, text in step.logs:
            self._say(severity, text, throttle='' if severity == 'info' else 'check ' + severity)
        self.problems['tension_check'] = self.cross.problem
        self.problems['tension_model'] = self.cross.model_problem
        if step.kind == 'fall':
            before = self.schedule.k_applied
            self.schedule.fall_at_once(step.tension_n)
            self._compute('fall', self.schedule.params, step.tension_n)
            self.send(falling=self.schedule.k_applied < before)

    def _ask_controls(self, now_s: float) -> None:
        """Filter frequency, damping and K_int of the first controller (every 2 s)."""
        if not self.cross.enabled:
            return
        link = self.links[0]
        future = self._controls_future
        if future is not None and future.done():
            self._controls_future = None
            try:
                values = [p.double_value for p in future.result().values]
                self.cross.set_controls(values, self.schedule.k_applied, now_s)
            except Exception as exc:  # noqa: BLE001 - an old controller: keep asking
                self.problems['controls'] = f'cannot read {link.name} filter settings: {exc}'
            else:
                self.problems.pop('controls', None)
        wall = self._wall()
        if self._controls_future is None and wall - self._controls_asked >= CONTROLS_PERIOD_S \
                and self._links_io.ready(link.name):
            self._controls_future = self._links_io.get_controls(link.name,
                                                                list(CONTROLLER_SETTINGS))
            self._controls_asked = wall

    # --- outputs -----------------------------------------------------------------------
    def send(self, falling: bool) -> None:
        """K applied to the controllers as GainPush decides, then the schedule's
        publication (at once on a fall)."""
        for error in self.sender.round(self.schedule.k_applied, self.plan.parameters(),
                                       self._wall(), falling):
            self._say('error', error, throttle='reply')
        self.publish_schedule(force=falling)

    def publish_schedule(self, force: bool = False) -> None:
        """Publish the decision on a change (paced while ramping) and periodically."""
        if self.pacing.due((self.schedule.k_applied, self.schedule.event), self._wall(),
                           self.values['update_period_s'],
                           self.values['diagnostics_period_s'], force):
            self._publish()
