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

import json
import math
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from std_msgs.msg import Float64, Float64MultiArray
from std_srvs.srv import Trigger
from strip_model.diagnostics import (CHECK_FUNCTION, HEALTH_NAMES, Aggregator, AlarmTable,
                                     combine, health)
from strip_model.line_status import LineStatus, LineStatusSettings

from strip_ros_common import qos, status_keys as K, topics
from strip_ros_common.main import run_node
from strip_ros_common.params import descriptor
from strip_ros_common.trend import decode_trend

OK, WARN, ERROR, STALE = 0, 1, 2, 3
CONTROL_PATH_GROUPS = ('/strip_line/controllers/', '/strip_line/plant/',
                       '/strip_line/scheduler/')

# name: (default, description, (low, high) or None, read_only)
PARAMETERS = {
    'channels': ([1, 2, 3, 4, 5], 'channels of the line, 1-5', None, True),
    'actuator_offsets_m': ([-0.5, -0.25, 0.0, 0.25, 0.5],
                           'positions of actuators 1-5 across the width [m] (index n-1 for '
                           'channel n; for the bow)', None, True),
    'publish_period_s': (0.1, 'period of /strip/line_status [s] (wall clock)', (0.02, 10.0),
                         True),
    'window_s': (1.0, 'sliding window of the vibration figures [s] of line time',
                 (0.01, 60.0), True),
    'sample_period_s': (0.001, 'sample period of the gap samples [s]', (0.0001, 0.1), True),
    'nominal_gap_m': (0.015, 'gap of a centred strip [m] (position = nominal - gap)',
                      (0.001, 0.1), True),
    'force_limit_n': (180.0, 'actuator force limit [N] (force use in % of it)',
                      (1.0, 10000.0), True),
    'trend_stale_s': (1.0, 'a channel without a trend block for this long [s] (wall clock) '
                      'is stale', (0.05, 60.0), True),
    'diagnostics_stale_s': (5.0, 'a /diagnostics status not repeated for this long [s] '
                            '(wall clock) turns STALE', (0.5, 600.0), True),
    'aggregate_period_s': (1.0, 'period of /diagnostics_agg [s]', (0.05, 60.0), True),
}


def _num(value) -> str:
    """A float as a key value: 9 significant digits, 'nan' when unknown."""
    return 'nan' if value is None or not math.isfinite(value) else f'{value:.9g}'


def _flag(value) -> str:
    return 'unknown' if value is None else ('true' if value else 'false')


def _kv(values: dict) -> list:
    return [KeyValue(key=k, value=v if isinstance(v, str) else str(v))
            for k, v in values.items()]


def level_of(status) -> int:
    lv = status.level
    return lv[0] if isinstance(lv, (bytes, bytearray)) else int(lv)


def channel_state(level: int, message: str) -> str:
    """The channel's state from its controller status."""
    text = message.lower()
    if level == STALE:
        return 'no data'
    if level == ERROR:
        return 'faulted'
    if 'switched off' in text or 'control off' in text:
        return 'off'
    if 'waiting' in text or 'no gap sample received yet' in text:
        return 'waiting'
    if 'saturat' in text:
        return 'saturated'
    return 'controlling'


