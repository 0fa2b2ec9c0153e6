"""ROS 2 node hosting decentralized PPF + flatness channels (paper section 3.3, eqs. 64-66).

Each channel n reads only gap_n of /strip/gaps and drives only actuator_n; the mathematics
is strip_model.control.ChannelController.  Interface, parameters and fault behaviour:
docs/controller.md.
"""

from __future__ import annotations

import math
import time

import numpy as np

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock, ClockType
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, MultiArrayDimension
from strip_model.control import ChannelController, ChannelSettings
from strip_model.controller_schema import CONTROLLER_SCHEMA
from strip_model.line_status import TrendBuffer

from strip_ros_common.main import run_node
from strip_ros_common.params import declare_schema
from strip_ros_common import qos, topics

N_CHANNELS = topics.N_CHANNELS
OK, WARN, ERROR = DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR

# ROS parameter -> ChannelSettings field (per-node values shared by the hosted channels)
SETTINGS_FIELDS = ('k_ppf', 'filter_frequency_hz', 'filter_damping', 'k_int', 'force_limit_n',
                   'gain_transfer_time_s')


def stamp_ns(stamp) -> int:
    """builtin_interfaces/Time -> integer nanoseconds."""
    return stamp.sec * 1_000_000_000 + stamp.nanosec


class ChannelState:
    """Bookkeeping of one hosted channel (counts, fault, last good sample)."""

    def __init__(self, number: int, controller: ChannelController, block_samples: int = 100):
        self.number = number
        self.trend = TrendBuffer(block_samples) if block_samples else None
        self.name = f'actuator_{number}'
        self.gap_name = f'gap_{number}'
        self.controller = controller
        self.last_good_stamp_ns: int | None = None
        self.last_good_wall = time.monotonic()
        self.faulted = False
        self.fault_reason = 'no gap sample received yet'
        self.ever_good = False
        self.displacement_m = math.nan
        self.counts = dict(samples=0, bad_samples=0, stale_samples=0, time_resets=0,
                           saturated_samples=0, deadline_missed=0)
        self.reported = dict(self.counts)
        self.level = WARN
        self.last_problem = ''


