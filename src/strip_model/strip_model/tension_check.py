"""Cross-check of the reported line tension against the strip's own first resonance.

The first natural frequency of the span rises with the tension (about as sqrt(T): 7.32 Hz
at 600 kgf, 10.61 Hz at 1300 kgf, Table 2), and the line's own disturbances (air-knife
turbulence, roll eccentricity) keep it visible in the gap signals.  The check compares
what the strip shows with what the model predicts for the tension the line reports:

* :class:`ResonancePredictor`: the first resonance [Hz] of the *closed loop's* response
  of the mean gap to a pressure over the air knife's band, from the reduced strip model
  (Krylov, eqs. 14-18, basis merged over the tension range so the stiffness is affine in
  T) with the present K_PPF, PPF filter (eq. 23), integral gain (eq. 52) and the
  magnets' k_neg.  The loop matters: PPF with a 5 Hz filter stiffens the modes above the
  filter, so at 600 kgf and K_PPF = 1998 N/m the first resonance is at 8.1 Hz, not at
  the open-loop 7.32 Hz;
* :class:`ResonanceEstimator`: the measured resonance from blocks of gap samples (mean
  over the channels, which keeps the symmetric first mode and cancels the antisymmetric
  ones; 10 ms bin means placed by the samples' stamps, so lost samples leave gaps instead
  of shifting time; spectral lines such as the roll eccentricity fitted and subtracted;
  Hann-weighted periodogram of the samples present over 2 s segments; a resonance-plus-
  floor fit, :func:`fit_resonance`, the same fit as for the prediction).  Vectorized
  numpy work per block, no per-sample Python;
* :class:`TensionCheck`: the decision.  Agreement when |f_est - f_pred(T_reported)| is
  within the tolerance; otherwise the tension the strip shows (the model's inverse at
  f_est) and the gain of the lower of the two tensions; :class:`TensionSupervisor` runs
  it for the scheduler node.

Why a windowed spectrum and not an identifier (e.g. an AR model or subspace fit): the
gaps carry a strong spectral line (the 5 Hz eccentricity is 20 times the resonance peak
in power at 600 kgf) next to a broad closed-loop resonance (damping 5-10 %).  An AR model
spends its poles on the line and its damping estimate is biased by the sensor noise; in
the periodogram the line stays within its window's main lobe and is found and removed,
and fitting measurement and prediction with the same resonance model compares like with
like.  See docs/scheduler.md for the measured spread and the tolerance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .fem import StripFEModel
from .krylov import DEFAULT_BETA, reduce
from .params import kgf_to_n


def _finite(name: str, value, low: float, high: float, open_low: bool = False) -> float:
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ValueError(f'{name} must be a number, got {value!r}') from None
    if not math.isfinite(value) or value < low or value > high or (open_low and value == low):
        raise ValueError(f'{name} must be finite and in {"(" if open_low else "["}{low:g}, '
                         f'{high:g}], got {value!r}')
    return value


@dataclass(frozen=True)
class ControlSettings:
    """The control settings the resonance depends on (SI): K_PPF [N/m], PPF filter
    frequency [Hz] and damping, integral gain K_int [N/(m s)] (equal on every channel)."""

    k_ppf: float
    filter_frequency_hz: float = 5.0
    filter_damping: float = 0.7
    k_int: float = 0.0

    def __post_init__(self) -> None:
        _finite('k_ppf [N/m]', self.k_ppf, 0.0, 1e6)
        _finite('filter_frequency_hz [Hz]', self.filter_frequency_hz, 0.0, 1e4, open_low=True)
        _finite('filter_damping', self.filter_damping, 0.0, 0.999, open_low=True)
        _finite('k_int [N/(m s)]', self.k_int, 0.0, 1e6)


class ResonancePredictor:
    """The model's first resonance of the closed loop at a tension and control settings.

    Built once per coil from the FE model: Krylov reduction (q per input) at
    ``basis_tensions_n``, merged, with the broadband disturbance as an extra input (a
    uniform pressure over ``disturbance_band_m`` along the strip from the lower roller,
    full width: the air knife's band of the simulated line), so K_r(T) is affine in T
    and every tension is one small eigenproblem per block.  ``response(T, controls)`` is
    |mean y / d| over ``freqs_hz``; ``fit_hz(T, controls, k_neg)`` the resonance fitted
    to it by :func:`fit_resonance`, exactly as the estimator fits the measurement.  The
    loop per channel: u = (K_PPF w_f^2 / (s^2 + 2 xi w_f s + w_f^2) - K_int / s + k_neg) y
    (eqs. 23, 52; k_neg the magnets' negative stiffness acting as positive feedback).
    """

    def __init__(self, model: StripFEModel, basis_tensions_n=(kgf_to_n(400.0),
                                                               kgf_to_n(1000.0),
                                                               kgf_to_n(2000.0)),
                 q: int = 6, rayleigh_beta: float = DEFAULT_BETA,
                 disturbance_band_m: tuple = (0.05, 0.15), band_hz: tuple = (4.0, 20.0),
                 resolution_hz: float = 0.05, cache_size: int = 4096):
        from .disturbance import band_load_vector
        entry = band_load_vector(model, *disturbance_band_m)
        self.reduced = reduce(model, list(basis_tensions_n), q=q,
                              extra_inputs={'disturbance': entry},
                              rayleigh_beta=rayleigh_beta)
        self.n_act = model.inputs.shape[1]
        self.band_hz = (_finite('band_hz low [Hz]', band_hz[0], 0.0, 1e3, open_low=True),
                        _finite('band_hz high [Hz]', band_hz[1], band_hz[0], 1e3,
                                open_low=True))
        self.freqs_hz = np.arange(self.band_hz[0], self.band_hz[1] + resolution_hz / 2,
                                  resolution_hz)
        self._cache: dict = {}
        self._cache_size = int(cache_size)

    def _plant_response(self, tension_n: float, freqs_hz: np.ndarray):
        """(G (n_f, n_out, n_act), G_d (n_f, n_out)) of the damped reduced model [m/N]."""
        import scipy.linalg as sla
        r = self.reduced
        s = 2j * np.pi * freqs_hz
        g = np.zeros((freqs_hz.size, r.n_outputs, r.n_inputs), dtype=complex)
        for j in range(r.n_inputs):
            w2, phi = sla.eigh(r.stiffness(j, tension_n), r.masses[j])
            damp = r.rayleigh_alpha + r.rayleigh_beta * w2
            residue = (r.outputs[j] @ phi) * (phi.T @ r.inputs[j])[None, :]  # (n_out, q)
            den = 1.0 / (w2[None, :] + s[:, None] * damp[None, :] + (s * s)[:, None])
            g[:, :, j] = den @ residue.T
        return g[:, :, :self.n_act], g[:, :, self.n_act]

    def response(self, tension_n: float, controls: ControlSettings, freqs_hz=None,
                 k_neg=0.0) -> np.ndarray:
        """|mean gap displacement / disturbance force| [m/N] at the frequencies [Hz];
        ``k_neg`` [N/m] one value or one per actuator."""
        f = self.freqs_hz if freqs_hz is None else np.asarray(freqs_hz, dtype=float)
        g, g_d = self._plant_response(float(tension_n), f)
        s = 2j * np.pi * f
        wf = 2 * np.pi * controls.filter_frequency_hz
        ppf = wf * wf / (s * s + 2 * controls.filter_damping * wf * s + wf * wf)
        k_neg = np.broadcast_to(np.asarray(k_neg, dtype=float), (self.n_act,))
        # u_j = C_j(s) y_j per channel
        ctrl = (controls.k_ppf * ppf - controls.k_int / s)[:, None] + k_neg[None, :]
        loop = np.eye(self.n_act)[None] - g * ctrl[:, None, :]
        y = np.linalg.solve(loop, g_d[:, :, None])[:, :, 0]
        return np.abs(y.mean(axis=1))

    def fit_hz(self, tension_n: float, controls: ControlSettings, k_neg=0.0) -> float:
        """Resonance [Hz] fitted to the predicted response (cached per 1 N, 1 N/m);
        ``k_neg`` [N/m] one value or one per actuator."""
        key = (round(float(tension_n)), round(controls.k_ppf), controls.filter_frequency_hz,
               controls.filter_damping, round(controls.k_int),
               tuple(int(round(v)) for v in np.atleast_1d(np.asarray(k_neg, dtype=float))))
        hit = self._cache.get(key)
        if hit is not None:
            return hit
        power = self.response(tension_n, controls, k_neg=k_neg) ** 2
        fit = fit_resonance(self.freqs_hz, power + 1e-3 * power.max(), self.band_hz)
        value = math.nan if fit is None else fit[0]
        if len(self._cache) >= self._cache_size:
            self._cache.clear()
        self._cache[key] = value
        return value

    def curve(self, tensions_n, controls: ControlSettings, k_neg=0.0) -> np.ndarray:
        """Fitted resonance [Hz] at each tension [N] for the same control settings."""
        return np.array([self.fit_hz(t, controls, k_neg) for t in tensions_n])


class CalibratedPredictor:
    """The prediction on a commissioned line (strip_model.calibration.ModelCalibration,
    what the scheduler's limit uses too): the strip of the calibrated thickness, the
    reading [N] mapped to the strip's true tension ((reading - offset) / scale) and each
    actuator's measured negative stiffness, which replaces the k_neg the caller passes
    (as the calibrated limit has it inside).  Same interface as
    :class:`ResonancePredictor`, tensions being readings."""

    def __init__(self, base: ResonancePredictor, calibration):
        if calibration.n_actuators != base.n_act:
            raise ValueError(f'the calibration has {calibration.n_actuators} actuators, '
                             f'the model {base.n_act}')
        self.base, self.calibration = base, calibration

    def fit_hz(self, reading_n: float, controls: ControlSettings, k_neg=0.0) -> float:
        cal = self.calibration
        return self.base.fit_hz(cal.true_tension(reading_n), controls,
                                cal.negative_stiffness_n_per_m)

    def curve(self, readings_n, controls: ControlSettings, k_neg=0.0) -> np.ndarray:
        return np.array([self.fit_hz(t, controls) for t in readings_n])


def _refined_peak(freqs: np.ndarray, log_power: np.ndarray, i: int) -> float:
    if 0 < i < freqs.size - 1:
        a, b, c = log_power[i - 1], log_power[i], log_power[i + 1]
        den = a - 2 * b + c
        if den < 0:
            return float(freqs[i] + 0.5 * (a - c) / den * (freqs[1] - freqs[0]))
    return float(freqs[i])


def _dft_power(x: np.ndarray, t: np.ndarray, freqs: np.ndarray) -> np.ndarray:
    """|sum x e^{-j 2 pi f t}|^2 at the frequencies f [Hz] for samples at times t [s]
    (the periodogram of irregularly sampled data; equal to |rfft|^2 on a regular grid).
    One matrix product: (n_f x n) complex, small for n <= 1000, n_f <= 400."""
    phase = np.exp(-2j * np.pi * np.outer(freqs, t))
    return np.abs(phase @ x) ** 2


def _regular(n: int, fs_hz: float) -> np.ndarray:
    return np.arange(n) / fs_hz


def remove_lines(x: np.ndarray, fs_hz: float, band_hz: tuple, max_lines: int = 3,
                 strength: float = 20.0, times_s=None) -> tuple[np.ndarray, list]:
    """Subtract spectral lines (sinusoids: roll eccentricity, mains) from x.

    The strongest peak of the Hann-weighted periodogram in ``band_hz``, when it exceeds
    ``strength`` times the band's median power, is fitted by least squares (sine and
    cosine at its refined frequency, at the samples' times ``times_s``: regular at fs
    when None, lost samples simply absent) and subtracted for a trial.  It was a line
    when the power one resolution bin (1 / duration) to either side has gone too (below
    a tenth): a line's leakage vanishes with it, whatever the sampling; a resonance
    spreads over several bins and keeps them, so it is left alone.  Returns (cleaned x,
    line frequencies [Hz])."""
    n = x.size
    t = _regular(n, fs_hz) if times_s is None else np.asarray(times_s, dtype=float)
    if n < 8:
        return x, []
    duration = t[-1] - t[0] + 1.0 / fs_hz
    window = 0.5 - 0.5 * np.cos(2 * np.pi * (t - t[0] + 0.5 / fs_hz) / duration)
    step = 0.25 / duration  # 4 points per resolution bin, then a fine grid near the top
    freqs = np.arange(band_hz[0], band_hz[1] + step / 2, step)
    lines = []
    for _ in range(max_lines):
        power = _dft_power(x * window, t, freqs)
        i = int(np.argmax(power))
        if power[i] < strength * float(np.median(power)):
            break
        fine = freqs[i] + np.linspace(-step, step, 21)
        fine_power = _dft_power(x * window, t, fine)
        f_line = _refined_peak(fine, np.log(fine_power + 1e-300), int(np.argmax(fine_power)))
        basis = np.column_stack([np.sin(2 * np.pi * f_line * t), np.cos(2 * np.pi * f_line * t)])
        coef, *_ = np.linalg.lstsq(basis, x, rcond=None)
        trial = x - basis @ coef
        sides = np.array([f_line - 1.0 / duration, f_line + 1.0 / duration])
        before = _dft_power(x * window, t, sides).sum()
        after = _dft_power(trial * window, t, sides).sum()
        if after > 0.1 * before:
            break  # a resonance (or noise), not a line
        x = trial
        lines.append(f_line)
    return x, lines


def welch_spectrum(x: np.ndarray, fs_hz: float, segment: int, band_hz: tuple = (0.0, None),
                   resolution_hz: float = 0.05, times_s=None):
    """(freqs [Hz], mean Hann-weighted periodogram of half-overlapping segments of
    ``segment`` sample periods), for samples at ``times_s`` (regular at fs when None;
    lost samples simply absent).  Frequencies from band_hz[0] to band_hz[1] (fs / 2
    when None) every ``resolution_hz``."""
    t = _regular(x.size, fs_hz) if times_s is None else np.asarray(times_s, dtype=float)
    high = fs_hz / 2 if band_hz[1] is None else band_hz[1]
    freqs = np.arange(band_hz[0], high + resolution_hz / 2, resolution_hz)
    length = segment / fs_hz
    start, end = t[0] - 0.5 / fs_hz, t[-1] + 0.5 / fs_hz
    if end - start < length:
        length = end - start
    starts = np.arange(start, end - length + 1e-9, length / 2)
    powers = []
    for s0 in starts:
        sel = (t >= s0) & (t < s0 + length)
        if np.count_nonzero(sel) < 8:
            continue
        ts, xs = t[sel], x[sel] - x[sel].mean()
        window = 0.5 - 0.5 * np.cos(2 * np.pi * (ts - s0) / length)
        powers.append(_dft_power(xs * window, ts, freqs))
    if not powers:
        return freqs, np.zeros_like(freqs)
    return freqs, np.mean(powers, axis=0)


def fit_resonance(freqs: np.ndarray, power: np.ndarray, band_hz: tuple):
    """Least-squares fit of log power to a single resonance plus a white floor,
    A / ((f_r^2 - f^2)^2 + (2 zeta f_r f)^2) + floor, in ``band_hz``.

    Returns (f_r [Hz], zeta, prominence = fitted peak / floor, residual spread = std of
    the log-power residuals), or None when the band
    has no usable data.  The same fit is applied to the model's predicted response
    (:meth:`TensionCheck.predicted_hz`), so shape differences between a pure resonance
    and the closed loop cancel between estimate and prediction."""
    from scipy.optimize import least_squares

    sel = (freqs >= band_hz[0]) & (freqs <= band_hz[1]) & (power > 0)
    if np.count_nonzero(sel) < 8:
        return None
    f, p = freqs[sel], power[sel]
    log_p = np.log(p)
    i = int(np.argmax(log_p))
    f0 = float(np.clip(f[i], band_hz[0] * 1.001, band_hz[1] * 0.999))
    zeta0 = 0.07
    floor0 = float(np.median(p)) * 0.3

    def residual(theta):
        log_a, fr, zeta, log_floor = theta
        shape = np.exp(log_a) / ((fr * fr - f * f) ** 2 + (2 * zeta * fr * f) ** 2)
        return np.log(shape + np.exp(log_floor)) - log_p

    theta0 = [math.log(p[i] * (2 * zeta0 * f0 * f0) ** 2), f0, zeta0, math.log(floor0)]
    lo = [-np.inf, band_hz[0], 0.005, -np.inf]
    hi = [np.inf, band_hz[1], 0.5, np.inf]
    try:
        fit = least_squares(residual, theta0, bounds=(lo, hi), x_scale='jac', max_nfev=200)
    except (ValueError, np.linalg.LinAlgError):
        return None
    log_a, fr, zeta, log_floor = fit.x
    peak = math.exp(log_a) / ((2 * zeta * fr * fr) ** 2 * (1 - zeta * zeta))
    spread = float(np.std(fit.fun))
    return float(fr), float(zeta), float(peak / math.exp(log_floor)), spread


@dataclass(frozen=True)
class Estimate:
    """The strip's first resonance as measured: f_r [Hz], damping, prominence (fitted peak
    over the floor), the data span [s] and the mean K_PPF [N/m] over it, the spectral
    lines removed [Hz]."""

    frequency_hz: float
    damping: float
    prominence: float
    span_s: float
    k_ppf_mean: float
    lines_hz: tuple = ()
    residual: float = 0.0  # std of the fit's log-power residuals


class ResonanceEstimator:
    """Measured first resonance of the strip from blocks of gap displacements.

    ``add(w, t_end, k_ppf)`` takes a block (n, channels) of displacements [m] at the
    sample period (NaN = a lost reading: that channel is left out of the mean of that
    sample; a sample with none is held from the previous one), ends at time t_end [s]
    and was controlled with K_PPF = k_ppf [N/m].  The mean over the channels is
    decimated by block means of ``decimation`` samples (a boxcar: its nulls at multiples
    of the output rate fold nothing onto 0-10 Hz) into a ring of ``max_span_s``.
    ``estimate(since_s)`` fits the data after since_s (at least ``window_s`` of it; the
    newest ``window_s`` when there is more) and returns an :class:`Estimate` or None.
    """

    def __init__(self, sample_period_s: float = 1e-3, decimation: int = 10,
                 window_s: float = 4.0, segment_s: float = 2.0,
                 band_hz: tuple = (4.0, 20.0), max_span_s: float = 20.0):
        self.sample_period_s = _finite('sample_period_s [s]', sample_period_s, 0.0, 1.0,
                                       open_low=True)
        if not isinstance(decimation, int) or decimation < 1:
            raise ValueError(f'decimation must be a positive integer, got {decimation!r}')
        self.decimation = decimation
        self.fs_hz = 1.0 / (sample_period_s * decimation)
        self.window_s = _finite('window_s [s]', window_s, 0.5, 600.0)
        self.segment_s = _finite('segment_s [s]', segment_s, 0.2, self.window_s)
        self.band_hz = (float(band_hz[0]), float(band_hz[1]))
        if not 0 < self.band_hz[0] < self.band_hz[1] < self.fs_hz / 2:
            raise ValueError(f'band_hz must be 0 < low < high < {self.fs_hz / 2:g} Hz, '
                             f'got {band_hz!r}')
        size = int(math.ceil(max(max_span_s, self.window_s) * self.fs_hz)) + 1
        self._values = np.zeros(size)
        self._gains = np.zeros(size)
        self._bins = np.full(size, -1, dtype=np.int64)  # which bin each slot holds
        self.min_coverage = 0.5
        self.reset()

    def reset(self) -> None:
        """Forget every sample (time jumped back, a stall, a new coil)."""
        self._bins[:] = -1
        self._first_bin = None  # first bin since the reset
        self._last_bin = None  # newest closed bin
        self._open = None  # [bin, sum, count, k] of the bin still filling
        self._last_t = -math.inf

    def add(self, w_m, t_s, k_ppf: float) -> None:
        """Add samples w [m] (n x channels) taken at times t [s] (an array of n stamps,
        or the time of the last sample when they are contiguous)."""
        w = np.asarray(w_m, dtype=float)
        if w.ndim == 1:
            w = w[:, None]
        n = w.shape[0]
        t = np.asarray(t_s, dtype=float)
        if t.ndim == 0:
            t = float(t) - self.sample_period_s * np.arange(n - 1, -1, -1)
        if n == 0:
            return
        if t[0] < self._last_t - 1e-12 or np.any(np.diff(t) < 0):
            self.reset()  # time went back: nothing before it describes the strip now
            keep = t >= t[-1] - 1e-12 if np.any(np.diff(t) < 0) else np.ones(n, bool)
            w, t = w[keep], t[keep]
        self._last_t = float(t[-1])
        valid = np.isfinite(w)
        counts = valid.sum(axis=1)
        good = counts > 0  # a sample with no channel is a missing sample
        mean = np.where(valid, w, 0.0).sum(axis=1)[good] / counts[good]
        if mean.size == 0:
            return
        dt = 1.0 / self.fs_hz
        bins = np.floor(t[good] / dt + 1e-6).astype(np.int64)
        ub, inverse = np.unique(bins, return_inverse=True)
        sums = np.bincount(inverse, weights=mean)
        cnts = np.bincount(inverse).astype(float)
        if self._open is not None:
            if ub[0] == self._open[0]:
                sums[0] += self._open[1]
                cnts[0] += self._open[2]
            else:
                self._close(self._open[0], self._open[1] / self._open[2], self._open[3])
        for b, value in zip(ub[:-1], sums[:-1] / cnts[:-1]):
            self._close(int(b), float(value), k_ppf)
        self._open = [int(ub[-1]), float(sums[-1]), float(cnts[-1]), float(k_ppf)]

    def _close(self, b: int, value: float, k_ppf: float) -> None:
        """Store a finished bin (a bin without samples stays empty: see :meth:`window`)."""
        if self._last_bin is not None and b <= self._last_bin:
            return
        slot = b % self._values.size
        self._values[slot] = value
        self._gains[slot] = k_ppf
        self._bins[slot] = b
        self._last_bin = b
        if self._first_bin is None:
            self._first_bin = b

    def _first_after(self, since_s: float) -> int | None:
        """First bin starting at or after since_s, or None without data."""
        if self._last_bin is None:
            return None
        since_bin = math.ceil(since_s * self.fs_hz - 1e-6) if math.isfinite(since_s) \
            else self._first_bin
        oldest = self._last_bin - self._values.size + 1
        return max(since_bin, self._first_bin, oldest)

    def span_since(self, since_s: float) -> float:
        """Seconds of time covered after since_s (bins lost in transport included)."""
        first = self._first_after(since_s)
        if first is None:
            return 0.0
        return max(self._last_bin - first + 1, 0) / self.fs_hz

    def window(self, since_s: float = -math.inf):
        """(times [s], values [m], mean K_PPF [N/m]) of the newest ``window_s`` after
        since_s, the bins that received samples only, as copies (a worker thread may fit
        them); None when less time is covered or fewer than ``min_coverage`` of its
        bins have data."""
        first = self._first_after(since_s)
        need = int(round(self.window_s * self.fs_hz))
        if first is None or self._last_bin - first + 1 < need:
            return None
        bins = np.arange(self._last_bin - need + 1, self._last_bin + 1)
        slots = bins % self._values.size
        present = self._bins[slots] == bins
        if np.count_nonzero(present) < self.min_coverage * need:
            return None
        slots = slots[present]
        times = (bins[present] + 0.5) / self.fs_hz
        return times, self._values[slots].copy(), float(self._gains[slots].mean())

    def fit(self, data) -> Estimate | None:
        """Estimate from :meth:`window`'s data (pure: safe in a worker thread)."""
        if data is None:
            return None
        t, x, k_mean = data
        # a quadratic trend off, not only the mean: a slow drift of the mean gap (a
        # crossbow being flattened by the integral loop) leaks over the band and hides
        # the eccentricity line from the line removal, which then looks like a resonance
        tc = t - t.mean()
        x = x - np.polyval(np.polyfit(tc, x, 2), tc)
        x, lines = remove_lines(x, self.fs_hz, self.band_hz, times_s=t)
        freqs, power = welch_spectrum(x, self.fs_hz, int(round(self.segment_s * self.fs_hz)),
                                      band_hz=self.band_hz, times_s=t)
        fit = fit_resonance(freqs, power, self.band_hz)
        if fit is None:
            return None
        return Estimate(frequency_hz=fit[0], damping=fit[1], prominence=fit[2],
                        span_s=self.window_s, k_ppf_mean=k_mean, lines_hz=tuple(lines),
                        residual=fit[3])

    def estimate(self, since_s: float = -math.inf) -> Estimate | None:
        """Fit the newest ``window_s`` of data after since_s (None: not enough)."""
        return self.fit(self.window(since_s))


# --- the cross-check ---------------------------------------------------------------------

MIN_RESONANCE_DAMPING = 0.015
"""A fitted peak narrower than this damping is a spectral line the line removal missed
(the closed loop's first resonance is damped 3-10 % on this line; the strip alone,
Rayleigh beta = 0.001 s, 2.3 % at 7.3 Hz): no verdict from it."""

@dataclass(frozen=True)
class TensionCheckSettings:
    """Rules of the cross-check (SI units).

    ``window_s``: data [s] an estimate needs, all of it taken after the last change of
    the reading; ``segment_s``: Welch segment [s]; ``tolerance``: largest relative
    difference |f_est - f_pred| / f_pred that agrees.  Measured with a 4 s window
    (bench/bench_tension_check.py, 56 estimates per tension on the simulated line): spread
    (1 sigma) 3.6 / 2.6 / 2.0 % of f and bias +2.0 / +1.8 / +0.9 % at 600 / 800 / 1300
    kgf, so 0.10 is 3.3 sigma below the prediction at 600 kgf (the side that lowers the
    gain) and 2.2 sigma above it, more at higher tensions; since f ~ T^0.36-0.39 (closed
    loop) it lets a reading through that is at most about 30 % high, where K_PPF =
    0.8 K_crit(reading) reaches about K_crit(true): every larger error is caught;
    ``min_prominence``: fitted peak over floor below which the resonance counts as not
    visible (without broadband excitation the fit gives at most 3.8); ``band_hz``: where
    the first resonance is looked for; ``change_fraction``: a change of the reading by
    more than this fraction restarts the data; ``period_s``: interval between verdicts
    [s]; ``report_after_s``: a disagreement is reported (WARN) once it has lasted this
    long (the gain is held from the first disagreeing verdict).
    """

    enabled: bool = True
    window_s: float = 4.0
    segment_s: float = 2.0
    tolerance: float = 0.10
    min_prominence: float = 8.0
    band_hz: tuple = (4.0, 20.0)
    change_fraction: float = 0.02
    period_s: float = 1.0
    report_after_s: float = 1.5

    def __post_init__(self) -> None:
        _finite('window_s [s]', self.window_s, 0.5, 600.0)
        _finite('segment_s [s]', self.segment_s, 0.2, self.window_s)
        _finite('tolerance', self.tolerance, 0.0, 1.0, open_low=True)
        _finite('min_prominence', self.min_prominence, 1.0, 1e6)
        lo, hi = (tuple(self.band_hz) + (None, None))[:2]
        _finite('band_hz low [Hz]', lo, 0.0, 49.0, open_low=True)
        _finite('band_hz high [Hz]', hi, lo, 49.0, open_low=True)
        _finite('change_fraction', self.change_fraction, 0.0, 1.0)
        _finite('period_s [s]', self.period_s, 0.01, 600.0)
        _finite('report_after_s [s]', self.report_after_s, 0.0, 3600.0)


@dataclass(frozen=True)
class Verdict:
    """One cross-check: ``state`` 'agree', 'disagree', 'pending' (not yet ``window_s``
    of data since the reading changed), 'unseen' (no resonance visible: too little
    excitation) or 'off'.  Frequencies [Hz], tensions [N]; ``tension_shown_n`` is the
    tension whose predicted resonance is the measured one, ``tension_range_n`` the range
    the tolerance allows; ``ceiling_n`` the highest tension the gain may be scheduled
    for (None: the reading's rules alone)."""

    state: str
    time_s: float
    reported_n: float
    message: str
    frequency_hz: float = math.nan
    predicted_hz: float = math.nan
    tolerance_hz: float = math.nan
    tension_shown_n: float = math.nan
    tension_range_n: tuple = (math.nan, math.nan)
    ceiling_n: float | None = None
    k_ppf: float = math.nan
    compute_s: float = 0.0


class TensionCheck:
    """The cross-check of the reported tension against the strip's resonance.

    Cheap calls (node thread): :meth:`add_gaps` per block of gap displacements,
    :meth:`note_reading` per valid tension reading, :meth:`due` to ask whether a verdict
    is due.  The verdict (:meth:`evaluate`: the fit, one prediction, on disagreement a
    bisection of the model's curve; 20-100 ms) can run in a worker thread: it reads a
    snapshot of the data taken by :meth:`snapshot`.

    Decision (``tension_in_use_n`` the tension the gain is scheduled for now):

    * agree: |f_est - f_pred(T_reported)| <= tolerance f_pred -> no ceiling;
    * pending or unseen -> ceiling = the tension in use (a rise waits; nothing falls);
    * disagree -> ceiling = min(T_reported, T_strip): T_strip is the tension in use
      while the strip is consistent with it or shows more, else the upper edge of the
      tension it shows (the gain falls to that limit once the disagreement has lasted
      ``report_after_s``; until then it is held).  The gain never rises on a
      disagreement.
    """

    def __init__(self, predictor: ResonancePredictor | None,
                 settings: TensionCheckSettings | None = None,
                 sample_period_s: float = 1e-3, tension_range_n: tuple = (
                     kgf_to_n(400.0), kgf_to_n(2000.0))):
        self.settings = settings or TensionCheckSettings()
        self.predictor = predictor
        s = self.settings
        self.estimator = ResonanceEstimator(sample_period_s=sample_period_s,
                                            decimation=max(1, int(round(0.01 /
                                                                        sample_period_s))),
                                            window_s=s.window_s, segment_s=s.segment_s,
                                            band_hz=s.band_hz,
                                            max_span_s=s.window_s + 2.0)
        self.tension_range_n = (float(tension_range_n[0]), float(tension_range_n[1]))
        self.reference_n = math.nan  # reading the data window started with
        self.since_s = -math.inf  # data before this time predates the reading
        self.last_verdict: Verdict | None = None
        self._last_eval_s = -math.inf
        self._disagree_since: float | None = None
        self._k_data = math.nan  # K_PPF of the data held
        self._buffer = np.zeros((0, 0))
        self._times = np.zeros(0)
        self._filled = 0

    # --- cheap, per message -------------------------------------------------------------
    def add_gaps(self, w_m, t_s, k_ppf: float) -> None:
        """A block of displacements w [m] (n x channels) at times t [s] (n stamps, or the
        last one of contiguous samples), controlled with K_PPF [N/m].  A change of K_PPF
        by more than 1 % restarts the data: the loop, and with it the resonance and the
        response to the roll eccentricity, is another one (a ramp pends the check)."""
        k_ppf = float(k_ppf)
        if not math.isfinite(self._k_data) or \
                abs(k_ppf - self._k_data) > 0.01 * max(abs(self._k_data), 1.0):
            first = float(np.min(t_s)) if np.ndim(t_s) else float(t_s) - \
                self.estimator.sample_period_s * (np.shape(w_m)[0] - 1)
            self.since_s = max(self.since_s, first)
            self._last_eval_s = -math.inf
            self._k_data = k_ppf
        self.estimator.add(w_m, t_s, k_ppf)

    def add_sample(self, w_m, t_s: float, k_ppf: float, block: int = 100) -> None:
        """One sample of displacements w [m] per channel at t [s] (a 1 kHz callback): kept
        in a block buffer, handed to the estimator every ``block`` samples with the
        stamps (a lost sample does not shift the others in time)."""
        w = np.asarray(w_m, dtype=float)
        if self._buffer.shape != (block, w.size):
            self._buffer = np.zeros((block, w.size))
            self._times = np.zeros(block)
            self._filled = 0
        self._buffer[self._filled] = w
        self._times[self._filled] = t_s
        self._filled += 1
        if self._filled == block:
            self.add_gaps(self._buffer, self._times, k_ppf)
            self._filled = 0

    def note_reading(self, tension_n: float, t_s: float) -> bool:
        """A valid reading [N] at t [s]: a change beyond ``change_fraction`` restarts the
        data (the strip's resonance before it belongs to another tension); returns True
        then (the caller holds rises until the next verdict: :func:`apply_verdict`)."""
        ref = self.reference_n
        if not math.isfinite(ref) or abs(tension_n - ref) > self.settings.change_fraction * ref:
            self.reference_n = float(tension_n)
            self.since_s = float(t_s)
            self._last_eval_s = -math.inf  # a verdict as soon as the window is full
            self._disagree_since = None  # a new claim: the next verdict judges it
            return True
        return False

    def restart(self, t_s: float) -> None:
        """Data before t [s] no longer describes the loop (new coil, new filter)."""
        self.since_s = float(t_s)
        self._last_eval_s = -math.inf

    def due(self, t_s: float) -> bool:
        if not self.settings.enabled:
            return False
        if self.estimator.span_since(self.since_s) < self.settings.window_s:
            return False
        return t_s - self._last_eval_s >= self.settings.period_s - 1e-9

    def pending(self, reported_n: float, t_s: float, tension_in_use_n: float) -> Verdict:
        """The verdict while there is not yet a full window since the reading changed."""
        span = self.estimator.span_since(self.since_s)
        return Verdict('pending', t_s, reported_n,
                       f'tension cross-check pending: {span:.1f} of '
                       f'{self.settings.window_s:g} s of gap data since the reading '
                       f'changed to {reported_n:.0f} N', ceiling_n=tension_in_use_n)

    # --- the verdict -------------------------------------------------------------------
    def snapshot(self, t_s: float):
        """Take the data for a verdict at t [s] (node thread, cheap); pass it to
        :meth:`decide` (any thread) and the result to :meth:`finish` (node thread)."""
        self._last_eval_s = float(t_s)
        return self.estimator.window(self.since_s)

    def evaluate(self, reported_n: float, controls: ControlSettings, tension_in_use_n: float,
                 t_s: float, k_neg: float = 0.0) -> Verdict:
        """snapshot, decide and finish in one call (see the class docstring)."""
        data = self.snapshot(t_s)
        return self.finish(self.decide(data, reported_n, controls, tension_in_use_n, t_s,
                                       k_neg))

    def decide(self, data, reported_n: float, controls: ControlSettings,
               tension_in_use_n: float, t_s: float, k_neg: float = 0.0) -> Verdict:
        """The verdict on a :meth:`snapshot` (estimate, prediction, decision; 20-300 ms).
        Changes no state of the check (the predictor's cache only)."""
        import time as _time
        start = _time.perf_counter()
        s = self.settings
        if not s.enabled:
            return Verdict('off', t_s, reported_n, 'tension cross-check off')
        predictor = self.predictor  # one model for the whole verdict (a coil may change it)
        est = self.estimator.fit(data)
        if est is None or predictor is None:
            return self.pending(reported_n, t_s, tension_in_use_n)
        k = est.k_ppf_mean
        ctrl = ControlSettings(k, controls.filter_frequency_hz, controls.filter_damping,
                               controls.k_int)
        f_est = est.frequency_hz
        margin_hz = 0.5
        if est.prominence < s.min_prominence or est.damping < MIN_RESONANCE_DAMPING or not \
                s.band_hz[0] + margin_hz <= f_est <= s.band_hz[1] - margin_hz:
            return Verdict(
                'unseen', t_s, reported_n,
                f"tension cross-check: the strip's first resonance is not visible in the "
                f'gaps (peak {est.prominence:.1f} x the floor, {s.min_prominence:g} needed; '
                'too little excitation); a rise of the gain waits', frequency_hz=f_est,
                ceiling_n=tension_in_use_n, k_ppf=k, compute_s=_time.perf_counter() - start)
        f_pred = predictor.fit_hz(reported_n, ctrl, k_neg)
        tol = s.tolerance * f_pred
        if abs(f_est - f_pred) <= tol:
            return Verdict(
                'agree', t_s, reported_n,
                f'tension cross-check: reported {reported_n:.0f} N agrees with the strip '
                f'(resonance {f_est:.2f} Hz, predicted {f_pred:.2f} +- {tol:.2f} Hz at '
                f'K_PPF {k:.0f} N/m)', f_est, f_pred, tol, reported_n, ceiling_n=None,
                k_ppf=k, compute_s=_time.perf_counter() - start)
        shown = self._invert(predictor, f_est, ctrl, k_neg)
        lo_t = self._invert(predictor, f_est - tol, ctrl, k_neg)
        hi_t = self._invert(predictor, f_est + tol, ctrl, k_neg)
        # the strip's tension, conservatively for the gain: the one in use while the strip
        # is consistent with it (or shows more), else the upper edge of what it shows
        strip = tension_in_use_n if hi_t >= tension_in_use_n else hi_t
        ceiling = min(reported_n, strip)
        return Verdict(
            'disagree', t_s, reported_n,
            f'tension reading and strip disagree: the reported {reported_n:.0f} N '
            f'({reported_n / 9.80665:.0f} kgf) predicts a first resonance of {f_pred:.2f} '
            f'+- {tol:.2f} Hz at K_PPF {k:.0f} N/m, the gaps show {f_est:.2f} Hz, about '
            f'{shown:.0f} N ({shown / 9.80665:.0f} kgf); K_PPF held at the limit of '
            f'{ceiling:.0f} N', f_est, f_pred, tol, shown, (lo_t, hi_t), ceiling, k,
            _time.perf_counter() - start)

    def finish(self, verdict: Verdict) -> Verdict:
        """Record a verdict (node thread): the disagreement's duration, the last one.

        A disagreement ends with an agreeing verdict (or the check off) or a new reading
        (:meth:`note_reading`), not with an 'unseen' or 'pending' one: the strip ceasing
        to show its resonance for a while says nothing for the reading it contradicted."""
        if verdict.state == 'disagree':
            if self._disagree_since is None:
                self._disagree_since = verdict.time_s
        elif verdict.state in ('agree', 'off'):
            self._disagree_since = None
        self.last_verdict = verdict
        return verdict

    @property
    def disagreeing(self) -> bool:
        """A disagreement stands (since its first verdict, for the reading in force)."""
        return self._disagree_since is not None

    def reportable(self, verdict: Verdict) -> bool:
        """True when a disagreement has lasted ``report_after_s`` at the time of
        ``verdict`` (a disagreeing one, or an 'unseen'/'pending' one while it stands):
        WARN on /diagnostics."""
        return verdict.state in ('disagree', 'unseen', 'pending') and \
            self._disagree_since is not None and \
            verdict.time_s - self._disagree_since >= self.settings.report_after_s - 1e-9

    def _invert(self, predictor, f_hz: float, ctrl: ControlSettings, k_neg: float) -> float:
        """Tension [N] in the configured range whose predicted resonance is f [Hz]:
        interpolated on the model's curve at 9 tensions (geometric steps of 18 % on
        400-1500 kgf; the curve is monotone and smooth, f ~ T^0.37: linear
        interpolation errs by less than 0.1 % of f); the range ends when f is outside
        it."""
        lo, hi = self.tension_range_n
        grid = np.geomspace(lo, hi, 9)
        curve = predictor.curve(grid, ctrl, k_neg)
        ok = np.isfinite(curve)
        if np.count_nonzero(ok) < 2:
            return lo
        return float(np.interp(f_hz, curve[ok], grid[ok]))


def apply_verdict(schedule, verdict: Verdict) -> tuple[str, float]:
    """Apply a verdict to a :class:`strip_model.schedule.GainSchedule`: agree (or off)
    clears the ceiling, pending and unseen hold rises at the tension in use, a
    disagreement bounds the schedule at ``verdict.ceiling_n``.  Returns the schedule's
    action: ('fall', T) when the gain must fall to the limit of T, else ('hold', nan)."""
    if verdict.state in ('agree', 'off'):
        return schedule.set_ceiling(None)
    if verdict.state == 'disagree' and verdict.ceiling_n is not None:
        return schedule.set_ceiling(verdict.ceiling_n, verdict.message)
    schedule.hold_rises(verdict.message)
    return 'hold', math.nan


class TensionSupervisor:
    """The cross-check as the gain scheduler runs it (ROS-free: time comes in as numbers
    and the heavy work is handed out as functions for a worker thread).

    Per gap sample :meth:`on_gap`; per valid reading :meth:`on_reading` (a change holds
    the schedule's rises until the next verdict); periodically :meth:`job` (a function
    computing the next verdict, or None: not due, no model yet, controls unknown) and,
    with its result, :meth:`on_result` (applies it to the schedule; ('fall', T) when the
    gain must fall to the limit of T).  :meth:`problem` is the WARN text, '' when none;
    :meth:`status` the values for /strip/schedule.
    """

    def __init__(self, settings: TensionCheckSettings | None = None,
                 sample_period_s: float = 1e-3, tension_range_n: tuple = (
                     kgf_to_n(400.0), kgf_to_n(2000.0))):
        self.settings = settings or TensionCheckSettings()
        self.check = TensionCheck(None, self.settings, sample_period_s, tension_range_n)
        self.controls: ControlSettings | None = None
        self.k_neg = 0.0
        self.verdict: Verdict | None = None
        self.reported = False

    @staticmethod
    def build_predictor(params, calibration=None):
        """The model for a coil (0.5-6 s: run it in a worker); with a commissioning
        calibration the calibrated one (:class:`CalibratedPredictor`)."""
        from .fem import build_fe_model
        if calibration is None:
            return ResonancePredictor(build_fe_model(params))
        return CalibratedPredictor(ResonancePredictor(build_fe_model(
            calibration.strip(params))), calibration)

    def set_predictor(self, predictor: ResonancePredictor, t_s: float) -> None:
        self.check.predictor = predictor
        self.check.restart(t_s)

    def set_settings(self, settings: TensionCheckSettings) -> None:
        """New rules (tolerance, prominence, report delay, on/off); window and segment
        stay as built."""
        self.settings = settings
        self.check.settings = settings
        if not settings.enabled:
            self.verdict = None

    def set_controls(self, controls: ControlSettings, t_s: float) -> None:
        """The controllers' filter and integral gain; a new filter restarts the data."""
        old = self.controls
        self.controls = controls
        if old is not None and (old.filter_frequency_hz, old.filter_damping) != \
                (controls.filter_frequency_hz, controls.filter_damping):
            self.check.restart(t_s)

    @property
    def enabled(self) -> bool:
        return self.settings.enabled

    def on_gap(self, w_m, t_s: float, k_ppf: float) -> None:
        if self.settings.enabled:
            self.check.add_sample(w_m, t_s, k_ppf)

    def on_reading(self, tension_n: float, t_s: float, schedule) -> bool:
        """A valid reading; True when it restarted the check (a new tension: the caller
        may prepare its limit and prediction, :meth:`prepare`, while the data gathers)."""
        if self.settings.enabled and self.check.note_reading(tension_n, t_s):
            schedule.hold_rises('tension cross-check pending: the reading changed')
            return True
        return False

    def prepare(self, tension_n: float, k_ppf: float):
        """A function computing the prediction for a new reading at the present gain
        ahead of the verdict (cached by the predictor), or None."""
        predictor, controls, k_neg = self.check.predictor, self.controls, self.k_neg
        if predictor is None or controls is None:
            return None
        ctrl = ControlSettings(k_ppf, controls.filter_frequency_hz, controls.filter_damping,
                               controls.k_int)
        return lambda: predictor.fit_hz(tension_n, ctrl, k_neg)

    def waiting_for(self) -> str:
        """Why no verdict can be computed now ('' when one can)."""
        if self.check.predictor is None:
            return 'the strip model for the tension cross-check is being built'
        if self.controls is None:
            return "the controllers' filter settings are not known yet"
        return ''

    def job(self, t_s: float, schedule):
        """A function computing the verdict due at t [s] (None when none is due)."""
        if not self.settings.enabled or self.waiting_for() or not self.check.due(t_s):
            return None
        data = self.check.snapshot(t_s)
        reported, in_use = schedule.tension_n, schedule.limit.tension_n
        if not math.isfinite(reported):
            return None
        controls, k_neg, check = self.controls, self.k_neg, self.check
        return lambda: check.decide(data, reported, controls, in_use, t_s, k_neg)

    def on_result(self, verdict: Verdict, schedule) -> tuple[str, float]:
        moved = abs(verdict.reported_n - schedule.tension_n) > \
            self.settings.change_fraction * verdict.reported_n
        if verdict.state == 'agree' and moved:
            # the reading changed while the verdict was computed: it says nothing now
            return 'hold', math.nan
        finished = self.check.finish(verdict)
        self.reported = self.check.reportable(verdict)
        standing = self.verdict
        if verdict.state in ('unseen', 'pending') and self.check.disagreeing and \
                standing is not None and standing.state == 'disagree':
            # the disagreement stands (status and WARN keep it) until the strip agrees
            # or the reading changes; the gain stays bounded by it
            if not self.reported:
                schedule.hold_rises(standing.message)
                return 'hold', math.nan
            return apply_verdict(schedule, standing)
        self.verdict = finished
        if verdict.state == 'disagree' and not self.reported:
            # one verdict does not lower a gain the check confirmed: hold until it lasts
            schedule.hold_rises(verdict.message)
            return 'hold', math.nan
        return apply_verdict(schedule, verdict)

    def problem(self, schedule) -> str:
        """WARN text: a lasting disagreement, or a rise waiting for a resonance to show."""
        v = self.verdict
        if not self.settings.enabled or v is None:
            return ''
        if v.state == 'disagree' and self.reported:
            return v.message
        waiting = math.isfinite(schedule.tension_n) and schedule.tension_n >= \
            schedule.limit.tension_n + max(schedule.settings.rise_deadband_n, 1.0)
        if v.state == 'unseen' and waiting:
            return v.message
        return ''

    def status(self) -> dict:
        v = self.verdict
        if not self.settings.enabled:
            return {'tension_check': 'off'}
        if v is None:
            return {'tension_check': 'pending', 'tension_check_message':
                    self.waiting_for() or 'no verdict yet'}
        return {'tension_check': v.state, 'tension_check_message': v.message,
                'resonance_hz': round(v.frequency_hz, 3),
                'resonance_predicted_hz': round(v.predicted_hz, 3),
                'resonance_tolerance_hz': round(v.tolerance_hz, 3),
                'tension_shown_n': round(v.tension_shown_n, 1),
                'tension_ceiling_n': 'none' if v.ceiling_n is None else round(v.ceiling_n, 1),
                'tension_check_time_s': round(v.time_s, 3),
                'tension_check_data_since_s': round(self.check.since_s, 3),
                'tension_check_k_ppf': round(v.k_ppf, 1),
                'tension_check_compute_s': round(v.compute_s, 4)}


CONTROLLER_SETTINGS = ('filter_frequency_hz', 'filter_damping', 'k_int')
"""The controller parameters the prediction needs (the scheduler reads the first
controller's)."""


@dataclass(frozen=True)
class CheckStep:
    """What one :meth:`CrossCheckRunner.poll` asks of the scheduler: ``kind`` 'fall'
    (lower the gain at once to the limit of ``tension_n`` [N], then compute it exactly)
    or 'hold' (nothing to do); ``logs``: (severity 'info'|'warn'|'error', text) to log."""

    kind: str = 'hold'
    tension_n: float = math.nan
    logs: tuple = ()


class CrossCheckRunner:
    """The cross-check in the gain scheduler node, ROS-free: a :class:`TensionSupervisor`
    whose heavy work runs through ``submit(fn, *args) -> Future`` (the node's worker
    thread): the strip model per coil (0.5-6 s; the calibrated one when the schedule has
    a commissioning calibration, rebuilt when it is loaded or removed), each verdict
    (20-300 ms), and the prediction for a new reading (computed while the data gathers, so
    an agreeing verdict raises the gain without delay).

    The node calls :meth:`on_gap` per gap sample, :meth:`on_reading` per valid reading,
    :meth:`set_controls` with the first controller's filter and integral settings,
    :meth:`set_settings` / :meth:`new_coil` on a change, and :meth:`poll` on its timer.
    ``problem`` is the WARN text of the check ('' when none), ``model_problem`` the
    reason the model could not be built.  While the check is on and no verdict has
    agreed, rises are held (the reading alone never raises the gain).
    """

    def __init__(self, settings: TensionCheckSettings, tension_range_n: tuple,
                 k_neg: float, submit, params, schedule):
        self.supervisor = TensionSupervisor(settings, tension_range_n=tension_range_n)
        self.supervisor.k_neg = float(k_neg)
        self._submit = submit
        self._model = None  # Future of the coil's ResonancePredictor
        self._verdict = None  # Future of the verdict being computed
        self._calibration = schedule.limits.calibration  # the model the predictor is of
        self.problem = ''
        self.model_problem = ''
        if self.enabled:
            schedule.hold_rises('tension cross-check pending')
            self._build(params)

    def _build(self, params) -> None:
        self._model = self._submit(TensionSupervisor.build_predictor, params,
                                   self._calibration)

    @property
    def enabled(self) -> bool:
        return self.supervisor.enabled

    def set_settings(self, settings: TensionCheckSettings, k_neg: float, schedule) -> None:
        """New rules; switched off, the ceiling goes (the reading's rules alone);
        switched on, rises wait for a verdict again."""
        sup, was = self.supervisor, self.supervisor.enabled
        sup.k_neg = float(k_neg)
        sup.set_settings(settings)
        if was and not sup.enabled:
            schedule.set_ceiling(None)
            self.problem = ''
        elif sup.enabled and not was:
            schedule.hold_rises('tension cross-check pending')
            if sup.check.predictor is None and self._model is None:
                self._build(schedule.params)

    def new_coil(self, params) -> None:
        """A new coil (or calibration): no verdict until its model is built."""
        self.supervisor.check.predictor = None
        if self.enabled:
            self._build(params)

    def on_gap(self, w_m, t_s: float, k_ppf: float) -> None:
        """One gap sample: displacements [m] per channel at t [s] under K_PPF [N/m]."""
        self.supervisor.on_gap(w_m, t_s, k_ppf)

    def on_reading(self, tension_n: float, t_s: float, schedule) -> bool:
        """A valid reading [N] at t [s]; True when it is a new tension (the check starts
        again; its prediction is being computed, the caller may prepare its limit)."""
        sup = self.supervisor
        if not sup.on_reading(tension_n, t_s, schedule):
            return False
        warm = sup.prepare(tension_n, schedule.k_applied)
        if warm is not None:
            self._submit(warm)
        return True

    def set_controls(self, values, k_ppf: float, t_s: float) -> None:
        """The first controller's (filter_frequency_hz, filter_damping, k_int)
        (CONTROLLER_SETTINGS); ValueError when out of range."""
        self.supervisor.set_controls(ControlSettings(float(k_ppf), *map(float, values)), t_s)

    def poll(self, t_s: float, schedule) -> CheckStep:
        """The model once built, a verdict when due, its effect on the schedule."""
        sup, logs = self.supervisor, []
        if schedule.limits.calibration is not self._calibration:  # loaded or removed
            self._calibration = schedule.limits.calibration
            self.new_coil(schedule.params)
        if self._model is not None and self._model.done():
            future, self._model = self._model, None
            try:
                sup.set_predictor(future.result(), t_s)
                self.model_problem = ''
            except Exception as exc:  # noqa: BLE001 - a failed build must not stop the node
                self.model_problem = f'tension cross-check model failed: {exc}'
                logs.append(('error', self.model_problem))
        if not sup.enabled:
            return CheckStep(logs=tuple(logs))
        if self._verdict is None:
            job = sup.job(t_s, schedule)
            if job is not None:
                self._verdict = self._submit(job)
            return CheckStep(logs=tuple(logs))
        if not self._verdict.done():
            return CheckStep(logs=tuple(logs))
        future, self._verdict = self._verdict, None
        try:
            verdict = future.result()
        except Exception as exc:  # noqa: BLE001 - a failed fit: the next one may succeed
            logs.append(('error', f'tension cross-check failed: {exc}'))
            return CheckStep(logs=tuple(logs))
        kind, tension = sup.on_result(verdict, schedule)
        problem = sup.problem(schedule)
        if problem and problem != self.problem:
            logs.append(('warn', problem))
        elif not problem and self.problem:
            logs.append(('info', verdict.message))
        self.problem = problem
        if verdict.state == 'disagree':
            schedule.event = verdict.message
        return CheckStep(kind, tension, tuple(logs))

    def status(self) -> dict:
        """Values for /strip/schedule (tension_check, resonance_hz, ...)."""
        return self.supervisor.status()
