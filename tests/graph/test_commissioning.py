"""Commissioning end to end: identify a mismatched plant from a recording, calibrate.

The plant has its own truth (extra negative stiffness per actuator, a 3 % thinner strip,
a tension meter reading 4 % high: the plant publishes that reading on /strip/tension, the
scheduler and the recording see only it) that the scheduler does not know.  Run 1: a short
variant of the shipped commissioning scenario (one tension, 800 kgf; 1.2 s plateaus,
2 s quiet stretch: 36 s simulated instead of 228 s) in lockstep, recorded; `identify`
on the bag.  Run 2: the same plant with the scheduler loading the calibration at margin
0.8: its K_crit is within 2 % of the plant's true limit (the nominal model of run 1 is
off by the mismatch) and the line runs at 0.8 of the true limit without a guard trip.
"""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from strip_bag.identify import identify, read_statuses
from strip_model.identification import CommissioningPlan
from strip_model.params import kgf_to_n

pytestmark = [pytest.mark.ros, pytest.mark.graph]

STRIP_LINE = str(Path(sys.prefix) / 'bin' / 'strip-line')
TENSION_KGF = 800.0
MISMATCH = {'mismatch': {'negative_stiffness_n_per_m': [250.0, 200.0, 300.0, 150.0, 220.0],
                         'thickness_scale': 0.97},
            'tension_reading': {'scale': 1.04}}
PLAN = CommissioningPlan(tensions_n=(kgf_to_n(TENSION_KGF),), dwell_s=1.2, quiet_s=2.0,
                         settle_s=1.0)


def _run_line(tmp_path, name, parameters, scenario, ros_env, timeout_s=600.0):
    """strip-line run (lockstep, recorded) to its end; returns the bag folder."""
    folder = tmp_path / name
    folder.mkdir()
    config = folder / 'line.yaml'
    config.write_text(yaml.safe_dump({
        'line': {'log_dir': str(folder / 'log'), 'bag_dir': str(folder / 'bags'),
                 'record': True, 'status_period_s': 5.0},
        'parameters': parameters}))
    scenario_path = folder / 'scenario.yaml'
    scenario_path.write_text(yaml.safe_dump(scenario, sort_keys=False))
    proc = subprocess.run([STRIP_LINE, 'run', '--config', str(config), '--scenario',
                           str(scenario_path), '--lockstep'], env=ros_env,
                          capture_output=True, text=True, timeout=timeout_s)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    (bag,) = list((folder / 'bags').iterdir())
    return bag


def _statuses(bag, topic):
    return [kv for t, kv in read_statuses(bag, (topic,))]


@pytest.fixture(scope='module')
def commissioning(module_ros_env, tmp_path_factory):
    tmp = tmp_path_factory.mktemp('commissioning')
    scenario = PLAN.scenario(name='commissioning-short', ambient_air_knife=False)
    env, _ = module_ros_env
    bag = _run_line(tmp, 'run1', {'strip_sim': MISMATCH}, scenario, env)
    result = identify(bag, tmp / 'identification')
    return tmp, bag, result, env


@pytest.mark.timeout(900)  # the commissioning run: 36 s simulated, 0.3-1x real time
def test_commissioning_measures_the_true_limit(commissioning):
    _, bag, result, _ = commissioning
    plant = _statuses(bag, '/strip/plant_status')[-1]
    true_limit = float(plant['k_crit_true_n_per_m'])
    (t,) = result['tensions']
    print(f'K_crit true {true_limit:.1f} N/m, measured {t["k_crit_measured_n_per_m"]:.1f} '
          f'+- {t["k_crit_sigma_n_per_m"]:.1f}, nominal {t["k_crit_nominal_n_per_m"]:.1f}, '
          f'calibrated {t["k_crit_calibrated_n_per_m"]:.1f}')
    assert abs(t['k_crit_measured_n_per_m'] - true_limit) < \
        max(3 * t['k_crit_sigma_n_per_m'], 0.01 * true_limit)
    assert t['k_crit_calibrated_n_per_m'] == pytest.approx(true_limit, rel=0.02)
    # what the scheduler used during commissioning (nominal model) is off by the mismatch
    schedule = [kv for kv in _statuses(bag, '/strip/schedule')
                if float(kv['tension_used_n']) > kgf_to_n(TENSION_KGF - 20)]
    nominal = float(schedule[-1]['k_crit_true'])
    assert abs(nominal / true_limit - 1) > 0.04  # far outside the 2 % the calibration keeps
    assert all(kv['guard_tripped'] == 'False' for kv in schedule)
    assert t['max_test_force_n'] == pytest.approx(2.0)
    assert t['max_displacement_m'] < 1e-3
    # the plant's truth recovered from the recording: its tension meter's scale (the
    # scheduler was told the scaled reading on /strip/tension), thickness and negative
    # stiffness per actuator (mismatch + the actuator model's), each within 3 sigma
    fit = {n: (v, sd) for n, v, sd in zip(*(result['fit'][k] for k in
                                           ('names', 'values', 'sigma')))}
    k_model = float(plant['negative_stiffness_n_per_m'])
    truth = {'tension_reading_scale': MISMATCH['tension_reading']['scale'],
             'thickness_scale': MISMATCH['mismatch']['thickness_scale'],
             **{f'k_{j + 1}': k + k_model for j, k in
                enumerate(MISMATCH['mismatch']['negative_stiffness_n_per_m'])}}
    print('fitted (value, sigma) against the truth:',
          {n: (round(v, 4), round(sd, 4), truth[n]) for n, (v, sd) in fit.items()})
    for name, true_value in truth.items():
        value, sd = fit[name]
        assert abs(value - true_value) <= 3 * sd, (name, value, sd, true_value)
    assert fit['tension_reading_scale'][1] < 0.01  # resolves the 4 % the meter reads high
    assert t['tension_reading_n'] == pytest.approx(1.04 * kgf_to_n(TENSION_KGF), rel=1e-3)


@pytest.mark.timeout(600)
def test_calibrated_scheduler_runs_at_margin_0_8_of_the_true_limit(commissioning):
    tmp, _, result, env = commissioning
    scenario = {'name': 'calibrated', 'duration_s': 10.0,
                'initial_tension_kgf': TENSION_KGF,
                'events': [{'at_s': 0.0, 'log': 'calibrated line, margin 0.8'}]}
    parameters = {'strip_sim': MISMATCH,
                  # no air knife in this short run: the tension cross-check would hold
                  # the rise from the lowest tension to 800 kgf (it is not what is tested)
                  'gain_scheduler': {'margin': 0.8, 'tuning': 'paper',
                                     'tension_check.enabled': False,
                                     'model_calibration_file': result['calibration_file']}}
    bag = _run_line(tmp, 'run2', parameters, scenario, env)
    plant = _statuses(bag, '/strip/plant_status')
    true_limit = float(plant[-1]['k_crit_true_n_per_m'])
    assert all(kv['contact'] == 'none' for kv in plant)
    schedule = _statuses(bag, '/strip/schedule')
    last = schedule[-1]
    k_crit, k_applied = float(last['k_crit_true']), float(last['k_applied'])
    print(f'K_crit scheduler {k_crit:.1f} N/m, true {true_limit:.1f}, applied '
          f'{k_applied:.1f} = {k_applied / true_limit:.3f} x true')
    assert k_crit == pytest.approx(true_limit, rel=0.02)
    assert k_applied == pytest.approx(0.8 * true_limit, rel=0.02)
    assert all(kv['guard_tripped'] == 'False' for kv in schedule)
    assert np.isfinite(k_applied)
