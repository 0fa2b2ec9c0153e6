"""Whole graph with the gain scheduler (lockstep): gain transport on tension steps (3) and
the instability guard against a plant whose true limit is below the scheduler's (7).

The plant has the electromagnet pair with a 0.53 A bias: k_neg = 374 N/m, so its true
limit at 600 kgf is K_crit - k_neg = 2126 N/m, 15 % below the 2500 N/m of the ideal
model the scheduler is told.  At margin 0.8 the loop is still stable (2000 N/m); at
margin 0.95 (2375 N/m) it diverges and the guard must stop it before contact.

The guard's excursion limit is set to 4 mm here (default 6 mm): on a loaded machine the
divergence was irregular, the growth test did not trip, and after the 6 mm excursion
trip the strip's speed and the magnets' negative stiffness (2.5 times its central value
at 6 mm, 2 k_m i_b^2 (1/g_top^3 + 1/g_bot^3)) carried it onto the magnet 0.1 s after the
cut.  With magnets the limit must leave room to stop.

The probe is the line's tension source here, as the OPC UA server is with
``line.tension_source: opcua``: it publishes the tension on /strip/tension_true (the
plant follows it) and on /strip/tension (the scheduler's reading) at once, and the
plant's own meter is off (``tension_reading.publish: false``).  These tests time the gain
from the moment the scheduler is told; through the plant's meter a step would reach the
scheduler only after the plant has taken it, one more hop whose delay in simulated time
grows with the machine's load.  A step down is told to the scheduler first and taken by
the plant once the lower gain is on the controllers, as on a line whose tension falls
over seconds while the reading follows it: a step taken at once would leave the high
gain on the slack strip for the transport's latency.  At 1300 -> 600 kgf that is
4112 N/m on a strip whose limit is now 2126 N/m, and `strip-line simulate` of this line
with the fall told 0.2 / 0.3 / 0.4 / 0.5 / 0.6 s late: 0.05 / 0.12 / 0.52 / 3.5 mm /
contact when the gain falls, and from 0.4 s on the strip drifts on under 2000 N/m
(0.9 mm 2.6 s later: the magnets' negative stiffness grows with the displacement).  A
CI run on a loaded machine put channel 5 on the magnet 0.6 s after such a fall.

The guard test runs at the pace of a real line (``lockstep.max_speed`` 1): the guard's
cut goes over the scheduler's wall-clock path (gap callback, parameter service), and a
lockstep plant free to run 2-3 times faster than real time turned its 20-100 ms into
0.1-0.3 s of simulated time, the whole of the margin the magnets leave (see the test).

The tension cross-check is off here: these tests are about the transport of the gain
and the guard, on a line without broadband excitation, where the check would hold the
rises or judge noise (its graph test is test_tension_graph.py).
"""

import functools

import numpy as np
import pytest
from conftest import Graph

pytestmark = [pytest.mark.ros, pytest.mark.graph]

KGF = 9.80665
GAIN_LATENCY_S = 1.0
"""A new gain reaches every controller within this (simulated): the transport, the 20 ms
tick, a K_crit solve.  Quiet, it takes 0.000-0.095 s (printed by the tests); a loaded
machine stretched it to 0.38 s, because the scheduler and the parameter services run on
the wall clock while the lockstep plant runs its simulated time 1.5-3 times faster, so a
tighter bound was a timed test.  What the bound catches is a gain that waits for
something: a resync (2 s) or a lost request (3 s)."""
BIAS_A = 0.53


@functools.lru_cache(maxsize=None)
def _k_crit_600() -> float:
    """K_crit [N/m] of the FE model at 600 kgf (what the plant and scheduler compute)."""
    from strip_model.fem import build_fe_model
    from strip_model.params import StripParameters
    from strip_model.stability import k_crit
    return k_crit(build_fe_model(StripParameters()), 600 * KGF)


