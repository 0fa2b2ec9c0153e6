"""`strip-bag identify` on commissioning recordings made from the core simulator.

One tension, a mismatched plant (extra negative stiffness, thicker strip, tension meter
4 % high) with sensor noise and the 5 Hz roll tone: the K_crit measured from the bag
holds the plant's true limit within its uncertainty, the calibration file makes the
scheduler's limit the true one; a bag without the test force, or with a fault during it,
gets a message saying so and no calibration file.
"""

import json

import numpy as np
import pytest

from strip_bag import cli
from strip_bag.bagreader import BagError
from strip_bag.identify import identify
from strip_model.calibration import load_calibration
from strip_model.identification import CommissioningPlan, simulate_commissioning
from strip_model.params import StripParameters, kgf_to_n
from strip_model.schedule import GainSchedule, ScheduleSettings, StabilityLimits
from strip_model.simulation import PlantConfig, RuntimeSettings, StripSimulation

from synthetic import write_commissioning_bag

TENSION_N = kgf_to_n(800.0)
READING_SCALE = 1.04
PLAN = CommissioningPlan(tensions_n=(TENSION_N,), dwell_s=1.2, quiet_s=3.0, settle_s=0.5)
PLANT_PARAMETERS = {'test_force.ramp_s': PLAN.ramp_s, 'eccentricity.frequency_hz': 5.0,
                    'eccentricity.enabled': True, 'strip.thickness_m': 0.8e-3,
                    'nominal_gap_m': 0.015}


@pytest.fixture(scope='module')
def session(tmp_path_factory):
    config = PlantConfig(mismatch_negative_stiffness_n_per_m=(200.0, 150.0, 250.0, 100.0, 180.0),
                         mismatch_thickness_scale=1.04)
    sim = StripSimulation(config, TENSION_N, RuntimeSettings(
        sensor_noise_m=3e-6, tension_reading_scale=READING_SCALE))
    data = simulate_commissioning(sim, PLAN)
    root = tmp_path_factory.mktemp('commissioning')
    write_commissioning_bag(root / 'good', data, PLANT_PARAMETERS)
    return sim, data, root


def test_identify_measures_the_true_limit_and_writes_a_calibration(session, tmp_path):
    sim, data, root = session
    result = identify(root / 'good', tmp_path / 'out')
    true_limit = sim.k_crit(TENSION_N)[1]
    (t,) = result['tensions']
    assert t['tension_reading_n'] == pytest.approx(READING_SCALE * TENSION_N)
    assert abs(t['k_crit_measured_n_per_m'] - true_limit) < 3 * t['k_crit_sigma_n_per_m']
    assert t['k_crit_sigma_n_per_m'] < 0.005 * true_limit
    # the nominal model is off by the mismatch, the calibrated one is not
    assert abs(t['k_crit_nominal_n_per_m'] / true_limit - 1) > 0.05
    assert t['k_crit_calibrated_n_per_m'] == pytest.approx(true_limit, rel=0.005)
    g_true = sim.true_dc_gain(TENSION_N)
    z = np.abs(np.array(t['g_measured_m_per_n']) - g_true) / np.array(t['g_sigma_m_per_n'])
    assert z.max() < 3.0
    for name in ('report.md', 'identification.json', 'calibration.yaml',
                 'g_measured_vs_model.png', 'k_crit.png', 'frequencies.png',
                 'parameters.png'):
        assert (tmp_path / 'out' / name).is_file(), name
    report = (tmp_path / 'out' / 'report.md').read_text()
    assert 'K_crit' in report and 'Fitted parameters' in report
    # the scheduler with this calibration: its limit at the reading is the true limit
    cal = load_calibration(tmp_path / 'out' / 'calibration.yaml')
    schedule = GainSchedule(ScheduleSettings(tension_min_n=kgf_to_n(400.0), rise_hold_s=0.0),
                            StripParameters(), StabilityLimits(calibration=cal))
    schedule.update_tension(READING_SCALE * TENSION_N, 0.0)
    assert schedule.k_crit_true == pytest.approx(true_limit, rel=0.01)


def test_identify_cli_json(session, tmp_path, capsys):
    _, _, root = session
    assert cli.main(['identify', str(root / 'good'), '--out', str(tmp_path), '--json']) == 0
    result = json.loads(capsys.readouterr().out)
    assert result['calibration_file'] == str(tmp_path / 'calibration.yaml')
    assert len(result['fit']['values']) == 7
    # one tension: the offset of the reading is not fitted (it is the scale there)
    assert result['fit']['tension_reading_offset'].startswith('held at 0 N')
    assert cli.main(['identify', str(root / 'good'), '--out', str(tmp_path / 'known'),
                     '--tension-offset', '100']) == 0
    cal = load_calibration(tmp_path / 'known' / 'calibration.yaml')
    assert cal.tension_reading_offset_n == 100.0 and cal.tension_reading_offset_sigma_n == 0
    assert 'held at 100 N (given)' in (tmp_path / 'known' / 'report.md').read_text()


def test_a_recording_without_test_force_gets_no_calibration(session, tmp_path, capsys):
    _, data, root = session
    write_commissioning_bag(tmp_path / 'quiet', data, PLANT_PARAMETERS, with_test_force=False)
    out = tmp_path / 'out'
    out.mkdir()
    (out / 'calibration.yaml').write_text('stale')
    assert cli.main(['identify', str(tmp_path / 'quiet'), '--out', str(out)]) == 2
    err = capsys.readouterr().err
    assert 'test force' in err and 'commissioning scenario' in err
    assert not (out / 'calibration.yaml').exists()  # a stale one is not left behind


def test_a_fault_during_the_test_gets_no_calibration(session, tmp_path):
    _, data, root = session
    write_commissioning_bag(tmp_path / 'fault', data, PLANT_PARAMETERS, fault_at_s=12.0)
    with pytest.raises(BagError, match='fault during the test.*contact'):
        identify(tmp_path / 'fault', tmp_path / 'out')
    assert not (tmp_path / 'out' / 'calibration.yaml').exists()
