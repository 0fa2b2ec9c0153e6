"""Commissioning identification on data from the core simulator (no ROS).

The plant is mismatched (extra negative stiffness per actuator, thicker strip, its
tension meter reading 4 % high) and runs with sensor noise, the 5 Hz roll tone and air-knife noise:
the measured g must contain the plant's true g within its stated uncertainty, and the
fitted model must give the true K_crit.
"""

import math

import numpy as np
import pytest

from strip_model.calibration import (
    CalibrationError,
    ModelCalibration,
    calibration_from_dict,
    load_calibration,
)
from strip_model.identification import (
    CommissioningPlan,
    ExcitationData,
    IdentificationError,
    ForceChange,
    estimate_dc_gain,
    fit_calibration,
    k_crit_with_sigma,
    quiet_windows,
    simulate_commissioning,
    ssi_modes,
    applied_test_force,
)
from strip_model.params import StripParameters, kgf_to_n
from strip_model.schedule import GainSchedule, ScheduleSettings, StabilityLimits
from strip_model.simulation import PlantConfig, RuntimeSettings, StripSimulation
from strip_model.stability import k_crit_equal, with_negative_stiffness

K_MISMATCH = (150.0, 100.0, 200.0, 50.0, 120.0)
THICKNESS_SCALE = 1.03
READING_SCALE = 1.04
PLAN = CommissioningPlan(tensions_n=(kgf_to_n(600.0), kgf_to_n(1300.0)), dwell_s=1.2,
                         quiet_s=3.0, settle_s=1.0)


@pytest.fixture(scope='module')
def plant():
    config = PlantConfig(mismatch_negative_stiffness_n_per_m=K_MISMATCH,
                         mismatch_thickness_scale=THICKNESS_SCALE)
    settings = RuntimeSettings(sensor_noise_m=3e-6, air_knife_enabled=True,
                               air_knife_rms_n=0.2, tension_reading_scale=READING_SCALE)
    return StripSimulation(config, PLAN.tensions_n[0], settings)


@pytest.fixture(scope='module')
def record(plant):
    return simulate_commissioning(plant, PLAN)


@pytest.fixture(scope='module')
def estimates(record):
    return estimate_dc_gain(record, roll_hz=5.0)


@pytest.fixture(scope='module')
def fit(estimates):
    return fit_calibration(estimates, StripParameters(), 0.0)


def test_test_force_moves_along_a_raised_cosine():
    sim = StripSimulation(PlantConfig(), kgf_to_n(600.0),
                          RuntimeSettings(eccentricity_enabled=False, sensor_noise_m=0.0))
    sim.update_settings(test_force_ramp_s=0.2)
    sim.update_settings(test_force_n=(0.0, 2.0, 0.0, 0.0, 0.0))
    forces = np.array([sim.step().force_applied_n for _ in range(400)])
    t = (np.arange(400) + 0.5) * 1e-3
    expected = applied_test_force([ForceChange(0.0, (0.0, 2.0, 0.0, 0.0, 0.0), 0.2)], t)
    assert forces[:, 1] == pytest.approx(expected[:, 1], abs=0.02)
    assert forces[-1, 1] == pytest.approx(2.0)
    assert np.all(forces[:, [0, 2, 3, 4]] == 0.0)
    with pytest.raises(ValueError, match='test_force_n'):
        sim.update_settings(test_force_n=(0.0, 50.0, 0.0, 0.0, 0.0))


def test_mismatch_sets_the_plants_true_limit():
    t = kgf_to_n(600.0)
    base = StripSimulation(PlantConfig(), t)
    equal = StripSimulation(PlantConfig(mismatch_negative_stiffness_n_per_m=(300.0,) * 5),
                            t, reduced=base.reduced)
    k_ideal, k_true = equal.k_crit(t)
    assert k_true == pytest.approx(k_ideal - 300.0, rel=1e-9)
    thick = StripSimulation(PlantConfig(mismatch_thickness_scale=1.1), t)
    assert thick.k_crit(t)[0] > 1.02 * base.k_crit(t)[0]
    with pytest.raises(ValueError, match='mismatch_thickness_scale'):
        PlantConfig(mismatch_thickness_scale=0.1)
    with pytest.raises(ValueError, match='mismatch_negative_stiffness'):
        PlantConfig(mismatch_negative_stiffness_n_per_m=(1.0, 2.0))


def test_excitation_stays_in_its_budget(record, estimates):
    assert PLAN.max_force_n == pytest.approx(2.0)
    assert np.nanmax(np.abs(record.displacement_m)) < 1e-3  # the stated 1 mm budget
    for e in estimates:
        assert e.max_force_n == pytest.approx(2.0)


