"""ROS-free plant simulation: discretization, disturbances, sensors, faults."""

import math

import numpy as np
import pytest
from strip_model.disturbance import BandLimitedNoise
from strip_model.params import kgf_to_n
from strip_model.plant import DiscreteStripPlant, zoh_discretize
from strip_model.simulation import PlantConfig, RuntimeSettings, StripSimulation

T600 = kgf_to_n(600)


@pytest.fixture(scope='module')
def sim():
    return StripSimulation(PlantConfig())


@pytest.fixture
def quiet(sim):
    """The shared simulation at rest, disturbances and noise off, no commands."""
    sim.reset()
    sim.set_tension(T600)
    sim.settings = RuntimeSettings(eccentricity_enabled=False, sensor_noise_m=0.0)
    sim.command_time_s[:] = -math.inf
    sim.monitor.count = 0
    return sim


def test_simulator_plant_matches_the_exact_discretization_at_a_grid_tension(sim):
    """The grid plant at a grid tension against e^{A dt} of the whole reduced model."""
    r = sim.reduced
    dt = sim.config.internal_step_s
    t = float(sim.plant.grid_n[10])
    plant = DiscreteStripPlant(r, t, dt, (sim.config.tension_min_n, sim.config.tension_max_n))
    a, b, c = r.state_space(t)
    ad, bd = zoh_discretize(a, b, dt)
    x = np.zeros(a.shape[0])
    rng = np.random.default_rng(1)
    for _ in range(300):
        u = rng.standard_normal(r.n_inputs)
        y = plant.step(u)
        x = ad @ x + bd @ u
    np.testing.assert_allclose(y, c @ x, rtol=1e-7, atol=1e-12)
    n_q = x.size // 2
    np.testing.assert_allclose(plant.velocity(), c[:, :n_q] @ x[n_q:], rtol=1e-7, atol=1e-10)
    np.testing.assert_allclose(plant.state, x, rtol=1e-7, atol=1e-9 * np.abs(x).max())


def test_interpolated_tension_is_close_to_exact_and_keeps_the_state(sim):
    r = sim.reduced
    dt = sim.config.internal_step_s
    grid = sim.plant.grid_n
    t_mid = float(np.sqrt(grid[20] * grid[21]))
    plant = DiscreteStripPlant(r, grid[5], dt, (sim.config.tension_min_n,
                                                sim.config.tension_max_n))
    u = np.zeros(r.n_inputs)
    u[:5] = 10.0
    for _ in range(100):
        plant.step(u)
    before = plant.output().copy()
    velocity = plant.velocity().copy()
    plant.set_tension(t_mid)
    np.testing.assert_allclose(plant.output(), before)  # no jump
    np.testing.assert_allclose(plant.velocity(), velocity)
    exact = DiscreteStripPlant(r, t_mid, dt)  # one exact grid point at t_mid
    exact.reset(plant.state)
    np.testing.assert_allclose(exact.output(), before, rtol=1e-12, atol=1e-15)
    for _ in range(400):
        plant.step(u)
        exact.step(u)
    err = np.abs(plant.output() - exact.output()).max()
    assert err < 1e-4 * np.abs(exact.output()).max()
    assert np.abs(np.linalg.eigvals(plant.ad[0])).max() < 1.0


def test_plant_refuses_a_tension_outside_its_range_and_bad_input(sim):
    r = sim.reduced
    plant = DiscreteStripPlant(r, T600, 1e-3)
    with pytest.raises(ValueError, match='outside'):
        plant.set_tension(1.1 * T600)
    with pytest.raises(ValueError, match='finite'):
        plant.step(np.full(r.n_inputs, np.nan))
    with pytest.raises(ValueError, match='finite'):
        plant.step(np.zeros(r.n_inputs - 1))
    with pytest.raises(ValueError, match='state'):
        plant.reset(np.zeros(3))
    with pytest.raises(ValueError, match='dt'):
        DiscreteStripPlant(r, T600, float('nan'))
    with pytest.raises(ValueError, match='empty'):
        DiscreteStripPlant(r, T600, 1e-3, (2 * T600, T600))


