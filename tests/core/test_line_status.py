"""Line status and diagnostics core (strip_model.line_status, strip_model.diagnostics)."""

import math

import numpy as np
import pytest

from strip_model import diagnostics as D
from strip_model.line_status import (ChannelWindow, LineStatus, LineStatusSettings,
                                     TrendBuffer, bow_deviation, outcome, signed_extreme)

T = 0.001


def test_trend_buffer_blocks_of_exact_size():
    buf = TrendBuffer(4)
    full = [buf.add(i * T, 0.015 + i, -i) for i in range(4)]
    assert full == [False, False, False, True]
    start, g, f = buf.take()
    assert start == 0.0 and list(g) == [0.015, 1.015, 2.015, 3.015] and list(f) == [0, -1, -2, -3]
    assert buf.count == 0 and math.isnan(buf.start_s)
    with pytest.raises(ValueError, match='block_samples'):
        TrendBuffer(0)


def test_window_rms_peak_mean_of_a_sine_about_its_offset():
    w = ChannelWindow(1000)
    t = np.arange(2000) * T
    gaps = 0.015 + 0.002 + 1e-4 * np.sin(2 * np.pi * 5 * t)   # 5 Hz, 0.1 mm, offset 2 mm
    forces = 90.0 * np.sin(2 * np.pi * 5 * t)
    for k in range(0, 2000, 100):
        w.extend(t[k], T, gaps[k:k + 100], forces[k:k + 100])
    fig = w.figures(force_limit_n=180.0)
    assert fig.samples == 1000
    assert fig.vibration_rms_m == pytest.approx(1e-4 / math.sqrt(2), rel=1e-6)
    assert fig.vibration_peak_m == pytest.approx(1e-4, rel=1e-3)
    assert fig.gap_mean_m == pytest.approx(0.017, abs=1e-9)
    assert fig.force_use_pct == pytest.approx(50.0, rel=1e-3)


def test_window_slides_and_ignores_rejected_samples():
    w = ChannelWindow(10)
    w.extend(0.0, T, np.full(10, 0.010), np.zeros(10))
    w.extend(0.010, T, np.array([0.020] * 5 + [np.nan] * 5), np.zeros(10))
    fig = w.figures(180.0)
    assert fig.samples == 5 and fig.gap_mean_m == pytest.approx(0.020)
    w.extend(0.0, T, np.full(3, 0.012), np.zeros(3))   # time went back: fresh window
    assert w.figures(180.0).samples == 3
    w.extend(1.0, T, np.full(10, np.nan), np.zeros(10))  # a failed sensor: all rejected
    fig = w.figures(180.0)
    assert fig.samples == 0 and math.isnan(fig.vibration_rms_m) and fig.force_use_pct == 0.0


def test_bow_is_the_deviation_from_the_straight_line():
    x = np.array([-0.5, -0.25, 0.0, 0.25, 0.5])
    tilt = 0.3e-3 * x + 0.1e-3                       # a tilted, shifted strip has no bow
    assert np.allclose(bow_deviation(x, tilt), 0.0, atol=1e-15)
    bow = 1e-3 * (1 - (x / 0.5) ** 2)                # parabola, 1 mm at the centre
    dev = bow_deviation(x, tilt + bow)
    assert dev == pytest.approx([0, 0.75e-3, 1e-3, 0.75e-3, 0], abs=1e-12)
    assert signed_extreme(-dev) == pytest.approx(-1e-3)
    dev = bow_deviation(x, [np.nan, *(tilt + bow)[1:]])   # an edge missing: next one in
    assert np.isnan(dev[0]) and dev[1] == pytest.approx(0) and dev[2] > 0
    assert np.all(np.isnan(bow_deviation(x, [np.nan, np.nan, np.nan, 0, 0.1])))


def test_outcome_db_and_percent():
    db, pct = outcome(1e-5, 1e-4)
    assert db == pytest.approx(-20.0) and pct == pytest.approx(90.0)
    assert all(math.isnan(v) for v in outcome(1e-5, math.nan))


def _feed(status, channel_amp, t0, seconds, received):
    t = t0 + np.arange(int(seconds / T)) * T
    for k in range(0, t.size, 100):
        for c, amp in channel_amp.items():
            g = 0.015 + amp * np.sin(2 * np.pi * 5 * t[k:k + 100])
            status.add_block(c, t[k], g, np.zeros(g.size), received)
    return t[-1] + T


