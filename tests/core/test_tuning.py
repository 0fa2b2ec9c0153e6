"""Broadband PPF tuning (strip_model.tuning): the sampled model, the optimum, its
prediction against an independent time simulation, stability either side of the limit."""

import json
import math

import numpy as np
import pytest

from strip_model.control import ChannelSettings
from strip_model.fem import build_fe_model
from strip_model.krylov import reduce
from strip_model.params import StripParameters, kgf_to_n
from strip_model.plant import zoh_discretize
from strip_model.simulation import PlantConfig, RuntimeSettings, StripSimulation
from strip_model.stability import dc_gain, k_crit_equal
from strip_model.tuning import (BandSettings, BroadbandTuner, SampledStrip, optimise,
                                simulated_broadband_db, unequal_gain_improvement)

T600, T1300 = kgf_to_n(600.0), kgf_to_n(1300.0)


@pytest.fixture(scope='module')
def fe():
    return build_fe_model(StripParameters())


@pytest.fixture(scope='module')
def k_crits(fe):
    return {t: k_crit_equal(dc_gain(fe, t)) for t in (T600, T1300)}


@pytest.fixture(scope='module')
def tuner():
    """PPF alone (the paper's figures and the issue's targets)."""
    return BroadbandTuner(band=BandSettings(k_int=0.0))


@pytest.fixture(scope='module')
def tuner_int(tuner):
    """With the line's flatness integrator (K_int = 5000 N/(m s)) beside the PPF."""
    return BroadbandTuner(band=BandSettings(k_int=5000.0), reduced=tuner.reduced)


def test_sampled_strip_is_the_zoh_of_the_reduced_model(fe):
    red = reduce(fe, T600, q=8)
    band = BandSettings(k_int=0.0, resolution_hz=1.0)
    strip = SampledStrip(red, T600, band)
    a, b, c = red.state_space(T600)
    ad, bd = zoh_discretize(a, b, band.dt_s)
    for i in (0, 7, 15, 23, strip.freqs_hz.size - 1):
        z = np.exp(2j * np.pi * strip.freqs_hz[i] * band.dt_s)
        ref = c @ np.linalg.solve(z * np.eye(ad.shape[0]) - ad, bd)
        assert np.abs(strip.p[i] - ref).max() <= 1e-9 * np.abs(ref).max()


def test_equal_gain_shortcut_matches_the_general_solve(tuner):
    strip = tuner.sampled(T600)
    equal = strip.controller_response(7.0, 0.4, 1100.0)
    per_channel = strip.controller_response(7.0, 0.4, np.full(5, 1100.0))
    assert strip.band_power(equal) == pytest.approx(strip.band_power(per_channel), rel=1e-9)


def test_band_grid_is_converged(tuner):
    coarse = tuner.sampled(T600)
    fine = SampledStrip(tuner.reduced, T600, BandSettings(k_int=0.0, resolution_hz=0.01))
    for args in ((5.0, 0.7, 2000.0), (6.9, 0.42, 1057.0)):
        assert coarse.broadband_db(*args) == pytest.approx(fine.broadband_db(*args), abs=2e-3)


def test_paper_tuning_figures(tuner, k_crits):
    """The paper's 5 Hz / 0.7 / 0.8 K_crit: about -5.2 and -2.8 dB (the issue's figures)."""
    paper = [tuner.tune(t, k_crits[t], 0.8, 'paper').predicted_broadband_db
             for t in (T600, T1300)]
    assert paper == pytest.approx([-5.17, -2.75], abs=0.03)


def test_broadband_meets_the_targets_and_stays_stable(tuner, k_crits):
    for t, target in ((T600, -6.5), (T1300, -5.0)):
        best = tuner.tune(t, k_crits[t], 0.8, with_flatness=True)
        paper = tuner.tune(t, k_crits[t], 0.8, 'paper', check_sampled=False)
        assert best.predicted_broadband_db <= target
        assert best.predicted_broadband_db < paper.predicted_broadband_db - 1.0
        assert best.k_ppf <= 0.8 * k_crits[t] + 1e-9
        assert best.sampled_spectral_radius < 1.0 and best.stable
        # a flat optimum: 10 % on the filter or the gain, 0.1 on the damping, < 0.3 dB
        assert 0.0 <= min(best.flatness.values()) and max(best.flatness.values()) < 0.3


def test_the_short_scan_finds_the_global_optimum(tuner, k_crits):
    for t in (T600, T1300):
        strip = tuner.sampled(t)
        quick = optimise(strip, k_crits[t], 0.8)
        full = optimise(strip, k_crits[t], 0.8, global_scan=True)
        assert quick.predicted_broadband_db <= full.predicted_broadband_db + 0.01


