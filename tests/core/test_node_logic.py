"""The nodes' logic in the core, without ROS: controller input supervision and fault /
resume rules, the plant's lockstep coordination and health levels, the scheduler's
gain-push policy, guard cap and health."""

import math

import numpy as np
import pytest
from strip_model.channel_supervision import InputSupervisor, SupervisedChannel, SupervisionRules
from strip_model.control import ChannelController, ChannelSettings
from strip_model.controller_schema import CONTROLLER_SCHEMA
from strip_model.health import ERROR, OK, WARN
from strip_model.plant_schema import PLANT_SCHEMA
from strip_model.plant_supervision import (LoopCoordinator, TensionMeter, late_loops_problem,
                                           parse_command, plant_config, plant_health,
                                           recording_missing)
from strip_model.guard import GuardSettings
from strip_model.schedule import GainSchedule, ScheduleSettings, StabilityLimits
from strip_model.schedule_supervision import (GainPush, GuardedSchedule, LinkState,
                                              guard_settings, schedule_health,
                                              schedule_settings, settings_problem)
from strip_model.scheduler_schema import SCHEDULER_SCHEMA

MS = 1_000_000
NOMINAL = 0.015


def supervisor(sim_time=False, n=2, k_int=10.0, **rules):
    chans = [SupervisedChannel(c, ChannelController(ChannelSettings(k_int=k_int)),
                               last_good_wall=0.0) for c in range(1, n + 1)]
    return InputSupervisor(chans, SupervisionRules(sim_time=sim_time,
                                                   waiting_reason='waiting', **rules))


def test_controller_answers_bad_and_stale_samples_with_zero_and_counts_them():
    sup = supervisor()
    a = sup.answer(1 * MS, [NOMINAL - 0.002, math.nan], 1 * MS, 0.001)
    assert a.efforts[0] != 0.0 and a.efforts[1] == 0.0
    ch1, ch2 = sup.channels
    assert ch2.counts['bad_samples'] == 1 and 'rejected gap nan' in ch2.last_problem
    a = sup.answer(2 * MS, [NOMINAL - 0.002, 0.5], 2 * MS, 0.002)  # 0.5 m: outside 0..30 mm
    assert a.efforts[1] == 0.0 and ch2.counts['bad_samples'] == 2
    stale = sup.answer(3 * MS, [NOMINAL - 0.002] * 2, 3 * MS + 25 * MS, 0.003)
    assert stale.efforts == [0.0, 0.0]
    assert all(ch.counts['stale_samples'] == 1 for ch in sup.channels)
    report = {ch.number: (level, message) for ch, level, message in sup.report()}
    assert report[1][0] == WARN and 'stale sample: stamp 25.0 ms' in report[1][1]
    assert report[2] == (WARN, 'stale sample: stamp 25.0 ms from the clock')
    sup.reported()
    sup.answer(4 * MS, [NOMINAL - 0.002] * 2, 4 * MS, 0.004)
    assert [level for _, level, _ in sup.report()] == [OK, OK]


def test_controller_duplicate_stamp_and_time_jump_back():
    sup = supervisor()
    first = sup.answer(5 * MS, [NOMINAL - 0.003] * 2, 5 * MS, 0.0)
    integrator = sup.channels[0].controller.integrator_n
    again = sup.answer(5 * MS, [NOMINAL - 0.001] * 2, 5 * MS, 0.0)
    assert again.duplicate and again.efforts == first.efforts
    assert sup.channels[0].controller.integrator_n == integrator  # no second step
    back = sup.answer(4 * MS, [NOMINAL - 0.003] * 2, 4 * MS, 0.0)
    assert not back.duplicate
    assert back.efforts == pytest.approx(first.efforts, abs=1e-12)  # from zero states again
    assert all(ch.counts['time_resets'] == 1 for ch in sup.channels)
    assert sup.events[-1][0] == 'warning' and 'jumped back by 0.001000 s' in sup.events[-1][1]


