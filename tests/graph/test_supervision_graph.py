"""Supervision of the whole line (issue: non-critical processes restart without touching
control): the recorder SIGKILLed three times in a lockstep run, and then a disk that
fills, in one run shared by the two tests of this module.

A run without kills (conftest.steady_reference) is the reference.
"""

import os
import shutil
import signal
import subprocess
import time

import pytest
import yaml
from conftest import Probe
from linerun import (
    STEADY_LINE,
    STEADY_PARAMETERS,
    SHORT_SCENARIO,
    STRIP_BAG,
    compare_recorded,
    finish,
    phase_table,
    pids,
    start_line,
    the_bag,
    write_files,
)

pytestmark = [pytest.mark.ros, pytest.mark.graph]

CHUNK_INTERVAL_S = 0.5  # strip-bag record's default, which strip-line uses
# Lockstep's run-to-run spread of a phase's vibration RMS: 0.3 % in steady windows over
# four runs on a quiet machine (docs/line.md); under other test runs (load 15-23 on 2
# cores) two runs without any kill differed by up to 4 % (controllers reset by DDS
# deadline misses when the machine stalls the lockstep graph).  Allowed here: 5 %.
PHASE_RMS_REL = 0.05
KILLS_AT_S = (3.0, 8.0, 13.0)
"""Two seconds into the settled part of each tension level (5 s each, settled after
1 s), so that each is recorded before its kill."""
RECORDED_BEFORE_KILL_S = 1.5
"""A kill comes no earlier than this long (simulated) after the restarted recorder heard
the loop again.  A lockstep line runs its simulated time faster than the wall clock, so
a restart (0.5 s back-off, a second or two to start, then DDS discovery) spans about
2.5 s of simulated time on a quiet machine and up to 6 s at load 15: a kill at a fixed
time could then cut a recorder that has recorded nothing of a level (a CI run lost the
whole 800 kgf level so), or nothing yet at all."""
DISK_FILLS_AT_S = 18.0
RECORDED_BEFORE_FILL_S = 2.5
"""The disk fills no earlier than this long (simulated) after the third restart heard
the loop, and after SHORT_SCENARIO's end (what is compared with the reference)."""
TROUBLED_SCENARIO = dict(SHORT_SCENARIO, duration_s=30.0)
"""SHORT_SCENARIO with a longer last level (1300 kgf), so that the disk can fill after
the third restart and the line still runs on after the alarm; compared with the
reference is what both recorded before SHORT_SCENARIO's end."""
FILL_BEFORE_END_S = 4.0


def _wait_sim(probe, t_s, timeout_s=120.0):
    probe.spin_until(lambda: probe.status and float(probe.status['sim_time_s']) >= t_s,
                     timeout_s, f'simulated time {t_s:g} s')


def _flushed(split) -> bool:
    """The split being written holds a flushed chunk (a message a kill cannot take)."""
    from strip_bag.bagreader import FileContents, ScanReport, scan_file
    try:
        return any(True for _ in scan_file(split, FileContents(), ScanReport(split)))
    except (OSError, ValueError):
        return False


def _mount_tmpfs(folder):
    """The bags on a tmpfs (64 MB, shrunk later to make the disk fill), or the reason it
    cannot be mounted here."""
    folder.mkdir(parents=True)
    run = subprocess.run(['mount', '-t', 'tmpfs', '-o', 'size=64m', 'tmpfs', str(folder)],
                         capture_output=True, text=True)
    return None if run.returncode == 0 else (run.stderr.strip() or f'exit {run.returncode}')


