"""Online PPF gain schedule K_PPF = margin (K_crit(T) - k_neg).

The stability limit K_crit(T) = 1 / lambda_max(g(T)) (eqs. 48-50) grows with the line
tension T, so the gain that is safe at one tension may be unstable at a lower one.  The
rules of :class:`GainSchedule` (ROS-free, time comes in as ``dt``):

* a falling tension lowers the gain at once (the tension is rounded *down* to a grid of
  ``tension_resolution_n``, so the limit used is never above the true one: K_crit grows
  monotonically with T);
* a rising tension raises it at most at ``rise_rate_n_per_m_s`` [N/m per s], and only once
  the tension in force has stayed ``rise_deadband_n`` above the tension in use for the
  whole last ``rise_hold_s`` (then to the lowest reading in force in that time): tension
  noise cannot make the gain chatter, it settles at the lower envelope of the noise.  A
  reading stays in force until the next one, and the hold runs on time, not on
  messages (:meth:`GainSchedule.tick`): a tension published once, on change only, as a
  PLC or an OPC UA write does, completes its rise;
* a ceiling (the tension cross-check, :mod:`strip_model.tension_check`) bounds the
  tension a rise may go to, and lowers the gain when it is below the one in use;
* an invalid tension (not finite, not positive, outside [tension_min_n, tension_max_n]) is
  rejected with a reason and the last safe gain stays; a finite reading *below* the range
  additionally lowers the gain to the one of tension_min_n (it never raises it);
* before the first tension the gain is the one of ``tension_min_n``;
* a new coil (width, thickness) rebuilds the model and reschedules by the same rules;
* the magnets' negative stiffness k_neg [N/m] per actuator lowers the limit to
  K_crit - k_neg (an extra stiffness -k_neg at every actuator shifts 1/lambda_max(g) by
  exactly -k_neg, see :mod:`strip_model.stability`);
* a cap (set by the instability guard, :mod:`strip_model.guard`) bounds the applied gain
  until it is cleared; after that the gain rises at the limited rate.
"""

from __future__ import annotations

import dataclasses
import math
import threading
import time
from collections import OrderedDict, deque
from dataclasses import dataclass

import numpy as np

from .fem import build_fe_model
from .params import StripParameters, kgf_to_n
from .scheduler_schema import SCHEDULER_SCHEMA
from .schema import check_number
from .stability import NoStableGain, dc_gain, k_crit_equal, k_crit_with_negative_stiffness


@dataclass(frozen=True)
class StabilityLimit:
    """g(T) [m/N] (5x5, eq. 48) and K_crit(T) [N/m] (eq. 50) at the grid tension [N]."""

    tension_n: float
    g: np.ndarray
    k_crit: float
    compute_s: float
    params: StripParameters
    calibrated: bool = False  # g from a commissioning calibration (k_neg included)


