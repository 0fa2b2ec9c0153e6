"""A short run of the real graph (strip_sim + strip_ppf_controller) recorded by
`strip-bag record`, read back with rosbags and mcap_ros2, then analysed."""

from collections import Counter, defaultdict
from pathlib import Path

import numpy as np
import pytest
import yaml
from graph_session import run_session
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader
from strip_bag.analyze import analyze

pytestmark = [pytest.mark.ros, pytest.mark.graph, pytest.mark.slow]
BIN = Path(__file__).resolve().parents[2] / '.venv' / 'bin'


@pytest.mark.skipif(not (BIN / 'strip_sim').exists() or
                    not (BIN / 'strip_ppf_controller').exists(),
                    reason='strip_sim / strip_ppf_controller not installed')
def test_graph_session_recorded_completely(tmp_path, ros_env):
    bag, log = run_session(tmp_path, 'graph', env=ros_env, phase_s=2.5)
    assert log['recorder_rc'] == 0, log['recorder_stderr']
    stamps = defaultdict(list)
    with AnyReader([bag]) as reader:
        types = {c.topic: c.msgtype for c in reader.connections}
        for conn, _, raw in reader.messages():
            msg = reader.deserialize(raw, conn.msgtype)
            if conn.msgtype == 'sensor_msgs/msg/JointState':
                stamps[conn.topic].append(msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec)
                if conn.topic == '/strip/gaps':
                    assert list(msg.name) == [f'gap_{i}' for i in range(1, 6)]
    assert types['/strip/plant_status'] == 'diagnostic_msgs/msg/DiagnosticStatus'
    assert types['/clock'] == 'rosgraph_msgs/msg/Clock'
    gaps = np.unique(stamps['/strip/gaps'])
    assert len(gaps) > 1000
    # lockstep: one gap sample per millisecond of simulated time, none missing
    steps = np.diff(gaps)
    assert np.all(steps == 1_000_000), f'holes in the gap stream: {np.unique(steps)}'
    # the plant publishes truth for every sample and the controller answers every one; the
    # very first samples may go out before every subscription has matched (lockstep
    # re-sends an unanswered gap sample, not its truth)
    truth = np.unique(stamps['/strip/displacement_true'])
    assert truth[0] - gaps[0] <= 100_000_000
    assert set(truth) == set(gaps[gaps >= truth[0]])
    answered = set(np.unique(stamps['/strip/force_command']))
    assert len(set(gaps) - answered) <= 1  # the newest sample may be unanswered at the stop

    with open(bag / 'graph_0.mcap', 'rb') as handle:
        reader = make_reader(handle, decoder_factories=[DecoderFactory()])
        decoded = Counter(ch.topic for _, ch, _, _ in reader.iter_decoded_messages())
        attachments = {a.name: a.data for a in reader.iter_attachments()}
    # the parameters in force: every node's at start (attachment), at the end (file)
    start = yaml.safe_load(attachments['parameters/strip_ppf_controller.yaml'])
    assert start['/strip_ppf_controller']['ros__parameters']['k_ppf'] == 0.0
    assert 'sample_period_s' in yaml.safe_load(
        attachments['parameters/strip_sim.yaml'])['/strip_sim']['ros__parameters']
    final = yaml.safe_load((bag / 'parameters.yaml').read_text())
    assert final['/strip_ppf_controller']['ros__parameters']['k_ppf'] == 2600.0
    assert final['/strip_ppf_controller']['ros__parameters']['k_int'] == 10.0
    assert decoded['/strip/gaps'] == len(stamps['/strip/gaps'])
    assert decoded['/strip/force_command'] == len(stamps['/strip/force_command'])

    text = analyze(bag, tmp_path / 'analysis', progress=False)
    lines = [x for x in text.splitlines() if x.startswith('| ') and 'phase' not in x]
    assert len(lines) >= 2, text
    assert 'open loop' in lines[0] and 'PPF' in lines[1]
