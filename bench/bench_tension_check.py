"""Tension cross-check: the estimator's spread and bias against the model, and its cost.

Closed loop on the simulated plant (StripSimulation, the line's defaults: 1 kHz, 5 Hz PPF
filter, K_int 5000 N/(m s), 1 N eccentricity at 5 Hz, air knife 0.5 N RMS 1-30 Hz, 2 um
sensor noise) at 600, 800 and 1300 kgf with the scheduler's gains, ``--seconds`` each.
Every second the estimator fits the last ``window_s`` (strip_model.tension_check
defaults) and the spread (1 sigma) and the bias of the estimate against the model's
prediction for the true tension are reported, relative to the predicted frequency, with
the frequency's sensitivity to tension (d ln f / d ln T at the present gain) and the
tension error the default tolerance lets through.  Then the cost: feeding one second of
gap samples in blocks of 100 (what the scheduler node does per 0.1 s), one verdict that
agrees, one that disagrees (with the model's inverse), and the largest prominence
without the air knife (the resonance must then count as not visible).  Prints JSON;
never fails on speed.

    .venv/bin/python bench/bench_tension_check.py [--seconds 60] [--seeds 1]
"""

import argparse
import json
import math
import os
import platform
import statistics
import time

import numpy as np
from strip_model.control import ChannelController, ChannelSettings
from strip_model.fem import build_fe_model
from strip_model.params import kgf_to_n
from strip_model.simulation import PlantConfig, StripSimulation
from strip_model.stability import k_crit
from strip_model.tension_check import (
    ControlSettings,
    ResonanceEstimator,
    ResonancePredictor,
    TensionCheck,
    TensionCheckSettings,
)

K_INT = 5000.0


def closed_loop(sim, tension_n, k_ppf, seconds, air=True):
    sim.reset()
    sim.set_tension(tension_n)
    sim.update_settings(air_knife_enabled=air)
    chans = [ChannelController(ChannelSettings(k_ppf=k_ppf, k_int=K_INT)) for _ in range(5)]
    w = np.zeros((int(seconds * 1000), 5))
    s = sim.current_sample()
    for k in range(w.shape[0]):
        w[k] = 0.015 - s.gaps_m
        sim.set_command(range(1, 6), [c.step(x, 1e-3) for c, x in zip(chans, w[k])])
        s = sim.step()
    return w[1000:]


def estimates(w, settings, k_ppf):
    est = ResonanceEstimator(window_s=settings.window_s, segment_s=settings.segment_s,
                             band_hz=settings.band_hz, max_span_s=settings.window_s + 1)
    out = []
    for i in range(0, w.shape[0], 100):
        est.add(w[i:i + 100], (i + 100) * 1e-3, k_ppf)
        if (i + 100) % 1000 == 0:
            e = est.estimate()
            if e is not None:
                out.append(e)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--seconds', type=float, default=60.0)
    ap.add_argument('--seeds', type=int, default=1)
    args = ap.parse_args()
    settings = TensionCheckSettings()
    model = build_fe_model()
    start = time.perf_counter()
    predictor = ResonancePredictor(model)
    build_s = time.perf_counter() - start
    cases = []
    for kgf in (600.0, 800.0, 1300.0):
        t = kgf_to_n(kgf)
        k_ppf = 0.8 * k_crit(model, t)
        ctrl = ControlSettings(k_ppf, 5.0, 0.7, K_INT)
        predicted = predictor.fit_hz(t, ctrl)
        slope = math.log(predictor.fit_hz(1.1 * t, ctrl) / predictor.fit_hz(t / 1.1, ctrl)) \
            / math.log(1.21)
        freqs, prominences = [], []
        for seed in range(1, args.seeds + 1):
            sim = StripSimulation(PlantConfig(seed=seed))
            for e in estimates(closed_loop(sim, t, k_ppf, args.seconds), settings, k_ppf):
                freqs.append(e.frequency_hz)
                prominences.append(e.prominence)
        f = np.array(freqs)
        spread = float(f.std() / predicted)
        bias = float(f.mean() / predicted - 1)
        admitted = (1 + settings.tolerance) ** (1 / slope) - 1
        cases.append({
            'tension_kgf': kgf, 'k_ppf_n_per_m': round(k_ppf, 1),
            'predicted_hz': round(predicted, 3), 'estimate_mean_hz': round(float(f.mean()), 3),
            'estimate_spread_rel': round(spread, 4), 'bias_rel': round(bias, 4),
            'three_sigma_plus_bias_rel': round(3 * spread + abs(bias), 4),
            'estimates': int(f.size), 'p1_hz': round(float(np.percentile(f, 1)), 3),
            'p99_hz': round(float(np.percentile(f, 99)), 3),
            'prominence_min': round(min(prominences), 1),
            'below_min_prominence': int(sum(p < settings.min_prominence for p in prominences)),
            'dlnf_dlnT': round(slope, 3),
            'tension_error_admitted_by_tolerance_rel': round(admitted, 3),
        })
    # cost, at 600 kgf
    t600 = kgf_to_n(600.0)
    k600 = 0.8 * k_crit(model, t600)
    ctrl = ControlSettings(k600, 5.0, 0.7, K_INT)
    sim = StripSimulation(PlantConfig(seed=7))
    w = closed_loop(sim, t600, k600, settings.window_s + 2.0)
    quiet = closed_loop(sim, t600, k600, settings.window_s + 2.0, air=False)
    check = TensionCheck(predictor, settings, tension_range_n=(kgf_to_n(400), kgf_to_n(1500)))
    check.note_reading(t600, 0.0)
    feed = []
    for _ in range(3):
        begin = time.perf_counter()
        for i in range(0, 1000, 100):
            check.add_gaps(w[i:i + 100], (i + 100) * 1e-3, k600)
        feed.append((time.perf_counter() - begin) * 1e3)
    for i in range(1000, w.shape[0], 100):
        check.add_gaps(w[i:i + 100], (i + 100) * 1e-3, k600)
    end = w.shape[0] * 1e-3
    agree, disagree = [], []
    for r in range(3):
        begin = time.perf_counter()
        v = check.evaluate(t600, ctrl, t600, end + r)
        agree.append((time.perf_counter() - begin) * 1e3)
        assert v.state == 'agree', v.message
        predictor._cache.clear()
        begin = time.perf_counter()
        v = check.evaluate(kgf_to_n(1300), ctrl, t600, end + r + 0.5)
        disagree.append((time.perf_counter() - begin) * 1e3)
        assert v.state == 'disagree', v.message
    quiet_prom = [e.prominence for e in estimates(quiet, settings, k600)]
    print(json.dumps({
        'bench': 'tension_check', 'host': platform.node(), 'cpus': os.cpu_count(),
        'load_1min': os.getloadavg()[0], 'seconds_per_case': args.seconds,
        'seeds': args.seeds, 'window_s': settings.window_s, 'tolerance': settings.tolerance,
        'min_prominence': settings.min_prominence, 'predictor_build_s': round(build_s, 2),
        'cases': cases,
        'feed_one_second_of_gaps_ms_median': round(statistics.median(feed), 3),
        'verdict_agree_ms_median': round(statistics.median(agree), 1),
        'verdict_disagree_uncached_ms_median': round(statistics.median(disagree), 1),
        'prominence_max_without_air_knife': round(max(quiet_prom), 2) if quiet_prom else None,
    }, indent=1))


if __name__ == '__main__':
    main()