class PpfControllerNode(Node):
    """Hosts the channels of `channels` (or the single `channel`); see docs/controller.md."""

    def __init__(self, node_name: str = 'strip_ppf_controller', **kwargs):
        super().__init__(node_name, **kwargs)
        self.params = declare_schema(self, CONTROLLER_SCHEMA)
        values = self._values = self.params.values
        numbers = self._hosted_channels()
        self._period_s = values['sample_period_s']
        self.channels = [ChannelState(n, ChannelController(self._settings(values, n)),
                                      values['trend_block_samples']) for n in numbers]
        self._gap_index_cache: tuple = ((), {})
        self._last_stamp_ns: int | None = None
        self._last_answer: JointState | None = None
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        # Under simulated time (lockstep) a wall-clock silence is a paused plant, not lost
        # time: the states are kept and resume if the next sample follows in sim time.
        self._sim_time = bool(self.get_parameter('use_sim_time').value)

        self.params.on_change(self._after_set_parameters)
        self._command_pub = self.create_publisher(JointState, topics.FORCE_COMMAND,
                                                  qos.control_stream())
        self._diag_pub = self.create_publisher(DiagnosticArray, topics.DIAGNOSTICS,
                                               qos.events())
        self._trend_pub = self.create_publisher(Float64MultiArray, topics.GAP_TREND,
                                                qos.events(depth=10))
        events = SubscriptionEventCallbacks(deadline=self._on_deadline_missed)
        self._gap_sub = self.create_subscription(JointState, topics.GAPS, self._on_gaps,
                                                 qos.control_stream(), event_callbacks=events)
        watchdog_s = max(0.005, min(0.05, values['input_timeout_s'] / 4))
        self._watchdog = self.create_timer(watchdog_s, self._check_inputs, clock=self._steady)
        self._diag_timer = self.create_timer(values['diagnostics_period_s'],
                                             self._publish_diagnostics, clock=self._steady)
        self.get_logger().info(
            f'PPF controller for channels {numbers}: k_ppf {values["k_ppf"]:g} N/m, '
            f'filter {values["filter_frequency_hz"]:g} Hz / {values["filter_damping"]:g}, '
            f'k_int {values["k_int"]:g} N/(m s), limit {values["force_limit_n"]:g} N')

    # --- parameters --------------------------------------------------------------------
    def _hosted_channels(self) -> list[int]:
        single = self._values['channel']
        return [single] if single else sorted(self._values['channels'])

    @staticmethod
    def _settings(values: dict, number: int) -> ChannelSettings:
        fields = {name: float(values[name]) for name in SETTINGS_FIELDS}
        return ChannelSettings(w_ref_m=float(values['flatness_reference_m'][number - 1]),
                               restart_interval_s=10 * values['sample_period_s'], **fields)

    def _after_set_parameters(self, changed: dict) -> None:
        for ch in self.channels:
            new = self._settings(self._values, ch.number)
            changes = {f: getattr(new, f) for f in ('k_ppf', 'filter_frequency_hz',
                                                    'filter_damping', 'k_int', 'w_ref_m',
                                                    'force_limit_n', 'gain_transfer_time_s')
                       if getattr(new, f) != getattr(ch.controller.settings, f)}
            if changes:
                ch.controller.configure(**changes)
        if not changed:
            return  # e.g. the scheduler re-sending the same gain
        text = 'parameters changed: ' + ', '.join(f'{k}={v}' for k, v in changed.items())
        if all(name == 'k_ppf' for name in changed):  # the scheduler ramps at 10 Hz
            self.get_logger().info(text, throttle_duration_sec=1.0)
        else:
            self.get_logger().info(text)

    # --- control path ------------------------------------------------------------------
    def _gap_index(self, names) -> dict:
        key, index = self._gap_index_cache
        names = tuple(names)
        if names != key:
            index = {name: i for i, name in enumerate(names)}
            self._gap_index_cache = (names, index)
        return index

    def _on_gaps(self, msg: JointState) -> None:
        """Answer one gap sample with one force command carrying the same stamp."""
        stamp = stamp_ns(msg.header.stamp)
        if self._last_stamp_ns is not None and stamp == self._last_stamp_ns \
                and self._last_answer is not None:
            self._command_pub.publish(self._last_answer)  # duplicate: same answer, no step
            return
        if self._last_stamp_ns is not None and stamp < self._last_stamp_ns:
            self._time_jumped_back(stamp)
        self._last_stamp_ns = stamp
        age_s = (self.get_clock().now().nanoseconds - stamp) * 1e-9
        stale = abs(age_s) > self._values['max_sample_age_s']
        index = self._gap_index(msg.name)
        lo, hi = self._values['gap_valid_min_m'], self._values['gap_valid_max_m']
        nominal = self._values['nominal_gap_m']
        now_wall = time.monotonic()
        efforts = []
        gaps = []
        recovered = False
        for ch in self.channels:
            ch.counts['samples'] += 1
            i = index.get(ch.gap_name)
            gap = msg.position[i] if i is not None and i < len(msg.position) else math.nan
            gaps.append(gap)
            if stale:
                ch.counts['stale_samples'] += 1
                ch.last_problem = f'stale sample: stamp {age_s * 1e3:.1f} ms from the clock'
                efforts.append(0.0)
                continue
            if not (math.isfinite(gap) and lo <= gap <= hi):
                ch.counts['bad_samples'] += 1
                ch.last_problem = (f'rejected gap {gap!r} m (missing, non-finite or outside '
                                   f'[{lo:g}, {hi:g}] m)')
                efforts.append(0.0)
                continue
            if ch.faulted:
                sim_gap_s = None if ch.last_good_stamp_ns is None else \
                    (stamp - ch.last_good_stamp_ns) * 1e-9
                resume = (self._sim_time and sim_gap_s is not None
                          and 0 < sim_gap_s <= self._values['input_timeout_s'])
                if not resume:
                    ch.controller.reset()
                    ch.last_good_stamp_ns = None
                ch.faulted = False
                recovered = True
                self.get_logger().info(
                    f'channel {ch.number}: good gap data, controlling ' +
                    ('(states kept: simulated time did not pass the timeout)' if resume
                     else '(from zero states)'))
            dt = self._period_s if ch.last_good_stamp_ns is None else \
                (stamp - ch.last_good_stamp_ns) * 1e-9
            w = nominal - gap
            force = ch.controller.step(w, dt)
            ch.displacement_m = w
            ch.last_good_stamp_ns = stamp
            ch.last_good_wall = now_wall
            ch.ever_good = True
            if ch.controller.saturated:
                ch.counts['saturated_samples'] += 1
            efforts.append(force)
        self._last_answer = self._publish_command(msg.header.stamp, efforts)
        if self._values['trend_block_samples']:
            self._record_trend(stamp * 1e-9, gaps, efforts)
        if recovered:
            self._publish_diagnostics()

    def _publish_command(self, stamp, efforts) -> JointState:
        out = JointState()
        out.header.stamp = stamp
        out.name = [ch.name for ch in self.channels]
        out.effort = [f if math.isfinite(f) else 0.0 for f in efforts]
        self._command_pub.publish(out)
        return out

    def _record_trend(self, t_s: float, gaps, efforts) -> None:
        """Gap as measured (NaN when missing) and force sent, per channel; a full block
        goes out on /strip/gap_trend (line status and HMI trends, never 1 kHz scalars)."""
        full = False
        for ch, gap, force in zip(self.channels, gaps, efforts):
            full = ch.trend.add(t_s, gap, force) or full
        if full:
            self._publish_trend()

    def _publish_trend(self) -> None:
        blocks = [ch.trend.take() for ch in self.channels]
        n = min(len(b[1]) for b in blocks)
        out = Float64MultiArray()
        out.layout.dim = [
            MultiArrayDimension(label='channel', size=len(blocks), stride=2 * n * len(blocks)),
            MultiArrayDimension(label='gap_m,force_n', size=2, stride=2 * n),
            MultiArrayDimension(label='sample', size=n, stride=n)]
        header = [blocks[0][0], self._period_s] + [float(ch.number) for ch in self.channels]
        out.layout.data_offset = len(header)
        out.data = np.concatenate([np.asarray(header)] +
                                  [np.concatenate([g[:n], f[:n]]) for _, g, f in blocks])
        self._trend_pub.publish(out)

    def _time_jumped_back(self, stamp: int) -> None:
        back_s = (self._last_stamp_ns - stamp) * 1e-9
        self.get_logger().warn(f'sample time jumped back by {back_s:.6f} s (replay or '
                               'simulation reset): filter and integrator states reset')
        for ch in self.channels:
            ch.controller.reset()
            if ch.trend is not None:
                ch.trend.clear()
            ch.last_good_stamp_ns = None
            ch.counts['time_resets'] += 1
            ch.last_problem = f'time jumped back by {back_s:.6f} s: states reset'
        self._last_answer = None

    # --- input supervision --------------------------------------------------------------
    def _on_deadline_missed(self, status) -> None:
        for ch in self.channels:
            ch.counts['deadline_missed'] += 1
        self._fault_all(f'no gap sample within the DDS deadline of {topics.GAPS}')

    def _check_inputs(self) -> None:
        now = time.monotonic()
        timeout = self._values['input_timeout_s']
        dead = [ch for ch in self.channels
                if not ch.faulted and now - ch.last_good_wall > timeout]
        if dead:
            self._fault(dead, f'input timeout: no good gap sample for more than {timeout:g} s')

    def _fault_all(self, reason: str) -> None:
        self._fault([ch for ch in self.channels if not ch.faulted], reason)

    def _fault(self, chans, reason: str) -> None:
        if not chans:
            return
        had_force = any(ch.controller.force_n != 0.0 for ch in chans)
        for ch in chans:
            ch.faulted = True
            ch.fault_reason = reason if ch.ever_good else \
                f'waiting for gap samples on {topics.GAPS}'
            if not self._sim_time:
                ch.controller.reset()
        lost = [ch.number for ch in chans if ch.ever_good]
        waiting = [ch.number for ch in chans if not ch.ever_good]
        if lost:
            self.get_logger().error(f'channels {lost}: {reason}; output zero')
        if waiting:
            self.get_logger().info(f'channels {waiting}: waiting for gap samples on '
                                   f'{topics.GAPS}; output zero')
        # Tell a real-time plant at once instead of leaving the last force applied; a
        # lockstep plant does not step without an answer, so it needs no zero command.
        if had_force and not self._sim_time:
            out = JointState()
            out.header.stamp = self.get_clock().now().to_msg()
            out.name = [ch.name for ch in chans]
            out.effort = [0.0] * len(chans)
            self._command_pub.publish(out)
        self._publish_diagnostics()

    # --- diagnostics --------------------------------------------------------------------
    def _level(self, ch: ChannelState):
        if ch.faulted and ch.ever_good:
            return ERROR
        if not ch.ever_good:
            return WARN
        changed = any(ch.counts[k] != ch.reported[k] for k in
                      ('bad_samples', 'stale_samples', 'time_resets', 'saturated_samples',
                       'deadline_missed'))
        return WARN if changed or not ch.ever_good else OK

    def _publish_diagnostics(self) -> None:
        arr = DiagnosticArray()
        arr.header.stamp = self.get_clock().now().to_msg()
        now = time.monotonic()
        for ch in self.channels:
            level = self._level(ch)
            ctrl = ch.controller
            s = ctrl.settings
            if ch.faulted:
                message = ch.fault_reason + '; output zero'
            elif level == WARN:
                message = ch.last_problem or ('no gap sample received yet' if not ch.ever_good
                                              else 'output saturated')
                if ch.counts['saturated_samples'] != ch.reported['saturated_samples'] and \
                        ch.counts['bad_samples'] == ch.reported['bad_samples'] and \
                        ch.counts['stale_samples'] == ch.reported['stale_samples']:
                    message = f'output saturated at +-{s.force_limit_n:g} N'
            else:
                message = 'controlling'
            values = dict(k_ppf=s.k_ppf, filter_frequency_hz=s.filter_frequency_hz,
                          filter_damping=s.filter_damping, k_int=s.k_int, w_ref_m=s.w_ref_m,
                          force_n=ctrl.force_n, integrator_n=ctrl.integrator_n,
                          displacement_m=ch.displacement_m,
                          seconds_since_good_sample=round(now - ch.last_good_wall, 3),
                          filter_restarts=ctrl.restarts,
                          **ch.counts)
            arr.status.append(DiagnosticStatus(
                level=level, name=f'{self.get_name()}: channel {ch.number}',
                hardware_id=ch.name, message=message,
                values=[KeyValue(key=k, value=str(v)) for k, v in values.items()]))
            ch.level = level
            ch.reported = dict(ch.counts)
            if level != WARN:
                ch.last_problem = ''
        self._diag_pub.publish(arr)


def main(args=None) -> int:
    return run_node('strip_ppf_controller', PpfControllerNode, args=args)


if __name__ == '__main__':
    raise SystemExit(main())
