"""Our model's numbers side by side with the paper's acceptance data.

Table 2 (natural frequencies seen at the actuator row), eq. (62) (DC gain at 600 kgf)
and Table 3 (K_PPF at instability, calculated row).  The paper's values come from the
transcription shipped in ``strip_model/data/paper-data.json``.
"""

from __future__ import annotations

import json
from importlib import resources

import numpy as np

from .fem import build_fe_model
from .modal import modal_analysis, pair_with_table, visible_modes
from .params import StripParameters, kgf_to_n, n_to_kgf
from .stability import dc_gain, k_crit_equal

TABLE2_MISPRINT = ('600_kgf', 9)
"""Row 9 at 600 kgf (37.0351 Hz) repeats the 800 kgf value's magnitude; no mode of the
strip lies within 3 % of it (the neighbours are 35.9 Hz, unseen, and 38.6 Hz)."""


def paper_data() -> dict:
    """The paper's tables as transcribed (Table 1-3, eq. 62, sections 3.4-5.1)."""
    text = resources.files('strip_model').joinpath('data/paper-data.json').read_text()
    return json.loads(text)


def paper_comparison(params: StripParameters = StripParameters(),
                     tensions_n=None, n_modes: int = 30) -> dict:
    """Table 2, eq. (62) and Table 3 (calculated) beside our values, with relative errors."""
    data = paper_data()
    if tensions_n is None:
        tensions_n = [kgf_to_n(t) for t in (600, 800, 1300)]
    model = build_fe_model(params)
    out = {'parameters': {k: (list(v) if isinstance(v, tuple) else v)
                          for k, v in params.__dict__.items()},
           'table2': [], 'table3': [], 'eq62': None}
    calc = data['table3_kppf_at_instability']['calculation_5_to_20_hz']
    for t in tensions_n:
        kgf = n_to_kgf(t)
        key = f'{kgf:.0f}_kgf'
        g = dc_gain(model, t)
        kc = k_crit_equal(g)
        row3 = {'tension_kgf': kgf, 'k_crit': kc}
        if key in calc and abs(kgf - round(kgf)) < 1e-6:
            row3.update(paper=calc[key], rel_error=(kc - calc[key]) / calc[key])
        out['table3'].append(row3)
        if key in data['table2_natural_frequencies_hz'] and abs(kgf - round(kgf)) < 1e-6:
            modes = visible_modes(modal_analysis(model, t, n_modes))
            rows = []
            for i, (f_paper, mode, err) in enumerate(
                    pair_with_table(modes, data['table2_natural_frequencies_hz'][key]), 1):
                rows.append({'row': i, 'paper_hz': f_paper,
                             'paper_label': data['table2_natural_frequencies_hz'][
                                 'labels_as_printed_nx_my'][i - 1],
                             'ours_hz': mode.frequency_hz, 'ours_label': [mode.nx, mode.my],
                             'rel_error': err,
                             'misprint': (key, i) == TABLE2_MISPRINT})
            out['table2'].append({'tension_kgf': kgf, 'rows': rows})
        if key == '600_kgf':
            g62 = np.asarray(data['eq62_dc_gain_600_kgf_m_per_n'])
            out['eq62'] = {'ours': g.tolist(), 'paper': g62.tolist(),
                           'rel_error': ((g - g62) / g62).tolist(),
                           'max_abs_rel_error': float(np.abs((g - g62) / g62).max()),
                           'k_crit_of_paper_g': k_crit_equal(g62)}
    return out


def print_comparison(result: dict) -> None:
    """Human-readable tables of :func:`paper_comparison`."""
    for block in result['table2']:
        print(f"Table 2, natural frequencies seen at the actuator row, "
              f"{block['tension_kgf']:.0f} kgf")
        print('  row  paper [Hz] (nx,my)   ours [Hz] (nx,my)   error')
        for r in block['rows']:
            note = '  (misprint in the paper)' if r['misprint'] else ''
            pl, ol = r['paper_label'], r['ours_label']
            print(f"  {r['row']:3d} {r['paper_hz']:10.4f} ({pl[0]},{pl[1]})  "
                  f"{r['ours_hz']:10.4f} ({ol[0]},{ol[1]})  {100 * r['rel_error']:+6.2f} %{note}")
    if result['eq62']:
        e = result['eq62']
        print('Eq. (62), DC gain at 600 kgf [1e-3 m/N]: ours / paper (error %)')
        for ours, paper, err in zip(e['ours'], e['paper'], e['rel_error']):
            print('  ' + '  '.join(f'{1e3 * o:6.4f}/{1e3 * p:6.4f} ({100 * x:+5.2f})'
                                   for o, p, x in zip(ours, paper, err)))
        print(f"  largest error {100 * e['max_abs_rel_error']:.2f} %")
    print('Table 3, K_PPF at instability (calculated), equal gains [N/m]')
    for r in result['table3']:
        if 'paper' in r:
            print(f"  {r['tension_kgf']:7.1f} kgf  ours {r['k_crit']:8.1f}  paper "
                  f"{r['paper']:8.1f}  error {100 * r['rel_error']:+5.2f} %")
        else:
            print(f"  {r['tension_kgf']:7.1f} kgf  ours {r['k_crit']:8.1f}")
    if 'elapsed_s' in result:
        print(f"({result['elapsed_s']:.1f} s)")