def test_controller_input_timeout_faults_and_restarts_from_zero_in_real_time():
    sup = supervisor(input_timeout_s=0.1, k_int=5000.0)
    for k in range(1, 50):
        sup.answer(k * MS, [NOMINAL - 0.002] * 2, k * MS, k * 1e-3)
    assert sup.expire(0.1) is None  # 51 ms since the last good sample
    fault = sup.expire(0.2)
    assert fault.numbers == [1, 2] and fault.zero_command
    ch = sup.channels[0]
    assert ch.faulted and ch.controller.integrator_n == 0.0 and ch.controller.force_n == 0.0
    assert ch.level_now() == ERROR and ch.message(ERROR).startswith('input timeout')
    assert sup.events[-1] == ('error', 'channels [1, 2]: input timeout: no good gap sample '
                              'for more than 0.1 s; output zero')
    # good data again: the fault is latched (output zero) until the operator's reset
    a = sup.answer(300 * MS, [NOMINAL - 0.002] * 2, 300 * MS, 0.3)
    assert a.efforts == [0.0, 0.0] and not a.recovered and ch.faulted and ch.latched
    assert sup.events[-1][0] == 'warning' and 'latched' in sup.events[-1][1]
    assert ch.level_now() == ERROR and 'reset_faults to resume' in ch.message(ERROR)
    assert sup.expire(0.35) is None  # alive again: not faulted a second time
    a = sup.answer(301 * MS, [NOMINAL - 0.002] * 2, 301 * MS, 0.301)
    assert a.efforts == [0.0, 0.0]
    result = sup.reset_faults()
    assert result.success and result.changed and 'channels [1, 2] reset' in result.message
    assert not ch.faulted and not ch.latched
    a = sup.answer(302 * MS, [NOMINAL - 0.002] * 2, 302 * MS, 0.302)
    # from zero states: the first step of a fresh controller
    fresh = ChannelController(ChannelSettings(k_int=5000.0))
    assert a.efforts[0] == pytest.approx(fresh.step(0.002, 1e-3))
    assert sup.expire(0.35) is None


def test_controller_without_latch_restarts_by_itself():
    sup = supervisor(input_timeout_s=0.1, k_int=5000.0, latch_faults=False)
    for k in range(1, 50):
        sup.answer(k * MS, [NOMINAL - 0.002] * 2, k * MS, k * 1e-3)
    assert sup.expire(0.2).numbers == [1, 2]
    a = sup.answer(300 * MS, [NOMINAL - 0.002] * 2, 300 * MS, 0.3)
    assert a.recovered and not sup.channels[0].faulted
    assert '(from zero states)' in sup.events[-1][1]
    fresh = ChannelController(ChannelSettings(k_int=5000.0))
    assert a.efforts[0] == pytest.approx(fresh.step(0.002, 1e-3))


def test_controller_under_sim_time_keeps_states_across_a_wall_pause():
    sup = supervisor(sim_time=True, input_timeout_s=0.05, k_int=5000.0)
    for k in range(1, 50):
        sup.answer(k * MS, [NOMINAL - 0.002] * 2, k * MS, 0.0)
    held = sup.channels[0].controller.integrator_n
    fault = sup.expire(10.0)  # the plant paused on the wall clock
    assert fault.numbers == [1, 2] and not fault.zero_command
    assert sup.channels[0].controller.integrator_n == held  # kept under simulated time
    sup.answer(50 * MS, [NOMINAL - 0.002] * 2, 50 * MS, 10.0)
    assert 'states kept' in sup.events[-1][1]
    assert abs(sup.channels[0].controller.integrator_n) > abs(held)  # went on integrating
    # a simulated gap longer than the timeout (samples lost, not a paused plant) latches
    for ch in sup.channels:
        ch.last_good_wall = 0.0
    sup.expire(20.0)
    a = sup.answer(200 * MS, [NOMINAL - 0.002] * 2, 200 * MS, 20.0)
    assert a.efforts == [0.0, 0.0] and all(ch.latched for ch in sup.channels)
    assert sup.reset_faults().success
    assert sup.answer(201 * MS, [NOMINAL - 0.002] * 2, 201 * MS, 20.0).efforts[0] != 0.0


