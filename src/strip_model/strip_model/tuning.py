"""Broadband PPF tuning: the filter and gain that minimise the strip's vibration (issue 15).

The paper's tuning (w_f = 5 Hz, xi_f = 0.7, K = 0.8 K_crit) sits below the first mode:
it softens the strip statically and damps the resonances little.  Here the filter
frequency w_f / 2 pi, its damping xi_f and the gain K_PPF are chosen per tension (and
coil) to minimise the closed-loop broadband vibration

    J = mean_i integral_0^f_max |T_i(e^{j 2 pi f dt})|^2 df,   T = (I - P C)^-1 P 1

for a force with a flat PSD entering equally at the five actuators (the same force at
all five actuator positions), against control off (C = 0):
``broadband_db`` = 10 log10(J_closed / J_open).  P(z) is the sampled strip (the reduced
model of :mod:`strip_model.krylov`, exact zero-order hold over the scan time dt: the
force held over a sample, the gaps read at its end) and C(z) the discrete controller the
line runs (:class:`strip_model.control.ChannelController`: the DC-matched PPF filter of
eqs. 64-65 times K_PPF and the backward-Euler integral of eq. 66), so the prediction is
exact for the sampled loop a time simulation steps.

Stability is still decided by the DC-gain condition (eqs. 49-50): K_PPF <= margin K_crit
with K_crit the limit the gain schedule uses (K_crit - k_neg with biased magnets), and
every tuning is checked on the sampled closed loop too (spectral radius < 1).  With the
PPF alone the sampled loop loses stability within 1 % of K_crit whatever the filter;
the flatness integrator lowers that a little (Fig. 11), the margin covers it.

Equal gains across the channels: the same search with independent edge, inner and
centre gains (:func:`unequal_gain_improvement`) gains less than 0.01 dB at 600 and
1300 kgf (``strip-model tune --compare-unequal``), so the DC condition is used in its
simplest form, K < K_crit.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, field

import numpy as np
import scipy.linalg as sla

from .control import ppf_discrete
from .krylov import DEFAULT_BETA, DEFAULT_Q, ReducedStripModel, reduce
from .params import StripParameters, kgf_to_n, n_to_kgf, validate_tension

PAPER_FILTER_HZ = 5.0
PAPER_DAMPING = 0.7
"""The paper's PPF filter (section 5.2): 5 Hz, xi_f = 0.7; K = margin K_crit."""

TUNINGS = ('broadband', 'paper')
"""``broadband``: this module's optimum; ``paper``: the paper's filter at margin K_crit."""

FILTER_HZ_RANGE = (1.0, 60.0)
DAMPING_RANGE = (0.05, 0.95)


def _positive(name: str, value, high: float = math.inf) -> float:
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ValueError(f'{name} must be a number, got {value!r}') from None
    if not math.isfinite(value) or not 0 < value <= high:
        raise ValueError(f'{name} must be in (0, {high:g}], got {value!r}')
    return value


@dataclass(frozen=True)
class BandSettings:
    """What the tuning minimises and with which controller (SI units).

    ``f_max_hz`` upper end of the band (0 to f_max), ``resolution_hz`` finest spacing of
    the frequency grid (the first resonances are 0.3 Hz wide at 600 kgf; this grid
    integrates J within 0.01 dB of a uniform 0.01 Hz one at 400-1500 kgf), ``dt_s`` the
    controllers' scan time, ``k_int`` the flatness integral gain [N/(m s)] run beside
    the PPF (the line's 5000).
    """

    f_max_hz: float = 50.0
    resolution_hz: float = 0.1
    dt_s: float = 1e-3
    k_int: float = 5000.0

    def __post_init__(self) -> None:
        dt = _positive('dt_s [s]', self.dt_s, 0.02)
        _positive('f_max_hz [Hz]', self.f_max_hz, 0.5 / dt)
        _positive('resolution_hz [Hz]', self.resolution_hz, self.f_max_hz / 10)
        if not math.isfinite(self.k_int) or not 0 <= self.k_int <= 1e6:
            raise ValueError(f'k_int must be in [0, 1e6] N/(m s), got {self.k_int!r}')

    @property
    def freqs_hz(self) -> np.ndarray:
        """The grid: ``resolution_hz`` up to 12 Hz (the lightly damped first modes), twice
        that to 25 Hz and five times above (Rayleigh damping widens the resonances as f^2)."""
        r, top = self.resolution_hz, self.f_max_hz
        parts = [np.arange(0.0, min(12.0, top), r), np.arange(12.0, min(25.0, top), 2 * r),
                 np.arange(25.0, top, 5 * r), [top]]
        f = np.concatenate(parts)
        return np.unique(np.round(f[f <= top], 9))


def _trapezoid_weights(freqs: np.ndarray) -> np.ndarray:
    w = np.empty_like(freqs)
    d = np.diff(freqs)
    w[0], w[-1] = d[0] / 2, d[-1] / 2
    w[1:-1] = (d[:-1] + d[1:]) / 2
    return w


