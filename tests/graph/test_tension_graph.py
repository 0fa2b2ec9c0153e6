"""Whole graph (lockstep) with the tension cross-check: a false reading and a true step.

One running line for both tests: the air knife blows from the start (the broadband
excitation that makes the strip's first resonance visible), the plant's tension meter
publishes on change only (``tension_reading.period_s: 0``, as a PLC or an OPC UA
write), so every rise here also completes from a single publication.  The scheduler
starts at the gain of 400 kgf (its lowest tension) and rises to 600 kgf's once the check
agrees; then

* for 10 s the meter says 1300 kgf while the strip stays at 600 kgf (the plant's
  ``tension_reading.override_n``, what the scenario event ``tension_reading_kgf: 1300``
  sets; set here by the test once the 600 kgf gain is confirmed, so the timing does not
  depend on how fast a loaded machine builds the scheduler's model): K_PPF must stay
  within 2 % of 0.8 K_crit(600 kgf), the guard must not trip, the strip must not touch a
  magnet, and the scheduler must report the disagreement (WARN, "tension", "disagree";
  under load the report may come after the 10 s, the fault then lasts until it does, at
  most 20 s more, with the bounds checked over all of it);
* then a true step to 1300 kgf (/strip/tension_true, as the scenario publishes it):
  K_PPF rises to 0.8 K_crit(1300 kgf) as before, and the check delays the start of the
  ramp beyond the hold after the meter reported the step by no more than the ramp's own
  duration.
"""

import pytest
from conftest import Graph

pytestmark = [pytest.mark.ros, pytest.mark.graph]

KGF = 9.80665
K600, K1300 = 0.8 * 2498.2, 0.8 * 5142.2  # the scheduler's limits at the grid tensions
FAULT_S = 10.0
EXTRA_S = 20.0


@pytest.fixture(scope='module')
def line(module_ros_env, tmp_path_factory):
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from rcl_interfaces.msg import ParameterEvent
    from rclpy.qos import qos_profile_parameter_events

    from strip_ros_common import qos, topics
    env, domain = module_ros_env
    tmp = tmp_path_factory.mktemp('tension')
    g = Graph(tmp, env, domain)
    try:
        g.start({
            'strip_sim': ('strip_sim', {
                'mode': 'lockstep', 'lockstep.startup_timeout_s': 60.0, 'status_period_s': 0.2,
                'publish.truth_every': 5, 'tension_reading.period_s': 0.0,
                'air_knife.enabled': True}),
            'strip_ppf_controller': ('strip_ppf_controller', {
                'use_sim_time': True, 'channels': [1, 2, 3, 4, 5], 'input_timeout_s': 2.0,
                'k_int': 5000.0, 'latch_faults': False}),
            # the paper's schedule, as the packaged line runs it (K = 0.8 K_crit)
            'gain_scheduler': ('gain_scheduler', {
                'use_sim_time': True, 'controller_nodes': ['/strip_ppf_controller'],
                'tension_min_n': 400 * KGF, 'tension_max_n': 1500 * KGF,
                'tuning': 'paper'}),
        })
        g.events, g.schedules, g.diagnostics, g.readings = [], [], [], []

        def sim_time(stamp):
            return stamp.sec + stamp.nanosec * 1e-9

        def on_event(msg):
            if msg.node.endswith('strip_ppf_controller'):
                for p in msg.changed_parameters:
                    if p.name == 'k_ppf':
                        g.events.append((sim_time(msg.stamp), p.value.double_value))

        def on_schedule(msg):
            g.schedules.append((g.probe.sim_time, msg.level[0] if isinstance(msg.level, bytes)
                                else int(msg.level), msg.message,
                                {kv.key: kv.value for kv in msg.values}))

        def on_diag(msg):
            for st in msg.status:
                if st.name == 'gain_scheduler':
                    level = st.level[0] if isinstance(st.level, bytes) else int(st.level)
                    g.diagnostics.append((g.probe.sim_time, level, st.message))

        from std_msgs.msg import Float64
        n = g.probe.node
        n.create_subscription(ParameterEvent, '/parameter_events', on_event,
                              qos_profile_parameter_events)
        n.create_subscription(DiagnosticStatus, topics.SCHEDULE, on_schedule, qos.latched())
        n.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, on_diag, qos.events())
        n.create_subscription(Float64, topics.TENSION,
                              lambda m: g.readings.append((g.probe.sim_time, m.data)),
                              qos.latched())
        g.probe.wait_sim(0.5, timeout_s=120.0)
        yield g
    finally:
        codes = g.stop()
    assert codes.get('strip_sim') == 0, f'unclean exit of the plant: {codes}'


def _transitions(line):
    out, last = [], None
    for t, _, _, v in line.schedules:
        key = (v.get('tension_check'), v.get('tension_check_time_s'))
        if key != last:
            out.append((round(t, 2), v.get('tension_check'), v.get('tension_check_time_s'),
                        v.get('tension_check_data_since_s'), v.get('tension_check_k_ppf'),
                        v.get('tension_used_n'), v.get('k_applied')[:6],
                        v.get('resonance_hz'), v.get('resonance_predicted_hz')))
            last = key
    return out


