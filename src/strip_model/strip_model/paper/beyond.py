"""Part 8: beyond the paper. The broadband PPF tuning (strip_model.tuning) against the
paper's, the roll-tone rejection (control.ToneRejector) in a time simulation of the core
plant, and the narrow coil with edge magnets that follow the width (carriages.py).

Everything here is the ROS-free core; the running line's recording of the same is the
bench's (docs/tuning.md).
"""

from __future__ import annotations


import numpy as np

from ..carriages import CarriageSettings
from ..control import ToneSettings
from ..fem import build_fe_model
from ..params import StripParameters, kgf_to_n
from ..stability import dc_gain, k_crit_equal
from ..tuning import BandSettings, BroadbandTuner, closed_loop_run, tone_path_settings


def run(params: StripParameters = StripParameters(), tensions_kgf=(600.0, 800.0, 1300.0),
        k_int: float = 5000.0, tone_seconds: float = 6.0, narrow_width_m: float = 1.0,
        progress: bool = False) -> dict:
    """Broadband tuning per tension (PPF alone and with K_int), its closed-loop spectrum at
    the first tension, the 5 Hz roll tone at 600 and 1300 kgf in a time simulation, and
    the narrow coil's limit and tuning."""
    from ..simulation import PlantConfig, RuntimeSettings, StripSimulation
    from . import context

    fe = build_fe_model(params)
    alone = BroadbandTuner(params, BandSettings(k_int=0.0))
    with_int = BroadbandTuner(params, BandSettings(k_int=k_int), reduced=alone.reduced)
    rows, spectra = [], None
    for kgf in context.progress(tensions_kgf, progress, 'broadband tuning'):
        t = kgf_to_n(kgf)
        kc = k_crit_equal(dc_gain(fe, t))
        best = alone.tune(t, kc, 0.8, with_flatness=True)
        paper = alone.tune(t, kc, 0.8, 'paper', check_sampled=False)
        best_i = with_int.tune(t, kc, 0.8, check_sampled=False)
        paper_i = with_int.tune(t, kc, 0.8, 'paper', check_sampled=False)
        rows.append({'tension_kgf': float(kgf), 'k_crit_n_per_m': kc,
                     'filter_frequency_hz': best.filter_frequency_hz,
                     'filter_damping': best.filter_damping, 'k_ratio': best.k_ratio,
                     'broadband_db': best.predicted_broadband_db,
                     'paper_db': paper.predicted_broadband_db,
                     'broadband_with_kint_db': best_i.predicted_broadband_db,
                     'paper_with_kint_db': paper_i.predicted_broadband_db,
                     'sampled_spectral_radius': best.sampled_spectral_radius,
                     'flatness_max_db': max(best.flatness.values()),
                     'first_mode_hz': alone.sampled(t).first_mode_hz})
        if spectra is None:
            strip = alone.sampled(t)

            def curve(tuning):
                c = (np.zeros(strip.freqs_hz.size) if tuning is None else
                     strip.controller_response(tuning.filter_frequency_hz,
                                               tuning.filter_damping, tuning.k_ppf))
                lhs = np.eye(strip.n_act)[None] - strip.p * c[:, None, None]
                y = np.linalg.solve(lhs, strip.p.sum(axis=2)[:, :, None])[:, :, 0]
                return np.sqrt(np.mean(np.abs(y) ** 2, axis=1))

            spectra = {'tension_kgf': float(kgf), 'freqs_hz': strip.freqs_hz.tolist(),
                       'open_m_per_n': curve(None).tolist(),
                       'paper_m_per_n': curve(paper).tolist(),
                       'broadband_m_per_n': curve(best).tolist()}
    sim = StripSimulation(PlantConfig(strip=params), kgf_to_n(600.0),
                          RuntimeSettings(sensor_noise_m=0.0))
    tone_rows = []
    window = slice(int((tone_seconds - 2.0) * 1000), int(tone_seconds * 1000))
    for kgf in context.progress((600.0, 1300.0), progress, 'roll tone'):
        t = kgf_to_n(kgf)
        kc = sim.k_crit(t)[0]
        best = with_int.tune(t, kc, 0.8, check_sampled=False)
        paper = with_int.tune(t, kc, 0.8, 'paper', check_sampled=False)
        tones = tone_path_settings(with_int.sampled(t), best, ToneSettings())

        def rms(y):
            return np.sqrt(np.mean((y[window] - y[window].mean(axis=0)) ** 2, axis=0))
        off = rms(closed_loop_run(sim, t, None, None, tone_seconds, k_int))
        row = {'tension_kgf': kgf, 'tone_hz': 5.0, 'off_rms_m': off.tolist()}
        for name, tuning, tone in (('paper', paper, None), ('broadband', best, None),
                                   ('broadband_tone', best, tones)):
            on = rms(closed_loop_run(sim, t, tuning, tone, tone_seconds, k_int))
            row[f'{name}_db'] = (20 * np.log10(on / off)).tolist()
        tone_rows.append(row)
    carriages = CarriageSettings()
    narrow = params.with_(width_m=narrow_width_m,
                          actuator_offsets_m=carriages.offsets(narrow_width_m))
    narrow_tuner = BroadbandTuner(narrow, BandSettings(k_int=0.0))
    fe_n = build_fe_model(narrow)
    narrow_rows = []
    for kgf in (600.0, 1300.0):
        t = kgf_to_n(kgf)
        kc = k_crit_equal(dc_gain(fe_n, t))
        best = narrow_tuner.tune(t, kc, 0.8)
        paper = narrow_tuner.tune(t, kc, 0.8, 'paper', check_sampled=False)
        narrow_rows.append({'tension_kgf': kgf, 'k_crit_n_per_m': kc,
                            'filter_frequency_hz': best.filter_frequency_hz,
                            'filter_damping': best.filter_damping, 'k_ratio': best.k_ratio,
                            'broadband_db': best.predicted_broadband_db,
                            'paper_db': paper.predicted_broadband_db,
                            'sampled_spectral_radius': best.sampled_spectral_radius})
    return {'k_int': k_int, 'tuning': rows, 'spectra': spectra, 'tone': tone_rows,
            'tone_seconds': tone_seconds,
            'narrow': {'width_m': narrow_width_m, 'offsets_m': list(narrow.actuator_offsets_m),
                       'rows': narrow_rows}}