class SampledStrip:
    """Sampled strip P(e^{j w dt}) at one tension on the band's grid, and the closed loop.

    Built from a reduced model (any basis: one tension, or shared by a tension range):
    every block of eq. (17) is diagonalized, each mode discretized exactly (ZOH) with
    its Rayleigh damping, and P (n_freq, n_out, n_act) summed mode by mode.  P(z) is
    eigendecomposed per frequency once, so the equal-gain closed loop
    (I - c(z) P)^-1 P 1 costs O(n_freq n_act^2) per evaluation.
    """

    def __init__(self, reduced: ReducedStripModel, tension_n: float, band: BandSettings,
                 n_act: int | None = None, negative_stiffness_n_per_m: float = 0.0,
                 modal: '_ModalForm | None' = None):
        self.tension_n = validate_tension(tension_n)
        self.band = band
        self.reduced = reduced
        self.n_act = n_act = int(n_act or reduced.n_outputs)
        self.k_neg = float(negative_stiffness_n_per_m)
        dt = band.dt_s
        freqs = band.freqs_hz
        self.freqs_hz = freqs
        self.weights = _trapezoid_weights(freqs)
        zi = self.zinv = np.exp(-2j * np.pi * freqs * dt)
        modal = modal or _ModalForm(reduced, n_act)
        ad, bd, c = modal.zoh(self.tension_n, dt)
        self._ad, self._bd, self._c, self._block = ad, bd, c, modal.block
        self._omega = modal.omega
        self.first_mode_hz = modal.first_mode_hz
        # scalar ZOH transfer of each mode (input -> displacement), in z^-1:
        # (bd0 z^-1 + (a01 bd1 - a11 bd0) z^-2) / (1 - tr z^-1 + det z^-2)
        tr = ad[:, 0, 0] + ad[:, 1, 1]
        det = ad[:, 0, 0] * ad[:, 1, 1] - ad[:, 0, 1] * ad[:, 1, 0]
        n1 = ad[:, 0, 1] * bd[:, 1] - ad[:, 1, 1] * bd[:, 0]
        zc, z2 = zi[:, None], (zi * zi)[:, None]
        h = (bd[None, :, 0] * zc + n1[None, :] * z2) / (1.0 - tr[None, :] * zc
                                                         + det[None, :] * z2)
        p = np.empty((freqs.size, n_act, n_act), dtype=complex)
        for j, sel in enumerate(modal.slices):
            p[:, :, j] = h[:, sel] @ c[:n_act, sel].T
        if self.k_neg:
            # biased magnets: force + k_neg y at every actuator (negative stiffness)
            p = np.linalg.solve(np.eye(n_act)[None] - self.k_neg * p, p)
        self.p = p
        lam, vec = np.linalg.eig(p)
        proj = np.linalg.solve(vec, np.ones((freqs.size, n_act, 1)))[:, :, 0]
        self._lam = lam
        self._weighted_vec = vec * (lam * proj)[:, None, :]  # T_i = sum_j this / (1 - c l_j)
        self.open_loop = self.band_power(np.zeros(freqs.size))

    def controller_response(self, filter_hz: float, damping: float, k_ppf) -> np.ndarray:
        """c(z) of one channel on the grid: K_PPF H_PPF(z) - k_int dt / (1 - z^-1) [N/m].

        ``k_ppf`` scalar, or one per channel (then shape (n_freq, n_act)).  The filter is
        the controller's DC-matched form (control.ppf_discrete), written out here.
        """
        if not (FILTER_HZ_RANGE[0] * 0.5 <= filter_hz <= 0.25 / self.band.dt_s
                and 0 < damping < 1):
            raise ValueError(f'filter {filter_hz!r} Hz / damping {damping!r} out of range')
        dt = self.band.dt_s
        w = 2 * math.pi * filter_hz
        decay = math.exp(-damping * w * dt)
        a1 = -2 * decay * math.cos(w * math.sqrt(1 - damping * damping) * dt)
        a2 = decay * decay
        zi = self.zinv
        h = ((1.0 + a1 + a2) * zi) / (1.0 + a1 * zi + a2 * zi * zi)
        k = np.asarray(k_ppf, dtype=float)
        c = h * k if k.ndim == 0 else h[:, None] * k[None, :]
        if self.band.k_int:
            integ = np.empty_like(zi)
            integ[0] = -1e30  # DC (z = 1): the integrator removes a static response
            integ[1:] = -self.band.k_int * dt / (1.0 - zi[1:])
            c = c + (integ if c.ndim == 1 else integ[:, None])
        return c

    def band_power(self, c: np.ndarray) -> float:
        """Mean over the sensors of integral |T_i|^2 df [m^2/N^2 Hz] for controller c."""
        if c.ndim == 1:  # equal channels: diagonal in P's eigenbasis
            t = np.einsum('fij,fj->fi', self._weighted_vec,
                          1.0 / (1.0 - c[:, None] * self._lam))
        else:
            lhs = np.eye(self.n_act)[None] - self.p * c[:, None, :]
            t = np.linalg.solve(lhs, self.p.sum(axis=2)[:, :, None])[:, :, 0]
        return float(self.weights @ (t.real ** 2 + t.imag ** 2).sum(axis=1)) / self.n_act

    def broadband_db(self, filter_hz: float, damping: float, k_ppf) -> float:
        """10 log10(J_closed / J_open) [dB] for this filter and gain (negative = better)."""
        c = self.controller_response(filter_hz, damping, k_ppf)
        return 10.0 * math.log10(self.band_power(c) / self.open_loop)

    # --- the sampled closed loop in state space ----------------------------------------
    def local_path(self, filter_hz: float, damping: float, k_ppf) -> np.ndarray:
        """[(I - P C)^-1 P]_ii on the grid: each channel's force to its own displacement
        with every PPF (and integral) loop closed [m/N], shape (n_freq, n_act)."""
        c = self.controller_response(filter_hz, damping, k_ppf)
        c = c[:, None] if c.ndim == 1 else c
        lhs = np.eye(self.n_act)[None] - self.p * c[:, None, :]
        return np.diagonal(np.linalg.solve(lhs, self.p), axis1=1, axis2=2)

    def closed_loop_matrix(self, filter_hz: float, damping: float, k_ppf,
                           tone: tuple | None = None) -> np.ndarray:
        """A of the sampled closed loop: modal ZOH strip, 5 PPF filters, 5 integrators and,
        with ``tone`` = (frequency [Hz], ToneSettings), 5 tone rejectors (control.ToneRejector
        in its linear range, at a fixed frequency: a resonator at e^{+-j w dt})."""
        n_act, dt = self.n_act, self.band.dt_s
        k = np.broadcast_to(np.asarray(k_ppf, dtype=float), (n_act,))
        # modal state scaled to [w eta, eta'] (entries of order 1: eigvals converges in
        # ~0.1 s instead of seconds)
        w = self._omega
        ad = self._ad.copy()
        ad[:, 0, 1] *= w
        ad[:, 1, 0] /= w
        bd = self._bd * np.column_stack([w, np.ones_like(w)])
        c = self._c[:n_act] / w[None, :]
        nm = ad.shape[0]
        a_p = np.zeros((2 * nm, 2 * nm))
        idx = 2 * np.arange(nm)
        a_p[idx, idx] = ad[:, 0, 0]
        a_p[idx, idx + 1] = ad[:, 0, 1]
        a_p[idx + 1, idx] = ad[:, 1, 0]
        a_p[idx + 1, idx + 1] = ad[:, 1, 1]
        b_p = np.zeros((2 * nm, n_act))
        b_p[idx, self._block] = bd[:, 0]
        b_p[idx + 1, self._block] = bd[:, 1]
        c_p = np.zeros((n_act, 2 * nm))
        c_p[:, idx] = c
        if self.k_neg:  # u_total = u + k_neg y: fold the magnets into the plant
            a_p = a_p + self.k_neg * b_p @ c_p
        num, den = ppf_discrete(2 * np.pi * filter_hz, damping, dt)
        b1, a1, a2 = num[1], den[1], den[2]
        n = 2 * nm
        # per channel: p[k] = b1 y[k-1] - a1 p[k-1] - a2 p[k-2]; states (y[k-1], p[k-1],
        # p[k-2]) are replaced by the filter's (p[k], p[k-1]) with p[k+1] = b1 y[k] - a1
        # p[k] - a2 p[k-1]; integrator i[k] = i[k-1] - k_int dt y[k]; u[k] = K p[k] + i[k]
        with_int = self.band.k_int > 0  # without it the integrators are not states
        size = n + (3 if with_int else 2) * n_act
        a = np.zeros((size, size))
        ip, iq, ii = n, n + n_act, n + 2 * n_act
        eye = np.eye(n_act)
        ki = self.band.k_int * dt
        # u[k] = K p[k] + i[k-1] - ki y[k]
        a[:n, :n] = a_p - b_p @ (ki * c_p)
        a[:n, ip:iq] = b_p * k[None, :]
        a[ip:iq, :n] = b1 * c_p
        a[ip:iq, ip:iq] = -a1 * eye
        a[ip:iq, iq:ii] = -a2 * eye
        a[iq:ii, ip:iq] = eye
        if with_int:
            a[:n, ii:] = b_p
            a[ii:, :n] = -ki * c_p
            a[ii:, ii:] = eye
        if tone is None:
            return a
        return _with_tone(a, b_p, c_p, n, n_act, dt, *tone)

    def spectral_radius(self, filter_hz: float, damping: float, k_ppf) -> float:
        """Largest |eigenvalue| of the sampled closed loop (< 1: stable)."""
        a = self.closed_loop_matrix(filter_hz, damping, k_ppf)
        return float(np.abs(np.linalg.eigvals(a)).max())


