"""strip-line simulate: the in-process line written as a recording that strip-bag reads."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import yaml

BIN = Path(sys.prefix) / 'bin'


def test_joint_state_blocks_are_what_rclpy_reads_and_writes():
    from rclpy.serialization import deserialize_message, serialize_message
    from sensor_msgs.msg import JointState
    from strip_ros_common.cdr import JointStateBlock
    from strip_ros_common import topics

    names = topics.gap_names(5)
    stamps = np.array([0, 1_000_000, 3_000_000_123, 12_345_678_901], dtype=np.int64)
    rng = np.random.default_rng(0)
    pos, vel = rng.standard_normal((4, 5)), rng.standard_normal((4, 5))
    rows = JointStateBlock(names, 5, 5, 0).encode(stamps, position=pos, velocity=vel)
    eff_rows = JointStateBlock(['actuator_2', 'actuator_4'], 0, 0, 2).encode(
        stamps, effort=pos[:, :2])
    for i, ns in enumerate(stamps):
        msg = JointState(name=names, position=pos[i].tolist(), velocity=vel[i].tolist())
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(int(ns), 1_000_000_000)
        _same_but_padding(rows[i].tobytes(), serialize_message(msg))
        assert deserialize_message(rows[i].tobytes(), JointState) == msg
        msg = JointState(name=['actuator_2', 'actuator_4'], effort=pos[i, :2].tolist())
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(int(ns), 1_000_000_000)
        _same_but_padding(eff_rows[i].tobytes(), serialize_message(msg))
        assert deserialize_message(eff_rows[i].tobytes(), JointState) == msg


def test_one_joint_state_is_a_row_of_the_block_and_what_rclpy_reads():
    """The plant publishes JointStateBlock.one(...) bytes instead of message objects."""
    import pytest
    from rclpy.serialization import deserialize_message, serialize_message
    from sensor_msgs.msg import JointState
    from strip_ros_common import topics
    from strip_ros_common.cdr import JointStateBlock

    names = topics.gap_names(5)
    rng = np.random.default_rng(1)
    pos, vel = rng.standard_normal(5), rng.standard_normal(5)
    block = JointStateBlock(names, 5, 5, 0)
    for ns in (0, 999_999_999, 1_000_000_000, 12_345_678_901):
        data = block.one(ns, position=pos, velocity=vel)
        assert data == block.encode(np.array([ns]), position=pos[None], velocity=vel[None])[0] \
            .tobytes()
        msg = JointState(name=names, position=pos.tolist(), velocity=vel.tolist())
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(ns, 1_000_000_000)
        _same_but_padding(data, serialize_message(msg))
        assert deserialize_message(data, JointState) == msg
    with pytest.raises(ValueError, match='expected 5 values, got 4'):
        block.one(0, position=pos[:4], velocity=vel)


def _same_but_padding(ours: bytes, theirs: bytes) -> None:
    """rclpy leaves its alignment padding (and up to 8 bytes at the end) uninitialised: equal
    wherever ours is not a zero padding byte."""
    assert 0 <= len(theirs) - len(ours) <= 8
    diff = [i for i, (a, b) in enumerate(zip(ours, theirs)) if a != b]
    assert all(ours[i] == 0 for i in diff), diff


def test_simulate_writes_a_recording_that_analyze_reads(tmp_path):
    scenario = tmp_path / 'short.yaml'
    scenario.write_text(yaml.safe_dump({
        'name': 'short', 'duration_s': 4.0, 'initial_tension_kgf': 600,
        'events': [{'at_s': 0.0, 'log': 'control on'},
                   {'at_s': 2.0, 'set': {'scheduler': {'margin': 0.01},
                                         'controllers': {'k_int': 0.0}},
                    'log': 'control off'}]}))
    config = tmp_path / 'line.yaml'
    config.write_text(yaml.safe_dump({'line': {'channels': [1, 2, 3, 4, 5]},
                                      'parameters': {'gain_scheduler': {
                                          'precompute_step_n': 0.0, 'tuning': 'paper'}}}))
    bag = tmp_path / 'bag'
    done = subprocess.run([str(BIN / 'strip-line'), 'simulate', '--config', str(config),
                           '--scenario', str(scenario), '--out', str(bag)],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr
    assert 'x real time' in done.stdout and f'bag: {bag}' in done.stdout
    again = subprocess.run([str(BIN / 'strip-line'), 'simulate', '--scenario', str(scenario),
                            '--out', str(bag)], capture_output=True, text=True, timeout=60)
    assert again.returncode == 2 and 'exists' in again.stderr
    wide = tmp_path / 'broadband.yaml'
    wide.write_text(yaml.safe_dump({'parameters': {'gain_scheduler': {
        'tuning': 'broadband'}}}))
    broadband = subprocess.run([str(BIN / 'strip-line'), 'simulate', '--config', str(wide),
                                '--scenario', str(scenario), '--json'], capture_output=True,
                               text=True, timeout=900)  # the scheduler node's default
    assert broadband.returncode == 0, broadband.stdout + broadband.stderr
    from strip_bag.analyze import analyze
    from strip_bag.bagreader import open_bag
    from strip_bag.series import load_recording
    rec = load_recording(open_bag(bag))
    assert rec.counts['/strip/displacement_true'] == 4000
    assert rec.counts['/strip/force_command'] == 4000
    info = subprocess.run([str(BIN / 'strip-bag'), 'info', str(bag)], capture_output=True,
                          text=True, timeout=60).stdout
    gaps = next(ln for ln in info.splitlines() if '/strip/gaps' in ln)
    assert '4000 msgs' in gaps and '1000.0 Hz' in gaps, info
    assert not rec.undecodable
    assert b'duration_s: 4.0' in rec.attachments['scenario.yaml']
    assert b'/gain_scheduler' in rec.attachments['params.yaml']
    gains = [v for _, node, name, v in rec.parameters if name == 'k_ppf']
    assert gains and min(gains) < 0.02 * max(gains)  # control off: margin 0.01
    text = analyze(bag, tmp_path / 'analysis', progress=False)
    rows = [ln for ln in text.splitlines() if ln.startswith('| 1 ') or ln.startswith('| 2 ')]
    assert len(rows) == 2, text
    assert 'control on (PPF' in rows[0] and 'control off (open loop' in rows[1], text
