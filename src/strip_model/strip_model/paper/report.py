"""The Markdown report: every part run, its figures and CSV files written, ours beside
the paper's numbers, with what matches, what differs, and the choices made."""

from __future__ import annotations

import json
import os
import platform
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from ..params import StripParameters
from . import (beyond, closedloop, compliance, csvout, dcgain, discrete, figures, modes,
               vibration)


@dataclass(frozen=True)
class Part:
    """One analysis: run(**options) -> result, summary, figures, CSV, report section."""

    name: str
    title: str
    run: Callable
    summary: Callable
    figures: Callable
    csv: Callable
    section: Callable


def _pct(x) -> str:
    return f'{100 * x:+.2f} %'


def _fig(names) -> str:
    names = names if isinstance(names, list) else [names]
    return '\n'.join(f'![{n}]({n})' for n in names) + '\n'


def _modes_findings(res) -> str:
    blocks = [b for b in res['tensions'] if b['table2']]
    worst = max(b['max_abs_rel_error'] for b in blocks)
    mis = [(b['tension_kgf'], r) for b in blocks for r in b['table2'] if r['misprint']]
    text = f'Every frequency of Table 2 is reproduced within {100 * worst:.2f} %'
    if mis:
        kgf, r = mis[0]
        text += (f" except row {r['row']} at {kgf:.0f} kgf ({r['paper_hz']} Hz): no mode of "
                 f"the strip lies within 3 % of it (nearest seen: {r['ours_hz']:.2f} Hz), and "
                 'it is almost the value of the same row at 800 kgf, so we read it as a '
                 'misprint')
    rows_my1 = [r['row'] for r in blocks[0]['table2'] if r['paper_label'][1] == 1]
    text += ('. The labels differ: the paper labels rows '
             + ', '.join(str(v) for v in rows_my1) + ' with one nodal line across the strip '
             '(my = 1). Such a mode has its nodal line on the actuator row (mid-height), '
             'which the paper itself says makes it uncontrollable; our modes at those '
             'frequencies are all seen by the sensors and carry nodal lines along the strip '
             'or two across it (our label column). Our my = 1 modes exist too, at other '
             "frequencies: the unfilled circles of the frequency plot. Table 2's labels are "
             'unreliable, its frequencies are not. Fig. 5 shows our first six eigenmodes, '
             "the unseen ones included; the paper's Fig. 5 is not in its text, so only the "
             'labelling convention is compared.')
    return text


def section_modes(res, figs, csvs) -> str:
    lines = ['## 1. Natural frequencies and mode shapes (Table 2, Fig. 5)\n',
             'Undamped modes of our FE model (Bogner-Fox-Schmit plate, 20 x 30 elements, '
             'clamped at both rollers, Poisson-restrained prestress). Table 2 lists the modes '
             'the actuator row sees, so each row is paired with the nearest mode whose '
             'largest sensor amplitude is at least 5 % of its peak. Labels (nx, my): nodal '
             'lines along / across the strip.\n',
             f"Mesh (Table 1): {res['mesh']['elements']} elements and "
             f"{res['mesh']['nodes']} nodes, as the paper's {res['mesh']['paper_elements']} "
             f"and {res['mesh']['paper_nodes']}; 4 out-of-plane DOFs per node "
             f"(w, w_x, w_y, w_xy) give {res['mesh']['dofs_total']} DOFs, "
             f"{res['mesh']['dofs_free']} free, where the paper's 6-DOF shells have "
             f"{res['mesh']['paper_total_dof']} (the in-plane ones do not enter the "
             'out-of-plane dynamics of a flat prestressed plate).\n']
    for b in res['tensions']:
        if not b['table2']:
            continue
        lines.append(f"\n**{b['tension_kgf']:.0f} kgf** (largest error outside misprints: "
                     f"{100 * b['max_abs_rel_error']:.2f} %)\n")
        lines.append('| row | paper [Hz] | paper label | ours [Hz] | our label | error |')
        lines.append('|---|---|---|---|---|---|')
        for r in b['table2']:
            note = ' (misprint)' if r['misprint'] else ''
            lines.append(f"| {r['row']} | {r['paper_hz']:.4f} | ({r['paper_label'][0]},"
                         f"{r['paper_label'][1]}) | {r['ours_hz']:.4f} | ({r['ours_label'][0]},"
                         f"{r['ours_label'][1]}) | {_pct(r['rel_error'])}{note} |")
    lines.append('\n' + _fig(figs))
    lines.append('**What matches, what differs.** ' + _modes_findings(res) + '\n')
    lines.append(f"Data: {', '.join(csvs)}.\n")
    return '\n'.join(lines)


