#!/usr/bin/env python3
"""Soak: does the line run for hours without growing?  The whole line in real time (and in
lockstep) for a long time, sampled from outside.

    .venv/bin/python bench/bench_soak.py [--minutes 30] [--lockstep-minutes 10]
        [--sample-s 10] [--split-minutes 10] [--fifo-priority 0]

Runs ``strip-line run`` (plant, controllers, scheduler, scenario, recorder; a reserved ROS
domain, localhost discovery) on a scenario of that length that steps the tension
600 -> 800 -> 1300 -> 600 kgf every 2 minutes, recording with splits of
``--split-minutes``.  Every ``--sample-s`` it reads, for every process of the line (its
whole process group), the resident memory (VmRSS) and the open file descriptors from
/proc, and the size of the bag.  Afterwards, from the plant status in the bag, the loops
closed per minute of line time: in real time the samples whose command came within the
sample, in lockstep the samples stepped.

Prints one JSON document per clock: per process RSS at the start (first sample after
``--warmup-s``) and the end (the last sample with every process of the line up), its
growth in %, the fd count at the start and the end; loops closed per minute (first,
last, min, max, the closed share in %, and every minute; counted from the plant statuses
the recorder kept, so a recorder that drops messages lowers the counts but not the
shares); bag growth per
hour of wall time and per hour of line time; the machine's load average at the start and
the end (the figures are only as quiet as the machine).  Goal (issue): RSS growth within
noise (<= 5 %), loop closure steady from the first minute to the last.  Never fails on a
figure.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

BIN = Path(sys.prefix) / 'bin'
STOP = {'signal': None}  # set by Ctrl-C / SIGTERM: stop the line, report what was measured
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'tests'))


def soak_scenario(minutes: float) -> dict:
    """Tension steps every 2 minutes, so the scheduler and the K_crit solve keep working."""
    duration = minutes * 60.0
    levels = [800, 1300, 600]
    events, t, k = [], 120.0, 0
    while t < duration:
        events.append({'at_s': t, 'tension_kgf': levels[k % len(levels)]})
        t += 120.0
        k += 1
    return {'name': 'soak', 'duration_s': duration, 'initial_tension_kgf': 600,
            'events': events}


def process_groups() -> dict[int, list[int]]:
    """pgid -> pids, from /proc."""
    groups: dict[int, list[int]] = {}
    for entry in os.listdir('/proc'):
        if not entry.isdigit():
            continue
        try:
            stat = Path(f'/proc/{entry}/stat').read_text()
        except OSError:
            continue
        fields = stat[stat.rindex(')') + 2:].split()
        groups.setdefault(int(fields[2]), []).append(int(entry))
    return groups


def group_usage(pids: list[int]) -> tuple[int, int]:
    """(VmRSS kB, open fds) summed over the processes of a group."""
    rss = fds = 0
    for pid in pids:
        try:
            for line in Path(f'/proc/{pid}/status').read_text().splitlines():
                if line.startswith('VmRSS:'):
                    rss += int(line.split()[1])
            fds += len(os.listdir(f'/proc/{pid}/fd'))
        except OSError:
            continue
    return rss, fds


def folder_bytes(folder: Path) -> int:
    return sum(p.stat().st_size for p in folder.rglob('*') if p.is_file())


def loops_per_minute(bag: Path, clock: str) -> list[dict]:
    """Per minute of line (simulated) time: loops closed and samples, from plant status."""
    from strip_bag.bagreader import open_bag
    from strip_bag.series import load_recording
    rec = load_recording(open_bag(bag))
    minutes: dict[int, list[float]] = {}
    for _, topic, _, _, _, kv in rec.events:
        if topic != '/strip/plant_status':
            continue
        n = int(kv.get('samples_in_period', 0) or 0)
        if n <= 0:
            continue
        pct = float(kv.get('loops_closed_pct', 'nan'))
        closed = n if clock == 'lockstep' else n * pct / 100.0
        m = int(float(kv['sim_time_s']) // 60.0)
        acc = minutes.setdefault(m, [0.0, 0.0])
        acc[0] += closed
        acc[1] += n
    return [{'minute': m, 'loops_closed': int(c), 'samples': int(n),
             'closed_pct': round(100.0 * c / n, 2) if n else None}
            for m, (c, n) in sorted(minutes.items())]


def free_port() -> int:
    """A free TCP port for the OPC UA and Foxglove servers (their fixed defaults would
    take the ports of other lines on the machine)."""
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def soak(clock: str, minutes: float, sample_s: float, split_minutes: float, warmup_s: float,
         tmp: Path, domain: int, fifo_priority: int = 0) -> dict:
    scenario = tmp / f'{clock}_scenario.yaml'
    scenario.write_text(yaml.safe_dump(soak_scenario(minutes)))
    config = tmp / f'{clock}_line.yaml'
    config.write_text(yaml.safe_dump({
        'line': {'log_dir': str(tmp / clock / 'log'), 'bag_dir': str(tmp / clock / 'bags'),
                 'foxglove_port': free_port(), 'fifo_priority': fifo_priority,
                 'recording': {'split_duration_s': split_minutes * 60.0}},
        'parameters': {'strip_opcua': {'port': free_port(),
                                       'pki_dir': str(tmp / clock / 'opcua' / 'pki'),
                                       'users_file': str(tmp / clock / 'opcua' / 'users.yaml')}}}))
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    env.pop('ROS_STATIC_PEERS', None)
    load_start = os.getloadavg()
    t0 = time.monotonic()
    out_path = tmp / f'{clock}_strip-line.out'
    with open(out_path, 'w') as out_file:  # a file: a pipe nobody reads for 30 min fills
        proc = subprocess.Popen([str(BIN / 'strip-line'), 'run', f'--{clock}', '--quiet',
                                 '--config', str(config), '--scenario', str(scenario)],
                                env=env, stdout=out_file, stderr=subprocess.STDOUT,
                                text=True, cwd=tmp)
    samples = []
    try:
        next_sample = time.monotonic() + sample_s
        while proc.poll() is None:
            if STOP['signal'] is not None:
                print(f'{clock}: stopping the line (signal {STOP["signal"]}); the figures '
                      'cover the time so far', file=sys.stderr, flush=True)
                proc.send_signal(signal.SIGINT)  # strip-line stops its nodes in order
                try:
                    proc.wait(60)
                except subprocess.TimeoutExpired:
                    proc.terminate()
                    proc.wait(30)
                break
            time.sleep(0.2)
            if time.monotonic() < next_sample:
                continue
            next_sample += sample_s
            logs = list((tmp / clock / 'log').glob('*/pids.yaml'))
            bags = [b for b in (tmp / clock / 'bags').glob('*') if b.is_dir()]
            if not logs:
                continue
            pids = yaml.safe_load(logs[0].read_text()) or {}
            groups = process_groups()
            row = {'t_s': round(time.monotonic() - t0, 1), 'processes': {},
                   'bag_bytes': folder_bytes(bags[0]) if bags else 0}
            for name, pid in pids.items():
                rss, fds = group_usage(groups.get(pid, []))
                if rss:
                    row['processes'][name] = {'rss_kb': rss, 'fds': fds}
            samples.append(row)
        proc.wait()
    finally:
        if proc.poll() is None:
            proc.terminate()
            proc.wait(60)
    wall_s = time.monotonic() - t0
    out = out_path.read_text()
    interrupted = STOP['signal'] is not None
    if proc.returncode != 0 and not interrupted:
        raise RuntimeError(f'{clock}: strip-line exited {proc.returncode}:\n{out[-3000:]}')
    if not samples:
        return {'clock': clock, 'interrupted': interrupted, 'wall_s': round(wall_s, 1),
                'samples': 0}
    # the samples with every process of the line up: not the last seconds, when the
    # nodes have stopped and the recorder drains its queue
    full = max(len(s['processes']) for s in samples)
    steady = [s for s in samples if s['t_s'] >= warmup_s
              and len(s['processes']) == full] or samples
    first, last = steady[0], steady[-1]
    per_process = {}
    for name in last['processes']:
        a = first['processes'].get(name)
        b = last['processes'][name]
        if a is None:
            continue
        per_process[name] = {'rss_start_mb': round(a['rss_kb'] / 1024, 1),
                             'rss_end_mb': round(b['rss_kb'] / 1024, 1),
                             'rss_growth_pct': round(100.0 * (b['rss_kb'] - a['rss_kb'])
                                                     / a['rss_kb'], 2),
                             'fds_start': a['fds'], 'fds_end': b['fds']}
    bag = next(b for b in (tmp / clock / 'bags').glob('*') if b.is_dir())
    per_minute = loops_per_minute(bag, clock)
    closed = [m['loops_closed'] for m in per_minute[:-1]] or [0]  # the last minute is partial
    pct = [m['closed_pct'] for m in per_minute[:-1] if m['closed_pct'] is not None] or [0.0]
    # line time from the plant's clock (a recorder that drops messages loses statuses)
    line_s = ((per_minute[-1]['minute'] + 1) * 60.0 if per_minute else 0.0) or minutes * 60.0
    recorded_s = sum(m['samples'] for m in per_minute) * 1e-3  # 1 kHz plant
    size = folder_bytes(bag)
    return {
        'clock': clock, 'line_minutes': round(line_s / 60.0, 2), 'interrupted': interrupted,
        'wall_s': round(wall_s, 1),
        'load_average_start': [round(x, 2) for x in load_start],
        'load_average_end': [round(x, 2) for x in os.getloadavg()],
        'cpus': os.cpu_count(), 'samples': len(samples), 'fifo_priority': fifo_priority,
        'processes': per_process,
        'restarts': [ln for ln in out.splitlines() if 'restarted' in ln],
        'line_seconds_in_recorded_statuses': round(recorded_s, 1),
        'loops_closed_per_minute': {
            'first': closed[0], 'last': closed[-1], 'min': min(closed), 'max': max(closed),
            'last_to_first_pct': round(100.0 * closed[-1] / closed[0], 1) if closed[0] else None,
            'closed_pct_first': pct[0], 'closed_pct_last': pct[-1],
            'closed_pct_min': min(pct), 'closed_pct_max': max(pct),
            'every_minute': per_minute},
        'bag_bytes': size, 'bag_splits': len(list(bag.glob('*.mcap'))),
        'bag_growth_mb_per_wall_hour': round(size / 1e6 / (wall_s / 3600.0), 1),
        'bag_growth_mb_per_line_hour': round(size / 1e6 / (line_s / 3600.0), 1),
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--minutes', type=float, default=30.0, help='real-time soak [min]')
    ap.add_argument('--lockstep-minutes', type=float, default=10.0,
                    help='lockstep soak [min of line time]; 0: none')
    ap.add_argument('--sample-s', type=float, default=10.0)
    ap.add_argument('--warmup-s', type=float, default=60.0,
                    help='the "start" sample is the first after this [s of wall time]')
    ap.add_argument('--split-minutes', type=float, default=10.0)
    ap.add_argument('--fifo-priority', type=int, default=0,
                    help='line.fifo_priority of the real-time run (default 0, normal '
                    'scheduling: on a machine shared with others SCHED_FIFO plant and '
                    'controllers take a core from everyone else for the whole soak)')
    args = ap.parse_args()

    def on_signal(signum, frame):
        STOP['signal'] = signum

    # set here, not inherited: a job started in the background has SIGINT ignored
    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    from ros_domains import reserve_domain
    reservation = reserve_domain()
    results = []
    try:
        with tempfile.TemporaryDirectory() as tmp:
            for clock, minutes in (('realtime', args.minutes),
                                   ('lockstep', args.lockstep_minutes)):
                if minutes > 0 and STOP['signal'] is None:
                    results.append(soak(clock, minutes, args.sample_s, args.split_minutes,
                                        args.warmup_s, Path(tmp), reservation.domain_id,
                                        args.fifo_priority))
                    print(f'{clock}: done', file=sys.stderr, flush=True)
    finally:
        reservation.release()
    print(json.dumps(results, indent=1))
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
