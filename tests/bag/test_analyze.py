"""strip-bag analyze on synthetic sessions with a known answer (no ROS)."""

import csv
import subprocess
import sys

import numpy as np
import pytest
from strip_bag.analyze import analyze, build_analysis, detect_phases, flatness_error
from strip_bag.bagreader import BagError, open_bag
from strip_bag.series import load_recording
from synthetic import write_bag, write_session_bag

STRIP_BAG = [sys.executable, '-m', 'strip_bag.cli']


def test_flatness_error_ignores_a_straight_line():
    x = np.array([-0.5, -0.25, 0.0, 0.25, 0.5])
    line = 1e-3 + 2e-3 * x
    bow = 1e-3 * (1 - (x / 0.5) ** 2)  # parabolic crossbow, 1 mm deep
    err = flatness_error(np.vstack([line, line + bow]))
    assert err[0] == pytest.approx(0.0, abs=1e-15)
    # the parabola minus its best line: largest residual at the centre, 1 mm - mean
    assert err[1] == pytest.approx(1e-3 - np.mean(bow), rel=1e-9)


def test_phases_and_reduction_are_found(tmp_path):
    switch = write_session_bag(tmp_path / 's', phase_s=4.0)
    rec = load_recording(open_bag(tmp_path / 's'))
    a = build_analysis(rec, window_s=0.5)
    phases = detect_phases(a, 0.5)
    assert [p.control for p in phases] == [False, True]
    assert phases[1].start_s == pytest.approx(switch, abs=0.3)
    assert phases[0].tension_n == pytest.approx(600 * 9.80665)
    # RMS of a sinusoid = amplitude / sqrt(2); reduction 1 - 0.25 = 75 %
    np.testing.assert_allclose(phases[0].rms_m, 1e-3 / np.sqrt(2), rtol=0.02)
    np.testing.assert_allclose(phases[1].rms_m, 2.5e-4 / np.sqrt(2), rtol=0.02)
    assert phases[1].reduction_pct == pytest.approx(75.0, abs=1.0)


def test_cli_writes_report_plots_and_csv(tmp_path):
    write_session_bag(tmp_path / 's', phase_s=3.0)
    out = tmp_path / 'report'
    result = subprocess.run(STRIP_BAG + ['analyze', str(tmp_path / 's'), '--out', str(out)],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert '| 2 | PPF' in result.stdout and '% (vs open loop' in result.stdout
    for name in ('vibration.png', 'spectrum.png', 'flatness.png', 'gains.png'):
        assert (out / name).stat().st_size > 10_000
        assert f']({name})' in (out / 'report.md').read_text()
    with open(out / 'timeseries.csv') as f:
        rows = list(csv.DictReader(f))
    assert len(rows) > 100
    assert float(rows[-1]['vibration_rms_1_m']) == pytest.approx(2.5e-4 / np.sqrt(2), rel=0.05)
    assert float(rows[-1]['tension_n']) == pytest.approx(600 * 9.80665, abs=0.01)
    with open(out / 'phases.csv') as f:
        assert len(list(csv.DictReader(f))) == 2


def test_damaged_bag_is_analysed_with_a_warning(tmp_path):
    write_session_bag(tmp_path / 's', phase_s=3.0)
    path = tmp_path / 's' / 's_0.mcap'
    data = path.read_bytes()
    path.write_bytes(data[:int(len(data) * 0.8)])
    text = analyze(tmp_path / 's', tmp_path / 'out', progress=False)
    assert 'damaged' in text and 'strip-bag recover' in text
    assert (tmp_path / 'out' / 'report.md').is_file()


def test_bag_without_displacement_is_a_clear_error(tmp_path):
    from strip_bag.bagwriter import BagWriter
    from synthetic import float64
    bag = BagWriter(tmp_path / 'b')
    bag.write(bag.add_topic('/strip/tension', 'std_msgs/msg/Float64'), 10**9, float64(1.0))
    bag.close()
    with pytest.raises(BagError, match='nothing to analyse'):
        analyze(tmp_path / 'b', tmp_path / 'out', progress=False)
    result = subprocess.run(STRIP_BAG + ['analyze', str(tmp_path / 'b')], capture_output=True,
                            text=True, timeout=60)
    assert result.returncode == 2 and 'Traceback' not in result.stderr


def test_open_loop_only_bag_has_no_reduction(tmp_path):
    write_bag(tmp_path / 'b', duration_s=3.0, rate_hz=200.0)
    text = analyze(tmp_path / 'b', tmp_path / 'out', progress=False)
    assert 'open loop' in text and '%' not in text.split('\n')[2]


def test_welch_spectrum_holds_the_power_of_a_sinusoid_and_skips_nan_rows():
    from strip_bag.analyze import welch_psd
    dt, amplitude = 1e-3, 1e-3
    t = np.arange(20_000) * dt
    x = np.column_stack([amplitude * np.sin(2 * np.pi * 5.0 * t + j) for j in range(5)])
    x[100] = np.nan  # a lost reading drops its row, not the spectrum
    f, p = welch_psd(x, dt)
    df = f[1] - f[0]
    assert f[np.argmax(p[:, 0])] == pytest.approx(5.0, abs=df)
    np.testing.assert_allclose(p.sum(axis=0) * df, amplitude ** 2 / 2, rtol=0.01)
    assert welch_psd(x[:10], dt) == (None, None)