def section_compliance(res, figs, csvs) -> str:
    full = np.array(res['full_db'])
    f = np.array(res['freqs_hz'])
    o = res['max_deviation_output'] - 1
    below_peak = full[o].max() - full[o][np.argmin(np.abs(f - res['max_deviation_at_hz']))]
    lines = [
        '## 2. Compliance of the full and the reduced model (Figs. 6 and 8)\n',
        f"Input {res['input']} (edge actuator) to outputs 1-5 at {res['tension_kgf']:.0f} kgf, "
        f"Rayleigh damping D = beta K with beta = {res['beta_s']:g} s (section 2.5). Full "
        f"model: {res['full_dof']} free DOFs, evaluated exactly by the complete modal sum "
        '(stiffness-proportional damping is diagonalized by the undamped modes). Reduced: '
        f"q = {res['q']} Krylov vectors per input expanded at s = 0 (eqs. 14-20), "
        f"{res['reduced_order']} states in all.\n",
        '| quantity | value |', '|---|---|',
        f"| all five outputs within 1 dB of the full model | 0 to "
        f"{res['within_1_db_up_to_hz']:.2f} Hz |",
        f"| largest deviation, 0-30 Hz | {res['max_deviation_below_30_hz_db']:.3f} dB |",
        f"| largest deviation, 0-{f[-1]:g} Hz | {res['max_deviation_db']:.2f} dB at "
        f"{res['max_deviation_at_hz']:.2f} Hz, output {res['max_deviation_output']} "
        f"({below_peak:.0f} dB below that channel's peak) |",
        f"| DC gain y1/u1, full / reduced [m/N] | {res['dc_gain_full_m_per_n'][0]:.6e} / "
        f"{res['dc_gain_reduced_m_per_n'][0]:.6e} |", '',
        'Dependence on q (vectors per input):\n',
        f'| q | largest deviation 0-{f[-1]:g} Hz [dB] | largest deviation 0-30 Hz [dB] |',
        '|---|---|---|']
    for qc in res['q_sensitivity']:
        lines.append(f"| {qc['q']} | {qc['max_deviation_db']:.3f} | "
                     f"{qc['max_deviation_below_30_hz_db']:.2e} |")
    lines += [
        '', _fig(figs),
        '**What matches, what differs.** As in Figs. 6 and 8, u1 acts most on the collocated '
        'y1, and the reduced model lies on the full one through the first modes (the ones '
        "that decide K_crit and the 5 Hz response). Unlike the paper's claim of a match "
        'over the whole 0-50 Hz band, with q = 16 per input our reduced cross-transfer '
        f"functions drift above about {res['within_1_db_up_to_hz']:.0f} Hz, by up to "
        f"{res['max_deviation_db']:.1f} dB near anti-resonances of the far outputs, "
        f'where the response is {below_peak:.0f} dB below the peak: a one-point (s = 0) '
        'Krylov basis '
        'matches q moments of an off-diagonal transfer function and 2q of a collocated one, '
        'so its accuracy falls with frequency. The collocated y1 stays within a fraction of '
        'a dB. Doubling q removes the drift (table above). The paper gives no numbers for '
        'these figures, so the comparison is of shape.\n',
        f"Data: {', '.join(csvs)}.\n"]
    return '\n'.join(lines)


