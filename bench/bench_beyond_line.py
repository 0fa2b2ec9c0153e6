"""Beyond the paper in the running line: scenarios/beyond.yaml in lockstep, then the bag.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python bench/bench_beyond_line.py [--keep DIR]

Runs ``strip-line run --lockstep`` (plant, the five-channel controller process, the gain
scheduler, the scenario, the recorder; no status, OPC UA or Foxglove server) on the
shipped scenario ``beyond.yaml`` in its own reserved ROS domain (tests/ros_domains.py)
with localhost discovery, then analyses the recording as ``strip-bag analyze`` does
(its phases and their reduction in dB against control off at the same tension) and, per
phase, separates the roll tone from the rest: the sensors' true displacement is
demodulated at the roll's phase (the integral of f = v / (pi D) of the scenario's line
speed), the tone amplitude per sensor compared with control off's, and the remainder
(the displacement less its mean and the fitted tone) is the broadband share.  Every
figure is the mean square over the five sensors, in dB against the control-off phase at
the same tension.  Prints one JSON document.  Never fails on the figures.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parent.parent
BIN = Path(sys.prefix) / 'bin'
sys.path.insert(0, str(ROOT / 'tests'))

from ros_domains import reserve_domain  # noqa: E402


def run_line(tmp: Path, scenario: Path, timeout_s: float) -> tuple[Path, float, int]:
    """Run the scenario in lockstep; (bag folder, wall seconds, exit code)."""
    config = {'line': {'clock': 'lockstep', 'status': False, 'opcua': False,
                       'foxglove': False, 'record': True, 'bag_dir': str(tmp / 'bags'),
                       'log_dir': str(tmp / 'log')}}
    (tmp / 'config.yaml').write_text(yaml.safe_dump(config))
    reservation = reserve_domain()
    env = dict(os.environ, ROS_DOMAIN_ID=str(reservation.domain_id),
               ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST', OPENBLAS_NUM_THREADS='1')
    started = time.monotonic()
    try:
        proc = subprocess.run([str(BIN / 'strip-line'), 'run', '--config',
                               str(tmp / 'config.yaml'), '--scenario', str(scenario)],
                              cwd=tmp, env=env, timeout=timeout_s, capture_output=True,
                              text=True)
    finally:
        reservation.release()
    wall = time.monotonic() - started
    if proc.returncode != 0:
        sys.stderr.write(proc.stdout[-3000:] + proc.stderr[-3000:])
    bags = sorted(p for p in (tmp / 'bags').iterdir() if p.is_dir())
    return bags[-1], wall, proc.returncode


def tone_phase(scenario, t: np.ndarray, roll_diameter_m: float) -> np.ndarray:
    """The roll's phase [rad] at the times t [s]: 2 pi integral of v(t) / (pi D)."""
    v = np.array([scenario.line_speed_at(float(x)) for x in t])
    f = v / (math.pi * roll_diameter_m)
    dt = np.diff(t, prepend=t[0])
    return 2 * math.pi * np.cumsum(f * dt)


def split_tone(w: np.ndarray, psi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(tone amplitude per sensor [m], remainder (n, 5) [m]) of displacements w about
    their mean, the tone fitted at the phase psi by least squares."""
    x = w - w.mean(axis=0)
    basis = np.column_stack([np.cos(psi), np.sin(psi)])
    coef, *_ = np.linalg.lstsq(basis, x, rcond=None)
    return np.hypot(coef[0], coef[1]), x - basis @ coef


def analyse(bag: Path, window_s: float = 0.5) -> list[dict]:
    from strip_bag.analysis.phases import align_scenario, detect_phases, scenario_events
    from strip_bag.analysis.signals import build_analysis
    from strip_bag.bagreader import open_bag
    from strip_bag.series import load_recording
    from strip_model.plant_schema import PLANT_SCHEMA
    from strip_model.scenario import parse_scenario

    rec = load_recording(open_bag(bag))
    a = build_analysis(rec, window_s)
    text = rec.attachments['scenario.yaml'].decode()
    scenario = parse_scenario(yaml.safe_load(text))
    a.scenario_events = align_scenario(scenario_events(text), a)
    a.phases = detect_phases(a, window_s)
    psi = tone_phase(scenario, a.t, PLANT_SCHEMA['roll_diameter_m'].default)
    out, off = [], {}
    for p in a.phases:
        sel = (a.t >= p.settled_s) & (a.t < p.end_s)
        if sel.sum() < 1000:
            continue
        amp, rest = split_tone(a.w[sel], psi[sel])
        row = {'phase': p.name, 'start_s': round(p.start_s, 2),
               'measured_s': round(float(a.t[sel][-1] - a.t[sel][0]), 2),
               'tension_kgf': round(p.tension_n / 9.80665, 1), 'k_ppf': round(p.k_ppf, 1),
               'rms_um': round(1e6 * float(np.sqrt(np.mean(a.w[sel].var(axis=0)))), 3),
               'tone_um': [round(1e6 * v, 3) for v in amp],
               'analyze_db': None if not np.isfinite(p.reduction_db)
               else round(p.reduction_db, 2)}
        tone_ms, rest_ms = float(np.mean(amp ** 2) / 2), float(np.mean(rest ** 2))
        key = round(p.tension_n / 9.80665)
        if 'control off' in p.name:
            off[key] = (tone_ms, rest_ms)
        if key in off:
            row['tone_db'] = round(10 * math.log10(tone_ms / off[key][0]), 2)
            row['tone_db_per_sensor'] = [round(20 * math.log10(v / math.sqrt(2 * off[key][0])),
                                               1) for v in amp]
            row['broadband_db'] = round(10 * math.log10(rest_ms / off[key][1]), 2)
        out.append(row)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--scenario', default=str(ROOT / 'src/strip_line/strip_line/'
                                                  'scenarios/beyond.yaml'))
    parser.add_argument('--timeout-s', type=float, default=3600.0)
    parser.add_argument('--keep', help='keep the run folder (bag, logs) here')
    args = parser.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix='beyond-line-'))
    try:
        bag, wall, code = run_line(tmp, Path(args.scenario).resolve(), args.timeout_s)
        phases = analyse(bag)
        print(json.dumps({'scenario': args.scenario, 'exit_code': code,
                          'wall_s': round(wall, 1), 'load_average_1min': os.getloadavg()[0],
                          'phases': phases}, indent=1))
    finally:
        if args.keep:
            shutil.copytree(tmp, args.keep, dirs_exist_ok=True)
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == '__main__':
    main()
