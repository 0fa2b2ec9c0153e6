"""strip_status: line status for HMIs and aggregated diagnostics (docs/status.md).

Subscribes only to low-rate topics: the controllers' trend blocks (/strip/gap_trend,
10 Hz), /diagnostics (1 Hz and on change), /strip/schedule, /strip/tension, /strip/coil,
/strip/line_speed.  The mathematics is strip_model.line_status and
strip_model.diagnostics; this node wires topics and formats messages.

Publishes /strip/line_status (DiagnosticArray, every ``publish_period_s``, latched),
/diagnostics_agg (DiagnosticArray grouped by path, every ``aggregate_period_s`` and at
once on a change to ERROR), /diagnostics_toplevel_state (DiagnosticStatus, latched) and
its own status on /diagnostics.  Service ``~/acknowledge_alarms`` (std_srvs/Trigger).
"""

from __future__ import annotations

import math
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from std_msgs.msg import Float64, Float64MultiArray
from strip_model.diagnostics import Aggregator, AlarmTable
from strip_model.line_status import LineStatus, LineStatusSettings
from strip_model.status_schema import STATUS_SCHEMA

from strip_ros_common import qos, topics
from strip_ros_common.commands import OperatorCommands
from strip_ros_common.main import run_node
from strip_ros_common.params import declare_schema
from strip_ros_common.trend import decode_trend

from .status_records import (OK, WARN, Record, aggregate_records, channel_state,
                             control_flags, controller_channel, line_records, update_alarms)


def level_of(status) -> int:
    lv = status.level
    return lv[0] if isinstance(lv, (bytes, bytearray)) else int(lv)


def to_message(record: Record) -> DiagnosticStatus:
    return DiagnosticStatus(level=bytes([record.level]), name=record.name,
                            hardware_id=record.hardware_id, message=record.message,
                            values=[KeyValue(key=k, value=v if isinstance(v, str) else str(v))
                                    for k, v in record.values.items()])


