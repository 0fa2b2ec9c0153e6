"""gain_scheduler node in-process with a real controller node: schedule, guard, faults."""

import functools
import json
import math
import time

import numpy as np
import pytest
import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from gain_scheduler.node import GainSchedulerNode
from rclpy.experimental import EventsExecutor
from rclpy.parameter import Parameter
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64, Float64MultiArray
from std_srvs.srv import Trigger
from strip_model.fem import build_fe_model
from strip_model.params import StripParameters, kgf_to_n
from strip_model.stability import dc_gain, k_crit
from strip_ppf_controller.node import PpfControllerNode

from strip_ros_common import qos, topics

pytestmark = pytest.mark.ros
T600, T800 = kgf_to_n(600), kgf_to_n(800)
# the tension cross-check needs the strip's resonance in /strip/gaps: off where a test is
# about the schedule's other rules (its own tests: tests/core/test_tension_check.py and
# the graph, tests/graph/test_tension_graph.py)
NO_CHECK = Parameter('tension_check.enabled', value=False)
FAST = [Parameter('rise_hold_s', value=0.0), Parameter('rise_rate_n_per_m_s', value=1e5),
        Parameter('precompute_step_n', value=0.0), NO_CHECK]


@functools.lru_cache(maxsize=None)
def _k_crit_grid(tension, params):
    grid = math.floor(tension / 10.0 + 1e-9) * 10.0
    return k_crit(build_fe_model(params), grid)


def expected_gain(tension, params=StripParameters(), margin=0.8, k_neg=0.0):
    """What the scheduler must set (cached: predicates call it while spinning)."""
    return margin * (_k_crit_grid(float(tension), params) - k_neg)


class Line:
    """Scheduler + controller under test and a probe playing tension meter and plant."""

    def __init__(self, context, overrides=()):
        overrides = list(overrides)
        if not any(p.name == 'tuning' for p in overrides):
            # these tests check the gain law margin (K_crit - k_neg): the paper's schedule
            overrides.append(Parameter('tuning', value='paper'))
        self.controller = PpfControllerNode(context=context)
        self.scheduler = GainSchedulerNode(context=context, parameter_overrides=list(overrides))
        self.probe = rclpy.create_node('probe', context=context)
        self.tension = self.probe.create_publisher(Float64, topics.TENSION, qos.latched())
        self.coil = self.probe.create_publisher(Float64MultiArray, topics.COIL, qos.latched())
        self.gaps = self.probe.create_publisher(JointState, topics.GAPS, qos.control_stream())
        self.schedules, self.diagnostics = [], []
        self.probe.create_subscription(DiagnosticStatus, topics.SCHEDULE, self.schedules.append,
                                       qos.latched())
        self.probe.create_subscription(DiagnosticArray, topics.DIAGNOSTICS,
                                       self.diagnostics.append, qos.events())
        self.reset_client = self.probe.create_client(Trigger, '/gain_scheduler/reset_guard')
        self.executor = EventsExecutor(context=context)
        for node in (self.controller, self.scheduler, self.probe):
            self.executor.add_node(node)

    def spin_until(self, predicate, timeout=20.0):  # generous: shared, loaded machines
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if predicate():
                return True
            self.executor.spin_once(timeout_sec=0.01)
        return predicate()

    def k_ppf(self):
        return self.controller.get_parameter('k_ppf').value

    def state(self):
        """What the scheduler believes, for assertion messages."""
        d = self.scheduler.schedule.decision()
        links = [(k.name, k.acked, k.pending is not None, k.last_error)
                 for k in self.scheduler.core.links]
        return (f'k_ppf={self.k_ppf()} tension={d.tension_n} used={d.tension_used_n} '
                f'target={d.k_target} applied={d.k_applied} event={d.event!r} '
                f'jobs={len(self.scheduler.core.work.jobs)} ticks={self.scheduler.core.ticks} '
                f'links={links} '
                f'graph={self.probe.get_node_names_and_namespaces()}')

    def send_tension(self, value):
        self.tension.publish(Float64(data=float(value)))

    def latest(self):
        return {kv.key: kv.value for kv in self.schedules[-1].values} if self.schedules else {}

    def close(self):
        self.executor.shutdown()
        for node in (self.controller, self.scheduler, self.probe):
            node.destroy_node()


