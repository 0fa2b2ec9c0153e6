#!/usr/bin/env python3
"""Machine baseline for bench_graph.py: bare rclpy round trip between two processes.

One process echoes a 5-value JointState (the gap message's size) on the control-stream
QoS; this one publishes, waits for the echo and records the round trip.  The graph's
sample-to-force latency cannot beat this.  Prints JSON (median of --runs runs of --count
round trips; p50/p99 in microseconds).  Never fails on speed.

    .venv/bin/python bench/bench_roundtrip.py [--runs 3] [--count 2000]
"""

import argparse
import json
import os
import random
import statistics
import subprocess
import sys
import time

ECHO = """
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from sensor_msgs.msg import JointState
from strip_ros_common import qos
rclpy.init()
node = rclpy.create_node('bench_echo')
pub = node.create_publisher(JointState, '/bench/pong', qos.control_stream())
node.create_subscription(JointState, '/bench/ping', pub.publish, qos.control_stream())
executor = EventsExecutor()
executor.add_node(node)
try:
    while rclpy.ok():
        executor.spin_once(timeout_sec=0.1)
except (KeyboardInterrupt, ExternalShutdownException):
    pass
"""


def measure(count: int) -> dict:
    import rclpy
    from rclpy.experimental import EventsExecutor
    from sensor_msgs.msg import JointState

    from strip_ros_common import qos

    rclpy.init()
    node = rclpy.create_node('bench_ping')
    arrivals = []
    pub = node.create_publisher(JointState, '/bench/ping', qos.control_stream())
    node.create_subscription(JointState, '/bench/pong',
                             lambda _msg: arrivals.append(time.perf_counter()),
                             qos.control_stream())
    executor = EventsExecutor()
    executor.add_node(node)
    deadline = time.monotonic() + 20.0
    while (pub.get_subscription_count() == 0 or node.count_publishers('/bench/pong') == 0) \
            and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)
    settle = time.monotonic() + 1.0
    while time.monotonic() < settle:
        executor.spin_once(timeout_sec=0.01)
    latencies, lost = [], 0
    for _ in range(count):
        msg = JointState()
        msg.name = [f'gap_{i + 1}' for i in range(5)]
        msg.position = [0.015] * 5
        arrivals.clear()
        sent = time.perf_counter()
        pub.publish(msg)
        wait_until = time.monotonic() + 0.05
        while not arrivals and time.monotonic() < wait_until:
            executor.spin_once(timeout_sec=0.002)
        if arrivals:
            latencies.append((arrivals[0] - sent) * 1e6)
        else:
            lost += 1
    node.destroy_node()
    rclpy.try_shutdown()
    latencies.sort()
    return {'p50_us': latencies[len(latencies) // 2],
            'p99_us': latencies[int(0.99 * (len(latencies) - 1))],
            'max_us': latencies[-1], 'lost': lost}


def round_trip(count: int = 2000, domain: int | None = None) -> dict:
    """One run in two fresh processes (echo and ping) on ``domain`` (default: a random
    private one), localhost only: p50/p99/max [us] and lost.  bench_graph.py calls it to
    give the floor of the same run."""
    domain = random.SystemRandom().randint(101, 160) if domain is None else domain
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    echo = subprocess.Popen([sys.executable, '-c', ECHO], env=env)
    try:
        out = subprocess.run([sys.executable, __file__, '--child', '--count', str(count)],
                             env=env, capture_output=True, text=True, timeout=300, check=True)
        return json.loads(out.stdout.strip().splitlines()[-1])
    finally:
        echo.terminate()
        echo.wait(timeout=10)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--runs', type=int, default=3)
    parser.add_argument('--count', type=int, default=2000)
    parser.add_argument('--child', action='store_true', help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        print(json.dumps(measure(args.count)))
        return
    domain = random.SystemRandom().randint(101, 160)
    runs = [round_trip(args.count, domain) for _ in range(args.runs)]
    print(json.dumps({
        'machine': {'cpus': os.cpu_count(), 'load_avg_1min': os.getloadavg()[0]},
        'round_trip_us': {k: statistics.median(r[k] for r in runs)
                          for k in ('p50_us', 'p99_us', 'max_us')},
        'runs': runs}, indent=1))


if __name__ == '__main__':
    main()
