"""Identification of the strip from a commissioning test (ROS-free; docs/commissioning.md).

Input: the measured displacements y(t) = g0 - gap [m] at the five sensors, the
controllers' force commands (zero with control off), the test force added to each
actuator (steps with raised-cosine edges, one actuator at a time) and the tension
readings.  Output:

* the DC gain matrix g [m/N] (eq. 48) per tension reading with its standard
  uncertainty, from the plateaus of the test force (:func:`estimate_dc_gain`);
* K_crit = 1 / lambda_max(g) (eq. 50) with its uncertainty (:func:`k_crit_with_sigma`);
* the natural frequencies and damping ratios seen at the sensors in a quiet stretch
  (output-only covariance-driven stochastic subspace identification, :func:`ssi_modes`);
* the physical corrections (negative stiffness per actuator, tension-reading scale,
  thickness scale) that make the FE model reproduce the measured g
  (:func:`fit_calibration`), as a :class:`strip_model.calibration.ModelCalibration`.

Why steps: K_crit depends only on the DC gain, and a held force measures it directly:
the plateau mean of y divided by the force.  A chirp or PRBS spreads its energy over
7-40 Hz, where the lightly damped modes (zeta about 0.02) make the response large and
the DC part has to be extrapolated.  The step's edges are raised cosines of 0.3 s
(their spectrum is down 40 dB at the first mode, 7 Hz), so the modes hardly ring; each
plateau's mean is fitted together with the roll tone (a sinusoid at its known
frequency, 5 Hz) and a linear drift, so neither biases it; the sensor noise (a few um,
white) averages down by sqrt(n_eff) over a plateau.  Levels +-F and +-2F expose a
force-dependent gain (the magnets' stiffness grows with the force, 2 |F| / g0): the
gain is the linear coefficient of a fit y = c + g F + b F|F|, i.e. the small-signal
gain at zero force that PPF stability depends on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .calibration import ModelCalibration
from .fem import build_fe_model
from .params import StripParameters
from .stability import k_crit_equal, with_negative_stiffness


class IdentificationError(ValueError):
    """The data cannot give the requested estimate; the message says what is missing."""


@dataclass(frozen=True)
class ForceChange:
    """At time_s [s] the test force moves to force_n [N] per actuator over ramp_s [s]."""

    time_s: float
    force_n: tuple
    ramp_s: float


@dataclass
class ExcitationData:
    """A commissioning record on one time axis (SI units).

    ``time_s`` (n,), ``displacement_m`` (n, 5) measured (NaN = missing), ``command_n``
    (n, 5) the controllers' commands or None (control off), ``changes`` the test-force
    changes in time order, ``tension`` [(time_s, reading_n)] readings in time order.
    """

    time_s: np.ndarray
    displacement_m: np.ndarray
    command_n: np.ndarray | None
    changes: list
    tension: list

    def tension_at(self, t_s: float) -> float:
        value = math.nan
        for t, v in self.tension:
            if t > t_s:
                break
            value = v
        return value


@dataclass(frozen=True)
class Window:
    """A plateau of constant test force and tension: [start_s, end_s) [s]."""

    start_s: float
    end_s: float
    force_n: tuple
    tension_n: float


@dataclass
class WindowMean:
    window: Window
    mean_m: np.ndarray  # (5,) plateau mean of y, roll tone and drift removed [m]
    var_m2: np.ndarray  # (5,) its variance [m^2]
    cov_m2: np.ndarray  # (5, 5) covariance of the five means [m^2] (a shared disturbance)
    force_n: np.ndarray  # (5,) test force + mean command [N]
    actuator: int | None  # 1-based actuator excited, None for a zero plateau


@dataclass
class GainEstimate:
    """Measured DC gain at one tension reading.

    ``g`` [m/N] (output i, actuator j) as measured, ``sigma`` its standard uncertainty;
    ``g_sym`` / ``sigma_sym`` the reciprocal (symmetric) estimate used for K_crit;
    ``chi2`` per output (reduced chi-square of the plateau fit), ``nonlinearity`` per
    actuator: the relative change of the gain between zero force and the largest test
    force (0 when only one level was used); ``reciprocity`` max |g_ij - g_ji| / sigma.
    """

    tension_reading_n: float
    g: np.ndarray
    sigma: np.ndarray
    g_sym: np.ndarray
    sigma_sym: np.ndarray
    n_windows: int
    chi2: np.ndarray
    nonlinearity: np.ndarray
    reciprocity: float
    max_force_n: float
    max_displacement_m: float
    covariance: np.ndarray | None = None  # (n*n, n*n) of vec(g_sym), row-major [m^2/N^2]
    windows: list = field(default_factory=list)


def applied_test_force(changes, t_s: np.ndarray, n: int = 5) -> np.ndarray:
    """Test force (len(t), n) [N] at times t [s] from the changes (raised-cosine moves)."""
    t = np.asarray(t_s, dtype=float)
    out = np.zeros((t.size, n))
    previous = np.zeros(n)
    for c in changes:
        target = np.asarray(c.force_n, dtype=float)
        after = t >= c.time_s
        if c.ramp_s > 0:
            w = np.clip((t - c.time_s) / c.ramp_s, 0.0, 1.0)
            w = 0.5 - 0.5 * np.cos(np.pi * w)
        else:
            w = np.ones_like(t)
        out[after] = previous + w[after, None] * (target - previous)
        previous = target
    return out


def plateau_windows(data: ExcitationData, settle_s: float = 0.3, guard_s: float = 0.02,
                    min_s: float = 0.3, tension_rtol: float = 2e-3) -> list[Window]:
    """Plateaus of constant test force: from ramp + settle after a change to the next one.

    A plateau during which the tension reading moves by more than ``tension_rtol``
    (relative) is dropped, so is one shorter than ``min_s``.
    """
    end_of_data = float(data.time_s[-1]) if len(data.time_s) else 0.0
    out = []
    for i, c in enumerate(data.changes):
        start = c.time_s + c.ramp_s + settle_s
        end = (data.changes[i + 1].time_s if i + 1 < len(data.changes) else end_of_data)
        end -= guard_s
        if end - start < min_s:
            continue
        readings = [v for t, v in data.tension if start <= t <= end]
        t0 = data.tension_at(start)
        readings.append(t0)
        readings = np.asarray(readings, dtype=float)
        if not np.all(np.isfinite(readings)):
            continue
        if np.ptp(readings) > tension_rtol * abs(t0):
            continue
        out.append(Window(start, end, tuple(float(f) for f in c.force_n), float(t0)))
    return out


def _effective_samples(r: np.ndarray) -> float:
    """n / (1 + 2 sum_k (1 - k/M) rho_k), M = n/3: independent samples of a correlated
    residual for the variance of its mean (Bartlett-tapered sum of the autocorrelation;
    an oscillating residual, e.g. a ringing mode, averages out and counts as many)."""
    n = r.size
    if n < 8:
        return float(n)
    r = r - r.mean()
    f = np.fft.rfft(r, 2 * n)
    acf = np.fft.irfft(f * np.conj(f))[:n]
    if acf[0] <= 0:
        return float(n)
    m = max(2, n // 3)
    k = np.arange(1, m)
    total = float(np.sum((1.0 - k / m) * acf[1:m] / acf[0]))
    return float(max(1.0, min(n, n / max(1.0 + 2.0 * total, 1e-3))))


def window_means(data: ExcitationData, windows, roll_hz: float | None,
                 max_missing_share: float = 0.99) -> list[WindowMean]:
    """Plateau means of y with the roll tone and a linear drift fitted out.

    A plateau where more than 1 - ``max_missing_share`` of the samples lack a valid
    reading (NaN: a lost laser reading) raises IdentificationError naming the sensor.
    """
    t = data.time_s
    out = []
    for w in windows:
        sel = (t >= w.start_s) & (t < w.end_s)
        y = data.displacement_m[sel]
        ts = t[sel]
        good = np.all(np.isfinite(y), axis=1)
        if good.size and good.sum() < max_missing_share * good.size:
            bad = [i + 1 for i in range(y.shape[1]) if not np.all(np.isfinite(y[:, i]))]
            first = float(ts[np.flatnonzero(~good)[0]])
            raise IdentificationError(
                f'sensor(s) {", ".join(map(str, bad))} read no valid gap for '
                f'{100 * (1 - good.mean()):.0f} % of the plateau {w.start_s:.2f}-'
                f'{w.end_s:.2f} s (first at {first:.3f} s): a sensor fault during the test; '
                'repeat the commissioning with every sensor working')
        if good.sum() < 16:
            continue
        y, ts = y[good], ts[good]
        tm = 0.5 * (w.start_s + w.end_s)
        cols = [np.ones_like(ts), ts - tm]
        if roll_hz:
            ph = 2 * np.pi * roll_hz * ts
            cols += [np.sin(ph), np.cos(ph)]
        x = np.column_stack(cols)
        coef, *_ = np.linalg.lstsq(x, y, rcond=None)
        resid = y - x @ coef
        xtx_inv = np.linalg.inv(x.T @ x)[0, 0]
        dof = max(len(ts) - x.shape[1], 1)
        var = np.empty(y.shape[1])
        for i in range(y.shape[1]):
            s2 = float(resid[:, i] @ resid[:, i]) / dof
            var[i] = s2 * xtx_inv * len(ts) / _effective_samples(resid[:, i])
        sd = resid.std(axis=0)
        corr = np.corrcoef(resid.T) if np.all(sd > 0) else np.eye(y.shape[1])
        cov = corr * np.sqrt(np.outer(var, var))
        force = np.asarray(w.force_n, dtype=float)
        if data.command_n is not None:
            cmd = data.command_n[sel][good]
            cmd = np.where(np.isfinite(cmd), cmd, 0.0)
            force = force + cmd.mean(axis=0)
        excited = np.flatnonzero(np.abs(np.asarray(w.force_n)) > 0)
        actuator = int(excited[np.argmax(np.abs(np.asarray(w.force_n))[excited])]) + 1 \
            if excited.size else None
        out.append(WindowMean(w, coef[0], var, cov, force, actuator))
    return out


def _group_by_tension(means, rtol: float = 0.01) -> list[list[WindowMean]]:
    groups: list[list[WindowMean]] = []
    for m in sorted(means, key=lambda m: m.window.tension_n):
        if groups and abs(m.window.tension_n - groups[-1][0].window.tension_n) <= \
                rtol * groups[-1][0].window.tension_n:
            groups[-1].append(m)
        else:
            groups.append([m])
    for g in groups:
        g.sort(key=lambda m: m.window.start_s)
    return groups


def _segments(means) -> list[int]:
    """Segment index per plateau: one per run of one actuator's excitation (a zero
    plateau belongs to the run before it, or the one after it at the start)."""
    labels = [m.actuator for m in means]
    filled, last = [], None
    for a in labels:
        last = a if a is not None else last
        filled.append(last)
    nxt = next((a for a in labels if a is not None), None)
    filled = [nxt if a is None else a for a in filled]
    seg, out, prev = -1, [], object()
    for a in filled:
        if a != prev:
            seg += 1
            prev = a
        out.append(seg)
    return out


def estimate_dc_gain(data: ExcitationData, roll_hz: float | None = None,
                     settle_s: float = 0.3, n_actuators: int = 5,
                     tension_rtol: float = 0.01) -> list[GainEstimate]:
    """Measured DC gain g per tension reading with its uncertainty (module docstring).

    Per tension and output i a weighted least-squares fit over the plateaus:
    mean y_i = c_segment + sum_j g_ij u_j + sum_j b_ij u_j |u_j|, with u the mean force
    (test force plus commands) of the plateau, weights 1 / var(mean y_i) and the
    covariance scaled by the reduced chi-square when it exceeds 1.  Raises
    IdentificationError when an actuator was not excited at a tension or there are too
    few plateaus.
    """
    if data.time_s.size < 2 or not any(any(c.force_n) for c in data.changes):
        raise IdentificationError('no test force in the record: the DC gain needs a test '
                                  'force on each actuator in turn (the commissioning '
                                  "scenario, the plant's test_force.n)")
    windows = plateau_windows(data, settle_s=settle_s)
    means = window_means(data, windows, roll_hz)
    if not means:
        raise IdentificationError('no plateau of constant test force and tension long enough '
                                  f'(>= {settle_s + 0.3:g} s after a change) in the record')
    results = []
    for group in _group_by_tension(means, tension_rtol):
        tension = float(np.median([m.window.tension_n for m in group]))
        excited = {m.actuator for m in group if m.actuator is not None}
        missing = [j for j in range(1, n_actuators + 1) if j not in excited]
        if missing:
            if not excited:
                continue  # a quiet stretch at a tension without steps
            raise IdentificationError(
                f'at the tension reading {tension:.0f} N no test force on actuator(s) '
                f'{", ".join(map(str, missing))}: the columns of g for them cannot be '
                'measured; excite each actuator in turn at every tension')
        segs = _segments(group)
        n_seg = max(segs) + 1
        u = np.array([m.force_n for m in group])
        levels = [np.unique(np.round(np.abs([m.window.force_n[j] for m in group
                                             if m.actuator == j + 1]), 6))
                  for j in range(n_actuators)]
        quad = [j for j in range(n_actuators) if levels[j].size >= 2
                and levels[j].max() >= 1.3 * levels[j].min()]
        x = np.zeros((len(group), n_seg + n_actuators + len(quad)))
        x[np.arange(len(group)), segs] = 1.0
        x[:, n_seg:n_seg + n_actuators] = u
        for q, j in enumerate(quad):
            x[:, n_seg + n_actuators + q] = u[:, j] * np.abs(u[:, j])
        dof = len(group) - x.shape[1]
        if dof < 1:
            raise IdentificationError(
                f'at {tension:.0f} N only {len(group)} plateaus for {x.shape[1]} unknowns: '
                'give each actuator at least two force levels besides zero')
        n = n_actuators
        y = np.array([m.mean_m for m in group])  # (windows, outputs)
        var = np.maximum(np.array([m.var_m2 for m in group]), 1e-30)
        cov_w = np.array([m.cov_m2 for m in group])  # (windows, n, n)
        weight = 1.0 / var.mean(axis=1)  # one weight per plateau, shared by the outputs
        xw = x * weight[:, None]
        normal_inv = np.linalg.pinv(x.T @ xw)
        b = normal_inv @ xw.T  # (p, windows): coef = b @ y
        coef = b @ y
        resid = y - x @ coef
        chi2 = np.sum(resid ** 2 / var, axis=0) / dof
        inflate = np.sqrt(np.maximum(1.0, chi2))
        g = coef[n_seg:n_seg + n].T  # g[i, j]: output i, actuator j
        bg = b[n_seg:n_seg + n]  # rows of b giving g's columns
        cov = np.einsum('jw,wik,lw->ijkl', bg, cov_w, bg)  # cov(g_ij, g_kl)
        cov *= np.einsum('i,k->ik', inflate, inflate)[:, None, :, None]
        cov = cov.reshape(n * n, n * n)
        sym = np.zeros((n * n, n * n))
        for i in range(n):
            for j in range(n):
                sym[i * n + j, i * n + j] += 0.5
                sym[i * n + j, j * n + i] += 0.5
        cov_sym = sym @ cov @ sym.T
        g_sym = 0.5 * (g + g.T)
        sig = np.sqrt(np.diag(cov)).reshape(n, n)
        sig_sym = np.sqrt(np.diag(cov_sym)).reshape(n, n)
        transpose = np.eye(n * n)[[j * n + i for i in range(n) for j in range(n)]]
        antisym = np.eye(n * n) - transpose  # vec(g) -> vec(g - g^T)
        diff_var = np.diag(antisym @ cov @ antisym.T).reshape(n, n)
        off = ~np.eye(n, dtype=bool)
        recip = float(np.max(np.abs(g - g.T)[off] / np.sqrt(np.maximum(diff_var[off], 1e-40))))
        nonlin = np.zeros(n)
        f_max = np.array([lv.max() if lv.size else 0.0 for lv in levels])
        for q, j in enumerate(quad):
            if g[j, j] != 0:
                nonlin[j] = coef[n_seg + n + q, j] * f_max[j] / g[j, j]
        y_all = np.array([m.mean_m for m in group])
        results.append(GainEstimate(
            tension_reading_n=tension, g=g, sigma=sig, g_sym=g_sym, sigma_sym=sig_sym,
            n_windows=len(group), chi2=chi2, nonlinearity=nonlin, reciprocity=recip,
            max_force_n=float(np.max(np.abs([m.window.force_n for m in group]))),
            max_displacement_m=float(np.max(np.abs(y_all - np.median(y_all, axis=0)))),
            covariance=cov_sym, windows=group))
    if not results:
        raise IdentificationError('no plateau of test force at a steady tension: the record '
                                  'has no usable excitation (run the commissioning '
                                  'scenario)')
    return results


def k_crit_with_sigma(g: np.ndarray, covariance: np.ndarray) -> tuple[float, float]:
    """K_crit = 1/lambda_max(g) [N/m] (eq. 50) and its standard uncertainty [N/m].

    First order: d lambda = v^T dg v, with ``covariance`` that of vec(g) (row-major,
    n^2 x n^2, e.g. GainEstimate.covariance), or an (n, n) array of independent
    standard uncertainties.
    """
    g = 0.5 * (np.asarray(g) + np.asarray(g).T)
    n = g.shape[0]
    vals, vecs = np.linalg.eigh(g)
    lam, v = vals[-1], vecs[:, -1]
    if lam <= 0:
        raise IdentificationError('the measured g has no positive eigenvalue: no gain limit')
    cov = np.asarray(covariance, dtype=float)
    if cov.shape == (n, n):
        cov = np.diag(cov.ravel() ** 2)
    a = np.outer(v, v).ravel()
    var = float(a @ cov @ a)
    return float(1.0 / lam), float(math.sqrt(max(var, 0.0)) / lam ** 2)


# --- modes ------------------------------------------------------------------------------

@dataclass(frozen=True)
class IdentifiedMode:
    """A pole seen at the sensors: frequency [Hz], damping ratio, their spread over the
    model orders, the sensor shape (real part, max-normalized), and how many of the
    model orders found it."""

    frequency_hz: float
    damping: float
    frequency_sigma_hz: float
    damping_sigma: float
    shape: tuple
    support: float
    harmonic: bool  # damping below 0.5 %: a forced tone (the roll), not a strip mode


def ssi_modes(y: np.ndarray, sample_rate_hz: float, f_band=(3.0, 60.0),
              orders=tuple(range(12, 43, 3)), decimate_to_hz: float = 200.0,
              min_support: float = 0.8) -> list[IdentifiedMode]:
    """Natural frequencies and damping ratios from output-only data (SSI-COV).

    The outputs (n, l) are low-passed and decimated to ``decimate_to_hz``; the block
    Toeplitz matrix of their covariances is factored by SVD, the system matrix of each
    model order comes from the shift of the observability matrix, and poles that recur
    within 1 % in frequency over at least ``min_support`` of the orders are kept
    (a stabilization diagram, condensed).  Raises IdentificationError for too short data.
    """
    import scipy.signal as sig
    y = np.asarray(y, dtype=float)
    y = y[np.all(np.isfinite(y), axis=1)]
    q = max(1, int(round(sample_rate_hz / decimate_to_hz)))
    if q > 1:
        sos = sig.butter(8, 0.8 * 0.5 * sample_rate_hz / q, fs=sample_rate_hz, output='sos')
        y = sig.sosfiltfilt(sos, y, axis=0)[::q]
    fs = sample_rate_hz / q
    y = y - y.mean(axis=0)
    n, n_out = y.shape
    lags = max(int(math.ceil(max(orders) / n_out)) + 1, int(math.ceil(1.5 * fs / f_band[0])))
    if n < 10 * lags:
        raise IdentificationError(f'the quiet stretch has {n / fs:.1f} s of data; the modes '
                                  f'need at least {10 * lags / fs:.1f} s')
    scale = y.std(axis=0)
    scale[scale == 0] = 1.0
    y = y / scale
    r = [y[k:].T @ y[:n - k] / (n - k) for k in range(1, 2 * lags + 1)]
    toeplitz = np.block([[r[lags + p - c - 1] for c in range(lags)] for p in range(lags)])
    u, s, _ = np.linalg.svd(toeplitz)
    poles = []  # (f, zeta, shape, order)
    for order in orders:
        obs = u[:, :order] * np.sqrt(s[:order])
        a, *_ = np.linalg.lstsq(obs[:-n_out], obs[n_out:], rcond=None)
        mu, phi = np.linalg.eig(a)
        shapes = (obs[:n_out] @ phi) * scale[:, None]
        with np.errstate(divide='ignore', invalid='ignore'):
            lam = np.log(mu) * fs
        for k in range(mu.size):
            if not np.isfinite(lam[k]) or lam[k].imag <= 0:
                continue
            f = abs(lam[k]) / (2 * np.pi)
            zeta = -lam[k].real / abs(lam[k])
            if f_band[0] <= f <= f_band[1] and 0 < zeta < 0.2:
                sh = shapes[:, k]
                sh = sh * np.exp(-1j * np.angle(sh[np.argmax(np.abs(sh))]))
                poles.append((f, zeta, np.real(sh) / np.abs(sh).max(), order))
    poles.sort(key=lambda p: p[0])
    clusters: list[list] = []
    for p in poles:
        if clusters and abs(p[0] - clusters[-1][-1][0]) <= 0.01 * p[0]:
            clusters[-1].append(p)
        else:
            clusters.append([p])
    out = []
    for c in clusters:
        support = len({p[3] for p in c}) / len(orders)
        if support < min_support:
            continue
        f = np.array([p[0] for p in c])
        z = np.array([p[1] for p in c])
        best = c[int(np.argmin(np.abs(f - np.median(f))))]
        zeta = float(np.median(z))
        out.append(IdentifiedMode(float(np.median(f)), zeta, float(f.std()), float(z.std()),
                                  tuple(float(v) for v in best[2]), float(support),
                                  zeta < 0.005))
    return out


def quiet_windows(data: ExcitationData, min_s: float = 3.0, settle_s: float = 1.0):
    """Stretches with zero test force for at least ``min_s`` [s] (after ``settle_s``)."""
    return [w for w in plateau_windows(data, settle_s=settle_s, min_s=min_s)
            if not any(w.force_n)]


# --- fit of the physical corrections ----------------------------------------------------

@dataclass
class CalibrationFit:
    """Result of :func:`fit_calibration`: the calibration and the fit's figures."""

    calibration: ModelCalibration
    covariance: np.ndarray  # of (k_1..k_n [N/m], tension scale, thickness scale)
    chi2: float  # reduced chi-square of the g residuals
    residual_rel: float  # max |g_meas - g_cal| / max |g_meas| over all tensions
    correlation: np.ndarray
    names: tuple