def summary(result: dict) -> dict:
    return {k: v for k, v in result.items() if k != 'spectra'}


def figures(result: dict, out):
    from .figures import _plt, _save
    plt = _plt()
    s = result['spectra']
    fig, ax = plt.subplots(figsize=(7, 4))
    f = np.asarray(s['freqs_hz'])
    for key, label in (('open_m_per_n', 'control off'), ('paper_m_per_n', "paper's tuning"),
                       ('broadband_m_per_n', 'broadband tuning')):
        ax.semilogy(f[1:], np.asarray(s[key])[1:], label=label)
    ax.set_xlabel('frequency [Hz]')
    ax.set_ylabel('RMS over sensors of |T| [m/N]')
    ax.set_title(f"Force at all five actuators, {s['tension_kgf']:.0f} kgf (PPF alone)")
    ax.grid(True, which='both', alpha=0.3)
    ax.legend()
    return [_save(fig, out / 'fig_beyond_broadband.png')]


def csv(result: dict, out):
    from .csvout import _write
    s = result['spectra']
    rows = zip(s['freqs_hz'], s['open_m_per_n'], s['paper_m_per_n'], s['broadband_m_per_n'])
    return [_write(out / 'beyond_broadband_spectra.csv',
                   ['frequency_hz', 'open_m_per_n', 'paper_m_per_n', 'broadband_m_per_n'],
                   rows)]


def section(result: dict, figs, csvs) -> str:
    lines = ['## 8. Beyond the paper\n',
             "The paper's filter (5 Hz, 0.7, 0.8 K_crit) sits below the first mode. "
             '`strip-model tune` chooses the filter and gain per tension that minimise the '
             'broadband vibration: the sampled loop of the discrete controllers, a flat force '
             'PSD at all five actuators, 0-50 Hz, mean over the sensors, against control off, '
             'under K <= 0.8 K_crit (docs/tuning.md).\n',
             '| tension | K_crit [N/m] | filter | damping | K / K_crit | broadband | paper | '
             f"broadband, K_int {result['k_int']:g} | paper, K_int {result['k_int']:g} | "
             'flatness (worst 10 %) |',
             '|---|---|---|---|---|---|---|---|---|---|']
    for r in result['tuning']:
        lines.append(f"| {r['tension_kgf']:.0f} kgf | {r['k_crit_n_per_m']:.1f} | "
                     f"{r['filter_frequency_hz']:.2f} Hz | {r['filter_damping']:.2f} | "
                     f"{r['k_ratio']:.2f} | **{r['broadband_db']:+.2f} dB** | "
                     f"{r['paper_db']:+.2f} dB | {r['broadband_with_kint_db']:+.2f} dB | "
                     f"{r['paper_with_kint_db']:+.2f} dB | +{r['flatness_max_db']:.2f} dB |")
    lines += ['', 'The optimum puts the filter just below the first mode, with a damping of '
              'about 0.42 and only 0.40-0.46 K_crit: a higher gain softens the strip '
              'statically, and the band sees it.\n', *(f'![{n}]({n})' for n in figs), '',
              f"Roll tone (5 Hz, 1 N eccentricity, core plant, no noise; sensor RMS over "
              f"{result['tone_seconds'] - 2:g}-{result['tone_seconds']:g} s against control "
              'off, edge / inner / centre sensor):\n',
              '| tension | paper | broadband | broadband + tone rejection |', '|---|---|---|---|']
    for r in result['tone']:
        def fmt(v):
            return ' / '.join(f'{x:+.1f}' for x in v[:3]) + ' dB'
        lines.append(f"| {r['tension_kgf']:.0f} kgf | {fmt(r['paper_db'])} | "
                     f"{fmt(r['broadband_db'])} | **{fmt(r['broadband_tone_db'])}** |")
    n = result['narrow']
    lines += ['', f"Narrow coil, {n['width_m']:g} m, magnets following the width at "
              + ', '.join(f'{x:+.2f}' for x in n['offsets_m']) + ' m:\n',
              '| tension | K_crit [N/m] | filter | damping | K / K_crit | broadband | paper |',
              '|---|---|---|---|---|---|---|']
    for r in n['rows']:
        lines.append(f"| {r['tension_kgf']:.0f} kgf | {r['k_crit_n_per_m']:.1f} | "
                     f"{r['filter_frequency_hz']:.2f} Hz | {r['filter_damping']:.2f} | "
                     f"{r['k_ratio']:.2f} | {r['broadband_db']:+.2f} dB | "
                     f"{r['paper_db']:+.2f} dB |")
    lines.append('\nCSV: ' + ', '.join(csvs) + '\n')
    return '\n'.join(lines)
