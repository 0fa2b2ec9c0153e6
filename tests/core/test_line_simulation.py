"""The in-process line (strip_model.line_simulation): modal plant, block guard, block noise
and monitor, and the compiled loop against the core classes sample by sample."""

import numpy as np
import pytest
from strip_model.disturbance import BandLimitedNoise
from strip_model.guard import GuardSettings, InstabilityGuard
from strip_model.line_simulation import LineSimulation, RecordingSink
from strip_model.params import kgf_to_n
from strip_model.plant import DiscreteStripPlant, ModalStripPlant
from strip_model.scenario import parse_scenario
from strip_model.simulation import PlantConfig, StripSimulation, VibrationMonitor

T600 = kgf_to_n(600.0)


@pytest.fixture(scope='module')
def reduced():
    return StripSimulation(PlantConfig()).reduced


def test_modal_plant_steps_as_the_dense_one_and_keeps_the_state_across_a_tension(reduced):
    c = PlantConfig()
    band = (c.tension_min_n, c.tension_max_n)
    dense = DiscreteStripPlant(reduced, T600, c.internal_step_s, band)
    grid_t = float(dense.grid_n[np.searchsorted(dense.grid_n, T600)])  # exact there
    dense.set_tension(grid_t)
    modal = ModalStripPlant(reduced, grid_t, c.internal_step_s, band)
    u = np.random.default_rng(1).standard_normal((1200, reduced.n_inputs))
    peak = 0.0
    for k in range(600):
        yd, ym = dense.step(u[k]), modal.step(u[k])
        peak = max(peak, np.abs(yd).max())
        assert np.allclose(ym, yd, rtol=0, atol=1e-9 * peak)
    assert np.allclose(modal.state, dense.state, rtol=0, atol=1e-9 * np.abs(dense.state).max())
    # a tension between grid points: dense interpolates, modal is exact; the state carries
    dense.set_tension(grid_t * 1.007)
    modal.set_tension(grid_t * 1.007)
    assert np.allclose(modal.output(), dense.output(), rtol=0, atol=1e-9 * peak)
    for k in range(600, 1200):
        yd, ym = dense.step(u[k]), modal.step(u[k])
        assert np.allclose(ym, yd, rtol=0, atol=1e-4 * peak)
    state = modal.state
    modal.reset(state)
    assert np.allclose(modal.state, state, rtol=0, atol=1e-9 * np.abs(state).max())
    modal.freeze()
    assert not modal.velocity().any()
    with pytest.raises(ValueError, match='outside the modelled range'):
        modal.set_tension(band[1] * 1.1)


def test_block_guard_finds_the_same_trips_as_sample_by_sample():
    rng = np.random.default_rng(0)
    n = 9000
    t = np.arange(n) * 1e-3
    base = 1e-5 * rng.standard_normal((n, 5)) + 2e-5 * np.sin(2 * np.pi * 5 * t)[:, None]
    drift = base.copy()
    drift[:, 2] += 2e-4 * np.exp(np.maximum(t - 2.0, 0) / 0.6) * (t > 2.0)
    jump = base.copy()
    jump[6543, 1] = 7e-3
    found = []
    for w in (base, drift, jump):
        one, block = InstabilityGuard(GuardSettings()), InstabilityGuard(GuardSettings())
        trips = [tr for i in range(n) if (tr := one.update(w[i], t[i])) is not None]
        got, i, sizes = [], 0, [1, 7, 50, 50, 13, 200, 2]
        for k in range(10 ** 6):
            if i >= n:
                break
            m = sizes[k % len(sizes)]
            tr = block.update_block(w[i:i + m], t[i:i + m])
            if tr is not None:
                got.append(tr)
            i += m
        assert [(tr.reason, tr.channel, tr.time_s) for tr in got] == \
            [(tr.reason, tr.channel, tr.time_s) for tr in trips]
        assert all(abs(a.level_m - b.level_m) <= 1e-12 for a, b in zip(got, trips))
        if one._stage2 is not None:
            assert np.allclose(block._stage2, one._stage2, rtol=1e-9, atol=1e-15)
        found.append(trips)
    assert found[0] == []
    assert len(found[1]) == 1 and 'grew' in found[1][0].reason  # the drift test
    assert len(found[2]) == 1 and 'excursion' in found[2][0].reason
    assert found[2][0].time_s == t[6543]