def model_dc_gain(params: StripParameters, reading_n: float, k_neg, tension_scale: float,
                  thickness_scale: float, tension_offset_n: float = 0.0,
                  cache: dict | None = None) -> np.ndarray:
    """DC gain of the corrected model (strip_model.calibration) at a tension reading [N].

    ``cache`` may hold the strip's g per (tension, scales): k_j enters through Woodbury
    only, so a fit varying k_j does not factor K again."""
    key = (reading_n, tension_scale, thickness_scale, tension_offset_n)
    g = None if cache is None else cache.get(key)
    if g is None:
        model = build_fe_model(params)
        t_true = (reading_n - tension_offset_n) / tension_scale
        lu = model.factorize(t_true, bending_scale=thickness_scale ** 3)
        g = model.outputs @ lu.solve(model.inputs)
        g = 0.5 * (g + g.T)
        if cache is not None:
            if len(cache) > 256:
                cache.clear()
            cache[key] = g
    return with_negative_stiffness(g, k_neg)


OFFSET_LIMIT_N = 1.0e4
"""Largest tension-reading offset a fit may find [N] (the calibration file's range)."""


def fit_calibration(estimates: list[GainEstimate], params: StripParameters,
                    k_neg_model, source: dict | None = None,
                    tension_offset_n: float = 0.0, fit_offset: bool = False) -> CalibrationFit:
    """Fit k_j (per actuator), the tension-reading scale and the thickness scale to the
    measured g at every tension (weighted least squares on the independent entries of
    the symmetric g; covariance from the Jacobian, scaled by the reduced chi-square
    when it exceeds 1).  ``params`` is the nominal strip (the coil as the line knows it),
    ``k_neg_model`` the negative stiffness the nominal model assumed [N/m].  The
    tension-reading offset [N] is held at ``tension_offset_n``, or fitted with
    ``fit_offset`` (g at two tensions at least; strip-bag identify asks for three), its
    uncertainty then in the calibration's ``tension_reading_offset_sigma_n``.
    """
    from scipy.optimize import least_squares
    n = params.n_actuators
    k0 = np.broadcast_to(np.asarray(k_neg_model, dtype=float), (n,)).copy()
    iu = np.triu_indices(n)
    flat = iu[0] * n + iu[1]
    meas = []
    for e in estimates:
        cov = e.covariance[np.ix_(flat, flat)] if e.covariance is not None else \
            np.diag(e.sigma_sym[iu] ** 2)
        chol = np.linalg.cholesky(cov + 1e-12 * np.diag(np.diag(cov)))
        meas.append((e.tension_reading_n, e.g_sym[iu], np.linalg.inv(chol)))
    n_data = sum(m[1].size for m in meas)
    if fit_offset and len({round(m[0]) for m in meas}) < 2:
        raise IdentificationError('the tension-reading offset needs g at two tensions at '
                                  'least (it is the scale at one)')
    names = tuple(f'k_{j + 1}' for j in range(n)) + ('tension_reading_scale',
                                                     'thickness_scale')
    if fit_offset:
        names += ('tension_reading_offset_n',)

    cache: dict = {}
    # the offset enters as a fraction of the mean reading (steps and scale like s's)
    t_ref = float(np.mean([m[0] for m in meas]))

    def residual(theta):
        k, s, r = theta[:n], theta[n], theta[n + 1]
        o = theta[n + 2] * t_ref if fit_offset else tension_offset_n
        out = []
        for t, g, whiten in meas:
            gm = model_dc_gain(params, t, k, s, r, o, cache)[iu]
            out.append(whiten @ (g - gm))
        return np.concatenate(out)

    extra = [float(tension_offset_n) / t_ref] if fit_offset else []
    bound = [OFFSET_LIMIT_N / t_ref] * len(extra)
    x0 = np.concatenate([k0, [1.0, 1.0], extra])
    lower = np.concatenate([np.full(n, -5e3), [0.5, 0.5], np.negative(bound)])
    upper = np.concatenate([np.full(n, 2e4), [2.0, 2.0], bound])
    try:
        sol = least_squares(residual, x0, bounds=(lower, upper),
                            x_scale=np.concatenate([np.full(n, 100.0), [0.01, 0.01],
                                                    [0.01] * len(extra)]),
                            diff_step=1e-5, xtol=1e-10, ftol=1e-10)
    except ValueError as exc:  # the model buckles for some trial parameters
        raise IdentificationError(f'the model fit failed: {exc}') from None
    dof = max(n_data - x0.size, 1)
    chi2 = float(sol.fun @ sol.fun) / dof
    jac = sol.jac
    cov = np.linalg.pinv(jac.T @ jac) * max(1.0, chi2)
    if fit_offset:  # back to N
        to_n = np.ones(x0.size)
        to_n[n + 2] = t_ref
        cov = cov * np.outer(to_n, to_n)
    sd = np.sqrt(np.diag(cov))
    corr = cov / np.outer(sd, sd)
    k, s, r = sol.x[:n], float(sol.x[n]), float(sol.x[n + 1])
    if fit_offset:
        tension_offset_n = float(sol.x[n + 2]) * t_ref
    worst = 0.0
    checks = []
    for e in estimates:
        gc = model_dc_gain(params, e.tension_reading_n, k, s, r, tension_offset_n)
        worst = max(worst, float(np.abs(e.g_sym - gc).max() / np.abs(e.g_sym).max()))
        km, ks = k_crit_with_sigma(e.g_sym, e.covariance)
        k_nom = k_crit_equal(model_dc_gain(params, e.tension_reading_n, k0, 1.0, 1.0))
        checks.append({'tension_reading_n': round(e.tension_reading_n, 3),
                       'k_crit_measured_n_per_m': round(km, 3),
                       'k_crit_measured_sigma_n_per_m': round(ks, 3),
                       'k_crit_calibrated_n_per_m': round(k_crit_equal(gc), 3),
                       'k_crit_nominal_n_per_m': round(k_nom, 3)})
    cal = ModelCalibration(
        negative_stiffness_n_per_m=tuple(float(v) for v in k),
        tension_reading_scale=s, tension_reading_offset_n=float(tension_offset_n),
        thickness_scale=r,
        negative_stiffness_sigma_n_per_m=tuple(float(v) for v in sd[:n]),
        tension_reading_scale_sigma=float(sd[n]), thickness_scale_sigma=float(sd[n + 1]),
        tension_reading_offset_sigma_n=float(sd[n + 2]) if fit_offset else 0.0,
        nominal={'width_m': params.width_m, 'thickness_m': params.thickness_m,
                 'negative_stiffness_n_per_m': [float(v) for v in k0],
                 'actuator_offsets_m': list(params.actuator_offsets_m)},
        source=dict(source or {}), checks=checks)
    return CalibrationFit(cal, cov, chi2, worst, corr, names)