@pytest.fixture(scope='module')
def troubled_line(module_ros_env, tmp_path_factory):
    """One lockstep run of TROUBLED_SCENARIO with the recorder SIGKILLed at 3, 8 and 13 s
    (or RECORDED_BEFORE_KILL_S after the restarted one heard the loop, if later), and
    then (RECORDED_BEFORE_FILL_S after the third restart heard it, at 18 s at the
    earliest and 26 s at the latest, where a tmpfs can be mounted) its disk shrunk to
    leave 0.6 MB free, below the 1 MB reserve: the disk fills (as another writer would
    fill it) while the line runs, and the recorder finds it at its next chunk (0.5 s)."""
    env, domain = module_ros_env
    tmp = tmp_path_factory.mktemp('troubled_line')
    no_tmpfs = _mount_tmpfs(tmp / 'bags')
    # a constant back-off (the default doubles it for each loss in a row), so that the
    # third restart comes before the scenario ends
    config, scenario = write_files(tmp, dict(STEADY_LINE, restart_delay_max_s=0.5,
                                             status_period_s=1.0,
                                             recording={'min_free_mb': 1.0}),
                                   STEADY_PARAMETERS, TROUBLED_SCENARIO)
    run = {'tmp': tmp, 'no_tmpfs': no_tmpfs, 'kills': [], 'kills_sim_s': [],
           'heard_sim_s': [], 'seen': [], 'alarm': None}
    proc = start_line(config, scenario, env, '--lockstep', nice=True)
    probe = Probe(domain)
    seen = run['seen']

    def supervisor():
        st = probe.diag.get('strip_line: supervisor')
        if st is not None and (not seen or seen[-1] != (st['_level'], st['_message'])):
            seen.append((st['_level'], st['_message']))
        return st

    def hears_the_loop(split_name):
        """The recorder's status names the split and says it heard gaps and commands."""
        st = probe.diag.get('strip_bag: recorder', {})
        return st.get('file', '').endswith(split_name) and all(
            st.get(f'heard {topic}') == 'true'
            for topic in ('/strip/gaps', '/strip/force_command'))

    try:
        heard_at = 0.0  # the first recorder: the plant waits for it (lockstep's gate)
        for t_kill in KILLS_AT_S:
            _wait_sim(probe, max(t_kill, heard_at + RECORDED_BEFORE_KILL_S))
            bag = next(b for b in (tmp / 'bags').iterdir() if b.is_dir())
            split = bag / f'{bag.name}_{len(run["kills"])}.mcap'
            probe.spin_until(lambda: _flushed(split), 60.0, f'{split.name} to hold a chunk')
            pid = pids(tmp)['strip_bag_record']
            run['kills'].append(time.time_ns())
            run['kills_sim_s'].append(float(probe.status['sim_time_s']))
            os.killpg(pid, signal.SIGKILL)
            probe.spin_until(lambda: supervisor() and 'lost' in supervisor()['_message'],
                             30.0, 'the supervisor to report the loss')
            probe.spin_until(lambda: pids(tmp)['strip_bag_record'] != pid, 30.0,
                             'the recorder to be restarted')
            log = next((tmp / 'log').glob('*/strip_bag_record.log'))
            probe.spin_until(lambda: log.read_text().count('recording to') ==
                             len(run['kills']) + 1, 60.0, 'the restarted recorder to record')
            supervisor()
            # the restarted recorder hears the loop again: DDS discovery can take seconds
            newest = f'{bag.name}_{len(run["kills"])}.mcap'
            probe.spin_until(lambda: hears_the_loop(newest), 60.0,
                             'the restarted recorder to hear the loop')
            heard_at = float(probe.status['sim_time_s'])
            run['heard_sim_s'].append(heard_at)
        print(f'kills at {run["kills_sim_s"]} s, the restarted recorder heard the loop at '
              f'{run["heard_sim_s"]} s (simulated)')
        run['fill_at'] = min(max(DISK_FILLS_AT_S, heard_at + RECORDED_BEFORE_FILL_S),
                             TROUBLED_SCENARIO['duration_s'] - FILL_BEFORE_END_S)
        if no_tmpfs is None:
            _wait_sim(probe, run['fill_at'])
            used = shutil.disk_usage(tmp / 'bags').used
            size_k = (used + int(0.6e6)) // 1024 + 1  # 0.6 MB free: below the reserve
            subprocess.run(['mount', '-o', f'remount,size={size_k}k', str(tmp / 'bags')],
                           check=True, capture_output=True)
            probe.spin_until(lambda: probe.diag.get('strip_bag: recorder', {}).get(
                '_level') == 2, 60.0, 'the recorder to raise its disk alarm')
            run['alarm'] = (probe.diag['strip_bag: recorder']['_message'],
                            float(probe.status['sim_time_s']))
            _wait_sim(probe, run['alarm'][1] + 1.0)  # control goes on
            run['status_after_alarm'] = dict(probe.status)
        run['status'] = dict(probe.status)
        run['rc'], run['out'] = finish(proc)
        bag = the_bag(tmp)
        run['bag'] = bag
        run['splits'] = sorted(bag.glob('*.mcap'))
        # copies and analysis off the (full) tmpfs
        run['recover'] = subprocess.run([STRIP_BAG, 'recover', str(bag), '--output',
                                         str(tmp / 'recovered')], capture_output=True,
                                        text=True, timeout=300)
        run['phases'] = phase_table(bag, tmp / 'analysis')
        yield run
    finally:
        probe.close()
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        if no_tmpfs is None:
            subprocess.run(['umount', '-l', str(tmp / 'bags')], capture_output=True)


