"""ROS 2 node hosting decentralized PPF + flatness channels (paper section 3.3, eqs. 64-66).

Each channel n reads only gap_n of /strip/gaps and drives only actuator_n.  The node is
plumbing: parameters from strip_model.controller_schema, the mathematics in
strip_model.control.ChannelController, the input supervision and fault/resume rules in
strip_model.channel_supervision.InputSupervisor.  Interface, parameters and fault
behaviour: docs/controller.md.
"""

from __future__ import annotations

import time

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock, ClockType
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64, Float64MultiArray, MultiArrayDimension
from strip_model.channel_supervision import (InputSupervisor, LineSpeedFollower,
                                             SupervisedChannel, SupervisionRules,
                                             tone_settings)
from strip_model.control import ChannelController, ChannelSettings
from strip_model.controller_schema import CONTROLLER_SCHEMA
from strip_model.line_status import TrendBuffer

from strip_ros_common import qos, topics
from strip_ros_common.commands import OperatorCommands
from strip_ros_common.main import run_node
from strip_ros_common.params import declare_schema
from strip_ros_common.status_keys import Controller as Keys, controller_status_name

LEVELS = (DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR)
SETTINGS_FIELDS = ('k_ppf', 'filter_frequency_hz', 'filter_damping', 'k_int', 'force_limit_n',
                   'gain_transfer_time_s')
"""Parameters that are ChannelSettings fields of the same name (shared by the channels)."""
RULE_PARAMETERS = ('nominal_gap_m', 'gap_valid_min_m', 'gap_valid_max_m', 'max_sample_age_s',
                   'input_timeout_s')


def stamp_ns(stamp) -> int:
    """builtin_interfaces/Time -> integer nanoseconds."""
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def channel_settings(values: dict, number: int) -> ChannelSettings:
    """The core settings of channel ``number`` from the node's parameter values."""
    fields = {name: float(values[name]) for name in SETTINGS_FIELDS}
    return ChannelSettings(w_ref_m=float(values['flatness_reference_m'][number - 1]),
                           restart_interval_s=10 * values['sample_period_s'], **fields)