def test_controller_under_sim_time_latches_a_sensor_fault_however_short_in_sim_time():
    """Lockstep on a loaded machine: 1 s of wall time can be 0.3 s of line time; a sensor
    that sent rejected readings until the wall-clock timeout is a fault, not a pause."""
    sup = supervisor(sim_time=True, input_timeout_s=1.0, k_int=5000.0)
    for k in range(1, 50):
        sup.answer(k * MS, [NOMINAL - 0.002] * 2, k * MS, 0.0)
    for k in range(50, 350):  # channel 2 reads NaN for 0.3 s of line time
        sup.answer(k * MS, [NOMINAL - 0.002, math.nan], k * MS, 1.4)
    fault = sup.expire(1.5)
    assert fault.numbers == [2]
    ch2 = sup.channels[1]
    refused = sup.reset_faults()  # the data is still bad: nothing reset
    assert not refused.success and 'channel 2: gap data still bad' in refused.message
    assert ch2.faulted and not ch2.latched
    a = sup.answer(350 * MS, [NOMINAL - 0.002] * 2, 350 * MS, 1.5)
    assert a.efforts[1] == 0.0 and ch2.latched and a.efforts[0] != 0.0
    # the other channel went on controlling all along; the reset brings channel 2 back
    assert sup.reset_faults().success
    assert sup.answer(351 * MS, [NOMINAL - 0.002] * 2, 351 * MS, 1.5).efforts[1] != 0.0


def _run(sup, k0, k1, gap_m, wall=0.0):
    out = []
    for k in range(k0, k1):
        w = gap_m(k) if callable(gap_m) else gap_m
        out.append(sup.answer(k * MS, [w] * len(sup.channels), k * MS, wall).efforts)
    return np.array(out)


def test_vibration_control_off_removes_the_ppf_force_within_the_transfer_time():
    """Issue 11: off removes the PPF part within 100 ms of line time; with flatness off
    too the force is zero; on brings it back bumplessly."""
    sup = supervisor(n=1, k_int=5000.0, mode_transfer_time_s=0.05)
    sup.channels[0].controller.configure(k_ppf=2000.0)
    ch = sup.channels[0].controller

    def gap(k):
        return NOMINAL - 0.001 - 0.0005 * math.sin(2 * math.pi * 5.0 * k * 1e-3)
    _run(sup, 1, 2000, gap)
    before = ch.ppf_force_n
    assert abs(before) > 0.1
    result = sup.set_vibration_control(False)
    assert result.success and result.changed and 'vibration control off' in result.message
    forces = _run(sup, 2000, 2100, gap)
    assert ch.ppf_force_n == 0.0 and ch.ppf_weight == 0.0  # gone within 50 ms (< 100 ms)
    steps = np.abs(np.diff(forces[:, 0]))
    assert steps.max() < 0.2 * abs(before) + 0.05  # a ramp, no step
    assert not sup.set_vibration_control(False).changed  # already off: accepted, no-op
    assert sup.set_flatness_control(False).success
    forces = _run(sup, 2100, 2200, gap)
    assert forces[-1, 0] == 0.0 and ch.integrator_n == 0.0
    assert sup.channels[0].mode_text().startswith('control off')
    # on again: the PPF force comes back at the filter's present value, as a ramp
    assert sup.set_vibration_control(True).changed
    forces = _run(sup, 2200, 2300, gap)
    assert abs(forces[0, 0]) < 0.05 * 2000.0 * 0.0015  # starts from zero force
    assert np.abs(np.diff(forces[:, 0])).max() < 0.1
    assert ch.ppf_weight == 1.0
    assert abs(forces[-1, 0] - ch.ppf_force_n - ch.integrator_n) < 1e-9  # all of it again
    assert sup.set_flatness_control(True).success and ch.flatness_on
    assert sup.channels[0].mode_text() == 'controlling'


def test_enabling_a_channel_whose_sensor_is_faulted_is_refused_and_changes_nothing():
    sup = supervisor(input_timeout_s=0.1)
    _run(sup, 1, 50, NOMINAL - 0.001, wall=0.0)
    assert sup.set_vibration_control(False).success
    for k in range(50, 100):
        sup.answer(k * MS, [NOMINAL - 0.001, math.nan], k * MS, 0.15)
    assert sup.expire(0.2).numbers == [2]
    refused = sup.set_vibration_control(True)
    assert not refused.success and not refused.changed
    assert 'channel 2: sensor faulted' in refused.message and 'reset_faults' in refused.message
    assert not any(ch.controller.vibration_on for ch in sup.channels)  # nothing changed
    assert sup.set_flatness_control(False).success  # switching off is always allowed
    assert not sup.set_flatness_control(True).success
    assert sup.reset_faults().success is False  # data still bad
    sup.answer(100 * MS, [NOMINAL - 0.001] * 2, 100 * MS, 0.2)
    assert sup.reset_faults().success
    assert sup.set_vibration_control(True).success and sup.set_flatness_control(True).success
    assert sup.reset_faults().message.startswith('no latched fault')


