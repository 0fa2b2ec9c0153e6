"""Part 7: the discrete controllers of eqs. (64)-(66) against the continuous ones.

PPF forms (``control.ppf_discrete``): ``dc_matched`` (ours: the poles of eq. 65, numerator
1 + P + Q so H(1) = 1), ``zoh`` (exact ZOH), ``impulse_invariant``, ``paper_eq65`` (the
printed K_PPF,D).  Integral forms (``control.integral_discrete``): ``backward_euler``,
``trapezoid``, ``paper_eq66`` (printed, pole at z = -1).  Frequency responses by
``scipy.signal.freqz``; the sampled closed loop (ZOH strip + discrete PPF
on five channels) gives each PPF form's stability limit, to set beside the continuous
K_crit.  The scan time is not printed in the paper; 1 ms (the graph's 1 kHz) is ours.
"""

from __future__ import annotations

import numpy as np

from ..control import INTEGRAL_FORMS, PPF_FORMS, integral_discrete, ppf_discrete
from ..params import StripParameters
from ..plant import zoh_discretize
from ..stability import k_crit_equal
from . import context


class DiscreteTF:
    """A discrete transfer function b(z^-1) / a(z^-1) at sample time dt [s] (eqs. 64-66)."""

    def __init__(self, num, den, dt: float):
        n = max(len(num), len(den))
        # coefficients in z^-1 of equal length are the same arrays in descending powers of z
        self.b = np.pad(np.asarray(num, dtype=float), (0, n - len(num)))
        self.a = np.pad(np.asarray(den, dtype=float), (0, n - len(den)))
        self.dt = float(dt)

    @property
    def num(self) -> np.ndarray:
        """Numerator in descending powers of z, leading zeros dropped."""
        return np.trim_zeros(self.b, 'f')

    def response(self, freqs_hz) -> np.ndarray:
        """H(e^{j 2 pi f dt}) at the frequencies [Hz]."""
        from scipy.signal import freqz
        return freqz(self.b, self.a, worN=np.asarray(freqs_hz, dtype=float),
                     fs=1.0 / self.dt)[1]

    def dc_gain(self) -> float:
        return float(np.sum(self.b) / np.sum(self.a))


def continuous_ppf_response(omega_f: float, freqs_hz) -> np.ndarray:
    """The continuous PPF filter omega_f^2 / (s^2 + 2 xi omega_f s + omega_f^2) at j 2 pi f."""
    s = 2j * np.pi * np.asarray(freqs_hz, dtype=float)
    return omega_f ** 2 / (s * s + 2 * context.XI_F * omega_f * s + omega_f ** 2)


def ppf_transfer(form: str, omega_f: float, dt: float) -> DiscreteTF:
    """One discrete PPF form (unit gain, eq. 64)."""
    return DiscreteTF(*ppf_discrete(omega_f, context.XI_F, dt, form), dt)


def sampled_loop(ad, bd, c, k_ppf, filter_hz, dt, form='dc_matched', n_act=5):
    """Sampled closed loop: ZOH strip (ad, bd: actuators first) with five discrete PPF
    channels u[k] = K_PPF p[k] (eq. 64), all at scan time dt [s].

    Returns (A_cl, B_cl, C_cl): the state [x; filter states], B_cl maps a ZOH input on
    the plant's inputs (all columns of bd) into it, C_cl gives the sensors [m].
    """
    import warnings

    from scipy.signal import BadCoefficients, tf2ss

    num, den = ppf_discrete(2 * np.pi * filter_hz, context.XI_F, dt, form)
    with warnings.catch_warnings():  # the leading zero of b0 z^0 is intended
        warnings.simplefilter('ignore', BadCoefficients)
        ac, bc, cc, dc = tf2ss(num, den)
    eye = np.eye(n_act)
    a_c, b_c, c_c, d_c = (np.kron(eye, m) for m in (ac, bc, cc, dc))
    bu = bd[:, :n_act]
    top = np.hstack([ad + k_ppf * bu @ d_c @ c, k_ppf * bu @ c_c])
    bottom = np.hstack([b_c @ c, a_c])
    a_cl = np.vstack([top, bottom])
    b_cl = np.vstack([bd, np.zeros((a_c.shape[0], bd.shape[1]))])
    c_cl = np.hstack([c, np.zeros((c.shape[0], a_c.shape[0]))])
    return a_cl, b_cl, c_cl


def discrete_k_crit(params, tension_kgf, filter_hz, dt, form, k_guess):
    """Largest equal K_PPF [N/m] with the sampled loop stable (spectral radius < 1)."""
    from scipy.optimize import brentq

    t = context.tension_n(tension_kgf)
    red = context.reduced(params, t)
    a, b, c = context.plant_matrices(red, t)
    n_act = params.n_actuators
    ad, bd = zoh_discretize(a, b[:, :n_act], dt)

    def radius(k):
        a_cl = sampled_loop(ad, bd, c, k, filter_hz, dt, form, n_act)[0]
        return float(np.abs(np.linalg.eigvals(a_cl)).max()) - 1.0

    if radius(0.0) >= 0:
        raise ValueError('sampled open loop is not stable')
    lo, hi = 0.0, 1.05 * k_guess
    for k in np.linspace(0.0, 0.95 * k_guess, 8)[1:]:  # no earlier instability
        if radius(k) >= 0:
            hi = k
            break
        lo = k
    while radius(hi) < 0:
        lo, hi = hi, 2 * hi
        if hi > 1e9:
            raise ValueError('no stability limit found')
    return float(brentq(radius, lo, hi, xtol=1e-7 * k_guess))


