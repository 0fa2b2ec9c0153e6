"""The gain scheduler's background work and sending, ROS-free: K_crit per (coil,
tension), the limit cache's fill and the broadband tunings, each through a
``submit(fn, *args) -> Future`` (the node's worker threads, or :func:`at_once`), and the
round that sends K_PPF to the controllers.

* a K_crit job (:meth:`SchedulerWork.compute`, kind 'fall', 'rise' or 'coil') is applied
  to the schedule when it is collected (:meth:`SchedulerWork.collect_limits`): a coil's
  as the new strip model, a tension's as the limit in use; a failed one keeps the limit
  in use and sets the problem ``'model'``.  A tension's limit on a geometry whose model
  is built (:meth:`StabilityLimits.quick`: cached, or one factorisation, about 7 ms) is
  computed at once by the caller; only a new coil's (a model build, 0.4 s and more) goes
  to the worker;
* the fill (:meth:`SchedulerWork.fill_cache`, :meth:`SchedulerWork.prefetch`) only warms
  the cache of :class:`~strip_model.schedule.StabilityLimits` in its own thread, so it
  never queues ahead of a requested limit;
* :meth:`SchedulerWork.update_tuning` applies finished tunings (:class:`TuningPlan`)
  and asks for the one of the limit in force: from the cache at once, else as a job; a
  failed tuning keeps the gain-only bound, sets the problem ``'tuning'`` and is not asked
  again until the limit changes;
* :class:`GainSender`: one sending round over the controllers, as
  :class:`~strip_model.schedule_supervision.GainPush` decides;
* :class:`StatusPacing`: when the schedule is published; :class:`LogThrottle`: the
  throttling of repeated error logs.

Collecting methods return the log lines ``(severity, text)`` of what happened (severity
'info' or 'error'); problems are texts in a ``{key: text}`` dict shared with the status.
"""

from __future__ import annotations

import math
from concurrent.futures import Future


def at_once(fn, *args) -> Future:
    """A worker thread's ``submit``, done synchronously: the future is done on return
    (with ``fn``'s result, or its exception)."""
    done = Future()
    try:
        done.set_result(fn(*args))
    except Exception as exc:  # noqa: BLE001 - the collector reports it
        done.set_exception(exc)
    return done


def scheduled_tunings(k_int: float, k_neg: float):
    """The broadband tuner (strip_model.tuning.ScheduledTunings) of the scheduler: the
    integral gain ``tuning_k_int`` [1/s], the magnets' negative stiffness [N/m]."""
    from .control import ToneSettings
    from .tuning import BandSettings, ScheduledTunings
    return ScheduledTunings(BandSettings(k_int=k_int), negative_stiffness_n_per_m=k_neg,
                            tone_base=ToneSettings())


class SchedulerWork:
    """The scheduler's jobs (module docstring).  ``schedule``: GainSchedule, ``plan``:
    TuningPlan, ``new_tunings()``: a tuner for the schedule's k_neg (called when it
    changes); ``submit_limit``, ``submit_fill``, ``submit_tuning``: the executors;
    ``problems``: the scheduler's {key: text} of problems ('model', 'tuning' set here)."""

    def __init__(self, schedule, plan, new_tunings, submit_limit, submit_fill,
                 submit_tuning, problems: dict | None = None):
        self.schedule = schedule
        self.plan = plan
        self._new_tunings = new_tunings
        self._submit_limit = submit_limit
        self._submit_fill = submit_fill
        self._submit_tuning = submit_tuning
        self.problems = {} if problems is None else problems
        self.jobs = []  # (future, kind, params, tension)
        self.tuning_jobs = []  # (future, compute arguments)
        self.failed_tuning = None  # compute arguments of the last failed tuning

    def fill_cache(self, step_n: float) -> None:
        """K_crit every ``step_n`` [N] above the lowest tension up to the highest (none
        when 0), into the cache, so a later fall acts at once."""
        s = self.schedule.settings
        t = s.tension_min_n + step_n
        while step_n > 0 and t <= s.tension_max_n:
            self._submit_fill(self.schedule.limits.limit, self.schedule.params, t)
            t += step_n

    def prefetch(self, tension_n: float) -> None:
        """K_crit of the coil in use at ``tension_n`` [N] into the cache."""
        self._submit_fill(self.schedule.limits.limit, self.schedule.params, tension_n)

    def compute(self, kind: str, params, tension_n: float) -> bool:
        """K_crit of (coil ``params``, tension [N]) as a job: 'fall', 'rise' or 'coil'.
        True when it was computed here (a tension on a built model): the caller collects
        and sends at once; False when it went to the worker (collected on the timer)."""
        limits = self.schedule.limits
        if kind == 'coil' or not limits.quick(params):
            self.jobs.append((self._submit_limit(limits.limit, params, tension_n), kind,
                              params, tension_n))
            return False
        self.jobs.append((at_once(limits.limit, params, tension_n), kind, params, tension_n))
        return True

    def collect_limits(self) -> list[tuple[str, str]]:
        """Apply every finished K_crit job, in the order asked."""
        logs, still = [], []
        for job in self.jobs:
            future, kind, params, tension = job
            if not future.done():
                still.append(job)
                continue
            try:
                lim = future.result()
            except Exception as exc:  # noqa: BLE001 - a failed model build keeps the limit
                self.problems['model'] = f'K_crit computation failed: {exc}'
                logs.append(('error', self.problems['model']))
                continue
            self.problems.pop('model', None)
            if kind == 'coil':
                self.schedule.set_params(params, lim)
            else:
                self.schedule.apply_limit(lim, f'tension {kind} to {tension:.1f} N')
        self.jobs = still
        return logs

    def update_tuning(self) -> list[tuple[str, str]]:
        """Apply finished tunings; ask for the one of the limit in force (from the cache
        at once, else as a job)."""
        logs, still = [], []
        for future, args in self.tuning_jobs:
            if not future.done():
                still.append((future, args))
                continue
            try:
                result = future.result()
            except Exception as exc:  # noqa: BLE001 - a failed tuning keeps the bound
                self.failed_tuning = args  # not retried until the limit changes
                self.problems['tuning'] = f'broadband tuning failed: {exc}'
                logs.append(('error', self.problems['tuning']))
                continue
            self.problems.pop('tuning', None)
            event = self.plan.apply(args, result)
            if event:
                logs.append(('info', event))
        self.tuning_jobs = still
        if self.plan.tunings.k_neg != self.schedule.k_neg:
            self.plan.tunings = self._new_tunings()  # the magnets' model changed
        args = self.plan.wanted()
        if args is None or args == self.failed_tuning or \
                any(a == args for _, a in self.tuning_jobs):
            return logs
        event = self.plan.apply_cached()
        if event:
            logs.append(('info', event))
        elif self.plan.wanted() is not None:
            self.tuning_jobs.append((self._submit_tuning(self.plan.tunings.compute, *args),
                                     args))
        return logs