def test_eccentricity_response_matches_the_frequency_response(quiet):
    sim = quiet
    sim.update_settings(eccentricity_enabled=True, eccentricity_amplitude_n=1.0,
                        eccentricity_frequency_hz=5.0)
    n = int(6.0 / sim.config.sample_period_s)
    z = np.array([sim.step().displacement_m for _ in range(n)])
    t = (np.arange(n) + 1) * sim.config.sample_period_s
    last = t > 4.0  # the transient (damping ratio ~2 %) has died out
    basis = np.column_stack([np.sin(2 * np.pi * 5 * t[last]), np.cos(2 * np.pi * 5 * t[last])])
    coef, *_ = np.linalg.lstsq(basis, z[last], rcond=None)
    amplitude = np.hypot(coef[0], coef[1])
    h = sim.reduced.frequency_response([5.0], T600)[0][:, 5]
    np.testing.assert_allclose(amplitude, np.abs(h), rtol=0.01)


def test_crossbow_has_the_requested_depth_at_the_reference_tension(quiet):
    sim = quiet
    sim.update_settings(crossbow_enabled=True, crossbow_depth_m=1e-3)
    for _ in range(4000):
        s = sim.step()
    z = sim.monitor.mean()
    assert z[2] - 0.5 * (z[0] + z[4]) == pytest.approx(1e-3, rel=0.01)
    np.testing.assert_allclose(s.gaps_m, 0.015 - s.displacement_m)
    assert np.all(np.abs(z) < 2e-3)


def test_commands_hold_then_time_out_to_zero(quiet):
    sim = quiet
    assert sim.timed_out_channels().all()
    assert sim.set_command([1, 3], [5.0, -400.0]) == 2
    s = sim.step()
    np.testing.assert_allclose(s.force_applied_n, [5.0, 0.0, -180.0, 0.0, 0.0])
    assert list(s.timed_out) == [False, True, False, True, True]
    n_timeout = int(round(sim.settings.command_timeout_s / sim.config.sample_period_s))
    for _ in range(n_timeout + 1):
        s = sim.step()
    assert s.timed_out[0] and s.timed_out[2]
    np.testing.assert_allclose(s.force_applied_n, 0.0)
    assert sim.set_command([2, 9], [float('nan'), 1.0]) == 0
    assert sim.rejected_commands >= 2


def test_contact_latches_and_freezes_until_reset(quiet):
    sim = quiet
    for _ in range(3000):
        sim.set_command([3], [180.0])
        s = sim.step()
        if s.contact:
            break
    assert sim.contact is not None and sim.contact[1] in (2, 3, 4) and sim.contact[2] == '+z'
    frozen = sim.step().displacement_m
    np.testing.assert_allclose(sim.step().displacement_m, frozen)
    assert frozen.max() >= 0.015 - 0.0005 - 1e-9
    sim.reset()
    assert sim.contact is None
    np.testing.assert_allclose(sim.current_sample().displacement_m, 0.0, atol=1e-15)


def test_sensor_noise_and_offset(quiet):
    sim = quiet
    sim.update_settings(sensor_noise_m=1e-5, sensor_offset_m=(1e-4, 0, 0, 0, 0))
    gaps = np.array([sim.measure(np.zeros(5)) for _ in range(4000)])
    np.testing.assert_allclose(gaps.mean(axis=0), [0.0151, 0.015, 0.015, 0.015, 0.015],
                               atol=1e-6)
    np.testing.assert_allclose(gaps.std(axis=0), 1e-5, rtol=0.05)
    assert sim.measure(np.full(5, 0.02)).min() == 0.0  # clipped to the laser's range


def test_electromagnet_plant_reports_the_lower_limit(sim):
    sim = StripSimulation(PlantConfig(actuator_model='electromagnet'), reduced=sim.reduced)
    k_ideal, k_true = sim.k_crit(T600)
    # the reduced model's limit is the FE model's (its DC gain matches to 1e-5 over the
    # range), lowered by the magnets' k_neg
    from strip_model.actuator import electromagnet_negative_stiffness
    from strip_model.stability import k_crit
    assert k_ideal == pytest.approx(k_crit(sim.model, T600), rel=1e-4)
    assert k_true == pytest.approx(k_ideal - electromagnet_negative_stiffness(), rel=1e-9)
    # the strip is pulled further by a static command than with an ideal source
    sim.settings = RuntimeSettings(eccentricity_enabled=False, sensor_noise_m=0.0)
    f = 0.5
    for _ in range(3000):
        sim.set_command([1, 2, 3, 4, 5], [f] * 5)
        sim.step()
    g = sim.reduced.dc_gain(T600)[:, :5]
    k = 563.3 + 2 * f / 0.015  # linearized about the static force
    true = np.linalg.solve(np.eye(5) - k * g, g @ np.full(5, f))  # (I - k g)^-1 g F
    np.testing.assert_allclose(sim.monitor.mean(), true, rtol=0.02)