def test_block_noise_and_monitor_equal_one_at_a_time():
    a, b = BandLimitedNoise(2000.0, 1.0, 30.0, seed=3, block=64), \
        BandLimitedNoise(2000.0, 1.0, 30.0, seed=3, block=64)
    one = np.array([a.next() for _ in range(300)])
    assert np.array_equal(np.concatenate([b.take(1), b.take(100), b.take(199)]), one)
    m1, m2 = VibrationMonitor(5, 40), VibrationMonitor(5, 40)
    rows = np.random.default_rng(2).standard_normal((97, 5))
    for r in rows:
        m1.add(r)
    m2.add_block(rows[:3])
    m2.add_block(rows[3:90])
    m2.add_block(rows[90:])
    assert np.allclose(m1.rms(), m2.rms()) and np.allclose(m1.mean(), m2.mean())


SCENARIO = {
    'name': 'short', 'duration_s': 0.8, 'initial_tension_kgf': 600,
    'events': [
        {'at_s': 0.1, 'set': {'plant': {'crossbow.enabled': True,
                                        'air_knife.enabled': True}}},
        {'at_s': 0.2, 'tension_kgf': 650, 'ramp_s': 0.2},
        {'at_s': 0.45, 'set': {'controllers': {'k_int': 2000.0},
                               'scheduler': {'margin': 0.5}}},
        {'at_s': 0.6, 'set': {'plant': {'sensor.fault_channel': 3}}},
    ]}
VALUES = {'strip_sim': {'actuator_model': 'electromagnet'},
          'strip_ppf_controller': {'k_int': 5000.0},
          'gain_scheduler': {'tension_min_n': 3922.66, 'tension_max_n': 14709.98,
                             'precompute_step_n': 0.0, 'rise_hold_s': 0.05,
                             'actuator_model': 'electromagnet', 'tuning': 'paper',
                             # 0.8 s: no verdict of the tension cross-check (4 s of data)
                             # would come; its rise and fall are what is compared here
                             'tension_check.enabled': False}}


@pytest.mark.parametrize('delay', [0, 1])
def test_compiled_loop_equals_the_core_classes_sample_by_sample(reduced, delay):
    scenario = parse_scenario(SCENARIO)
    values = {k: dict(v) for k, v in VALUES.items()}
    values['strip_sim']['computation_delay_samples'] = delay  # the default is 1
    runs = []
    for engine in ('python', 'compiled'):
        line = LineSimulation(values, scenario, engine=engine, reduced=reduced)
        sink = RecordingSink()
        line.run(sink)
        runs.append(sink)
    ref, fast = runs
    for which in range(1, 6):
        a, b = ref.array(which), fast.array(which)
        assert a.shape == b.shape == (800, 5)
        scale = np.nanmax(np.abs(a))
        assert scale > 0
        assert np.allclose(b, a, rtol=0, atol=1e-9 * scale, equal_nan=True), which
    assert np.isnan(ref.array(1)[650:, 2]).all()  # the fault drill's lost readings
    assert not ref.array(5)[650:, 2].any()  # ... answered with zero force
    assert ref.parameters == fast.parameters
    gains = [v for _, node, name, v in ref.parameters if name == 'k_ppf']
    falls = [(a, b) for a, b in zip(gains, gains[1:]) if b < a]
    assert len(gains) >= 3 and falls  # margin 0.5 at 0.45 s: the gain fell at once
    assert [t for t, _ in ref.tensions] == [t for t, _ in fast.tensions]


COMMAND_SCENARIO = {
    'name': 'commands', 'duration_s': 0.9, 'initial_tension_kgf': 600,
    'events': [
        {'at_s': 0.1, 'set': {'plant': {'air_knife.enabled': True}}},
        {'at_s': 0.3, 'command': {'controllers': {'set_vibration_control': False,
                                                  'set_flatness_control': False}},
         'log': 'control off by command'},
        {'at_s': 0.5, 'command': {'controllers': {'set_vibration_control': True,
                                                  'set_flatness_control': True},
                                  'scheduler': ['reset_guard']}},
        {'at_s': 0.6, 'command': {'/strip_status': ['acknowledge_alarms']}},
    ]}


