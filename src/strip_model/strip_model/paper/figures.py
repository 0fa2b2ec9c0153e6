"""Figures of the analyses (matplotlib, Agg backend): one function per figure, PNG out."""

from __future__ import annotations

from pathlib import Path

import numpy as np

DPI = 110


def _plt():
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    return plt


def _save(fig, path: Path) -> str:
    fig.savefig(path, dpi=DPI, bbox_inches='tight')
    _plt().close(fig)
    return path.name


def mode_shapes(res: dict, out: Path) -> str:
    """Fig. 5: first mode shapes at the first tension, actuators marked."""
    plt = _plt()
    sh = res['shapes']
    n = len(sh['w'])
    cols = 3
    rows = int(np.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(9, 4.7 * rows), squeeze=False)
    fig.subplots_adjust(hspace=0.35, wspace=0.35)
    x, y = np.array(sh['x_m']), np.array(sh['y_m'])
    for i, ax in enumerate(axes.flat):
        if i >= n:
            ax.axis('off')
            continue
        w = np.array(sh['w'][i])
        w = w / np.abs(w).max()
        ax.contourf(x, y, w, levels=np.linspace(-1, 1, 21), cmap='RdBu_r')
        ax.contour(x, y, w, levels=[0.0], colors='k', linewidths=1.0)
        ax.plot(sh['actuator_x_m'], [sh['sensor_y_m']] * len(sh['actuator_x_m']), 'ks',
                ms=5)
        m = sh['modes'][i]
        ax.set_title(f"mode {i + 1}: {m['frequency_hz']:.2f} Hz, ({m['nx']},{m['my']})\n"
                     f"seen at sensors: {m['visibility']:.2f}", fontsize=9)
        ax.set_aspect('equal')
        ax.set_xlabel('x across width [m]', fontsize=8)
        ax.set_ylabel('y along strip [m]', fontsize=8)
    fig.suptitle(f"First mode shapes at {sh['tension_kgf']:.0f} kgf (nodal lines black, "
                 'actuators as squares)', fontsize=10)
    return _save(fig, out / 'fig05_mode_shapes.png')


def frequencies(res: dict, out: Path) -> str:
    """Table 2 as a plot: our visible modes against tension, the paper's values marked."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    blocks = res['tensions']
    for b in blocks:
        vis = [m['frequency_hz'] for m in b['modes'] if m['visibility'] >= 0.05]
        hid = [m['frequency_hz'] for m in b['modes'] if m['visibility'] < 0.05]
        ax.plot([b['tension_kgf']] * len(vis), vis, 'o', color='C0', ms=5)
        ax.plot([b['tension_kgf']] * len(hid), hid, 'o', mfc='none', color='0.6', ms=5)
        if b['table2']:
            ax.plot([b['tension_kgf'] + 15] * len(b['table2']),
                    [r['paper_hz'] for r in b['table2']], 'x', color='C3', ms=6)
    ax.plot([], [], 'o', color='C0', label='ours, seen at the sensor row')
    ax.plot([], [], 'o', mfc='none', color='0.6', label='ours, not seen (nodal line at row)')
    ax.plot([], [], 'x', color='C3', label='paper, Table 2 (offset for clarity)')
    ax.set_xlabel('tension [kgf]')
    ax.set_ylabel('natural frequency [Hz]')
    ax.set_ylim(0, 60)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title('Natural frequencies against tension (Table 2)')
    return _save(fig, out / 'fig_table2_frequencies.png')


def compliance(res: dict, out: Path) -> str:
    """Figs. 6 and 8: |H_i1| full vs reduced, and their difference in dB."""
    plt = _plt()
    f = np.array(res['freqs_hz'])
    full, red = np.array(res['full_db']), np.array(res['reduced_db'])
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(8, 7), sharex=True,
                                  gridspec_kw={'height_ratios': [3, 1]})
    for i in range(full.shape[0]):
        ax.plot(f, full[i], color=f'C{i}', lw=1.4, label=f'full, y{i + 1}')
        ax.plot(f, red[i], color='k', lw=0.8, ls='--')
        ax2.plot(f, red[i] - full[i], color=f'C{i}', lw=1)
    ax.plot([], [], 'k--', lw=0.8, label=f"reduced (q = {res['q']} per input)")
    ax.set_ylabel(f"|H_i{res['input']}| [dB re 1 m/N]")
    ax.set_title(f"Compliance, input {res['input']} to outputs 1-5, "
                 f"{res['tension_kgf']:.0f} kgf, beta = {res['beta_s']:g} s (Figs. 6, 8)")
    ax.legend(fontsize=8, ncol=2)
    ax.grid(alpha=0.3)
    ax2.set_ylabel('reduced - full [dB]')
    ax2.set_xlabel('frequency [Hz]')
    ax2.grid(alpha=0.3)
    return _save(fig, out / 'fig06_08_compliance.png')


def det_curve(res: dict, out: Path) -> str:
    """Fig. 12: det(I - K g) against K for each tension, K_crit marked."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    k = np.array(res['fig12']['k_n_per_m'])
    for i, c in enumerate(res['fig12']['curves']):
        ax.plot(k, c['det'], color=f'C{i}', label=f"{c['tension_kgf']:.0f} kgf")
        ax.axvline(c['k_crit_n_per_m'], color=f'C{i}', ls=':', lw=1)
        ax.plot(c['k_crit_n_per_m'], 0, 'o', color=f'C{i}')
    ax.axhline(0, color='k', lw=0.8)
    ax.set_ylim(-0.6, 1.05)
    ax.set_xlabel('K_PPF [N/m]')
    ax.set_ylabel('det(I - K g)')
    ax.set_title('Determinant of eq. (49) against the PPF gain (Fig. 12); dots: K_crit')
    ax.legend()
    ax.grid(alpha=0.3)
    return _save(fig, out / 'fig12_det.png')