@pytest.mark.timeout(900)  # whole lines on a loaded machine (linerun.finish)
def test_recorder_killed_three_times_the_line_goes_on(troubled_line, steady_reference):
    run = troubled_line
    rc, out, seen = run['rc'], run['out'], run['seen']
    assert rc == 0, out
    assert 'restarted: strip_bag_record 3 time(s)' in out, out
    assert out.count('warning: strip_bag_record (pid') == 3, out
    assert any(level == 1 and 'strip_bag_record lost (exit -9)' in m for level, m in seen), seen
    assert any('strip_bag_record restarted' in m for _, m in seen), seen
    # no controller or plant fault while the recorder came and went
    assert run['status']['timed_out_channels'] in ('', 'none'), run['status']
    assert run['status']['contact'] == 'none', run['status']

    bag, splits = run['bag'], run['splits']
    assert [p.name for p in splits] == [f'{bag.name}_{i}.mcap' for i in range(4)]
    meta = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert meta['relative_file_paths'] == [p.name for p in splits]
    gaps = meta['custom_data']['strip_bag.gaps'].splitlines()
    assert len(gaps) == 3 and all('exited with code -9' in g for g in gaps), gaps
    # each kill lost at most one chunk interval: the last message of the cut split
    # against the moment of the kill (receive times)
    from strip_bag.bagreader import FileContents, ScanReport, scan_file
    lost = []
    for split, t_kill in zip(splits[:3], run['kills']):
        times = [msg.log_time for _, msg in scan_file(split, FileContents(), ScanReport(split))]
        lost.append((t_kill - max(times)) * 1e-9)
    print(f'data lost per kill [s]: {[round(x, 3) for x in lost]}')
    assert all(0 <= x <= CHUNK_INTERVAL_S for x in lost), lost
    # every split recovers
    rec = run['recover']
    assert rec.returncode == 0 and 'recovery OK' in rec.stdout, rec.stdout + rec.stderr
    assert rec.stdout.count('messages salvaged') == 4, rec.stdout
    # the gap is an event of the recording, and control never noticed: what was recorded
    # matches the run without kills
    compare_recorded(run['phases'], steady_reference, PHASE_RMS_REL, 'recorder killed 3 times')
    events = (run['tmp'] / 'analysis' / 'events.csv').read_text()
    listed = events.count('gap in the recording')
    print(f'gaps listed among the events of strip-bag analyze: {listed}')
    assert listed >= 1, events


@pytest.mark.timeout(900)  # whole lines on a loaded machine (linerun.finish)
def test_disk_that_fills_stops_the_recording_cleanly_control_goes_on(troubled_line):
    from strip_bag.bagreader import read_summary
    run = troubled_line
    if run['no_tmpfs'] is not None:
        pytest.skip(f'cannot mount a small tmpfs here: {run["no_tmpfs"]}')
    assert run['alarm'] is not None, run['out']
    alarm, t_alarm = run['alarm']
    assert 'recording stopped cleanly' in alarm and 'below the reserve of 1.0 MB' in alarm, alarm
    assert run['fill_at'] <= t_alarm < TROUBLED_SCENARIO['duration_s'] - 1.0, (t_alarm, run)
    after = run['status_after_alarm']  # 1 s of line after the alarm
    assert after['timed_out_channels'] in ('', 'none'), after
    assert after['dead_channels'] in ('', 'none'), after
    out = run['out']
    assert run['rc'] == 0, out
    assert f"scenario {TROUBLED_SCENARIO['name']!r} finished" in out
    assert 'warning: node strip_bag_record stopped with code 1' in out, out
    assert 'ERROR strip_bag: recorder' in out  # the status line shows the alarm
    summary = read_summary(run['splits'][-1])  # closed with its summary and index, not cut
    assert summary is not None and summary.statistics.message_count > 1000
    assert (run['bag'] / 'metadata.yaml').exists()