def section_dcgain(res, figs, csvs) -> str:
    g = np.array(res['g_m_per_n']) * 1e3
    lines = ['## 3. DC gain, det(I - K g) and K_crit against tension (eq. 62, Fig. 12, '
             'Table 3)\n',
             f"g = C K(T)^-1 B at {res['tension_kgf']:.0f} kgf, in 1e-3 m/N (eq. 48); in "
             'brackets the relative error against eq. (62):\n',
             '| | u1 | u2 | u3 | u4 | u5 |', '|---|---|---|---|---|---|']
    rel = np.array(res['eq62']['rel_error']) if 'eq62' in res else None
    for i in range(g.shape[0]):
        cells = [f'{g[i, j]:.4f}' + (f' ({100 * rel[i, j]:+.2f} %)' if rel is not None else '')
                 for j in range(g.shape[1])]
        lines.append(f'| y{i + 1} | ' + ' | '.join(cells) + ' |')
    if 'eq62' in res:
        lines.append(f"\nLargest entry error: {100 * res['eq62']['max_abs_rel_error']:.2f} %. "
                     f"K_crit from the paper's printed g: "
                     f"{res['eq62']['k_crit_of_paper_g']:.1f} N/m (paper: 2491.5, the "
                     'difference is the 4-digit rounding of eq. 62); from ours: '
                     f"{res['k_crit_n_per_m']:.1f} N/m.\n")
    lines += ['\n**Table 3** (K_PPF at instability [N/m]):\n',
              '| tension | ours | paper, calculated | error | experiments (5/10/15/20/30 Hz) '
              '| experiment mean vs ours | ours with magnet stiffness | experiment mean vs '
              'that |', '|---|---|---|---|---|---|---|---|']
    for r in res['table3']:
        ex = '/'.join(str(v) for v in r['experiments'].values())
        lines.append(f"| {r['tension_kgf']:.0f} kgf | {r['ours_n_per_m']:.1f} | "
                     f"{r['paper_calculated']} | {_pct(r['rel_error'])} | {ex} | "
                     f"{_pct((r['experiment_mean'] - r['ours_n_per_m']) / r['ours_n_per_m'])} | "
                     f"{r['with_magnet_stiffness_n_per_m']:.1f} | "
                     f"{_pct(r['experiment_mean_rel_to_with_magnets'])} |")
    cv = res['k_crit_curve']
    rel_ex = np.concatenate([r['experiment_rel_to_ours'] for r in res['table3']]) * 100
    lo_ex, hi_ex = rel_ex.min(), rel_ex.max()
    n_below, n_ex = int(np.sum(rel_ex < 0)), rel_ex.size
    f17, r17 = res['fig17']['paper_breakout_n_per_m'], res['fig17']['rel_to_ours']
    mag = [100 * r['experiment_mean_rel_to_with_magnets'] for r in res['table3']]
    mag_lo, mag_hi = min(mag), max(mag)
    below_all = ('every' if all(
        min(r['experiments'].values()) > r['with_magnet_stiffness_n_per_m']
        for r in res['table3']) else 'nearly every')
    lines += ['', _fig(figs),
              '**What matches, what differs.** g is symmetric, positive definite and '
              'centro-symmetric like eq. (62), every entry within 1 %; det(I - K g) falls '
              'from 1 and first crosses zero at K_crit = 1/lambda_max(g), the smallest root '
              'of eq. (50), at all three tensions (Fig. 12). Our K_crit is 0.3-0.5 % above '
              "the paper's calculated row: our strip is very slightly stiffer (Table 2 "
              'frequencies 0.01-0.05 % high at the first modes, where most of g lives). The '
              f'experiments scatter by {lo_ex:+.0f} to {hi_ex:+.0f} % around our value, as '
              f'in the paper; {n_below} of {n_ex} lie below it, more so at higher tension. '
              "The pilot magnets' negative stiffness (left out of the calculation, as in "
              f"the paper; {res['magnet_negative_stiffness_n_per_m']:.0f} N/m per actuator "
              'at the 0.65 A bias, `strip_model.actuator`) would lower the limit by exactly '
              f'that much, to below {below_all} experiment (the experiment means lie '
              f'{mag_lo:+.0f} to {mag_hi:+.0f} % above it): the measured limits agree better '
              'with the plain model, so on the pilot line the amplifiers or the magnets '
              'must leave less negative stiffness than the ideal i^2/g^2 law gives. '
              f"Fig. 17's break-out at 600 kgf (5 Hz filter, 'around "
              f"{f17[0]:.0f}-{f17[1]:.0f}') lies {100 * r17[0]:+.0f} to {100 * r17[1]:+.0f} % "
              "from our limit, slightly above Table 3's own entry for that case. "
              'The curve '
              f"rises from {cv['k_crit_n_per_m'][0]:.0f} N/m at {cv['tension_kgf'][0]:.0f} kgf "
              f"to {cv['k_crit_n_per_m'][-1]:.0f} N/m at {cv['tension_kgf'][-1]:.0f} kgf, "
              'nearly proportional to the tension (the membrane stiffness dominates the '
              'bending stiffness of a 0.8 mm strip).\n',
              f"Data: {', '.join(csvs)}.\n"]
    return '\n'.join(lines)


