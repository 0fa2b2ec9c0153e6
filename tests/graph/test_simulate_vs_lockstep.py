"""strip-line simulate against a lockstep line on the same short scenario: the phase
tables of `strip-bag analyze` agree (the processes over DDS against one process)."""

import subprocess
import sys
from pathlib import Path

import yaml

BIN = Path(sys.prefix) / 'bin'
SCENARIO = {
    'name': 'compare', 'duration_s': 8.0, 'initial_tension_kgf': 600,
    'events': [{'at_s': 0.0, 'log': '600 kgf, control on'},
               {'at_s': 4.0, 'set': {'plant': {'eccentricity.amplitude_n': 2.0}},
                'log': 'eccentricity 2 N'}]}
TOLERANCE = 0.01
"""Largest relative difference of a phase's vibration RMS.  Lockstep's own runs differ by
0.3 % in steady windows.  A change of state is compared after it settled: the lockstep
line's parameter changes land some ms to some tenths of a second late (the scenario node
sets them through parameter services while the plant goes on), so a transient such as a
crossbow being flattened is shifted in time against the simulator's, which applies the
change on its sample (docs/line.md)."""


def test_simulated_phases_agree_with_a_lockstep_line(ros_env, tmp_path):
    scenario = tmp_path / 'compare.yaml'
    scenario.write_text(yaml.safe_dump(SCENARIO))
    config = tmp_path / 'line.yaml'
    config.write_text(yaml.safe_dump({'line': {'log_dir': str(tmp_path / 'log'),
                                               'opcua': False, 'foxglove': False,
                                               'status': False},
                                      # the tension cross-check off: the lockstep
                                      # line's verdicts come at a wall-clock pace, the
                                      # simulator's at once, so the rise from the lowest
                                      # tension's gain would come at other times
                                      'parameters': {'gain_scheduler': {
                                          'tuning': 'paper',
                                          'tension_check.enabled': False}}}))
    lockstep_bags = tmp_path / 'lockstep'
    run = subprocess.run([str(BIN / 'strip-line'), 'run', '--lockstep', '--quiet', '--config',
                          str(config), '--scenario', str(scenario), '--bag-dir',
                          str(lockstep_bags)], env=ros_env, capture_output=True, text=True,
                         timeout=900)
    assert run.returncode == 0, run.stdout + run.stderr
    lockstep_bag = next(p for p in lockstep_bags.iterdir() if p.is_dir())
    sim_bag = tmp_path / 'simulated'
    sim = subprocess.run([str(BIN / 'strip-line'), 'simulate', '--config', str(config),
                          '--scenario', str(scenario), '--out', str(sim_bag)],
                         capture_output=True, text=True, timeout=900)
    assert sim.returncode == 0, sim.stdout + sim.stderr
    from strip_bag.analysis.phases import align_scenario, detect_phases, scenario_events
    from strip_bag.analysis.signals import build_analysis
    from strip_bag.bagreader import open_bag
    from strip_bag.series import load_recording

    def phases(bag):
        rec = load_recording(open_bag(bag))
        a = build_analysis(rec, 0.5)
        a.scenario_events = align_scenario(
            scenario_events(rec.attachments['scenario.yaml'].decode()), a)
        return detect_phases(a, 0.5)

    ours, theirs = phases(sim_bag), phases(lockstep_bag)
    assert [p.name.split(' (')[0] for p in ours] == [p.name.split(' (')[0] for p in theirs]
    table = [(a.name, (a.start_s, a.end_s), (b.start_s, b.end_s), float(a.rms_m.max()),
              float(b.rms_m.max()), a.k_ppf, b.k_ppf) for a, b in zip(ours, theirs)]
    print(table)
    long = [(a, b) for a, b in zip(ours, theirs) if b.duration_s >= 2.0]
    # the settled stretch at 600 kgf (one or two steps of the ramp), the stronger roll
    assert 2 <= len(long) <= 3, table
    # a loaded lockstep line may still be ramping the gain in the first stretch (its
    # scheduler's timer and parameter calls run on the wall clock), so it holds a step of
    # the ramp longer: phases are compared where the gains and the stretches agree (in CI
    # the lockstep line held K = 1373 N/m for over 2 s against the simulator's 1.1 s, and
    # the longer window's RMS was 2.7 % lower), and the last one (settled) always
    def same_window(a, b, last):
        # the last phase runs to the end of each recording (a lockstep line records on
        # for a moment after the scenario's end): only its start is compared
        tol = 0.05 * b.duration_s
        return abs(a.start_s - b.start_s) <= tol and (last or abs(a.end_s - b.end_s) <= tol)

    same_gain = [(a, b) for a, b in long if abs(a.k_ppf - b.k_ppf) <= 0.01 * b.k_ppf
                 and same_window(a, b, (a, b) == long[-1])]
    assert long[-1] in same_gain, table
    for a, b in same_gain:
        assert a.control and b.control
        ra, rb = float(a.rms_m.max()), float(b.rms_m.max())
        assert abs(ra - rb) <= TOLERANCE * rb, (a.name, ra, rb)
        assert abs(a.flatness_m - b.flatness_m) <= 0.05 * b.flatness_m + 0.2e-6, \
            (a.name, a.flatness_m, b.flatness_m)
