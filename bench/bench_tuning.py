"""Time to compute one broadband PPF tuning, warm [ms] (issue target: < 50 ms), and the
tuning figures the scheduler would apply.

Warm: the FE model and the reduced basis of the coil are built (once per coil, reported
as ``tuner_build_s``); each timed call is a tension not seen before, so it includes the
sampled strip at that tension (modal ZOH, frequency grid) and the optimisation.  The
sampled closed-loop stability check (eigenvalues of ~500 states) is timed apart.  One
BLAS thread (as test.sh).  Prints JSON; never fails on speed.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python bench/bench_tuning.py [--calls 20] [--tone-sweep]

``--tone-sweep`` adds the sampled closed-loop spectral radius with the roll-tone rejectors
(path tables of each tuning) at 400-1500 kgf, both tunings, half and full gain, tones
2-7.5 Hz (about 2 minutes): the largest radius must stay below 1.
"""

import argparse
import json
import os
import platform
import statistics
import time

from strip_model.fem import build_fe_model
from strip_model.params import kgf_to_n
from strip_model.stability import dc_gain, k_crit_equal
from strip_model.control import ToneSettings
from strip_model.tuning import (BandSettings, BroadbandTuner, tone_path_settings,
                                tone_stability)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--calls', type=int, default=20, help='timed tunings (default 20)')
    parser.add_argument('--k-int', type=float, default=5000.0,
                        help="flatness integral gain beside the PPF (default the line's)")
    parser.add_argument('--tone-sweep', action='store_true',
                        help='also check the sampled loop with tone rejection, 400-1500 kgf')
    args = parser.parse_args()
    started = time.perf_counter()
    tuner = BroadbandTuner(band=BandSettings(k_int=args.k_int))
    build_s = time.perf_counter() - started
    fe = build_fe_model(tuner.params)
    tensions = [kgf_to_n(600.0 + 700.0 * i / max(args.calls - 1, 1)) + 0.37
                for i in range(args.calls)]
    kcs = {t: k_crit_equal(dc_gain(fe, t)) for t in tensions}
    tuner.tune(kgf_to_n(700.0), kcs[tensions[0]], 0.8, check_sampled=False)  # warm up
    times, checks, evaluations = [], [], []
    for t in tensions:
        t0 = time.perf_counter()
        r = tuner.tune(t, kcs[t], 0.8, check_sampled=False)
        times.append(time.perf_counter() - t0)
        evaluations.append(r.evaluations)
    for t in tensions[:3]:
        t0 = time.perf_counter()
        tuner.sampled(t).spectral_radius(r.filter_frequency_hz, r.filter_damping, r.k_ppf)
        checks.append(time.perf_counter() - t0)
    figures = {}
    for kgf in (600.0, 1300.0):
        t = kgf_to_n(kgf)
        kc = k_crit_equal(dc_gain(fe, t))
        best, paper = tuner.tune(t, kc, 0.8), tuner.tune(t, kc, 0.8, 'paper')
        figures[f'{kgf:.0f}_kgf'] = {
            'filter_frequency_hz': best.filter_frequency_hz,
            'filter_damping': best.filter_damping, 'k_ratio': best.k_ratio,
            'predicted_broadband_db': best.predicted_broadband_db,
            'paper_broadband_db': paper.predicted_broadband_db,
            'sampled_spectral_radius': best.sampled_spectral_radius}
    sweep = None
    if args.tone_sweep:
        cases = []
        for kgf in (400.0, 600.0, 800.0, 1000.0, 1300.0, 1500.0):
            t = kgf_to_n(kgf)
            cases += tone_stability(tuner, t, k_crit_equal(dc_gain(fe, t)), 0.8,
                                    tone_path_settings, tone_hz=(2.0, 3.0, 5.0, 6.0, 7.5))
        worst = max(cases, key=lambda c: c['spectral_radius'])
        sweep = {'cases': len(cases), 'max_spectral_radius': worst['spectral_radius'],
                 'worst_case': worst, 'rate_per_s': ToneSettings().rate_per_s}
    print(json.dumps({
        'tune_warm_ms_median': 1e3 * statistics.median(times),
        'tune_warm_ms_min': 1e3 * min(times), 'tune_warm_ms_max': 1e3 * max(times),
        'evaluations_median': statistics.median(evaluations),
        'sampled_stability_check_ms_median': 1e3 * statistics.median(checks),
        'tuner_build_s': build_s, 'k_int': args.k_int, 'figures': figures,
        'tone_sweep': sweep,
        'calls': args.calls, 'load_average_1min': os.getloadavg()[0],
        'cpus': os.cpu_count(), 'python': platform.python_version(),
    }, indent=1))


if __name__ == '__main__':
    main()