class StatusNode(Node):
    """See the module docstring and docs/status.md."""

    def __init__(self, node_name: str = 'strip_status', **kwargs):
        super().__init__(node_name, **kwargs)
        v = declare_schema(self, STATUS_SCHEMA).values
        channels = tuple(int(c) for c in v['channels'])
        offsets = list(v['actuator_offsets_m'])
        self.status = LineStatus(LineStatusSettings(
            channels=channels, actuator_offsets_m=tuple(offsets[c - 1] for c in channels),
            window_s=v['window_s'], sample_period_s=v['sample_period_s'],
            nominal_gap_m=v['nominal_gap_m'], force_limit_n=v['force_limit_n'],
            stale_after_s=v['trend_stale_s']))
        self.aggregator = Aggregator(stale_after_s=v['diagnostics_stale_s'])
        self.alarms = AlarmTable()
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._bad_blocks = 0
        self._last_bad_block = ''
        self._schedule_seen = False

        self.create_subscription(Float64MultiArray, topics.GAP_TREND, self._on_trend,
                                 qos.events(depth=10))
        self.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, self._on_diagnostics,
                                 qos.events())
        self.create_subscription(DiagnosticStatus, topics.SCHEDULE, self._on_schedule,
                                 qos.latched())
        self.create_subscription(Float64, topics.TENSION, self._on_tension, qos.latched())
        self.create_subscription(Float64MultiArray, topics.COIL, self._on_coil, qos.latched())
        self.create_subscription(Float64, topics.LINE_SPEED, self._on_line_speed,
                                 qos.latched())
        self._line_pub = self.create_publisher(DiagnosticArray, topics.LINE_STATUS,
                                               qos.latched())
        self._agg_pub = self.create_publisher(DiagnosticArray, topics.DIAGNOSTICS_AGG,
                                              qos.latched())
        self._top_pub = self.create_publisher(DiagnosticStatus, topics.DIAGNOSTICS_TOPLEVEL,
                                              qos.latched())
        self._diag_pub = self.create_publisher(DiagnosticArray, topics.DIAGNOSTICS,
                                               qos.events())
        OperatorCommands(self, after=lambda changed: self._publish_line_status()).trigger(
            'acknowledge_alarms', self._acknowledge)
        self.create_timer(v['publish_period_s'], self._publish_line_status, clock=self._steady)
        self.create_timer(v['aggregate_period_s'], self._publish_aggregate, clock=self._steady)
        self.get_logger().info(
            f'line status for channels {list(channels)} every {v["publish_period_s"]:g} s, '
            f'window {v["window_s"]:g} s; diagnostics aggregated every '
            f'{v["aggregate_period_s"]:g} s')

    def _wall(self) -> float:
        return time.monotonic()

    def _line_time(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    # --- inputs -------------------------------------------------------------------------
    def _on_trend(self, msg: Float64MultiArray) -> None:
        try:
            for channel, start_s, gaps, forces in decode_trend(msg):
                if channel in self.status.windows:
                    self.status.add_block(channel, start_s, gaps, forces, self._wall())
        except ValueError as exc:
            self._bad_blocks += 1
            self._last_bad_block = str(exc)
            self.get_logger().warning(f'trend block rejected: {exc}',
                                      throttle_duration_sec=5.0)

    def _on_diagnostics(self, msg: DiagnosticArray) -> None:
        now = self._wall()
        for st in msg.status:
            values = {kv.key: kv.value for kv in st.values}
            level = level_of(st)
            self.aggregator.update(st.name, level, st.message, st.hardware_id, values, now)
            channel = controller_channel(st.name, st.hardware_id)
            if channel is not None:
                self.status.set_channel_info(channel, channel_state(level, st.message),
                                             level, st.message, *control_flags(values),
                                             at_s=now)
                if not self._schedule_seen and 'k_ppf' in values:
                    self._set('k_ppf_n_per_m', values['k_ppf'])
        if self.aggregator.refresh(now):
            self._publish_aggregate()

    def _set(self, name: str, value) -> None:
        try:
            value = float(value)
        except (TypeError, ValueError):
            return
        if math.isfinite(value):
            self.status.set_value(name, value, self._wall())

    def _on_schedule(self, msg: DiagnosticStatus) -> None:
        values = {kv.key: kv.value for kv in msg.values}
        self._schedule_seen = True
        self._set('k_ppf_n_per_m', values.get('k_applied'))
        self._set('k_crit_n_per_m', values.get('k_crit_true', values.get('k_crit')))
        self._set('margin', values.get('margin'))
        if 'width_m' in values and not self.status.inputs.updated_s.get('coil'):
            self._set('width_m', values.get('width_m'))
            self._set('thickness_m', values.get('thickness_m'))

    def _on_tension(self, msg: Float64) -> None:
        self._set('tension_n', msg.data)

    def _on_coil(self, msg: Float64MultiArray) -> None:
        if len(msg.data) >= 2:
            self._set('width_m', msg.data[0])
            self._set('thickness_m', msg.data[1])
            self.status.inputs.updated_s['coil'] = self._wall()

    def _on_line_speed(self, msg: Float64) -> None:
        self._set('line_speed_m_s', msg.data)

    def _acknowledge(self) -> tuple:
        count = self.alarms.acknowledge(self._line_time())
        return True, f'{count} alarm(s) acknowledged', count > 0

    # --- outputs ------------------------------------------------------------------------
    def _publish_aggregate(self) -> None:
        self.aggregator.refresh(self._wall())
        records, top = aggregate_records(self.aggregator)
        arr = DiagnosticArray(status=[to_message(r) for r in records])
        arr.header.stamp = self.get_clock().now().to_msg()
        self._agg_pub.publish(arr)
        self._top_pub.publish(to_message(top))
        self._publish_own_status()

    def _publish_own_status(self) -> None:
        snap_stale = [c for c, t in self.status.block_wall_s.items()
                      if not (self._wall() - t <= self.status.settings.stale_after_s)]
        problems = []
        if self._bad_blocks:
            problems.append(f'{self._bad_blocks} trend block(s) rejected: '
                            f'{self._last_bad_block}')
        if snap_stale:
            problems.append(f'no trend block from channel(s) {snap_stale}')
        level = WARN if problems else OK
        message = '; '.join(problems) or 'line status and aggregation running'
        self._bad_blocks = 0
        arr = DiagnosticArray()
        arr.header.stamp = self.get_clock().now().to_msg()
        arr.status.append(DiagnosticStatus(level=bytes([level]),
                                           name=f'{self.get_name()}: line status',
                                           hardware_id='strip_status', message=message))
        self._diag_pub.publish(arr)

    def _publish_line_status(self) -> None:
        now = self._wall()
        self.aggregator.refresh(now)
        update_alarms(self.aggregator, self.alarms, self._line_time())
        arr = DiagnosticArray(status=[to_message(r) for r in line_records(
            self.status.snapshot(now), self.aggregator, self.alarms, now)])
        arr.header.stamp = self.get_clock().now().to_msg()
        self._line_pub.publish(arr)


def main(args=None) -> int:
    return run_node('strip_status', StatusNode, args=args)


if __name__ == '__main__':
    raise SystemExit(main())