def _with_tone(a, b_p, c_p, n, n_act, dt, frequency_hz, settings) -> np.ndarray:
    """Append the tone rejectors' states to a sampled closed loop ``a``.

    Per channel (control.ToneRejector, linear range, fixed f): washout
    x[k] = h (x[k-1] + y[k] - y[k-1]), h = 1 / (1 + 2 pi f_w dt); rotated amplitude
    R[k] = Theta[k] e^{j psi[k]} = R[k-1] e^{j w dt} - mu x[k] with
    mu = 2 rate dt conj(G) / |G|^2; force Re R[k].  States (x, y, Re R, Im R)[k-1].
    """
    rot = complex(math.cos(2 * math.pi * frequency_hz * dt),
                  math.sin(2 * math.pi * frequency_hz * dt))
    s = settings
    path = [s.path(frequency_hz)] * n_act if not isinstance(s, (list, tuple)) else \
        [x.path(frequency_hz) for x in s]
    rate = s.rate_per_s if not isinstance(s, (list, tuple)) else s[0].rate_per_s
    washout = s.washout_hz if not isinstance(s, (list, tuple)) else s[0].washout_hz
    mu = np.array([2 * rate * dt * g.conjugate() / abs(g) ** 2 for g in path])
    h = 1.0 / (1.0 + 2 * math.pi * washout * dt)
    size0 = a.shape[0]
    size = size0 + 4 * n_act
    out = np.zeros((size, size))
    out[:size0, :size0] = a
    ix, iy, ir, im = (size0 + q * n_act for q in range(4))
    eye = np.eye(n_act)
    # rows in terms of the state at k (plant x[k], ..., tone states at k-1)
    x_row = np.zeros((n_act, size))  # washout x[k]
    x_row[:, :n] = h * c_p
    x_row[:, ix:iy] = h * eye
    x_row[:, iy:ir] = -h * eye
    r_re = np.zeros((n_act, size))  # R[k] = rot R[k-1] - mu x[k]
    r_im = np.zeros((n_act, size))
    r_re[:, ir:im] = rot.real * eye
    r_re[:, im:] = -rot.imag * eye
    r_im[:, ir:im] = rot.imag * eye
    r_im[:, im:] = rot.real * eye
    r_re -= mu.real[:, None] * x_row
    r_im -= mu.imag[:, None] * x_row
    out[ix:iy] = x_row
    out[iy:ir, :n] = c_p
    out[ir:im] = r_re
    out[im:] = r_im
    out[:n] += b_p @ r_re  # the tone force Re R[k] is part of u[k]
    return out