class StabilityLimits:
    """K_crit(T) per geometry, cached on a tension grid rounded down (conservative).

    ``limit(T)`` factors K(T) once per grid tension and geometry; thread safe, so a
    worker thread can compute while the caller keeps running.  ``conservative(T)``
    returns at once the cached limit of the highest grid tension <= T (or None).
    """

    def __init__(self, tension_resolution_n: float = 10.0, cache_size: int = 1024,
                 calibration=None):
        self.resolution_n = SCHEDULER_SCHEMA.check('tension_resolution_n',
                                                   tension_resolution_n)
        self._cache: OrderedDict = OrderedDict()
        self._size = int(cache_size)
        self._lock = threading.Lock()
        self.calibration = calibration

    def set_calibration(self, calibration) -> None:
        """Use a :class:`strip_model.calibration.ModelCalibration` (None: the nominal
        model) from now on; the cached limits are dropped.

        With a calibration, g(T) is the calibrated DC gain at the tension *reading* T
        (true tension (T - offset) / scale, thickness scaled, each actuator's measured
        negative stiffness included), so K_crit already is the true limit.
        """
        with self._lock:
            self.calibration = calibration
            self._cache.clear()

    def grid(self, tension_n: float) -> float:
        """The grid tension at or below T [N]."""
        return math.floor(tension_n / self.resolution_n + 1e-9) * self.resolution_n

    def limit(self, params: StripParameters, tension_n: float) -> StabilityLimit:
        t_grid = self.grid(tension_n)
        key = (params, round(t_grid / self.resolution_n))
        with self._lock:
            hit = self._cache.get(key)
            if hit is not None:
                self._cache.move_to_end(key)
                return hit
            calibration = self.calibration
        start = time.perf_counter()
        if calibration is None:
            g = dc_gain(build_fe_model(params), t_grid)
        else:
            g = calibration.dc_gain(params, t_grid)
        result = StabilityLimit(tension_n=t_grid, g=g, k_crit=k_crit_equal(g),
                                compute_s=time.perf_counter() - start, params=params,
                                calibrated=calibration is not None)
        with self._lock:
            if calibration is not self.calibration:
                return result  # the calibration changed meanwhile: do not cache
            self._cache[key] = result
            while len(self._cache) > self._size:
                self._cache.popitem(last=False)
        return result

    def cached(self, params: StripParameters, tension_n: float):
        """The limit of T's grid tension if it is cached (no computation), else None."""
        key = (params, round(self.grid(tension_n) / self.resolution_n))
        with self._lock:
            return self._cache.get(key)

    def quick(self, params: StripParameters) -> bool:
        """A limit of this geometry was computed before: its model is built, so a new
        tension's limit costs one factorisation (about 7 ms), not a model build."""
        with self._lock:
            return any(p == params for p, _ in self._cache)

    def conservative(self, params: StripParameters, tension_n: float):
        """Cached limit at the highest grid tension <= T for this geometry, else None."""
        best = None
        with self._lock:
            for (p, _), lim in self._cache.items():
                if p == params and lim.tension_n <= tension_n + 1e-9 and \
                        (best is None or lim.tension_n > best.tension_n):
                    best = lim
        return best


@dataclass(frozen=True)
class ScheduleSettings:
    """Rules of the gain schedule (SI units; defaults from the paper's 600-1300 kgf tests).

    ``margin`` K_PPF / (K_crit - k_neg) (0-1), ``tension_min_n``/``tension_max_n`` the
    valid tension range [N], ``rise_rate_n_per_m_s`` the largest rise of K_PPF [N/m per
    s], ``rise_deadband_n`` the tension rise [N] needed before the gain follows upwards,
    ``rise_hold_s`` how long [s] every reading must have stayed that high,
    ``magnet_negative_stiffness_n_per_m`` k_neg >= 0 per actuator [N/m], ``tuning`` the PPF
    tuning the caller computes and passes to :meth:`GainSchedule.apply_tuning`
    ('broadband': strip_model.tuning's optimum; 'paper': 5 Hz, 0.7, margin K_crit).
    """

    margin: float = 0.8
    tension_min_n: float = kgf_to_n(600.0)
    tension_max_n: float = kgf_to_n(2000.0)
    rise_rate_n_per_m_s: float = 500.0
    rise_deadband_n: float = 50.0
    rise_hold_s: float = 1.0
    magnet_negative_stiffness_n_per_m: float = 0.0
    tuning: str = 'broadband'

    def __post_init__(self) -> None:
        for name in ('margin', 'tension_min_n', 'tension_max_n', 'rise_rate_n_per_m_s',
                     'rise_deadband_n', 'rise_hold_s', 'magnet_negative_stiffness_n_per_m'):
            SCHEDULER_SCHEMA.check_field(name, getattr(self, name))
        if not self.tension_min_n < self.tension_max_n:
            raise ValueError(f'tension_min_n = {self.tension_min_n!r} N must be below '
                             f'tension_max_n = {self.tension_max_n!r} N')
        if self.tuning not in ('broadband', 'paper'):
            raise ValueError(f"tuning must be 'broadband' or 'paper', got {self.tuning!r}")

    def with_(self, **changes) -> 'ScheduleSettings':
        return dataclasses.replace(self, **changes)


@dataclass
class Decision:
    """What the schedule decided (all SI): published on /strip/schedule."""

    tension_n: float  # last valid measured tension [N] (nan before the first)
    tension_used_n: float  # grid tension the limit was computed for [N]
    g: np.ndarray  # DC compliance g(T) [m/N]
    k_crit: float  # 1/lambda_max(g) [N/m] (ideal force source)
    k_crit_true: float  # K_crit - k_neg [N/m]
    k_neg: float
    margin: float
    k_target: float  # margin * max(K_crit_true, 0) [N/m]
    k_applied: float  # what the controllers get now [N/m]
    cap: float | None  # guard cap [N/m] or None
    compute_s: float  # time to compute g and K_crit [s]
    width_m: float
    thickness_m: float
    event: str = ''
    tuning: str | None = None  # method of the PPF tuning in force, None: gain only
    filter_frequency_hz: float | None = None  # its filter [Hz]
    filter_damping: float | None = None
    predicted_broadband_db: float | None = None  # its 0-50 Hz figure (tuning.py)


