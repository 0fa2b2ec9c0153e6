#!/usr/bin/env python3
"""Speed of the strip model core, as the gain scheduler uses it online.

Prints JSON: medians (and min/max) over --repeat runs of model build, modal analysis,
Krylov reduction, DC gain and K_crit at a new tension (tension-independent parts
cached), for meshes from 20 x 30 to 80 x 120.  Never fails on speed.

    .venv/bin/python bench/bench_model.py [--repeat 5] [--meshes 20x30 40x60 80x120]
"""

import argparse
import json
import os
import platform
import statistics
import time

from strip_model.fem import build_fe_model
from strip_model.krylov import reduce
from strip_model.modal import modal_analysis
from strip_model.params import StripParameters, kgf_to_n
from strip_model.stability import dc_gain, k_crit_equal


def timed(fn, repeat):
    samples = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        samples.append(time.perf_counter() - start)
    return {'median_ms': 1e3 * statistics.median(samples), 'min_ms': 1e3 * min(samples),
            'max_ms': 1e3 * max(samples), 'runs': repeat}


def bench_mesh(nx, ny, repeat):
    params = StripParameters(mesh_nx=nx, mesh_ny=ny)

    def build():
        build_fe_model.cache_clear()
        return build_fe_model(params)

    out = {'mesh': f'{nx}x{ny}', 'build': timed(build, max(1, repeat // 2))}
    model = build_fe_model(params)
    out['n_dof'] = model.n_dof
    model.factorize(kgf_to_n(600))  # band storage and RCM ordering, cached per model
    tensions = iter(kgf_to_n(600 + 7.3 * i) for i in range(10 ** 6))
    out['new_tension_dc_gain_and_kcrit'] = timed(
        lambda: k_crit_equal(dc_gain(model, next(tensions))), repeat)
    out['modes_20'] = timed(lambda: modal_analysis(model, next(tensions), 20), repeat)
    out['reduce_q16'] = timed(lambda: reduce(model, next(tensions), q=16), repeat)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--repeat', type=int, default=5)
    parser.add_argument('--meshes', nargs='+', default=['20x30', '40x60', '80x120'])
    args = parser.parse_args()
    results = {'machine': {'cpus': os.cpu_count(), 'python': platform.python_version(),
                           'processor': platform.machine(),
                           'load_avg_1min': os.getloadavg()[0]},
               'meshes': []}
    for spec in args.meshes:
        nx, ny = (int(v) for v in spec.split('x'))
        results['meshes'].append(bench_mesh(nx, ny, args.repeat))
    base = results['meshes'][0]
    for row in results['meshes']:
        row['ratio_to_first_mesh'] = {
            k: row[k]['median_ms'] / base[k]['median_ms']
            for k in ('build', 'new_tension_dc_gain_and_kcrit', 'modes_20', 'reduce_q16')}
    print(json.dumps(results, indent=1))


if __name__ == '__main__':
    main()
