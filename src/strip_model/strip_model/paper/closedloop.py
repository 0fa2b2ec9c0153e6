"""Parts 4 and 5: root locus with PPF and integral control (Fig. 13) and the stability
threshold K_PPF against K_int (Fig. 11).

Closed loop of eq. (59) (see :mod:`.context`); eigenvalues by ``numpy.linalg.eigvals``
(eq. 61).  The crossing gain is found by a scan and a bisection on the largest real part.
"""

from __future__ import annotations

import numpy as np

from ..params import StripParameters
from ..stability import k_crit_equal
from . import context


def _plant(params, tension_kgf):
    t = context.tension_n(tension_kgf)
    red = context.reduced(params, t)
    a, b, c = context.plant_matrices(red, t)
    return t, red, a, b, c


def _check_positive(name, values):
    for v in values:
        if not np.isfinite(v) or v <= 0:
            raise ValueError(f'{name} must be positive, got {v!r}')


def crossing(a, b, c, omega_f, k_int_si, k_guess):
    """(K_PPF at the crossing [N/m], the crossing root [1/s]) for one filter/integrator."""
    k = context.crossing_gain(a, b, c, omega_f, k_int_si, k_guess)
    ev = np.linalg.eigvals(context.closed_loop(a, b, c, k * (1 + 1e-9), omega_f,
                                               k_int_si).a)
    root = ev[np.argmax(ev.real)]
    return k, complex(root.real, abs(root.imag))


def sign_check(a, b, c, omega_f, k_int_si, k_crit_dc):
    """What the paper's sign conventions decide: negative position feedback through the
    PPF filter (u = -K_PPF p), and positive integral feedback (u_int' = +K_int y)."""
    from scipy.optimize import brentq

    def margin(k):
        return context.max_real_eig(context.closed_loop(a, b, c, k, omega_f, k_int_si,
                                                        ppf_sign=-1.0).a)

    lo, hi = 0.0, 1e-3 * k_crit_dc
    while margin(hi) < 0:
        lo, hi = hi, 2 * hi
        if hi > 1e3 * k_crit_dc:
            hi = None
            break
    neg = None
    if hi is not None:
        k_neg = float(brentq(margin, lo, hi, xtol=1e-6 * k_crit_dc))
        ev = np.linalg.eigvals(context.closed_loop(a, b, c, 1.001 * k_neg, omega_f, k_int_si,
                                                   ppf_sign=-1.0).a)
        root = ev[np.argmax(ev.real)]
        neg = {'k_cross_n_per_m': k_neg, 'crossing_hz': float(abs(root.imag) / (2 * np.pi))}
    growth = context.max_real_eig(context.closed_loop(a, b, c, 0.0, omega_f, k_int_si,
                                                      integral_sign=1.0).a)
    return {'negative_ppf': neg, 'positive_integral_growth_per_s': growth,
            'k_int_si': k_int_si}


def run_root_locus(params: StripParameters = StripParameters(), tension_kgf: float = 600.0,
                   filter_hz: float = 10.0, k_int: float = 10.0, k_max: float = 2550.0,
                   n_k: int = 80, check_filters_hz=(1.0, 5.0, 10.0, 20.0, 30.0),
                   kint_units: str = 'si', progress: bool = False) -> dict:
    """Fig. 13: eigenvalues of eq. (59) as K_PPF goes 0..k_max, and the crossing gain for
    each filter frequency in check_filters_hz (same K_int)."""
    _check_positive('filter frequency [Hz]', [filter_hz, *check_filters_hz])
    if not np.isfinite(k_int) or k_int < 0:
        raise ValueError(f'K_int must be nonnegative, got {k_int!r}')
    if not np.isfinite(k_max) or k_max <= 0 or n_k < 2:
        raise ValueError('need k_max > 0 and n_k >= 2')
    if kint_units not in context.KINT_UNIT_SCALE:
        raise ValueError(f'kint units must be one of {tuple(context.KINT_UNIT_SCALE)}')
    k_int_si = k_int * context.KINT_UNIT_SCALE[kint_units]
    t, red, a, b, c = _plant(params, tension_kgf)
    kc_dc = k_crit_equal(red.dc_gain(t))
    wf = 2 * np.pi * filter_hz
    k_cross, root = crossing(a, b, c, wf, k_int_si, kc_dc)
    # Dense just below the crossing, where the integrator roots meet the PPF-loop root.
    ks = np.unique(np.concatenate([np.linspace(0.0, k_max, n_k),
                                   k_cross * (1 - np.geomspace(1e-7, 2e-2, 40)),
                                   k_cross * (1 + np.geomspace(1e-7, 1e-3, 6))]))
    ks = ks[(ks >= 0) & (ks <= k_max)]
    loci = []
    for k in context.progress(ks, progress, 'root locus'):
        ev = np.linalg.eigvals(context.closed_loop(a, b, c, k, wf, k_int_si).a)
        loci.append(ev[np.abs(ev) < 160.0])  # PPF poles and the slow strip modes
    pole_ppf = -context.XI_F * wf + 1j * wf * np.sqrt(1 - context.XI_F ** 2)
    checks = []
    for f in context.progress(check_filters_hz, progress, 'crossing vs w_f'):
        if f == filter_hz:
            kf, rf = k_cross, root
        else:
            kf, rf = crossing(a, b, c, 2 * np.pi * f, k_int_si, kc_dc)
        checks.append({'filter_hz': float(f), 'k_cross_n_per_m': kf,
                       'crossing_root': [rf.real, rf.imag],
                       'rel_to_dc_k_crit': (kf - kc_dc) / kc_dc})
    kcs = [ch['k_cross_n_per_m'] for ch in checks]
    signs = sign_check(a, b, c, wf, max(k_int_si, 10.0), kc_dc)
    paper_k = context.paper()['section_3_4_integral']['kppf_threshold_at_kint_0']
    return {
        'tension_kgf': float(tension_kgf), 'filter_hz': float(filter_hz), 'k_int': k_int,
        'kint_units': kint_units, 'k_int_si': k_int_si, 'k_max': k_max,
        'k_crit_dc_n_per_m': kc_dc, 'k_cross_n_per_m': k_cross,
        'crossing_root': [root.real, root.imag], 'paper_k_cross_n_per_m': paper_k,
        'rel_error_vs_paper': (k_cross - paper_k) / paper_k,
        'ppf_pole': [pole_ppf.real, pole_ppf.imag],
        'filter_check': checks, 'sign_check': signs,
        'filter_check_spread_n_per_m': float(max(kcs) - min(kcs)),
        'filter_check_spread_rel': float((max(kcs) - min(kcs)) / kc_dc),
        'locus_k': ks.tolist(),
        'locus': [[[float(z.real), float(z.imag)] for z in ev] for ev in loci],
    }


