"""Commissioning identification on the core simulator: accuracy and cost (no ROS).

A mismatched plant (extra negative stiffness per actuator, thickness scale, its tension
meter reading high), sensor noise, the 5 Hz roll tone and optionally the air knife; the
shipped commissioning plan (or a shorter one) run by simulate_commissioning, then
estimate_dc_gain, k_crit_with_sigma and fit_calibration.  Prints JSON per tension: the
plant's true K_crit, the measured one with its standard uncertainty, the nominal and
calibrated model's; the fitted parameters against the truth; wall times.  Never fails.

    .venv/bin/python bench/bench_identify.py [--short] [--air-knife-n 0.2] \
        [--reading-offset-n 500 [--hold-offset]]
"""

import argparse
import json
import os
import platform
import time

import numpy as np

from strip_bag.identify import OFFSET_MIN_TENSIONS
from strip_model.identification import (
    CommissioningPlan,
    estimate_dc_gain,
    fit_calibration,
    k_crit_with_sigma,
    simulate_commissioning,
)
from strip_model.params import StripParameters, kgf_to_n
from strip_model.simulation import PlantConfig, RuntimeSettings, StripSimulation
from strip_model.stability import k_crit_equal

K_MISMATCH = (150.0, 100.0, 200.0, 50.0, 120.0)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--short', action='store_true',
                    help='two tensions, 1.2 s plateaus, 3 s quiet (as the core test)')
    ap.add_argument('--air-knife-n', type=float, default=0.2, help='air-knife RMS [N]')
    ap.add_argument('--actuator-model', default='ideal', choices=('ideal', 'electromagnet'))
    ap.add_argument('--thickness-scale', type=float, default=1.03)
    ap.add_argument('--reading-scale', type=float, default=1.04)
    ap.add_argument('--reading-offset-n', type=float, default=0.0,
                    help='tension meter offset [N]; fitted with 3 tensions or more')
    ap.add_argument('--hold-offset', action='store_true',
                    help='hold the offset at 0 in the fit (to see what fitting it brings)')
    args = ap.parse_args()
    plan = CommissioningPlan()
    if args.short:
        plan = CommissioningPlan(tensions_n=(kgf_to_n(600.0), kgf_to_n(1300.0)),
                                 dwell_s=1.2, quiet_s=3.0, settle_s=1.0)
    config = PlantConfig(mismatch_negative_stiffness_n_per_m=K_MISMATCH,
                         mismatch_thickness_scale=args.thickness_scale,
                         actuator_model=args.actuator_model)
    settings = RuntimeSettings(sensor_noise_m=3e-6, air_knife_enabled=args.air_knife_n > 0,
                               air_knife_rms_n=max(args.air_knife_n, 0.01),
                               tension_reading_scale=args.reading_scale,
                               tension_reading_offset_n=args.reading_offset_n)
    sim = StripSimulation(config, plan.tensions_n[0], settings)
    start = time.perf_counter()
    record = simulate_commissioning(sim, plan)
    t_sim = time.perf_counter() - start
    start = time.perf_counter()
    estimates = estimate_dc_gain(record, roll_hz=5.0)
    t_est = time.perf_counter() - start
    start = time.perf_counter()
    fit_offset = len(estimates) >= OFFSET_MIN_TENSIONS and not args.hold_offset
    fit = fit_calibration(estimates, StripParameters(), sim.negative_stiffness_n_per_m,
                          fit_offset=fit_offset)
    t_fit = time.perf_counter() - start
    cal = fit.calibration
    rows = []
    for e in estimates:
        true_t = (e.tension_reading_n - args.reading_offset_n) / args.reading_scale
        g_true = sim.true_dc_gain(true_t)
        k_meas, k_sigma = k_crit_with_sigma(e.g_sym, e.covariance)
        check = next(c for c in cal.checks
                     if abs(c['tension_reading_n'] - e.tension_reading_n) < 1.0)
        rows.append({
            'tension_true_kgf': round(true_t / 9.80665, 1),
            'k_crit_true_n_per_m': round(k_crit_equal(g_true), 2),
            'k_crit_measured_n_per_m': round(k_meas, 2),
            'k_crit_sigma_n_per_m': round(k_sigma, 2),
            'k_crit_nominal_n_per_m': check['k_crit_nominal_n_per_m'],
            'k_crit_calibrated_n_per_m': check['k_crit_calibrated_n_per_m'],
            'g_max_error_in_sigma': round(float(np.max(np.abs(e.g_sym - g_true)
                                                       / e.sigma_sym)), 2),
            'g_diag_rel_sigma_max': round(float(np.max(np.diag(e.sigma_sym)
                                                       / np.diag(g_true))), 4),
            'max_displacement_mm': round(1e3 * e.max_displacement_m, 3)})
    sd = np.sqrt(np.diag(fit.covariance))
    truth = list(K_MISMATCH) + [args.reading_scale, args.thickness_scale]
    values = list(cal.negative_stiffness_n_per_m) + [cal.tension_reading_scale,
                                                     cal.thickness_scale]
    if fit_offset:
        truth.append(args.reading_offset_n)
        values.append(cal.tension_reading_offset_n)
    if args.actuator_model == 'electromagnet':
        truth[:5] = [k + sim.negative_stiffness_n_per_m for k in truth[:5]]
    print(json.dumps({
        'plan': 'short' if args.short else 'shipped', 'simulated_s': record.time_s[-1],
        'actuator_model': args.actuator_model, 'air_knife_rms_n': args.air_knife_n,
        'tensions': rows,
        'fit': [{'name': n, 'true': round(t, 4), 'fitted': round(v, 4),
                 'sigma': round(float(s), 4)} for n, t, v, s in
                zip(fit.names, truth, values, sd)],
        'fit_chi2': round(fit.chi2, 3),
        'offset': 'fitted' if fit_offset else 'held at 0 N',
        'wall_s': {'simulate': round(t_sim, 1), 'estimate_g': round(t_est, 2),
                   'fit': round(t_fit, 2)},
        'machine': {'cpus': os.cpu_count(), 'load_1min': round(os.getloadavg()[0], 1),
                    'python': platform.python_version()}}, indent=1))
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