# --- the commissioning test -------------------------------------------------------------

@dataclass(frozen=True)
class CommissioningPlan:
    """Settings of the commissioning test (docs/commissioning.md); SI units.

    At each tension: a ramp to it, ``settle_s``, a quiet stretch ``quiet_s`` with no
    test force, then each actuator in turn through the levels ``levels`` x ``force_n``
    (each held ``dwell_s``, edges raised cosines of ``ramp_s``) and back to zero.
    """

    tensions_n: tuple = tuple(kgf * 9.80665 for kgf in (600.0, 900.0, 1300.0))
    force_n: float = 1.0
    levels: tuple = (1.0, -1.0, 2.0, -2.0, 0.0)
    dwell_s: float = 2.0
    ramp_s: float = 0.3
    quiet_s: float = 20.0
    settle_s: float = 2.0
    tension_ramp_s: float = 2.0
    n_actuators: int = 5
    start_s: float = 1.0

    @property
    def max_force_n(self) -> float:
        return self.force_n * max(abs(v) for v in self.levels)

    def timeline(self):
        """(tension steps [(at_s, tension_n, ramp_s)], test-force changes, duration_s)."""
        t = self.start_s
        tensions, changes = [], [ForceChange(0.0, (0.0,) * self.n_actuators, self.ramp_s)]
        for i, tension in enumerate(self.tensions_n):
            if i > 0:
                tensions.append((t, tension, self.tension_ramp_s))
                t += self.tension_ramp_s
            t += self.settle_s + self.quiet_s
            for j in range(self.n_actuators):
                for level in self.levels:
                    force = [0.0] * self.n_actuators
                    force[j] = level * self.force_n
                    changes.append(ForceChange(round(t, 6), tuple(force), self.ramp_s))
                    t += self.dwell_s
            changes.append(ForceChange(round(t, 6), (0.0,) * self.n_actuators,
                                           self.ramp_s))
            t += self.dwell_s
        return tensions, changes, round(t + 1.0, 6)

    def scenario(self, name: str = 'commissioning', description: str = '',
                 ambient_air_knife: bool = True) -> dict:
        """The plan as a strip-line scenario mapping (strip_line.scenario).

        Start parameters: PPF and flatness off at the controllers, the gain scheduler at
        its lowest margin (0.01: 1 % of the model's limit; its guard keeps watching) on
        the paper's gain-only schedule (``tuning: paper``: no filter, tone rejection or
        path tables sent to the controllers while the model is measured),
        the plant's test-force edges; ``ambient_air_knife`` turns the simulated air knife
        on (the excitation the quiet stretches need to show the modes; a real line has
        its own).
        """
        tensions, changes, duration = self.timeline()
        plant = {'test_force.ramp_s': self.ramp_s}
        if ambient_air_knife:
            plant['air_knife.enabled'] = True
        start = {'strip_sim': plant,
                 'strip_ppf_controller': {'k_ppf': 0.0, 'k_int': 0.0},
                 # the model is what commissioning measures: no model-based tension check
                 'gain_scheduler': {'margin': 0.01, 'tuning': 'paper',
                                    'tension_check.enabled': False}}
        events = [{'at_s': 0.0, 'log': 'commissioning: control off (scheduler margin 0.01, '
                   f'k_int 0), test force edges {self.ramp_s:g} s'}]
        steps = sorted([(c.time_s, 'force', c) for c in changes[1:]]
                       + [(at, 'tension', (tn, r)) for at, tn, r in tensions],
                       key=lambda e: (e[0], e[1] != 'tension'))
        for at, kind, item in steps:
            if kind == 'tension':
                events.append({'at_s': at, 'tension_n': round(item[0], 3),
                               'ramp_s': item[1],
                               'log': f'tension to {item[0] / 9.80665:.0f} kgf'})
            else:
                ev = {'at_s': at, 'set': {'plant': {'test_force.n': list(item.force_n)}}}
                nz = [(j + 1, f) for j, f in enumerate(item.force_n) if f]
                if nz and nz[0][1] == self.levels[0] * self.force_n:
                    ev['log'] = f'test force on actuator {nz[0][0]}'
                events.append(ev)
        out = {'name': name}
        if description:
            out['description'] = description
        out.update({'duration_s': duration, 'initial_tension_n': round(self.tensions_n[0], 3),
                    'parameters': start, 'events': events})
        return out