def threshold(a, b, c, omega_f, k_int_si, k_guess):
    """K_PPF threshold [N/m] at one K_int, or None when no K_PPF >= 0 is stable."""
    try:
        return crossing(a, b, c, omega_f, k_int_si, k_guess)[0]
    except ValueError:
        return None


def integral_only_limit(a, b, c, omega_f, k_hi=1e6):
    """Largest K_int [N/(m s)] with the loop stable at K_PPF = 0 (integrators alone)."""
    from scipy.optimize import brentq

    def margin(k_int):
        return context.max_real_eig(context.closed_loop(a, b, c, 0.0, omega_f, k_int).a)

    lo, hi = 1.0, 10.0
    while margin(hi) < 0:
        lo, hi = hi, 10 * hi
        if hi > k_hi:
            return None
    return float(brentq(margin, lo, hi, xtol=1e-3, rtol=1e-8))


def run_threshold(params: StripParameters = StripParameters(), tension_kgf: float = 600.0,
                  filter_hz: float = 10.0, kint_values=tuple(np.linspace(0.0, 77.0, 8)),
                  other_filters_hz=(5.0, 20.0), progress: bool = False) -> dict:
    """Fig. 11: threshold K_PPF against K_int, slope by least squares, under both readings
    of K_int's unit (N/(m s) and N/(mm s)), and the slope for other filter frequencies."""
    kint = np.asarray(kint_values, dtype=float)
    if kint.size < 2 or not np.all(np.isfinite(kint)) or np.any(kint < 0):
        raise ValueError('need at least two finite, nonnegative K_int values')
    _check_positive('filter frequency [Hz]', [filter_hz, *other_filters_hz])
    t, red, a, b, c = _plant(params, tension_kgf)
    kc_dc = k_crit_equal(red.dc_gain(t))
    ref = context.paper()['section_3_4_integral']
    readings = {}
    for units, scale in context.KINT_UNIT_SCALE.items():
        ths = [threshold(a, b, c, 2 * np.pi * filter_hz, ki * scale, kc_dc)
               for ki in context.progress(kint, progress, f'threshold ({units})')]
        ok = np.array([v is not None for v in ths])
        fit = None
        if ok.sum() >= 2:
            x = kint[ok]
            y = np.array([v for v in ths if v is not None])
            slope, intercept = np.polyfit(x, y, 1)
            fit = {'slope': float(slope), 'intercept': float(intercept),
                   'max_residual': float(np.abs(np.polyval([slope, intercept], x) - y).max())}
        readings[units] = {'thresholds_n_per_m': ths, 'fit': fit,
                           'stable_kint_max': float(kint[ok].max()) if ok.any() else None}
    others = []
    for f in other_filters_hz:
        lo, hi = (threshold(a, b, c, 2 * np.pi * f, ki, kc_dc) for ki in (kint[0], kint[-1]))
        others.append({'filter_hz': float(f), 'slope': (hi - lo) / (kint[-1] - kint[0]),
                       'threshold_at_first': lo, 'threshold_at_last': hi})
    integral_limit = integral_only_limit(a, b, c, 2 * np.pi * filter_hz)
    mm_at_10 = threshold(a, b, c, 2 * np.pi * filter_hz, 10.0 * context.KINT_UNIT_SCALE['mm'],
                         kc_dc)
    si = readings['si']['fit']
    return {
        'integral_only_limit_si': integral_limit,
        'mm_reading_threshold_at_kint_10': mm_at_10,
        'tension_kgf': float(tension_kgf), 'filter_hz': float(filter_hz),
        'k_crit_dc_n_per_m': kc_dc, 'kint': kint.tolist(), 'readings': readings,
        'paper': {'slope': ref['kppf_over_kint_slope'],
                  'k_at_0': ref['kppf_threshold_at_kint_0'],
                  'k_at_77': ref['kppf_threshold_at_kint_77'],
                  'slope_implied_by_endpoints': (ref['kppf_threshold_at_kint_77']
                                                 - ref['kppf_threshold_at_kint_0']) / 77.0},
        'slope_si': si['slope'] if si else None,
        'rel_error_slope_vs_quoted': ((si['slope'] - ref['kppf_over_kint_slope'])
                                      / ref['kppf_over_kint_slope']) if si else None,
        'other_filters': others,
    }


def root_locus_summary(result: dict) -> dict:
    return {k: v for k, v in result.items() if k not in ('locus', 'locus_k')}
