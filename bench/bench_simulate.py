#!/usr/bin/env python3
"""In-process line speed (`strip-line simulate`): the stepping loop against real time.

    .venv/bin/python bench/bench_simulate.py [--scenario FILE] [--config FILE] [--runs 3]
        [--python-s 2]

Per run of the scenario (default: the packaged 60 s demo) with the compiled engine and no
recording: the model build (FE model, Krylov reduction, modal plant, scheduler start)
and the stepping loop timed apart, and inside the loop the share of the scheduler's
K_crit computations (the node's worker thread does them off the control path); then one
run writing the recording (its cost apart).  For the choices behind the loop, from one
run each: the per-sample cost of the dense plant step and the modal plant step (numpy,
2 substeps), of a modal tension change, of the Python engine (the core classes sample by
sample, over the first --python-s seconds) and of the compiled engine.  Medians over the
runs, the machine's load and steal share; prints JSON, never fails on speed.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))


def steal_busy() -> list[int]:
    return [int(v) for v in Path('/proc/stat').read_text().split('\n', 1)[0].split()[1:9]]


def plant_costs(line) -> dict:
    """us per sample of the dense and the modal plant step, ms per modal tension change."""
    from strip_model.plant import DiscreteStripPlant, ModalStripPlant
    sim = line.sim
    c = sim.config
    band = (c.tension_min_n, c.tension_max_n)
    t = sim.tension_n
    u = np.random.default_rng(0).standard_normal((2000, sim.plant.n_inputs)) * 0.1
    out = {}
    for name, cls in (('dense', DiscreteStripPlant), ('modal', ModalStripPlant)):
        plant = cls(sim.reduced, t, c.internal_step_s, band)
        start = time.perf_counter()
        for row in u:
            plant.step(row)
        out[f'{name}_plant_step_us_per_sample'] = round(
            (time.perf_counter() - start) / len(u) * c.substeps * 1e6, 1)
        if name == 'modal':
            times = []
            for k in range(20):
                before = time.perf_counter()
                plant.set_tension(t * (1.0 + 0.002 * (k + 1)))
                times.append(time.perf_counter() - before)
            out['modal_tension_change_ms'] = round(statistics.median(times) * 1e3, 2)
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--scenario', default='', help='scenario YAML (default: packaged demo)')
    ap.add_argument('--config', default='', help='line configuration YAML (default: none)')
    ap.add_argument('--runs', type=int, default=3)
    ap.add_argument('--python-s', type=float, default=2.0,
                    help='simulated seconds for the Python engine figure')
    args = ap.parse_args()
    os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
    from strip_line.simulate import simulate
    from strip_model.line_simulation import LineSimulation, NullSink
    from strip_model.scenario import load_scenario

    from strip_line.config import default_scenario_path, load_config, node_specs
    path = Path(args.scenario) if args.scenario else default_scenario_path()
    load0, stat0 = os.getloadavg(), steal_busy()
    quiet = {'echo': lambda _t: None}
    config = args.config or None  # the line's defaults (broadband tuning) unless given
    with tempfile.TemporaryDirectory() as tmp:
        first = simulate(config, path, None, record=False, **quiet)  # compiles (cached)
        runs = [simulate(config, path, None, record=False, **quiet) for _ in range(args.runs)]
        recorded = simulate(config, path, Path(tmp) / 'bag', record=True, **quiet)
    # the choices, in one process
    scenario = load_scenario(path)
    cfg = load_config(args.config or None)
    values = {s.kind: s.parameters for s in node_specs(cfg, 'lockstep', str(path))}
    short = dataclasses.replace(scenario, duration_s=min(args.python_s, scenario.duration_s))
    engines = {}
    reduced = None
    for engine in ('python', 'compiled'):
        line = LineSimulation(values, short, engine=engine, reduced=reduced)
        reduced = line.sim.reduced
        t = line.run(NullSink())
        engines[engine] = round((t.stepping_s - t.k_crit_s) / t.samples * 1e6, 1)
    costs = plant_costs(line)
    stat = [b - a for a, b in zip(stat0, steal_busy())]

    def med(key):
        return statistics.median(r[key] for r in runs)
    print(json.dumps({
        'benchmark': f'strip-line simulate, scenario {scenario.name!r} '
                     f'({scenario.duration_s:g} s), compiled engine',
        'runs': args.runs,
        'build_s': med('build_s'),
        'first_run_build_s_with_compile': first['build_s'],
        'stepping_s': med('stepping_s'),
        'stepping_x_real_time': med('stepping_x_real_time'),
        'k_crit_s_in_loop': med('k_crit_s'),
        'whole_run_x_real_time_without_recording': med('whole_run_x_real_time'),
        'recording_s': recorded['recording_s'],
        'whole_run_x_real_time_with_recording': recorded['whole_run_x_real_time'],
        'per_sample_us': {'python_engine': engines['python'],
                          'compiled_engine': engines['compiled'], **costs},
        'python_engine_seconds_simulated': short.duration_s,
        'load_avg': [load0, os.getloadavg()],
        'machine_busy_pct': round(100 * sum(stat[:3] + stat[5:7]) / max(1, sum(stat)), 1),
        'machine_steal_pct': round(100 * stat[7] / max(1, sum(stat)), 1),
        'each_run': runs,
    }, indent=1))
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
