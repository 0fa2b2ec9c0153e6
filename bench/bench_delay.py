#!/usr/bin/env python3
"""The one-sample computation delay in the sampled closed loop of the plant's model.

    .venv/bin/python bench/bench_delay.py [--tension-kgf 600 1300] [--freqs-hz 5 7 10 20]

For the simulator's reduced model (the merged 400-1500 kgf basis, order 768) at each
tension: the equal-gain stability limit of the sampled loop (spectral radius 1) with 0
and 1 sample of delay (the PPF filter of the line, 5 Hz / 0.7, no integral), and the
closed-loop amplitude ratios (closed / open loop, largest sensor) for the eccentricity
force at 0.8 K_crit with K_int = 5000 N/(m s) (strip_model/delay.py).  Prints JSON.
Takes some minutes (eigenvalues of a 790-state loop per bisection step).
"""

import argparse
import json
import os

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--tension-kgf', type=float, nargs='+', default=[600.0, 1300.0])
    ap.add_argument('--freqs-hz', type=float, nargs='+', default=[5.0, 7.0, 10.0, 20.0])
    args = ap.parse_args()
    from strip_model.delay import delay_comparison
    from strip_model.params import kgf_to_n
    from strip_model.simulation import PlantConfig, StripSimulation
    sim = StripSimulation(PlantConfig())
    out = [delay_comparison(sim.reduced, kgf_to_n(t), sim.config.sample_period_s,
                            freqs_hz=args.freqs_hz) for t in args.tension_kgf]
    print(json.dumps(out, indent=1))
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