def simulate_commissioning(sim, plan: CommissioningPlan) -> ExcitationData:
    """Run ``plan`` on a :class:`strip_model.simulation.StripSimulation` with control off
    (what strip-line does with the commissioning scenario, without ROS) and return the
    record: measured y = g0 - gap, the test-force changes and what the plant's tension
    meter reads (``tension_reading_scale`` x true + offset: its own settings).  The
    simulation's noise, roll tone and mismatch stay as set.
    """
    tensions, changes, duration = plan.timeline()
    dt = sim.config.sample_period_s
    g0 = sim.config.nominal_gap_m
    sim.update_settings(test_force_ramp_s=plan.ramp_s)
    n = int(round(duration / dt))
    t = np.zeros(n)
    y = np.zeros((n, sim.n_act))
    sim.set_tension(plan.tensions_n[0])
    readings = [(0.0, sim.tension_reading_n)]
    current, ramp, i_change, i_tension = plan.tensions_n[0], None, 1, 0
    for k in range(n):
        now = sim.time_s
        while i_change < len(changes) and changes[i_change].time_s <= now + 1e-9:
            sim.update_settings(test_force_n=changes[i_change].force_n)
            i_change += 1
        if i_tension < len(tensions) and tensions[i_tension][0] <= now + 1e-9:
            at, target, length = tensions[i_tension]
            ramp = (at, current, target, length)
            i_tension += 1
        if ramp is not None:
            w = 1.0 if ramp[3] <= 0 else min(1.0, (now - ramp[0]) / ramp[3])
            if k % 10 == 0 or w >= 1.0:
                sim.set_tension(ramp[1] + w * (ramp[2] - ramp[1]))
                readings.append((now, sim.tension_reading_n))
            if w >= 1.0:
                current, ramp = ramp[2], None
        sample = sim.step()
        t[k] = sample.time_s
        y[k] = g0 - sample.gaps_m
    return ExcitationData(t, y, None, changes, readings)


