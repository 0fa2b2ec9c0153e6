"""A small rclpy publisher of the graph's standard topics, for the bag tests and bench.

Publishes /strip/gaps, /strip/force_command, /strip/displacement_true (JointState, 1 kHz
by default, stamped with the sample time, QoS as the graph), /strip/tension (Float64,
latched) and /diagnostics (1 Hz).  Real DDS traffic: nothing is faked in the recorder.
Run as a script: python traffic.py DURATION_S [RATE_HZ]; prints a JSON line of counts.
"""

import json
import math
import sys
import time

import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from strip_ros_common import qos, topics

TENSION_N = 600 * 9.80665


def publish_traffic(node, duration_s: float, rate_hz: float = 1000.0, wait_s: float = 0.0):
    """Publishes for duration_s at rate_hz once subscribers match; returns {topic: count}."""
    gaps = node.create_publisher(JointState, topics.GAPS, qos.control_stream())
    force = node.create_publisher(JointState, topics.FORCE_COMMAND, qos.control_stream())
    truth = node.create_publisher(JointState, topics.DISPLACEMENT_TRUE, qos.control_stream())
    tension = node.create_publisher(Float64, topics.TENSION, qos.latched())
    diag = node.create_publisher(DiagnosticArray, topics.DIAGNOSTICS, qos.events())
    counts = {topics.GAPS: 0, topics.FORCE_COMMAND: 0, topics.DISPLACEMENT_TRUE: 0,
              topics.TENSION: 0, topics.DIAGNOSTICS: 0}
    tension.publish(Float64(data=TENSION_N))
    counts[topics.TENSION] += 1
    # wait (at most wait_s) until a subscriber (the recorder) matches every publisher
    deadline = time.monotonic() + wait_s
    pubs = (gaps, force, truth, tension, diag)
    while time.monotonic() < deadline:
        if all(p.get_subscription_count() > 0 for p in pubs):
            break
        time.sleep(0.01)
    # the publisher side sees the match a little before the subscriber side completes it
    settle = time.monotonic() + 0.5
    while time.monotonic() < settle:
        time.sleep(0.01)
    dt = 1.0 / rate_hz
    t0 = time.monotonic()
    k = 0
    next_diag = t0
    gap_names, act_names = topics.gap_names(), topics.actuator_names()
    while True:
        now = time.monotonic()
        if now - t0 >= duration_s:
            break
        target = t0 + k * dt
        if now < target:
            time.sleep(min(target - now, 0.002))
            continue
        t = k * dt
        z = [1e-3 * math.sin(2 * math.pi * 5.0 * t + i) for i in range(5)]
        stamp = node.get_clock().now().to_msg()
        for pub, topic, names, field, values in (
                (gaps, topics.GAPS, gap_names, 'position', [0.015 - v for v in z]),
                (truth, topics.DISPLACEMENT_TRUE, gap_names, 'position', z),
                (force, topics.FORCE_COMMAND, act_names, 'effort', [-2500.0 * v for v in z])):
            msg = JointState(name=names)
            msg.header.stamp = stamp
            msg.header.frame_id = str(k)
            setattr(msg, field, values)
            pub.publish(msg)
            counts[topic] += 1
        if now >= next_diag:
            d = DiagnosticArray(status=[DiagnosticStatus(name='traffic', message=str(k))])
            d.header.stamp = stamp
            diag.publish(d)
            counts[topics.DIAGNOSTICS] += 1
            next_diag += 1.0
        k += 1
    return counts


def main():
    duration = float(sys.argv[1])
    rate = float(sys.argv[2]) if len(sys.argv) > 2 else 1000.0
    wait = float(sys.argv[3]) if len(sys.argv) > 3 else 1.0
    rclpy.init()
    node = rclpy.create_node('bag_test_traffic')
    try:
        counts = publish_traffic(node, duration, rate, wait)
        end = time.monotonic() + 0.5  # let reliable samples go out before tearing down
        while time.monotonic() < end:
            time.sleep(0.05)
        print(json.dumps(counts), flush=True)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