class GainSchedule:
    """The scheduling rules (see the module docstring); ROS-free, time enters as dt [s].

    Typical use: ``update_tension(T, t)`` per reading (computing K_crit when needed,
    about 50 ms at the default mesh, cached), ``update_time(t)`` periodically (completes
    a rise whose hold has elapsed) and ``advance(dt)`` to ramp a rising gain.
    A caller that must not block uses ``observe(T, t)`` (cheap), then on 'fall'
    ``fall_at_once(T)`` (a cached conservative limit), and ``apply_limit(...)`` once a
    worker has computed ``limits.limit(params, T)``; a result overtaken by a later fall
    is ignored.
    """

    def __init__(self, settings: ScheduleSettings | None = None,
                 params: StripParameters | None = None,
                 limits: StabilityLimits | None = None, carriages=None):
        self.settings = settings or ScheduleSettings()
        self.params = params or StripParameters()
        self.limits = limits or StabilityLimits()
        self.tension_n = math.nan
        self.cap: float | None = None
        self.rejected = 0
        self._window: deque = deque()  # (t [s], reading [N]) in force during the hold
        self._rising_to_n = -math.inf  # grid tension of the rise last returned
        self.ceiling_n: float | None = None  # highest tension a rise may go to [N]
        self.ceiling_reason = ''
        self.tuning = None  # the PPF tuning in force (apply_tuning), None: gain only
        self.carriages = carriages  # CarriageSettings: magnets follow the width, or None
        self.carriage_hold_until_s: float | None = None
        first = self.limits.limit(self.params, self.settings.tension_min_n)
        self._safe_tension_n = first.tension_n
        self._set_limit(first)
        self.k_applied = self.k_target
        self.event = 'initial: safe gain of the lowest configured tension'

    # --- limits -------------------------------------------------------------------------
    @property
    def k_neg(self) -> float:
        """k_neg subtracted from K_crit [N/m]: 0 with a calibrated limit (it includes the
        measured negative stiffness per actuator), else the settings' value."""
        lim = getattr(self, 'limit', None)
        if lim is not None and lim.calibrated:
            return 0.0
        return self.settings.magnet_negative_stiffness_n_per_m

    def _set_limit(self, lim: StabilityLimit) -> None:
        self.limit = lim
        try:
            self.k_crit_true = k_crit_with_negative_stiffness(lim.k_crit, self.k_neg)
            self.no_stable_gain = ''
        except NoStableGain as exc:  # statically unstable: no gain is safe, K_PPF 0
            self.k_crit_true = lim.k_crit - self.k_neg
            self.no_stable_gain = str(exc)
        self.k_target = self.settings.margin * max(self.k_crit_true, 0.0)
        tuning = getattr(self, 'tuning', None)
        if tuning is not None:  # until the new limit's tuning comes: never above the last
            self.k_target = min(self.k_target, tuning.k_ppf)

    def apply_tuning(self, tuning, event: str = '') -> float:
        """Use a PPF tuning (strip_model.tuning.Tuning: filter, damping, gain) computed for
        the limit in use: its gain becomes the target, never above margin (K_crit -
        k_neg); a lower target applies at once, a higher one ramps.  A tuning for another
        tension, bound or method than the one in force is ignored (stale)."""
        bound = self.settings.margin * max(self.k_crit_true, 0.0)
        if (abs(tuning.tension_n - self.limit.tension_n) > 1e-6
                or tuning.method != self.settings.tuning
                or abs(tuning.k_crit * tuning.margin - bound) > 1e-6 * max(bound, 1.0)):
            return self.k_applied
        self.tuning = tuning
        self._tuned_params = self.params
        self.k_target = min(bound, tuning.k_ppf)
        if self.k_target < self.k_applied:
            self.k_applied = self.k_target
        self.k_applied = self._cap(self.k_applied)
        if event:
            self.event = event
        return self.k_applied

    def _cap(self, k: float) -> float:
        if self.carriage_hold_until_s is not None:
            return 0.0  # the carriages are moving: no PPF until they arrived
        return k if self.cap is None else min(k, self.cap)

    def apply_limit(self, lim: StabilityLimit, event: str = '') -> float:
        """Use a computed limit: a lower target applies at once, a higher one ramps."""
        if lim.params != self.params or lim.calibrated != (self.limits.calibration is not None):
            return self.k_applied  # computed for a coil (or calibration) no longer in use
        if lim.tension_n > self._safe_tension_n + 1e-9:
            return self.k_applied  # a rise overtaken by a later fall
        self._set_limit(lim)
        if self.k_target < self.k_applied:
            self.k_applied = self.k_target
        self.k_applied = self._cap(self.k_applied)
        if event:
            self.event = event
        return self.k_applied

    # --- tension ------------------------------------------------------------------------
    def validate_tension(self, tension_n) -> float:
        s = self.settings
        try:
            value = float(tension_n)
        except (TypeError, ValueError):
            raise ValueError(f'tension {tension_n!r} is not a number') from None
        if not math.isfinite(value) or not s.tension_min_n <= value <= s.tension_max_n:
            raise ValueError(f'tension {tension_n!r} N rejected: outside the configured range '
                             f'[{s.tension_min_n:.1f}, {s.tension_max_n:.1f}] N')
        return value

    def observe(self, tension_n, t_s: float) -> tuple[str, float]:
        """Record a tension reading [N] at time t [s]; returns (action, tension for K_crit).

        action: 'reject' (invalid; see :meth:`reject`), 'hold', 'fall' (lower the gain at
        once: the reading's grid tension is below the one in use) or 'rise' (see
        :meth:`tick`).  A reading stays in force until the next one (a latched, on-change
        topic: a PLC or an OPC UA write publishes a tension once), so a rise needs no
        further reading: :meth:`tick` completes it when the hold has elapsed.  Changes no
        gain: the caller computes the limit and calls :meth:`apply_limit`.
        """
        try:
            value = self.validate_tension(tension_n)
        except ValueError:
            return 'reject', math.nan
        t_s = float(t_s)
        if self._window and t_s < self._window[-1][0]:
            self._window.clear()  # time jumped back
        self._window.append((t_s, value))
        self.tension_n = value
        used = self.limit.tension_n
        if self.limits.grid(value) < min(used, self._safe_tension_n) - 1e-9:
            self._safe_tension_n = self.limits.grid(value)
            self._rising_to_n = -math.inf
            self._prune(t_s)
            return 'fall', value
        return self.tick(t_s)

    def _prune(self, t_s: float) -> None:
        """Keep the readings in force during [t - rise_hold_s, t]: the newest one at or
        before t - hold (it was still in force then) and every later one."""
        start = t_s - self.settings.rise_hold_s
        while len(self._window) > 1 and self._window[1][0] <= start + 1e-9:
            self._window.popleft()

    def tick(self, t_s: float) -> tuple[str, float]:
        """Decide a rise on time alone: ('rise', T) once the tension in force has stayed
        ``rise_deadband_n`` above the one in use for the whole last ``rise_hold_s``
        (then T is the lowest reading in force during that time), else ('hold', last).

        Call it periodically (the node's timer) with the present time t [s]; a rise is
        returned once per new tension (again only when a still higher one is held)."""
        t_s = float(t_s)
        if not self._window:
            return 'hold', self.tension_n
        if t_s < self._window[-1][0]:
            self._window.clear()  # time jumped back: the hold starts again
            return 'hold', self.tension_n
        self._prune(t_s)
        hold = self.settings.rise_hold_s
        covered = self._window[0][0] <= t_s - hold + 1e-9
        lowest = min(v for _, v in self._window)
        if self.ceiling_n is not None:
            lowest = min(lowest, self.ceiling_n)
        used = max(self.limit.tension_n, self._rising_to_n)
        if covered and lowest >= self.limit.tension_n + self.settings.rise_deadband_n and \
                self.limits.grid(lowest) > used + 1e-9:
            self._safe_tension_n = self.limits.grid(lowest)
            self._rising_to_n = self._safe_tension_n
            return 'rise', lowest
        return 'hold', self.tension_n

    def set_ceiling(self, tension_n: float | None, reason: str = '') -> tuple[str, float]:
        """Bound the tension the gain may be scheduled for (the tension cross-check), or
        clear the bound (None).  A rise goes at most to the bound; a bound below the
        tension in use returns ('fall', bound): lower the gain as for a falling reading
        (:meth:`fall_at_once`, then the exact limit).  Else ('hold', nan)."""
        if tension_n is None:
            self.ceiling_n, self.ceiling_reason = None, ''
            return 'hold', math.nan
        value = check_number('ceiling tension', tension_n, 0.0, 1e7, unit='N')
        self.ceiling_n, self.ceiling_reason = value, reason
        grid = self.limits.grid(max(value, self.settings.tension_min_n))
        if grid < min(self.limit.tension_n, self._safe_tension_n) - 1e-9:
            self._safe_tension_n = grid
            self._rising_to_n = -math.inf
            return 'fall', max(value, self.settings.tension_min_n)
        return 'hold', math.nan

    def hold_rises(self, reason: str = '') -> None:
        """No rise above the tension in use until the bound changes (a pending check)."""
        self.set_ceiling(self.limit.tension_n, reason)

    def reject(self, tension_n) -> str:
        """Count a rejected reading and return the reason; the gain stays.

        A finite reading below the range lowers the gain to the one of tension_min_n
        (an invalid reading never raises the gain).
        """
        self.rejected += 1
        try:
            self.validate_tension(tension_n)
            return ''
        except ValueError as exc:
            reason = str(exc)
        try:
            value = float(tension_n)
        except (TypeError, ValueError):
            value = math.nan
        if math.isfinite(value) and value < self.settings.tension_min_n:
            floor = self.limits.limit(self.params, self.settings.tension_min_n)
            if floor.tension_n < self.limit.tension_n:
                self._safe_tension_n = floor.tension_n
                self._rising_to_n = -math.inf
                self.apply_limit(floor, 'tension below range: gain of the lowest tension')
                return (f'{reason}; below the range: K_PPF lowered to {self.k_applied:.1f} '
                        'N/m, the gain of the lowest configured tension')
        return f'{reason}; keeping K_PPF = {self.k_applied:.1f} N/m'

    def fall_at_once(self, tension_n: float) -> float:
        """Lower the gain at once from the cache (a limit at a grid tension <= T)."""
        lim = self.limits.conservative(self.params, tension_n)
        if lim is not None and lim.tension_n < self.limit.tension_n:
            self.apply_limit(lim, f'tension fell to {tension_n:.1f} N (cached limit)')
        return self.k_applied

    def update_tension(self, tension_n, t_s: float) -> str:
        """observe() and apply synchronously (computing K_crit: ~50 ms uncached)."""
        kind, tension = self.observe(tension_n, t_s)
        if kind == 'reject':
            self.reject(tension_n)
        elif kind in ('fall', 'rise'):
            self.apply_limit(self.limits.limit(self.params, tension),
                             f'tension {kind} to {tension:.1f} N')
        return kind

    def update_time(self, t_s: float) -> str:
        """tick() and apply synchronously: completes a rise whose hold has elapsed (and
        releases a carriage hold that is over)."""
        self.release_carriage_hold(t_s)
        kind, tension = self.tick(t_s)
        if kind == 'rise':
            self.apply_limit(self.limits.limit(self.params, tension),
                             f'tension rise to {tension:.1f} N')
        return kind

    # --- coil, time, cap ----------------------------------------------------------------
    def coil_params(self, width_m, thickness_m) -> StripParameters:
        """Validated geometry of a new coil (raises ValueError with the reason).  With
        ``carriages`` the magnets follow the width (strip_model.carriages): the offsets
        of the new coil, or ValueError when a carriage cannot reach its place."""
        width = SCHEDULER_SCHEMA.check('width_m', width_m, 'coil width_m')
        thick = SCHEDULER_SCHEMA.check('thickness_m', thickness_m, 'coil thickness_m')
        if self.carriages is None:
            return self.params.with_(width_m=width, thickness_m=thick)
        return self.params.with_(width_m=width, thickness_m=thick,
                                 actuator_offsets_m=self.carriages.offsets(width))

    def start_carriage_move(self, params: StripParameters, t_s: float) -> float:
        """The carriages start moving to the new coil's offsets at time t [s]: the gain
        goes to zero at once and stays there until they arrived (``speed_m_s``) and the
        new coil's limit (and tuning) are in force (:meth:`update_time` releases it, then
        the gain rises by the ramp).  Returns the time of arrival [s]."""
        from .carriages import CarriageMove
        if self.carriages is None:
            raise ValueError('no carriages configured')
        move = CarriageMove(self.params.actuator_offsets_m, params.actuator_offsets_m,
                            self.carriages.speed_m_s, t_s)
        self.carriage_hold_until_s = float(t_s) + move.duration_s
        self.k_applied = 0.0
        places = ', '.join(f'{x:+.3f}' for x in params.actuator_offsets_m)
        self.event = (f'carriages moving to {places} m, {move.duration_s:.1f} s: PPF off '
                      'until they arrive')
        return self.carriage_hold_until_s

    def release_carriage_hold(self, t_s: float) -> bool:
        """Release the hold once the carriages arrived and the limit in force is the
        present coil's (and its tuning, if one was applied before); True when released."""
        until = self.carriage_hold_until_s
        if until is None or float(t_s) < until - 1e-9 or self.limit.params != self.params:
            return False
        if self.tuning is not None and abs(self.tuning.tension_n - self.limit.tension_n) > 1e-6:
            return False
        tuned_for = getattr(self, '_tuned_params', None)
        if self.tuning is not None and tuned_for != self.params:
            return False
        self.carriage_hold_until_s = None
        self.event = 'carriages arrived, new coil limit in force: PPF rises again'
        return True

    def set_params(self, params: StripParameters, lim: StabilityLimit | None = None) -> float:
        """Switch to a new coil geometry and reschedule at the tension in use."""
        self.params = params
        lim = lim or self.limits.limit(params, self.limit.tension_n)
        return self.apply_limit(lim, f'coil {params.width_m:g} m x '
                                     f'{params.thickness_m * 1e3:g} mm')

    def set_calibration(self, calibration, lim: StabilityLimit | None = None) -> float:
        """Use a commissioning calibration (None: the nominal model) and reschedule at the
        tension in use: a lower limit applies at once, a higher one ramps."""
        self.limits.set_calibration(calibration)
        lim = lim or self.limits.limit(self.params, self.limit.tension_n)
        return self.apply_limit(lim, 'model calibration loaded' if calibration is not None
                                else 'model calibration removed: nominal model')

    def advance(self, dt: float) -> float:
        """Ramp a rising gain by at most rise_rate * dt [s]; returns K applied [N/m]."""
        dt = check_number('dt', dt, 0.0, 1e6, unit='s')
        if self.k_applied < self.k_target:
            self.k_applied = min(self.k_target,
                                 self.k_applied + self.settings.rise_rate_n_per_m_s * dt)
        elif self.k_applied > self.k_target:
            self.k_applied = self.k_target
        self.k_applied = self._cap(self.k_applied)
        return self.k_applied

    def set_cap(self, cap: float | None) -> float:
        """Bound the applied gain (guard trip) or clear the bound (None)."""
        self.cap = None if cap is None else check_number('cap', cap, 0.0, 1e7, unit='N/m')
        self.k_applied = self._cap(self.k_applied)
        return self.k_applied

    def set_settings(self, settings: ScheduleSettings) -> float:
        """New rules (margin, k_neg, rates, tuning method...): a lower target applies at
        once; a tuning of another method than the new one is dropped (the paper's
        gain-only schedule needs none, a broadband one is computed anew)."""
        if self.tuning is not None and self.tuning.method != settings.tuning:
            self.tuning = None
        self.settings = settings
        return self.apply_limit(self.limit)

    def decision(self) -> Decision:
        lim = self.limit
        return Decision(tension_n=self.tension_n, tension_used_n=lim.tension_n, g=lim.g,
                        k_crit=lim.k_crit, k_crit_true=self.k_crit_true,
                        k_neg=self.k_neg,
                        margin=self.settings.margin, k_target=self.k_target,
                        k_applied=self.k_applied, cap=self.cap, compute_s=lim.compute_s,
                        width_m=self.params.width_m, thickness_m=self.params.thickness_m,
                        event=self.event,
                        tuning=None if self.tuning is None else self.tuning.method,
                        filter_frequency_hz=None if self.tuning is None
                        else self.tuning.filter_frequency_hz,
                        filter_damping=None if self.tuning is None
                        else self.tuning.filter_damping,
                        predicted_broadband_db=None if self.tuning is None
                        else self.tuning.predicted_broadband_db)
