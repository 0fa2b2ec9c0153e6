"""Part 3: DC gain matrix (eq. 62), det(I - K g) against K (Fig. 12), K_crit(T) (Table 3).

g(T) = C K(T)^-1 B [m/N] (eq. 48); for equal gains det(I - K g) = prod(1 - K lambda_i)
(eqs. 49-50) first reaches zero at K_crit = 1/lambda_max(g).
"""

from __future__ import annotations

import numpy as np

from ..actuator import electromagnet_negative_stiffness
from ..params import StripParameters
from ..stability import dc_gain, det_margin, det_polynomial, k_crit_equal
from . import context

FIG17_BREAKOUT_600_KGF = (2650.0, 2700.0)
"""Section 5.2: at 600 kgf with a 5 Hz filter the break-out gains are 'around 2650-2700'."""


def run(params: StripParameters = StripParameters(), tension_kgf: float = 600.0,
        det_tensions_kgf=context.PAPER_TENSIONS_KGF, k_max: float = 6000.0, n_k: int = 301,
        curve_kgf=(400.0, 2000.0), n_curve: int = 17, progress: bool = False) -> dict:
    """g beside eq. (62), det(I - K g) on [0, k_max] N/m, K_crit on a tension range [kgf]."""
    if not np.isfinite(k_max) or k_max <= 0:
        raise ValueError(f'k_max must be positive [N/m], got {k_max!r}')
    if n_k < 2 or n_curve < 2:
        raise ValueError('sweeps need at least 2 points')
    lo, hi = (float(v) for v in curve_kgf)
    if not 0 < lo < hi:
        raise ValueError(f'tension range must be 0 < low < high kgf, got {curve_kgf!r}')
    data = context.paper()
    fe = context.model(params)
    cache = {}

    def g_at(kgf):
        if kgf not in cache:
            cache[kgf] = dc_gain(fe, context.tension_n(kgf))
        return cache[kgf]

    g = g_at(float(tension_kgf))
    out = {'tension_kgf': float(tension_kgf), 'g_m_per_n': g.tolist(),
           'k_crit_n_per_m': k_crit_equal(g),
           'alpha': det_polynomial(g).tolist(),
           'eig_g_m_per_n': np.linalg.eigvalsh(g)[::-1].tolist()}
    if float(tension_kgf) == 600.0:
        g62 = np.asarray(data['eq62_dc_gain_600_kgf_m_per_n'])
        rel = (g - g62) / g62
        out['eq62'] = {'paper_m_per_n': g62.tolist(), 'rel_error': rel.tolist(),
                       'max_abs_rel_error': float(np.abs(rel).max()),
                       'k_crit_of_paper_g': k_crit_equal(g62)}
    ks = np.linspace(0.0, k_max, n_k)
    dets = []
    for kgf in det_tensions_kgf:
        gk = g_at(float(kgf))
        kc = k_crit_equal(gk)
        # det is a degree-5 polynomial in K with roots 1/lambda_i (eq. 50).
        roots = np.sort(1.0 / np.linalg.eigvalsh(gk))
        dets.append({'tension_kgf': float(kgf), 'k_crit_n_per_m': kc,
                     'det': [det_margin(gk, k) for k in ks],
                     'det_roots_n_per_m': roots.tolist()})
    out['fig12'] = {'k_n_per_m': ks.tolist(), 'curves': dets}
    calc = data['table3_kppf_at_instability']['calculation_5_to_20_hz']
    expt = data['table3_kppf_at_instability']['experiments']
    curve_t = np.linspace(lo, hi, n_curve)
    curve_k = [k_crit_equal(g_at(float(kgf)))
               for kgf in context.progress(curve_t, progress, 'K_crit(T)')]
    k_neg = electromagnet_negative_stiffness()
    out['magnet_negative_stiffness_n_per_m'] = k_neg
    table3 = []
    for kgf in context.PAPER_TENSIONS_KGF:
        key = f'{kgf:.0f}_kgf'
        kc = k_crit_equal(g_at(float(kgf)))
        row = {'tension_kgf': kgf, 'ours_n_per_m': kc, 'paper_calculated': calc[key],
               'rel_error': (kc - calc[key]) / calc[key],
               'experiments': {f: v[key] for f, v in expt.items()}}
        ex = np.array(list(row['experiments'].values()), dtype=float)
        row['experiment_mean'] = float(ex.mean())
        # The pilot magnets' negative stiffness (bias 0.65 A) lowers the true limit.
        row['with_magnet_stiffness_n_per_m'] = kc - k_neg
        row['experiment_mean_rel_to_with_magnets'] = float((ex.mean() - (kc - k_neg))
                                                           / (kc - k_neg))
        row['experiment_rel_to_ours'] = ((ex - kc) / kc).tolist()
        table3.append(row)
    out['table3'] = table3
    kc600 = [r['ours_n_per_m'] for r in table3 if r['tension_kgf'] == 600.0][0]
    out['fig17'] = {'paper_breakout_n_per_m': list(FIG17_BREAKOUT_600_KGF),
                    'rel_to_ours': [v / kc600 - 1 for v in FIG17_BREAKOUT_600_KGF]}
    out['k_crit_curve'] = {'tension_kgf': curve_t.tolist(), 'k_crit_n_per_m': curve_k}
    return out


def summary(result: dict) -> dict:
    s = {k: v for k, v in result.items() if k not in ('fig12', 'k_crit_curve')}
    s['fig12_zero_crossings'] = [{'tension_kgf': c['tension_kgf'],
                                  'k_crit_n_per_m': c['k_crit_n_per_m']}
                                 for c in result['fig12']['curves']]
    return s
