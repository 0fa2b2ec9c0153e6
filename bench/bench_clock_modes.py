#!/usr/bin/env python3
"""Do the two clocks give the same results?  The whole line in lockstep and in real time.

    .venv/bin/python bench/bench_clock_modes.py [--scenario FILE] [--realtime-runs 2]
        [--no-normal]

Runs ``strip-line run`` (plant, controllers, scheduler, recorder; own ROS domain,
localhost) on the scenario (default: the packaged 60 s demo):

* lockstep with plant seed 0 and with seed 1: the seed changes only the sensor noise and
  air-knife realizations, so their difference is what "within noise" means here;
* real time with seed 0 under the line's default scheduling (SCHED_FIFO 50 where
  permitted), ``--realtime-runs`` times, and once with ``line.fifo_priority: 0``.

Between scenario events (2 s settling skipped) it takes from each bag the vibration RMS
of the true displacement (linear trend removed, largest channel) and the flatness error
(spread of the channel means), and from the plant status the share of loops closed.
Prints one JSON document: per window the values of every run and the differences to
lockstep seed 0, next to the seed-to-seed difference.  Never fails on a difference.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import yaml

BIN = Path(sys.prefix) / 'bin'
SETTLE_S = 2.0
GAPS = [f'gap_{i}' for i in range(1, 6)]


def windows(scenario: dict) -> list[tuple[float, float, str]]:
    """Settled windows between the scenario's events: (start_s, end_s, label)."""
    marks = {0.0: 'start'}
    for ev in scenario.get('events', []):
        at = float(ev['at_s'])
        marks.setdefault(at, ev.get('log', ''))
        if ev.get('ramp_s'):
            marks.setdefault(at + float(ev['ramp_s']), 'end of ramp')
    times = sorted(marks) + [float(scenario['duration_s'])]
    return [(a + SETTLE_S, b, marks[a]) for a, b in zip(times, times[1:])
            if b - a - SETTLE_S >= 1.0]


def measure(bag_dir: Path, wins) -> dict:
    from strip_bag.bagreader import open_bag
    from strip_bag.series import load_recording
    rec = load_recording(open_bag(bag_dir))
    truth = rec.joints['/strip/displacement_true']
    t = np.asarray(truth.stamps, float) * 1e-9
    w = truth.matrix('position', GAPS)
    out = []
    for a, b, label in wins:
        sel = (t >= a) & (t < b)
        if sel.sum() < 100:
            raise RuntimeError(f'{bag_dir}: only {sel.sum()} samples in {a:g}-{b:g} s')
        z = w[sel]
        tt = t[sel] - a
        fit = np.polynomial.polynomial.polyfit(tt, z, 1)
        resid = z - (fit[0] + np.outer(tt, fit[1]))
        mean = z.mean(axis=0)
        out.append({'window_s': [round(a, 1), round(b, 1)], 'after': label,
                    'vibration_rms_um': round(float(np.sqrt((resid ** 2).mean(axis=0)).max())
                                              * 1e6, 3),
                    'flatness_error_um': round(float(mean.max() - mean.min()) * 1e6, 2),
                    'samples': int(sel.sum())})
    status = [kv for _, topic, _, _, _, kv in rec.events if topic == '/strip/plant_status'
              and int(kv.get('samples_in_period', 0)) > 0]
    closed = [float(kv['loops_closed_pct']) for kv in status]
    p99 = [float(kv['latency_p99_us']) for kv in status]
    return {'windows': out,
            'loops_closed_pct_median_of_periods': float(np.median(closed)) if closed else None,
            'loops_closed_pct_worst_period': min(closed) if closed else None,
            'latency_p99_us_median_of_periods': float(np.median(p99)) if p99 else None}


