"""CSV data of each analysis (one file per curve or table, SI units in the headers)."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np


def _write(path: Path, header, rows) -> str:
    with path.open('w', newline='') as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for row in rows:
            w.writerow([f'{v:.10g}' if isinstance(v, float) else v for v in row])
    return path.name


def modes(res, out: Path) -> list:
    rows, rows2 = [], []
    for b in res['tensions']:
        for i, m in enumerate(b['modes'], 1):
            rows.append([b['tension_kgf'], i, m['frequency_hz'], m['nx'], m['my'],
                         m['visibility']])
        for r in b['table2'] or []:
            rows2.append([b['tension_kgf'], r['row'], r['paper_hz'],
                          f"({r['paper_label'][0]},{r['paper_label'][1]})", r['ours_hz'],
                          f"({r['ours_label'][0]},{r['ours_label'][1]})", r['rel_error'],
                          int(r['misprint'])])
    return [_write(out / 'modes.csv', ['tension_kgf', 'mode', 'frequency_hz', 'nx', 'my',
                                       'visibility'], rows),
            _write(out / 'table2.csv', ['tension_kgf', 'row', 'paper_hz', 'paper_label',
                                        'ours_hz', 'ours_label', 'rel_error', 'misprint'],
                   rows2)]


def compliance(res, out: Path) -> list:
    f = res['freqs_hz']
    full, red = np.array(res['full_db']), np.array(res['reduced_db'])
    header = ['frequency_hz'] + [f'full_y{i + 1}_db' for i in range(full.shape[0])] + \
        [f'reduced_y{i + 1}_db' for i in range(red.shape[0])]
    rows = [[fi, *full[:, k].tolist(), *red[:, k].tolist()] for k, fi in enumerate(f)]
    return [_write(out / 'compliance.csv', header, rows)]


def dcgain(res, out: Path) -> list:
    names = []
    g = np.array(res['g_m_per_n'])
    rows = [[i + 1, j + 1, g[i, j]] + ([res['eq62']['paper_m_per_n'][i][j],
                                         res['eq62']['rel_error'][i][j]] if 'eq62' in res
                                        else ['', ''])
            for i in range(g.shape[0]) for j in range(g.shape[1])]
    names.append(_write(out / 'dc_gain.csv', ['output', 'input', 'ours_m_per_n',
                                              'paper_m_per_n', 'rel_error'], rows))
    k = res['fig12']['k_n_per_m']
    curves = res['fig12']['curves']
    names.append(_write(out / 'fig12_det.csv',
                        ['k_n_per_m'] + [f"det_{c['tension_kgf']:.0f}_kgf" for c in curves],
                        [[kk] + [c['det'][i] for c in curves] for i, kk in enumerate(k)]))
    cv = res['k_crit_curve']
    names.append(_write(out / 'k_crit_tension.csv', ['tension_kgf', 'k_crit_n_per_m'],
                        zip(cv['tension_kgf'], cv['k_crit_n_per_m'])))
    rows = []
    for r in res['table3']:
        rows.append([r['tension_kgf'], r['ours_n_per_m'], r['paper_calculated'],
                     r['rel_error'], *r['experiments'].values()])
    names.append(_write(out / 'table3.csv', ['tension_kgf', 'ours_n_per_m',
                                             'paper_calculated', 'rel_error',
                                             *[f'experiment_{k}' for k in
                                               res['table3'][0]['experiments']]], rows))
    return names


def root_locus(res, out: Path) -> list:
    rows = [[k, z[0], z[1]] for k, pts in zip(res['locus_k'], res['locus']) for z in pts]
    names = [_write(out / 'root_locus.csv', ['k_ppf_n_per_m', 're_per_s', 'im_rad_per_s'],
                    rows)]
    names.append(_write(out / 'crossing_vs_filter.csv',
                        ['filter_hz', 'k_cross_n_per_m', 'crossing_re', 'crossing_im'],
                        [[c['filter_hz'], c['k_cross_n_per_m'], *c['crossing_root']]
                         for c in res['filter_check']]))
    return names


def threshold(res, out: Path) -> list:
    rows = []
    for i, ki in enumerate(res['kint']):
        rows.append([ki] + [('' if r['thresholds_n_per_m'][i] is None
                             else r['thresholds_n_per_m'][i])
                            for r in res['readings'].values()])
    return [_write(out / 'threshold_vs_kint.csv',
                   ['k_int'] + [f'threshold_kint_{u}_n_per_m' for u in res['readings']], rows)]


def vibration(res, out: Path) -> list:
    header = ['ratio']
    cols = []
    for c in res['curves']:
        for e in res['entries']:
            header.append(f"max_amp_m_wf{c['filter_hz']:g}hz_{e}")
            cols.append(c[e]['max_amplitude_m'])
    rows = [[r, *[col[i] for col in cols]] for i, r in enumerate(res['ratios'])]
    names = [_write(out / 'fig14_vibration.csv', header, rows)]
    names.append(_write(out / 'fig14_time_checks.csv',
                        ['filter_hz', 'ratio', 'entry', 'simulated_max_m',
                         'frequency_response_max_m', 'rel_difference'],
                        [[s['filter_hz'], s['ratio'], s['entry'], s['simulated_max_m'],
                          s['frequency_response_max_m'], s['rel_difference']]
                         for s in res['time_checks']]))
    return names


def discrete(res, out: Path) -> list:
    f = res['freqs_hz']
    header, cols = ['frequency_hz'], []
    for b in res['ppf']:
        header += [f"ppf{b['filter_hz']:g}hz_continuous_db",
                   f"ppf{b['filter_hz']:g}hz_continuous_phase_deg"]
        cols += [b['continuous_db'], b['continuous_phase_deg']]
        for form in b['forms']:
            header += [f"ppf{b['filter_hz']:g}hz_{form['form']}_db",
                       f"ppf{b['filter_hz']:g}hz_{form['form']}_phase_deg"]
            cols += [form['db'], form['phase_deg']]
    header.append('integral_continuous_db')
    cols.append(res['integral']['continuous_db'])
    for form in res['integral']['forms']:
        header += [f"integral_{form['form']}_db", f"integral_{form['form']}_phase_deg"]
        cols += [form['db'], form['phase_deg']]
    rows = [[fi, *[c[i] for c in cols]] for i, fi in enumerate(f)]
    return [_write(out / 'discrete_responses.csv', header, rows)]
