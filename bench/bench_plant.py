"""Per-sample cost of the plant simulator's step [us], median of runs (no ROS).

StripSimulation.step() at 600 kgf with the node's defaults (1 kHz samples, 2 exact ZOH
substeps, eccentricity on, sensor noise), five force commands set every sample as the
node does; then the same with a tension change every sample (a ramp at 100 Hz changes
it every 10th), and one tension change of the plant alone.  This is the plant's share of
one closed loop; the rest of a lockstep step is DDS (bench_roundtrip.py).  Prints JSON;
never fails on speed.

    .venv/bin/python bench/bench_plant.py [--steps 5000] [--runs 5]
"""

import argparse
import json
import os
import platform
import statistics
import time

from strip_model.params import kgf_to_n
from strip_model.simulation import PlantConfig, RuntimeSettings, StripSimulation


def bench_step(sim: StripSimulation, steps: int, retension: bool) -> float:
    forces = [0.1, -0.1, 0.05, -0.1, 0.1]
    t600 = kgf_to_n(600.0)
    start = time.perf_counter()
    for k in range(steps):
        sim.set_command([1, 2, 3, 4, 5], forces, sim.time_s)
        if retension:
            sim.set_tension(t600 * (1.0 + 0.1 * ((k % 200) / 200.0)))
        sim.step()
    return (time.perf_counter() - start) / steps * 1e6


def bench_set_tension(sim: StripSimulation, runs: int) -> float:
    """Median cost [ms] of one tension change of the plant (grid matrices precomputed)."""
    t600 = kgf_to_n(600.0)
    times = []
    for k in range(max(runs, 5) * 20):
        tension = t600 * (1.0 + 0.05 * (k % 2) + 1e-4 * k)
        start = time.perf_counter()
        sim.plant.set_tension(tension)
        times.append(time.perf_counter() - start)
    sim.plant.set_tension(t600)
    return statistics.median(times) * 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--steps', type=int, default=5000)
    parser.add_argument('--runs', type=int, default=5)
    args = parser.parse_args()
    sim = StripSimulation(PlantConfig(), kgf_to_n(600.0), RuntimeSettings())
    sim.plant.precompute()
    plain = [bench_step(sim, args.steps, False) for _ in range(args.runs)]
    moving = [bench_step(sim, args.steps, True) for _ in range(args.runs)]
    set_tension_ms = bench_set_tension(sim, args.runs)
    print(json.dumps({
        'benchmark': 'StripSimulation.step per 1 ms sample (2 substeps, reduced order '
                     f'{sim.reduced.order})',
        'step_us_median': round(statistics.median(plain), 1),
        'step_us_runs': [round(v, 1) for v in plain],
        'step_with_new_tension_us_median': round(statistics.median(moving), 1),
        'step_with_new_tension_us_runs': [round(v, 1) for v in moving],
        'set_tension_ms_median': round(set_tension_ms, 3),
        'steps_per_run': args.steps,
        'machine': {'cpu_count': os.cpu_count(), 'python': platform.python_version(),
                    'platform': platform.platform(), 'load_avg_1min': os.getloadavg()[0]},
    }, indent=2))


if __name__ == '__main__':
    main()
