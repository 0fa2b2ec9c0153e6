"""The OPC UA server's own CPU, without ROS: strip_opcua's StripOpcServer fed a synthetic
line status and trend blocks at 10 Hz, with 0, 1 and 2 clients subscribed to every
variable (bench/opcua_client.py, their own processes, 100 ms, Basic256Sha256 Sign &
Encrypt).

    .venv/bin/python bench/bench_opcua.py [--runs 2] [--seconds 20] [--clients 0,1,2]
        [--no-trends]

The line status changes as a running line's does at every refresh: the vibration RMS of
the line and of every channel, the gap means, the bow and the line time; the five trend
blocks (100 gaps and 100 forces each) are new at every refresh.  The cases run
interleaved, one run each per round.  Prints one JSON document: per case the server's
CPU in % of one core (its whole process: the asyncio loop the refresh and the clients
share) and the notifications per second each client received, medians and every run.
bench/bench_graph.py measures the server in the running line (with its rclpy thread).
Never fails on figures.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import random
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

CLIENT = Path(__file__).parent / 'opcua_client.py'


def line_status(now: float) -> dict:
    """A /strip/line_status document as strip_opcua.node hands it over, values moving."""
    def r(low, high):
        return f'{random.uniform(low, high):.6g}'
    doc = {'line': {'state': 'running', 'control_mode': 'vibration+flatness',
                    'vibration_control': 'true', 'flatness_control': 'true',
                    'tension_n': '5884', 'width_m': '1.2', 'thickness_m': '0.0008',
                    'line_speed_m_s': '2.0', 'k_ppf_n_per_m': '1998.5',
                    'k_crit_n_per_m': '2498', 'margin': '0.8', 'bow_m': r(-1e-4, 1e-4),
                    'vibration_rms_m': r(1e-5, 2e-5), 'health': '0', 'health_name': 'NORMAL',
                    'alarms_active': '0', 'alarms_unacknowledged': '0',
                    'line_time_s': f'{now:.3f}', '_level': 0, '_message': 'running'}}
    for n in range(1, 6):
        doc[f'channel {n}'] = {'gap_mean_m': r(0.0149, 0.0151), 'position_m': '0',
                               'state': 'controlling', 'vibration_rms_m': r(1e-6, 9e-6),
                               'health': '0', 'stale': 'false', 'health_name': 'NORMAL',
                               '_message': 'controlling', '_level': 0}
    doc['node: strip_sim'] = {'health': '0', 'health_name': 'NORMAL', '_message': 'OK'}
    return doc


async def one_run(n_clients: int, seconds: float, trends: bool, tmp: Path) -> dict:
    from asyncua.crypto.cert_gen import setup_self_signed_certificate
    from cryptography.x509.oid import ExtendedKeyUsageOID

    from strip_opcua.server import ServerConfig, Snapshot, StripOpcServer
    from strip_opcua.users import UserStore
    store = UserStore()
    store.add('bench', 'viewer', 'bench-password')
    store.save(tmp / 'users.yaml')
    cert, key = tmp / 'client_cert.der', tmp / 'client_key.pem'
    await setup_self_signed_certificate(key, cert, 'urn:strip-stabilizer:bench-client',
                                        'localhost', [ExtendedKeyUsageOID.CLIENT_AUTH],
                                        {'commonName': 'bench client'})
    (tmp / 'pki' / 'trusted').mkdir(parents=True)
    (tmp / 'pki' / 'trusted' / 'bench_client.der').write_bytes(cert.read_bytes())
    import socket
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        port = s.getsockname()[1]
    server = StripOpcServer(ServerConfig(port=port, pki_dir=tmp / 'pki',
                                         users_file=tmp / 'users.yaml'))
    await server.build()
    await server.start()

    def snapshot():
        now = time.time()
        blocks = {n: (now, 1e-3, 0.015 + 1e-5 * np.random.randn(100), np.random.randn(100),
                      now) for n in range(1, 6)} if trends else {}
        return Snapshot(line_status(now), now, blocks, now)
    stop = asyncio.Event()
    serving = asyncio.create_task(server.serve(snapshot, stop))
    clients = [await asyncio.create_subprocess_exec(
        sys.executable, str(CLIENT), server.config.endpoint, str(cert), str(key), 'bench',
        'bench-password', str(seconds + 10), stdout=subprocess.PIPE)
        for _ in range(n_clients)]
    await asyncio.sleep(8.0)  # connect, browse, subscribe
    r0, t0 = resource.getrusage(resource.RUSAGE_SELF), time.monotonic()
    await asyncio.sleep(seconds)
    r1, wall = resource.getrusage(resource.RUSAGE_SELF), time.monotonic() - t0
    figures = [json.loads((await c.communicate())[0] or b'{}') for c in clients]
    stop.set()
    await serving
    await server.stop()
    cpu = r1.ru_utime + r1.ru_stime - r0.ru_utime - r0.ru_stime
    return {'server_cpu_pct': round(100 * cpu / wall, 2),
            'notifications_per_s_per_client': [f.get('notifications_per_s') for f in figures]}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--runs', type=int, default=2)
    ap.add_argument('--seconds', type=float, default=20.0, help='measured wall s per run')
    ap.add_argument('--clients', default='0,1,2', help='comma list of client counts')
    ap.add_argument('--no-trends', action='store_true', help='no trend blocks')
    args = ap.parse_args()
    cases = [int(c) for c in args.clients.split(',')]
    runs = {c: [] for c in cases}
    for _ in range(args.runs):
        for c in cases:
            with tempfile.TemporaryDirectory() as tmp:
                runs[c].append(asyncio.run(one_run(c, args.seconds, not args.no_trends,
                                                   Path(tmp))))
    import os
    out = {'load_avg_at_end': os.getloadavg(), 'trends': not args.no_trends,
           'seconds': args.seconds}
    for c, rs in runs.items():
        out[f'{c}_clients'] = {
            'server_cpu_pct': float(np.median([r['server_cpu_pct'] for r in rs])),
            'each_run': rs}
    print(json.dumps(out, indent=1))
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