def section_root_locus(res, figs, csvs) -> str:
    lines = ['## 4. Root locus with PPF and integral control (Fig. 13)\n',
             f"Closed loop of eq. (59) at {res['tension_kgf']:.0f} kgf: the reduced strip "
             '(5 blocks x 16 vectors, 160 states) with five PPF filters '
             f"(w_f = 2 pi {res['filter_hz']:g} rad/s, xi_f = 0.7, u = K_PPF p) and "
             f"integrators u_int' = -K_int y, K_int = {res['k_int']:g} N/(m s); all five "
             'gains equal. The crossing gain is solved to 1e-6 N/m on the largest real part '
             'of the eigenvalues (Brent).\n',
             '| quantity | ours | paper |', '|---|---|---|',
             f"| K_PPF where the roots cross | {res['k_cross_n_per_m']:.3f} N/m | "
             f"{res['paper_k_cross_n_per_m']} N/m ({_pct(res['rel_error_vs_paper'])}) |",
             f"| K_crit from the DC gain (eq. 50), same reduced model | "
             f"{res['k_crit_dc_n_per_m']:.3f} N/m | 2491.5 N/m |",
             f"| crossing root | {res['crossing_root'][0]:.1e} +/- "
             f"{res['crossing_root'][1]:.4f}j 1/s | near the origin |", '',
             'Crossing against the filter frequency (same K_int):\n',
             '| w_f / 2 pi [Hz] | K_PPF at crossing [N/m] | vs DC K_crit | crossing '
             'frequency [rad/s] |', '|---|---|---|---|']
    for c in res['filter_check']:
        lines.append(f"| {c['filter_hz']:g} | {c['k_cross_n_per_m']:.3f} | "
                     f"{_pct(c['rel_to_dc_k_crit'])} | {c['crossing_root'][1]:.4f} |")
    shifts = [c['k_cross_n_per_m'] - res['k_crit_dc_n_per_m'] for c in res['filter_check']]
    shift_lo, shift_hi = min(shifts), max(shifts)
    sc = res['sign_check']
    neg = sc['negative_ppf']
    lines += ['', 'Sign conventions (the paper states u = +K_PPF p and '
              "u_int' = -K_int y; flipped, with the same w_f):\n",
              '| convention | result |', '|---|---|',
              '| u = -K_PPF p (negative feedback through the filter) | ' +
              (f"unstable from K_PPF = {neg['k_cross_n_per_m']:.1f} N/m, a complex pair at "
               f"{neg['crossing_hz']:.2f} Hz |" if neg else 'no crossing found |'),
              f"| u_int' = +K_int y (K_int = {sc['k_int_si']:g}) | unstable at any K_PPF: "
              f"a real root at +{sc['positive_integral_growth_per_s']:.4f} 1/s even at "
              'K_PPF = 0 |']
    lines += ['', _fig(figs),
              '**What matches, what differs.** As in Fig. 13(a) the roots leaving the PPF '
              'poles travel left and down toward the real axis; as in Fig. 13(b) the '
              'integrator roots start at -K_int lambda_i(g) (crosses), move left along the '
              'negative real axis, meet a root coming from the PPF loop, turn back as a '
              'complex pair and cross the imaginary axis at a low frequency '
              f"({res['crossing_root'][1]:.2f} rad/s), next to the DC limit: "
              f"{res['k_cross_n_per_m']:.2f} N/m against {res['k_crit_dc_n_per_m']:.2f} "
              'N/m, the same 0.3 % above the paper as our K_crit. The filter frequency moves '
              f"the crossing by at most {100 * res['filter_check_spread_rel']:.3f} % "
              f"({res['filter_check_spread_n_per_m']:.2f} N/m over 1-30 Hz): without the "
              'integrator it does not move it at all (the limit is the DC condition), and '
              f'the slow integrator shifts it by {shift_lo:+.2f} to {shift_hi:+.2f} N/m, '
              'upward for slow filters and downward for fast ones. The loop is the '
              "paper's non-minimal block form of eq. (17): each physical mode appears once "
              'per input block, and the copies that no actuator combination reaches keep '
              'their open-loop eigenvalues (the points that do not move in the locus).\n',
              f"Data: {', '.join(csvs)}.\n"]
    return '\n'.join(lines)


