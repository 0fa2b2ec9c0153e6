"""strip_ppf_controller node in-process: answers, faults, parameters, arrangements."""

import math
import time

import pytest
import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rclpy.experimental import EventsExecutor
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_srvs.srv import SetBool, Trigger
from strip_model.control import ChannelController, ChannelSettings
from strip_ppf_controller.node import PpfControllerNode

from strip_ros_common import qos, topics

pytestmark = pytest.mark.ros
NOMINAL = 0.015


class Harness:
    """The node under test plus a probe node that plays the plant."""

    def __init__(self, context, overrides=(), node_name='strip_ppf_controller'):
        overrides = list(overrides)
        if not any(p.name == 'max_sample_age_s' for p in overrides):
            # the tests step stamps by 1 ms per sample, slower than real time on a loaded
            # machine: only the staleness tests use the default age limit
            overrides.append(Parameter('max_sample_age_s', value=1.0))
        self.node = PpfControllerNode(node_name, context=context,
                                      parameter_overrides=overrides)
        self.probe = rclpy.create_node('probe', context=context)
        self.gaps = self.probe.create_publisher(JointState, topics.GAPS, qos.control_stream())
        self.clock_pub = self.probe.create_publisher(Clock, topics.CLOCK, 10)
        self.commands, self.diagnostics = [], []
        self.probe.create_subscription(JointState, topics.FORCE_COMMAND, self.commands.append,
                                       qos.control_stream())
        self.probe.create_subscription(DiagnosticArray, topics.DIAGNOSTICS,
                                       self.diagnostics.append, qos.events())
        self.executor = EventsExecutor(context=context)
        self.executor.add_node(self.node)
        self.executor.add_node(self.probe)
        self.spin_until(lambda: self.gaps.get_subscription_count() > 0
                        and self.node._command_pub.get_subscription_count() > 0)

    def spin_until(self, predicate, timeout=5.0):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if predicate():
                return True
            self.executor.spin_once(timeout_sec=0.01)
        return predicate()

    def now(self):
        return self.node.get_clock().now()

    def send(self, gaps, stamp=None, names=None):
        """Publish one gap sample and wait for the command answering it."""
        msg = JointState()
        msg.header.stamp = (stamp or self.now()).to_msg()
        msg.name = names or topics.gap_names()
        msg.position = [float(g) for g in gaps]
        key = (msg.header.stamp.sec, msg.header.stamp.nanosec)
        for _ in range(3):  # best effort: resend if the sample was lost
            self.gaps.publish(msg)
            if self.spin_until(lambda: any(
                    (c.header.stamp.sec, c.header.stamp.nanosec) == key
                    for c in self.commands[-5:]), timeout=1.0):
                break
        answers = [c for c in self.commands
                   if (c.header.stamp.sec, c.header.stamp.nanosec) == key]
        assert answers, 'no force command answered the gap sample'
        return answers[-1]

    def call(self, srv_type, name, request=None):
        """Call the node's ~/name service and return the response."""
        cli = self.probe.create_client(srv_type, f'/{self.node.get_name()}/{name}')
        assert self.spin_until(cli.service_is_ready), f'no service {name}'
        future = cli.call_async(request if request is not None else srv_type.Request())
        assert self.spin_until(future.done), f'no answer from {name}'
        return future.result()

    def statuses(self):
        return [s for arr in self.diagnostics for s in arr.status]

    def close(self):
        self.executor.shutdown()
        self.node.destroy_node()
        self.probe.destroy_node()


@pytest.fixture
def harness(rclpy_context):
    made = []

    def make(**kwargs):
        h = Harness(rclpy_context, **kwargs)
        made.append(h)
        return h
    yield make
    for h in made:
        h.close()


def values(status):
    return {kv.key: kv.value for kv in status.values}


def test_answers_each_sample_with_its_stamp_like_the_core(harness):
    h = harness()
    reference = [ChannelController(ChannelSettings(restart_interval_s=0.01)) for _ in range(5)]
    start = h.now()
    for k in range(30):
        w = [0.001 * (i + 1) * math.sin(0.3 * k) for i in range(5)]
        stamp = start + rclpy.duration.Duration(nanoseconds=k * 1_000_000)
        cmd = h.send([NOMINAL - wi for wi in w], stamp=stamp)
        assert list(cmd.name) == topics.actuator_names()
        expected = [c.step(wi, 1e-3) for c, wi in zip(reference, w)]
        assert cmd.effort.tolist() == pytest.approx(expected, rel=1e-12, abs=1e-12)
        assert (cmd.header.stamp.sec, cmd.header.stamp.nanosec) == \
            (stamp.to_msg().sec, stamp.to_msg().nanosec)


