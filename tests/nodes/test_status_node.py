"""strip_status in-process, and the controller's trend blocks it reads."""

import json
import math
import time

import numpy as np
import pytest
import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.experimental import EventsExecutor
from rclpy.parameter import Parameter
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64, Float64MultiArray, MultiArrayDimension
from std_srvs.srv import Trigger
from strip_line.status_node import StatusNode
from strip_ppf_controller.node import PpfControllerNode

from strip_ros_common import qos, status_keys as K, topics
from strip_ros_common.trend import decode_trend

pytestmark = pytest.mark.ros


def spin_until(executor, predicate, timeout=5.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return True
        executor.spin_once(timeout_sec=0.01)
    return predicate()


def trend_msg(start_s, gaps, forces, channels=(1, 2, 3, 4, 5), period=0.001):
    """A /strip/gap_trend block as the controller builds it (gaps, forces: n_ch x n)."""
    gaps, forces = np.atleast_2d(gaps), np.atleast_2d(forces)
    n_ch, n = gaps.shape
    msg = Float64MultiArray()
    msg.layout.dim = [MultiArrayDimension(label='channel', size=n_ch, stride=2 * n * n_ch),
                      MultiArrayDimension(label='gap_m,force_n', size=2, stride=2 * n),
                      MultiArrayDimension(label='sample', size=n, stride=n)]
    header = [start_s, period] + [float(c) for c in channels]
    msg.layout.data_offset = len(header)
    msg.data = np.concatenate([header] + [np.concatenate([gaps[i], forces[i]])
                                          for i in range(n_ch)])
    return msg


def test_controller_publishes_blocks_of_gaps_and_forces(rclpy_context):
    node = PpfControllerNode(context=rclpy_context, parameter_overrides=[
        Parameter('trend_block_samples', value=10), Parameter('max_sample_age_s', value=1.0)])
    probe = rclpy.create_node('probe', context=rclpy_context)
    gaps_pub = probe.create_publisher(JointState, topics.GAPS, qos.control_stream())
    blocks, commands = [], []
    probe.create_subscription(Float64MultiArray, topics.GAP_TREND, blocks.append, qos.events())
    probe.create_subscription(JointState, topics.FORCE_COMMAND, commands.append,
                              qos.control_stream(depth=50))
    ex = EventsExecutor(context=rclpy_context)
    ex.add_node(node)
    ex.add_node(probe)
    try:
        assert spin_until(ex, lambda: gaps_pub.get_subscription_count() > 0
                          and node._trend_pub.get_subscription_count() > 0)
        t0 = node.get_clock().now().nanoseconds
        sent = []
        for k in range(10):
            gap = [0.015 + 1e-4 * k] * 4 + [math.nan if k == 3 else 0.014]
            msg = JointState(name=topics.gap_names(), position=gap)
            stamp = t0 + k * 1_000_000
            msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(stamp, 1_000_000_000)
            n = len(commands)
            gaps_pub.publish(msg)
            assert spin_until(ex, lambda: len(commands) > n)
            sent.append(gap)
        assert spin_until(ex, lambda: blocks)
        decoded = decode_trend(blocks[0])
        assert [c for c, *_ in decoded] == [1, 2, 3, 4, 5]
        channel, start, gaps, forces = decoded[4]
        assert start == pytest.approx(t0 * 1e-9)
        assert np.isnan(gaps[3]) and forces[3] == 0.0          # rejected sample: NaN, zero
        assert gaps[:3] == pytest.approx([0.014] * 3)
        efforts = [c.effort[4] for c in commands[-10:]]
        assert forces == pytest.approx(efforts)
        assert decoded[0][2] == pytest.approx([s[0] for s in sent])
    finally:
        ex.shutdown()


class StatusHarness:
    def __init__(self, context, **params):
        settings = dict(publish_period_s=0.05, window_s=0.2, trend_stale_s=1.0,
                        diagnostics_stale_s=5.0, aggregate_period_s=0.5)
        settings.update(params)
        overrides = [Parameter(k, value=v) for k, v in settings.items()]
        self.node = StatusNode(context=context, parameter_overrides=overrides)
        self.probe = rclpy.create_node('probe', context=context)
        p = self.probe
        self.trend = p.create_publisher(Float64MultiArray, topics.GAP_TREND, qos.events())
        self.diag = p.create_publisher(DiagnosticArray, topics.DIAGNOSTICS, qos.events())
        self.schedule = p.create_publisher(DiagnosticStatus, topics.SCHEDULE, qos.latched())
        self.tension = p.create_publisher(Float64, topics.TENSION, qos.latched())
        self.line, self.agg, self.top = [], [], []
        p.create_subscription(DiagnosticArray, topics.LINE_STATUS, self.line.append,
                              qos.latched())
        p.create_subscription(DiagnosticArray, topics.DIAGNOSTICS_AGG, self.agg.append,
                              qos.latched())
        p.create_subscription(DiagnosticStatus, topics.DIAGNOSTICS_TOPLEVEL, self.top.append,
                              qos.latched())
        self.ex = EventsExecutor(context=context)
        self.ex.add_node(self.node)
        self.ex.add_node(p)
        assert spin_until(self.ex, lambda: self.trend.get_subscription_count() > 0
                          and self.diag.get_subscription_count() > 0 and self.line)

    def spin_until(self, pred, timeout=5.0):
        return spin_until(self.ex, pred, timeout)

    def controller_diag(self, levels, k_ppf=2000.0, k_int=5000.0):
        arr = DiagnosticArray()
        for c, (level, message) in levels.items():
            arr.status.append(DiagnosticStatus(
                level=bytes([level]), name=f'strip_ppf_controller: channel {c}',
                hardware_id=f'actuator_{c}', message=message,
                values=[KeyValue(key='k_ppf', value=str(k_ppf)),
                        KeyValue(key='k_int', value=str(k_int))]))
        self.diag.publish(arr)

    def latest(self):
        return {s.name: (s, {kv.key: kv.value for kv in s.values})
                for s in self.line[-1].status}

    def close(self):
        self.ex.shutdown()


def test_line_status_from_blocks_schedule_and_diagnostics(rclpy_context):
    h = StatusHarness(rclpy_context, aggregate_period_s=3.0, trend_stale_s=8.0,
                      diagnostics_stale_s=20.0)
    try:
        ok = {c: (0, 'controlling') for c in range(1, 6)}
        h.controller_diag(ok)
        h.schedule.publish(DiagnosticStatus(name='gain_scheduler', values=[
            KeyValue(key='k_applied', value='2000.0'), KeyValue(key='k_crit_true', value='2500'),
            KeyValue(key='margin', value='0.8'), KeyValue(key='width_m', value='1.2'),
            KeyValue(key='thickness_m', value='0.0008')]))
        h.tension.publish(Float64(data=5884.0))
        x = np.array([-0.5, -0.25, 0.0, 0.25, 0.5])
        bow = 1e-3 * (1 - (x / 0.5) ** 2)
        t = np.arange(200) * 0.001
        for k in range(0, 200, 100):
            g = 0.015 - bow[:, None] + 1e-4 * np.sin(2 * np.pi * 10 * t[k:k + 100])[None, :]
            h.trend.publish(trend_msg(t[k], g, np.full_like(g, 36.0)))
        assert h.spin_until(lambda: h.line and h.latest()['channel 1'][1][K.SAMPLES] == '200')
        line = h.latest()[K.LINE][1]
        assert float(line[K.TENSION_N]) == 5884.0 and float(line[K.K_CRIT_N_PER_M]) == 2500
        assert float(line[K.K_PPF_N_PER_M]) == 2000 and float(line[K.MARGIN]) == 0.8
        assert float(line[K.WIDTH_M]) == 1.2
        assert line[K.CONTROL_MODE] == 'vibration+flatness'
        assert float(line[K.BOW_M]) == pytest.approx(1e-3, rel=1e-6)
        assert json.loads(line[K.BOW_DEVIATION_M])[1] == pytest.approx(0.75e-3)
        assert line[K.LINE_SPEED_M_S] == 'nan'               # nobody publishes it here
        status, ch3 = h.latest()['channel 3']
        assert float(ch3[K.VIBRATION_RMS_M]) == pytest.approx(1e-4 / math.sqrt(2), rel=1e-3)
        assert float(ch3[K.GAP_MEAN_M]) == pytest.approx(0.014, abs=1e-9)
        assert float(ch3[K.FORCE_USE_PCT]) == pytest.approx(20.0)
        assert ch3[K.CHANNEL_STATE] == 'controlling' and ch3[K.HEALTH] == '0'
        assert status.hardware_id == 'actuator_3'
        # aggregated: groups by path, top level OK, NE 107 health on every item
        assert h.spin_until(lambda: h.agg and any(
            s.name == '/strip_line/controllers' for s in h.agg[-1].status))
        names = [s.name for s in h.agg[-1].status]
        assert '/strip_line/controllers/strip_ppf_controller: channel 2' in names
        assert h.spin_until(lambda: h.top and h.top[-1].level == b'\x00')

        # channel 2 fails: ERROR published at once on /diagnostics_agg, an alarm listed,
        # failure on the line status; the others keep their state
        # (aggregate period 3 s: sent right after a periodic one, the ERROR must come
        # before the next period)
        n_agg = len(h.agg)
        assert h.spin_until(lambda: len(h.agg) > n_agg, timeout=10.0)
        n_agg = len(h.agg)
        sent = time.monotonic()
        h.controller_diag({**ok, 2: (2, 'input timeout: no good gap sample')})
        assert h.spin_until(lambda: len(h.agg) > n_agg and any(
            s.level == b'\x02' for s in h.agg[-1].status), timeout=2.5), \
            'ERROR not published at once'
        assert time.monotonic() - sent < 2.5
        assert h.spin_until(lambda: h.top[-1].level == b'\x02')
        assert h.spin_until(lambda: h.latest()['channel 2'][1][K.CHANNEL_STATE] == 'faulted')
        assert K.alarm_status_name('strip_ppf_controller: channel 2') in h.latest()
        ch2 = h.latest()['channel 2'][1]
        assert ch2[K.CHANNEL_STATE] == 'faulted' and ch2[K.HEALTH_NAME] == 'FAILURE'
        assert h.latest()['channel 1'][1][K.CHANNEL_STATE] == 'controlling'
        assert h.latest()[K.LINE][1][K.LINE_STATE] == 'fault'
        alarm = h.latest()[K.alarm_status_name('strip_ppf_controller: channel 2')][1]
        assert alarm[K.ALARM_ACTIVE] == 'true' and alarm[K.ALARM_ACKNOWLEDGED] == 'false'

        # acknowledge: the alarm stays listed while active, acknowledged
        cli = h.probe.create_client(Trigger, '/strip_status/acknowledge_alarms')
        assert h.spin_until(cli.service_is_ready)
        fut = cli.call_async(Trigger.Request())
        assert h.spin_until(fut.done)
        assert fut.result().success and '1 alarm(s)' in fut.result().message
        assert h.spin_until(lambda: h.latest()[K.alarm_status_name(
            'strip_ppf_controller: channel 2')][1][K.ALARM_ACKNOWLEDGED] == 'true')
        # recovered and acknowledged: the alarm is gone
        h.controller_diag(ok)
        assert h.spin_until(lambda: K.alarm_status_name('strip_ppf_controller: channel 2')
                            not in h.latest())

        # no more blocks: the channels go stale (failure) within trend_stale_s
        assert h.spin_until(lambda: h.latest()['channel 4'][1][K.STALE] == 'true', 12.0)
        assert h.latest()['channel 4'][1][K.HEALTH_NAME] == 'FAILURE'
    finally:
        h.close()


def test_bad_trend_block_is_rejected_and_reported(rclpy_context):
    h = StatusHarness(rclpy_context)
    own = []
    h.probe.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, own.append, qos.events())
    try:
        bad = trend_msg(0.0, np.zeros((5, 10)), np.zeros((5, 10)))
        bad.layout.data_offset = 3
        h.trend.publish(bad)
        assert h.spin_until(lambda: any(
            s.name == 'strip_status: line status' and 'rejected' in s.message
            for a in own for s in a.status), 3.0)
        assert h.latest()['channel 1'][1][K.SAMPLES] == '0'
    finally:
        h.close()
