"""The gain scheduler node's behaviour on simulated time, for the in-process line
(strip_model.line_simulation; ROS-free).

The same rules as the gain_scheduler node, in the same core classes: readings go to
:meth:`GainSchedule.observe` ('fall': the cached limit at once, then the exact one;
'rise': the exact one), the timer ramps with :meth:`GainSchedule.advance`, the guard's
cap is :class:`GuardedSchedule`'s and :class:`GainPush` decides when a gain goes to the
controllers.  The tension cross-check is the node's :class:`CrossCheckRunner`, fed the
gaps in blocks, the controllers' filter and K_int as the line sets them, polled on the
timer.  The broadband tunings are the node's :class:`SchedulerWork`'s and the status is
paced by its :class:`StatusPacing`.  The differences are of plumbing only: the K_crit
computations, the tunings, the check's model and its verdicts are done at once (the
node's worker threads take some ms to a few seconds of wall time), a sent gain is
acknowledged at once, and every time is simulated time.
"""

from __future__ import annotations

import math

from .calibration import load_calibration
from .params import StripParameters
from .schedule import GainSchedule, StabilityLimits
from .schedule_supervision import (GainPush, GuardedSchedule, LinkState, TuningPlan,
                                   check_settings, guard_settings, schedule_health,
                                   schedule_settings, settings_problem)
from .scheduler_schema import SCHEDULER_SCHEMA
from .scheduler_work import SchedulerWork, StatusPacing, at_once, scheduled_tunings
from .tension_check import CONTROLLER_SETTINGS, CrossCheckRunner