class _ModalForm:
    """The first n_act blocks of a reduced model in a form that diagonalizes fast.

    M_r,j = L L^T once (Cholesky); at a tension, L^-1 K_r,j(T) L^-T = Kb' + T Kg' is a
    standard symmetric eigenproblem.  ``slices`` index each block's modes.
    """

    def __init__(self, reduced: ReducedStripModel, n_act: int):
        self.reduced = reduced
        self._kb, self._kg, self._b, self._c, self.slices = [], [], [], [], []
        start = 0
        for j in range(n_act):
            low = np.linalg.cholesky(reduced.masses[j])
            inv = sla.solve_triangular(low, np.eye(low.shape[0]), lower=True)
            self._kb.append(inv @ reduced.bendings[j] @ inv.T)
            self._kg.append(inv @ reduced.geometrics[j] @ inv.T)
            self._b.append(inv @ reduced.inputs[j])
            self._c.append(reduced.outputs[j] @ inv.T)
            q = low.shape[0]
            self.slices.append(slice(start, start + q))
            start += q
        self.block = np.concatenate([np.full(sl.stop - sl.start, j)
                                     for j, sl in enumerate(self.slices)])
        self.first_mode_hz = math.nan
        self.omega = None

    def zoh(self, tension_n: float, dt: float):
        """Exact ZOH of every mode at T: (ad (m,2,2), bd (m,2), c (n_out, m)).

        Mode eta'' + d eta' + w^2 eta = b u with d = alpha + beta w^2 (Rayleigh): e^{A dt}
        = c0 I + c1 A from the two eigenvalues of A (closed form, vectorized), and
        Bd = A^-1 (e^{A dt} - I) [0; 1]; near-critical damping falls back to expm.
        """
        r = self.reduced
        w2s, gains, outs = [], [], []
        for kb, kg, b, c in zip(self._kb, self._kg, self._b, self._c):
            w2, phi = np.linalg.eigh(kb + tension_n * kg)
            if w2[0] <= 0:
                raise ValueError(f'reduced stiffness not positive definite at {tension_n:g} N')
            w2s.append(w2)
            gains.append(phi.T @ b)
            outs.append(c @ phi)
        w2 = np.concatenate(w2s)
        self.omega = np.sqrt(w2)
        self.first_mode_hz = float(self.omega.min() / (2 * math.pi))
        d = r.rayleigh_alpha + r.rayleigh_beta * w2
        root = np.sqrt((d * d - 4 * w2).astype(complex))
        lam1, lam2 = (-d + root) / 2, (-d - root) / 2
        e1, e2 = np.exp(lam1 * dt), np.exp(lam2 * dt)
        close = np.abs(root) < 1e-6 * np.sqrt(w2)
        diff = np.where(close, 1.0, root)
        c1 = np.real((e1 - e2) / diff)
        c0 = np.real((lam1 * e2 - lam2 * e1) / diff)
        ad = np.empty((w2.size, 2, 2))
        ad[:, 0, 0] = c0
        ad[:, 0, 1] = c1
        ad[:, 1, 0] = -w2 * c1
        ad[:, 1, 1] = c0 - d * c1
        bd = np.empty((w2.size, 2))
        bd[:, 0] = (1.0 - ad[:, 1, 1] - d * ad[:, 0, 1]) / w2
        bd[:, 1] = ad[:, 0, 1]
        for m in np.flatnonzero(close):  # critically damped: no closed form from two roots
            aug = np.array([[0.0, 1.0, 0.0], [-w2[m], -d[m], 1.0], [0.0, 0.0, 0.0]])
            e = sla.expm(aug * dt)
            ad[m], bd[m] = e[:2, :2], e[:2, 2]
        return ad, bd * np.concatenate(gains)[:, None], np.hstack(outs)


# --- the optimum ------------------------------------------------------------------------

