"""Running strip-line as a subprocess in graph tests: config and scenario files, a probe
beside it, the phase table of its bag (strip-bag analyze), cleanup on failure."""

import csv
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import yaml

BIN = Path(sys.prefix) / 'bin'
STRIP_LINE = str(BIN / 'strip-line')
STRIP_BAG = str(BIN / 'strip-bag')

# 18 s of line: three tension levels, each long enough for a settled window (the last
# one longer: test_supervision_graph fills the disk in it)
STEADY_LINE = {'scheduler': False, 'status': False}  # a fixed gain: each tension level is
# latch_faults off: a DDS deadline missed on a loaded machine must not hold a channel at
# zero force until an operator resets it (the default on a line), which a phase
# comparison would see
STEADY_PARAMETERS = {'strip_ppf_controller': {'k_ppf': 2000.0, 'latch_faults': False}}
SHORT_SCENARIO = {'name': 'deploy', 'duration_s': 18.0, 'initial_tension_kgf': 600,
                  'events': [{'at_s': 5.0, 'tension_kgf': 800},
                             {'at_s': 10.0, 'tension_kgf': 1300}]}


def priority_prefix() -> tuple:
    """('nice', '-n', '-10') where permitted, as conftest.Graph does: the controllers
    judge their input timeouts on the wall clock, so a lockstep line starved by other
    work on a shared machine resets their filters, which the physics comparisons must not
    see."""
    ok = subprocess.run(['nice', '-n', '-10', 'true'], capture_output=True).returncode == 0
    return ('nice', '-n', '-10') if ok else ()


def write_files(tmp: Path, line: dict, parameters=None, scenario=None):
    """(config, scenario) paths; logs and bags under tmp.  The OPC UA and Foxglove
    servers are off unless `line` turns them on: they are not what these tests look at,
    and their fixed TCP ports would collide with other lines on the machine."""
    tmp.mkdir(parents=True, exist_ok=True)
    cfg = {'line': dict({'log_dir': str(tmp / 'log'), 'bag_dir': str(tmp / 'bags'),
                         'status_period_s': 5.0, 'opcua': False, 'foxglove': False}, **line),
           'parameters': dict({'strip_sim': {'status_period_s': 0.25}}, **(parameters or {}))}
    config = tmp / 'line.yaml'
    config.write_text(yaml.safe_dump(cfg))
    path = tmp / 'scenario.yaml'
    path.write_text(yaml.safe_dump(scenario or SHORT_SCENARIO))
    return config, path


def start_line(config, scenario, env, *extra, prefix=(), nice=False):
    prefix = tuple(prefix) + (priority_prefix() if nice else ())
    return subprocess.Popen([*prefix, STRIP_LINE, 'run', '--config', str(config),
                             '--scenario', str(scenario), *extra], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)


def finish(proc, timeout_s=600.0):
    """Waits for the line; (returncode, output).  Interrupts and kills on a timeout (an
    18 s lockstep line took 4 min at load 20 on the 2 shared cores)."""
    try:
        out, _ = proc.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        stop(proc)
        out, _ = proc.communicate()
        raise AssertionError(f'the line did not finish within {timeout_s:g} s:\n{out}')
    return proc.returncode, out


def stop(proc, sig=signal.SIGINT):
    if proc.poll() is None:
        try:
            os.killpg(proc.pid, sig)
            proc.wait(timeout=30.0)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
        except ProcessLookupError:
            pass


def pids(tmp: Path) -> dict:
    return yaml.safe_load(next((tmp / 'log').glob('*/pids.yaml')).read_text())


def the_bag(tmp: Path) -> Path:
    bags = [b for b in (tmp / 'bags').iterdir() if b.is_dir()]
    assert len(bags) == 1, bags
    return bags[0]


class PhaseTable(list):
    """The rows of phases.csv (dicts, numbers as floats), with the sliding windows of
    timeseries.csv: ``window_end_s`` [s] and ``window_rms_m`` (windows x 5) [m]."""
    window_end_s = None
    window_rms_m = None