def test_reference_is_taken_with_vibration_control_off_and_the_outcome_follows():
    st = LineStatus(LineStatusSettings(window_s=0.4))
    st.set_value('vibration_control', True, 0.0)
    t = _feed(st, {c: 1e-5 for c in range(1, 6)}, 0.0, 1.0, received=1.0)
    assert math.isnan(st.reference_rms_m)                   # never off yet
    st.set_value('vibration_control', False, 1.0)
    t = _feed(st, {c: 1e-4 for c in range(1, 6)}, t, 0.3, received=1.3)
    assert math.isnan(st.reference_rms_m)                   # window not yet all control-off
    t = _feed(st, {c: 1e-4 for c in range(1, 6)}, t, 0.5, received=1.8)
    assert st.reference_rms_m == pytest.approx(1e-4 / math.sqrt(2), rel=1e-3)
    snap = st.snapshot(1.8)
    assert math.isnan(snap.outcome_db) and snap.mode == 'unknown'
    st.set_value('vibration_control', True, 1.8)
    st.set_value('flatness_control', True, 1.8)
    _feed(st, {c: 1e-5 for c in range(1, 6)}, t, 1.0, received=2.8)
    snap = st.snapshot(2.8)
    assert snap.mode == 'vibration+flatness'
    assert snap.outcome_db == pytest.approx(-20.0, abs=0.05)
    assert snap.outcome_pct == pytest.approx(90.0, abs=0.1)


def test_stale_channel_is_left_out_of_the_overall_figure():
    st = LineStatus(LineStatusSettings(stale_after_s=0.5))
    _feed(st, {1: 1e-4, 2: 1e-5, 3: 1e-5, 4: 1e-5, 5: 1e-5}, 0.0, 1.0, received=0.0)
    _feed(st, {2: 1e-5, 3: 1e-5, 4: 1e-5, 5: 1e-5}, 1.0, 1.0, received=1.0)
    snap = st.snapshot(1.0)
    assert snap.channels[0].stale and not snap.channels[1].stale
    assert snap.vibration_rms_m == pytest.approx(1e-5 / math.sqrt(2), rel=1e-3)
    with pytest.raises(ValueError, match='channel 7'):
        st.add_block(7, 0.0, [0.015], [0.0], 0.0)
    with pytest.raises(ValueError, match='unknown line value'):
        st.set_value('speed', 1.0, 0.0)


def test_settings_are_validated():
    with pytest.raises(ValueError, match='actuator offsets'):
        LineStatusSettings(channels=(1, 2), actuator_offsets_m=(0.0,))
    with pytest.raises(ValueError, match='window_s'):
        LineStatusSettings(window_s=math.nan)


def test_health_follows_ne107():
    assert D.health(D.OK) == D.NORMAL == 0
    assert D.health(D.ERROR, 'input timeout') == D.FAILURE == 1
    assert D.health(D.STALE) == D.FAILURE
    assert D.health(D.WARN, 'waiting for gap samples on /strip/gaps') == D.CHECK_FUNCTION == 2
    assert D.health(D.WARN, 'output saturated at +-180 N') == D.OFF_SPEC == 3
    assert D.health(D.WARN, 'rejected gap nan m') == D.MAINTENANCE_REQUIRED == 4


def test_aggregator_groups_by_path_and_judges_staleness():
    agg = D.Aggregator(stale_after_s=2.0)
    agg.update('strip_ppf_controller: channel 1', D.OK, 'controlling', 'actuator_1', {}, 0.0)
    agg.update('strip_ppf_controller: channel 2', D.OK, 'controlling', 'actuator_2', {}, 0.0)
    agg.update('strip_sim: plant', D.OK, 'running', 'strip_sim', {}, 0.0)
    agg.update('somebody else', D.WARN, 'hm', '', {}, 0.0)
    assert agg.refresh(0.5) is False
    assert agg.items['strip_sim: plant'].path == '/strip_line/plant/strip_sim: plant'
    assert agg.items['somebody else'].path == '/strip_line/other/somebody else'
    groups = {g.path: g for g in agg.group_statuses()}
    assert groups['/strip_line/controllers'].level == D.OK
    assert groups['/strip_line/other'].level == D.WARN
    assert agg.toplevel_level() == D.WARN
    # a change to ERROR asks for publication at once, once
    agg.update('strip_ppf_controller: channel 2', D.ERROR, 'input timeout', 'actuator_2', {},
               1.0)
    assert agg.refresh(1.0) is True and agg.refresh(1.1) is False
    assert agg.toplevel_level() == D.ERROR
    assert agg.health_of('strip_ppf_controller: channel 2') == D.FAILURE
    # channel 1 not reported for > 2 s: stale; a group partly stale is ERROR
    agg.update('strip_ppf_controller: channel 2', D.OK, 'controlling', 'actuator_2', {}, 2.9)
    agg.update('strip_sim: plant', D.OK, 'running', 'strip_sim', {}, 2.9)
    agg.update('somebody else', D.OK, 'fine', '', {}, 2.9)
    agg.refresh(3.0)
    assert agg.items['strip_ppf_controller: channel 1'].effective_level == D.STALE
    groups = {g.path: g for g in agg.group_statuses()}
    assert groups['/strip_line/controllers'].level == D.ERROR
    assert 'stale' in groups['/strip_line/controllers'].message
    assert groups['/strip_line/plant'].level == D.OK
    assert D.combine([D.STALE, D.STALE]) == D.STALE