def test_g_is_recovered_within_its_stated_uncertainty(plant, estimates):
    assert [round(e.tension_reading_n / READING_SCALE) for e in estimates] == \
        [round(t) for t in PLAN.tensions_n]
    for e in estimates:
        truth = plant.true_dc_gain(e.tension_reading_n / READING_SCALE)
        z = np.abs(e.g_sym - truth) / e.sigma_sym
        assert z.max() < 3.0, (e.tension_reading_n, z.round(2))
        # the uncertainty is informative: below 1 % on the diagonal and on K_crit
        assert np.all(np.diag(e.sigma_sym) < 0.01 * np.diag(truth))
        k_meas, k_sigma = k_crit_with_sigma(e.g_sym, e.covariance)
        k_true = k_crit_equal(truth)
        assert abs(k_meas - k_true) < 3 * k_sigma
        assert k_sigma < 0.01 * k_true


def test_fit_recovers_the_mismatch_and_the_true_limit(plant, estimates, fit):
    cal = fit.calibration
    sd = np.sqrt(np.diag(fit.covariance))
    truth = np.array(K_MISMATCH + (READING_SCALE, THICKNESS_SCALE))
    got = np.array(cal.negative_stiffness_n_per_m + (cal.tension_reading_scale,
                                                     cal.thickness_scale))
    assert np.all(np.abs(got - truth) < 3.5 * sd), ((got - truth) / sd).round(2)
    assert cal.tension_reading_scale_sigma < 0.01
    for e in estimates:
        true_limit = plant.k_crit(e.tension_reading_n / READING_SCALE)[1]
        nominal = k_crit_equal(StabilityLimits().limit(StripParameters(),
                                                       e.tension_reading_n).g)
        assert abs(nominal - true_limit) > 0.05 * true_limit  # uncalibrated: off
        assert cal.k_crit(StripParameters(), e.tension_reading_n) == \
            pytest.approx(true_limit, rel=0.01)
    # between the tensions measured the calibrated model holds too
    middle = kgf_to_n(900.0)
    assert cal.k_crit(StripParameters(), READING_SCALE * middle) == \
        pytest.approx(plant.k_crit(middle)[1], rel=0.01)


def test_modes_of_a_quiet_stretch_match_the_plant():
    """First mode frequency within 2 %, damping within 40 % (20 s of air-knife noise: the
    estimates' own scatter is about 0.5 % and 15 %)."""
    t = kgf_to_n(600.0)
    sim = StripSimulation(PlantConfig(seed=1), t,
                          RuntimeSettings(air_knife_enabled=True, sensor_noise_m=3e-6))
    y = np.array([sim.config.nominal_gap_m - sim.step().gaps_m for _ in range(20000)])
    modes = ssi_modes(y, 1000.0)
    tone = [m for m in modes if m.harmonic]
    assert tone and tone[0].frequency_hz == pytest.approx(5.0, abs=0.01)
    first = min((m for m in modes if not m.harmonic), key=lambda m: m.frequency_hz)
    assert first.frequency_hz == pytest.approx(7.323, rel=0.02)
    zeta_model = 1e-3 * math.pi * 7.323  # Rayleigh beta omega / 2
    assert first.damping == pytest.approx(zeta_model, rel=0.4)


def test_no_excitation_or_a_missing_actuator_is_named(record):
    quiet = ExcitationData(record.time_s, record.displacement_m, None, [], record.tension)
    with pytest.raises(IdentificationError, match='test force'):
        estimate_dc_gain(quiet)
    without_3 = [c for c in record.changes if c.force_n[2] == 0.0]
    partial = ExcitationData(record.time_s, record.displacement_m, None, without_3,
                             record.tension)
    with pytest.raises(IdentificationError, match=r'actuator\(s\) 3'):
        estimate_dc_gain(partial, roll_hz=5.0)


def test_a_sensor_fault_during_a_plateau_is_refused(record):
    y = record.displacement_m.copy()
    w = quiet_windows(record, min_s=1.0, settle_s=0.5)[0]
    late = record.time_s > w.end_s + 2.0
    y[late, 1] = np.nan
    broken = ExcitationData(record.time_s, y, None, record.changes, record.tension)
    with pytest.raises(IdentificationError, match=r'sensor\(s\) 2 .*fault'):
        estimate_dc_gain(broken, roll_hz=5.0)


def test_calibration_file_round_trip_and_validation(tmp_path, fit):
    path = fit.calibration.save(tmp_path / 'cal.yaml')
    back = load_calibration(path)
    assert back.negative_stiffness_n_per_m == pytest.approx(
        fit.calibration.negative_stiffness_n_per_m)
    assert back.thickness_scale == pytest.approx(fit.calibration.thickness_scale)
    data = back.to_dict()
    for key, value, message in (('tension_reading_scale', 0.0, 'tension_reading_scale'),
                                ('thickness_scale', float('nan'), 'thickness_scale'),
                                ('negative_stiffness_n_per_m', [1.0, 'x'], r'\[2\]'),
                                ('format', 'other/9', 'format'),
                                ('bogus', 1, 'unknown')):
        bad = dict(data, **{key: value})
        with pytest.raises(CalibrationError, match=message):
            calibration_from_dict(bad, 'cal.yaml')
    with pytest.raises(CalibrationError, match='cannot read'):
        load_calibration(tmp_path / 'missing.yaml')