def test_other_coil_and_margin(fe):
    params = StripParameters(thickness_m=1.2e-3)
    tuner = BroadbandTuner(params, BandSettings(k_int=0.0))
    kc = k_crit_equal(dc_gain(build_fe_model(params), T600))
    low = tuner.tune(T600, kc, 0.3)
    assert low.k_ppf <= 0.3 * kc + 1e-9 and low.sampled_spectral_radius < 1.0
    strip = tuner.sampled(T600)
    assert low.predicted_broadband_db == pytest.approx(optimise(
        strip, kc, 0.3, global_scan=True).predicted_broadband_db, abs=0.01)


def test_unequal_gains_do_not_measurably_help(tuner, fe, k_crits):
    strip = tuner.sampled(T600)
    best = tuner.tune(T600, k_crits[T600], 0.8, check_sampled=False)
    out = unequal_gain_improvement(strip, dc_gain(fe, T600), best, max_evaluations=400)
    assert out['equal_db'] == pytest.approx(best.predicted_broadband_db, abs=1e-6)
    assert -0.1 < out['improvement_db'] <= 1e-6


def test_stability_either_side_of_the_limit_with_the_new_filter(tuner, tuner_int, k_crits):
    """PPF alone: the sampled loop crosses within 1 % of the DC limit K_crit (eq. 50).
    With the flatness integrator the limit is lower (Fig. 11), still above 0.9 K_crit."""
    kc = k_crits[T600]
    best = tuner.tune(T600, kc, 0.8, check_sampled=False)
    strip = tuner.sampled(T600)
    f, xi = best.filter_frequency_hz, best.filter_damping
    assert strip.spectral_radius(f, xi, 0.99 * kc) < 1.0 < strip.spectral_radius(f, xi, 1.01 * kc)
    with_int = tuner_int.sampled(T600)
    assert with_int.spectral_radius(f, xi, 0.9 * kc) < 1.0
    assert with_int.spectral_radius(f, xi, 1.01 * kc) > 1.0


@pytest.fixture(scope='module')
def sim():
    quiet = RuntimeSettings(eccentricity_enabled=False, sensor_noise_m=0.0)
    return StripSimulation(PlantConfig(), T600, quiet)


def _simulate(sim, tension_n, settings):
    sim.reset()
    sim.set_tension(tension_n)
    sim.step_index = 0
    sim.command_time_s[:] = -math.inf
    return simulated_broadband_db(sim, settings, duration_s=12.0)['mean_energy_m2']


@pytest.mark.slow
def test_prediction_against_the_time_simulation(sim, tuner, tuner_int, k_crits):
    """The predicted dB against the core plant stepped with five ChannelControllers and a
    band-limited force on all five actuators (simulated_broadband_db)."""
    cases = [(tuner, T600, 'broadband'), (tuner, T600, 'paper'), (tuner, T1300, 'broadband'),
             (tuner_int, T600, 'broadband')]
    open_energy = {t: _simulate(sim, t, None) for t in (T600, T1300)}
    for tn, t, method in cases:
        r = tn.tune(t, k_crits[t], 0.8, method, check_sampled=False)
        settings = ChannelSettings(k_ppf=r.k_ppf, filter_frequency_hz=r.filter_frequency_hz,
                                   filter_damping=r.filter_damping, k_int=tn.band.k_int,
                                   force_limit_n=1000.0)  # never reached: linear
        simulated = 10 * math.log10(_simulate(sim, t, settings) / open_energy[t])
        assert simulated == pytest.approx(r.predicted_broadband_db, abs=0.05), (t, method)


def test_cli_tune_json(capsys):
    from strip_model.cli import main
    assert main(['tune', '--tension-kgf', '600', '1300', '--json']) == 0
    out = json.loads(capsys.readouterr().out)
    assert [o['tension_kgf'] for o in out] == [600, 1300]
    for o in out:
        assert {'filter_frequency_hz', 'filter_damping', 'k_ppf',
                'predicted_broadband_db'} <= set(o)
        assert o['stable'] and o['k_ppf'] <= 0.8 * o['k_crit']
    assert out[0]['predicted_broadband_db'] <= -6.5
    assert out[1]['predicted_broadband_db'] <= -5.0


@pytest.mark.parametrize('args', [['--margin', '1.2'], ['--k-int', '-1'],
                                  ['--tuning', 'magic'], ['--dt', '0']])
def test_cli_tune_bad_input(capsys, args):
    from strip_model.cli import main
    assert main(['tune', *args]) == 2
    assert 'strip-model: error' in capsys.readouterr().err