def reply_outcome(response) -> tuple[bool, str]:
    """(accepted, reason) of a parameter service's reply: a SetParameters response
    (``results``) or a SetParametersAtomically one (``result``), each result with
    ``successful`` and ``reason``."""
    results = [response.result] if hasattr(response, 'result') else response.results
    ok = bool(results) and all(r.successful for r in results)
    return ok, next((r.reason for r in results if not r.successful), 'no result')


class GainSender:
    """One round of sending K_PPF to the controllers, as GainPush decides: per controller,
    the reply of the request in flight is taken (or an overdue request given up and
    cancelled), then, when its parameter service is there, the gain (with the tuning
    parameters it does not have) is sent.  ``ready(name) -> bool`` and
    ``send(name, k, tuning) -> future`` are the node's parameter clients; times are
    seconds of a monotonic clock."""

    def __init__(self, push, links, ready, send):
        self.push = push  # schedule_supervision.GainPush
        self.links = links  # schedule_supervision.LinkState per controller
        self._ready = ready
        self._send = send
        self.requests = {}  # controller name -> future of the request in flight

    def round(self, k: float, wanted: dict | None, now: float,
              falling: bool) -> list[str]:
        """Send ``k`` [N/m] (and ``wanted``, the tuning parameters) where due; returns
        the errors of the replies taken."""
        errors = []
        for link in self.links:
            future = self.requests.get(link.name)
            if future is not None and future.done():
                error = self._collect(link, self.requests.pop(link.name))
                if error:
                    errors.append(error)
            elif future is not None and self.push.overdue(link, now):
                self.requests.pop(link.name).cancel()  # a reply lost in discovery
            if not self.push.available(link, self._ready(link.name)):
                continue
            tuning = link.tuning_to_send(wanted)
            if self.push.due(link, k, now, falling, tuning):
                self.requests[link.name] = self._send(link.name, k, tuning)
                self.push.sent(link, k, now, tuning)
        return errors

    def _collect(self, link, future) -> str:
        value = link.pending
        try:
            response = future.result()
        except Exception as exc:  # noqa: BLE001 - the service call failed: say so, resend
            self.push.failed(link, exc)
            return ''
        return self.push.replied(link, value, *reply_outcome(response))


class StatusPacing:
    """When the scheduler publishes its status: on a change of ``key`` (gain, event)
    paced by ``update_period_s``, and every ``diagnostics_period_s`` regardless (times
    [s] of one clock)."""

    def __init__(self):
        self._published = None
        self._last = -math.inf

    def due(self, key, now: float, update_period_s: float, diagnostics_period_s: float,
            force: bool = False) -> bool:
        """Publish now?  When True, ``key`` at ``now`` is taken as published."""
        since = now - self._last
        if force or (key != self._published and since >= update_period_s) or \
                since >= diagnostics_period_s:
            self._published = key
            self._last = now
            return True
        return False


class LogThrottle:
    """Repeated logs of one kind at most every ``period_s`` [s] (the first at once), as
    rclpy's ``throttle_duration_sec`` does per call site."""

    def __init__(self, period_s: float = 5.0):
        self.period_s = period_s
        self._last: dict = {}

    def allow(self, key, now: float) -> bool:
        """Log this one of kind ``key`` at ``now`` [s]?  (True: it counts as logged.)"""
        last = self._last.get(key)
        if last is not None and now < last + self.period_s:
            return False
        self._last[key] = now
        return True
