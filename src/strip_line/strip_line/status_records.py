"""The line status and the aggregated diagnostics as plain records (no rclpy).

strip_status (status_node.py) feeds the core's LineStatus, Aggregator and AlarmTable and
publishes what this module makes of them: each :class:`Record` becomes one
diagnostic_msgs/DiagnosticStatus.  The key names are strip_ros_common.status_keys;
docs/status.md describes each.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field

from strip_model.diagnostics import CHECK_FUNCTION, HEALTH_NAMES, combine, health

from strip_ros_common import status_keys as K

OK, WARN, ERROR, STALE = 0, 1, 2, 3
CONTROL_PATH_GROUPS = ('/strip_line/controllers/', '/strip_line/plant/',
                       '/strip_line/scheduler/')


@dataclass
class Record:
    """One status: level 0-3 (OK, WARN, ERROR, STALE), its name, hardware id, message
    and key values (text)."""

    level: int
    name: str
    hardware_id: str
    message: str
    values: dict = field(default_factory=dict)


def num(value) -> str:
    """A float as a key value: 9 significant digits, 'nan' when unknown."""
    return 'nan' if value is None or not math.isfinite(value) else f'{value:.9g}'


def flag(value) -> str:
    return 'unknown' if value is None else ('true' if value else 'false')


def health_values(level: int, message: str = '') -> dict:
    h = health(level, message)
    return {K.HEALTH: str(h), K.HEALTH_NAME: HEALTH_NAMES[h]}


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


def control_flags(values: dict) -> tuple:
    """(vibration on, flatness on) from a controller channel's diagnostic values (the
    operator's mode; without it, from the gains; None: unknown)."""
    def one(key, gain_key):
        if key in values:
            return values[key].lower() == 'true'
        try:
            return float(values[gain_key]) > 0.0
        except (KeyError, ValueError):
            return None
    return (one(K.Controller.VIBRATION_CONTROL, K.Controller.K_PPF),
            one(K.Controller.FLATNESS_CONTROL, K.Controller.K_INT))


def controller_channel(name: str, hardware_id: str) -> int | None:
    """The channel of a controller's per-channel status ('actuator_N'), else None."""
    if not (name.startswith('strip_ppf_controller') and hardware_id.startswith('actuator_')):
        return None
    try:
        return int(hardware_id.rsplit('_', 1)[1])
    except ValueError:
        return None


def aggregate_records(aggregator) -> tuple[list[Record], Record]:
    """/diagnostics_agg (the groups, then every item by path) and the top-level state."""
    records = [Record(g.level, g.path, '', g.message, health_values(g.level, g.message))
               for g in aggregator.group_statuses()]
    for item in sorted(aggregator.items.values(), key=lambda i: i.path):
        values = dict(item.values)
        values.update(health_values(item.effective_level, item.effective_message))
        records.append(Record(item.effective_level, item.path, item.hardware_id,
                              item.effective_message, values))
    top = aggregator.toplevel_level()
    top_record = Record(top, 'toplevel_state', 'strip_line',
                        {OK: 'OK', WARN: 'Warning', ERROR: 'Error', STALE: 'Stale'}[top],
                        health_values(top))
    return records, top_record


def update_alarms(aggregator, alarms, line_time_s: float) -> None:
    """Every aggregated item's level into the alarm table; NE 107 'check function'
    (waiting for data, switched off) is no fault: no alarm."""
    for item in aggregator.items.values():
        level = item.effective_level
        if health(level, item.effective_message) == CHECK_FUNCTION:
            level = OK
        alarms.update(item.name, level, item.effective_message, line_time_s)


def node_levels(aggregator) -> dict:
    """Per node (the part of a status name before ':'): worst level and its message."""
    out: dict = {}
    for item in aggregator.items.values():
        node = item.name.split(':', 1)[0].strip()
        level, message = item.effective_level, item.effective_message
        if node not in out or level > out[node][0]:
            out[node] = (level, message if level else 'OK')
    return out