class LineScheduler:
    """One gain scheduler driving every controller of the line (module docstring)."""

    def __init__(self, values: dict):
        self.values = dict(values)
        v = self.values
        path = v['model_calibration_file']
        self.limits = StabilityLimits(v['tension_resolution_n'],
                                      calibration=load_calibration(path) if path else None)
        self.params = StripParameters(width_m=v['width_m'], thickness_m=v['thickness_m'])
        self.schedule = GainSchedule(schedule_settings(v), self.params, self.limits)
        self.guarded = GuardedSchedule(self.schedule, guard_settings(v))
        s = self.schedule.settings
        self.cross = CrossCheckRunner(check_settings(v), (s.tension_min_n, s.tension_max_n),
                                      s.magnet_negative_stiffness_n_per_m, at_once,
                                      self.params, self.schedule)
        self._controls = None  # the controllers' (filter_frequency_hz, damping, k_int)
        self._controls_given = None
        self.plan = TuningPlan(self.schedule, self._new_tunings(), v['tone_rejection'])
        # the node's tuning work, its executors done at once (simulated time stands still)
        self.work = SchedulerWork(self.schedule, self.plan, self._new_tunings, at_once,
                                  at_once, at_once)
        self.push = GainPush(v['update_period_s'], v['resync_period_s'])
        self.link = LinkState('/strip_ppf_controller')
        self.rejected_tensions = 0
        self.guard_samples = 0
        self._last_tick = None
        self._pacing = StatusPacing()
        self._sent_falling = False

    def _new_tunings(self):
        return scheduled_tunings(self.values['tuning_k_int'], self.schedule.k_neg)

    @property
    def tuning_problem(self) -> str:
        return self.work.problems.get('tuning', '')

    def update_tuning(self) -> None:
        """The node's tuning work (SchedulerWork.update_tuning), synchronously: the
        broadband tuning of the limit in force, from the cache or computed at once (the
        second call applies what the first computed).  A failed tuning keeps the
        gain-only bound and is reported (WARN), not retried until the limit changes, as
        in the node."""
        for _ in range(2):
            self.work.update_tuning()

    # --- inputs ------------------------------------------------------------------------
    def start(self, t_s: float) -> None:
        """The node's start: the cache fill of ``precompute_step_n`` (a fall then acts at
        once, as in the node) and the initial gain (the lowest tension's)."""
        step = self.values['precompute_step_n']
        s = self.schedule.settings
        t = s.tension_min_n + step
        while step > 0 and t <= s.tension_max_n:
            self.limits.limit(self.params, t)
            t += step
        self._last_tick = t_s
        self.update_tuning()

    def on_tension(self, value: float, t_s: float) -> None:
        """A /strip/tension reading [N] at t [s], as the node's _on_tension."""
        sched = self.schedule
        before = sched.k_applied
        kind, tension = sched.observe(value, t_s)
        if kind == 'reject':
            sched.reject(value)
            self.rejected_tensions += 1
        else:
            self.cross.on_reading(float(value), t_s, sched)
        if kind == 'fall':
            sched.fall_at_once(tension)
            sched.apply_limit(self.limits.limit(sched.params, tension),
                              f'tension fall to {tension:.1f} N')
        elif kind == 'rise':
            sched.apply_limit(self.limits.limit(sched.params, tension),
                              f'tension rise to {tension:.1f} N')
        self.update_tuning()
        self._sent_falling = sched.k_applied < before

    def set_controls(self, values: dict) -> None:
        """The controllers' parameters as the line has set them (the node reads the first
        controller's filter_frequency_hz, filter_damping and k_int every 2 s)."""
        self._controls = tuple(float(values[n]) for n in CONTROLLER_SETTINGS)

    def _run_check(self, t_s: float) -> None:
        """The node's _run_check: controls, the verdict when due, a fall it asks for."""
        sched = self.schedule
        if self.cross.enabled and self._controls is not None and \
                self._controls != self._controls_given:
            self.cross.set_controls(self._controls, sched.k_applied, t_s)
            self._controls_given = self._controls
        step = self.cross.poll(t_s, sched)
        if step.kind == 'fall':
            sched.fall_at_once(step.tension_n)
            sched.apply_limit(self.limits.limit(sched.params, step.tension_n),
                              f'tension fall to {step.tension_n:.1f} N')

    def tick(self, t_s: float) -> None:
        """The node's timer: the tension cross-check, a rise whose hold has elapsed (the
        hold runs on time), the ramp of a rising gain by the time passed."""
        before = self.schedule.k_applied
        self._run_check(t_s)
        kind, tension = self.schedule.tick(t_s)
        if kind == 'rise':
            self.schedule.apply_limit(self.limits.limit(self.schedule.params, tension),
                                      f'tension rise to {tension:.1f} N')
            self.update_tuning()
        if self._last_tick is not None and t_s > self._last_tick:
            self.schedule.advance(t_s - self._last_tick)
        self._last_tick = t_s
        self._sent_falling = self._sent_falling or self.schedule.k_applied < before

    def may_act(self) -> bool:
        """Could a reading or a tick change anything now?  False when the gain is at its
        target, sent, and the reading in force is not above the tension in use: then
        the node's readings and ticks only repeat what holds."""
        s = self.schedule
        if self.cross.enabled:
            return True  # its verdicts come on the timer
        if s.k_applied != s.k_target or self.link.acked != s.k_applied:
            return True
        if self.link.tuning_to_send(self.plan.parameters()) is not None:
            return True
        if not math.isfinite(s.tension_n):
            return True
        return s.tension_n >= s.limit.tension_n + s.settings.rise_deadband_n

    def gain_to_send(self, t_s: float):
        """(K_PPF [N/m], tuning parameters or None) to set on the controllers now
        (GainPush, with the tuning the node sends along), or None.  A repeat of what the
        controllers have (the resync) changes nothing and is not sent."""
        k = self.schedule.k_applied
        falling = self._sent_falling
        tuning = self.link.tuning_to_send(self.plan.parameters())
        if not self.push.due(self.link, k, t_s, falling, tuning):
            return None
        self._sent_falling = False
        if tuning is None and self.link.acked is not None and abs(self.link.acked - k) <= 1e-6:
            self.link.last_sent = t_s
            return None
        self.push.sent(self.link, k, t_s, tuning)
        self.push.replied(self.link, k, True)
        return k, tuning

    def observe_block(self, w_m, t_s):
        """Tension cross-check and guard on a block of displacement samples
        (n, channels) [m] at times t [s]; on a trip the gain is capped (the caller sends
        it) and the trip returned."""
        if self.cross.enabled:
            self.cross.supervisor.check.add_gaps(w_m, t_s, self.schedule.k_applied)
        if not self.values['guard_enabled']:
            return None
        self.guard_samples += len(t_s)
        tripped = self.guarded.observe_block(w_m, t_s)
        if tripped is None:
            return None
        self._sent_falling = True
        return tripped

    def set_parameter(self, name: str, value, t_s: float) -> None:
        """A parameter set on the scheduler (validated as the node does; ValueError)."""
        param = SCHEDULER_SCHEMA[name]
        if param.read_only:
            raise ValueError(f'{name} is read-only')
        merged = dict(self.values, **{name: param.validate(value, name)})
        SCHEDULER_SCHEMA.validate(merged)
        problem = settings_problem(merged)
        if problem:
            raise ValueError(problem)
        before = self.schedule.k_applied
        self.values = merged
        if name == 'model_calibration_file':
            path = merged[name]
            self.schedule.set_calibration(load_calibration(path) if path else None)
        self.schedule.set_settings(schedule_settings(merged))
        self.guarded.set_guard_settings(guard_settings(merged))
        self.cross.set_settings(check_settings(merged),
                                self.schedule.settings.magnet_negative_stiffness_n_per_m,
                                self.schedule)
        self._controls_given = None
        self.schedule.event = f'parameters: {name}={value}'
        self.update_tuning()
        self._sent_falling = self.schedule.k_applied < before

    # --- outputs -----------------------------------------------------------------------
    def status(self):
        """(level, message, decision, guard) as the node's /strip/schedule."""
        d = self.schedule.decision()
        guard = self.guarded.guard
        level, message = schedule_health(d, guard.trip, [self.cross.problem,
                                                         self.cross.model_problem,
                                                         self.tuning_problem])
        return level, message, d, guard

    def status_due(self, t_s: float, force: bool = False):
        """The status when the node would publish it (on a change, paced by
        ``update_period_s``, and every ``diagnostics_period_s``), else None."""
        if self._pacing.due((self.schedule.k_applied, self.schedule.event), t_s,
                            self.values['update_period_s'],
                            self.values['diagnostics_period_s'], force):
            return self.status()
        return None
