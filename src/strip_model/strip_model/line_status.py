"""Line status for plant HMIs, computed from low-rate inputs (ROS-free).

The controllers hand over their gap and force samples in blocks (the trend block: 100
samples per channel every 100 ms of line time, see :class:`TrendBuffer`); from these the
status keeps a sliding window per channel and computes

* per channel: vibration RMS and peak of the gap about its window mean [m], the gap
  mean [m], the force use (peak |force| in the window in % of the force limit);
* the strip's bow: the deviation of the five mean positions from the straight line
  through the two edge positions [m] (the crossbow that the flatness loop removes);
* the outcome an operator reads: vibration now (RMS over the channels) against the last
  reference measured with vibration control off, in dB (20 log10 ratio) and in % of
  vibration removed.

Everything takes time as numbers (seconds of line time); nothing here reads a clock.
Health per channel follows NAMUR NE 107 (see :mod:`strip_model.diagnostics`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


class TrendBuffer:
    """Collects one channel's samples into fixed-size blocks without allocating.

    ``add`` is O(1) (two array writes), so the 1 kHz control path can call it; ``full``
    says when ``block_samples`` have been collected; ``take`` returns copies of the
    block (start time [s], gaps [m], forces [N]) and starts the next one.
    """

    def __init__(self, block_samples: int = 100):
        if block_samples < 1:
            raise ValueError(f'block_samples must be >= 1, got {block_samples}')
        self.block_samples = int(block_samples)
        self._gap = np.empty(self.block_samples)
        self._force = np.empty(self.block_samples)
        self._n = 0
        self.start_s = math.nan

    def add(self, t_s: float, gap_m: float, force_n: float) -> bool:
        """Add one sample; True when the block is full (call ``take``)."""
        if self._n == 0:
            self.start_s = t_s
        self._gap[self._n] = gap_m
        self._force[self._n] = force_n
        self._n += 1
        return self._n >= self.block_samples

    @property
    def count(self) -> int:
        return self._n

    def full(self) -> bool:
        return self._n >= self.block_samples

    def take(self) -> tuple[float, np.ndarray, np.ndarray]:
        """(start_s, gaps, forces) of the samples collected so far; empties the buffer."""
        out = (self.start_s, self._gap[:self._n].copy(), self._force[:self._n].copy())
        self._n = 0
        self.start_s = math.nan
        return out

    def clear(self) -> None:
        """Drop a partial block (e.g. after a time jump back)."""
        self._n = 0
        self.start_s = math.nan


class ChannelWindow:
    """Sliding window of one channel's gaps [m] and forces [N] (a ring of samples)."""

    def __init__(self, window_samples: int):
        if window_samples < 2:
            raise ValueError(f'window_samples must be >= 2, got {window_samples}')
        self.size = int(window_samples)
        self._gap = np.full(self.size, np.nan)
        self._force = np.full(self.size, np.nan)
        self._next = 0
        self.count = 0
        self.last_sample_s = math.nan
        self.last_block: tuple[float, np.ndarray] | None = None

    def extend(self, start_s: float, sample_period_s: float, gaps, forces) -> None:
        """Append a block of samples taken every sample_period_s from start_s [s]."""
        gaps = np.asarray(gaps, dtype=float)
        forces = np.asarray(forces, dtype=float)
        if gaps.shape != forces.shape or gaps.ndim != 1:
            raise ValueError(f'gaps and forces must be 1-D arrays of one length, got '
                             f'{gaps.shape} and {forces.shape}')
        if gaps.size == 0:
            return
        if not math.isnan(self.last_sample_s) and start_s <= self.last_sample_s:
            self.clear()  # time went back (replay, reset): start a new window
        self.last_block = (start_s, gaps.copy())
        n = min(gaps.size, self.size)
        gaps, forces = gaps[-n:], forces[-n:]
        idx = (self._next + np.arange(n)) % self.size
        self._gap[idx] = gaps
        self._force[idx] = forces
        self._next = int((self._next + n) % self.size)
        self.count = min(self.size, self.count + n)
        self.last_sample_s = start_s + (gaps.size - 1) * sample_period_s

    def clear(self) -> None:
        self._gap[:] = np.nan
        self._force[:] = np.nan
        self._next = 0
        self.count = 0
        self.last_sample_s = math.nan

    def figures(self, force_limit_n: float) -> 'ChannelFigures':
        """Vibration RMS/peak about the window mean, gap mean, force use [%]."""
        if self.count == 0:
            return ChannelFigures()
        g = self._gap[~np.isnan(self._gap)]
        f = self._force[~np.isnan(self._force)]
        use = (100.0 * float(np.max(np.abs(f))) / force_limit_n
               if force_limit_n > 0 and f.size else math.nan)
        if g.size == 0:  # every gap in the window rejected (a failed sensor)
            return ChannelFigures(force_use_pct=use)
        mean = float(np.mean(g))
        dev = g - mean
        return ChannelFigures(vibration_rms_m=float(np.sqrt(np.mean(dev * dev))),
                              vibration_peak_m=float(np.max(np.abs(dev))),
                              gap_mean_m=mean, force_use_pct=use, samples=int(g.size))