def section_threshold(res, figs, csvs) -> str:
    si, mm = res['readings']['si'], res['readings']['mm']
    p = res['paper']
    th = si['thresholds_n_per_m']
    lines = ['## 5. Stability threshold against K_int (Fig. 11)\n',
             f"Threshold K_PPF (first crossing of the closed loop of part 4) at "
             f"{res['tension_kgf']:.0f} kgf, w_f = 2 pi {res['filter_hz']:g} rad/s, for "
             f"K_int = {', '.join(f'{k:g}' for k in res['kint'])}.\n",
             '| quantity | ours | paper |', '|---|---|---|',
             f"| slope dK_PPF/dK_int | {res['slope_si']:.6f} | {p['slope']} quoted; "
             f"{p['slope_implied_by_endpoints']:.6f} from its end points |",
             f"| threshold at K_int = 0 | {th[0]:.3f} N/m | {p['k_at_0']} N/m |",
             f"| threshold at K_int = {res['kint'][-1]:g} | "
             + (f'{th[-1]:.3f} N/m' if th[-1] is not None else 'unstable') +
             f" | {p['k_at_77']} N/m |",
             f"| change over 0-77 | {th[-1] - th[0]:.3f} N/m | "
             f"{p['k_at_77'] - p['k_at_0']:.1f} N/m |",
             f"| largest residual of the straight-line fit | {si['fit']['max_residual']:.1e} "
             'N/m | |', '',
             'Other filter frequencies (slope from the end points):\n',
             '| w_f / 2 pi [Hz] | slope [N/m per unit K_int] |', '|---|---|']
    for o in res['other_filters']:
        lines.append(f"| {o['filter_hz']:g} | {o['slope']:.6f} |")
    lim = res['integral_only_limit_si']
    others = ', '.join(f"{o['slope']:+.4f} at {o['filter_hz']:g} Hz"
                       for o in res['other_filters']) or 'not computed'
    mm_text = ('no K_int of the grid above 0 leaves any K_PPF stable' if
               mm['stable_kint_max'] in (None, 0.0) else
               f"stable only up to K_int = {mm['stable_kint_max']:g}")
    if lim is not None:
        mm_text += (f'; the integral loop alone (K_PPF = 0) is unstable above K_int = '
                    f"{lim:.0f} N/(m s) = {lim / 1000:.2f} N/(mm s), so the paper's K_int = 10 "
                    'would be unstable by itself')
    lines += ['', _fig(figs),
              '**Units of K_int, and what matches.** With y in metres and u in newtons '
              '(K_int in N/(m s)) the threshold falls on a straight line with slope '
              f"{res['slope_si']:.6f} N/m per unit K_int: "
              f"{_pct(res['rel_error_slope_vs_quoted'])} from the quoted -0.006944, and "
              f"{_pct(res['slope_si'] / p['slope_implied_by_endpoints'] - 1)}"
              " from the -0.5/77 = -0.006494 that the paper's own end points (2491.5 -> 2491.0) "
              'give; the quoted figure looks like a transposition of 0.006494. Reading K_int '
              f"in N/(mm s) (y in mm, 1000x the loop gain) {mm_text}: that reading cannot be "
              "the paper's. We use "
              'N/(m s) everywhere. The slope depends on w_f (' + others + '); the paper '
              'does not state the w_f of Fig. 11, and 10 Hz (that of Fig. 13) reproduces '
              'its slope.\n',
              f"Data: {', '.join(csvs)}.\n"]
    return '\n'.join(lines)