@pytest.fixture
def line(rclpy_context):
    made = []

    def make(overrides=()):
        made.append(Line(rclpy_context, overrides))
        return made[-1]
    yield make
    for item in made:
        item.close()


def test_initial_gain_then_rise_and_fall(line):
    ln = line(FAST)
    initial = expected_gain(kgf_to_n(600))
    assert ln.spin_until(lambda: ln.k_ppf() == pytest.approx(initial, rel=1e-9))
    assert ln.spin_until(lambda: ln.latest().get('k_applied') is not None)
    ln.send_tension(T800)
    high = expected_gain(T800)
    assert ln.spin_until(lambda: ln.k_ppf() == pytest.approx(high, rel=1e-9))
    record = ln.latest()
    assert ln.spin_until(lambda: float(ln.latest()['k_applied']) == pytest.approx(high))
    record = ln.latest()
    assert float(record['k_crit']) == pytest.approx(high / 0.8)
    assert float(record['tension_n']) == pytest.approx(T800)
    g = np.array(json.loads(record['g_m_per_n']))
    # the published g is the FE model's at the grid tension used (eq. 48), entry by entry
    expected_g = dc_gain(build_fe_model(StripParameters()), float(record['tension_used_n']))
    assert g.shape == (5, 5)
    np.testing.assert_allclose(g, expected_g, rtol=1e-6, atol=1e-12)
    ln.send_tension(T600 + 20.0)
    low = expected_gain(T600 + 20.0)
    assert ln.spin_until(lambda: ln.k_ppf() <= low + 1e-6)
    # the gain may first fall to a cached (lower, conservative) grid limit; the limit
    # computed for the tension itself always follows, and a fall never rises at once
    fall = f'tension fall to {T600 + 20.0:.1f} N'
    assert ln.spin_until(lambda: ln.scheduler.schedule.event == fall), \
        ln.scheduler.schedule.event
    assert ln.k_ppf() <= low + 1e-6
    assert ln.scheduler.schedule.k_target == pytest.approx(low, rel=1e-9)


def test_rise_is_rate_limited(line):
    ln = line([Parameter('rise_hold_s', value=0.0),
               Parameter('rise_rate_n_per_m_s', value=500.0),
               Parameter('precompute_step_n', value=0.0), NO_CHECK])
    initial = expected_gain(T600)
    assert ln.spin_until(lambda: ln.k_ppf() == pytest.approx(initial, rel=1e-9))
    ln.send_tension(T800)
    t0 = time.monotonic()
    assert ln.spin_until(lambda: ln.k_ppf() > initial + 50.0)
    elapsed = time.monotonic() - t0  # wall time >= simulated ramp time (no sim clock here)
    assert ln.k_ppf() <= initial + 500.0 * elapsed + 1.0  # never faster than the rate
    assert ln.k_ppf() < expected_gain(T800)  # still ramping, not jumped to the target


def test_a_tension_published_once_completes_the_rise(line):
    """One publication (a PLC, an OPC UA write), the shipped 1 s hold: the rise comes on
    the node's clock, without another reading."""
    ln = line([Parameter('rise_rate_n_per_m_s', value=1e5),
               Parameter('precompute_step_n', value=0.0), NO_CHECK])
    initial = expected_gain(T600)
    assert ln.spin_until(lambda: ln.k_ppf() == pytest.approx(initial, rel=1e-9))
    ln.send_tension(T800)
    t0 = time.monotonic()
    assert ln.spin_until(lambda: ln.k_ppf() == pytest.approx(expected_gain(T800), rel=1e-9)), \
        ln.state()
    assert time.monotonic() - t0 >= 0.9  # not before the hold
    assert ln.probe.count_publishers(topics.TENSION) == 1