def run(params: StripParameters = StripParameters(), dt: float = 1e-3,
        filters_hz=(5.0, 20.0), k_int: float = 10.0, tension_kgf: float = 600.0,
        n_freq: int = 300, closed_loop: bool = True, progress: bool = False) -> dict:
    """Discrete vs continuous responses, DC gains, the eq. (65)/(66) findings, and the
    sampled-loop stability limit of each PPF form at the first filter frequency."""
    if not np.isfinite(dt) or not 1e-5 <= dt <= 0.02:
        raise ValueError(f'scan time must be in [1e-5, 0.02] s, got {dt!r}')
    for f in filters_hz:
        if not np.isfinite(f) or not 0 < f < 0.25 / dt:
            raise ValueError(f'filter frequency must be in (0, {0.25 / dt:g}) Hz, got {f!r}')
    if not np.isfinite(k_int) or k_int <= 0:
        raise ValueError(f'K_int must be positive, got {k_int!r}')
    nyquist = 0.5 / dt
    freqs = np.logspace(-2, np.log10(0.999 * nyquist), n_freq)
    out = {'dt_s': dt, 'nyquist_hz': nyquist, 'freqs_hz': freqs.tolist(), 'ppf': [],
           'integral': None, 'k_int': k_int}
    for f in filters_hz:
        wf = 2 * np.pi * f
        h_c = continuous_ppf_response(wf, freqs)
        block = {'filter_hz': float(f), 'continuous_db': (20 * np.log10(np.abs(h_c))).tolist(),
                 'continuous_phase_deg': np.degrees(np.angle(h_c)).tolist(), 'forms': []}
        for form in PPF_FORMS:
            sys = ppf_transfer(form, wf, dt)
            h = sys.response(freqs)
            pts = np.array([1.0, f, 50.0])
            hc_p, hd_p = continuous_ppf_response(wf, pts), sys.response(pts)
            block['forms'].append({
                'form': form, 'num': sys.num.tolist(), 'den': sys.a.tolist(),
                'dc_gain': sys.dc_gain(),
                'db': (20 * np.log10(np.abs(h))).tolist(),
                'phase_deg': np.degrees(np.angle(h)).tolist(),
                'gain_ratio_at_1_f_50_hz': (np.abs(hd_p) / np.abs(hc_p)).tolist(),
                'phase_error_deg_at_1_f_50_hz':
                    np.degrees(np.angle(hd_p / hc_p)).tolist()})
        p, q = ppf_poles_for(wf, dt)
        printed = dict(zip(PPF_FORMS, block['forms']))['paper_eq65']
        block['eq65_finding'] = {
            'P': p, 'Q': q, 'printed_dc_gain': printed['dc_gain'],
            'printed_dc_gain_times_dt': printed['dc_gain'] * dt,
            'inverse_dt': 1.0 / dt}
        out['ppf'].append(block)
    integ = {'continuous_db': (20 * np.log10(k_int / (2 * np.pi * freqs))).tolist(),
             'forms': []}
    for form in INTEGRAL_FORMS:
        num, den = integral_discrete(k_int, dt, form)
        h = DiscreteTF(num, den, dt).response(freqs)
        poles = np.roots(den)
        integ['forms'].append({
            'form': form, 'poles_z': [[float(z.real), float(z.imag)] for z in poles],
            'db': (20 * np.log10(np.abs(h))).tolist(),
            'phase_deg': np.degrees(np.angle(h)).tolist(),
            'gain_at_1e-2_hz': float(np.abs(h[0])),
            'continuous_gain_at_1e-2_hz': float(k_int / (2 * np.pi * freqs[0])),
            'gain_near_nyquist': float(np.abs(h[-1])),
            'dc_gain': (None if np.any(np.isclose(poles, 1.0))
                        else float(np.real(np.polyval(num[::-1], 1.0)
                                           / np.polyval(den[::-1], 1.0))))})
    out['integral'] = integ
    if closed_loop:
        t = context.tension_n(tension_kgf)
        kc = k_crit_equal(context.reduced(params, t).dc_gain(t))
        f0 = filters_hz[0]
        limits = []
        for form in context.progress(PPF_FORMS, progress, 'sampled loop K_crit'):
            guess = kc if form != 'paper_eq65' else kc * dt
            kd = discrete_k_crit(params, tension_kgf, f0, dt, form, guess)
            limits.append({'form': form, 'k_crit_n_per_m': kd,
                           'rel_to_continuous': (kd - kc) / kc})
        out['sampled_loop'] = {'tension_kgf': float(tension_kgf), 'filter_hz': float(f0),
                               'continuous_k_crit_n_per_m': kc, 'forms': limits}
    return out


def ppf_poles_for(omega_f, dt):
    from ..control import ppf_poles
    return ppf_poles(omega_f, context.XI_F, dt)


def summary(result: dict) -> dict:
    s = {k: v for k, v in result.items() if k not in ('freqs_hz', 'ppf', 'integral')}
    s['ppf'] = [{'filter_hz': b['filter_hz'], 'eq65_finding': b['eq65_finding'],
                 'forms': [{k: v for k, v in f.items() if k not in ('db', 'phase_deg')}
                           for f in b['forms']]} for b in result['ppf']]
    s['integral'] = [{k: v for k, v in f.items() if k not in ('db', 'phase_deg')}
                     for f in result['integral']['forms']]
    return s