@pytest.mark.parametrize('engine', ['python', 'compiled'])
def test_scenario_commands_run_on_the_nodes_core_objects(reduced, engine):
    """command: events switch the controllers off and on (bumpless, force exactly zero
    with both controls off), reach the scheduler, and a command to a node the in-process
    line does not run is refused with the reason; every answer goes to the sink."""
    line = LineSimulation(VALUES, parse_scenario(COMMAND_SCENARIO), engine=engine,
                          reduced=reduced)
    sink = RecordingSink()
    line.run(sink)
    calls = [(round(t, 3), node, call, ok) for t, node, call, ok, _, _ in sink.commands]
    assert calls == [
        (0.3, '/strip_ppf_controller', 'set_vibration_control(false)', True),
        (0.3, '/strip_ppf_controller', 'set_flatness_control(false)', True),
        (0.5, '/strip_ppf_controller', 'set_vibration_control(true)', True),
        (0.5, '/strip_ppf_controller', 'set_flatness_control(true)', True),
        (0.5, '/gain_scheduler', 'reset_guard', True),
        (0.6, '/strip_status', 'acknowledge_alarms', False)], calls
    assert 'no service' in sink.commands[-1][4]
    assert any('acknowledge_alarms refused' in text for _, text in sink.logs)
    force = sink.array(5)
    ramp = int(round(line.controller_values['mode_transfer_time_s'] / line.dt))
    off = force[300 + ramp + 1:500]
    assert not off.any()  # both controls off: no force at all
    assert np.abs(force[200:300]).max() > 0 and np.abs(force[600:]).max() > 0
    steps = np.abs(np.diff(force[295:300 + ramp + 2], axis=0)).max()
    assert steps < 0.5 * np.abs(force[200:300]).max()  # ramped, not cut


def test_commands_equal_in_both_engines(reduced):
    runs = []
    for engine in ('python', 'compiled'):
        sink = RecordingSink()
        LineSimulation(VALUES, parse_scenario(COMMAND_SCENARIO), engine=engine,
                       reduced=reduced).run(sink)
        runs.append(sink)
    a, b = runs[0].array(5), runs[1].array(5)
    assert np.allclose(a, b, rtol=0, atol=1e-9 * np.abs(a).max())
    assert [c[:4] for c in runs[0].commands] == [c[:4] for c in runs[1].commands]


def test_the_in_process_line_runs_the_tension_cross_check(reduced):
    """strip-line simulate's scheduler is the node's, cross-check included: at 600 kgf
    under the air knife the rise from the lowest tension's gain waits for an agreeing
    verdict; then the meter reads 1300 kgf: K_PPF stays at 0.8 K_crit(600 kgf), the
    schedule reports the disagreement (WARN, 'tension', 'disagree'), no trip, no
    contact.  The same line with the check off follows the false reading."""
    from strip_model.schedule import StabilityLimits
    from strip_model.params import StripParameters
    limits = StabilityLimits()
    k400, k600 = (0.8 * limits.limit(StripParameters(), kgf_to_n(v)).k_crit
                  for v in (400, 600))
    fault_s = 8.0
    scenario = parse_scenario({
        'name': 'false_reading', 'duration_s': 16.0, 'initial_tension_kgf': 600,
        'events': [{'at_s': 0.0, 'set': {'plant': {'air_knife.enabled': True}}},
                   {'at_s': fault_s, 'tension_reading_kgf': 1300}]})
    gains = {}
    for check in (True, False):
        values = {'strip_ppf_controller': {'k_int': 5000.0},
                  'gain_scheduler': {'tension_min_n': kgf_to_n(400), 'tuning': 'paper',
                                     'tension_check.enabled': check}}
        sink = RecordingSink()
        LineSimulation(values, scenario, reduced=reduced).run(sink)
        k = [(t, v) for t, node, name, v in sink.parameters if name == 'k_ppf']
        gains[check] = k
        if not check:
            break
        assert not any(tripped for *_, tripped in sink.schedules)
        assert all(values['contact'] == 'none' for *_, values in sink.statuses)
        assert k[0][1] == pytest.approx(k400, rel=1e-3)
        rise = next(t for t, v in k if v > k400 * 1.01)
        assert 4.0 <= rise < fault_s  # 4 s of gap data before the verdict that allows it
        assert max(v for t, v in k if t < fault_s) == pytest.approx(k600, rel=1e-3)
        assert max(v for _, v in k) <= 1.02 * k600
        warned = [(t, m) for t, level, m, *_ in sink.schedules
                  if t >= fault_s and level == 1 and 'tension' in m and 'disagree' in m]
        assert warned and warned[0][0] < sink.schedules[-1][0]
    # unchecked, the reading wins: the gain heads for 0.8 K_crit(1300 kgf) on a strip at
    # 600 kgf, which only the guard stops
    assert max(v for _, v in gains[False]) > 1.2 * k600


