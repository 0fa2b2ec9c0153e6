"""A short run of the real graph by `strip-line run` (plant, controllers, scenario; the
recorder started by the launcher), read back with rosbags and mcap_ros2, then analysed."""

import subprocess
from collections import Counter, defaultdict
from pathlib import Path

import numpy as np
import pytest
import yaml
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader
from strip_bag.analyze import analyze

pytestmark = [pytest.mark.ros, pytest.mark.graph, pytest.mark.slow]
BIN = Path(__file__).resolve().parents[2] / '.venv' / 'bin'
# The scheduler is left out: this test is about the recording of a session; the
# controller gains are set by the scenario itself.  The controllers also start with
# control off, so the recorder's first snapshot of their parameters reads k_ppf 0
# whether it comes before or after the scenario's t = 0 change (a race under load).
CONFIG = ('line:\n  scheduler: false\nparameters:\n'
          '  strip_ppf_controller: {k_ppf: 0.0, k_int: 0.0}\n')
SCENARIO = """name: bag_test
duration_s: 7.5
initial_tension_kgf: 600
events:
  - {at_s: 0.0, set: {controllers: {k_ppf: 0.0, k_int: 0.0}}, log: 'control off'}
  - {at_s: 3.0, set: {controllers: {k_ppf: 2000.0, k_int: 5000.0}}, log: 'control on'}
  - {at_s: 5.5, tension_kgf: 800, log: 'tension step to 800 kgf'}
"""


@pytest.mark.skipif(not (BIN / 'strip-line').exists(), reason='strip-line not installed')
def test_strip_line_session_recorded_completely(tmp_path, ros_env):
    (tmp_path / 'line.yaml').write_text(CONFIG)
    (tmp_path / 'scenario.yaml').write_text(SCENARIO)
    run = subprocess.run([str(BIN / 'strip-line'), 'run', '--config', 'line.yaml',
                          '--scenario', 'scenario.yaml', '--bag-dir', 'bags', '--quiet'],
                         cwd=tmp_path, env=ros_env, capture_output=True, text=True,
                         timeout=240)
    assert run.returncode == 0, run.stdout + run.stderr
    bags = list((tmp_path / 'bags').iterdir())
    assert len(bags) == 1
    bag = bags[0]
    assert (bag / 'metadata.yaml').is_file()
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
    assert np.all(np.diff(gaps) % 1_000_000 == 0)  # 1 ms samples
    # (the plant's simulated time may jump between two published samples; a sample it
    # published is in all three streams below, which a recorder loss would break)
    # the plant publishes truth for every sample and the controller answers every one; the
    # very first samples may go out before every subscription has matched (lockstep
    # re-sends an unanswered gap sample, not its truth)
    truth = np.unique(stamps['/strip/displacement_true'])
    assert truth[0] - gaps[0] <= 100_000_000
    # (the plant publishes the gaps of a sample before its truth: at the stop the newest
    # sample may lack its truth)
    expected = set(gaps[(gaps >= truth[0]) & (gaps < gaps[-1])]) | ({gaps[-1]} & set(truth))
    missing = expected - set(truth)
    # A gap sample is re-sent by lockstep until answered, its truth is not: a best-effort
    # sample lost in DDS shows up as a gap without truth.  None are lost on a quiet
    # machine; under heavy load from other test runs (load > 7 on 2 cores) one in
    # several thousand was seen, with nothing dropped by the recorder itself.
    assert len(missing) <= max(1, len(expected) // 2000), sorted(missing)[:10]
    # and a gap sample can be lost as a truth sample can (the newest at the stop, or one
    # in DDS under load)
    assert len(set(truth) - set(gaps)) <= max(1, len(truth) // 2000), sorted(
        set(truth) - set(gaps))[:10]
    # every sample the plant stepped was answered; the newest may be unanswered at the stop,
    # and an answer can be lost in DDS on its way to the recorder as a truth sample can
    answered = set(np.unique(stamps['/strip/force_command']))
    unanswered = set(gaps) - answered
    assert len(unanswered) <= 1 + max(1, len(gaps) // 2000), sorted(unanswered)[:10]

    with open(bag / f'{bag.name}_0.mcap', 'rb') as handle:
        reader = make_reader(handle, decoder_factories=[DecoderFactory()])
        decoded = Counter()
        recorder = []
        for _, ch, _, msg in reader.iter_decoded_messages():
            decoded[ch.topic] += 1
            if ch.topic == '/diagnostics':
                recorder += [{kv.key: kv.value for kv in st.values} for st in msg.status
                             if st.name == 'strip_bag: recorder']
        attachments = {a.name: a.data for a in reader.iter_attachments()}
    # the parameters in force: every node's at start (attachment), at the end (file)
    start = yaml.safe_load(attachments['parameters/strip_ppf_controller.yaml'])
    assert start['/strip_ppf_controller']['ros__parameters']['k_ppf'] == 0.0
    assert 'sample_period_s' in yaml.safe_load(
        attachments['parameters/strip_sim.yaml'])['/strip_sim']['ros__parameters']
    final = yaml.safe_load((bag / 'parameters.yaml').read_text())
    assert final['/strip_ppf_controller']['ros__parameters']['k_ppf'] == 2000.0
    assert final['/strip_ppf_controller']['ros__parameters']['k_int'] == 5000.0
    assert attachments['scenario.yaml'].decode() == SCENARIO
    assert decoded['/strip/gaps'] == len(stamps['/strip/gaps'])
    assert decoded['/strip/force_command'] == len(stamps['/strip/force_command'])
    assert recorder and all(r['dropped'] == '0' for r in recorder)

    text = analyze(bag, tmp_path / 'analysis', progress=False)
    lines = [x for x in text.splitlines() if x.startswith('| ') and 'phase' not in x]
    assert len(lines) == 3, text
    assert 'control off (open loop, T=600 kgf)' in lines[0]
    assert 'control on (PPF K=2000 N/m, T=600 kgf)' in lines[1]
    assert '% (vs control off' in lines[1]
    # no open-loop phase at 800 kgf: no reduction claimed for it
    assert 'tension step to 800 kgf' in lines[2] and 'T=800 kgf' in lines[2]
    assert '%' not in lines[2]