def test_alarm_table_isa_18_2():
    tab = D.AlarmTable()
    tab.update('ch1', D.WARN, 'saturated', 1.0)
    (a,) = tab.listed()
    assert a.active and not a.acknowledged and a.state == 'active, unacknowledged'
    assert tab.acknowledge(2.0) == 1 and tab.acknowledge(2.1) == 0
    tab.update('ch1', D.ERROR, 'input timeout', 3.0)      # worse: unacknowledged again
    assert not tab.listed()[0].acknowledged and tab.listed()[0].severity == D.ERROR
    tab.update('ch1', D.OK, 'controlling', 4.0)          # cleared but not acknowledged
    assert tab.listed()[0].state == 'cleared, unacknowledged'
    tab.acknowledge(5.0)
    assert tab.listed() == []
    tab.update('ch2', D.WARN, 'x', 6.0)
    tab.acknowledge(6.5)
    tab.update('ch2', D.OK, 'ok', 7.0)                   # acknowledged and cleared: gone
    assert tab.listed() == []


def test_status_records_line_state_channels_nodes_and_alarms():
    from strip_line import status_records as R

    from strip_ros_common import status_keys as K
    assert R.controller_channel('strip_ppf_controller: channel 3', 'actuator_3') == 3
    assert R.controller_channel('strip_sim: plant', 'actuator_3') is None
    assert R.controller_channel('strip_ppf_controller: channel x', 'actuator_x') is None
    assert R.channel_state(D.ERROR, 'input timeout') == 'faulted'
    assert R.channel_state(D.OK, 'vibration control switched off') == 'off'
    assert R.channel_state(D.WARN, 'waiting for gap samples') == 'waiting'
    # the operator's mode first, else the gains, else unknown
    assert R.control_flags({K.Controller.VIBRATION_CONTROL: 'False',
                            K.Controller.K_PPF: '2000', K.Controller.K_INT: '0'}) == (
        False, False)
    assert R.control_flags({K.Controller.K_PPF: '2000'}) == (True, None)
    st = LineStatus(LineStatusSettings(window_s=0.4))
    agg, alarms = D.Aggregator(stale_after_s=2.0), D.AlarmTable()
    assert R.line_state(st.snapshot(0.0), agg) == 'starting'
    _feed(st, {c: 1e-5 for c in range(1, 6)}, 0.0, 1.0, received=1.0)
    agg.update('strip_sim: plant', D.OK, 'running', 'strip_sim', {}, 1.0)
    agg.update('strip_ppf_controller: channel 2', D.ERROR, 'input timeout', 'actuator_2', {},
               1.0)
    agg.refresh(1.0)
    R.update_alarms(agg, alarms, 1.0)
    records = R.line_records(st.snapshot(1.0), agg, alarms, 1.0)
    by_name = {r.name: r for r in records}
    line = by_name[K.LINE]
    assert line.values[K.LINE_STATE] == 'fault' and line.level == D.ERROR
    assert [K.channel_status_name(c) in by_name for c in range(1, 6)] == [True] * 5
    assert by_name[K.node_status_name('strip_ppf_controller')].level == D.ERROR
    assert by_name[K.node_status_name('strip_sim')].message == 'OK'
    alarm = by_name[K.alarm_status_name('strip_ppf_controller: channel 2')]
    assert alarm.values[K.ALARM_ACTIVE] == 'true' and alarm.values[K.ALARM_ACKNOWLEDGED] == 'false'
    assert all(isinstance(v, str) for r in records for v in r.values.values())
    groups, top = R.aggregate_records(agg)
    assert top.level == D.ERROR and top.message == 'Error'
    assert {r.name: r.level for r in groups}['/strip_line/controllers'] == D.ERROR