def test_controller_levels_before_data_and_when_saturated():
    sup = supervisor()
    assert [sup.channels[0].level_now()] == [WARN]
    fault = sup.deadline_missed('no gap sample within the DDS deadline')
    assert fault.numbers == [1, 2] and not fault.zero_command  # nothing was applied
    assert sup.channels[0].fault_reason == 'waiting' and sup.channels[0].level_now() == WARN
    assert all(ch.counts['deadline_missed'] == 1 for ch in sup.channels)
    sat = supervisor(n=1)
    sat.channels[0].controller.configure(k_ppf=50000.0, force_limit_n=1.0)
    for k in range(1, 200):
        sat.answer(k * MS, [NOMINAL - 0.009], k * MS, 0.0)
    (_, level, message), = sat.report()
    assert level == WARN and message == 'output saturated at +-1 N'


def test_plant_parse_command_rejects_unknown_names_and_missing_efforts():
    index = {f'actuator_{i + 1}': i for i in range(5)}
    assert parse_command(['actuator_2', 'bogus', 'actuator_5'], [1.0, 2.0], index) == \
        ([2], [1.0], 2)


def test_lockstep_waits_resends_declares_dead_and_revives():
    loop = LoopCoordinator(5, [1, 2, 3])
    loop.sample_sent(0, wall=10.0)
    assert loop.lockstep_action(10.001, 10.0, 10.0, 1.0, 0.02) == 'wait'
    assert loop.lockstep_action(10.03, 10.0, 10.0, 1.0, 0.02) == 'resend'
    assert loop.answer(0, [1, 2], wall=10.004) == []
    assert loop.missing() == [3] and not loop.all_answered()
    assert loop.lockstep_action(11.5, 10.0, 11.49, 1.0, 0.02) == 'dead'
    assert loop.declare_dead() == [3] and loop.live() == [1, 2]
    assert loop.lockstep_action(11.5, 10.0, 11.49, 1.0, 0.02) == 'step'
    loop.stepped()
    loop.sample_sent(1 * MS, wall=11.6)
    assert loop.from_future(2 * MS) and not loop.from_future(1 * MS)
    assert loop.answer(1 * MS, [3], wall=11.601) == [3]  # answers again: live
    assert loop.live() == [1, 2, 3] and loop.missing() == [1, 2]
    loop.answer(1 * MS, [1, 2], wall=11.7)  # same sample again: no second latency
    loop.stepped()
    stats = loop.period()
    assert stats.samples == 2 and stats.closed == 2  # both closed for the channels live then
    assert stats.latency_max_us == pytest.approx(4000.0)
    assert stats.latency_p50_us == pytest.approx(2500.0)
    loop.new_period()
    assert loop.period().samples == 0 and math.isnan(loop.period().closed_pct)


def test_recording_gate_needs_every_publisher_matched_and_heard_where_asked():
    need = {'/gaps': (1, True), '/cmd': (2, True), '/truth': (1, False)}
    assert recording_missing(None, need) == ['(no recorder status yet)']
    assert recording_missing({}, need) == ['/gaps', '/cmd', '/truth']
    # matched but silent: a best-effort writer may not send to the reader yet
    assert recording_missing({'/gaps': (1, False), '/cmd': (2, True), '/truth': (1, False)},
                             need) == ['/gaps']
    # one of two controllers matched
    assert recording_missing({'/gaps': (1, True), '/cmd': (1, True), '/truth': (1, False)},
                             need) == ['/cmd']
    assert recording_missing({'/gaps': (1, True), '/cmd': (3, True), '/truth': (1, True),
                              '/other': (0, False)}, need) == []


def test_recorder_streams_parsed_from_its_status_values():
    from strip_ros_common.status_keys import Recorder, recorder_streams
    values = {Recorder.PUBLISHERS_PREFIX + '/a': '2', Recorder.HEARD_PREFIX + '/a': 'true',
              Recorder.PUBLISHERS_PREFIX + '/b': '1', Recorder.PUBLISHERS_PREFIX + '/c': 'x',
              'received': '10'}
    assert recorder_streams(values) == {'/a': (2, True), '/b': (1, False)}