class PpfControllerNode(Node):
    """Hosts the channels of `channels` (or the single `channel`); see docs/controller.md."""

    def __init__(self, node_name: str = 'strip_ppf_controller', **kwargs):
        super().__init__(node_name, **kwargs)
        self.params = declare_schema(self, CONTROLLER_SCHEMA)
        values = self._values = self.params.values
        numbers = [values['channel']] if values['channel'] else sorted(values['channels'])
        now = time.monotonic()
        self.channels = [SupervisedChannel(n, ChannelController(channel_settings(values, n),
                                                                tone_settings(values, n)),
                                           last_good_wall=now) for n in numbers]
        self.line_speed = LineSpeedFollower(values)
        self._names = [f'actuator_{n}' for n in numbers]
        block = values['trend_block_samples']
        self._trends = [TrendBuffer(block) for _ in numbers] if block else []
        self._gap_names = tuple(f'gap_{n}' for n in numbers)
        # Under simulated time (lockstep) a wall-clock silence is a paused plant, not lost
        # time: the states are kept and resume if the next sample follows in sim time.
        sim_time = bool(self.get_parameter('use_sim_time').value)
        self.supervisor = InputSupervisor(self.channels, self._rules(sim_time))
        self._gap_index_cache: tuple = ((), {})
        self._last_answer: JointState | None = None
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)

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
        self.create_subscription(Float64, topics.LINE_SPEED, self._on_line_speed,
                                 qos.latched())
        watchdog_s = max(0.005, min(0.05, values['input_timeout_s'] / 4))
        self._watchdog = self.create_timer(watchdog_s, self._check_inputs, clock=self._steady)
        self._diag_timer = self.create_timer(values['diagnostics_period_s'],
                                             self._publish_diagnostics, clock=self._steady)
        commands = OperatorCommands(self, after=lambda changed: self._publish_diagnostics())
        commands.set_bool('set_vibration_control', self.supervisor.set_vibration_control)
        commands.set_bool('set_flatness_control', self.supervisor.set_flatness_control)
        commands.trigger('reset_faults', self.supervisor.reset_faults)
        self.get_logger().info(
            f'PPF controller for channels {numbers}: k_ppf {values["k_ppf"]:g} N/m, '
            f'filter {values["filter_frequency_hz"]:g} Hz / {values["filter_damping"]:g}, '
            f'k_int {values["k_int"]:g} N/(m s), limit {values["force_limit_n"]:g} N')

    # --- parameters --------------------------------------------------------------------
    def _rules(self, sim_time: bool) -> SupervisionRules:
        return SupervisionRules.from_values(self._values, sim_time,
                                            f'waiting for gap samples on {topics.GAPS}')

    def _after_set_parameters(self, changed: dict) -> None:
        for ch in self.channels:
            new = channel_settings(self._values, ch.number)
            old = ch.controller.settings
            changes = {f: getattr(new, f) for f in SETTINGS_FIELDS + ('w_ref_m',)
                       if getattr(new, f) != getattr(old, f)}
            if changes:
                ch.controller.configure(**changes)
        self.line_speed.configure(self._values, self.channels, changed)
        if any(name in RULE_PARAMETERS for name in changed):
            self.supervisor.rules = self._rules(self.supervisor.rules.sim_time)
        if not changed:
            return  # e.g. the scheduler re-sending the same gain
        text = 'parameters changed: ' + ', '.join(f'{k}={v}' for k, v in changed.items())
        if all(name == 'k_ppf' for name in changed):  # the scheduler ramps at 10 Hz
            self.get_logger().info(text, throttle_duration_sec=1.0)
        else:
            self.get_logger().info(text)

    # --- control path ------------------------------------------------------------------
    def _on_line_speed(self, msg: Float64) -> None:
        """A line speed [m/s]: every hosted channel's tone rejector follows f = v / (pi D)."""
        problem = self.line_speed.update(msg.data, self.channels)
        if problem:
            self.get_logger().error(problem, throttle_duration_sec=5.0)

    def _gaps(self, msg: JointState) -> list[float]:
        """The hosted channels' gaps [m] from a sample (NaN where one is missing)."""
        key, index = self._gap_index_cache
        names = tuple(msg.name)
        if names != key:
            index = {name: i for i, name in enumerate(names)}
            self._gap_index_cache = (names, index)
        n = len(msg.position)
        return [msg.position[i] if (i := index.get(g)) is not None and i < n else float('nan')
                for g in self._gap_names]

    def _on_gaps(self, msg: JointState) -> None:
        """Answer one gap sample with one force command carrying the same stamp."""
        stamp, gaps = stamp_ns(msg.header.stamp), self._gaps(msg)
        answer = self.supervisor.answer(stamp, gaps, self.get_clock().now().nanoseconds,
                                        time.monotonic())
        self._log_events()
        if answer.duplicate and self._last_answer is not None:
            self._command_pub.publish(self._last_answer)  # same answer, no second step
            return
        self._last_answer = self._publish_command(msg.header.stamp, self._names,
                                                  answer.efforts)
        if self._trends:
            if answer.time_jumped:
                for trend in self._trends:
                    trend.clear()
            self._record_trend(stamp * 1e-9, gaps, answer.efforts)
        if answer.recovered:
            self._publish_diagnostics()

    def _publish_command(self, stamp, names, efforts) -> JointState:
        out = JointState()
        out.header.stamp = stamp
        out.name = names
        out.effort = [float(f) for f in efforts]
        self._command_pub.publish(out)
        return out

    def _record_trend(self, t_s: float, gaps, efforts) -> None:
        """Gap as measured (NaN when missing) and force sent, per channel; a full block
        goes out on /strip/gap_trend (line status and HMI trends, never 1 kHz scalars)."""
        full = False
        for trend, gap, force in zip(self._trends, gaps, efforts):
            full = trend.add(t_s, gap, force) or full
        if not full:
            return
        blocks = [trend.take() for trend in self._trends]
        n = min(len(b[1]) for b in blocks)
        out = Float64MultiArray()
        out.layout.dim = [
            MultiArrayDimension(label='channel', size=len(blocks), stride=2 * n * len(blocks)),
            MultiArrayDimension(label='gap_m,force_n', size=2, stride=2 * n),
            MultiArrayDimension(label='sample', size=n, stride=n)]
        header = [blocks[0][0], self._values['sample_period_s']] + \
            [float(ch.number) for ch in self.channels]
        out.layout.data_offset = len(header)
        out.data = np.concatenate([np.asarray(header)] +
                                  [np.concatenate([g[:n], f[:n]]) for _, g, f in blocks])
        self._trend_pub.publish(out)

    def _log_events(self) -> None:
        events, logger = self.supervisor.events, self.get_logger()
        while events:  # one call per severity: rclpy fixes a call site's severity
            severity, text = events.popleft()
            if severity == 'error':
                logger.error(text)
            elif severity == 'warning':
                logger.warning(text)
            else:
                logger.info(text)

    # --- input supervision --------------------------------------------------------------
    def _on_deadline_missed(self, status) -> None:
        self._faulted(self.supervisor.deadline_missed(
            f'no gap sample within the DDS deadline of {topics.GAPS}'))

    def _check_inputs(self) -> None:
        self._faulted(self.supervisor.expire(time.monotonic()))

    def _faulted(self, fault) -> None:
        self._log_events()
        if fault is None:
            return
        if fault.zero_command:  # a real-time plant must not keep the last force
            self._publish_command(self.get_clock().now().to_msg(),
                                  [f'actuator_{n}' for n in fault.numbers],
                                  [0.0] * len(fault.numbers))
        self._publish_diagnostics()

    # --- diagnostics --------------------------------------------------------------------
    def _publish_diagnostics(self) -> None:
        arr = DiagnosticArray()
        arr.header.stamp = self.get_clock().now().to_msg()
        now = time.monotonic()
        for ch, level, message in self.supervisor.report():
            level, message = self.line_speed.adjust(ch, level, message)
            ctrl = ch.controller
            s = ctrl.settings
            values = {Keys.K_PPF: s.k_ppf, Keys.FILTER_FREQUENCY_HZ: s.filter_frequency_hz,
                      Keys.FILTER_DAMPING: s.filter_damping, Keys.K_INT: s.k_int,
                      Keys.W_REF_M: s.w_ref_m, Keys.FORCE_N: ctrl.force_n,
                      Keys.INTEGRATOR_N: ctrl.integrator_n,
                      Keys.DISPLACEMENT_M: ch.displacement_m,
                      Keys.SECONDS_SINCE_GOOD_SAMPLE: round(now - ch.last_good_wall, 3),
                      Keys.FILTER_RESTARTS: ctrl.restarts,
                      Keys.VIBRATION_CONTROL: str(ctrl.vibration_on).lower(),
                      Keys.FLATNESS_CONTROL: str(ctrl.flatness_on).lower(),
                      Keys.FAULT_LATCHED: str(ch.latched).lower(),
                      Keys.TONE_FREQUENCY_HZ: ctrl.tone.frequency_hz,
                      Keys.TONE_AMPLITUDE_N: round(abs(ctrl.tone.theta), 6),
                      **{key: ch.counts[key] for key in Keys.COUNTS}}
            arr.status.append(DiagnosticStatus(
                level=LEVELS[level], name=controller_status_name(self.get_name(), ch.number),
                hardware_id=f'{Keys.HARDWARE_ID_PREFIX}{ch.number}', message=message,
                values=[KeyValue(key=k, value=str(v)) for k, v in values.items()]))
        self.supervisor.reported()
        self._diag_pub.publish(arr)


def main(args=None) -> int:
    return run_node('strip_ppf_controller', PpfControllerNode, args=args)


if __name__ == '__main__':
    raise SystemExit(main())
