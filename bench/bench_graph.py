"""Whole-graph speed: real-time loop closure and latency, CPU per process, lockstep speed.

    .venv/bin/python bench/bench_graph.py [--runs 3] [--seconds 20] [--no-fifo]
        [--variants realtime:normal,realtime:fifo,lockstep:normal] [--foxglove]

Starts the graph as strip-line does (plant, one five-channel controller process, gain
scheduler, recorder; own ROS domain, localhost) and reads the plant's status, which
measures on the plant side: the share of samples answered by every channel before the
next sample (loops closed), and the latency from publishing a gap sample to receiving
its force command (p50/p99/max per status period).  CPU per process from /proc.
Variants: real time at 1 kHz; real time with the plant and controller under
SCHED_FIFO (chrt -f 50, strip-line's default) if the machine allows, with one controller
process or one per channel; lockstep (simulated s per wall s): the default (one sample of
computation delay, pipelined), without the delay (no pipelining) and with one controller
process per channel.  The variants run interleaved, one run each per round, so
that all see the same machine.  Prints one JSON document (medians over the runs, the
machine's busy and steal shares from /proc/stat).  Never fails on speed.

The bare rclpy round trip of the machine (bench_roundtrip.py: one echo process, 5-value
JointState on the control-stream QoS) is measured in every round right before the
variants, so the figures carry the floor of the same run (``round_trip_floor_us``) and
the lockstep efficiency = speed x round-trip p50 / 1 ms, a ratio that holds across
machines and hours (1.0: a lockstep sample costs one bare round trip).

--foxglove: every variant runs twice per round, interleaved, with the line's Foxglove
server (`strip-bag live`, as strip-line starts it): once with no client, once with one
client (bench/foxglove_sink.py, its own process) subscribed to every topic at full
rate; the CPU of both and the messages the client received are in the figures.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import random
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

BIN = Path(sys.prefix) / 'bin'
KGF = 9.80665
CLK = os.sysconf('SC_CLK_TCK')


def cpu_seconds(pid: int) -> float:
    try:
        fields = Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()
    except OSError:
        return float('nan')
    return (int(fields[11]) + int(fields[12])) / CLK


def cpu_jiffies() -> list[int]:
    """Machine-wide /proc/stat cpu line: user nice system idle iowait irq softirq steal."""
    return [int(v) for v in Path('/proc/stat').read_text().split('\n', 1)[0].split()[1:9]]


def run_graph(mode: str, seconds: float, sched: str, record: bool, tmp: Path,
              extras: tuple = ()) -> dict:
    """One run; sched: 'normal', or 'fifo' as strip-line's real time with its default
    line.fifo_priority 50: plant and controller under SCHED_FIFO 50.  extras: 'status'
    adds strip_status (line status, diagnostics aggregation); 'notrend' runs the
    controller without its /strip/gap_trend blocks (the cost of the line status on the
    loop is the difference); 'nodelay' runs the plant with computation_delay_samples 0
    (the paper's zero-delay loop; lockstep then waits for the answer to each sample
    instead of pipelining); 'per_channel' one
    controller process per channel (line.controllers per_channel); 'foxglove' adds
    the line's Foxglove server (strip-bag live)
    with no client, 'foxglove_client' the server and one full-rate client; 'opcua'
    adds strip_opcua with two clients (their own processes) subscribed to every
    variable at 100 ms over Basic256Sha256."""
    from strip_line.config import nest
    from strip_line.process import Child, ProcessManager
    foxglove = ('client' if 'foxglove_client' in extras else
                'idle' if 'foxglove' in extras else 'off')
    domain = random.SystemRandom().randint(1, 100)
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
               PYTHONUNBUFFERED='1', OPENBLAS_NUM_THREADS='1', OMP_NUM_THREADS='1')
    os.environ['ROS_DOMAIN_ID'] = str(domain)
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    nodes = {
        'strip_sim': ('strip_sim', {'mode': mode, 'status_period_s': 1.0,
                                    'lockstep.startup_timeout_s': 60.0}),
        'strip_ppf_controller': ('strip_ppf_controller', {'use_sim_time': True,
                                                          'channels': [1, 2, 3, 4, 5]}),
        'gain_scheduler': ('gain_scheduler', {'use_sim_time': True,
                                              'tension_min_n': 400 * KGF,
                                              'tension_max_n': 1500 * KGF}),
    }
    if 'nodelay' in extras:  # no computation delay: no pipelining in lockstep
        nodes['strip_sim'][1]['computation_delay_samples'] = 0
    if 'per_channel' in extras:  # line.controllers per_channel: one process per channel
        del nodes['strip_ppf_controller']
        for c in range(1, 6):
            nodes[f'strip_ppf_controller_{c}'] = ('strip_ppf_controller',
                                                  {'use_sim_time': True, 'channel': c})
        nodes['gain_scheduler'][1]['controller_nodes'] = [
            f'/strip_ppf_controller_{c}' for c in range(1, 6)]
        if mode == 'lockstep':  # as strip-line gives them
            for c in range(1, 6):
                nodes[f'strip_ppf_controller_{c}'][1]['input_timeout_s'] = 1.0
    if 'notrend' in extras:  # the controller without its trend blocks (baseline)
        for name, (exe, params) in nodes.items():
            if exe == 'strip_ppf_controller':
                params['trend_block_samples'] = 0
    if 'status' in extras:
        nodes['strip_status'] = ('strip_status', {'use_sim_time': True})
    clients = []
    if 'opcua' in extras:
        opcua_port = _opcua_setup(tmp)
        nodes['strip_opcua'] = ('strip_opcua', {'use_sim_time': False, 'port': opcua_port,
                                                'pki_dir': str(tmp / 'pki'),
                                                'users_file': str(tmp / 'users.yaml')})
    params = tmp / 'params.yaml'
    params.write_text(yaml.safe_dump({f'/{n}': {'ros__parameters': nest(p)}
                                      for n, (_, p) in nodes.items()}))
    pm = ProcessManager(stop_timeout_s=3.0)
    statuses = []
    import rclpy
    from diagnostic_msgs.msg import DiagnosticStatus
    from rclpy.experimental import EventsExecutor
    from std_msgs.msg import Float64

    from strip_ros_common import qos, topics
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=domain)
    node = rclpy.create_node('bench_probe', context=ctx)
    ex = EventsExecutor(context=ctx)
    ex.add_node(node)
    node.create_subscription(DiagnosticStatus, topics.PLANT_STATUS, lambda m: statuses.append(
        (time.monotonic(), {kv.key: kv.value for kv in m.values})), qos.latched())
    # the line's true tension: the plant follows it (its meter publishes /strip/tension)
    tension = node.create_publisher(Float64, topics.TENSION_TRUE, qos.latched())
    tension.publish(Float64(data=600 * KGF))
    try:
        if record:
            pm.start(Child('strip_bag_record', [
                str(BIN / 'strip-bag'), 'record', '--output', str(tmp / 'bags')],
                tmp / 'rec.log', env=env, ready_line='strip-bag: recording to'),
                ready_timeout_s=60)
        if foxglove != 'off':
            port = _free_port()
            pm.start(Child('strip_foxglove', [str(BIN / 'strip-bag'), 'live', '--port',
                                              str(port)], tmp / 'foxglove.log', env=env,
                           ready_line='strip-bag: foxglove server on'), ready_timeout_s=60)
        if foxglove == 'client':
            pm.start(Child('foxglove_client', [sys.executable, str(Path(__file__).parent
                                                                  / 'foxglove_sink.py'),
                                               f'ws://127.0.0.1:{port}'],
                           tmp / 'client.log', env=env))
        for name, (exe, _) in nodes.items():
            argv = [str(BIN / exe), '--ros-args', '--params-file', str(params),
                    '-r', f'__node:={name}']
            if (name == 'strip_sim' or name.startswith('strip_ppf_controller')) \
                    and sched == 'fifo':
                argv = ['chrt', '-f', '50'] + argv
            pm.start(Child(name, argv, tmp / f'{name}.log', env=env))

        def spin_until(pred, timeout):
            end = time.monotonic() + timeout
            while time.monotonic() < end and not pred():
                ex.spin_once(timeout_sec=0.05)

        # warm up: controllers answering, 3 s of running
        spin_until(lambda: statuses and float(statuses[-1][1]['sim_time_s']) > 3.0
                   and statuses[-1][1]['timed_out_channels'] == 'none', 120)
        if 'opcua' in extras:  # two clients subscribed to every variable, 100 ms
            _wait_listening(opcua_port, 60.0)
            for k in range(2):
                clients.append(subprocess.Popen(
                    [sys.executable, str(Path(__file__).parent / 'opcua_client.py'),
                     f'opc.tcp://127.0.0.1:{opcua_port}/strip-stabilizer/',
                     str(tmp / 'client_cert.der'), str(tmp / 'client_key.pem'), 'bench',
                     'bench-password', str(seconds + 10)], stdout=subprocess.PIPE, text=True,
                    env=env))
            spin_until(lambda: False, 8.0)  # connect, browse, subscribe
        t0 = time.monotonic()
        sim0 = float(statuses[-1][1]['sim_time_s'])
        cpu0 = {c.name: cpu_seconds(c.pid) for c in pm.children}
        stat0 = cpu_jiffies()
        n0 = len(statuses)
        spin_until(lambda: time.monotonic() - t0 >= seconds, seconds + 30)
        cpu1 = {c.name: cpu_seconds(c.pid) for c in pm.children}
        stat = [b - a for a, b in zip(stat0, cpu_jiffies())]
        wall = time.monotonic() - t0
        window = [s for _, s in statuses[n0:]]
        sim1 = float(statuses[-1][1]['sim_time_s'])
        dead = [c.name for c in pm.exited()]
        client_figures = [json.loads(c.communicate(timeout=60)[0] or '{}') for c in clients]
    finally:
        for c in clients:
            if c.poll() is None:
                c.kill()
        ex.remove_node(node)
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)
        pm.stop_all()
    client = None
    if foxglove == 'client':
        lines = (tmp / 'client.log').read_text().strip().splitlines()
        client = json.loads(lines[-1]) if lines and lines[-1].startswith('{') else None
    samples = sum(int(s['samples_in_period']) for s in window)
    closed = sum(int(s['samples_in_period']) * float(s['loops_closed_pct']) / 100
                 for s in window if s['loops_closed_pct'] != 'nan')
    p50 = [float(s['latency_p50_us']) for s in window]
    p99 = [float(s['latency_p99_us']) for s in window]
    mx = [float(s['latency_max_us']) for s in window]
    return {
        'mode': mode, 'sched': sched, 'extras': list(extras), 'record': record,
        'wall_s': round(wall, 2),
        'sim_s_per_wall_s': round((sim1 - sim0) / wall, 3),
        'loop_rate_hz': round(samples / wall, 1) if samples else None,
        'loops_closed_pct': round(100 * closed / samples, 2) if samples else None,
        'latency_us': {'p50_median_of_periods': float(np.median(p50)) if p50 else None,
                       'p99_median_of_periods': float(np.median(p99)) if p99 else None,
                       'p99_worst_period': max(p99) if p99 else None,
                       'max': max(mx) if mx else None},
        'overruns': int(window[-1]['overruns']) if window else None,
        'cpu_pct_per_process': {n: round(100 * (cpu1[n] - cpu0[n]) / wall, 1) for n in cpu0},
        'machine_busy_pct': round(100 * sum(stat[:3] + stat[5:7]) / max(1, sum(stat)), 1),
        'machine_steal_pct': round(100 * stat[7] / max(1, sum(stat)), 1),
        'dead_nodes': dead,
        'foxglove': foxglove,
        'foxglove_client_msgs_per_s': round(client['messages'] / client['seconds'], 1)
        if client and client['seconds'] else None,
        'opcua_clients': client_figures if 'opcua' in extras else None,
    }


def _free_port() -> int:
    import socket
    with socket.socket() as sock:
        sock.bind(('127.0.0.1', 0))
        return sock.getsockname()[1]


def _wait_listening(port: int, timeout_s: float) -> None:
    """Until the OPC UA server accepts connections on 127.0.0.1:port (it builds its
    address space and certificate after the line has started)."""
    import socket
    end = time.monotonic() + timeout_s
    while True:
        try:
            with socket.create_connection(('127.0.0.1', port), timeout=1.0):
                return
        except OSError:
            if time.monotonic() > end:
                raise
            time.sleep(0.2)


def _opcua_setup(tmp: Path) -> int:
    """A user and a trusted client certificate for the bench clients; a free port."""
    import asyncio
    import socket

    from asyncua.crypto.cert_gen import setup_self_signed_certificate
    from cryptography.x509.oid import ExtendedKeyUsageOID
    from strip_opcua.users import UserStore
    store = UserStore()
    store.add('bench', 'viewer', 'bench-password')
    store.save(tmp / 'users.yaml')
    cert, key = tmp / 'client_cert.der', tmp / 'client_key.pem'
    asyncio.run(setup_self_signed_certificate(
        key, cert, 'urn:strip-stabilizer:bench-client', 'localhost',
        [ExtendedKeyUsageOID.CLIENT_AUTH], {'commonName': 'bench client'}))
    (tmp / 'pki' / 'trusted').mkdir(parents=True)
    shutil.copy(cert, tmp / 'pki' / 'trusted' / 'bench_client.der')
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def median_of(runs: list[dict]) -> dict:
    def med(key, sub=None):
        vals = [r[key][sub] if sub else r[key] for r in runs]
        vals = [v for v in vals if v is not None]
        return float(np.median(vals)) if vals else None
    out = {'runs': len(runs), 'sim_s_per_wall_s': med('sim_s_per_wall_s'),
           'loop_rate_hz': med('loop_rate_hz'), 'loops_closed_pct': med('loops_closed_pct'),
           'machine_steal_pct': med('machine_steal_pct'),
           'foxglove_client_msgs_per_s': med('foxglove_client_msgs_per_s'),
           'latency_us': {k: med('latency_us', k) for k in runs[0]['latency_us']},
           'cpu_pct_per_process': {n: float(np.median([r['cpu_pct_per_process'][n]
                                                       for r in runs]))
                                   for n in runs[0]['cpu_pct_per_process']},
           'each_run': runs}
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--runs', type=int, default=3)
    ap.add_argument('--seconds', type=float, default=20.0, help='measured wall s per run')
    ap.add_argument('--no-fifo', action='store_true')
    ap.add_argument('--variants', default='all',
                    help="comma list of mode:sched[:extra+extra], e.g. "
                         "'realtime:normal:notrend,realtime:normal:status'; extras: status, "
                         "notrend, nodelay, per_channel, foxglove, foxglove_client, opcua")
    ap.add_argument('--round-trips', type=int, default=1000,
                    help='bare round trips measured per round (0: none)')
    ap.add_argument('--foxglove', action='store_true',
                    help='each variant with the Foxglove server: no client, and one '
                    'client subscribed to everything at full rate')
    args = ap.parse_args()
    fifo_ok = not args.no_fifo and shutil.which('chrt') is not None and subprocess.run(
        ['chrt', '-f', '50', 'true'], capture_output=True).returncode == 0
    if args.variants == 'all':
        variants = [('realtime', 'normal', ('notrend',)), ('realtime', 'normal', ('status',)),
                    ('realtime', 'normal', ('status', 'opcua'))] + \
            [('realtime', 'fifo', ()), ('realtime', 'fifo', ('per_channel',))] * fifo_ok + \
            [('lockstep', 'normal', ()), ('lockstep', 'normal', ('nodelay',)),
             ('lockstep', 'normal', ('per_channel',))]
        # strip-line runs lockstep without SCHED_FIFO
    else:
        variants = []
        for v in args.variants.split(','):
            mode, sched, *rest = v.split(':')
            variants.append((mode, sched, tuple(rest[0].split('+')) if rest else ()))
    result = {'machine': {'cpus': os.cpu_count(), 'platform': platform.platform(),
                          'processor': platform.processor() or platform.machine(),
                          'load_avg_at_start': os.getloadavg(),
                          'sched_fifo_permitted': fifo_ok},
              'graph': 'strip_sim + strip_ppf_controller (5 channels, 1 process) + '
                       'gain_scheduler + strip-bag record',
              'sample_rate_hz': 1000}
    if args.foxglove:
        variants = [(mode, sched, extras + (f,)) for mode, sched, extras in variants
                    for f in ('foxglove', 'foxglove_client')]
    runs = {v: [] for v in variants}
    floors = []
    sys.path.insert(0, str(Path(__file__).parent))
    from bench_roundtrip import round_trip
    for _ in range(args.runs):  # interleaved, so that every variant sees the same machine
        if args.round_trips:
            floors.append(round_trip(args.round_trips))
        for mode, sched, extras in variants:
            with tempfile.TemporaryDirectory() as tmp:
                runs[(mode, sched, extras)].append(run_graph(mode, args.seconds, sched, True,
                                                             Path(tmp), extras))
    if floors:
        result['round_trip_floor_us'] = {k: float(np.median([f[k] for f in floors]))
                                         for k in ('p50_us', 'p99_us', 'max_us')}
        result['round_trip_floor_us']['each_round'] = floors
    for (mode, sched, extras), rs in runs.items():
        key = f'{mode}_{sched}_recording' + ''.join(f'_{e}' for e in extras)
        result[key] = median_of(rs)
        if mode == 'lockstep' and floors:
            # speed x floor p50 / 1 ms, round by round (each with its own floor)
            eff = [r['sim_s_per_wall_s'] * f['p50_us'] / 1000.0 for r, f in zip(rs, floors)]
            result[key]['efficiency'] = round(float(np.median(eff)), 3)
            result[key]['efficiency_each_round'] = [round(e, 3) for e in eff]
    result['machine']['load_avg_at_end'] = os.getloadavg()
    print(json.dumps(result, indent=1))
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