def test_plant_health_levels_worst_first():
    assert plant_health('channel 2 touched the +z magnet', {1}, [3], True, 'x', 'y') == \
        (ERROR, 'contact fault: channel 2 touched the +z magnet')
    assert plant_health(None, {4, 1}, [3], True, '', '') == \
        (ERROR, 'no answer from channel(s) 1 4')
    assert plant_health(None, set(), [3, 5], True, 'x', '') == \
        (WARN, 'command timeout on channel(s) 3 5')
    assert plant_health(None, set(), [3], False, '', '') == (OK, 'running')  # before a step
    assert plant_health(None, set(), [3], True, '', '', 'no stable gain: x') == \
        (WARN, 'no stable gain: x')
    assert plant_health(None, set(), [], True, 'rejected tension', '') == \
        (WARN, 'rejected tension')


def test_late_loops_only_in_real_time_below_the_share():
    loop = LoopCoordinator(5, [1])
    for k in range(20):
        loop.sample_sent(k * MS, wall=float(k))
        if k % 2:
            loop.answer(k * MS, [1], wall=k + 0.5)
        loop.stepped()
    stats = loop.period()
    assert stats.closed_pct == 50.0
    text = late_loops_problem('realtime', stats, True, 99.0)
    assert 'only 50.0 % of loops closed' in text and 'p99' in text
    assert late_loops_problem('lockstep', stats, True, 99.0) == ''
    assert late_loops_problem('realtime', stats, True, 40.0) == ''
    assert late_loops_problem('realtime', stats, False, 99.0) == ''  # nobody answered yet


def test_tension_meter_publishes_first_on_change_and_every_period():
    meter = TensionMeter(period_ns=1000 * MS)
    assert meter.due(5884.0, 0)  # the first sample
    assert not any(meter.due(5884.0, k * MS) for k in range(1, 1000))
    assert meter.due(5884.0, 1000 * MS)  # a period later, unchanged
    assert meter.due(7845.3, 1001 * MS)  # a change at once
    assert not meter.due(math.nan, 1002 * MS) and meter.sent == (7845.3, 1001 * MS)
    plc = TensionMeter(period_ns=0)  # on a change only
    assert [plc.due(v, k * MS) for k, v in enumerate([1.0, 1.0, 1.0, 2.0, 2.0, 1.0])] == [
        True, False, False, True, False, True]
    assert not plc.due(1.0, 10 ** 12) and plc.published == 3
    with pytest.raises(ValueError, match='period'):
        TensionMeter(-1)


def test_plant_config_from_the_schema_defaults():
    config, settings = plant_config(PLANT_SCHEMA.defaults())
    assert config.force_limit_n == 180.0 and config.strip.width_m == 1.2
    assert settings.eccentricity_enabled and settings.sensor_offset_m == (0.0,) * 5
    wide = dict(PLANT_SCHEMA.defaults(), **{'strip.width_m': 1.8})
    config, _ = plant_config(wide)
    assert config.eccentricity_x_m[-1] == pytest.approx(1.8)  # default points span it


def test_controller_schema_builds_channel_settings():
    values = CONTROLLER_SCHEMA.defaults()
    rules = SupervisionRules.from_values(values, sim_time=True, waiting_reason='w')
    assert rules.input_timeout_s == 0.1 and rules.sim_time


