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


README_MESHES = ((40, 60), (60, 90))
"""Finer meshes of the README's Table 3 (the conforming element converges from above)."""


def _pct(x: float, digits: int = 2) -> str:
    return f'{100 * x:+.{digits}f} %'.replace('-', '\u2212')


def readme_markdown(result: dict, fine: dict) -> str:
    """The README's Table 2, eq. (62) sentence and Table 3 (Markdown) of
    :func:`paper_comparison` at 600, 800, 1300 kgf; ``fine`` maps (nx, ny) to the K_crit
    [N/m] at those tensions on finer meshes (:func:`k_crit_on_meshes`)."""
    blocks = {round(b['tension_kgf']): b['rows'] for b in result['table2']}
    tensions = (600, 800, 1300)
    lines = ['| row | ' + ' | '.join(f'{t} kgf paper | ours | error' for t in tensions) + ' |',
             '|---|' + '---|---|---|' * len(tensions)]
    for i in range(len(blocks[600])):
        cells = []
        for t in tensions:
            r = blocks[t][i]
            paper = f"{r['paper_hz']:.4f}" + (' (misprint)' if r['misprint'] else '')
            ours = f"{r['ours_hz']:.4f}"
            if t == tensions[0]:
                ours += f" ({r['ours_label'][0]},{r['ours_label'][1]})"
            cells += [paper, ours, _pct(r['rel_error'])]
        lines.append(f'| {i + 1} | ' + ' | '.join(cells) + ' |')
    table2 = '\n'.join(lines)
    e = result['eq62']
    ours, paper, err = (np.asarray(e[k]) for k in ('ours', 'paper', 'rel_error'))
    off = ~np.eye(len(ours), dtype=bool)
    diag = range(min(3, len(ours)))
    eq62 = (f'Eq. (62), DC gain g = C K\u207b\u00b9 B at 600 kgf: every entry within '
            f"{100 * e['max_abs_rel_error']:.2f} % (diagonal "
            + ' / '.join(f'{1e3 * ours[i, i]:.4f}' for i in diag) + ' against '
            + ' / '.join(f'{1e3 * paper[i, i]:.4f}' for i in diag)
            + f' \u00d7 10\u207b\u00b3 m/N; off-diagonal entries within '
            f'{100 * np.abs(err[off]).max():.2f} %).')
    p = StripParameters()
    header = (f'| tension | paper | ours {p.mesh_nx}\u00d7{p.mesh_ny} | error | '
              + ' | '.join(f'{nx}\u00d7{ny}' for nx, ny in fine) + ' |')
    lines = [header, '|---|---|---|---|' + '---|' * len(fine)]
    for i, r in enumerate(result['table3']):
        lines.append(f"| {r['tension_kgf']:.0f} kgf | {r['paper']:.1f} | {r['k_crit']:.1f} | "
                     f"{_pct(r['rel_error'])} | "
                     + ' | '.join(f'{ks[i]:.1f}' for ks in fine.values()) + ' |')
    return '\n\n'.join([table2, eq62, '\n'.join(lines)])


def k_crit_on_meshes(params: StripParameters, tensions_n, meshes=README_MESHES) -> dict:
    """K_crit [N/m] at each tension on each (nx, ny) mesh (mesh convergence)."""
    import dataclasses
    out = {}
    for nx, ny in meshes:
        model = build_fe_model(dataclasses.replace(params, mesh_nx=nx, mesh_ny=ny))
        out[(nx, ny)] = [k_crit_equal(dc_gain(model, t)) for t in tensions_n]
    return out