@dataclass(frozen=True)
class ChannelFigures:
    """What the HMI shows of one channel over the window (NaN when there is no data)."""

    vibration_rms_m: float = math.nan
    vibration_peak_m: float = math.nan
    gap_mean_m: float = math.nan
    force_use_pct: float = math.nan
    samples: int = 0


def bow_deviation(offsets_m, positions_m) -> np.ndarray:
    """Deviation [m] of each position from the chord through the two outer positions.

    offsets_m: actuator positions across the width [m]; positions_m: strip displacement
    at each (nominal gap - gap mean) [m].  The chord is how a crossbow is read: a tilted
    or shifted flat strip has no bow, a 1 mm crossbow deviates 1 mm at the centre.  NaN
    positions are skipped (the chord then runs through the outermost good ones) and come
    back NaN; fewer than three good positions give all NaN.
    """
    x = np.asarray(offsets_m, dtype=float)
    z = np.asarray(positions_m, dtype=float)
    if x.shape != z.shape:
        raise ValueError(f'{x.size} offsets for {z.size} positions')
    order = np.argsort(x)
    good = [i for i in order if np.isfinite(z[i])]
    out = np.full(z.shape, np.nan)
    if len(good) < 3:
        return out
    a, b = good[0], good[-1]
    chord = z[a] + (z[b] - z[a]) * (x[good] - x[a]) / (x[b] - x[a])
    out[good] = z[good] - chord
    return out


def signed_extreme(values) -> float:
    """The entry of largest magnitude, with its sign (NaN if none is finite)."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    return float(v[np.argmax(np.abs(v))]) if v.size else math.nan


def outcome(rms_now_m: float, reference_rms_m: float) -> tuple[float, float]:
    """(dB, % removed) of vibration now against a control-off reference.

    dB = 20 log10(now / reference): negative when control reduces vibration;
    % removed = 100 (1 - now / reference).  NaN when either is missing or zero.
    """
    if not (math.isfinite(rms_now_m) and math.isfinite(reference_rms_m)) \
            or reference_rms_m <= 0 or rms_now_m <= 0:
        return math.nan, math.nan
    ratio = rms_now_m / reference_rms_m
    return 20.0 * math.log10(ratio), 100.0 * (1.0 - ratio)


@dataclass
class LineStatusSettings:
    """Settings of the line status (units in the names)."""

    channels: tuple = (1, 2, 3, 4, 5)
    actuator_offsets_m: tuple = (-0.5, -0.25, 0.0, 0.25, 0.5)
    window_s: float = 1.0
    sample_period_s: float = 0.001
    nominal_gap_m: float = 0.015
    force_limit_n: float = 180.0
    stale_after_s: float = 0.5

    def __post_init__(self):
        if len(self.actuator_offsets_m) != len(self.channels):
            raise ValueError(f'{len(self.actuator_offsets_m)} actuator offsets for '
                             f'{len(self.channels)} channels')
        for name in ('window_s', 'sample_period_s', 'nominal_gap_m', 'force_limit_n',
                     'stale_after_s'):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f'{name} must be a positive number, got {v!r}')
        if self.window_s < 2 * self.sample_period_s:
            raise ValueError(f'window_s {self.window_s:g} s must hold at least two samples '
                             f'of {self.sample_period_s:g} s')


@dataclass
class ChannelInfo:
    """What the controller's diagnostics said of a channel (state, level, reason)."""

    state: str = 'no data'
    level: int = 3  # diagnostic_msgs STALE until the first report
    message: str = 'no report from the controller yet'
    vibration_control: bool | None = None  # the operator's mode of this channel
    flatness_control: bool | None = None


@dataclass
class LineInputs:
    """Latest low-rate line values (NaN until known)."""

    tension_n: float = math.nan
    width_m: float = math.nan
    thickness_m: float = math.nan
    line_speed_m_s: float = math.nan
    k_ppf_n_per_m: float = math.nan
    k_crit_n_per_m: float = math.nan
    margin: float = math.nan
    vibration_control: bool | None = None
    flatness_control: bool | None = None
    updated_s: dict = field(default_factory=dict)


def control_mode(vibration: bool | None, flatness: bool | None) -> str:
    """'vibration+flatness' | 'vibration' | 'flatness' | 'off' | 'unknown'."""
    if vibration is None or flatness is None:
        return 'unknown'
    if vibration and flatness:
        return 'vibration+flatness'
    return 'vibration' if vibration else ('flatness' if flatness else 'off')