def test_bad_and_missing_gaps_give_zero_for_that_channel_only(harness):
    h = harness()
    good = [NOMINAL - 0.002] * 5
    h.send(good)
    cmd = h.send([NOMINAL - 0.002, math.nan, 0.5, NOMINAL - 0.002, NOMINAL - 0.002])
    assert cmd.effort[1] == 0.0 and cmd.effort[2] == 0.0
    assert cmd.effort[0] != 0.0 and all(math.isfinite(f) for f in cmd.effort)
    cmd = h.send([NOMINAL - 0.002] * 4, names=topics.gap_names()[:4])  # gap_5 missing
    assert cmd.effort[4] == 0.0 and cmd.effort[3] != 0.0
    h.node._publish_diagnostics()
    assert h.spin_until(lambda: any(s.hardware_id == 'actuator_2' and s.level ==
                                    DiagnosticStatus.WARN for s in h.statuses()))
    status = [s for s in h.statuses() if s.hardware_id == 'actuator_2'][-1]
    assert values(status)['bad_samples'] == '1' and 'rejected gap' in status.message


def test_stale_sample_never_reaches_the_output(harness):
    h = harness(overrides=[Parameter('max_sample_age_s', value=0.02)])
    h.send([NOMINAL - 0.002] * 5)
    old = h.now() - rclpy.duration.Duration(seconds=1.0)
    h.node.supervisor.last_stamp_ns = None  # not a time jump: a late sample from the past
    cmd = h.send([NOMINAL - 0.002] * 5, stamp=old)
    assert cmd.effort.tolist() == [0.0] * 5
    assert all(ch.counts['stale_samples'] == 1 for ch in h.node.channels)


def test_time_jump_back_resets_the_states(harness):
    h = harness()
    start = h.now()
    first = h.send([NOMINAL - 0.003] * 5, stamp=start)
    for k in range(1, 20):
        h.send([NOMINAL - 0.003] * 5, stamp=start + rclpy.duration.Duration(
            nanoseconds=k * 1_000_000))
    again = h.send([NOMINAL - 0.003] * 5, stamp=start - rclpy.duration.Duration(
        nanoseconds=1_000_000))
    assert again.effort.tolist() == pytest.approx(first.effort.tolist(), abs=1e-12)
    assert all(ch.counts['time_resets'] == 1 for ch in h.node.channels)


def test_parameters_validated_and_changed_without_bump(harness):
    h = harness()
    node = h.node
    for bad in (Parameter('k_ppf', value=-1.0), Parameter('filter_frequency_hz', value=600.0),
                Parameter('flatness_reference_m', value=[0.0, 0.0, 0.02, 0.0, 0.0]),
                Parameter('flatness_reference_m', value=[0.0, 0.0]),
                Parameter('gap_valid_max_m', value=0.01)):
        result = node.set_parameters([bad])[0]
        assert not result.successful and result.reason
    assert node.get_parameter('k_ppf').value == 2000.0
    read_only = node.set_parameters([Parameter('channels', value=[1])])[0]
    assert not read_only.successful
    start = h.now()
    forces = []
    for k in range(400):
        w = 0.002 + 0.001 * math.sin(2 * math.pi * 5 * k * 1e-3)
        if k == 300:
            assert node.set_parameters([Parameter('k_ppf', value=500.0)])[0].successful
        cmd = h.send([NOMINAL - w] * 5, stamp=start + rclpy.duration.Duration(
            nanoseconds=k * 1_000_000))
        forces.append(cmd.effort[0])
    steps = [abs(b - a) for a, b in zip(forces, forces[1:])]
    assert max(steps[295:305]) < 0.3  # N per sample; a plain switch would step ~3 N
    assert all(ch.controller.settings.k_ppf == 500.0 for ch in node.channels)
    ok = node.set_parameters([Parameter('flatness_reference_m',
                                        value=[0.0, 0.001, 0.0, 0.0, -0.001])])[0]
    assert ok.successful
    assert node.channels[1].controller.settings.w_ref_m == 0.001
    assert node.channels[4].controller.settings.w_ref_m == -0.001


def test_dead_input_zeroes_output_reports_and_recovers(harness):
    h = harness(overrides=[Parameter('input_timeout_s', value=0.1)])
    for _ in range(5):
        cmd = h.send([NOMINAL - 0.003] * 5)
    assert cmd.effort[0] != 0.0
    n_before = len(h.commands)
    assert h.spin_until(lambda: any(s.level == DiagnosticStatus.ERROR
                                    for s in h.statuses()), timeout=3.0)
    error = [s for s in h.statuses() if s.level == DiagnosticStatus.ERROR][-1]
    assert 'output zero' in error.message
    zero = [c for c in h.commands[n_before:] if len(c.effort)]
    assert zero and all(f == 0.0 for f in zero[-1].effort)
    assert all(ch.controller.force_n == 0.0 for ch in h.node.channels)
    h.diagnostics.clear()
    # good data again: the fault is latched, output zero until the operator's reset
    cmd = h.send([NOMINAL - 0.003] * 5)
    assert list(cmd.effort) == [0.0] * 5
    answer = h.call(Trigger, 'reset_faults')
    assert answer.success and 'controlling from zero states' in answer.message, answer.message
    cmd = h.send([NOMINAL - 0.003] * 5)
    assert cmd.effort[0] != 0.0 and abs(cmd.effort[0]) < 1.0  # from zero states, no kick
    assert h.spin_until(lambda: h.statuses() and all(
        s.level != DiagnosticStatus.ERROR for s in h.statuses()[-5:]), timeout=2.0)