def model_modes(params: StripParameters, tension_n: float, k_neg=0.0,
                thickness_scale: float = 1.0, n_modes: int = 12,
                visibility: float = 0.05) -> list[tuple[float, float]]:
    """Modes of the (corrected) model seen at the sensors: [(frequency [Hz], damping)].

    K = r^3 K_bend + T K_geo - B diag(k) B^T, M = r M (r = thickness_scale, T the true
    tension [N]); damping of the simulator's Rayleigh model, beta omega / 2.  A mode
    counts as seen when its largest sensor amplitude is ``visibility`` of its peak.
    """
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla
    from .krylov import DEFAULT_BETA
    from .modal import LABEL_GRID, _grid_operator
    model = build_fe_model(params)
    k = np.broadcast_to(np.asarray(k_neg, dtype=float), (params.n_actuators,))
    b = sp.csc_matrix(model.inputs)
    stiff = (thickness_scale ** 3 * model.bending + tension_n * model.geometric
             - b @ sp.diags(k) @ b.T).tocsc()
    vals, vecs = spla.eigsh(stiff, k=n_modes, M=thickness_scale * model.mass, sigma=0.0,
                            which='LM')
    order = np.argsort(vals)
    vals, vecs = vals[order], vecs[:, order]
    grid, _ = _grid_operator(model, *LABEL_GRID)
    seen = np.abs(model.outputs @ vecs).max(axis=0) / np.abs(grid @ vecs).max(axis=0)
    out = []
    for lam, s in zip(vals, seen):
        if lam > 0 and s >= visibility:
            w = math.sqrt(lam)
            out.append((w / (2 * math.pi), 0.5 * DEFAULT_BETA * w))
    return out