def section_vibration(res, figs, csvs) -> str:
    lines = ['## 6. Vibration against K_PPF / K_crit (Fig. 14)\n',
             f"Disturbance F_d = sin(2 pi {res['f_d_hz']:g} t) N (eq. 63) at "
             f"{res['tension_kgf']:.0f} kgf, PPF only (K_int = {res['k_int']:g}, as in "
             'section 4.3). The paper does not say where F_d enters; we compute three '
             'entries: **all** (1 N at each of the five actuator points, in phase: the '
             'inputs of the G(s) the paper simulated; our default), **actuator_1** (1 N at '
             'the edge actuator only) and **uniform** (a pressure over the whole span, 1 N '
             'in total, an extra Krylov input). "Magnitude of vibration" is our steady-state '
             'displacement amplitude at the sensors, the largest of the five channels, from '
             'the closed-loop frequency response at 5 Hz.\n',
             '| w_f / 2 pi | amplitude at K = 0 (all) | best K_PPF/K_crit (all) | best / open '
             'loop: all | actuator_1 | uniform |', '|---|---|---|---|---|---|']
    ol = res['open_loop_max_m']
    for c in res['curves']:
        lines.append(f"| {c['filter_hz']:g} Hz | {ol['all'] * 1e3:.3f} mm | "
                     f"{c['all']['min_ratio']:.3f} | {c['all']['min_relative']:.3f} | "
                     f"{c['actuator_1']['min_relative']:.3f} | "
                     f"{c['uniform']['min_relative']:.3f} |")
    gaps = [abs(t['rel_difference_to_sampled']) for t in res['time_checks']
            if t['rel_difference_to_sampled'] is not None]
    sampled_gap = max(gaps, default=float('nan'))
    lines += ['', 'Time-simulation check (ZOH strip at dt = '
              f"{res['dt_s'] * 1e3:g} ms, discrete DC-matched PPF of eq. 64 in "
              '`control.ChannelController`, amplitude fitted over the last 2 s):\n',
              '| w_f / 2 pi | K_PPF/K_crit | simulated | continuous frequency response | '
              'difference | sampled-loop response | difference |',
              '|---|---|---|---|---|---|---|']
    for s in res['time_checks']:
        lines.append(f"| {s['filter_hz']:g} Hz | {s['ratio']:g} | "
                     f"{s['simulated_max_m'] * 1e3:.4f} mm | "
                     f"{s['frequency_response_max_m'] * 1e3:.4f} mm | "
                     f"{_pct(s['rel_difference'])} | " + (
                         'n/a | n/a |' if s['sampled_loop_max_m'] is None else
                         f"{s['sampled_loop_max_m'] * 1e3:.4f} mm | "
                         f"{s['rel_difference_to_sampled']:+.1e} |"))
    lines += ['', _fig(figs),
              '**What matches, what differs.** ' + _vibration_findings(res) + ' The '
              'paper shows no numbers on its y axis, so only the shapes are compared. '
              + _entry_findings(res) + ' The time simulation agrees with the continuous '
              f"frequency response within {100 * res['max_abs_rel_difference']:.1f} %, and "
              'with the frequency response of the sampled loop (ZOH strip, discrete filter) '
              f'to {sampled_gap:.0e}: the whole difference is the sampling (the hold and the '
              "filter's one-sample numerator), and it grows with the gain. Every curve is "
              'stable up to K/K_crit = 1, whatever w_f: the '
              'limit does not depend on the filter frequency, as the paper says.\n',
              f"Data: {', '.join(csvs)}.\n"]
    return '\n'.join(lines)


def section_discrete(res, figs, csvs) -> str:
    blk = res['ppf'][0]
    find = blk['eq65_finding']
    lines = ['## 7. Discrete controllers (eqs. 64-66) against the continuous ones\n',
             f"Scan time T = {res['dt_s'] * 1e3:g} ms (not printed in the paper; the DSP "
             'loop of our graph runs at 1 kHz). PPF forms: **dc_matched** (ours: the poles '
             'of eq. 65, numerator b1 = 1 + P + Q so H(1) = 1), **zoh** (exact zero-order '
             'hold), **impulse_invariant** and **paper_eq65** (the printed K_PPF,D).\n',
             f"PPF, w_f = 2 pi {blk['filter_hz']:g} rad/s:\n",
             '| form | DC gain | gain ratio at 1 / w_f / 50 Hz | phase error at 1 / w_f / 50 Hz '
             '[deg] |', '|---|---|---|---|']
    for f in blk['forms']:
        gr = ' / '.join(f'{v:.4f}' for v in f['gain_ratio_at_1_f_50_hz'])
        ph = ' / '.join(f'{v:+.3f}' for v in f['phase_error_deg_at_1_f_50_hz'])
        lines.append(f"| {f['form']} | {f['dc_gain']:.6g} | {gr} | {ph} |")
    lines += ['', 'Integral controller, K_int = ' f"{res['k_int']:g} N/(m s):\n",
              '| form | poles (z) | gain at 0.01 Hz (continuous: '
              f"{res['integral']['forms'][0]['continuous_gain_at_1e-2_hz']:.2f}) | gain near "
              'Nyquist | DC gain |', '|---|---|---|---|---|']
    for f in res['integral']['forms']:
        poles = ', '.join(f'{z[0]:+g}' for z in f['poles_z'])
        dc = 'infinite (integrator)' if f['dc_gain'] is None else f"{f['dc_gain']:.4g}"
        lines.append(f"| {f['form']} | {poles} | {f['gain_at_1e-2_hz']:.4g} | "
                     f"{f['gain_near_nyquist']:.4g} | {dc} |")
    if 'sampled_loop' in res:
        sl = res['sampled_loop']
        lines += ['', f"Stability limit of the sampled loop (ZOH strip at T, five discrete "
                  f"PPF channels, w_f = 2 pi {sl['filter_hz']:g} rad/s, "
                  f"{sl['tension_kgf']:.0f} kgf; continuous K_crit "
                  f"{sl['continuous_k_crit_n_per_m']:.3f} N/m):\n",
                  '| form | K_PPF limit [N/m] | vs continuous |', '|---|---|---|']
        for f in sl['forms']:
            lines.append(f"| {f['form']} | {f['k_crit_n_per_m']:.4f} | "
                         f"{_pct(f['rel_to_continuous'])} |")
    lines += ['', _fig(figs),
              '**Finding on eq. (65).** The poles P, Q of eq. (65) are right: they are the '
              'exact images e^{s T} of the continuous poles, and every form shares them. The '
              f"printed gain is not: its DC gain is {find['printed_dc_gain']:.1f} at "
              f"T = {res['dt_s'] * 1e3:g} ms (1/T = {find['inverse_dt']:.0f}); times T it is "
              f"{find['printed_dc_gain_times_dt']:.4f}. K_PPF,D lacks a factor T (it has units "
              'of 1/s) and uses Q where impulse invariance has sqrt(Q). Implemented as '
              'printed with K_PPF in N/m, the loop goes unstable at about K_crit/1000, '
              'so the experiments of Table 3 (2421-5265, close to the calculation) cannot '
              'have used the formula as printed (a factor T would make them agree). Our '
              'dc_matched form keeps the DC gain exactly 1 and its stability limit '
              'equals the continuous K_crit to 1e-7, because the limit is a DC property. '
              '**Eq. (66)** as printed, -K_int T/(1 + z^-1), has its pole at z = -1: no '
              'integral action (finite DC gain -K_int T/2, so no zero steady-state error) '
              'and an undamped Nyquist-frequency mode; the integrator is -K_int T/(1 - '
              'z^-1) (backward Euler), which matches -K_int/s at low frequency.\n',
              f"Data: {', '.join(csvs)}.\n"]
    return '\n'.join(lines)


