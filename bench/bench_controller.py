"""Per-step cost of the five-channel PPF + flatness controller [us], median of runs.

Two figures: the ROS-free core (five ChannelController.step calls, what the node does
per gap sample) and the node's whole gap callback (conversion, validation, five steps,
building the JointState answer; the publish is stubbed so DDS costs are not counted).
Prints JSON; never fails on speed.

    .venv/bin/python bench/bench_controller.py [--steps 20000] [--runs 5]
"""

import argparse
import json
import os
import platform
import statistics
import time

import numpy as np
from strip_model.control import ChannelController, ChannelSettings


def bench_core(steps: int) -> float:
    chans = [ChannelController(ChannelSettings()) for _ in range(5)]
    w = 1e-3 * np.sin(np.arange(steps) * 0.03)
    start = time.perf_counter()
    for k in range(steps):
        wk = float(w[k])
        for c in chans:
            c.step(wk, 1e-3)
    return (time.perf_counter() - start) / steps * 1e6


def bench_node_callback(steps: int) -> float:
    import rclpy
    from rclpy.time import Time
    from sensor_msgs.msg import JointState
    from strip_ppf_controller.node import PpfControllerNode

    context = rclpy.Context()
    rclpy.init(context=context, domain_id=int(os.environ.get('ROS_DOMAIN_ID', '99')))
    try:
        node = PpfControllerNode(context=context)
        node._command_pub.publish = lambda msg: None  # count the callback, not DDS
        base = node.get_clock().now().nanoseconds
        msgs = []
        for k in range(steps):
            m = JointState()
            m.header.stamp = Time(nanoseconds=base + k * 1_000_000).to_msg()
            m.name = [f'gap_{i + 1}' for i in range(5)]
            m.position = [0.015 - 1e-3 * np.sin(k * 0.03)] * 5
            msgs.append(m)
        node._values['max_sample_age_s'] = 1e6  # replaying stamps faster than real time
        start = time.perf_counter()
        for m in msgs:
            node._on_gaps(m)
        elapsed = time.perf_counter() - start
        node.destroy_node()
        return elapsed / steps * 1e6
    finally:
        rclpy.try_shutdown(context=context)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--steps', type=int, default=20000)
    parser.add_argument('--runs', type=int, default=5)
    args = parser.parse_args()
    core = [bench_core(args.steps) for _ in range(args.runs)]
    node = [bench_node_callback(args.steps) for _ in range(args.runs)]
    print(json.dumps({
        'benchmark': 'five-channel PPF + flatness controller, per gap sample',
        'core_step_us_median': round(statistics.median(core), 2),
        'core_step_us_runs': [round(v, 2) for v in core],
        'node_callback_us_median': round(statistics.median(node), 2),
        'node_callback_us_runs': [round(v, 2) for v in node],
        'steps_per_run': args.steps,
        'machine': {'node': platform.node(), 'cpu_count': os.cpu_count(),
                    'python': platform.python_version(), 'platform': platform.platform(),
                    'load_avg_1min': os.getloadavg()[0]},
    }, indent=2))


if __name__ == '__main__':
    main()
