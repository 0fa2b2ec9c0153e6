"""Benchmarks of the bag tools; prints one JSON document (medians of several runs).

* writer: BagWriter alone (no DDS), messages/s and MB/s of 1 kHz-sized JointStates;
* recorder: `strip-bag record` against tests/bag/traffic.py (three JointState streams at
  the given rate + diagnostics), per rate: published, recorded, lost, recorder CPU;
  the highest rate without loss is the sustained throughput on this machine;
* CPU of the recorder at the default graph rate (1 kHz: gaps, force command, truth);
* file size per simulated minute and `analyze` time per recorded minute, on
  bags/sample (a real graph recording) and on a synthetic minute at 1 kHz.
Never fails on speed.  Usage: .venv/bin/python bench/bench_bag.py [--runs N] [--quick]
"""

import argparse
import json
import os
import platform
import random
import select
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
TRAFFIC = ROOT / 'tests' / 'bag' / 'traffic.py'
SAMPLE = ROOT / 'bags' / 'sample'
sys.path.insert(0, str(ROOT / 'tests' / 'bag'))


def machine():
    model = ''
    try:
        for line in open('/proc/cpuinfo'):
            if line.startswith('model name'):
                model = line.split(':', 1)[1].strip()
                break
    except OSError:
        pass
    return {'cpus': os.cpu_count(), 'cpu_model': model, 'python': platform.python_version(),
            'platform': platform.platform()}


def cpu_seconds(pid):
    fields = open(f'/proc/{pid}/stat').read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def bench_writer(tmp, n=60_000):
    """Messages/s and MB/s of the BagWriter alone (zstd chunks, flush every 0.5 s)."""
    from strip_bag.bagwriter import BagWriter
    from synthetic import joint_state
    names = [f'gap_{i + 1}' for i in range(5)]
    payloads = [joint_state(k * 10**6, k, [0.015 + 1e-4 * (k % 7)] * 5, names=names)
                for k in range(1000)]
    bag = BagWriter(Path(tmp) / f'w{random.randrange(10**9)}')
    tid = bag.add_topic('/strip/gaps', 'sensor_msgs/msg/JointState')
    t0 = time.perf_counter()
    for k in range(n):
        bag.write(tid, 10**18 + k * 10**6, payloads[k % 1000])
    bag.close()
    dt = time.perf_counter() - t0
    size = sum(len(payloads[k % 1000]) for k in range(n))
    return {'messages_per_s': n / dt, 'payload_MB_per_s': size / dt / 1e6,
            'message_bytes': len(payloads[0])}


def run_recording(tmp, rate_hz, duration_s, env):
    """Recorder + traffic at rate_hz; returns counts and recorder CPU."""
    from strip_bag.info import bag_info
    name = f'r{int(rate_hz)}_{random.randrange(10**9)}'
    rec = subprocess.Popen([str(BIN / 'strip-bag'), 'record', '--output', str(tmp),
                            '--name', name], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True, env=env)
    try:
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            if select.select([rec.stdout], [], [], 0.1)[0] and \
                    'recording to' in rec.stdout.readline():
                break
        cpu0, t0 = cpu_seconds(rec.pid), time.monotonic()
        out = subprocess.run([sys.executable, str(TRAFFIC), str(duration_s), str(rate_hz), '15'],
                             capture_output=True, text=True, env=env, timeout=120)
        cpu1, t1 = cpu_seconds(rec.pid), time.monotonic()
        published = json.loads(out.stdout.strip().splitlines()[-1])
        rec.send_signal(signal.SIGINT)
        rec.wait(timeout=60)
    finally:
        if rec.poll() is None:
            rec.kill()
            rec.wait()
    info = bag_info(Path(tmp) / name)
    streams = ('/strip/gaps', '/strip/force_command', '/strip/displacement_true')
    holes = loss_pattern(Path(tmp) / name, streams, rate_hz, published)
    dropped = [int(x.split('dropped')[1]) for x in rec.stderr.read().splitlines()
               if 'dropped' in x][-1:]
    sent = sum(published[t] for t in streams)
    got = sum(info.topics[t].count for t in streams if t in info.topics)
    size = info.size_bytes
    return {'rate_hz': rate_hz, 'messages_per_s': sent / duration_s, 'published': sent,
            'recorded': got, 'lost': sent - got,
            'recorder_cpu_pct_of_one_core': 100 * (cpu1 - cpu0) / duration_s,
            'recorder_cpu_pct_wall_window': 100 * (cpu1 - cpu0) / (t1 - t0),
            'file_bytes_per_s': size / duration_s, 'file_bytes': size,
            'lost_in_first_0.5s': holes['early'], 'lost_later': holes['late'],
            'dropped_by_recorder_queue': dropped[0] if dropped else None}