def run_line(clock: str, seed: int, fifo: int | None, scenario: str,
             tmp: Path) -> tuple[dict, Path]:
    """One strip-line run: (run name and scheduling, bag folder)."""
    domain = random.SystemRandom().randint(101, 200)
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain),
               ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    cfg = {'parameters': {'strip_sim': {'seed': seed}}, 'line': {'log_dir': str(tmp / 'log')}}
    if fifo is not None:
        cfg['line']['fifo_priority'] = fifo
    name = f'{clock}_seed{seed}' + ('' if fifo is None else f'_fifo{fifo}')
    config = tmp / f'{name}.yaml'
    config.write_text(yaml.safe_dump(cfg))
    bags = tmp / name
    argv = [str(BIN / 'strip-line'), 'run', f'--{clock}', '--quiet', '--config', str(config),
            '--bag-dir', str(bags)]
    if scenario:
        argv += ['--scenario', scenario]
    done = subprocess.run(argv, env=env, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f'{name}: strip-line exited {done.returncode}:\n{done.stdout}'
                           f'\n{done.stderr}')
    fifo_line = next((ln for ln in done.stdout.splitlines() if 'SCHED_FIFO' in ln), '')
    bag = next(p for p in bags.iterdir() if p.is_dir())
    return {'run': name, 'scheduling': fifo_line.replace('strip-line: ', '') or 'normal'}, bag


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--scenario', default='', help='scenario YAML (default: packaged demo)')
    ap.add_argument('--realtime-runs', type=int, default=2)
    ap.add_argument('--no-normal', action='store_true',
                    help='skip the real-time run with normal scheduling')
    args = ap.parse_args()
    if args.scenario:
        scenario_path = Path(args.scenario)
    else:
        from strip_line.config import default_scenario_path
        scenario_path = default_scenario_path()
    wins = windows(yaml.safe_load(scenario_path.read_text()))
    plan = [('lockstep', 0, None), ('lockstep', 1, None)]
    plan += [('realtime', 0, None)] * args.realtime_runs
    if not args.no_normal:
        plan.append(('realtime', 0, 0))
    runs = []
    with tempfile.TemporaryDirectory() as tmp:
        for clock, seed, fifo in plan:
            info, bag = run_line(clock, seed, fifo, args.scenario, Path(tmp))
            info.update(measure(bag, wins))
            runs.append(info)
            print(f'{info["run"]}: done', file=sys.stderr, flush=True)
    ref, other_seed = runs[0], runs[1]
    table = []
    for k, (a, b, label) in enumerate(wins):
        row = {'window_s': [round(a, 1), round(b, 1)], 'after': label}
        r0 = ref['windows'][k]['vibration_rms_um']
        for key in ('vibration_rms_um', 'flatness_error_um'):
            row[key] = {r['run'] + (f'#{i}' if r['run'].startswith('realtime') else ''):
                        r['windows'][k][key] for i, r in enumerate(runs)}
        row['seed_to_seed_rms_diff_pct'] = round(
            100 * (other_seed['windows'][k]['vibration_rms_um'] - r0) / r0, 2)
        row['realtime_rms_diff_pct'] = {
            f'{r["run"]}#{i}': round(100 * (r['windows'][k]['vibration_rms_um'] - r0) / r0, 2)
            for i, r in enumerate(runs) if r['run'].startswith('realtime')}
        table.append(row)
    seed_spread = [abs(r['seed_to_seed_rms_diff_pct']) for r in table]
    summary = {'seed_to_seed_rms_diff_pct_max': max(seed_spread),
               'seed_to_seed_rms_diff_pct_median': float(np.median(seed_spread))}
    for i, r in enumerate(runs):
        if r['run'].startswith('realtime'):
            d = [abs(row['realtime_rms_diff_pct'][f'{r["run"]}#{i}']) for row in table]
            summary[f'{r["run"]}#{i}'] = {
                'scheduling': r['scheduling'], 'rms_diff_pct_max': max(d),
                'rms_diff_pct_median': float(np.median(d)),
                'loops_closed_pct_median': r['loops_closed_pct_median_of_periods'],
                'loops_closed_pct_worst_period': r['loops_closed_pct_worst_period'],
                'latency_p99_us_median': r['latency_p99_us_median_of_periods']}
    print(json.dumps({'scenario': str(scenario_path), 'summary': summary, 'windows': table},
                     indent=1))
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