class StatusNode(Node):
    """See the module docstring and docs/status.md."""

    def __init__(self, node_name: str = 'strip_status', **kwargs):
        super().__init__(node_name, **kwargs)
        for name, (default, text, bounds, read_only) in PARAMETERS.items():
            self.declare_parameter(name, default, descriptor(name, default, text, bounds,
                                                             read_only))
        v = {name: self.get_parameter(name).value for name in PARAMETERS}
        channels = tuple(int(c) for c in v['channels'])
        offsets = list(v['actuator_offsets_m'])
        if len(offsets) != 5 or any(not 1 <= c <= 5 for c in channels):
            raise ValueError(f'actuator_offsets_m must give the 5 actuator positions (index '
                             f'n-1 for channel n) and channels be 1-5, got {offsets} and '
                             f'{list(channels)}')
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
        self._controller_flags: dict[str, tuple] = {}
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
        self.create_service(Trigger, '~/acknowledge_alarms', self._on_acknowledge)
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
            if st.name.startswith('strip_ppf_controller') and st.hardware_id.startswith(
                    'actuator_'):
                try:
                    channel = int(st.hardware_id.rsplit('_', 1)[1])
                except ValueError:
                    continue
                self.status.set_channel_info(channel, channel_state(level, st.message),
                                             level, st.message)
                self._controller_flags[st.name] = _control_flags(values)
                self._update_control_flags()
                if not self._schedule_seen and 'k_ppf' in values:
                    self._set('k_ppf_n_per_m', values['k_ppf'])
        if self.aggregator.refresh(now):
            self._publish_aggregate()

    def _update_control_flags(self) -> None:
        flags = list(self._controller_flags.values())
        for i, name in enumerate(('vibration_control', 'flatness_control')):
            known = [f[i] for f in flags if f[i] is not None]
            self.status.set_value(name, any(known) if known else None, self._wall())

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

    def _on_acknowledge(self, request, response):
        count = self.alarms.acknowledge(self._line_time())
        response.success = True
        response.message = f'{count} alarm(s) acknowledged'
        self.get_logger().info(f'command acknowledge_alarms: {response.message}')
        self._publish_line_status()
        return response

    # --- outputs ------------------------------------------------------------------------
    def _publish_aggregate(self) -> None:
        now = self._wall()
        self.aggregator.refresh(now)
        arr = DiagnosticArray()
        arr.header.stamp = self.get_clock().now().to_msg()
        for g in self.aggregator.group_statuses():
            arr.status.append(DiagnosticStatus(
                level=bytes([g.level]), name=g.path, message=g.message, hardware_id='',
                values=_kv({K.HEALTH: health(g.level, g.message),
                            K.HEALTH_NAME: HEALTH_NAMES[health(g.level, g.message)]})))
        for item in sorted(self.aggregator.items.values(), key=lambda i: i.path):
            h = health(item.effective_level, item.effective_message)
            values = dict(item.values)
            values.update({K.HEALTH: str(h), K.HEALTH_NAME: HEALTH_NAMES[h]})
            arr.status.append(DiagnosticStatus(
                level=bytes([item.effective_level]), name=item.path,
                message=item.effective_message, hardware_id=item.hardware_id,
                values=_kv(values)))
        self._agg_pub.publish(arr)
        top = self.aggregator.toplevel_level()
        self._top_pub.publish(DiagnosticStatus(
            level=bytes([top]), name='toplevel_state', hardware_id='strip_line',
            message={OK: 'OK', WARN: 'Warning', ERROR: 'Error', STALE: 'Stale'}[top],
            values=_kv({K.HEALTH: health(top), K.HEALTH_NAME: HEALTH_NAMES[health(top)]})))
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
        line_time = self._line_time()
        for item in self.aggregator.items.values():
            # NE 107 'check function' (waiting for data, switched off) is no fault: no alarm
            level = item.effective_level
            if health(level, item.effective_message) == CHECK_FUNCTION:
                level = OK
            self.alarms.update(item.name, level, item.effective_message, line_time)
        snap = self.status.snapshot(now)
        self._line_pub.publish(self.line_status_message(snap, now))

    def line_status_message(self, snap, now: float) -> DiagnosticArray:
        inp = snap.inputs
        top = self.aggregator.toplevel_level() if self.aggregator.items else STALE
        listed = self.alarms.listed()
        # the line's state is the control path's: a stale HMI bridge or recorder is an
        # alarm, not a line fault
        loop = [i.effective_level for i in self.aggregator.items.values()
                if i.path.startswith(CONTROL_PATH_GROUPS)]
        if math.isnan(snap.line_time_s):
            state = 'starting'
        elif (loop and combine(loop) == ERROR) or any(ch.level == ERROR
                                                      for ch in snap.channels):
            state = 'fault'
        else:
            state = 'running'
        arr = DiagnosticArray()
        arr.header.stamp = self.get_clock().now().to_msg()
        line = {
            K.LINE_TIME_S: _num(snap.line_time_s), K.LINE_STATE: state,
            K.CONTROL_MODE: snap.mode, K.VIBRATION_CONTROL: _flag(inp.vibration_control),
            K.FLATNESS_CONTROL: _flag(inp.flatness_control), K.TENSION_N: _num(inp.tension_n),
            K.WIDTH_M: _num(inp.width_m), K.THICKNESS_M: _num(inp.thickness_m),
            K.LINE_SPEED_M_S: _num(inp.line_speed_m_s),
            K.K_PPF_N_PER_M: _num(inp.k_ppf_n_per_m), K.K_CRIT_N_PER_M: _num(inp.k_crit_n_per_m),
            K.MARGIN: _num(inp.margin), K.BOW_M: _num(snap.bow_m),
            K.BOW_DEVIATION_M: json.dumps([None if not math.isfinite(b) else round(b, 9)
                                           for b in snap.bow_deviation_m]),
            K.VIBRATION_RMS_M: _num(snap.vibration_rms_m),
            K.REFERENCE_RMS_M: _num(snap.reference_rms_m),
            K.REFERENCE_AT_S: _num(snap.reference_at_s), K.OUTCOME_DB: _num(snap.outcome_db),
            K.OUTCOME_PCT: _num(snap.outcome_pct),
            K.ALARMS_ACTIVE: str(sum(a.active for a in listed)),
            K.ALARMS_UNACKNOWLEDGED: str(sum(not a.acknowledged for a in listed)),
            K.TOPLEVEL_LEVEL: str(top), K.HEALTH: str(health(top)),
            K.HEALTH_NAME: HEALTH_NAMES[health(top)],
            K.SOURCE_AGE_S: json.dumps({k: round(now - t, 3) for k, t in
                                        sorted(inp.updated_s.items())}),
        }
        arr.status.append(DiagnosticStatus(level=bytes([min(top, ERROR) if top != STALE
                                                         else STALE]),
                                           name=K.LINE, hardware_id='strip_line',
                                           message=f'{state}, control {snap.mode}',
                                           values=_kv(line)))
        for ch in snap.channels:
            f = ch.figures
            level = STALE if ch.stale else ch.level
            message = ('no trend block: ' + ch.message) if ch.stale else ch.message
            h = health(level, message)
            arr.status.append(DiagnosticStatus(
                level=bytes([level]), name=K.channel_status_name(ch.channel),
                hardware_id=f'actuator_{ch.channel}', message=message, values=_kv({
                    K.GAP_MEAN_M: _num(f.gap_mean_m), K.POSITION_M: _num(ch.position_m),
                    K.VIBRATION_RMS_M: _num(f.vibration_rms_m),
                    K.VIBRATION_PEAK_M: _num(f.vibration_peak_m),
                    K.FORCE_USE_PCT: _num(f.force_use_pct),
                    K.CHANNEL_STATE: 'no data' if ch.stale else ch.state,
                    K.STALE: _flag(ch.stale), K.SAMPLES: str(f.samples),
                    K.HEALTH: str(h), K.HEALTH_NAME: HEALTH_NAMES[h]})))
        for node, (level, message) in sorted(self._node_levels().items()):
            h = health(level, message)
            arr.status.append(DiagnosticStatus(
                level=bytes([level]), name=K.node_status_name(node), hardware_id=node,
                message=message, values=_kv({K.HEALTH: str(h), K.HEALTH_NAME: HEALTH_NAMES[h]})))
        for a in listed:
            arr.status.append(DiagnosticStatus(
                level=bytes([a.severity]), name=K.alarm_status_name(a.source),
                hardware_id=a.source, message=a.message, values=_kv({
                    K.ALARM_SOURCE: a.source, K.ALARM_ACTIVE: _flag(a.active),
                    K.ALARM_ACKNOWLEDGED: _flag(a.acknowledged), K.ALARM_STATE: a.state,
                    K.ALARM_RAISED_S: _num(a.raised_s), K.ALARM_CHANGED_S: _num(a.changed_s)})))
        return arr

    def _node_levels(self) -> dict:
        """Per node (the part of a status name before ':'): worst level and its message."""
        out: dict = {}
        for item in self.aggregator.items.values():
            node = item.name.split(':', 1)[0].strip()
            level, message = item.effective_level, item.effective_message
            if node not in out or level > out[node][0]:
                out[node] = (level, message if level else 'OK')
        return out


def _control_flags(values: dict) -> tuple:
    """(vibration on, flatness on) from a controller channel's diagnostic values."""
    def flag(key, gain_key):
        if key in values:
            return values[key].lower() == 'true'
        try:
            return float(values[gain_key]) > 0.0
        except (KeyError, ValueError):
            return None
    return flag('vibration_control', 'k_ppf'), flag('flatness_control', 'k_int')


def main(args=None) -> int:
    return run_node('strip_status', StatusNode, args=args)


if __name__ == '__main__':
    raise SystemExit(main())
