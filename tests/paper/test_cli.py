"""strip-analyze end to end: the whole report into tmp_path, one subcommand as JSON, and
one-line errors for bad arguments."""

import json
import subprocess
import sys

import pytest
from strip_model.paper import cli

FIGURES = ('fig05_mode_shapes.png', 'fig_table2_frequencies.png', 'fig06_08_compliance.png',
           'fig12_det.png', 'fig_kcrit_tension.png', 'fig13_root_locus.png',
           'fig11_threshold.png', 'fig14_vibration.png', 'fig14_entries.png',
           'fig_discrete_ppf.png', 'fig_discrete_integral.png')


def test_report_end_to_end(paper_report):
    out, _ = paper_report  # `strip-analyze report --out DIR` run once per session
    text = (out / 'report.md').read_text()
    for n in range(1, 9):
        assert f'## {n}. ' in text
    for name in FIGURES:
        data = (out / name).read_bytes()
        assert data[:8] == b'\x89PNG\r\n\x1a\n' and len(data) > 10_000, name
        assert f']({name})' in text
    for csv in ('table2.csv', 'compliance.csv', 'table3.csv', 'root_locus.csv',
                'threshold_vs_kint.csv', 'fig14_vibration.csv', 'discrete_responses.csv'):
        assert (out / csv).stat().st_size > 100, csv
    results = json.loads((out / 'results.json').read_text())
    assert set(results) >= {'modes', 'compliance', 'dc-gain', 'root-locus', 'threshold',
                            'vibration', 'discrete', 'timings_s'}


def test_subcommand_json(capsys):
    assert cli.main(['dc-gain', '--json', '--curve-points', '2', '--no-progress']) == 0
    data = json.loads(capsys.readouterr().out)
    assert data['k_crit_n_per_m'] == pytest.approx(2491.5, rel=0.01)
    assert len(data['table3']) == 3


@pytest.mark.parametrize('argv, needle', [
    (['threshold', '--points', '1'], 'must be from 2'),
    (['root-locus', '--tension-kgf', 'abc'], 'not a number'),
    (['vibration', '--entry', 'roller'], 'invalid choice'),
    (['compliance', '--f-max', '900'], 'f_max'),
    (['bogus'], 'invalid choice'),
])
def test_bad_arguments_one_line(argv, needle, capsys):
    assert cli.main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith('strip-analyze: error:') and needle in err
    assert '\n' not in err and 'Traceback' not in err


def test_unwritable_output_fails_before_computing(capsys):
    assert cli.main(['threshold', '--out', '/proc/no-such-dir/x']) == 1
    err = capsys.readouterr().err
    assert err.startswith('strip-analyze: error: cannot write output') and err.count('\n') == 1


def test_console_script_usage_error_exit_code():
    proc = subprocess.run([sys.executable, '-m', 'strip_model.paper.cli', 'modes',
                           '--n-modes', '2'], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert proc.stderr.count('\n') == 1 and 'Traceback' not in proc.stderr