def test_operator_commands_switch_control_bumplessly_refuse_and_are_recorded(harness):
    h = harness(overrides=[Parameter('k_int', value=0.0)])
    records = []
    h.probe.create_subscription(DiagnosticStatus, topics.OPERATOR_COMMANDS, records.append,
                                qos.events())
    start = h.now()
    stamps = iter(start + rclpy.duration.Duration(nanoseconds=k * 1_000_000)
                  for k in range(1, 1000))  # samples 1 ms apart
    for _ in range(20):
        on = h.send([NOMINAL - 0.003] * 5, stamp=next(stamps))
    assert on.effort[0] != 0.0
    answer = h.call(SetBool, 'set_vibration_control', SetBool.Request(data=False))
    assert answer.success and 'vibration control off' in answer.message
    forces = [h.send([NOMINAL - 0.003] * 5, stamp=next(stamps)).effort[0] for _ in range(60)]
    assert forces[0] != 0.0 and forces[50] == forces[-1] == 0.0  # ramped out in 50 ms
    assert h.spin_until(lambda: any(s.values and dict((kv.key, kv.value) for kv in s.values)
                                    .get('vibration_control') == 'false'
                                    for s in h.statuses()))
    # a refused command: channel 2's sensor fails until the timeout, enabling is refused
    for _ in range(5):
        h.send([NOMINAL - 0.003, math.nan, NOMINAL - 0.003, NOMINAL - 0.003, NOMINAL - 0.003],
               stamp=next(stamps))
    node = h.node
    node.supervisor.channels[1].last_good_wall -= 10.0
    node._check_inputs()
    refused = h.call(SetBool, 'set_vibration_control', SetBool.Request(data=True))
    assert not refused.success and 'channel 2: sensor faulted' in refused.message
    assert not any(ch.controller.vibration_on for ch in node.channels)  # nothing changed
    assert h.spin_until(lambda: len(records) >= 2)
    done, no = records[0], records[-1]
    assert done.level == DiagnosticStatus.OK and no.level == DiagnosticStatus.WARN
    keys = {kv.key: kv.value for kv in no.values}
    assert keys['command'] == 'set_vibration_control(true)' and keys['success'] == 'false'
    assert no.name == 'strip_ppf_controller: command' and 'refused' in no.message


def test_single_channel_arrangement(harness):
    h = harness(overrides=[Parameter('channel', value=3)], node_name='strip_ppf_controller_3')
    cmd = h.send([NOMINAL - 0.001, NOMINAL - 0.002, NOMINAL - 0.004, NOMINAL, NOMINAL])
    assert list(cmd.name) == ['actuator_3']
    expected = ChannelController().step(0.004, 1e-3)
    assert cmd.effort[0] == pytest.approx(expected)


def test_use_sim_time_follows_clock(harness):
    h = harness(overrides=[Parameter('use_sim_time', value=True),
                           Parameter('max_sample_age_s', value=0.02)])
    sim = rclpy.time.Time(seconds=42.0)
    msg = Clock()
    msg.clock = sim.to_msg()
    h.clock_pub.publish(msg)
    assert h.spin_until(lambda: h.node.get_clock().now().nanoseconds == sim.nanoseconds)
    cmd = h.send([NOMINAL - 0.002] * 5, stamp=sim)
    assert cmd.effort[0] != 0.0  # a sample at sim time is fresh, not stale
    cmd = h.send([NOMINAL - 0.002] * 5, stamp=sim + rclpy.duration.Duration(seconds=5.0))
    assert cmd.effort.tolist() == [0.0] * 5  # far ahead of the simulated clock: stale


def test_bad_configuration_is_refused(rclpy_context):
    for overrides in ([Parameter('channels', value=[1, 1])],
                      [Parameter('channels', value=[0, 2])],
                      [Parameter('flatness_reference_m', value=[0.1] * 5)]):
        with pytest.raises(ValueError):
            PpfControllerNode(context=rclpy_context, parameter_overrides=overrides)


