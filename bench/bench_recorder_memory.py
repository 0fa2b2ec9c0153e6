"""Resident memory of `strip-bag record` when its writer keeps up and when it falls behind.

The recorder is fed by tests/bag/traffic.py (three JointState streams at --rate-hz plus
diagnostics) on a reserved ROS domain, three ways:
* steady: nothing slowed;
* writer_stalls: the writer thread stalls for 3 s every 40 000 messages (a loaded
  machine), so it lags seconds behind and must catch up;
* slow_writer: the writer sleeps 0.1 s every 100 messages (at most ~1000 messages/s,
  below what comes in), so its queue (--queue-size 50 000 here) fills and stays full.
Every 2 s the recorder's VmRSS, queue depth and counts are sampled (in its own process);
per case it prints the RSS at the start of the traffic and at its end, the growth while
the queue was full, and the chunks, messages per chunk and bytes per message of the bag.
Never fails on figures.  Usage: .venv/bin/python bench/bench_recorder_memory.py
    [--duration 60] [--rate-hz 1000]
(run it as `flock /work/team/suite.lock nice -n 5 ...` beside other heavy work)
"""

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TRAFFIC = ROOT / 'tests' / 'bag' / 'traffic.py'
CASES = {'steady': (0, 0.0), 'writer_stalls': (40_000, 3.0), 'slow_writer': (100, 0.1)}
SLOW_QUEUE = 50_000


def recorder_child(argv):
    """In the recorder's process: the writer slowed as the case says, a sampler thread."""
    from strip_bag import bagwriter, cli
    every, pause_s = int(os.environ['BENCH_SLOW_EVERY']), float(os.environ['BENCH_SLOW_S'])
    samples = Path(os.environ['BENCH_SAMPLES'])
    writers = []
    init = bagwriter.QueuedBagWriter.__init__

    def keep(self, *args, **kwargs):
        init(self, *args, **kwargs)
        writers.append(self)
    bagwriter.QueuedBagWriter.__init__ = keep
    if every:
        write, count = bagwriter.BagWriter.write, [0]

        def slowed(self, *args, **kwargs):
            count[0] += 1
            if count[0] % every == 0:
                time.sleep(pause_s)
            return write(self, *args, **kwargs)
        bagwriter.BagWriter.write = slowed

    def sample():
        with samples.open('w') as out:
            while True:
                time.sleep(2.0)
                rss = next(int(line.split()[1]) for line in open('/proc/self/status')
                           if line.startswith('VmRSS'))
                row = {'t': time.time(), 'rss_MB': rss / 1024}
                if writers:
                    w = writers[0]
                    row.update(queue=w.queue.qsize(), queue_max=w.queue.maxsize,
                               received=w.received, written=w.written, dropped=w.dropped)
                out.write(json.dumps(row) + '\n')
                out.flush()
    threading.Thread(target=sample, daemon=True).start()
    return cli.main(argv)


def run_case(tmp, name, duration_s, rate_hz, env):
    from mcap.reader import make_reader
    every, pause_s = CASES[name]
    samples = Path(tmp) / f'{name}.jsonl'
    argv = [sys.executable, __file__, '--recorder-child', 'record', '--output', str(tmp),
            '--name', name]
    if name == 'slow_writer':
        argv += ['--queue-size', str(SLOW_QUEUE)]
    rec = subprocess.Popen(argv, env=dict(env, BENCH_SLOW_EVERY=str(every),
                                          BENCH_SLOW_S=str(pause_s),
                                          BENCH_SAMPLES=str(samples)),
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        time.sleep(5.0)
        t0 = time.time()
        out = subprocess.run([sys.executable, str(TRAFFIC), str(duration_s), str(rate_hz),
                              '15'], capture_output=True, text=True, env=env,
                             timeout=duration_s + 120)
        t1 = time.time()
        published = json.loads(out.stdout.strip().splitlines()[-1])
        rec.send_signal(signal.SIGINT)
        rec.wait(timeout=120)
    finally:
        if rec.poll() is None:
            rec.kill()
            rec.wait()
    rows = [json.loads(line) for line in samples.read_text().splitlines()]
    during = [r for r in rows if t0 <= r['t'] <= t1 and 'queue' in r]
    full = [r for r in during if r['queue'] >= 0.99 * r['queue_max']]
    with open(next((Path(tmp) / name).glob('*.mcap')), 'rb') as handle:
        summary = make_reader(handle).get_summary()
    stats = summary.statistics
    size = sum(p.stat().st_size for p in (Path(tmp) / name).glob('*.mcap'))
    result = {'published': sum(published.values()), 'messages_in_bag': stats.message_count,
              'dropped': during[-1]['dropped'] if during else None,
              'rss_at_start_MB': round(during[0]['rss_MB'], 1) if during else None,
              'rss_at_end_MB': round(during[-1]['rss_MB'], 1) if during else None,
              'chunks': stats.chunk_count,
              'messages_per_chunk': round(stats.message_count / max(1, stats.chunk_count), 1),
              'file_bytes_per_message': round(size / max(1, stats.message_count), 1)}
    if len(full) >= 2:
        minutes = (full[-1]['t'] - full[0]['t']) / 60.0
        result['queue_full_for_s'] = round(full[-1]['t'] - full[0]['t'], 1)
        result['rss_growth_while_queue_full_MB_per_min'] = round(
            (full[-1]['rss_MB'] - full[0]['rss_MB']) / minutes, 2)
    return result


def main():
    if len(sys.argv) > 1 and sys.argv[1] == '--recorder-child':
        sys.exit(recorder_child(sys.argv[2:]))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--duration', type=float, default=60.0, help='seconds of traffic')
    parser.add_argument('--rate-hz', type=float, default=1000.0)
    args = parser.parse_args()
    sys.path.insert(0, str(ROOT / 'tests'))
    from ros_domains import reserve_domain
    domain = reserve_domain()
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain.domain_id),
               ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST', PYTHONUNBUFFERED='1')
    result = {'duration_s': args.duration, 'rate_hz': args.rate_hz,
              'load_avg_1min': os.getloadavg()[0]}
    try:
        with tempfile.TemporaryDirectory() as tmp:
            for name in CASES:
                result[name] = run_case(tmp, name, args.duration, args.rate_hz, env)
    finally:
        domain.release()
    print(json.dumps(result, indent=2))


if __name__ == '__main__':
    main()
