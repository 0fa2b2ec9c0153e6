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
    assert phases[1].reduction_db == pytest.approx(20 * np.log10(0.25), abs=0.1)  # -12 dB


@pytest.mark.parametrize('fault', [False, True])
def test_a_hole_in_the_recorded_commands_is_not_control_off_unless_a_fault_came(tmp_path,
                                                                                fault):
    # the recording lacks the commands of 7-10 s (a restarted recorder that heard the
    # controller late); with an ERROR in the hole the controller may have died: off
    write_session_bag(tmp_path / 's', phase_s=6.0, command_hole_s=(7.0, 10.0),
                      fault_at_s=7.5 if fault else None)
    phases = detect_phases(build_analysis(load_recording(open_bag(tmp_path / 's')), 0.5),
                           0.5)
    table = [(p.name, p.start_s, p.end_s) for p in phases]
    if not fault:
        assert [p.control for p in phases] == [False, True], table
        assert phases[1].start_s == pytest.approx(6.0, abs=0.3)
    else:
        in_hole = next(p for p in phases if p.start_s <= 8.5 < p.end_s)
        assert not in_hole.control and phases[-1].control, table


@pytest.mark.parametrize('reported_on', [True, False])
def test_the_controllers_statuses_decide_a_hole_at_the_end_of_the_commands(tmp_path,
                                                                          reported_on):
    # no command recorded after 9 s (a restarted recorder that never heard the controller
    # again): its 1 Hz statuses say whether vibration control stayed on
    write_session_bag(tmp_path / 's', phase_s=6.0, command_hole_s=(9.0, 12.0),
                      controller_reports=[(t + 0.5, reported_on) for t in range(6, 12)])
    phases = detect_phases(build_analysis(load_recording(open_bag(tmp_path / 's')), 0.5),
                           0.5)
    last = next(p for p in phases if p.start_s <= 11.0 < p.end_s)
    assert last.control is reported_on, [(p.name, p.start_s, p.end_s) for p in phases]


def test_a_phase_lost_in_a_gap_of_the_recording_is_not_recorded_not_open_loop(tmp_path):
    # the tension steps at 6 s and again at 12 s; nothing of 5.5-11.9 s was recorded (a
    # recorder restarting): the middle phase has no statistics and says so
    write_session_bag(tmp_path / 's', phase_s=9.0, recording_hole_s=(5.5, 11.9),
                      tension_steps=[(6.0, 800), (12.0, 1300)])
    phases = detect_phases(build_analysis(load_recording(open_bag(tmp_path / 's')), 0.5),
                           0.5)
    table = [(p.name, p.start_s, p.end_s, p.recorded) for p in phases]
    lost = next(p for p in phases if p.start_s <= 9.0 < p.end_s)
    assert not lost.recorded and lost.name == 'not recorded', table
    assert np.isnan(lost.rms_m).all() and np.isnan(lost.reduction_pct), table
    assert all(p.recorded for p in phases if p is not lost), table
    # the controlled phase after the gap is compared with the open loop before it only at
    # the same tension: never with the unrecorded phase
    assert all(p.reference != 'not recorded' for p in phases), table


def test_cli_writes_report_plots_and_csv(tmp_path):
    write_session_bag(tmp_path / 's', phase_s=3.0)
    out = tmp_path / 'report'
    result = subprocess.run(STRIP_BAG + ['analyze', str(tmp_path / 's'), '--out', str(out)],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert '| 2 | PPF' in result.stdout and '% (vs open loop' in result.stdout
    assert ') = -' in result.stdout and ' dB |' in result.stdout  # the reduction in dB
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


def test_operator_commands_are_listed_in_the_events_done_or_refused(tmp_path):
    off = 'set_vibration_control(false): vibration control off on channels [1, 2, 3, 4, 5]'
    commands = [(1.0, 0, 'strip_ppf_controller: command', off),
                (1.5, 1, 'strip_ppf_controller: command',
                 'set_vibration_control(true) refused: channel 2: sensor faulted'),
                (2.0, 0, 'strip_ppf_controller: command', off)]  # the same again: listed
    write_session_bag(tmp_path / 's', phase_s=2.0, commands=commands)
    a = build_analysis(load_recording(open_bag(tmp_path / 's')))
    listed = [(round(t, 2), level, msg) for t, level, source, msg in a.events
              if source == 'strip_ppf_controller: command']
    assert listed == [(1.0, 0, commands[0][3]), (1.5, 1, commands[1][3]),
                      (2.0, 0, commands[2][3])]
    out = tmp_path / 'report'
    analyze(tmp_path / 's', out)
    report = (out / 'report.md').read_text()
    assert '| OK | strip_ppf_controller: command | set_vibration_control(false)' in report
    assert 'refused: channel 2: sensor faulted' in report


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


def test_vibration_control_off_by_command_counts_as_control_off():
    """A done set_vibration_control(false) turns control off for the phases until the
    same node's done (true); a refused command and other commands change nothing."""
    from strip_bag.analysis.phases import vibration_off
    name = 'strip_ppf_controller: command'
    events = [(1.0, 0, name, 'set_vibration_control(false): vibration control off'),
              (2.0, 1, name, 'set_vibration_control(true) refused: channel 2 faulted'),
              (2.5, 0, name, 'set_flatness_control(false): flatness control off'),
              (3.0, 0, name, 'set_vibration_control(true): vibration control on'),
              (3.5, 2, 'strip_sim', 'set_vibration_control(false) in a message')]
    t = np.array([0.5, 1.5, 2.2, 2.9, 3.1, 4.0])
    assert vibration_off(events, t).tolist() == [False, True, True, True, False, False]
    assert not vibration_off([], t).any()
    # per channel nodes: off while any node is off
    two = [(1.0, 0, 'strip_ppf_controller_1: command', 'set_vibration_control(false): x'),
           (1.0, 0, 'strip_ppf_controller_2: command', 'set_vibration_control(false): x'),
           (2.0, 0, 'strip_ppf_controller_1: command', 'set_vibration_control(true): x')]
    assert vibration_off(two, np.array([1.5, 2.5])).tolist() == [True, True]
