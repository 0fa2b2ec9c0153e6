#!/usr/bin/env python3
"""Regenerates the README's pictures in docs/img/ and the data they plot.

* sample-vibration.png, sample-gains.png: `strip-bag analyze`'s vibration and
  tension / K_PPF against K_crit plots of the committed recording bags/sample (a short
  version of the default scenario, recorded by strip-line in lockstep; bags/README.md);
* fig5-mode-shapes.png: the first six mode shapes at 600 kgf (Fig. 5), as
  `strip-analyze report` draws them.

pictures.json holds the numbers the pictures show (window RMS, K_PPF and K_crit of the
recording, frequencies and shapes of the modes, each rounded); `--check` recomputes them
and exits 1 when they differ from the committed file, so a change of the model or the
analyzer that changes a picture shows up in tests/test_docs.py without comparing pixels.

    .venv/bin/python scripts/make_pictures.py [--check]
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SAMPLE = ROOT / 'bags' / 'sample'
IMG = ROOT / 'docs' / 'img'
DATA = IMG / 'pictures.json'
SIGNIFICANT = 5  # digits kept in pictures.json
RTOL = 1e-3  # --check tolerance, relative to each value...
FLOOR = 1e-6  # ...plus this fraction of its series' largest value (values near zero)


def _round(values) -> list:
    a = np.asarray(values, dtype=float)
    out = np.array([float(f'{v:.{SIGNIFICANT}g}') if np.isfinite(v) else np.nan
                    for v in a.ravel()]).reshape(a.shape)
    return np.where(np.isfinite(out), out, None).tolist()


def sample_analysis():
    """The analysis `strip-bag analyze bags/sample` makes (strip_bag.analysis)."""
    from strip_bag.analysis.phases import align_scenario, detect_phases, scenario_events
    from strip_bag.analysis.signals import build_analysis
    from strip_bag.bagreader import open_bag
    from strip_bag.series import load_recording
    rec = load_recording(open_bag(SAMPLE))
    a = build_analysis(rec, 0.5)
    a.scenario_events = align_scenario(
        scenario_events(rec.attachments['scenario.yaml'].decode()), a)
    a.phases = detect_phases(a, 0.5)
    return a


def mode_shapes():
    """Fig. 5's modes at 600 kgf, each shape's sign fixed, so the picture and the data do
    not flip with the eigensolver's start vector or the machine's BLAS: the shape's
    projection on fixed pseudo-random weights is made positive.  ("Largest value
    positive" was not enough: an antisymmetric mode has its largest magnitude twice, +
    and -, and rounding chose between them differently on another CPU.)"""
    from strip_model.paper import modes
    res = modes.run(tensions_kgf=(600.0,), n_modes=6, n_shapes=6)
    shapes = res['shapes']
    w = np.array(shapes['w'])
    weights = np.random.default_rng(0).standard_normal(w[0].size)
    for i in range(len(w)):
        if w[i].ravel() @ weights < 0:
            w[i] = -w[i]
    shapes['w'] = w.tolist()
    return res


def picture_data(a, res) -> dict:
    """What the pictures plot, rounded: every 10th window of the recording, the gains at
    their change points, the mode frequencies and shapes (every 4th grid point)."""
    step = 10
    shapes = res['shapes']
    w = np.array(shapes['w'])
    return {
        'sample': {
            'window_end_s': _round(a.tw[::step]),
            'vibration_rms_m': _round(a.rms[::step]),
            'vibration_peak_m': _round(a.peak[::step]),
            'k_ppf_n_per_m': _round([[t, v] for t, v in a.k_ppf]),
            'k_crit_n_per_m': _round([[t, v] for t, v, _ in a.k_crit]),
            'tension_n': _round([[t, v] for t, v in a.tension]),
            'phases': [p.name for p in a.phases],
        },
        'fig5': {
            'tension_kgf': shapes['tension_kgf'],
            'frequencies_hz': _round([m['frequency_hz'] for m in shapes['modes']]),
            'labels': [[m['nx'], m['my']] for m in shapes['modes']],
            'shapes': _round(w[:, ::4, ::4] / np.abs(w).max(axis=(1, 2))[:, None, None]),
        },
    }


def differences(new, old, path='') -> list[str]:
    """Where two picture_data results differ (numbers beyond RTOL, see FLOOR)."""
    if isinstance(new, dict) and isinstance(old, dict):
        if set(new) != set(old):
            return [f'{path}: keys {sorted(set(new) ^ set(old))}']
        return [d for k in new for d in differences(new[k], old[k], f'{path}/{k}')]
    if isinstance(new, list) and new and all(isinstance(v, str) for v in new):
        return [] if new == old else [f'{path}: {new} != {old}']
    if isinstance(new, (list, int, float)) and not isinstance(new, bool):
        a = np.array(new, dtype=float)
        b = np.array(old, dtype=float)
        if a.shape != b.shape:
            return [f'{path}: shape {a.shape} != {b.shape}']
        scale = np.nanmax(np.abs(b), initial=0.0) or 1.0
        close = np.abs(a - b) <= RTOL * np.abs(b) + FLOOR * scale
        same = (np.isnan(a) == np.isnan(b)) & (close | np.isnan(a))
        return [] if same.all() else [f'{path}: {int((~same).sum())} values differ']
    return [] if new == old else [f'{path}: {new!r} != {old!r}']


def draw(a, res) -> None:
    from strip_bag.analysis.plots import write_plots
    from strip_model.paper import figures
    IMG.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        write_plots(a, tmp)
        shutil.copyfile(tmp / 'vibration.png', IMG / 'sample-vibration.png')
        shutil.copyfile(tmp / 'gains.png', IMG / 'sample-gains.png')
        name = figures.mode_shapes(res, tmp)
        shutil.copyfile(tmp / name, IMG / 'fig5-mode-shapes.png')


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--check', action='store_true',
                        help='compare with docs/img/pictures.json, write nothing')
    args = parser.parse_args(argv)
    a, res = sample_analysis(), mode_shapes()
    data = picture_data(a, res)
    if args.check:
        problems = differences(data, json.loads(DATA.read_text()))
        for p in problems:
            print(f'make_pictures: {p}', file=sys.stderr)
        if problems:
            print('make_pictures: the pictures are out of date: run '
                  'scripts/make_pictures.py', file=sys.stderr)
        return 1 if problems else 0
    draw(a, res)
    DATA.write_text(json.dumps(data, indent=None, separators=(',', ':')) + '\n')
    print(f'wrote {IMG}/sample-vibration.png, sample-gains.png, fig5-mode-shapes.png, '
          'pictures.json')
    return 0


if __name__ == '__main__':
    sys.exit(main())