class LineStatus:
    """The line status: feed it blocks and line values, ask for a :class:`Snapshot`."""

    def __init__(self, settings: LineStatusSettings | None = None):
        self.settings = s = settings or LineStatusSettings()
        n = max(2, int(round(s.window_s / s.sample_period_s)))
        self.windows = {c: ChannelWindow(n) for c in s.channels}
        self.channel_info = {c: ChannelInfo() for c in s.channels}
        self.block_wall_s = {c: math.nan for c in s.channels}
        self.inputs = LineInputs()
        self.reference_rms_m = math.nan
        self.reference_at_s = math.nan
        self._mode_since_s = math.nan
        self.line_time_s = math.nan

    # --- inputs -------------------------------------------------------------------------
    def add_block(self, channel: int, start_s: float, gaps, forces, received_s: float) -> None:
        """A trend block of one channel: line-time start [s], gaps [m], forces [N];
        received_s is the receiver's clock [s] used for staleness."""
        if channel not in self.windows:
            raise ValueError(f'channel {channel} is not on this line '
                             f'{list(self.windows)}')
        w = self.windows[channel]
        w.extend(start_s, self.settings.sample_period_s, gaps, forces)
        self.block_wall_s[channel] = received_s
        end = w.last_sample_s
        if not math.isnan(end) and (math.isnan(self.line_time_s) or end > self.line_time_s
                                    or end < self.line_time_s - 1.0):
            self.line_time_s = end
        self._update_reference()

    def set_channel_info(self, channel: int, state: str, level: int, message: str,
                         vibration: bool | None = None, flatness: bool | None = None,
                         at_s: float = math.nan) -> None:
        """A controller's report of one channel; its control mode (when given) also
        sets the line's: a control is on when it is on in any channel."""
        if channel not in self.channel_info:
            return
        self.channel_info[channel] = ChannelInfo(state, int(level), message, vibration,
                                                 flatness)
        for name in ('vibration_control', 'flatness_control'):
            known = [getattr(i, name) for i in self.channel_info.values()
                     if getattr(i, name) is not None]
            if known:
                self.set_value(name, any(known), at_s)

    def set_value(self, name: str, value, at_s: float) -> None:
        """Set one LineInputs field (tension_n, k_ppf_n_per_m, vibration_control, ...)."""
        if not hasattr(self.inputs, name) or name == 'updated_s':
            raise ValueError(f'unknown line value {name!r}')
        if name in ('vibration_control', 'flatness_control'):
            value = None if value is None else bool(value)
            if name == 'vibration_control' and value != self.inputs.vibration_control:
                self._mode_since_s = self.line_time_s
        else:
            value = float(value)
        setattr(self.inputs, name, value)
        self.inputs.updated_s[name] = at_s

    def _overall_rms(self, figures) -> float:
        vals = [f.vibration_rms_m for f in figures if math.isfinite(f.vibration_rms_m)]
        return float(np.sqrt(np.mean(np.square(vals)))) if vals else math.nan

    def _update_reference(self) -> None:
        """While vibration control is off and a whole window lies after the switch, the
        window's RMS is the reference for the outcome figure."""
        if self.inputs.vibration_control is not False:
            return
        since = self._mode_since_s
        if not math.isnan(since) and self.line_time_s - since < self.settings.window_s:
            return
        if any(w.count < w.size for w in self.windows.values()):
            return
        rms = self._overall_rms([w.figures(self.settings.force_limit_n)
                                 for w in self.windows.values()])
        if math.isfinite(rms):
            self.reference_rms_m = rms
            self.reference_at_s = self.line_time_s

    # --- output -------------------------------------------------------------------------
    def snapshot(self, now_s: float) -> 'Snapshot':
        """The status at receiver time now_s [s] (staleness judged against it)."""
        s = self.settings
        chans = []
        for c in s.channels:
            fig = self.windows[c].figures(s.force_limit_n)
            info = self.channel_info[c]
            age = now_s - self.block_wall_s[c]
            stale = not (age <= s.stale_after_s)
            chans.append(ChannelSnapshot(channel=c, figures=fig, state=info.state,
                                         level=info.level, message=info.message,
                                         stale=stale,
                                         position_m=s.nominal_gap_m - fig.gap_mean_m,
                                         mode=control_mode(info.vibration_control,
                                                           info.flatness_control)))
        bow = bow_deviation(s.actuator_offsets_m, [ch.position_m for ch in chans])
        rms = self._overall_rms([ch.figures for ch in chans if not ch.stale])
        db, pct = (outcome(rms, self.reference_rms_m)
                   if self.inputs.vibration_control else (math.nan, math.nan))
        return Snapshot(line_time_s=self.line_time_s, channels=chans,
                        bow_m=signed_extreme(bow), bow_deviation_m=bow,
                        vibration_rms_m=rms, reference_rms_m=self.reference_rms_m,
                        reference_at_s=self.reference_at_s, outcome_db=db, outcome_pct=pct,
                        inputs=self.inputs,
                        mode=control_mode(self.inputs.vibration_control,
                                          self.inputs.flatness_control))


@dataclass(frozen=True)
class ChannelSnapshot:
    channel: int
    figures: ChannelFigures
    state: str
    level: int
    message: str
    stale: bool
    position_m: float
    mode: str = 'unknown'  # control_mode() of the channel


@dataclass(frozen=True)
class Snapshot:
    line_time_s: float
    channels: list
    bow_m: float
    bow_deviation_m: np.ndarray
    vibration_rms_m: float
    reference_rms_m: float
    reference_at_s: float
    outcome_db: float
    outcome_pct: float
    inputs: LineInputs
    mode: str