def test_the_cross_check_holds_rises_until_it_has_seen_the_strip(line):
    """Shipped settings (check on), no gap data: the rise waits, the schedule says why;
    switching the check off releases it; its parameters are validated."""
    ln = line([Parameter('rise_hold_s', value=0.2), Parameter('precompute_step_n', value=0.0),
               Parameter('rise_rate_n_per_m_s', value=1e5)])
    initial = expected_gain(T600)
    # generous: the check's model is built in a thread of this process at start
    assert ln.spin_until(lambda: ln.k_ppf() == pytest.approx(initial, rel=1e-9), timeout=60.0)
    ln.send_tension(T800)
    ln.spin_until(lambda: False, timeout=1.5)
    assert ln.k_ppf() == pytest.approx(initial, rel=1e-9)
    assert ln.spin_until(lambda: ln.latest().get('tension_check') == 'pending')
    for bad in (Parameter('tension_check.tolerance', value=0.0),
                Parameter('tension_check.min_prominence', value=0.5),
                Parameter('tension_check.window_s', value=8.0)):
        assert not ln.scheduler.set_parameters([bad])[0].successful, bad.name
    assert ln.scheduler.set_parameters([NO_CHECK])[0].successful
    assert ln.spin_until(lambda: ln.k_ppf() == pytest.approx(expected_gain(T800), rel=1e-9)), \
        ln.state()
    assert ln.spin_until(lambda: ln.latest().get('tension_check') == 'off')


def test_invalid_tension_rejected_and_gain_kept(line):
    ln = line(FAST)
    ln.send_tension(T800)
    high = expected_gain(T800)
    assert ln.spin_until(lambda: ln.k_ppf() == pytest.approx(high, rel=1e-9)), ln.state()
    for bad in (math.nan, -5.0, 1e7):
        ln.send_tension(bad)
    assert ln.spin_until(lambda: ln.scheduler.core.rejected_tensions >= 3)
    assert ln.k_ppf() == pytest.approx(high, rel=1e-9)
    ln.scheduler._publish_diagnostics()
    assert ln.spin_until(lambda: any(s.level == DiagnosticStatus.WARN and 'rejected' in s.message
                                     for a in ln.diagnostics for s in a.status))


def test_coil_change_rebuilds_the_model(line):
    ln = line(FAST)
    ln.send_tension(T800)
    assert ln.spin_until(lambda: ln.k_ppf() == pytest.approx(expected_gain(T800), rel=1e-9)), \
        ln.state()
    thin = StripParameters(width_m=1.1, thickness_m=0.6e-3)
    expected = expected_gain(T800, thin)
    ln.coil.publish(Float64MultiArray(data=[1.1, 0.6e-3]))
    assert ln.spin_until(lambda: ln.k_ppf() == pytest.approx(expected, rel=1e-9), timeout=10.0)
    assert ln.spin_until(lambda: float(ln.latest()['width_m']) == 1.1)
    ln.coil.publish(Float64MultiArray(data=[0.8, 0.6e-3]))  # magnets would be off the strip
    assert ln.spin_until(lambda: 'coil' in ln.scheduler.core.problems)
    assert ln.k_ppf() == pytest.approx(expected, rel=1e-9)


def test_parameters_validated_and_negative_stiffness(line):
    ln = line(FAST)
    node = ln.scheduler
    for bad in (Parameter('margin', value=1.5), Parameter('actuator_model', value='magic'),
                Parameter('tension_max_n', value=100.0)):
        assert not node.set_parameters([bad])[0].successful
    assert node.set_parameters([Parameter('actuator_model', value='electromagnet')])[0] \
        .successful
    k_neg = node.schedule.settings.magnet_negative_stiffness_n_per_m
    assert k_neg == pytest.approx(563.0, rel=0.01)  # section 5.1 magnets
    expected = expected_gain(T600, k_neg=k_neg)
    assert ln.spin_until(lambda: ln.k_ppf() == pytest.approx(expected, rel=1e-9))


def _growing_gaps(ln, seconds, rate, start_s=0.0):
    """Publish gap samples: an exponential drift (rate [1/s]) plus 1 mm of 8 Hz, channel 2."""
    base = ln.controller.get_clock().now().nanoseconds
    ln.gaps_start_s = base * 1e-9
    n = int(seconds * 1000)
    for k in range(n):
        t = start_s + k * 1e-3
        msg = JointState()
        msg.header.stamp = rclpy.time.Time(nanoseconds=base + k * 1_000_000).to_msg()
        msg.name = topics.gap_names()
        w = 3e-4 * math.exp(rate * t) + 1e-3 * math.sin(2 * math.pi * 8 * t)
        msg.position = [0.015, 0.015 - w, 0.015, 0.015, 0.015]
        ln.gaps.publish(msg)
        for _ in range(4):  # deliver to both subscribers (best effort, keep last 2)
            ln.executor.spin_once(timeout_sec=0.0)
        if ln.scheduler.guarded.tripped:
            return t
    return None