@pytest.fixture(scope='module')
def line(module_ros_env, tmp_path_factory):
    from rcl_interfaces.msg import ParameterEvent
    from rclpy.qos import qos_profile_parameter_events
    env, domain = module_ros_env
    g = Graph(tmp_path_factory.mktemp('sched'), env, domain)
    try:
        g.start({
            'strip_sim': ('strip_sim', {
                'mode': 'lockstep', 'lockstep.startup_timeout_s': 60.0, 'status_period_s': 0.2,
                'publish.truth_every': 5, 'actuator_model': 'electromagnet',
                'bias_current_a': BIAS_A, 'tension_reading.publish': False}),
            'strip_ppf_controller': ('strip_ppf_controller', {
                'use_sim_time': True, 'channels': [1, 2, 3, 4, 5], 'input_timeout_s': 2.0,
                'k_int': 0.0}),
            'gain_scheduler': ('gain_scheduler', {
                'use_sim_time': True, 'controller_nodes': ['/strip_ppf_controller'],
                'rise_hold_s': 0.0, 'rise_rate_n_per_m_s': 1e6, 'rise_deadband_n': 0.0,
                'actuator_model': 'ideal', 'magnet_negative_stiffness_n_per_m': 0.0,
                'tension_min_n': 400 * KGF, 'tension_max_n': 1500 * KGF,
                'guard_excursion_limit_m': 0.004, 'tuning': 'paper',
                'tension_check.enabled': False}),
        })
        g.events = []
        g.schedule = {}

        def on_event(msg):
            if msg.node.endswith('strip_ppf_controller'):
                for p in msg.changed_parameters:
                    if p.name == 'k_ppf':
                        g.events.append((msg.stamp.sec + msg.stamp.nanosec * 1e-9,
                                         p.value.double_value))

        def on_schedule(msg):
            g.schedule = {kv.key: kv.value for kv in msg.values}

        from diagnostic_msgs.msg import DiagnosticStatus

        from std_msgs.msg import Float64

        from strip_ros_common import qos, topics
        g.reading_pub = g.probe.node.create_publisher(Float64, topics.TENSION, qos.latched())
        g.probe.node.create_subscription(ParameterEvent, '/parameter_events', on_event,
                                         qos_profile_parameter_events)
        g.probe.node.create_subscription(DiagnosticStatus, topics.SCHEDULE, on_schedule,
                                         qos.latched())
        g.probe.tension_pub.publish(Float64(data=600 * KGF))
        g.reading_pub.publish(Float64(data=600 * KGF))
        g.probe.wait_sim(1.0, timeout_s=90.0)
        g.probe.spin_until(lambda: g.schedule.get('k_applied'), 20.0, 'a schedule')
        g.probe.spin_until(lambda: g.probe.status, 20.0, 'a plant status')
        yield g
    finally:
        codes = g.stop()
    assert codes.get('strip_sim') == 0, f'unclean exit of the plant: {codes}'


def _sim_now(line) -> float:
    """The simulated time now [s]: the probe's clock is the newest plant sample it has
    handled, stale by however long the test has not spun it (a 0.4 s model build in the
    test made a fall look 0.7 s late)."""
    line.probe.spin(0.02)
    return line.probe.sim_time


def _tension(line, kgf: float) -> float:
    """The line's tension to the plant (true) and to the scheduler (reading) at once; the
    simulated time before both were published [s]."""
    from std_msgs.msg import Float64
    t = _sim_now(line)
    line.probe.tension_pub.publish(Float64(data=kgf * KGF))
    line.reading_pub.publish(Float64(data=kgf * KGF))
    return t


def _tension_down(line, kgf: float, gain_below: float):
    """A fall of the tension (module doc): the reading first; the plant takes it once a
    gain below `gain_below` [N/m] is on the controller.  (t_told, (t_gain, k_gain)) in
    simulated seconds."""
    from std_msgs.msg import Float64
    t = _sim_now(line)
    line.reading_pub.publish(Float64(data=kgf * KGF))
    t_k, k = _gain_after(line, t, lambda v: v < gain_below)
    line.probe.tension_pub.publish(Float64(data=kgf * KGF))
    return t, (t_k, k)


def _gain_after(line, t0: float, predicate, timeout_s: float = 20.0):
    """First k_ppf change at or after simulated time t0 whose value satisfies predicate."""
    def found():
        return next(((t, v) for t, v in line.events if t >= t0 and predicate(v)), None)
    return line.probe.spin_until(found, timeout_s, 'a k_ppf change on the controller')


def test_new_gain_reaches_the_controllers_on_tension_steps(line):
    kc600 = float(line.probe.status['k_crit_ideal_n_per_m'])
    line.probe.run_for(1.0)
    t0 = _tension(line, 1300)
    t, k = _gain_after(line, t0, lambda v: v > 0.79 * 5143.0)
    rise = t - t0
    assert rise <= GAIN_LATENCY_S, (rise, k)
    assert k == pytest.approx(0.8 * 5143.0, rel=0.01)
    line.probe.run_for(2.0)
    t0, (t, k) = _tension_down(line, 600, 0.81 * kc600)
    print(f'gain on the controller after the reading: rise to 1300 kgf {rise:.3f} s, fall '
          f'to 600 kgf {t - t0:.3f} s (simulated; bound {GAIN_LATENCY_S} s)')
    assert t - t0 <= GAIN_LATENCY_S, (t - t0, k)
    t, z = line.probe.run_for(4.0)
    assert line.probe.status['contact'] == 'none'
    peak = np.abs(z).max(axis=1)
    assert peak[t - t[0] > 3.0].max() < 2.0 * peak[t - t[0] < 1.0].max()  # not growing
    assert line.schedule.get('guard_tripped') == 'False', line.schedule.get('guard_reason')
    line.assert_alive()