@dataclass(frozen=True)
class Tuning:
    """One PPF tuning (SI units), what it is predicted to do and how it was found.

    ``k_ppf`` [N/m] (equal on every channel), ``k_crit`` [N/m] the DC limit it was bound
    by (K_crit - k_neg), ``predicted_broadband_db`` closed loop against control off
    (module docstring), ``sampled_spectral_radius`` of the sampled closed loop (< 1:
    stable; None when not checked), ``flatness`` the dB change when one parameter moves
    (filter frequency x0.9 / x1.1, damping -+0.1, gain x0.9 / x1.1 bounded by the margin).
    """

    method: str
    tension_n: float
    filter_frequency_hz: float
    filter_damping: float
    k_ppf: float
    k_crit: float
    margin: float
    predicted_broadband_db: float
    sampled_spectral_radius: float | None = None
    evaluations: int = 0
    compute_s: float = 0.0
    flatness: dict = field(default_factory=dict)

    @property
    def k_ratio(self) -> float:
        """K_PPF / K_crit."""
        return self.k_ppf / self.k_crit

    @property
    def stable(self) -> bool:
        """The DC condition (eq. 49) and, when checked, the sampled loop agree: stable."""
        dc_ok = self.k_ppf < self.k_crit
        return dc_ok and (self.sampled_spectral_radius is None
                          or self.sampled_spectral_radius < 1.0)

    def as_dict(self) -> dict:
        d = asdict(self)
        d['tension_kgf'] = n_to_kgf(self.tension_n)
        d['k_ratio'] = self.k_ratio
        return d


def paper_tuning(strip: SampledStrip, k_crit: float, margin: float) -> Tuning:
    """The paper's tuning (5 Hz, xi_f 0.7, K = margin K_crit) with its predicted dB."""
    k = margin * k_crit
    return Tuning('paper', strip.tension_n, PAPER_FILTER_HZ, PAPER_DAMPING, k, k_crit, margin,
                  strip.broadband_db(PAPER_FILTER_HZ, PAPER_DAMPING, k), evaluations=1)


def optimise(strip: SampledStrip, k_crit: float, margin: float,
             global_scan: bool = False) -> Tuning:
    """The broadband optimum (w_f, xi_f, K <= margin K_crit) on one sampled strip.

    A short scan picks the basin (the filter at 0.6-1.5 times the first mode's frequency;
    ``global_scan``: 2-40 Hz x two dampings x two gains, which finds the same optimum,
    tests/core/test_tuning.py), then Nelder-Mead in (log f, xi, K / (margin K_crit)) within
    FILTER_HZ_RANGE, DAMPING_RANGE and [0, 1].
    """
    from scipy.optimize import minimize

    k_crit = _positive('k_crit [N/m]', k_crit, 1e9)
    margin = _positive('margin', margin, 1.0)
    k_max = margin * k_crit
    started = time.perf_counter()
    count = [0]

    def cost(x):
        count[0] += 1
        return strip.broadband_db(math.exp(x[0]), x[1], x[2] * k_max)

    if global_scan:
        grid = [(math.log(f), xi, r) for f in np.geomspace(2.0, 40.0, 12)
                for xi in (0.3, 0.6) for r in (0.45, 0.9)]
    else:
        f1 = strip.first_mode_hz
        grid = [(math.log(min(max(a * f1, FILTER_HZ_RANGE[0]), FILTER_HZ_RANGE[1])), 0.45,
                 min(0.45 / margin, 1.0)) for a in (0.6, 0.8, 0.95, 1.15, 1.5)]
    x0 = min(grid, key=cost)
    lo = (math.log(FILTER_HZ_RANGE[0]), DAMPING_RANGE[0], 0.0)
    hi = (math.log(FILTER_HZ_RANGE[1]), DAMPING_RANGE[1], 1.0)
    simplex = [x0] + [tuple(v + (0.15 if i == j else 0.0) * (1 if v + 0.15 <= hi[i] else -1)
                            for j, v in enumerate(x0)) for i in range(3)]
    res = minimize(cost, x0, method='Nelder-Mead', bounds=list(zip(lo, hi)),
                   options={'xatol': 5e-3, 'fatol': 1e-3, 'maxfev': 400,
                            'initial_simplex': np.array(simplex)})
    f, xi, r = math.exp(res.x[0]), float(res.x[1]), float(res.x[2])
    return Tuning('broadband', strip.tension_n, f, xi, r * k_max, k_crit, margin,
                  float(res.fun), evaluations=count[0],
                  compute_s=time.perf_counter() - started)


def flatness(strip: SampledStrip, tuning: Tuning) -> dict:
    """dB change of the broadband figure when one parameter of the tuning moves."""
    f, xi, k = tuning.filter_frequency_hz, tuning.filter_damping, tuning.k_ppf
    k_max = tuning.margin * tuning.k_crit
    base = tuning.predicted_broadband_db

    def delta(**kw):
        args = {'filter_hz': f, 'damping': xi, 'k_ppf': k, **kw}
        return strip.broadband_db(**args) - base

    return {
        'filter_frequency_x0.9_db': delta(filter_hz=0.9 * f),
        'filter_frequency_x1.1_db': delta(filter_hz=1.1 * f),
        'filter_damping_-0.1_db': delta(damping=max(xi - 0.1, DAMPING_RANGE[0])),
        'filter_damping_+0.1_db': delta(damping=min(xi + 0.1, DAMPING_RANGE[1])),
        'k_ppf_x0.9_db': delta(k_ppf=0.9 * k),
        'k_ppf_x1.1_db': delta(k_ppf=min(1.1 * k, k_max)),
    }