def test_a_failed_broadband_tuning_keeps_the_bound_and_is_reported():
    """As the scheduler node: a tuning that cannot be computed (here the 400 kgf one
    with the broadband tuning, unstable on the sampled loop) is a WARN, the gain-only
    bound stays and the simulation goes on; it is not retried for the same limit."""
    from strip_model.line_simulation import node_values
    from strip_model.scheduler_line import LineScheduler
    from strip_model.scheduler_schema import SCHEDULER_SCHEMA
    sched = LineScheduler(node_values(SCHEDULER_SCHEMA, {'tuning': 'broadband',
                                                         'tension_min_n': kgf_to_n(400)}))
    calls = []

    def failing(*args):
        calls.append(args)
        raise ValueError('broadband tuning at 3922.7 N is not stable on the sampled loop')
    sched.plan.tunings.compute = failing
    before = sched.schedule.k_applied
    sched.start(0.0)
    sched.update_tuning()
    assert len(calls) == 1  # not retried for the same limit
    level, message, d, _ = sched.status()
    assert level == 1 and 'broadband tuning failed' in message and 'not stable' in message
    assert d.k_applied == pytest.approx(before)


SPEED_SCENARIO = {
    'name': 'speed', 'duration_s': 0.6, 'initial_tension_kgf': 600,
    'initial_line_speed_m_s': 2.0,
    'events': [{'at_s': 0.2, 'line_speed_m_s': 2.4, 'speed_ramp_s': 0.2}]}


def test_plant_and_controllers_follow_the_scenarios_line_speed(reduced):
    """As on the running line (the scenario node publishes /strip/line_speed, the plant
    and the controllers follow it): the plant's eccentricity and every channel's tone
    sit at f = v / (pi D), through the ramp, and the speeds are recorded."""
    import math
    line = LineSimulation(VALUES, parse_scenario(SPEED_SCENARIO), engine='python',
                          reduced=reduced)
    d = line.plant_values['roll_diameter_m']
    seen = []
    sink = RecordingSink()
    original = sink.line_speed

    def record(t_s, value):
        original(t_s, value)
        seen.append((line.sim.settings.eccentricity_frequency_hz,
                     [ch.controller.tone.frequency_hz for ch in line.supervised]))
    sink.line_speed = record
    line.run(sink)
    speeds = [v for _, v in sink.line_speeds]
    assert speeds[0] == 2.0 and speeds[-1] == pytest.approx(2.4)
    assert len(speeds) > 10 and all(b > a for a, b in zip(speeds, speeds[1:]))
    assert sink.line_speeds[-1][0] == pytest.approx(0.4, abs=0.011)
    f_end = 2.4 / (math.pi * d)
    assert line.sim.settings.eccentricity_frequency_hz == pytest.approx(f_end)
    for (f_plant, f_tones), v in zip(seen, speeds):
        assert f_plant == pytest.approx(v / (math.pi * d))
        assert f_tones == pytest.approx([v / (math.pi * d)] * 5)


def test_a_scenario_without_line_speed_leaves_the_configured_eccentricity(reduced):
    values = {k: dict(v) for k, v in VALUES.items()}
    values['strip_sim']['eccentricity.frequency_hz'] = 4.0
    scenario = {k: v for k, v in SPEED_SCENARIO.items() if k != 'initial_line_speed_m_s'}
    line = LineSimulation(values, parse_scenario(dict(scenario, events=[])),
                          engine='compiled', reduced=reduced)
    sink = RecordingSink()
    line.run(sink)
    assert sink.line_speeds == [] and line.sim.settings.eccentricity_frequency_hz == 4.0
    assert all(ch.controller.tone.frequency_hz == 0 for ch in line.supervised)
