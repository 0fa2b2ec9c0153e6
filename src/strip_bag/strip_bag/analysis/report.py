"""Tables of `strip-bag analyze`: the per-phase summary, report.md and the CSV files."""

import csv

import numpy as np

from .signals import KGF, N_CHANNELS, Analysis, _step_series


def summary_table(a: Analysis) -> str:
    """The per-phase summary as a Markdown table."""
    lines = ['| # | phase | start [s] | duration [s] | tension [kgf] | K_PPF [N/m] | '
             'vibration RMS [mm] (max ch.) | peak [mm] | flatness error [mm] | '
             'reduction vs reference | errors |',
             '|---|---|---|---|---|---|---|---|---|---|---|']
    for i, p in enumerate(a.phases, 1):
        red = (f'{p.reduction_pct:.1f} % (vs {p.reference}) = {p.reduction_db:+.1f} dB'
               if np.isfinite(p.reduction_pct) else '-')
        lines.append(
            f'| {i} | {p.name} | {p.start_s:.2f} | {p.duration_s:.2f} | '
            f'{_fmt(p.tension_n / KGF, 0)} | {_fmt(p.k_ppf, 0)} | '
            f'{_fmt(np.nanmax(p.rms_m) * 1e3, 3)} | {_fmt(np.nanmax(p.peak_m) * 1e3, 3)} | '
            f'{_fmt(p.flatness_m * 1e3, 3)} | {red} | {p.errors or "-"} |')
    return '\n'.join(lines)


def _fmt(v, digits):
    return f'{v:.{digits}f}' if v is not None and np.isfinite(v) else '-'


def write_csv(a, out):
    """timeseries.csv, phases.csv, events.csv in out."""
    force_at = np.full((len(a.tw), N_CHANNELS), np.nan)
    if len(a.force_t):
        idx = np.clip(np.searchsorted(a.force_t, a.tw, side='right') - 1, 0, None)
        force_at = a.force[idx]
    w_at = a.w[np.clip(np.searchsorted(a.t, a.tw, side='right') - 1, 0, None)]
    tension = _step_series(a.tension, a.tw)
    gain = _step_series(a.k_ppf, a.tw)
    kc = _step_series([(t, v) for t, v, label in a.k_crit if label.startswith('K_crit true')]
                      or [(t, v) for t, v, _ in a.k_crit], a.tw)
    header = (['time_s'] + [f'displacement_{i}_m' for i in range(1, 6)]
              + [f'vibration_rms_{i}_m' for i in range(1, 6)]
              + [f'vibration_peak_{i}_m' for i in range(1, 6)]
              + [f'mean_displacement_{i}_m' for i in range(1, 6)]
              + ['flatness_error_m'] + [f'force_command_{i}_n' for i in range(1, 6)]
              + ['tension_n', 'k_ppf_n_per_m', 'k_crit_n_per_m', 'phase'])
    phase_idx = np.searchsorted([p.start_s for p in a.phases], a.tw, side='right') - 1
    with open(out / 'timeseries.csv', 'w', newline='') as f:
        writer = csv.writer(f)
        writer.writerow(header)
        for k in range(len(a.tw)):
            row = ([f'{a.tw[k]:.4f}'] + [f'{v:.6e}' for v in w_at[k]]
                   + [f'{v:.6e}' for v in a.rms[k]] + [f'{v:.6e}' for v in a.peak[k]]
                   + [f'{v:.6e}' for v in a.mean[k]] + [f'{a.flatness[k]:.6e}']
                   + [f'{v:.4f}' for v in force_at[k]]
                   + [f'{tension[k]:.2f}', f'{gain[k]:.2f}', f'{kc[k]:.2f}',
                      a.phases[max(phase_idx[k], 0)].name if a.phases else ''])
            writer.writerow(row)
    with open(out / 'phases.csv', 'w', newline='') as f:
        writer = csv.writer(f)
        writer.writerow(['phase', 'start_s', 'end_s', 'control', 'tension_n', 'k_ppf_n_per_m',
                         'contact_fault'] + [f'rms_{i}_m' for i in range(1, 6)]
                        + [f'peak_{i}_m' for i in range(1, 6)]
                        + ['flatness_error_m', 'reference', 'reduction_pct', 'reduction_db'])
        for p in a.phases:
            writer.writerow([p.name, f'{p.start_s:.4f}', f'{p.end_s:.4f}', int(p.control),
                             f'{p.tension_n:.2f}', f'{p.k_ppf:.2f}', int(bool(p.fault))]
                            + [f'{v:.6e}' for v in p.rms_m] + [f'{v:.6e}' for v in p.peak_m]
                            + [f'{p.flatness_m:.6e}', p.reference, f'{p.reduction_pct:.2f}',
                               f'{p.reduction_db:.2f}'])
    with open(out / 'events.csv', 'w', newline='') as f:
        writer = csv.writer(f)
        writer.writerow(['time_s', 'level', 'source', 'message'])
        for ts, level, source, message in a.events:
            writer.writerow([f'{ts:.4f}', {1: 'WARN', 2: 'ERROR', 3: 'STALE'}.get(level, level),
                             source, message])