def k_crit_curve(res: dict, out: Path) -> str:
    """K_crit against tension with Table 3's calculated and experimental values."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    cv = res['k_crit_curve']
    ax.plot(cv['tension_kgf'], cv['k_crit_n_per_m'], 'C0-', label='ours, 1/lambda_max(g)')
    if 'magnet_negative_stiffness_n_per_m' in res:
        k_neg = res['magnet_negative_stiffness_n_per_m']
        ax.plot(cv['tension_kgf'], np.array(cv['k_crit_n_per_m']) - k_neg, 'C0--', lw=1,
                label=f"ours minus the magnets' negative stiffness ({k_neg:.0f} N/m)")
    t3 = res['table3']
    ax.plot([r['tension_kgf'] for r in t3], [r['paper_calculated'] for r in t3], 'kD',
            mfc='none', ms=8, label='Table 3, calculated')
    markers = 'v^<>s'
    for j, name in enumerate(t3[0]['experiments']):
        ax.plot([r['tension_kgf'] for r in t3], [r['experiments'][name] for r in t3],
                markers[j % 5], color=f'C{j + 1}', ms=5,
                label=f"Table 3, experiment w_f = {name.replace('_hz', ' Hz')}")
    ax.set_xlabel('tension [kgf]')
    ax.set_ylabel('K_PPF at instability [N/m]')
    ax.set_title('Stability limit against tension (Table 3)')
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc='lower right')
    return _save(fig, out / 'fig_kcrit_tension.png')


def root_locus(res: dict, out: Path) -> str:
    """Fig. 13: (a) around the PPF poles, (b) around the integrator poles."""
    plt = _plt()
    import matplotlib.colors as mcolors
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11.5, 4.8))
    fig.subplots_adjust(wspace=0.28)
    ks = np.array(res['locus_k'])
    norm = mcolors.Normalize(0, ks.max())
    pts = np.array([z for pts in res['locus'] for z in pts])
    kk = np.concatenate([np.full(len(p), k) for k, p in zip(ks, res['locus'])])
    beyond = kk > res['k_cross_n_per_m']
    for ax in (a1, a2):
        ax.scatter(pts[~beyond, 0], pts[~beyond, 1], s=3, c=kk[~beyond], cmap='viridis',
                   norm=norm)
        ax.scatter(pts[beyond, 0], pts[beyond, 1], s=3, c='r')
    pole = res['ppf_pole']
    a1.plot([pole[0]] * 2, [pole[1], -pole[1]], 'kx', ms=9, label='PPF filter poles')
    a1.set_xlim(-100, 5)
    a1.set_ylim(-5, 120)
    a1.set_title(f"(a) around the PPF poles, w_f = {res['filter_hz']:g} Hz", fontsize=9)
    root = res['crossing_root']
    a2.plot([root[0]] * 2, [root[1], -root[1]], 'r*', ms=12,
            label=f"crossing at K = {res['k_cross_n_per_m']:.2f} N/m")
    span = max(1.6 * root[1], 0.05)
    near = pts[(np.abs(pts[:, 1]) < span) & (pts[:, 0] > -1.0)]
    left = near[:, 0].min() if near.size else -0.05
    start = np.array(res['locus'][0])
    start = start[np.abs(start[:, 0] + 1j * start[:, 1]) < span]
    a2.plot(start[:, 0], start[:, 1], 'kx', ms=8, label='integrator poles at K_PPF = 0')
    # symlog: the integrator poles (~1e-3) and the meeting point (~0.3) both visible.
    a2.set_xscale('symlog', linthresh=1e-3, linscale=0.5)
    a2.set_xlim(1.5 * left, 1e-3)
    a2.set_ylim(-span, span)
    a2.set_title(f"(b) around the integrator poles, K_int = {res['k_int']:g} "
                 f"({res['kint_units']}); symlog Re axis", fontsize=9)
    for ax in (a1, a2):
        ax.axvline(0, color='k', lw=0.8)
        ax.set_xlabel('Re s [1/s]')
        ax.set_ylabel('Im s [rad/s]')
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc='upper left')
    sm = plt.cm.ScalarMappable(norm=norm, cmap='viridis')
    fig.colorbar(sm, ax=[a1, a2], label='K_PPF [N/m] (red: beyond the crossing)')
    fig.suptitle(f"Root locus of eq. (59), {res['tension_kgf']:.0f} kgf, "
                 f"K_PPF 0..{res['k_max']:g} N/m (Fig. 13)", fontsize=10)
    return _save(fig, out / 'fig13_root_locus.png')


def threshold(res: dict, out: Path) -> str:
    """Fig. 11: the shift of the threshold K_PPF against K_int, ours vs the paper's."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    kint = np.array(res['kint'])
    si = res['readings']['si']
    th = np.array([np.nan if v is None else v for v in si['thresholds_n_per_m']])
    ax.plot(kint, th - th[0], 'C0o-', label=f"ours (K_int in N/(m s)), slope "
                                           f"{res['slope_si']:.6f}")
    p = res['paper']
    ax.plot(kint, p['slope'] * kint, 'k--', label=f"paper's quoted slope {p['slope']}")
    ax.plot([0, 77], [0, p['k_at_77'] - p['k_at_0']], 'kD', mfc='none',
            label=f"paper: {p['k_at_0']} -> {p['k_at_77']} at K_int = 77")
    for o in res['other_filters']:
        ax.plot([kint[0], kint[-1]], [0, o['slope'] * (kint[-1] - kint[0])], ':',
                label=f"ours, w_f = {o['filter_hz']:g} Hz, slope {o['slope']:.4f}")
    ax.set_xlabel('K_int [N/(m s)]')
    ax.set_ylabel('threshold K_PPF - threshold at K_int = 0 [N/m]')
    ax.set_title(f"Stability threshold against K_int, w_f = {res['filter_hz']:g} Hz, "
                 f"{res['tension_kgf']:.0f} kgf (Fig. 11)", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return _save(fig, out / 'fig11_threshold.png')


def vibration(res: dict, out: Path) -> list:
    """Fig. 14: max sensor amplitude vs K_PPF/K_crit; and its dependence on the entry."""
    plt = _plt()
    r = np.array(res['ratios'])
    curves = res['curves']
    n = len(curves)
    cols = 2
    rows = int(np.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(9, 3.4 * rows), squeeze=False)
    for ax, c in zip(axes.flat, curves):
        ax.plot(r, np.array(c['all']['max_amplitude_m']) * 1e3, 'C0-',
                label='frequency response')
        for s in res['time_checks']:
            if s['filter_hz'] == c['filter_hz'] and s['entry'] == 'all':
                ax.plot(s['ratio'], s['simulated_max_m'] * 1e3, 'rs', mfc='none', ms=8,
                        label=f"time simulation, dt = {res['dt_s'] * 1e3:g} ms")
        ax.set_title(f"w_f = 2 pi {c['filter_hz']:g} rad/s", fontsize=9)
        ax.set_xlabel('K_PPF / K_crit')
        ax.set_ylabel('max amplitude [mm]')
        ax.set_xlim(0, 1)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    for ax in list(axes.flat)[n:]:
        ax.axis('off')
    fig.suptitle(f"Vibration under F_d = sin(2 pi {res['f_d_hz']:g} t) N at all five "
                 f"actuators, {res['tension_kgf']:.0f} kgf (Fig. 14)", fontsize=10)
    fig.subplots_adjust(hspace=0.45, wspace=0.3)
    first = _save(fig, out / 'fig14_vibration.png')
    fig, axes = plt.subplots(rows, cols, figsize=(9, 3.4 * rows), squeeze=False)
    styles = {'all': 'C0-', 'actuator_1': 'C1--', 'uniform': 'C2-.'}
    for ax, c in zip(axes.flat, curves):
        for e in res['entries']:
            ax.plot(r, c[e]['relative_to_open_loop'], styles.get(e, '-'), label=e)
        ax.axhline(1.0, color='k', lw=0.6)
        ax.set_title(f"w_f = 2 pi {c['filter_hz']:g} rad/s", fontsize=9)
        ax.set_xlabel('K_PPF / K_crit')
        ax.set_ylabel('amplitude / open loop')
        ax.set_xlim(0, 1)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    for ax in list(axes.flat)[n:]:
        ax.axis('off')
    fig.suptitle('Where the disturbance enters: max amplitude relative to the uncontrolled '
                 'strip', fontsize=10)
    fig.subplots_adjust(hspace=0.45, wspace=0.3)
    return [first, _save(fig, out / 'fig14_entries.png')]


def discrete(res: dict, out: Path) -> list:
    """Discrete PPF and integral controllers against the continuous ones (eqs. 64-66)."""
    plt = _plt()
    f = np.array(res['freqs_hz'])
    names = []
    blk = res['ppf'][0]
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    a1.semilogx(f, blk['continuous_db'], 'k-', lw=2.5, label='continuous (eq. 23)')
    a2.semilogx(f, blk['continuous_phase_deg'], 'k-', lw=2.5)
    styles = {'dc_matched': 'C0--', 'zoh': 'C1-.', 'impulse_invariant': 'C2:',
              'paper_eq65': 'C3-'}
    for form in blk['forms']:
        a1.semilogx(f, form['db'], styles[form['form']], label=form['form'])
        a2.semilogx(f, np.degrees(np.unwrap(np.radians(form['phase_deg']))),
                    styles[form['form']])
    a1.set_ylabel('|H_PPF| [dB]')
    a1.set_title(f"Discrete PPF (eqs. 64-65), w_f = 2 pi {blk['filter_hz']:g} rad/s, "
                 f"T = {res['dt_s'] * 1e3:g} ms", fontsize=10)
    a1.legend(fontsize=8)
    a2.set_ylabel('phase [deg]')
    a2.set_xlabel('frequency [Hz]')
    for ax in (a1, a2):
        ax.grid(alpha=0.3, which='both')
    names.append(_save(fig, out / 'fig_discrete_ppf.png'))
    integ = res['integral']
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    a1.semilogx(f, integ['continuous_db'], 'k-', lw=2.5, label='continuous -K_int/s (eq. 51)')
    a2.semilogx(f, np.full_like(f, 90.0), 'k-', lw=2.5)
    styles = {'backward_euler': 'C0--', 'trapezoid': 'C1-.', 'paper_eq66': 'C3-'}
    for form in integ['forms']:
        a1.semilogx(f, form['db'], styles[form['form']], label=form['form'])
        a2.semilogx(f, form['phase_deg'], styles[form['form']])
    a1.set_ylabel('|H_int| [dB re 1 N/m]')
    a1.set_title(f"Discrete integral (eq. 66), K_int = {res['k_int']:g} N/(m s), "
                 f"T = {res['dt_s'] * 1e3:g} ms", fontsize=10)
    a1.legend(fontsize=8)
    a2.set_ylabel('phase [deg]')
    a2.set_xlabel('frequency [Hz]')
    for ax in (a1, a2):
        ax.grid(alpha=0.3, which='both')
    names.append(_save(fig, out / 'fig_discrete_integral.png'))
    return names