def test_gain_push_cuts_at_once_paces_rises_and_resyncs():
    push = GainPush(update_period_s=0.1, resync_period_s=2.0, request_timeout_s=3.0)
    link = LinkState('/c')
    assert push.due(link, 2000.0, now=0.0, falling=False)  # nothing known: send
    push.sent(link, 2000.0, 0.0)
    assert not push.due(link, 2100.0, now=0.05, falling=False)  # reply in flight
    assert push.due(link, 1500.0, now=0.05, falling=True)  # a cut never waits
    push.sent(link, 1500.0, 0.05)
    assert push.replied(link, 1500.0, True) == '' and link.acked == 1500.0
    assert not push.due(link, 1600.0, now=0.1, falling=False)  # paced: 50 ms since
    assert push.due(link, 1600.0, now=0.16, falling=False)
    push.sent(link, 1600.0, 0.16)
    push.replied(link, 1600.0, True)
    assert not push.due(link, 1600.0, now=1.0, falling=False)  # acknowledged, same gain
    assert push.due(link, 1600.0, now=2.2, falling=False)  # resync
    push.sent(link, 1600.0, 2.2)
    push.replied(link, 1600.0, True)
    # a rise right after a resync goes at once: only new gains pace the next one
    assert push.due(link, 1700.0, now=2.21, falling=False)
    push.sent(link, 1700.0, 2.21)
    push.replied(link, 1700.0, True)
    assert not push.due(link, 1800.0, now=2.25, falling=False)
    assert push.due(link, 1800.0, now=2.31, falling=False)
    push.sent(link, 1700.0, 4.3)  # a resync
    assert not push.overdue(link, 7.0) and push.overdue(link, 7.4)
    assert link.pending is None and 'no reply to set k_ppf within 3 s' in link.last_error
    assert not push.available(link, ready=False) and 'not available' in link.last_error
    assert push.available(link, ready=True) and link.last_error == ''  # there again
    error = push.replied(link, 9.0, False, 'k_ppf out of range')
    assert error == '/c rejected k_ppf=9.0: k_ppf out of range' and link.acked == 1700.0


@pytest.fixture(scope='module')
def limits():
    return StabilityLimits(10.0)


def test_guarded_schedule_caps_on_a_trip_until_reset(limits):
    sched = GainSchedule(ScheduleSettings(rise_hold_s=0.0), limits=limits)
    guarded = GuardedSchedule(sched, GuardSettings(excursion_limit_m=5e-3))
    before = sched.k_applied
    assert guarded.observe([0.0] * 5, 0.0) is None
    trip, gain, cap = guarded.observe([0.0, 6e-3, 0.0, 0.0, 0.0], 0.001)
    assert trip.channel == 2 and gain == before and cap == pytest.approx(0.25 * before)
    assert sched.k_applied == pytest.approx(cap) and sched.event.startswith('GUARD TRIP')
    guarded.set_guard_settings(GuardSettings(excursion_limit_m=8e-3))
    assert guarded.tripped  # new thresholds keep the latch
    level, message = schedule_health(sched.decision(), guarded.guard.trip, [])
    assert level == ERROR and message.startswith('GUARD TRIPPED')
    assert guarded.reset() == trip.reason and not guarded.tripped and sched.cap is None
    assert guarded.reset() is None
    sched.advance(0.5)
    assert cap < sched.k_applied < before  # rises at the limited rate


def test_schedule_health_no_stable_gain_and_warnings(limits):
    sched = GainSchedule(ScheduleSettings(), limits=limits)
    assert schedule_health(sched.decision(), None, ['', ''])[0] == OK
    assert schedule_health(sched.decision(), None, ['coil rejected: x', ''])== \
        (WARN, 'coil rejected: x')
    k_crit = sched.decision().k_crit
    sched.set_settings(ScheduleSettings(magnet_negative_stiffness_n_per_m=k_crit + 1.0))
    level, message = schedule_health(sched.decision(), None, [])
    assert level == ERROR and message.startswith('no stable gain') and sched.k_applied == 0.0


def test_scheduler_settings_from_values():
    values = SCHEDULER_SCHEMA.defaults()
    assert schedule_settings(values).magnet_negative_stiffness_n_per_m == 0.0
    magnet = dict(values, actuator_model='electromagnet')
    assert schedule_settings(magnet).magnet_negative_stiffness_n_per_m == \
        pytest.approx(563.3, abs=0.05)
    assert guard_settings(values) == GuardSettings()
    held = dict(magnet, magnet_static_force_n=1000.0, magnet_nominal_gap_m=0.002)
    assert 'magnet_negative_stiffness_n_per_m' in settings_problem(held)
    assert settings_problem(values) == ''
    assert np.isfinite(schedule_settings(values).margin)


def test_stability_limits_report_only_what_was_computed(limits):
    """StabilityLimits.cached: the scheduler applies a cached limit at once, without the
    worker thread; anything else is a miss."""
    from strip_model.params import StripParameters
    params = StripParameters()
    tension = 9876.0
    assert limits.cached(params, tension) is None
    lim = limits.limit(params, tension)
    assert limits.cached(params, tension + 3.0) is lim  # the same 10 N grid point
    assert limits.cached(params, tension + 10.0) is None
    assert limits.quick(params)  # its model is built
    assert not limits.quick(StripParameters(thickness_m=0.9e-3))
