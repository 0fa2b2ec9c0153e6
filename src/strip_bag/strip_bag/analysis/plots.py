"""Plots of `strip-bag analyze`: vibration, spectra, flatness, tension and gains (PNG)."""

import numpy as np

from .signals import KGF, N_CHANNELS, welch_psd

MAX_PLOT_POINTS = 20_000
"""Raw-sample curves are thinned to about this many points (RMS/peak curves are not)."""


def _shade(ax, a):
    ax.set_xlim(float(a.t[0]), float(a.t[-1]))
    for t, _ in a.scenario_events:
        ax.axvline(t, color='tab:blue', lw=0.6, ls='--', alpha=0.5)
    for i, p in enumerate(a.phases):
        if p.control:
            ax.axvspan(p.start_s, p.end_s, color='tab:green', alpha=0.08, lw=0)
        if i:
            ax.axvline(p.start_s, color='0.5', lw=0.6, ls=':')
    for ts, level, _, msg in a.events:
        if level >= 2:
            ax.axvline(ts, color='tab:red', lw=0.8, alpha=0.6)


def write_plots(a, out):
    """Writes the four PNGs into out; returns their paths."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    plots = []
    colors = plt.cm.viridis(np.linspace(0, 0.9, N_CHANNELS))

    fig, axes = plt.subplots(3, 1, figsize=(11, 8), sharex=True)
    stride = max(1, len(a.t) // MAX_PLOT_POINTS)
    for j in range(N_CHANNELS):
        axes[0].plot(a.t[::stride], a.w[::stride, j] * 1e3, lw=0.5, color=colors[j],
                     label=f'ch {j + 1}')
        axes[1].plot(a.tw, a.rms[:, j] * 1e3, lw=1.0, color=colors[j])
        axes[2].plot(a.tw, a.peak[:, j] * 1e3, lw=1.0, color=colors[j])
    axes[0].set_ylabel('displacement [mm]')
    axes[1].set_ylabel('vibration RMS [mm]')
    axes[2].set_ylabel('vibration peak [mm]')
    axes[2].set_xlabel('time [s]')
    axes[0].legend(ncol=5, fontsize=8, loc='upper right')
    axes[0].set_title(f'Vibration per channel ({a.source}); green = control on, '
                      'red = fault, blue dashes = scenario events')
    for ax in axes:
        _shade(ax, a)
        ax.grid(alpha=0.3)
    plots.append(_save(fig, out / 'vibration.png'))

    fig, axes = plt.subplots(1, N_CHANNELS, figsize=(14, 3.6), sharey=True)
    open_p = [p for p in a.phases if not p.control and p.recorded]
    ctrl_p = [p for p in a.phases if p.control]
    sets = []
    if open_p:
        sets.append(('before control: ' + max(open_p, key=lambda p: p.duration_s).name,
                     max(open_p, key=lambda p: p.duration_s), 'tab:red'))
    if ctrl_p:
        sets.append(('with control: ' + max(ctrl_p, key=lambda p: p.duration_s).name,
                     max(ctrl_p, key=lambda p: p.duration_s), 'tab:blue'))
    f_max = min(50.0, 0.5 / a.dt)
    shown = []
    for label, p, color in sets:
        sel = (a.t >= p.settled_s) & (a.t <= p.end_s)
        f, psd = welch_psd(a.w[sel], a.dt)
        if f is None:
            continue
        band = (f > 0) & (f <= f_max)
        shown.append(psd[band])
        for j in range(N_CHANNELS):
            axes[j].semilogy(f[band], psd[band, j], color=color, lw=0.9,
                             label=label if j == 0 else None)
    if shown:
        top = max(float(np.nanmax(x)) for x in shown)
        low = min(float(np.nanpercentile(x, 1)) for x in shown)
        axes[0].set_ylim(max(low, top * 1e-8) * 0.5, top * 2)
    for j, ax in enumerate(axes):
        ax.set_xlim(0, f_max)
        ax.set_title(f'channel {j + 1}')
        ax.set_xlabel('frequency [Hz]')
        ax.grid(alpha=0.3, which='both')
    axes[0].set_ylabel('PSD of displacement [m²/Hz]')
    if sets:
        fig.legend(loc='lower center', ncol=2, fontsize=8)
    fig.suptitle('Spectrum (Welch) before and with control')
    fig.subplots_adjust(left=0.06, right=0.99, top=0.84, bottom=0.25, wspace=0.08)
    plots.append(_save(fig, out / 'spectrum.png', tight=False))

    fig, axes = plt.subplots(2, 1, figsize=(11, 5.5), sharex=True)
    for j in range(N_CHANNELS):
        axes[0].plot(a.tw, a.mean[:, j] * 1e3, color=colors[j], lw=1.0, label=f'ch {j + 1}')
    axes[0].set_ylabel('window-mean displacement [mm]')
    axes[0].legend(ncol=5, fontsize=8)
    axes[1].plot(a.tw, a.flatness * 1e3, color='k', lw=1.0)
    axes[1].set_ylabel('flatness error [mm]')
    axes[1].set_xlabel('time [s]')
    axes[0].set_title('Flatness: distance of the mean shape from a straight line (crossbow)')
    for ax in axes:
        _shade(ax, a)
        ax.grid(alpha=0.3)
    plots.append(_save(fig, out / 'flatness.png'))

    fig, axes = plt.subplots(3, 1, figsize=(11, 7), sharex=True)
    if a.tension:
        tt = np.array([x[0] for x in a.tension] + [a.t[-1]])
        tv = np.array([x[1] for x in a.tension] + [a.tension[-1][1]]) / KGF
        axes[0].step(tt, tv, where='post', color='tab:purple')
    axes[0].set_ylabel('tension [kgf]')
    if a.k_ppf:
        kt = np.array([x[0] for x in a.k_ppf] + [a.t[-1]])
        kv = np.array([x[1] for x in a.k_ppf] + [a.k_ppf[-1][1]])
        axes[1].step(kt, kv, where='post', color='tab:blue', label='K_PPF')
    for label in sorted({x[2] for x in a.k_crit}):
        pts = [(t, v) for t, v, lab in a.k_crit if lab == label]
        axes[1].plot([p[0] for p in pts], [p[1] for p in pts], '.-', ms=3, lw=0.8,
                     label=label)
    axes[1].set_ylabel('gain [N/m]')
    if a.k_ppf or a.k_crit:
        axes[1].legend(fontsize=8)
    if len(a.force_t):
        stride = max(1, len(a.force_t) // MAX_PLOT_POINTS)
        for j in range(N_CHANNELS):
            axes[2].plot(a.force_t[::stride], a.force[::stride, j], lw=0.5, color=colors[j])
    axes[2].set_ylabel('force command [N]')
    axes[2].set_xlabel('time [s]')
    axes[0].set_title('Tension, gains and forces; red lines = faults / contact')
    for ax in axes:
        _shade(ax, a)
        ax.grid(alpha=0.3)
    plots.append(_save(fig, out / 'gains.png'))
    return plots


def _save(fig, path, tight=True):
    import matplotlib.pyplot as plt
    if tight:  # fixed margins: tight_layout costs seconds on long series
        fig.subplots_adjust(left=0.08, right=0.98, top=0.94, bottom=0.08, hspace=0.15)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