class BroadbandTuner:
    """Tunings for one coil geometry: the FE model and one reduced basis for a tension
    range are built once (about 1 s), then each tension costs a sampled-strip build and
    an optimisation (bench/bench_tuning.py).

    ``tune(T, k_crit, margin)`` with the K_crit the gain schedule uses (the DC condition
    decides the bound); ``method='paper'`` gives the paper's tuning at the same bound.
    """

    def __init__(self, params: StripParameters | None = None,
                 band: BandSettings | None = None,
                 tension_range_n: tuple = (kgf_to_n(400.0), kgf_to_n(2000.0)),
                 negative_stiffness_n_per_m: float = 0.0, q: int = DEFAULT_Q,
                 reduced: ReducedStripModel | None = None):
        from .fem import build_fe_model
        self.params = params or StripParameters()
        self.band = band or BandSettings()
        self.k_neg = float(negative_stiffness_n_per_m)
        if not math.isfinite(self.k_neg) or self.k_neg < 0:
            raise ValueError(f'negative stiffness must be >= 0 N/m, got {self.k_neg!r}')
        lo, hi = (validate_tension(t) for t in tension_range_n)
        if reduced is None:
            model = build_fe_model(self.params)
            tensions = [lo, math.sqrt(lo * hi), hi]
            reduced = reduce(model, tensions, q=q, rayleigh_beta=DEFAULT_BETA)
        self.reduced = reduced
        self._modal = _ModalForm(reduced, self.params.n_actuators)
        self._strips: dict = {}

    def sampled(self, tension_n: float) -> SampledStrip:
        """The sampled strip at T [N] (the last few cached)."""
        hit = self._strips.get(tension_n)
        if hit is None:
            hit = SampledStrip(self.reduced, tension_n, self.band, self.params.n_actuators,
                               self.k_neg, self._modal)
            self._strips[tension_n] = hit
            while len(self._strips) > 8:
                self._strips.pop(next(iter(self._strips)))
        return hit

    def tune(self, tension_n: float, k_crit: float, margin: float,
             method: str = 'broadband', check_sampled: bool = True,
             with_flatness: bool = False) -> Tuning:
        """The tuning at tension T [N] for the limit K_crit [N/m] (already less k_neg)."""
        if method not in TUNINGS:
            raise ValueError(f'tuning must be one of {TUNINGS}, got {method!r}')
        started = time.perf_counter()
        strip = self.sampled(validate_tension(tension_n))
        if method == 'paper':
            result = paper_tuning(strip, k_crit, margin)
        else:
            result = optimise(strip, k_crit, margin)
        extra = {'compute_s': time.perf_counter() - started}
        if check_sampled:
            extra['sampled_spectral_radius'] = strip.spectral_radius(
                result.filter_frequency_hz, result.filter_damping, result.k_ppf)
        if with_flatness:
            extra['flatness'] = flatness(strip, result)
        return _replace(result, **extra)


def _replace(t: Tuning, **changes) -> Tuning:
    import dataclasses
    return dataclasses.replace(t, **changes)


def unequal_gain_improvement(strip: SampledStrip, g: np.ndarray, tuning: Tuning,
                             max_evaluations: int = 1500) -> dict:
    """What unequal gains would add: edge, inner and centre gains free (mirror symmetric),
    bounded by the unequal DC condition lambda_max(K^1/2 g K^1/2) <= margin (eq. 49),
    filter shared, Nelder-Mead from the equal optimum.  Returns the dB gained (<= 0 is
    better) and the gains [N/m]."""
    from scipy.optimize import minimize

    from .stability import loop_gain

    g = np.asarray(g, dtype=float)
    if strip.n_act != 5:
        raise ValueError('the unequal-gain comparison is written for five channels')
    margin = tuning.margin

    def gains(x):
        shape = np.exp(np.array([x[2], x[3], 0.0, x[3], x[2]]))
        return shape * (margin / loop_gain(g, shape)) * min(max(x[4], 0.0), 1.0)

    def cost(x):
        xi = min(max(x[1], DAMPING_RANGE[0]), DAMPING_RANGE[1])
        c = strip.controller_response(math.exp(x[0]), xi, gains(x))
        return 10.0 * math.log10(strip.band_power(c) / strip.open_loop)

    x0 = [math.log(tuning.filter_frequency_hz), tuning.filter_damping, 0.0, 0.0,
          tuning.k_ppf * loop_gain(g, np.ones(5)) / margin]
    equal = cost(x0)
    best = None
    for edge in (-0.5, 0.0, 0.5):
        res = minimize(cost, [*x0[:2], edge, 0.0, x0[4]], method='Nelder-Mead',
                       options={'maxfev': max_evaluations, 'xatol': 1e-3, 'fatol': 1e-4})
        if best is None or res.fun < best.fun:
            best = res
    return {'equal_db': equal, 'unequal_db': float(best.fun),
            'improvement_db': float(best.fun - equal), 'unequal_k_ppf': gains(best.x).tolist(),
            'unequal_filter_frequency_hz': math.exp(best.x[0]),
            'unequal_filter_damping': float(best.x[1])}


