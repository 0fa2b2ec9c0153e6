"""The one-sample computation delay: in the plant, and in the sampled closed loop (K_crit
stays, the amplitude ratios move by about a percent)."""

import numpy as np
import pytest
from strip_model.delay import delay_comparison
from strip_model.fem import build_fe_model
from strip_model.krylov import reduce
from strip_model.params import StripParameters, kgf_to_n
from strip_model.simulation import PlantConfig, RuntimeSettings, StripSimulation

T600 = kgf_to_n(600.0)


def test_a_delayed_command_acts_one_sample_later():
    quiet = RuntimeSettings(eccentricity_enabled=False, sensor_noise_m=0.0)
    now = StripSimulation(PlantConfig(), T600, quiet)
    late = StripSimulation(PlantConfig(computation_delay_samples=1), T600, quiet,
                           reduced=now.reduced)
    for sim in (now, late):
        sim.set_command([3], [1.0], sim.time_s)  # answers sample 0
    a, b = now.step(), late.step()
    assert np.abs(a.displacement_m).max() > 0
    assert not b.displacement_m.any() and not b.force_applied_n.any()  # [t0, t1]: none yet
    assert np.array_equal(late.command_n, now.command_n)  # in force from t1 on
    for sim in (now, late):
        sim.set_command([3], [1.0], sim.time_s)
    b2 = late.step()
    assert np.allclose(b2.displacement_m, a.displacement_m, rtol=1e-12, atol=0)
    assert b2.force_applied_n[2] == 1.0
    with pytest.raises(ValueError, match='computation_delay_samples'):
        PlantConfig(computation_delay_samples=2)


@pytest.mark.parametrize('tension_kgf', [600.0, 1300.0])
def test_one_sample_of_delay_keeps_k_crit_and_moves_the_amplitude_ratios_a_percent(
        tension_kgf):
    params = StripParameters()
    t = kgf_to_n(tension_kgf)
    model = build_fe_model(params)
    from strip_model import disturbance as dist
    loads = {'eccentricity': dist.point_load_vector(model, np.linspace(0, 1.2, 13), 0.2)}
    reduced = reduce(model, [t], q=6, extra_inputs=loads)
    out = delay_comparison(reduced, t, 1e-3, disturbance_input=5)
    k0 = out['delay_0']['k_crit_sampled_n_per_m']
    k1 = out['delay_1']['k_crit_sampled_n_per_m']
    assert k0 == pytest.approx(out['k_crit_dc_n_per_m'], rel=1e-5)  # a static divergence
    assert k1 == pytest.approx(k0, rel=1e-5)
    changes = np.array(list(out['amplitude_ratio_change_pct'].values()))
    assert np.abs(changes).max() < 3.0
    assert np.abs(changes).max() > 0.05  # the delay does change the loop
    assert out['delay_0']['amplitude_ratio_max_sensor'][5.0] < 1.0  # PPF damps 5 Hz


def test_pipelined_lockstep_steps_on_the_answer_to_the_sample_before():
    from strip_model.plant_supervision import LoopCoordinator
    ms = 1_000_000
    plain, piped = LoopCoordinator(5, [1, 2]), LoopCoordinator(5, [1, 2], pipelined=True)
    for loop in (plain, piped):
        loop.sample_sent(0, 0.0)
    # the first step waits for the answers to sample 0 in both (the start-up wait)
    assert not plain.all_answered() and not piped.all_answered()
    assert piped.lockstep_action(0.01, 0.0, 0.0, 1.0, 0.02) == 'wait'
    for loop in (plain, piped):
        loop.answer(0, [1, 2], 0.0005)
        assert loop.all_answered()
        loop.stepped()
        loop.sample_sent(ms, 0.001)  # sample 1 out; nobody answered it yet
    assert piped.all_answered() and not plain.all_answered()  # piped steps at once
    piped.stepped()
    plain.answer(ms, [1, 2], 0.0012)
    plain.stepped()
    for loop in (plain, piped):
        loop.sample_sent(2 * ms, 0.002)  # sample 2 out; the answers to 1 still out in piped
    assert not piped.all_answered() and piped.missing() == [1, 2]
    piped.answer(ms, [1, 2], 0.0022)  # the answers to sample 1 arrive after the step
    assert piped.all_answered() and not plain.all_answered()
    assert piped.closed_in_period == 2
    piped.stepped()
    piped.sample_sent(3 * ms, 0.003)
    piped.answer(3 * ms, [1], 0.0031)  # channel 1's answer to 2 was lost, 3 stands in
    piped.answer(2 * ms, [2], 0.0031)
    assert piped.all_answered()
    assert piped.lockstep_action(0.004, 0.0, 0.0, 1.0, 0.02) == 'step'


def test_a_pipelined_answer_for_a_sample_stepped_past_acts_on_the_next_step():
    quiet = RuntimeSettings(eccentricity_enabled=False, sensor_noise_m=0.0)
    sim = StripSimulation(PlantConfig(computation_delay_samples=1), T600, quiet)
    sim.step()  # 0 -> 1 before the answer to sample 0 came
    sim.set_command([2], [3.0], sim.time_s, answers_index=0)
    assert sim.command_n[1] == 3.0  # in force for the step 1 -> 2, as [t1, t2] wants
    sim.set_command([2], [5.0], sim.time_s, answers_index=1)
    assert sim.command_n[1] == 3.0  # the answer to 1 waits for the step after
    s = sim.step()
    assert s.force_applied_n[1] == 3.0 and sim.command_n[1] == 5.0