def loss_pattern(bag_path, streams, rate_hz, published):
    """Missing sample indices (frame_id) per stream: in the first 0.5 s, or later."""
    from strip_bag.bagreader import iter_bag, open_bag
    from strip_bag.series import decode_joint_state
    seen = {t: set() for t in streams}
    for m in iter_bag(open_bag(bag_path), topics=set(streams)):
        seen[m.topic].add(int(decode_joint_state(m.data)[1]))
    early = late = 0
    for t in streams:
        missing = set(range(published[t])) - seen[t]
        early += sum(1 for k in missing if k < 0.5 * rate_hz)
        late += sum(1 for k in missing if k >= 0.5 * rate_hz)
    return {'early': early, 'late': late}


def bench_analyze(runs):
    from strip_bag.analyze import analyze
    from strip_bag.info import bag_info
    info = bag_info(SAMPLE)
    samples = info.topics['/strip/displacement_true'].count
    sim_minutes = samples * 1e-3 / 60  # 1 ms samples
    times = []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(runs):
            t0 = time.perf_counter()
            analyze(SAMPLE, Path(tmp) / 'a', progress=False)
            times.append(time.perf_counter() - t0)
    return {'bag': str(SAMPLE.relative_to(ROOT)), 'simulated_s': samples * 1e-3,
            'file_MB': info.size_bytes / 1e6,
            'file_MB_per_simulated_minute': info.size_bytes / 1e6 / sim_minutes,
            'analyze_s_median': statistics.median(times),
            'analyze_s_per_recorded_minute': statistics.median(times) / sim_minutes}


def bench_analyze_minute(runs):
    """analyze time of a synthetic 60 s session at 1 kHz (truth + force commands)."""
    from strip_bag.analyze import analyze
    from synthetic import write_session_bag
    times = []
    with tempfile.TemporaryDirectory() as tmp:
        write_session_bag(Path(tmp) / 'minute', rate_hz=1000.0, phase_s=30.0)
        size = sum(f.stat().st_size for f in (Path(tmp) / 'minute').glob('*.mcap'))
        for _ in range(runs):
            t0 = time.perf_counter()
            analyze(Path(tmp) / 'minute', Path(tmp) / 'a', progress=False)
            times.append(time.perf_counter() - t0)
    return {'simulated_s': 60.0, 'messages': 120_001, 'file_MB': size / 1e6,
            'analyze_s_median': statistics.median(times)}


def median_dicts(rows):
    keys = [k for k in rows[0] if isinstance(rows[0][k], (int, float))]
    return {k: statistics.median(r[k] for r in rows) for k in keys}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--runs', type=int, default=3)
    parser.add_argument('--quick', action='store_true', help='one run, fewer rates')
    parser.add_argument('--duration', type=float, default=5.0, help='seconds per recording')
    args = parser.parse_args()
    runs = 1 if args.quick else args.runs
    env = dict(os.environ, ROS_DOMAIN_ID=str(random.randint(101, 200)),
               ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST', PYTHONUNBUFFERED='1')
    result = {'machine': machine(), 'runs': runs}
    with tempfile.TemporaryDirectory() as tmp:
        result['writer_only'] = median_dicts([bench_writer(tmp) for _ in range(runs)])
        result['default_rate_1kHz'] = median_dicts(
            [run_recording(tmp, 1000.0, args.duration, env) for _ in range(runs)])
        ladder = []
        for rate in ((3000.0, 6000.0) if args.quick else (2000.0, 4000.0, 6000.0, 8000.0)):
            ladder.append(run_recording(tmp, rate, args.duration, env))
        result['throughput_ladder'] = ladder
        lossless = [r for r in ladder + [result['default_rate_1kHz']] if r['lost'] == 0]
        best = max(lossless, key=lambda r: r['messages_per_s'], default=None)
        if best is not None:
            result['sustained_without_loss'] = {
                'messages_per_s': best['messages_per_s'],
                'MB_per_s_file': best['file_bytes_per_s'] / 1e6,
                'note': 'highest tested rate with nothing lost; the Python publisher of '
                        'the test traffic may be the limit, not the recorder'}
    result['sample_bag'] = bench_analyze(runs)
    result['analyze_synthetic_minute'] = bench_analyze_minute(runs)
    print(json.dumps(result, indent=2))


if __name__ == '__main__':
    main()