def line_state(snap, aggregator) -> str:
    """'starting', 'fault' or 'running': the control path's state (a stale HMI bridge or
    recorder is an alarm, not a line fault)."""
    loop = [i.effective_level for i in aggregator.items.values()
            if i.path.startswith(CONTROL_PATH_GROUPS)]
    if math.isnan(snap.line_time_s):
        return 'starting'
    if (loop and combine(loop) == ERROR) or any(ch.level == ERROR for ch in snap.channels):
        return 'fault'
    return 'running'


def line_records(snap, aggregator, alarms, now: float) -> list[Record]:
    """/strip/line_status: the line, each channel, each node, each listed alarm."""
    inp = snap.inputs
    top = aggregator.toplevel_level() if aggregator.items else STALE
    listed = alarms.listed()
    state = line_state(snap, aggregator)
    line = {
        K.LINE_TIME_S: num(snap.line_time_s), K.LINE_STATE: state,
        K.CONTROL_MODE: snap.mode, K.VIBRATION_CONTROL: flag(inp.vibration_control),
        K.FLATNESS_CONTROL: flag(inp.flatness_control), K.TENSION_N: num(inp.tension_n),
        K.WIDTH_M: num(inp.width_m), K.THICKNESS_M: num(inp.thickness_m),
        K.LINE_SPEED_M_S: num(inp.line_speed_m_s),
        K.K_PPF_N_PER_M: num(inp.k_ppf_n_per_m), K.K_CRIT_N_PER_M: num(inp.k_crit_n_per_m),
        K.MARGIN: num(inp.margin), K.BOW_M: num(snap.bow_m),
        K.BOW_DEVIATION_M: json.dumps([None if not math.isfinite(b) else round(b, 9)
                                       for b in snap.bow_deviation_m]),
        K.VIBRATION_RMS_M: num(snap.vibration_rms_m),
        K.REFERENCE_RMS_M: num(snap.reference_rms_m),
        K.REFERENCE_AT_S: num(snap.reference_at_s), K.OUTCOME_DB: num(snap.outcome_db),
        K.OUTCOME_PCT: num(snap.outcome_pct),
        K.ALARMS_ACTIVE: str(sum(a.active for a in listed)),
        K.ALARMS_UNACKNOWLEDGED: str(sum(not a.acknowledged for a in listed)),
        K.TOPLEVEL_LEVEL: str(top), **health_values(top),
        K.SOURCE_AGE_S: json.dumps({k: round(now - t, 3) for k, t in
                                    sorted(inp.updated_s.items())}),
    }
    records = [Record(min(top, ERROR) if top != STALE else STALE, K.LINE, 'strip_line',
                      f'{state}, control {snap.mode}', line)]
    for ch in snap.channels:
        f = ch.figures
        level = STALE if ch.stale else ch.level
        message = ('no trend block: ' + ch.message) if ch.stale else ch.message
        records.append(Record(level, K.channel_status_name(ch.channel),
                              f'actuator_{ch.channel}', message, {
                                  K.GAP_MEAN_M: num(f.gap_mean_m),
                                  K.POSITION_M: num(ch.position_m),
                                  K.VIBRATION_RMS_M: num(f.vibration_rms_m),
                                  K.VIBRATION_PEAK_M: num(f.vibration_peak_m),
                                  K.FORCE_USE_PCT: num(f.force_use_pct),
                                  K.CHANNEL_STATE: 'no data' if ch.stale else ch.state,
                                  K.CONTROL_MODE: ch.mode, K.STALE: flag(ch.stale),
                                  K.SAMPLES: str(f.samples),
                                  **health_values(level, message)}))
    for node, (level, message) in sorted(node_levels(aggregator).items()):
        records.append(Record(level, K.node_status_name(node), node, message,
                              health_values(level, message)))
    for a in listed:
        records.append(Record(a.severity, K.alarm_status_name(a.source), a.source, a.message, {
            K.ALARM_SOURCE: a.source, K.ALARM_ACTIVE: flag(a.active),
            K.ALARM_ACKNOWLEDGED: flag(a.acknowledged), K.ALARM_STATE: a.state,
            K.ALARM_RAISED_S: num(a.raised_s), K.ALARM_CHANGED_S: num(a.changed_s)}))
    return records