def test_band_limited_noise_has_unit_rms_and_its_band():
    src = BandLimitedNoise(2000.0, 1.0, 30.0, seed=3)
    x = np.array([src.next() for _ in range(200000)])
    assert x.std() == pytest.approx(1.0, rel=0.05)
    spec = np.abs(np.fft.rfft(x)) ** 2
    f = np.fft.rfftfreq(x.size, 1 / 2000.0)
    assert spec[(f > 2) & (f < 25)].mean() > 30 * spec[f > 150].mean()


@pytest.mark.parametrize('change', [dict(eccentricity_amplitude_n=-1.0),
                                    dict(eccentricity_frequency_hz=float('nan')),
                                    dict(air_knife_band_hz=(30.0, 1.0)),
                                    dict(sensor_offset_m=(0.0,) * 4),
                                    dict(crossbow_enabled='yes'),
                                    dict(no_such_setting=1.0)])
def test_bad_runtime_settings_are_rejected(change):
    with pytest.raises(ValueError):
        RuntimeSettings().validated(**change)


def test_bad_tension_is_rejected_and_out_of_range_clamped(sim):
    with pytest.raises(ValueError):
        sim.set_tension(-5.0)
    with pytest.raises(ValueError):
        sim.set_tension(float('nan'))
    assert sim.set_tension(1e5) == pytest.approx(sim.config.tension_max_n)
    sim.set_tension(T600)


def test_the_tension_reading_is_separate_from_the_true_tension(quiet):
    """The meter's reading (scale, offset, a faulty override) never moves the dynamics."""
    sim = quiet
    sim.set_tension(T600)
    assert sim.tension_reading_n == pytest.approx(T600)
    before = sim.plant.ad.copy()
    sim.update_settings(tension_reading_override_n=kgf_to_n(1300))
    assert sim.tension_reading_n == pytest.approx(kgf_to_n(1300))
    assert sim.tension_n == pytest.approx(T600)
    np.testing.assert_array_equal(sim.plant.ad, before)
    sim.update_settings(tension_reading_override_n=0.0, tension_reading_scale=1.05,
                        tension_reading_offset_n=-20.0)
    assert sim.tension_reading_n == pytest.approx(1.05 * T600 - 20.0)
    sim.set_tension(kgf_to_n(2000))  # beyond the modelled range: clamped dynamics,
    assert sim.tension_n == pytest.approx(sim.config.tension_max_n)
    assert sim.tension_reading_n == pytest.approx(1.05 * kgf_to_n(2000) - 20.0)  # true reading
    for bad in (dict(tension_reading_scale=0.0), dict(tension_reading_override_n=-1.0),
                dict(tension_reading_offset_n=math.nan)):
        with pytest.raises(ValueError, match='tension_reading'):
            sim.update_settings(**bad)
    sim.update_settings(tension_reading_scale=1.0, tension_reading_offset_n=0.0)


def test_a_mismatch_that_buckles_the_strip_has_no_true_limit(sim):
    from strip_model.stability import NoStableGain, k_crit_true
    g = sim.reduced.dc_gain(T600)[:, :5]
    mild = (0.0, 200.0, 0.0, 0.0, 600.0)
    plant = StripSimulation(PlantConfig(mismatch_negative_stiffness_n_per_m=mild),
                            reduced=sim.reduced)
    k_ideal, k_true, reason = plant.stability_limits(T600)
    assert reason == '' and k_true == pytest.approx(k_crit_true(g, mild), rel=1e-12)
    assert k_ideal - 600.0 < k_true < k_ideal - 200.0 * 0.5
    # 4 kN/m on the three inner actuators buckles the strip (the old true limit,
    # k_crit_equal of the modified g, said 2353 N/m: almost the ideal strip's)
    buckled = (0.0, 4000.0, 4000.0, 4000.0, 0.0)
    plant = StripSimulation(PlantConfig(mismatch_negative_stiffness_n_per_m=buckled),
                            reduced=sim.reduced)
    k_ideal, k_true, reason = plant.stability_limits(T600)
    assert math.isnan(k_true) and 'statically unstable' in reason and k_ideal > 2000.0
    with pytest.raises(NoStableGain):
        plant.k_crit(T600)