def _warned(line, t0):
    """WARNs of the scheduler on /diagnostics since t0 naming the disagreement."""
    return [(t, m) for t, level, m in line.diagnostics
            if t >= t0 and level == 1 and 'tension' in m and 'disagree' in m]


def _gains(line, t0, t1):
    return [(t, v) for t, v in line.events if t0 <= t < t1]


def test_a_false_reading_is_caught_and_the_gain_held(line):
    line.probe.spin_until(lambda: any(v == pytest.approx(K600, rel=0.005)
                                      for _, v in line.events), 300.0,
                          'the rise to 600 kgf (single publication, the check agreeing)')
    line.probe.run_for(0.5)
    assert line.probe.set_params('/strip_sim', tension_reading__override_n=1300 * KGF)[0] \
        .successful
    t0 = line.probe.sim_time
    line.probe.run_for(FAULT_S, timeout_s=600.0)
    # the verdicts are computed in the scheduler's worker at a wall-clock pace while the
    # lockstep plant runs on: on a loaded machine the report (4 s of data, then 1.5 s of
    # lasting disagreement) can come later in simulated time; the fault then lasts on,
    # for at most EXTRA_S more, with every bound below holding over all of it
    line.probe.spin_until(lambda: _warned(line, t0) or line.probe.sim_time > t0 + FAULT_S
                          + EXTRA_S, 600.0, 'the disagreement reported')
    t1 = line.probe.sim_time
    assert line.probe.set_params('/strip_sim', tension_reading__override_n=0.0)[0].successful
    line.fault = (t0, t1)
    before = [v for t, v in line.events if t < t0]
    during = _gains(line, t0, t1 + 0.2)
    peak = max([before[-1]] + [v for _, v in during])
    for row in _transitions(line):
        print('check', row)
    print(f'K_PPF during the false reading: at most {peak:.1f} N/m '
          f'(0.8 K_crit(600 kgf) = {K600:.1f}); changes {during}')
    assert peak <= 1.02 * K600, during
    readings = [v for t, v in line.readings if t0 - 0.1 <= t <= t1]
    assert readings and max(readings) == pytest.approx(1300 * KGF, rel=1e-6)  # the meter lied
    assert float(line.probe.status['tension_kgf']) == pytest.approx(600.0, abs=0.5)
    warned = [(t, m) for t, m in _warned(line, t0) if t <= t1 + 0.5]
    assert warned, f'no disagreement on /diagnostics: {line.diagnostics[-5:]}'
    on_schedule = [s for s in line.schedules if t0 <= s[0] <= t1 + 0.5
                   and s[3].get('tension_check') == 'disagree']
    assert on_schedule and 'disagree' in on_schedule[-1][2]
    print(f'disagreement first reported {warned[0][0] - t0:.2f} s after the reading went '
          f'wrong: {warned[0][1]}')
    assert all(s[3].get('guard_tripped') == 'False' for s in line.schedules)
    assert line.probe.status['contact'] == 'none'
    line.assert_alive()


def test_a_true_step_still_raises_the_gain(line):
    from std_msgs.msg import Float64
    hold, rate = 1.0, 500.0  # the shipped rise rules
    line.probe.run_for(1.0)
    step_s = line.probe.sim_time
    k_before = [v for t, v in line.events if t < step_s][-1]
    line.probe.tension_pub.publish(Float64(data=1300 * KGF))
    line.probe.spin_until(lambda: any(t >= step_s and v > 0.995 * K1300
                                      for t, v in line.events), 600.0,
                          'K_PPF at 0.8 K_crit(1300 kgf)')
    rise = [(t, v) for t, v in _gains(line, step_s, 1e9) if v > k_before + 1.0]
    start = rise[0][0] - (rise[0][1] - k_before) / rate  # where the ramp left k_before
    # the check's delay counts from the moment the line reports the new tension (the
    # plant's meter on /strip/tension, as the probe hears it): before that the schedule
    # cannot act, with or without the check (under load that hop takes up to seconds of
    # simulated time, as test_schedule_graph describes)
    told_s = next(t for t, v in line.readings if t >= step_s and v > 1299 * KGF)
    added = start - (told_s + hold)
    t_top = next(t for t, v in rise if v > 0.995 * K1300)
    ramp_s = (K1300 - k_before) / rate
    print(f'true step: reported {told_s - step_s:.2f} s after the step, ramp started '
          f'{start - told_s:.2f} s after that (hold {hold:g} s, the check added '
          f'{added:.2f} s; the ramp itself takes {ramp_s:.2f} s), K_PPF at the top '
          f'{t_top - step_s:.2f} s after the step')
    for row in _transitions(line):
        print('check', row)
    assert added <= ramp_s, (added, ramp_s, rise[:5])
    assert max(v for _, v in rise) == pytest.approx(K1300, rel=0.01)
    assert float(line.probe.status['tension_kgf']) == pytest.approx(1300.0, abs=0.5)
    assert all(s[3].get('guard_tripped') == 'False' for s in line.schedules)
    assert line.probe.status['contact'] == 'none'
    line.assert_alive()
