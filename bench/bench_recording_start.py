#!/usr/bin/env python3
"""How complete is the start of a recorded lockstep run?  With and without the plant's
start gate (strip_sim ``lockstep.wait_for_recording_s``, set to 10 s by strip-line run).

    .venv/bin/python bench/bench_recording_start.py [--runs 5] [--seconds 7.5]

Each run is ``strip-line run --lockstep`` of a short scenario (600 kgf, control off then on,
a tension step) with the recorder, alternately with the gate (the launcher's default) and
without it (``lockstep.wait_for_recording_s: 0`` in the line configuration), on a
reserved ROS domain with localhost discovery.  From each bag: the gap samples the plant
published and how many of them have no force command in the recording (the controllers
answered every one: lockstep steps only on an answer), in the first second (the start:
the discovery between recorder and controller) and later (best-effort samples lost in
DDS on a loaded machine), and, with the gate, how long the plant held its first step
(from its log).

Prints one JSON document: per arrangement the missing commands of every run, at the start
and later, the median and largest at the start, and the hold times.  Never fails on a figure.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

BIN = Path(sys.prefix) / 'bin'
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'tests'))


def scenario(seconds: float) -> dict:
    return {'name': 'recording_start', 'duration_s': seconds, 'initial_tension_kgf': 600,
            'events': [{'at_s': 0.0, 'set': {'controllers': {'k_ppf': 0.0}}},
                       {'at_s': seconds * 0.4, 'set': {'controllers': {'k_ppf': 2000.0}}},
                       {'at_s': seconds * 0.7, 'tension_kgf': 800}]}


def missing_commands(bag: Path) -> tuple[int, int, int]:
    """(gap samples, gap samples without a force command in the first second of the
    recording, later) of the recording."""
    from rosbags.highlevel import AnyReader
    stamps: dict[str, set] = {'/strip/gaps': set(), '/strip/force_command': set()}
    with AnyReader([bag]) as reader:
        conns = [c for c in reader.connections if c.topic in stamps]
        for conn, _, raw in reader.messages(connections=conns):
            st = reader.deserialize(raw, conn.msgtype).header.stamp
            stamps[conn.topic].add(st.sec * 10**9 + st.nanosec)
    gaps = stamps['/strip/gaps']
    newest = max(gaps) if gaps else None  # may be unanswered at the stop
    missing = {g for g in gaps if g != newest} - stamps['/strip/force_command']
    first = min(gaps) + 10**9 if gaps else 0
    return len(gaps), sum(m < first for m in missing), sum(m >= first for m in missing)


def one_run(tmp: Path, env: dict, gate: bool, seconds: float) -> dict:
    tmp.mkdir(parents=True)
    params = {'strip_ppf_controller': {'k_ppf': 0.0, 'k_int': 0.0}}
    if not gate:
        params['strip_sim'] = {'lockstep.wait_for_recording_s': 0.0}
    (tmp / 'line.yaml').write_text(yaml.safe_dump({
        'line': {'scheduler': False, 'opcua': False, 'foxglove': False,
                 'log_dir': str(tmp / 'log'), 'bag_dir': str(tmp / 'bags')},
        'parameters': params}))
    (tmp / 'scenario.yaml').write_text(yaml.safe_dump(scenario(seconds)))
    t0 = time.monotonic()
    run = subprocess.run([str(BIN / 'strip-line'), 'run', '--lockstep', '--quiet', '--config',
                          str(tmp / 'line.yaml'), '--scenario', str(tmp / 'scenario.yaml')],
                         env=env, capture_output=True, text=True, timeout=600)
    wall = time.monotonic() - t0
    if run.returncode != 0:
        return {'error': (run.stdout + run.stderr)[-500:]}
    bag = next(p for p in (tmp / 'bags').iterdir() if p.is_dir())
    gaps, at_start, later = missing_commands(bag)
    log = next((tmp / 'log').glob('*/strip_sim.log')).read_text()
    held = re.search(r'waited ([0-9.]+) s', log)
    return {'gap_samples': gaps, 'missing_at_start': at_start, 'missing_later': later,
            'wall_s': round(wall, 1),
            'hold_s': float(held.group(1)) if held else None}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--runs', type=int, default=5, help='runs per arrangement')
    ap.add_argument('--seconds', type=float, default=7.5, help='simulated seconds per run')
    args = ap.parse_args(argv)
    from ros_domains import reserve_domain
    reservation = reserve_domain()
    env = dict(os.environ, ROS_DOMAIN_ID=str(reservation.domain_id),
               ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST', PYTHONUNBUFFERED='1')
    load_start = os.getloadavg()[0]
    runs: dict[str, list] = {'with_gate': [], 'without_gate': []}
    try:
        with tempfile.TemporaryDirectory(prefix='bench_recording_start_') as tmp:
            for k in range(args.runs):
                for gate in (True, False):
                    key = 'with_gate' if gate else 'without_gate'
                    runs[key].append(one_run(Path(tmp) / f'{key}_{k}', env, gate,
                                             args.seconds))
    finally:
        reservation.release()
    out = {'runs_per_arrangement': args.runs, 'seconds': args.seconds,
           'load_average': [round(load_start, 2), round(os.getloadavg()[0], 2)]}
    for key, results in runs.items():
        good = [r for r in results if 'error' not in r]
        start = [r['missing_at_start'] for r in good]
        later = [r['missing_later'] for r in good]
        out[key] = {'missing_in_the_first_second': start, 'missing_later': later,
                    'gap_samples': [r['gap_samples'] for r in good],
                    'first_second_median': statistics.median(start) if start else None,
                    'first_second_max': max(start) if start else None,
                    'runs_missing_in_the_first_second': sum(m > 0 for m in start),
                    'hold_s': [r['hold_s'] for r in good],
                    'errors': [r['error'] for r in results if 'error' in r]}
    print(json.dumps(out, indent=1))
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
