#!/usr/bin/env python3
"""How late may the instability guard's cut land?  The electromagnet line of
tests/graph/test_schedule_graph.py in `strip_model.line_simulation` (no DDS).

    .venv/bin/python bench/bench_guard_latency.py [--margins 0.9 0.95]
        [--latencies-s 0 0.05 0.1 0.2 0.4] [--phases-s 0 0.07 0.13] [--excursion-mm 4]

The plant has the electromagnet pair with a 0.53 A bias (true limit 2126 N/m at 600 kgf),
the scheduler the ideal model (2500 N/m); at 5 s (+ a phase, which moves the guard's
windows against the divergence) the margin goes from 0.8 to the one given, above the
true limit.  A latency L is emulated by giving the guard every sample L late (a cut
that lands L after the trip).  Per case: how the guard tripped, |w| at the trip, the
largest |w| and whether the strip touched a magnet.  Prints JSON lines.
"""

import argparse
import itertools
import json
import os

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')


def _delayed_guard(latency_s: float):
    """GuardedSchedule.observe_block seeing every sample ``latency_s`` late."""
    import numpy as np

    from strip_model import schedule_supervision as ss
    original = ss.GuardedSchedule.observe_block

    def observe_block(self, w, t):
        held = self.__dict__.setdefault('_held', [])
        held.append((np.asarray(w, dtype=float), np.asarray(t, dtype=float)))
        w_all = np.concatenate([h[0] for h in held])
        t_all = np.concatenate([h[1] for h in held])
        due = t_all <= t_all[-1] - latency_s
        held[:] = [(w_all[~due], t_all[~due])]
        return original(self, w_all[due], t_all[due]) if due.any() else None
    return original, observe_block


def run_case(margin: float, latency_s: float, phase_s: float, excursion_m: float) -> dict:
    import numpy as np

    from strip_model import schedule_supervision as ss
    from strip_model.line_simulation import LineSimulation, RecordingSink
    from strip_model.scenario import parse_scenario
    scenario = parse_scenario({
        'name': 'guard latency', 'duration_s': 14.0, 'initial_tension_kgf': 600,
        'events': [{'at_s': 5.0 + phase_s, 'set': {'scheduler': {'margin': margin}}}]})
    values = {
        'strip_sim': {'actuator_model': 'electromagnet', 'bias_current_a': 0.53},
        'strip_ppf_controller': {'k_int': 0.0},
        'gain_scheduler': {'rise_hold_s': 0.0, 'rise_rate_n_per_m_s': 1e6,
                           'rise_deadband_n': 0.0, 'actuator_model': 'ideal',
                           'magnet_negative_stiffness_n_per_m': 0.0,
                           'guard_excursion_limit_m': excursion_m, 'tuning': 'paper',
                           'tension_check.enabled': False}}
    original, delayed = _delayed_guard(latency_s)
    ss.GuardedSchedule.observe_block = delayed
    try:
        sim = LineSimulation(values, scenario)
        sink = RecordingSink()
        sim.run(sink)
    finally:
        ss.GuardedSchedule.observe_block = original
    z = np.abs(np.concatenate([b[2] for b in sink.blocks])).max(axis=1)
    t = np.arange(len(z)) * sim.dt
    trip = sim.scheduler.guarded.guard.trip
    contact = sink.statuses[-1][3].get('contact', 'none') if sink.statuses else 'unknown'
    out = {'margin': margin, 'latency_s': latency_s, 'phase_s': phase_s,
           'trip': None, 'w_at_trip_mm': None, 'largest_w_mm': round(float(z.max()) * 1e3, 2),
           'contact': contact}
    if trip is not None:
        out['trip'] = 'excursion' if 'excursion' in trip.reason else 'growth'
        out['trip_after_s'] = round(trip.time_s - 5.0 - phase_s, 3)
        out['w_at_trip_mm'] = round(float(z[t >= trip.time_s - 1e-9][0]) * 1e3, 2)
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--margins', type=float, nargs='+', default=[0.9, 0.95])
    ap.add_argument('--latencies-s', type=float, nargs='+', default=[0.0, 0.05, 0.1, 0.2, 0.4])
    ap.add_argument('--phases-s', type=float, nargs='+', default=[0.0, 0.07, 0.13])
    ap.add_argument('--excursion-mm', type=float, default=4.0)
    args = ap.parse_args()
    for margin, latency, phase in itertools.product(args.margins, args.latencies_s,
                                                    args.phases_s):
        print(json.dumps(run_case(margin, latency, phase, args.excursion_mm * 1e-3)),
              flush=True)
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