def test_default_rise_ramps_every_controller_within_the_latency(line):
    """The shipped rise rules (hold, deadband, rate): the ramp starts when the hold ends,
    every step of it reaches the controller within GAIN_LATENCY_S of the scheduler's ramp,
    and the fall back to 600 kgf is immediate."""
    from strip_model.scheduler_schema import SCHEDULER_SCHEMA
    rules = {k: SCHEDULER_SCHEMA[k].default for k in ('rise_hold_s', 'rise_rate_n_per_m_s',
                                           'rise_deadband_n')}
    assert rules['rise_hold_s'] > 0 and rules['rise_rate_n_per_m_s'] < 1e4, rules
    res = line.probe.set_params('/gain_scheduler', **rules)
    assert all(r.successful for r in res), [r.reason for r in res]
    from std_msgs.msg import Float64
    meter = Float64(data=1300 * KGF)  # a tension meter publishes all the time: 50 Hz
    timer = None
    try:
        line.probe.run_for(1.0)
        k0 = float(line.schedule['k_applied'])
        k_target = 0.8 * 5143.0
        t0 = _tension(line, 1300)
        timer = line.probe.node.create_timer(0.02, lambda: line.reading_pub.publish(meter))
        rate, hold = rules['rise_rate_n_per_m_s'], rules['rise_hold_s']
        try:
            _gain_after(line, t0, lambda v: v > 0.995 * k_target, timeout_s=60.0)
        except AssertionError as exc:
            raise AssertionError(f'{exc}; k_ppf changes since the step: '
                                 f'{[e for e in line.events if e[0] >= t0]}; schedule: '
                                 f'{line.schedule}') from None
        rise = [(t, v) for t, v in line.events if t >= t0 and v > k0 + 1.0]  # no resyncs
        # the hold runs on the scheduler's clock from the reading (GainSchedule.tick), so
        # the ramp starts when it has elapsed, not before
        start = t0 + hold
        assert rise[0][0] >= start - 0.02, (rise[0], t0)  # not before the hold ends
        # its ramp: k0 + rate (t - start); each value reaches the controller within the
        # latency of the ramp's time for it (transport, the 20 ms tick, the K_crit solve)
        lags = [t - (start + (v - k0) / rate) for t, v in rise if v < 0.995 * k_target]
        assert len(lags) >= 10, rise
        assert max(lags) <= GAIN_LATENCY_S, (max(lags), rise)
        t_top, k_top = next((t, v) for t, v in rise if v > 0.995 * k_target)
        assert k_top == pytest.approx(k_target, rel=0.01)
        t_end = start + (k_target - k0) / rate
        assert t_top - t_end <= GAIN_LATENCY_S, (t_top, t_end)
        print(f'rise {k0:.0f} -> {k_top:.0f} N/m: first step {rise[0][0] - t0:.3f} s after '
              f'the tension step, top {t_top - t0:.3f} s (ramp end {t_end - t0:.3f} s), '
              f'largest lag behind the ramp {max(lags):.3f} s over {len(lags)} steps')
        line.probe.node.destroy_timer(timer)
        timer = None
        t1, (t, k) = _tension_down(line, 600, 0.81 * _k_crit_600())
        assert t - t1 <= GAIN_LATENCY_S, (t - t1, k)
        assert line.probe.status['contact'] == 'none'
    finally:
        if timer is not None:
            line.probe.node.destroy_timer(timer)
        res = line.probe.set_params('/gain_scheduler', rise_hold_s=0.0,
                                    rise_rate_n_per_m_s=1e6, rise_deadband_n=0.0)
    assert all(r.successful for r in res)
    line.assert_alive()


def _controller_filter(line):
    d = next((v for n, v in line.probe.diag.items() if n.startswith('strip_ppf_controller')),
             {})
    return (float(d.get('filter_frequency_hz', 'nan')), float(d.get('filter_damping', 'nan')),
            float(d.get('k_ppf', 'nan')))