def phase_table(bag: Path, out: Path) -> PhaseTable:
    """phases.csv and the windows of `strip-bag analyze` (PhaseTable)."""
    run = subprocess.run([STRIP_BAG, 'analyze', str(bag), '--out', str(out), '--no-progress'],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout + run.stderr
    with open(out / 'phases.csv') as f:
        rows = PhaseTable(csv.DictReader(f))
    for r in rows:
        for k, v in r.items():
            try:
                r[k] = float(v)
            except ValueError:
                pass
    with open(out / 'timeseries.csv') as f:
        series = list(csv.DictReader(f))
    rows.window_end_s = np.array([float(r['time_s']) for r in series])
    rows.window_rms_m = np.array([[float(r[f'vibration_rms_{i}_m']) for i in range(1, 6)]
                                  for r in series]).reshape(-1, 5)
    return rows


def max_rms(row) -> float:
    return max(row[f'rms_{i}_m'] for i in range(1, 6))


def by_tension(table: list[dict], until_s: float) -> dict:
    """{tension [kgf]: the longest controlled phase at it} of the phases that start before
    `until_s` (the scenario's end: a plant on another host runs on after it).  A phase
    split in two by a transient in the data still compares with the one of another run."""
    out = {}
    for row in table:
        if row['start_s'] >= until_s or not row['control']:
            continue
        key = round(row['tension_n'] / 9.80665)
        if key not in out or row['end_s'] - row['start_s'] > out[key]['end_s'] - out[key][
                'start_s']:
            out[key] = row
    return out


def compare_phases(table, reference, rel, label):
    """Asserts every tension level's vibration RMS within `rel` of the reference run."""
    until = SHORT_SCENARIO['duration_s']
    got, ref = by_tension(table, until), by_tension(reference, until)
    assert sorted(got) == sorted(ref) == [600, 800, 1300], (table, reference)
    for kgf in sorted(ref):
        g, r = max_rms(got[kgf]), max_rms(ref[kgf])
        print(f'{label}, {kgf} kgf: RMS {g * 1e6:.2f} um over {got[kgf]["start_s"]:.2f}-'
              f'{got[kgf]["end_s"]:.2f} s (reference {r * 1e6:.2f} um over '
              f'{ref[kgf]["start_s"]:.2f}-{ref[kgf]["end_s"]:.2f} s, {100 * (g - r) / r:+.1f} %)')
    for kgf in sorted(ref):
        g, r = max_rms(got[kgf]), max_rms(ref[kgf])
        assert abs(g - r) <= rel * r, (kgf, g, r)


SETTLE_S = 1.0
"""The start of a phase that the comparisons leave out (strip-bag analyze's rule)."""
BIN_S = 0.05
"""Windows of two runs in the same bin of this width are the same stretch of time (the
analysis evaluates a window every 0.05 s)."""


def compare_recorded(table: PhaseTable, reference: PhaseTable, rel, label,
                     min_common_s=0.5, min_levels=2):
    """Asserts, for each tension level of the reference, the vibration RMS over the
    windows that both runs recorded (its settled part; lockstep: the same simulated
    time) within `rel` of the reference's, for a run with gaps in its recording (a
    restarted recorder).  A level with less than `min_common_s` recorded in both is not
    compared; at least `min_levels` levels are.  {kgf: (seconds compared, relative
    difference)}."""
    until = SHORT_SCENARIO['duration_s']
    got_bins = set(np.floor(table.window_end_s / BIN_S).astype(int))
    ref_bins = np.floor(reference.window_end_s / BIN_S).astype(int)
    got_index = {b: i for i, b in enumerate(np.floor(table.window_end_s / BIN_S).astype(int))}
    out = {}
    for kgf, row in sorted(by_tension(reference, until).items()):
        start, end = row['start_s'] + SETTLE_S, min(row['end_s'], until)
        sel = [(i, got_index[b]) for i, b in enumerate(ref_bins)
               if b in got_bins and start <= reference.window_end_s[i] < end]
        seconds = len(sel) * BIN_S
        if seconds < min_common_s:
            print(f'{label}, {kgf} kgf: only {seconds:.2f} s recorded in both runs: not '
                  f'compared')
            continue
        r = np.sqrt(np.nanmean(reference.window_rms_m[[i for i, _ in sel]] ** 2, axis=0))
        g = np.sqrt(np.nanmean(table.window_rms_m[[j for _, j in sel]] ** 2, axis=0))
        diff = float((g.max() - r.max()) / r.max())
        print(f'{label}, {kgf} kgf: RMS {g.max() * 1e6:.2f} um against {r.max() * 1e6:.2f} '
              f'um over the {seconds:.2f} s both runs recorded ({100 * diff:+.1f} %)')
        out[kgf] = (seconds, diff)
    assert len(out) >= min_levels, (out, list(table), list(reference))
    assert all(abs(d) <= rel for _, d in out.values()), out
    return out
