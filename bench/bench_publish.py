"""The plant's publication cost: its three JointState streams per sample (gaps; true
displacement and velocity; applied force) at 1 kHz to a subscriber in another process,
published as message objects (what the plant did before) and as CDR bytes written into
a template (strip_ros_common.cdr.JointStateBlock, what it does now).

    .venv/bin/python bench/bench_publish.py [--rounds 2] [--seconds 8]

Same QoS as the control streams (qos.control_stream), own ROS domain, localhost only;
the forms alternate, one run each per round.  Prints one JSON document: per form the
publisher's CPU in % of one core and in us per sample, medians and every round.  Never
fails on figures.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import resource
import subprocess
import sys
import time

TOPICS = ('/bench_publish/gaps', '/bench_publish/truth', '/bench_publish/force')


def _subscriber() -> None:
    import rclpy
    from rclpy.experimental import EventsExecutor
    from sensor_msgs.msg import JointState

    from strip_ros_common import qos
    rclpy.init()
    node = rclpy.create_node('bench_publish_sink')
    for topic in TOPICS:
        node.create_subscription(JointState, topic, lambda msg: None, qos.control_stream())
    executor = EventsExecutor()
    executor.add_node(node)
    while True:
        executor.spin_once(timeout_sec=0.1)


def _cpu_s() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--rounds', type=int, default=2)
    ap.add_argument('--seconds', type=float, default=8.0, help='wall s per form and round')
    ap.add_argument('--sink', action='store_true', help=argparse.SUPPRESS)
    args = ap.parse_args()
    os.environ.setdefault('ROS_DOMAIN_ID', str(random.randint(150, 200)))
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    if args.sink:
        _subscriber()
        return 0
    import numpy as np
    import rclpy
    from builtin_interfaces.msg import Time
    from sensor_msgs.msg import JointState

    from strip_ros_common import qos, topics
    from strip_ros_common.cdr import JointStateBlock
    rclpy.init()
    node = rclpy.create_node('bench_publish')
    gaps, truth, force = (node.create_publisher(JointState, t, qos.control_stream())
                          for t in TOPICS)
    g, a = topics.gap_names(5), topics.actuator_names(5)
    cdr = (JointStateBlock(g, 5, 0, 0), JointStateBlock(g, 5, 5, 0), JointStateBlock(a, 0, 0, 5))
    x = np.random.default_rng(0).random(5)

    def message(ns, names, **fields):
        msg = JointState()
        msg.header.stamp = Time(sec=ns // 10**9, nanosec=ns % 10**9)
        msg.name = names
        for key, value in fields.items():
            setattr(msg, key, value.tolist())
        return msg

    def publish(form: str, ns: int) -> None:
        if form == 'message':
            gaps.publish(message(ns, g, position=x))
            truth.publish(message(ns, g, position=x, velocity=x))
            force.publish(message(ns, a, effort=x))
        else:
            gaps.publish(cdr[0].one(ns, position=x))
            truth.publish(cdr[1].one(ns, position=x, velocity=x))
            force.publish(cdr[2].one(ns, effort=x))

    sink = subprocess.Popen([sys.executable, __file__, '--sink'], env=os.environ.copy())
    runs = {'message': [], 'cdr_bytes': []}
    try:
        time.sleep(3.0)  # discovery
        for _ in range(args.rounds):
            for form in runs:
                c0, t0 = _cpu_s(), time.perf_counter()
                due, k = t0, 0
                while time.perf_counter() - t0 < args.seconds:
                    k += 1
                    publish(form, k * 1_000_000)
                    due += 0.001
                    delay = due - time.perf_counter()
                    if delay > 0:
                        time.sleep(delay)
                cpu, wall = _cpu_s() - c0, time.perf_counter() - t0
                runs[form].append({'samples_per_s': round(k / wall, 1),
                                   'cpu_pct': round(100 * cpu / wall, 2),
                                   'us_per_sample': round(1e6 * cpu / k, 1)})
    finally:
        sink.kill()
    out = {'load_avg_at_end': os.getloadavg(), 'topics_per_sample': len(TOPICS)}
    for form, rs in runs.items():
        out[form] = {key: float(np.median([r[key] for r in rs]))
                     for key in ('cpu_pct', 'us_per_sample')}
        out[form]['each_round'] = rs
    print(json.dumps(out, indent=1))
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