def _entry_findings(res) -> str:
    """Which filter frequency is best for each disturbance entry."""
    best = {}
    for e in res['entries']:
        ranked = sorted(res['curves'], key=lambda c: c[e]['min_relative'])
        best[e] = ranked[0]['filter_hz']
    text = ('The entry changes the size of the effect (one edge actuator drives the channels '
            'unevenly; a uniform pressure acts almost like the five in-phase forces)')
    if len(set(best.values())) == 1:
        return text + (f', but for every entry the {next(iter(best.values())):g} Hz filter '
                       'gives the lowest vibration.')
    return text + ', and the best filter: ' + ', '.join(
        f'{e}: {f:g} Hz' for e, f in best.items()) + '.'


def _vibration_findings(res) -> str:
    """Per filter: does the vibration fall steadily, or rise first (Fig. 14(d))?"""
    ratios = np.array(res['ratios'])
    parts = []
    for c in res['curves']:
        rel = np.array(c['all']['relative_to_open_loop'])
        peak = int(np.argmax(rel))
        text = f"w_f = {c['filter_hz']:g} Hz: "
        if rel[peak] > 1.01:
            text += (f'rises to {rel[peak]:.2f} x the open loop at K/K_crit = '
                     f'{ratios[peak]:.2f}, then falls to {rel[-1]:.2f} x')
        else:
            text += f'falls steadily to {rel[-1]:.2f} x the open loop'
        parts.append(text)
    return ('With the disturbance at all five actuators: ' + '; '.join(parts) + '. As in '
            'the paper, the 1 Hz filter barely helps, the filter matched to the disturbance '
            '(5 Hz) does best and reduces the vibration steadily, and a filter above the '
            'disturbance frequency shows a temporary increase: it adds little phase at 5 Hz, '
            'so positive position feedback acts there as a negative stiffness and moves the '
            'first mode (7.3 Hz) down through 5 Hz before the added damping wins. The paper '
            'sees that increase only at 20 Hz and calls 10 Hz almost as good as 5 Hz; ours '
            'rises at 10 Hz too. The size of the hump depends on the modelled damping '
            '(Rayleigh beta only, no air damping) and on the amplitude measure, which the '
            'paper does not define.')