def test_guard_trips_cuts_gain_latches_and_resets(line):
    ln = line(FAST)
    initial = expected_gain(T600)
    assert ln.spin_until(lambda: ln.k_ppf() == pytest.approx(initial, rel=1e-9))
    assert ln.spin_until(lambda: ln.gaps.get_subscription_count() >= 2)
    _growing_gaps(ln, 2.5, rate=2.0)
    assert ln.spin_until(lambda: ln.scheduler.guarded.tripped, timeout=2.0)
    trip = ln.scheduler.guarded.guard.trip
    # by the growth test (four 0.2 s windows of growth at least), before the drift
    # 3e-4 exp(2 t) m reaches the 6 mm excursion limit (t = 1.5 s)
    assert 'grew' in trip.reason and trip.channel == 2, trip.reason
    assert 0.8 <= trip.time_s - ln.gaps_start_s < 1.5, trip
    assert ln.spin_until(lambda: ln.k_ppf() == pytest.approx(0.25 * initial, rel=1e-6))
    assert ln.spin_until(lambda: ln.latest().get('guard_tripped') == 'True')
    assert 'channel 2' in ln.latest()['guard_reason']
    assert ln.spin_until(lambda: any(s.level == DiagnosticStatus.ERROR for a in ln.diagnostics
                                     for s in a.status if s.name == 'gain_scheduler'))
    ln.send_tension(T800)  # the cap holds whatever the tension does
    ln.spin_until(lambda: False, timeout=0.5)
    assert ln.k_ppf() == pytest.approx(0.25 * initial, rel=1e-6)
    assert ln.reset_client.wait_for_service(timeout_sec=0.0) or \
        ln.spin_until(lambda: ln.reset_client.service_is_ready())
    future = ln.reset_client.call_async(Trigger.Request())
    assert ln.spin_until(future.done)
    assert future.result().success and 'guard reset (was: ' in future.result().message
    assert ln.spin_until(lambda: ln.k_ppf() == pytest.approx(expected_gain(T800), rel=1e-9))


def test_guard_quiet_on_steady_vibration(line):
    ln = line(FAST)
    assert ln.spin_until(lambda: ln.gaps.get_subscription_count() >= 2)
    assert _growing_gaps(ln, 1.5, rate=0.0) is None
    ln.spin_until(lambda: False, timeout=0.2)
    assert not ln.scheduler.guarded.tripped
    assert ln.scheduler.core.guard_samples > 750  # most of the 1500 samples were seen


