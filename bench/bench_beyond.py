"""Beyond the paper, in the core plant (no ROS): the paper's tuning, the broadband tuning
and broadband + roll-tone rejection at 600 and 1300 kgf, against control off, with a
broadband force at the actuators and the roll tone together.

Each phase is its own run of ``StripSimulation`` from rest (the same noise seed in every
run) with five ``ChannelController``s at 1 kHz, stepped in lockstep by this script:
the 1 N eccentricity at 5 Hz (line speed 2 m/s) and the same band-limited force at all
five actuators (white, 0-50 Hz FIR, ``--force-rms`` N).  Measured over the last
``--measure-s`` of each phase, mean square over the five sensors, against control off:
the total, the tone (each phase run twice with the same noise, with and without the
eccentricity: the difference is the tone's response) and the broadband rest, in dB.
The lightly damped first mode makes short windows noisy: 24 s measured of 30 s.  Prints
JSON.  The running line's version (the graph in lockstep with a scenario) is not wired
yet; this is the same control law and plant without the transport.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python bench/bench_beyond.py [--phase-s 10]
"""

import argparse
import json
import math
import os
import time

import numpy as np
import scipy.signal as sig
from strip_model.control import ToneSettings
from strip_model.params import kgf_to_n
from strip_model.simulation import PlantConfig, RuntimeSettings, StripSimulation
from strip_model.tuning import BandSettings, BroadbandTuner, closed_loop_run, tone_path_settings


def run_phase(sim, tension_n, tuning, tones, force, seconds, k_int, tone_on=True):
    sim.update_settings(eccentricity_enabled=tone_on)
    return closed_loop_run(sim, tension_n, tuning, tones, seconds, k_int, force_n=force)


def mean_square(y):
    """Mean square over the sensors about the mean [m^2]."""
    return float(np.mean((y - y.mean(axis=0)) ** 2))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--phase-s', type=float, default=30.0, help='length of a phase [s]')
    parser.add_argument('--measure-s', type=float, default=24.0, help='measured tail [s]')
    parser.add_argument('--force-rms', type=float, default=0.1,
                        help='broadband force RMS at each actuator [N] (default 0.1)')
    parser.add_argument('--k-int', type=float, default=5000.0)
    args = parser.parse_args()
    started = time.perf_counter()
    sim = StripSimulation(PlantConfig(), kgf_to_n(600.0), RuntimeSettings())
    tuner = BroadbandTuner(band=BandSettings(k_int=args.k_int))
    steps = int(round(args.phase_s * 1000))
    rng = np.random.default_rng(7)
    fir = sig.firwin(801, 50.0, fs=1000.0)
    force = sig.lfilter(fir, 1.0, rng.standard_normal(steps + 800))[800:]
    force *= args.force_rms / force.std()
    n_meas = int(round(args.measure_s * 1000))
    phases = []
    for kgf in (600.0, 1300.0):
        t = kgf_to_n(kgf)
        kc = sim.k_crit(t)[0]
        best = tuner.tune(t, kc, 0.8, check_sampled=False)
        paper = tuner.tune(t, kc, 0.8, 'paper', check_sampled=False)
        tones = tone_path_settings(tuner.sampled(t), best, ToneSettings())
        ref = None
        for name, tuning, tone in (('control off', None, None), ('paper', paper, None),
                                   ('broadband', best, None),
                                   ('broadband + tone rejection', best, tones)):
            # the same noise with and without the roll tone: by linearity their difference
            # is the tone's response, the run without it the broadband one
            y = run_phase(sim, t, tuning, tone, force, args.phase_s, args.k_int)
            y_noise = run_phase(sim, t, tuning, tone, force, args.phase_s, args.k_int,
                                   tone_on=False)
            total = mean_square(y[-n_meas:])
            tone_ms = mean_square((y - y_noise)[-n_meas:])
            rest = mean_square(y_noise[-n_meas:])
            ref = ref or (total, tone_ms, rest)
            phases.append({
                'tension_kgf': kgf, 'phase': name, 'rms_um': 1e6 * math.sqrt(total),
                'total_db': 10 * math.log10(total / ref[0]),
                'tone_db': 10 * math.log10(tone_ms / ref[1]),
                'broadband_db': 10 * math.log10(rest / ref[2]),
                'filter_frequency_hz': None if tuning is None else tuning.filter_frequency_hz,
                'k_ppf': None if tuning is None else tuning.k_ppf})
    print(json.dumps({'phases': phases, 'phase_s': args.phase_s, 'measure_s': args.measure_s,
                      'force_rms_n': args.force_rms, 'tone_hz': 5.0, 'k_int': args.k_int,
                      'elapsed_s': time.perf_counter() - started,
                      'load_average_1min': os.getloadavg()[0]}, indent=1))


if __name__ == '__main__':
    main()