PARTS = {
    'modes': Part('modes', 'Natural frequencies and mode shapes', modes.run, modes.summary,
                  lambda r, o: [figures.frequencies(r, o), figures.mode_shapes(r, o)],
                  csvout.modes, section_modes),
    'compliance': Part('compliance', 'Compliance full vs reduced', compliance.run,
                       compliance.summary, figures.compliance, csvout.compliance,
                       section_compliance),
    'dc-gain': Part('dc-gain', 'DC gain, det, K_crit', dcgain.run, dcgain.summary,
                    lambda r, o: [figures.det_curve(r, o), figures.k_crit_curve(r, o)],
                    csvout.dcgain, section_dcgain),
    'root-locus': Part('root-locus', 'Root locus', closedloop.run_root_locus,
                       closedloop.root_locus_summary, figures.root_locus, csvout.root_locus,
                       section_root_locus),
    'threshold': Part('threshold', 'Threshold vs K_int', closedloop.run_threshold,
                      lambda r: r, figures.threshold, csvout.threshold, section_threshold),
    'vibration': Part('vibration', 'Vibration vs K_PPF', vibration.run, vibration.summary,
                      figures.vibration, csvout.vibration, section_vibration),
    'discrete': Part('discrete', 'Discrete controllers', discrete.run, discrete.summary,
                     figures.discrete, csvout.discrete, section_discrete),
    'beyond': Part('beyond', 'Beyond the paper', beyond.run, beyond.summary, beyond.figures,
                   beyond.csv, beyond.section),
}


def write_part(part: Part, result: dict, out: Path) -> str:
    """Figures and CSV of one part into out; returns its Markdown section."""
    out.mkdir(parents=True, exist_ok=True)
    figs = part.figures(result, out)
    csvs = part.csv(result, out)
    return part.section(result, figs, csvs)


HEADER = """# Jung et al. (2013) regenerated from our strip model

Generated by `strip-analyze report` in {seconds:.1f} s on {machine}. Every number of the
paper (ISIJ Int. 53(5) 854-865) sits beside ours; figures are PNG, curves are CSV in this
folder, all numbers also in `results.json`. Units SI: K_PPF in N/m (force per metre of
filtered displacement), g in m/N, K_int in N/(m s); tensions in kgf as in the paper.

Model: {params}. Reduced model: Krylov, q = 16 vectors per input, Rayleigh beta = 0.001 s.

Choices where the paper is silent (each shown with its effect in its part):
- Table 2 is paired with modes seen at the actuator row (part 1).
- K_int is in N/(m s) with y in m: it reproduces the paper's Fig. 11 slope; N/(mm s) does
  not (part 5).
- PPF feedback is positive, u = +K_PPF p; the integral loop negative, u_int' = -K_int y.
- Fig. 14's disturbance enters at all five actuators (1 N each); one actuator and a
  uniform pressure are shown too. Magnitude = largest steady-state sensor amplitude (part 6).
- Scan time 1 ms; our discrete PPF is DC-matched (part 7).

Contents: {contents}
"""


def run_all(params: StripParameters, out: Path, progress: bool = False, options=None,
            log=None, full_json: bool = False) -> dict:
    """Run every part, write figures, CSV, results.json and report.md into out; with
    full_json also results-full.json, every part's complete result (all curves)."""
    options = options or {}
    out.mkdir(parents=True, exist_ok=True)
    start = time.monotonic()
    results, sections, timings = {}, [], {}
    for name, part in PARTS.items():
        t0 = time.monotonic()
        result = part.run(params=params, progress=progress, **options.get(name, {}))
        results[name] = result
        sections.append(write_part(part, result, out))
        timings[name] = time.monotonic() - t0
        if log:
            log(f'{name}: {timings[name]:.1f} s')
    seconds = time.monotonic() - start
    load = os.getloadavg()[0] if hasattr(os, 'getloadavg') else float('nan')
    machine = (f'{platform.node()} ({platform.machine()}, {os.cpu_count()} CPUs, load '
               f'average {load:.1f} at the end, Python {platform.python_version()})')
    p = params
    text = HEADER.format(
        seconds=seconds, machine=machine,
        params=(f'{p.width_m:g} x {p.length_m:g} m, {p.thickness_m * 1e3:g} mm, E = '
                f'{p.youngs_modulus_pa:.3g} Pa, nu = {p.poisson_ratio:g}, rho = '
                f'{p.density_kg_m3:g} kg/m3, mesh {p.mesh_nx} x {p.mesh_ny}, prestress '
                f'{p.prestress}'),
        contents=', '.join(f'{i + 1}. {part.title}' for i, part in enumerate(PARTS.values())))
    (out / 'report.md').write_text(text + '\n' + '\n'.join(sections))
    summaries = {name: PARTS[name].summary(r) for name, r in results.items()}
    summaries['timings_s'] = timings | {'total': seconds}
    (out / 'results.json').write_text(json.dumps(summaries, indent=1, default=_json_default))
    if full_json:
        (out / 'results-full.json').write_text(json.dumps(results, default=_json_default))
    return summaries


def _json_default(value):
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f'not JSON serializable: {type(value).__name__}')