def test_bad_configuration_exits_with_one_line(ros_env):
    import subprocess
    import sys
    proc = subprocess.run([sys.executable, '-m', 'gain_scheduler.node', '--ros-args', '-p',
                           'margin:=3.0'], env=ros_env, capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 2
    assert 'margin' in proc.stderr and 'Traceback' not in proc.stderr


def test_model_calibration_file_sets_the_measured_limit(line, tmp_path):
    from strip_model.calibration import ModelCalibration
    cal = ModelCalibration(negative_stiffness_n_per_m=(300.0, 250.0, 350.0, 200.0, 280.0),
                           tension_reading_scale=1.04, thickness_scale=0.97)
    good = cal.save(tmp_path / 'calibration.yaml')
    bad = tmp_path / 'bad.yaml'
    bad.write_text('format: strip-stabilizer-calibration/1\nthickness_scale: 1.0\n')
    ln = line(FAST + [Parameter('magnet_negative_stiffness_n_per_m', value=563.0)])
    ln.send_tension(T800)
    nominal = expected_gain(T800, k_neg=563.0)
    assert ln.spin_until(lambda: ln.k_ppf() == pytest.approx(nominal, rel=1e-9)), ln.state()
    node = ln.scheduler
    result = node.set_parameters([Parameter('model_calibration_file', value=str(bad))])[0]
    assert not result.successful and 'negative_stiffness_n_per_m is required' in result.reason
    result = node.set_parameters([Parameter('model_calibration_file',
                                            value=str(tmp_path / 'missing.yaml'))])[0]
    assert not result.successful and 'cannot read' in result.reason
    assert ln.k_ppf() == pytest.approx(nominal, rel=1e-9)  # a refused file changes nothing
    assert node.set_parameters([Parameter('model_calibration_file', value=str(good))])[0] \
        .successful
    grid = math.floor(T800 / 10.0 + 1e-9) * 10.0
    calibrated = 0.8 * cal.k_crit(StripParameters(), grid)  # k_neg is in the calibration
    assert abs(calibrated / nominal - 1) > 0.03
    assert ln.spin_until(lambda: ln.k_ppf() == pytest.approx(calibrated, rel=1e-9)), ln.state()
    assert ln.spin_until(lambda: ln.latest().get('model_calibration') == str(good))
    assert float(ln.latest()['k_neg']) == 0.0
    # back to the nominal model
    assert node.set_parameters([Parameter('model_calibration_file', value='')])[0].successful
    assert ln.spin_until(lambda: ln.k_ppf() == pytest.approx(nominal, rel=1e-9)), ln.state()


def test_broadband_tuning_reaches_the_controller_in_one_request_and_paper_is_one_switch_away(
        line):
    """tuning: broadband (the default): the tuning of the limit in force (its own thread)
    puts filter, damping, gain and the tone path tables on the controller together, and
    /strip/schedule names them; tuning: paper brings back 5 Hz / 0.7 / margin K_crit and
    the default path."""
    from strip_model.controller_schema import CONTROLLER_SCHEMA
    ln = line(FAST + [Parameter('tuning', value='broadband')])
    ctrl = ln.controller

    def tuned():
        d = ln.latest()
        return d.get('filter_frequency_hz') not in (None, 'controllers') and \
            ctrl.get_parameter('filter_frequency_hz').value == pytest.approx(
                float(d['filter_frequency_hz']), rel=1e-3)
    assert ln.spin_until(tuned, timeout=120.0), ln.state()
    d = ln.latest()
    f, xi, k = (float(d[key]) for key in ('filter_frequency_hz', 'filter_damping', 'k_target'))
    assert 6.0 < f < 8.0 and 0.3 < xi < 0.6, d
    assert k < 0.6 * float(d['k_crit_true']) and float(d['predicted_broadband_db']) < -6.0
    assert d['tuning'] == 'broadband' and 'broadband tuning' in d['event']
    assert ln.spin_until(lambda: ln.k_ppf() == pytest.approx(k, rel=1e-6)), ln.state()
    assert ctrl.get_parameter('filter_damping').value == pytest.approx(xi, rel=1e-3)
    freqs = list(ctrl.get_parameter('tone.path_freqs_hz').value)
    assert len(freqs) > 50 and 1.0 <= freqs[0] < freqs[-1] <= 15.0
    tone = ctrl.channels[2].controller.tone.settings
    assert tone.enabled and tone.path_freqs_hz == pytest.approx(freqs)
    # the model's path of channel 3 at 5 Hz: PPF loops closed, below the first mode
    assert 1e-5 < abs(tone.path(5.0)) < 1e-3
    # the paper's schedule, one switch away
    res = ln.scheduler.set_parameters([Parameter('tuning', value='paper')])
    assert res[0].successful
    k_paper = expected_gain(T600)
    default = CONTROLLER_SCHEMA.defaults()
    assert ln.spin_until(lambda: ctrl.get_parameter('filter_frequency_hz').value == 5.0
                         and ln.k_ppf() == pytest.approx(k_paper, rel=1e-6)), ln.state()
    assert ctrl.get_parameter('filter_damping').value == 0.7
    assert not ctrl.channels[2].controller.tone.settings.enabled
    assert list(ctrl.get_parameter('tone.path_freqs_hz').value) == \
        default['tone.path_freqs_hz']
    assert ln.spin_until(lambda: ln.latest().get('tuning') == 'paper' and
                         ln.latest().get('filter_frequency_hz') == 'controllers')
