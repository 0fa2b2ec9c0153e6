"""`strip-model` command line: JSON shapes, tables, and one-line errors for bad input."""

import json
import subprocess
import sys

import pytest

from strip_model.cli import main

KGF = 9.80665


def run_json(capsys, *args):
    assert main(list(args) + ['--json']) == 0
    return json.loads(capsys.readouterr().out)


def test_kcrit_json(capsys, paper):
    out = run_json(capsys, 'kcrit', '--tension-kgf', '600', '800', '1300')
    calc = paper['table3_kppf_at_instability']['calculation_5_to_20_hz']
    assert [o['tension_kgf'] for o in out] == [600, 800, 1300]
    for o in out:
        assert o['tension_n'] == pytest.approx(o['tension_kgf'] * KGF)
        assert o['k_crit'] == pytest.approx(calc[f"{o['tension_kgf']:.0f}_kgf"], rel=0.01)


def test_tension_in_newtons(capsys):
    out = run_json(capsys, 'kcrit', '--tension-n', str(600 * KGF))
    assert out[0]['tension_kgf'] == pytest.approx(600)


def test_modes_json(capsys, paper):
    out = run_json(capsys, 'modes', '--tension-kgf', '600')
    modes = out[0]['modes']
    assert {'frequency_hz', 'nx', 'my'} <= set(modes[0])
    assert modes[0]['frequency_hz'] == pytest.approx(
        paper['table2_natural_frequencies_hz']['600_kgf'][0], rel=0.01)


def test_dc_gain_json(capsys, paper):
    out = run_json(capsys, 'dc-gain', '--tension-kgf', '600')
    assert len(out[0]['g']) == 5 and all(len(r) == 5 for r in out[0]['g'])
    assert out[0]['g'][0][0] == pytest.approx(paper['eq62_dc_gain_600_kgf_m_per_n'][0][0],
                                              rel=0.02)


def test_geometry_options_change_the_model(capsys):
    thin = run_json(capsys, 'kcrit', '--thickness-m', '0.0006')[0]['k_crit']
    base = run_json(capsys, 'kcrit')[0]['k_crit']
    assert thin < base


def test_reduce_reports_accuracy_and_exports(capsys, tmp_path):
    path = tmp_path / 'plant.npz'
    out = run_json(capsys, 'reduce', '--q', '8', '--n-freq', '10', '--export', str(path))[0]
    assert out['order'] == 80 and out['dc_gain_rel_error'] < 1e-9
    import numpy as np
    data = np.load(path)
    assert data['A'].shape == (80, 80) and data['Bd'].shape == (80, 5)


def test_table_output(capsys):
    assert main(['kcrit', '--tension-kgf', '600']) == 0
    assert 'K_crit' in capsys.readouterr().out


@pytest.mark.parametrize('args, word', [
    (['kcrit', '--tension-kgf', '-5'], 'tension'),
    (['kcrit', '--tension-kgf', 'nan'], 'tension'),
    (['dc-gain', '--thickness-m', '0'], 'thickness_m'),
    (['dc-gain', '--actuator-offsets-m', '0.7'], 'off the strip'),
    (['modes', '--bogus'], '--bogus'),
    (['kcrit', '--tension-kgf', 'abc'], 'abc'),
])
def test_bad_input_one_line_error(args, word):
    proc = subprocess.run([sys.executable, '-m', 'strip_model.cli', *args],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and word in lines[0] and 'Traceback' not in proc.stderr


def test_kcrit_with_negative_stiffness_at_or_above_k_crit_says_no_stable_gain(capsys):
    """At k >= K_crit the strip is statically unstable before any gain: the CLI says so
    with a non-zero exit (it used to print another mode's limit, 1364.2 N/m at 2500)."""
    ideal = run_json(capsys, 'kcrit')[0]['k_crit']
    below = run_json(capsys, 'kcrit', '--negative-stiffness-n-per-m', str(ideal - 100.0))[0]
    assert below['k_crit'] == pytest.approx(100.0, rel=1e-6)  # K_crit - k exactly
    for k in (ideal, ideal + 0.3, 2 * ideal):
        assert main(['kcrit', '--negative-stiffness-n-per-m', str(k), '--json']) == 1
        captured = capsys.readouterr()
        out = json.loads(captured.out)[0]
        assert out['k_crit'] is None and out['k_crit_ideal'] == pytest.approx(ideal)
        assert 'statically unstable' in out['no_stable_gain']
        assert 'no stable gain' in captured.err
    assert main(['kcrit', '--negative-stiffness-n-per-m', str(2 * ideal)]) == 1
    assert 'no stable gain' in capsys.readouterr().out


def test_tension_message_states_the_accepted_range():
    proc = subprocess.run([sys.executable, '-m', 'strip_model.cli', 'kcrit', '--tension-kgf',
                           '20395'], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and '0.1 to 20394 kgf' in proc.stderr
    assert main(['kcrit', '--tension-kgf', '20394', '--json']) == 0  # the top is accepted


def test_wide_strip_and_coarse_mesh_are_refused_or_warned(capsys):
    proc = subprocess.run([sys.executable, '-m', 'strip_model.cli', 'kcrit', '--width-m',
                           '100'], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and 'mesh' in proc.stderr and ':1' in proc.stderr
    assert main(['kcrit', '--mesh-nx', '2', '--json']) == 0
    err = capsys.readouterr().err
    assert 'warning' in err and 'coarser than 12 x 18' in err
    assert main(['kcrit', '--width-m', '2.4', '--mesh-nx', '40', '--json']) == 0
    assert 'outside the coil widths of the line' in capsys.readouterr().err
    assert main(['kcrit', '--json']) == 0
    assert capsys.readouterr().err == ''  # the default model gets no warning