def simulated_broadband_db(sim, settings, duration_s: float = 14.0, cutoff_hz: float = 50.0,
                           taps: int = 4001, scale_n: float = 10.0) -> dict:
    """Time-domain check of ``predicted_broadband_db``, independent of this module's
    frequency-domain code: the core plant (simulation.StripSimulation, its own reduced
    basis and substeps) stepped with five ChannelControllers.

    The same force d[k] is added to the five commands and held over each sample: the
    impulse response of a linear-phase low-pass FIR (Kaiser window, ``cutoff_hz``), so
    sum_k |y[k]|^2 = integral |T(f)|^2 |F(f)|^2 df, flat over 0-cutoff: the energy ratio
    closed/open is the band-power ratio of the tuning, with no statistics involved.
    ``settings`` are the ChannelSettings (None: control off).  The plant's own
    disturbances and sensor noise must be off.  Returns the dB and the energies.
    """
    import scipy.signal as sig

    from .control import ChannelController

    dt = sim.config.sample_period_s
    fir = sig.firwin(taps, cutoff_hz, fs=1.0 / dt, window=('kaiser', 8.0)) * scale_n
    steps = int(round(duration_s / dt))
    if steps < taps:
        raise ValueError('duration_s must cover the FIR')
    n = sim.n_act
    channels = None if settings is None else [ChannelController(settings) for _ in range(n)]
    g0 = sim.config.nominal_gap_m
    sample = sim.current_sample()
    energy = np.zeros(n)
    peak_force = 0.0
    chans = list(range(1, n + 1))
    for k in range(steps):
        w = g0 - sample.gaps_m
        u = np.zeros(n) if channels is None else np.array(
            [ch.step(float(w[i]), dt) for i, ch in enumerate(channels)])
        d = fir[k] if k < taps else 0.0
        sim.set_command(chans, u + d)
        peak_force = max(peak_force, float(np.abs(u + d).max()))
        sample = sim.step()
        energy += sample.displacement_m ** 2
    return {'energy_m2': energy.tolist(), 'mean_energy_m2': float(energy.mean()),
            'peak_force_n': peak_force, 'contact': bool(sample.contact)}


def closed_loop_run(sim, tension_n: float, tuning, tones, seconds: float,
                    k_int: float = 5000.0, line_speed_m_s: float = 2.0, force_n=None,
                    speed_ramp=None, on_sample=None) -> np.ndarray:
    """The core plant (simulation.StripSimulation) from rest at time 0 with five
    ChannelControllers of ``tuning`` (None: control off) and, when ``tones`` (one
    ToneSettings per channel) is given, their roll-tone rejectors; the line speed
    ``line_speed_m_s`` [m/s] sets the plant's eccentricity and the rejectors' tone.

    ``force_n`` (steps, n) is added to the commands (a disturbance at the actuators);
    ``speed_ramp`` = (t0, t1, v0, v1) ramps the speed [s, m/s]; ``on_sample(t, w)``
    is called with each sample's displacement [m] (e.g. the instability guard).
    Returns the sensors' true displacements (steps, n) [m]."""
    from .control import ChannelController, ChannelSettings
    dt = sim.config.sample_period_s
    n = sim.n_act
    sim.reset()
    sim.set_tension(tension_n)
    sim.step_index = 0  # time from 0 and the roll from phase 0: runs comparable sample by
    sim._eccentricity_phase_rad = 0.0  # sample (the same noise and tone in each)
    sim.command_time_s[:] = -math.inf
    f = sim.set_line_speed(line_speed_m_s)
    chans = []
    if tuning is not None:
        settings = ChannelSettings(k_ppf=tuning.k_ppf, filter_damping=tuning.filter_damping,
                                   filter_frequency_hz=tuning.filter_frequency_hz,
                                   k_int=k_int)
        chans = [ChannelController(settings, None if tones is None else tones[i])
                 for i in range(n)]

    def follow(frequency_hz):
        for c in chans:
            if c.tone is not None:
                c.set_tone_frequency(frequency_hz)
    follow(f)
    steps = int(round(seconds / dt))
    out = np.empty((steps, n))
    ids = list(range(1, n + 1))
    sample = sim.current_sample()
    for k in range(steps):
        t = k * dt
        if speed_ramp is not None and speed_ramp[0] <= t <= speed_ramp[1]:
            t0, t1, v0, v1 = speed_ramp
            follow(sim.set_line_speed(v0 + (v1 - v0) * (t - t0) / (t1 - t0)))
        w = sim.config.nominal_gap_m - sample.gaps_m
        u = np.array([c.step(float(w[i]), dt) for i, c in enumerate(chans)]) if chans \
            else np.zeros(n)
        if force_n is not None:
            u = u + force_n[k]
        if chans or force_n is not None:
            sim.set_command(ids, u)
        sample = sim.step()
        out[k] = sample.displacement_m
        if on_sample is not None:
            on_sample(t, w)
    return out


def tone_stability(tuner: BroadbandTuner, tension_n: float, k_crit: float, margin: float,
                   tone_settings, tone_hz=(1.0, 3.0, 5.0, 7.5), gain_fractions=(0.5, 1.0),
                   methods=TUNINGS) -> list:
    """Spectral radius of the sampled closed loop with the tone rejectors on every channel,
    for the tunings the scheduler can choose at one tension: each method, its gain and
    the lower gains of a rise ramp or a guard cap (``gain_fractions`` of it), at each
    tone frequency.  Returns one dict per case (radius < 1: stable)."""
    out = []
    strip = tuner.sampled(validate_tension(tension_n))
    for method in methods:
        tuning = tuner.tune(tension_n, k_crit, margin, method, check_sampled=False)
        settings = tone_settings(strip, tuning) if callable(tone_settings) else tone_settings
        for frac in gain_fractions:
            k = frac * tuning.k_ppf
            base = strip.spectral_radius(tuning.filter_frequency_hz, tuning.filter_damping, k)
            for f in tone_hz:
                a = strip.closed_loop_matrix(tuning.filter_frequency_hz,
                                             tuning.filter_damping, k,
                                             tone=(f, settings))
                out.append({'tension_kgf': n_to_kgf(tension_n), 'tuning': method,
                            'k_ppf': k, 'k_ratio': k / k_crit, 'tone_hz': float(f),
                            'spectral_radius': float(np.abs(np.linalg.eigvals(a)).max()),
                            'without_tone': base})
    return out


