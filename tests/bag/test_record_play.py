"""The recorder and the player over real DDS: full-rate recording without loss, read back
by rosbags and mcap_ros2; bounded loss under SIGKILL; playback timing."""

import os
import select
import signal
import subprocess
import sys
import time
from collections import Counter, defaultdict
from pathlib import Path

import numpy as np
import pytest
import yaml
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader
from strip_bag.recover import recover
from synthetic import T0_NS, write_bag
from traffic import publish_traffic

pytestmark = [pytest.mark.ros, pytest.mark.graph]
STRIP_BAG = [sys.executable, '-m', 'strip_bag.cli']
CONTROL_TOPICS = ('/strip/gaps', '/strip/force_command', '/strip/displacement_true')


def wait_for_line(proc, text, timeout_s):
    deadline = time.monotonic() + timeout_s
    seen = ''
    while time.monotonic() < deadline:
        ready, _, _ = select.select([proc.stdout], [], [], 0.1)
        if ready:
            line = proc.stdout.readline()
            seen += line
            if text in line:
                return
        if proc.poll() is not None:
            break
    raise AssertionError(f'no {text!r} from the process; got {seen!r}')


def start_recorder(env, out, name, *extra):
    proc = subprocess.Popen(STRIP_BAG + ['record', '--output', str(out), '--name', name,
                                         *map(str, extra)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        wait_for_line(proc, 'strip-bag: recording to', 30)
    except BaseException:
        reap(proc)
        raise
    return proc


def reap(proc, sig=signal.SIGKILL):
    if proc.poll() is None:
        proc.send_signal(sig)
    try:
        proc.wait(timeout=20)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


def gap_indices(folder):
    with AnyReader([Path(folder)]) as reader:
        conns = [c for c in reader.connections if c.topic == '/strip/gaps']
        return [int(reader.deserialize(raw, c.msgtype).header.frame_id)
                for c, _, raw in reader.messages(connections=conns)]


def test_full_rate_recording_is_complete_and_readable(tmp_path, ros_env, rclpy_context):
    import rclpy
    params = tmp_path / 'params.yaml'
    params.write_text('ppf_controller:\n  ros__parameters:\n    k_ppf: 2000.0\n')
    scenario = tmp_path / 'scenario.yaml'
    scenario.write_text('name: test\nphases:\n  - {name: open_loop, duration_s: 1.0}\n')
    rec = start_recorder(ros_env, tmp_path / 'bags', 'full', '--params-file', params,
                         '--scenario', scenario)
    try:
        node = rclpy.create_node('bag_test_publisher', context=rclpy_context)
        try:
            published = publish_traffic(node, duration_s=3.0, rate_hz=1000.0, wait_s=15.0)
            deadline = time.monotonic() + 1.5  # latched and reliable samples settle
            while time.monotonic() < deadline:
                time.sleep(0.05)
        finally:
            node.destroy_node()
        rec.send_signal(signal.SIGINT)
        _, err = rec.communicate(timeout=30)
        assert rec.returncode == 0, err
    finally:
        reap(rec)
    bag = tmp_path / 'bags' / 'full'
    assert (bag / 'metadata.yaml').is_file() and (bag / 'params.yaml').is_file()
    assert (bag / 'scenario.yaml').read_text() == scenario.read_text()

    with AnyReader([bag]) as reader:
        types = {c.topic: c.msgtype for c in reader.connections}
        counts = Counter()
        first = {}
        for conn, _, raw in reader.messages():
            msg = reader.deserialize(raw, conn.msgtype)
            counts[conn.topic] += 1
            if conn.topic == '/strip/displacement_true' and msg.header.frame_id == '10':
                first['truth'] = msg
    for topic in CONTROL_TOPICS:
        assert types[topic] == 'sensor_msgs/msg/JointState'
        assert counts[topic] == published[topic], f'{topic}: lost messages'
    assert types['/strip/tension'] == 'std_msgs/msg/Float64'
    assert counts['/strip/tension'] == 1
    assert counts['/diagnostics'] >= published['/diagnostics']
    # a value: z_i(k) = 1e-3 sin(2 pi 5 k dt + i) at k = 10
    expected = 1e-3 * np.sin(2 * np.pi * 5 * 10 * 1e-3 + np.arange(5))
    np.testing.assert_allclose(first['truth'].position, expected, rtol=1e-12)
    assert list(first['truth'].name) == [f'gap_{i + 1}' for i in range(5)]

    mcap_file = bag / 'full_0.mcap'
    with open(mcap_file, 'rb') as handle:
        reader = make_reader(handle, decoder_factories=[DecoderFactory()])
        decoded = Counter()
        recorder_status = []
        for _, channel, _, msg in reader.iter_decoded_messages():
            decoded[channel.topic] += 1
            if channel.topic == '/diagnostics':
                recorder_status += [s for s in msg.status if s.name == 'strip_bag: recorder']
        attachments = {a.name: a.data for a in reader.iter_attachments()}
    assert {t: decoded[t] for t in CONTROL_TOPICS} == {t: published[t] for t in CONTROL_TOPICS}
    assert attachments['params.yaml'] == params.read_bytes()
    assert attachments['scenario.yaml'] == scenario.read_bytes()
    assert recorder_status, 'the recorder reports itself on /diagnostics'
    values = {kv.key: kv.value for kv in recorder_status[-1].values}
    assert values['dropped'] == '0'
    meta = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert meta['message_count'] == sum(decoded.values())


def test_sigkill_loses_at_most_about_the_last_second(tmp_path, ros_env, rclpy_context):
    import rclpy
    rec = start_recorder(ros_env, tmp_path, 'killed')
    try:
        node = rclpy.create_node('bag_test_publisher', context=rclpy_context)
        try:
            published = publish_traffic(node, duration_s=3.0, rate_hz=1000.0, wait_s=15.0)
            os.kill(rec.pid, signal.SIGKILL)
        finally:
            node.destroy_node()
    finally:
        reap(rec)
    bag = tmp_path / 'killed'
    # metadata.yaml is rewritten every 2 s while recording (what a restarted recorder
    # continues from); the killed split itself has no summary, as info reports below
    if (bag / 'metadata.yaml').exists():
        import yaml
        meta = yaml.safe_load((bag / 'metadata.yaml').read_text())
        assert meta['rosbag2_bagfile_information']['relative_file_paths'] == ['killed_0.mcap']
    info = subprocess.run(STRIP_BAG + ['info', str(bag)], capture_output=True, text=True,
                          timeout=60)
    assert info.returncode == 0 and 'damaged' in info.stdout, info.stdout + info.stderr
    report = recover(bag)
    assert report.ok, report.text()
    indices = gap_indices(tmp_path / 'killed-recovered')
    n = published['/strip/gaps']
    # every sample older than 1 s before the kill is there, in order, once
    assert indices[:n - 1000] == list(range(n - 1000))
    assert len(indices) == len(set(indices))


def test_play_keeps_the_recorded_timing(tmp_path, ros_env, rclpy_context):
    import rclpy
    from rclpy.experimental import EventsExecutor
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float64
    rate_hz, duration_s, speed = 200.0, 2.0, 2.0
    write_bag(tmp_path / 'b', duration_s=duration_s, rate_hz=rate_hz)
    node = rclpy.create_node('bag_test_listener', context=rclpy_context)
    arrivals = defaultdict(list)
    qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.BEST_EFFORT)
    node.create_subscription(
        JointState, '/strip/gaps',
        lambda m: arrivals['gaps'].append((time.monotonic(), int(m.header.frame_id))), qos)
    node.create_subscription(Float64, '/strip/tension',
                             lambda m: arrivals['tension'].append(m.data), 10)
    from rosgraph_msgs.msg import Clock
    node.create_subscription(
        Clock, '/clock',
        lambda m: arrivals['clock'].append(m.clock.sec * 10**9 + m.clock.nanosec), 100)
    executor = EventsExecutor(context=rclpy_context)
    executor.add_node(node)
    player = subprocess.Popen(STRIP_BAG + ['play', str(tmp_path / 'b'), '--rate', str(speed),
                                           '--start-delay', '3', '--clock'],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                              env=ros_env)
    try:
        deadline = time.monotonic() + 30
        while player.poll() is None and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.002)
        end = time.monotonic() + 0.3
        while time.monotonic() < end:
            executor.spin_once(timeout_sec=0.01)
        assert player.returncode == 0, player.stderr.read()
    finally:
        reap(player)
        executor.shutdown()
        node.destroy_node()
    got = arrivals['gaps']
    n = int(duration_s * rate_hz)
    assert len(got) >= 0.98 * n, f'{len(got)} of {n} samples arrived'
    assert arrivals['tension'] == [5884.0]
    # --clock: the recorded time at 100 Hz of recorded time, increasing
    clock = np.array(arrivals['clock'])
    assert len(clock) >= 0.9 * duration_s * 100 and np.all(np.diff(clock) > 0)
    assert clock[0] >= T0_NS and clock[-1] <= T0_NS + int(duration_s * 1e9) + 10**7
    t = np.array([a for a, _ in got])
    k = np.array([i for _, i in got])
    assert np.all(np.diff(k) > 0), 'played in order'
    expected = (k - k[0]) / rate_hz / speed
    # timing relative to the recorded one, up to the constant transport latency
    error = (t - t[0]) - expected
    error -= np.median(error)
    slope = np.polyfit(expected, t - t[0], 1)[0]
    # Tolerance, for a shared 2-core machine under other test runs (load 5-7): the pace
    # within 2 %, half the samples within 10 ms of their time, 95 % within 40 ms.  On a
    # quiet machine the median is below 1 ms.
    assert slope == pytest.approx(1.0, abs=0.02)
    assert np.median(np.abs(error)) < 10e-3, np.median(np.abs(error))
    assert np.percentile(np.abs(error), 95) < 40e-3, np.percentile(np.abs(error), 95)