def test_calibrated_schedule_uses_the_measured_limit():
    cal = ModelCalibration(negative_stiffness_n_per_m=K_MISMATCH,
                           tension_reading_scale=READING_SCALE,
                           thickness_scale=THICKNESS_SCALE)
    reading = READING_SCALE * kgf_to_n(800.0)
    schedule = GainSchedule(ScheduleSettings(magnet_negative_stiffness_n_per_m=563.0,
                                             tension_min_n=kgf_to_n(400.0), rise_hold_s=0.0))
    schedule.update_tension(reading, 0.0)
    nominal = schedule.k_crit_true
    schedule.set_calibration(cal)
    expected = k_crit_equal(with_negative_stiffness(
        StabilityLimits().limit(StripParameters(thickness_m=0.8e-3 * THICKNESS_SCALE),
                                kgf_to_n(800.0)).g, K_MISMATCH))
    # the grid rounds the reading down by < 10 N: K_crit within 0.1 %
    assert schedule.k_crit_true == pytest.approx(expected, rel=1e-3)
    assert schedule.k_neg == 0.0  # the calibration carries the negative stiffness
    assert schedule.k_crit_true != pytest.approx(nominal, rel=0.01)
    assert schedule.k_applied <= schedule.k_target
    schedule.set_calibration(None)
    assert schedule.k_crit_true == pytest.approx(nominal)


def test_shipped_commissioning_scenario_is_the_plan():
    from pathlib import Path

    import yaml
    from strip_line.scenario import load_scenario

    import strip_line
    path = Path(strip_line.__file__).parent / 'scenarios' / 'commissioning.yaml'
    assert yaml.safe_load(path.read_text()) == CommissioningPlan().scenario()
    scenario = load_scenario(path)
    assert scenario.start_parameters['gain_scheduler'] == {'margin': 0.01, 'tuning': 'paper',
                                                           'tension_check.enabled': False}
    assert scenario.start_parameters['strip_ppf_controller'] == {'k_ppf': 0.0, 'k_int': 0.0}
    forces = [a.parameters['test_force.n'] for a in scenario.actions
              if 'test_force.n' in a.parameters]
    assert max(abs(f) for v in forces for f in v) == 2.0
    assert all(sum(1 for f in v if f) <= 1 for v in forces)  # one actuator at a time
    # the gain is never raised: no event sets a margin, k_ppf or k_int
    assert not any(set(a.parameters) & {'margin', 'k_ppf', 'k_int'} for a in scenario.actions)
    assert sorted({round(s.end_n) for s in scenario.segments}) == [8826, 12749]


def test_the_tension_reading_offset_is_fitted_from_three_tensions():
    """g at three readings of a plant whose meter reads 1.04 T + 500 N (thickness x1.03,
    k_j extra), each entry with 0.3 % noise of known covariance: with the offset free the
    fit recovers every parameter within 3 sigma and the offset to a few tens of N.  With
    one tension the offset is refused (it is the scale there).  (Held at 0, such data fit
    badly: reduced chi-square 22 and biased k_j in the simulated commissioning,
    docs/commissioning.md.)"""
    from strip_model.identification import GainEstimate, model_dc_gain
    params, offset = StripParameters(), 500.0
    rng = np.random.default_rng(7)
    estimates = []
    for kgf in (600.0, 900.0, 1300.0):
        reading = READING_SCALE * kgf_to_n(kgf) + offset
        g = model_dc_gain(params, reading, np.array(K_MISMATCH), READING_SCALE,
                          THICKNESS_SCALE, offset)
        sigma = 0.003 * np.abs(g) + 1e-3 * np.abs(g).max() * 0.01
        noisy = g + rng.standard_normal(g.shape) * sigma
        noisy = 0.5 * (noisy + noisy.T)
        sig_sym = sigma / math.sqrt(2)
        estimates.append(GainEstimate(
            tension_reading_n=reading, g=noisy, sigma=sigma, g_sym=noisy, sigma_sym=sig_sym,
            n_windows=10, chi2=np.ones(5), nonlinearity=np.zeros(5), reciprocity=0.0,
            max_force_n=2.0, max_displacement_m=1e-4,
            covariance=np.diag(sig_sym.ravel() ** 2)))
    free = fit_calibration(estimates, params, 0.0, fit_offset=True)
    assert free.names[-1] == 'tension_reading_offset_n'
    cal, sd = free.calibration, np.sqrt(np.diag(free.covariance))
    truth = np.array(K_MISMATCH + (READING_SCALE, THICKNESS_SCALE, offset))
    got = np.array(cal.negative_stiffness_n_per_m + (cal.tension_reading_scale,
                                                     cal.thickness_scale,
                                                     cal.tension_reading_offset_n))
    assert np.all(np.abs(got - truth) < 3 * sd), ((got - truth) / sd).round(2)
    assert cal.tension_reading_offset_sigma_n == pytest.approx(sd[-1])
    assert 0 < cal.tension_reading_offset_sigma_n < 60.0
    assert free.chi2 < 2.0
    with pytest.raises(IdentificationError, match='two tensions'):
        fit_calibration(estimates[:1], params, 0.0, fit_offset=True)