def tone_path_settings(strip: SampledStrip, tuning: Tuning, base=None,
                       freqs_hz=None) -> list:
    """Per-channel ToneSettings whose secondary-path table is the sampled model's: G_ii(f)
    = W(z) [(I - P C)^-1 P]_ii(z) with the PPF tuning's loops closed and the rejector's
    washout W, on ``freqs_hz`` (default 1-15 Hz every 0.2 Hz, points of the band grid)."""
    from .control import ToneSettings
    base = base if base is not None else ToneSettings()
    grid = strip.freqs_hz
    if freqs_hz is None:
        freqs_hz = np.arange(1.0, 15.0 + 1e-9, 0.2)
    nearest = np.abs(grid[None, :] - np.asarray(freqs_hz, dtype=float)[:, None]).argmin(axis=1)
    idx = np.unique(np.clip(nearest, 1, grid.size - 1))
    local = strip.local_path(tuning.filter_frequency_hz, tuning.filter_damping,
                             tuning.k_ppf)[idx]
    dt = strip.band.dt_s
    zi = strip.zinv[idx]
    h = 1.0 / (1.0 + 2 * math.pi * base.washout_hz * dt)
    washout = h * (1.0 - zi) / (1.0 - h * zi)
    path = local * washout[:, None]
    f = tuple(float(v) for v in grid[idx])
    return [base.with_(path_freqs_hz=f, path_gain_m_per_n=tuple(np.abs(path[:, j])),
                       path_phase_rad=tuple(np.unwrap(np.angle(path[:, j]))))
            for j in range(strip.n_act)]


class ScheduledTunings:
    """The tunings a gain schedule uses, per coil and limit, cached and thread safe.

    ``compute(params, tension_n, k_crit_true, margin, method)`` builds the coil's tuner
    once (its FE model and basis: seconds, in the scheduler's worker thread), tunes
    (tens of ms) and checks the sampled loop (spectral radius); with the tone rejection it
    also gives the per-channel path tables of that tuning.  ``cached(...)`` answers at
    once from the cache (None when not computed): what a fall uses with a cached limit.
    """

    def __init__(self, band: BandSettings | None = None, negative_stiffness_n_per_m=0.0,
                 tone_base=None, check_sampled: bool = True, cache_size: int = 256,
                 tuner_factory=None):
        import threading
        from collections import OrderedDict
        self.band = band or BandSettings()
        self.k_neg = float(negative_stiffness_n_per_m)
        self.tone_base = tone_base
        self.check_sampled = check_sampled
        self._factory = tuner_factory or (lambda params: BroadbandTuner(
            params, self.band, negative_stiffness_n_per_m=self.k_neg))
        self._tuners: OrderedDict = OrderedDict()
        self._cache: OrderedDict = OrderedDict()
        self._size = int(cache_size)
        self._lock = threading.Lock()

    @staticmethod
    def _key(params, tension_n, k_crit_true, margin, method):
        return (params, round(float(tension_n), 6), round(float(k_crit_true), 6),
                round(float(margin), 9), method)

    def tuner(self, params: StripParameters) -> BroadbandTuner:
        with self._lock:
            hit = self._tuners.get(params)
        if hit is None:
            hit = self._factory(params)
            with self._lock:
                self._tuners[params] = hit
                while len(self._tuners) > 4:
                    self._tuners.popitem(last=False)
        return hit

    def cached(self, params, tension_n, k_crit_true, margin, method):
        """(Tuning, tone settings per channel or None) from the cache, or None."""
        with self._lock:
            return self._cache.get(self._key(params, tension_n, k_crit_true, margin, method))

    def compute(self, params, tension_n, k_crit_true, margin, method='broadband'):
        """(Tuning, tone settings per channel or None) for this limit (cached)."""
        key = self._key(params, tension_n, k_crit_true, margin, method)
        hit = self.cached(params, tension_n, k_crit_true, margin, method)
        if hit is not None:
            return hit
        if k_crit_true <= 0:
            raise ValueError(f'no stable gain: K_crit - k_neg = {k_crit_true:.1f} N/m')
        tuner = self.tuner(params)
        tuning = tuner.tune(tension_n, k_crit_true, margin, method,
                            check_sampled=self.check_sampled)
        if not tuning.stable:
            raise ValueError(f'{method} tuning at {tension_n:.1f} N is not stable on the '
                             f'sampled loop (spectral radius '
                             f'{tuning.sampled_spectral_radius:.6f})')
        tones = None
        if self.tone_base is not None:
            tones = tone_path_settings(tuner.sampled(tuning.tension_n), tuning, self.tone_base)
        result = (tuning, tones)
        with self._lock:
            self._cache[key] = result
            while len(self._cache) > self._size:
                self._cache.popitem(last=False)
        return result