def test_main_runs_and_exits_cleanly_on_bad_config(ros_env):
    import subprocess
    import sys
    proc = subprocess.run([sys.executable, '-m', 'strip_ppf_controller.node', '--ros-args',
                           '-p', 'channels:=[1,9]'], env=ros_env, capture_output=True,
                          text=True, timeout=30)
    assert proc.returncode == 2
    assert 'channels must be distinct' in proc.stderr and 'Traceback' not in proc.stderr


def test_sim_time_pause_keeps_states(harness):
    """Lockstep: a wall-clock stall of the plant faults the channel but keeps its states."""
    h = harness(overrides=[Parameter('use_sim_time', value=True),
                           Parameter('input_timeout_s', value=0.05)])
    start = rclpy.time.Time(seconds=10.0)
    msg = Clock()
    msg.clock = start.to_msg()
    h.clock_pub.publish(msg)
    assert h.spin_until(lambda: h.node.get_clock().now().nanoseconds == start.nanoseconds)
    reference = ChannelController()
    step = rclpy.duration.Duration(nanoseconds=1_000_000)
    stamp = start
    for _ in range(20):
        expected = reference.step(0.002, 1e-3)
        cmd = h.send([NOMINAL - 0.002] * 5, stamp=stamp)
        assert cmd.effort[0] == pytest.approx(expected)
        stamp = stamp + step
    h.diagnostics.clear()
    assert h.spin_until(lambda: any(s.level == DiagnosticStatus.ERROR for s in h.statuses()),
                        timeout=3.0)  # the stall is reported ...
    expected = reference.step(0.002, 1e-3)
    cmd = h.send([NOMINAL - 0.002] * 5, stamp=stamp)
    assert cmd.effort[0] == pytest.approx(expected)  # ... and control resumes, no reset


def test_line_speed_sets_the_tone_and_bad_readings_are_rejected(harness):
    """/strip/line_speed (validated like the tension): a good reading gives every channel
    its roll tone f = v / (pi D); a bad one is refused, WARN, the last valid one kept; the
    tone parameters and the scheduler's path tables reach every channel's rejector."""
    from std_msgs.msg import Float64
    h = harness(overrides=[Parameter('diagnostics_period_s', value=0.05),
                           Parameter('input_timeout_s', value=10.0)])
    h.send([NOMINAL] * 5)
    pub = h.probe.create_publisher(Float64, topics.LINE_SPEED, qos.latched())
    pub.publish(Float64(data=2.0))
    assert h.spin_until(lambda: all(abs(ch.controller.tone.frequency_hz - 5.0) < 1e-9
                                    for ch in h.node.channels))
    for bad in (math.nan, -1.0, 50.0):
        h.node.line_speed.problem = ''
        pub.publish(Float64(data=bad))
        assert h.spin_until(lambda: 'line speed rejected' in h.node.line_speed.problem)
        assert all(abs(ch.controller.tone.frequency_hz - 5.0) < 1e-9 for ch in h.node.channels)

    def warned():  # samples keep coming (a loaded machine would fault a silent input)
        h.send([NOMINAL] * 5)
        return any(s.level == DiagnosticStatus.WARN and 'line speed rejected' in s.message
                   and values(s)['tone_frequency_hz'] == '5.0' for s in h.statuses()[-10:])
    assert h.spin_until(warned, timeout=30.0), [(s.level, s.message)
                                                for s in h.statuses()[-5:]]
    res = h.node.set_parameters([Parameter('tone.rate_per_s', value=0.0)])
    assert not res[0].successful and 'tone.rate_per_s' in res[0].reason
    freqs = [4.0, 6.0]
    gains = [1e-4 * n for n in range(1, 6) for _ in freqs]
    phases = [-0.5] * 10
    res = h.node.set_parameters_atomically([
        Parameter('tone.path_freqs_hz', value=[4.0, 5.0, 6.0]),
        Parameter('tone.path_gain_m_per_n', value=gains),
        Parameter('tone.path_phase_rad', value=phases)])
    assert not res.successful and '5 x len' in res.reason, res.reason
    res = h.node.set_parameters_atomically([
        Parameter('tone.rate_per_s', value=1.0), Parameter('tone.path_freqs_hz', value=freqs),
        Parameter('tone.path_gain_m_per_n', value=gains),
        Parameter('tone.path_phase_rad', value=phases)])
    assert res.successful, res.reason
    for ch in h.node.channels:
        s = ch.controller.tone.settings
        assert s.rate_per_s == 1.0 and s.path_freqs_hz == (4.0, 6.0)
        assert s.path_gain_m_per_n == pytest.approx((1e-4 * ch.number,) * 2)
    res = h.node.set_parameters([Parameter('line_speed_max_m_s', value=1.0)])
    assert res[0].successful
    assert all(ch.controller.tone.frequency_hz == 0.0 for ch in h.node.channels)