def write_report(a, bag, rec, out, plots, summary, window_s):
    """report.md in out: the summary, the plots, scenario events, faults."""
    lines = [f'# Session analysis: {bag.path.name}', '',
             f'- bag: `{bag.path}` ({", ".join(f.name for f in bag.files)})',
             f'- displacement from {a.source}, {len(a.t)} samples, '
             f'dt = {a.dt * 1e3:.3f} ms, {a.t[-1] - a.t[0]:.2f} s',
             f'- sliding window {window_s:g} s; phases from change points of the data '
             '(control on/off, K_PPF, tension, contact faults)'
             + (', named after the scenario' if a.scenario_phases else ''),
             '- messages: ' + ', '.join(f'{t} {n}' for t, n in sorted(rec.counts.items()))]
    if rec.undecodable:
        lines.append('- not decoded: ' + ', '.join(f'{t} {n}' for t, n in
                                                    rec.undecodable.items()))
    if a.damage:
        lines += ['', '**Damaged recording:** ' + a.damage.replace('\n', ' ')]
    if a.scenario_note:
        lines += ['', a.scenario_note]
    lines += ['', '## Summary per phase', '', summary, '',
              'Vibration RMS: displacement minus its window mean, RMS over the settled part '
              'of the phase (its first second, at most 30 %, skipped), largest channel. '
              'Reduction: 1 - RMS/RMS of the open-loop reference phase at the same tension '
              '(mean square over channels). Errors: ERROR status changes in the phase '
              '(see the events below).', '',
              '## Plots', '']
    for p in plots:
        lines += [f'![{p.stem}]({p.name})', '']
    if a.scenario_events:
        lines += ['## Scenario events', '', '| time [s] | event |', '|---|---|']
        lines += [f'| {t:.3f} | {text} |' for t, text in a.scenario_events]
        lines.append('')
    lines += ['## Faults, events (changes of status only) and operator commands', '']
    if a.events:
        lines += ['| time [s] | level | source | message |', '|---|---|---|---|']
        names = {0: 'OK', 1: 'WARN', 2: 'ERROR', 3: 'STALE'}
        lines += [f'| {ts:.3f} | {names.get(lv, lv)} | {src} | {msg} |'
                  for ts, lv, src, msg in a.events[:200]]
        if len(a.events) > 200:
            lines.append(f'\n({len(a.events) - 200} more in events.csv)')
    else:
        lines.append('none recorded')
    lines += ['', 'Files: `timeseries.csv` (every window step), `phases.csv`, `events.csv`.']
    (out / 'report.md').write_text('\n'.join(lines) + '\n')
