"""Instability guard of the PPF loop (paper section 5.2): latches a trip when the window
peak of some channel's low-passed displacement grows exponentially (the PPF loop goes
unstable at DC, eqs. 49-50) or when a displacement exceeds an absolute excursion limit.
ROS-free; time comes in as the samples' stamps.  The gain scheduler caps K_PPF on a trip.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from .scheduler_schema import SCHEDULER_SCHEMA

SUSTAINED_GROWTH = 0.25
"""The last window's growth (log of its peak ratio) must be at least this fraction of
the largest in the span.  A step, such as a 1 mm crossbow appearing under the tone
rejection, comes from the noise level (window peaks of 0.2-1 um): its onset window
grows x100-400, the next x1.2-2, 0.03-0.13 of it; an exponential divergence keeps its
rate, 0.40-1.0 (also when it oscillates through the integral loop at about 1.4 Hz), at
1.02-1.3 K_crit and in the electromagnet plant (docs/scheduler.md, Instability guard)."""


@dataclass(frozen=True)
class GuardSettings:
    """Instability guard thresholds (SI units).

    ``window_s``: interval [s] at which the drift is checked; ``smoothing_s``: time
    constant [s] of the two-pole low-pass that removes the vibration from w (1.6 Hz: the
    5 Hz eccentricity and the strip modes, 7 Hz and up, are attenuated 10-30 times);
    ``growth_windows``: consecutive growing windows needed; ``min_window_growth``: each
    window's peak of |low-passed w| at least this factor above the previous one's;
    ``growth_factor``: total growth over those windows; ``floor_m``: a drift below this
    never trips (noise, crossbow residue); ``excursion_limit_m``: |w| beyond it trips at
    once (the magnets are ``nominal_gap`` = 15 mm away); ``trip_gain_fraction``: K_PPF
    after a trip, as a fraction of the gain at the trip.
    """

    window_s: float = 0.2
    smoothing_s: float = 0.1
    growth_windows: int = 4
    min_window_growth: float = 1.1
    growth_factor: float = 1.6
    floor_m: float = 0.5e-3
    excursion_limit_m: float = 6e-3
    trip_gain_fraction: float = 0.25

    def __post_init__(self) -> None:
        for name in ('window_s', 'smoothing_s', 'growth_windows', 'min_window_growth',
                     'growth_factor', 'floor_m', 'excursion_limit_m', 'trip_gain_fraction'):
            SCHEDULER_SCHEMA.check_field(name, getattr(self, name))


@dataclass
class GuardTrip:
    reason: str
    channel: int  # 1-based
    time_s: float
    level_m: float  # the window peak (signed) or displacement that tripped [m]


@dataclass
class InstabilityGuard:
    """Latches a trip on an exponential drift of a channel or a large excursion.

    Why a drift: the PPF loop on the collocated (negative-imaginary) strip loses
    stability at DC, det(I - g K) = 0 (eqs. 49-50): beyond K_crit a real pole enters the
    right half plane and the strip creeps towards a magnet without oscillating, and the
    integral loop's limit is close to it (section 3.4, Fig. 13: the roots cross near the
    origin).  Vibration (eccentricity, air-knife noise, resonances) is filtered out; its
    envelope fluctuates too much to be a trustworthy sign of instability.

    ``update(w, t)`` takes one sample of the displacements w [m] (NaN = missing) at time
    t [s].  It low-passes w (two first-order stages of ``smoothing_s``) and, every
    ``window_s``, takes the peak of |filtered displacement| per channel (a drift, or a
    slow oscillation of the integral loop); it trips when, over the last
    ``growth_windows`` intervals, that peak grew in each interval by at least
    ``min_window_growth``, by ``growth_factor`` in total,
    without slowing down (last ratio >= first ratio^0.8, last ratio >= the largest
    ratio^SUSTAINED_GROWTH and last step >= 1.2 x first step: an exponential keeps its
    rate and its steps grow, a ramp such as a crossbow appearing keeps its steps, and a
    step response slows, also when its first windows were still at the noise level), and
    its size exceeds ``floor_m``.  Independently, any |w| above ``excursion_limit_m``
    trips at once.
    """

    settings: GuardSettings = field(default_factory=GuardSettings)
    n_channels: int = 5
    trip: GuardTrip | None = None

    def __post_init__(self) -> None:
        self.restart()

    def restart(self) -> None:
        """Forget the windows (time jumped); a latched trip stays."""
        self._window_start = None
        self._last_t = None
        self._stage1 = None
        self._stage2 = None
        self._peak = np.zeros(self.n_channels)
        self._signs = deque(maxlen=1)
        self._peaks = deque(maxlen=self.settings.growth_windows + 1)

    def reset(self) -> None:
        """Clear a latched trip (operator action) and the windows."""
        self.trip = None
        self.restart()

    @property
    def tripped(self) -> bool:
        return self.trip is not None

    def update(self, w_m, t_s: float) -> GuardTrip | None:
        """Feed one sample; returns the trip when this sample latches one."""
        w = np.asarray(w_m, dtype=float)
        if self._last_t is not None and t_s < self._last_t:
            self.restart()
        self._last_t = t_s
        if self._window_start is None:
            self._window_start = t_s
        if self.trip is not None:
            return None
        valid = np.isfinite(w)
        s = self.settings
        size = np.where(valid, np.abs(w), 0.0)
        if np.any(size > s.excursion_limit_m):
            ch = int(np.argmax(size))
            return self._latch(f'channel {ch + 1}: displacement {w[ch] * 1e3:+.2f} mm beyond '
                               f'the {s.excursion_limit_m * 1e3:g} mm excursion limit',
                               ch, t_s, w[ch])
        if self._stage1 is None:
            self._stage1 = np.where(valid, w, 0.0)
            self._stage2 = self._stage1.copy()
            self._filter_t = t_s
        else:
            a = 1.0 - math.exp(-max(t_s - self._filter_t, 0.0) / s.smoothing_s)
            self._filter_t = t_s
            self._stage1 += np.where(valid, a * (w - self._stage1), 0.0)
            self._stage2 += a * (self._stage1 - self._stage2)
        np.maximum(self._peak, np.abs(self._stage2), out=self._peak)
        if t_s - self._window_start >= s.window_s:
            self._peaks.append(self._peak.copy())
            self._signs.append(np.sign(self._stage2))
            self._peak[:] = 0.0
            self._window_start = t_s
            return self._check_drift(t_s)
        return None

    def _check_drift(self, t_s: float) -> GuardTrip | None:
        s = self.settings
        if len(self._peaks) <= s.growth_windows:
            return None
        size = np.array(self._peaks)  # (n+1, channels): window peaks of |low-passed w|
        signed = size * self._signs[-1]  # for the message
        with np.errstate(divide='ignore', invalid='ignore'):
            ratios = size[1:] / size[:-1]
            total = size[-1] / size[0]
            growth = np.log(ratios)
            steady = (growth[-1] >= 0.8 * growth[0]) & \
                (growth[-1] >= SUSTAINED_GROWTH * growth.max(axis=0))
        steps = np.diff(size, axis=0)
        accelerating = steps[-1] >= 1.2 * steps[0]  # a ramp's steps stay equal
        hit = np.all(ratios >= s.min_window_growth, axis=0) & \
            (total >= s.growth_factor) & steady & accelerating & (size[-1] >= s.floor_m)
        hit &= np.all(np.isfinite(size), axis=0)
        if not np.any(hit):
            return None
        ch = int(np.argmax(np.where(hit, size[-1], -1.0)))
        span = s.growth_windows * s.window_s
        rate = math.log(total[ch]) / span
        return self._latch(f'channel {ch + 1}: low-frequency displacement grew '
                           f'x{total[ch]:.1f} in {span:g} s (growth rate {rate:.2f} 1/s) to '
                           f'{size[-1, ch] * 1e3:.2f} mm (now {signed[-1, ch] * 1e3:+.2f} mm, '
                           f'drifting towards a magnet): loop unstable', ch, t_s, signed[-1, ch])

    def _latch(self, reason, ch, t_s, level) -> GuardTrip:
        self.trip = GuardTrip(reason=reason, channel=ch + 1, time_s=float(t_s),
                              level_m=float(level))
        return self.trip

    def update_block(self, w_m, t_s) -> GuardTrip | None:
        """Feed a block of samples (rows of w [m] at increasing times t [s]) at once: the
        same result as :meth:`update` sample by sample (the two low-pass stages as
        filters over the block), much cheaper.  Returns the trip a sample latches."""
        w = np.asarray(w_m, dtype=float)
        t = np.asarray(t_s, dtype=float)
        n = len(t)
        if n == 0:
            return None
        if self.trip is not None:
            if self._last_t is not None and t[0] < self._last_t:
                self.restart()
            self._last_t = float(t[-1])
            if self._window_start is None:
                self._window_start = float(t[0])
            return None
        if (self._stage1 is None or n < 3 or not np.isfinite(w).all()
                or (self._last_t is not None and t[0] < self._last_t)
                or np.any(np.diff(t) <= 0)):
            for i in range(n):
                trip = self.update(w[i], t[i])
                if trip is not None:
                    for j in range(i + 1, n):
                        self.update(w[j], t[j])
                    return trip
            return None
        from scipy.signal import lfilter
        s = self.settings
        over = np.flatnonzero(np.any(np.abs(w) > s.excursion_limit_m, axis=1))
        end = int(over[0]) if over.size else n  # samples before an excursion filter on
        trip = None
        if end:
            a = 1.0 - np.exp(-np.maximum(np.diff(np.r_[self._filter_t, t[:end]]), 0.0)
                             / s.smoothing_s)
            if np.ptp(a) <= 1e-9 * a[0]:
                a0 = float(a[0])
                den = [1.0, -(1.0 - a0)]
                st1, _ = lfilter([a0], den, w[:end], axis=0, zi=((1.0 - a0) * self._stage1)[None])
                st2, _ = lfilter([a0], den, st1, axis=0, zi=((1.0 - a0) * self._stage2)[None])
            else:  # uneven intervals: the recursion itself
                st1 = np.empty((end, w.shape[1]))
                st2 = np.empty((end, w.shape[1]))
                p1, p2 = self._stage1.copy(), self._stage2.copy()
                for i in range(end):
                    p1 = p1 + a[i] * (w[i] - p1)
                    p2 = p2 + a[i] * (p1 - p2)
                    st1[i], st2[i] = p1, p2
            mag = np.abs(st2)
            start = 0
            while start < end:
                due = np.flatnonzero(t[start:end] - self._window_start >= s.window_s)
                stop = start + int(due[0]) + 1 if due.size else end
                np.maximum(self._peak, mag[start:stop].max(axis=0), out=self._peak)
                if not due.size:
                    break
                i = stop - 1
                self._peaks.append(self._peak.copy())
                self._signs.append(np.sign(st2[i]))
                self._peak[:] = 0.0
                self._window_start = float(t[i])
                self._last_t = self._filter_t = float(t[i])
                self._stage1, self._stage2 = st1[i].copy(), st2[i].copy()
                trip = self._check_drift(float(t[i]))
                if trip is not None:
                    self._last_t = float(t[-1])
                    return trip
                start = stop
            self._stage1, self._stage2 = st1[end - 1].copy(), st2[end - 1].copy()
            self._filter_t = self._last_t = float(t[end - 1])
        if end < n:
            trip = self.update(w[end], t[end])
            self._last_t = float(t[-1])
        return trip