def test_broadband_tuning_applied_and_paper_one_switch_away(line):
    """tuning: broadband (the node's default; this line starts on the paper's) puts the
    scheduled filter, damping and gain on the controllers over DDS (and on
    /strip/schedule) without disturbing the strip; tuning: paper brings back 5 Hz / 0.7 /
    margin K_crit."""
    tripped = line.schedule.get('guard_tripped')  # a trip latched before stays latched
    res = line.probe.set_params('/gain_scheduler', tuning='broadband')
    assert all(r.successful for r in res), [r.reason for r in res]
    line.probe.spin_until(lambda: line.schedule.get('tuning') == 'broadband' and
                          line.schedule.get('filter_frequency_hz') not in (None, 'controllers'),
                          120.0, 'a broadband tuning on /strip/schedule')
    f, xi = (float(line.schedule[k]) for k in ('filter_frequency_hz', 'filter_damping'))
    k_target = float(line.schedule['k_target'])
    assert 5.5 < f < 11.5 and 0.3 < xi < 0.6, line.schedule
    assert k_target < 0.6 * float(line.schedule['k_crit_true'])
    assert float(line.schedule['predicted_broadband_db']) < -4.5

    def applied():  # the gain sent (the target, or a guard's cap)
        return float(line.schedule['k_applied'])
    line.probe.spin_until(lambda: np.allclose(_controller_filter(line), (f, xi, applied()),
                                              rtol=1e-3), 60.0,
                          f'the controller at {f:.2f} Hz / {xi:.2f} / {applied():.0f} N/m')
    assert applied() <= k_target + 1e-6
    line.probe.run_for(2.0)
    assert line.probe.status['contact'] == 'none'
    res = line.probe.set_params('/gain_scheduler', tuning='paper')
    assert all(r.successful for r in res)
    line.probe.spin_until(
        lambda: line.schedule.get('tuning') == 'paper' and float(line.schedule['k_target'])
        == pytest.approx(0.8 * float(line.schedule['k_crit_true']), rel=1e-6) and
        np.allclose(_controller_filter(line), (5.0, 0.7, applied()), rtol=1e-3), 60.0,
        "the paper's filter and gain back on the controller")
    assert line.schedule.get('guard_tripped') == tripped, line.schedule.get('guard_reason')
    line.assert_alive()


def test_guard_quiet_on_normal_steps_and_trips_before_contact(line):
    """At the pace of a real line (``lockstep.max_speed`` 1, module doc): the guard's cut
    travels on the wall clock, and with the magnets it must land within about 0.1-0.3 s
    of the trip (docs/scheduler.md, Instability guard)."""
    res = line.probe.set_params('/strip_sim', **{'lockstep.max_speed': 1.0,
                                                'air_knife.enabled': True})
    assert all(r.successful for r in res), [r.reason for r in res]
    try:
        _guard_quiet_then_trips(line)
    finally:
        line.probe.set_params('/strip_sim', **{'lockstep.max_speed': 0.0})


def _guard_quiet_then_trips(line):
    _tension(line, 800)
    line.probe.run_for(3.0)
    _tension_down(line, 600, 0.81 * _k_crit_600())
    line.probe.run_for(3.0)
    assert line.schedule.get('guard_tripped') == 'False', line.schedule.get('guard_reason')
    res = line.probe.set_params('/strip_sim', **{'air_knife.enabled': False})
    # the scheduler is told the ideal model: at margin 0.95 it commands 2375 N/m, above
    # the plant's true limit of 2126 N/m
    k_true = float(line.probe.status['k_crit_true_n_per_m'])
    from strip_model.actuator import electromagnet_negative_stiffness
    k_neg = electromagnet_negative_stiffness(bias_current_a=BIAS_A)
    assert k_true == pytest.approx(_k_crit_600() - k_neg, rel=1e-4)
    t_margin = _sim_now(line)
    res = line.probe.set_params('/gain_scheduler', margin=0.95)
    assert res[0].successful, res[0].reason
    line.probe.spin_until(lambda: line.schedule.get('guard_tripped') == 'True'
                          or line.probe.status['contact'] != 'none', 120.0, 'the guard')
    assert line.probe.status['contact'] == 'none', line.probe.status['contact']
    t, z = line.probe.run_for(4.0)
    cap = float(line.schedule['k_applied'])
    t_trip = float(line.schedule['guard_trip_time_s'])
    t_cut = next((te for te, v in line.events if te >= t_margin and v <= 1.01 * cap), None)
    tt = np.array(line.probe.truth_t)
    zz = np.abs(np.array(line.probe.truth_z)).max(axis=1)
    at_trip = zz[tt >= t_trip][0]
    cut = 'not seen' if t_cut is None else f'{t_cut - t_trip:.3f} s later (simulated)'
    print(f"guard: margin 0.95 at {t_margin:.3f} s, trip at {t_trip:.3f} s "
          f"({line.schedule.get('guard_reason')}), |w| {at_trip * 1e3:.2f} mm; cut to "
          f"{cap:.0f} N/m on the controller {cut}; "
          f"largest |w| after the trip {zz[tt >= t_trip].max() * 1e3:.2f} mm")
    assert line.probe.status['contact'] == 'none', line.probe.status['contact']
    peak = np.abs(z).max(axis=1)
    assert peak[t - t[0] > 3.0].max() < peak[t - t[0] < 1.0].max() + 1e-4  # decaying
    assert cap < k_true
    line.assert_alive()
