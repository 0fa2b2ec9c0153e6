"""The recorder as a black box: with continuous recording off, a guard trip leaves a
snapshot bag holding the trip and the time before it.  The test's "minute" is shortened
to 3 s before and 1 s after the fault (line.recording.snapshot_before_s / _after_s)."""

import os
import signal

import numpy as np
import pytest
import yaml
from conftest import Probe
from linerun import finish, start_line, the_bag, write_files

pytestmark = [pytest.mark.ros, pytest.mark.graph]

KGF = 9.80665
BEFORE_S, AFTER_S = 3.0, 1.0
SNAPSHOT_HOLE_S = 0.25


@pytest.mark.timeout(900)  # whole lines on a loaded machine (linerun.finish)
def test_guard_trip_with_continuous_recording_off_leaves_a_snapshot(module_ros_env, tmp_path):
    from rosbags.highlevel import AnyReader
    env, domain = module_ros_env
    # the recipe of test_schedule_graph: the scheduler is told the ideal model, the plant
    # has the magnets' negative stiffness; at margin 0.95 the gain passes the true limit
    config, scenario = write_files(
        tmp_path,
        {'recording': {'continuous': False, 'snapshot': True, 'snapshot_before_s': BEFORE_S,
                       'snapshot_after_s': AFTER_S}},
        parameters={
            'strip_sim': {'status_period_s': 0.25, 'actuator_model': 'electromagnet',
                          'bias_current_a': 0.53},
            'strip_ppf_controller': {'k_int': 0.0, 'latch_faults': False},  # linerun
            'gain_scheduler': {'actuator_model': 'ideal',
                               'magnet_negative_stiffness_n_per_m': 0.0,
                               'rise_hold_s': 0.0, 'rise_rate_n_per_m_s': 1e6,
                               'rise_deadband_n': 0.0, 'guard_excursion_limit_m': 0.004,
                               # as in test_schedule_graph: without the air knife the
                               # tension cross-check would hold the gain at the packaged
                               # line's lowest tension (400 kgf), below the true limit
                               'tension_check.enabled': False}},
        scenario={'name': 'trip', 'duration_s': 30.0, 'initial_tension_kgf': 600,
                  'events': [{'at_s': 5.0, 'set': {'scheduler': {'margin': 0.95}}}]})
    proc = start_line(config, scenario, env, '--lockstep')
    probe = Probe(domain)
    try:
        probe.spin_until(lambda: 'GUARD TRIPPED' in probe.diag.get(
            'gain_scheduler', {}).get('_message', ''), 240.0, 'the guard to trip')
        probe.spin(AFTER_S + 2.0)
    finally:
        probe.close()
        os.killpg(proc.pid, signal.SIGINT)  # a Ctrl-C: the snapshot is already written
    rc, out = finish(proc)
    assert rc == 130, out
    bag = the_bag(tmp_path)
    assert not list(bag.glob('*.mcap')), 'continuous recording was off'
    snapshots = sorted((bag / 'snapshots').iterdir())
    assert snapshots, out
    found = None
    for snap in snapshots:
        with AnyReader([snap]) as reader:
            gaps, stamps, trip = [], [], None
            for conn, log_time, raw in reader.messages():
                if conn.topic == '/strip/gaps':
                    gaps.append(log_time)
                    stamp = reader.deserialize(raw, conn.msgtype).header.stamp
                    stamps.append(stamp.sec + stamp.nanosec * 1e-9)
                elif conn.topic == '/diagnostics' and trip is None:
                    msg = reader.deserialize(raw, conn.msgtype)
                    if any('GUARD TRIPPED' in s.message for s in msg.status):
                        trip = log_time
            if trip is not None:
                found = (snap, gaps, trip, stamps)
                break
    assert found is not None, [s.name for s in snapshots]
    snap, gaps, trip, stamps = found
    custom = yaml.safe_load((snap / 'metadata.yaml').read_text())[
        'rosbag2_bagfile_information']['custom_data']
    triggers = [line.split(': ', 1) for line in
                custom['strip_bag.snapshot_triggers'].splitlines()]
    assert any('GUARD TRIPPED' in reason for _, reason in triggers), triggers
    first = int(triggers[0][0])  # an earlier fault may have opened this snapshot
    before = (trip - gaps[0]) * 1e-9
    after = (gaps[-1] - trip) * 1e-9
    print(f'{snap.name}: {before:.2f} s before the trip, {after:.2f} s after, '
          f'{len(gaps)} gap samples; triggers {triggers}')
    # the ring holds BEFORE_S of receive time before the first trigger of the snapshot
    # (the recorder's receipt of the ERROR status, a few ms after it was sent)
    assert abs((first - gaps[0]) * 1e-9 - BEFORE_S) <= 0.2, (first - gaps[0]) * 1e-9
    assert before >= BEFORE_S - 0.2, before
    assert after >= AFTER_S - 0.2, after  # (a later fault extends the snapshot)
    # the whole span of line time (a stalled lockstep line on a loaded machine leaves
    # holes in receive time, not in line time), with at most SNAPSHOT_HOLE_S missing in
    # one piece: at the trip, while the recorder writes the snapshot's ring, its
    # best-effort subscriptions can lose samples on these 2 cores (holes of 43, 96 and
    # 158 ms seen at the trip, the last on a CI run at load ~2; docs/recording.md)
    steps = np.diff(np.sort(np.unique(stamps)))
    print(f'largest hole in the line time of the snapshot: {steps.max() * 1e3:.0f} ms')
    assert steps.max() < SNAPSHOT_HOLE_S, steps.max()


@pytest.mark.timeout(900)  # whole lines on a loaded machine (linerun.finish)
def test_running_line_with_a_small_retention_budget_keeps_the_newest_splits(module_ros_env,
                                                                           tmp_path):
    """Recording for weeks, shortened: splits of 0.5 MB and a budget of 1.5 MB on a
    lockstep run that records several times that; the oldest whole splits go, the newest
    stay within the budget, and the set still reads as one recording up to the end."""
    from strip_bag.info import bag_info
    env, _ = module_ros_env
    split_mb, keep_mb = 0.5, 1.5
    config, scenario = write_files(
        tmp_path, {'recording': {'split_size_mb': split_mb, 'keep_gb': keep_mb / 1000}},
        scenario={'name': 'retention', 'duration_s': 20.0, 'initial_tension_kgf': 600,
                  'events': [{'at_s': 10.0, 'tension_kgf': 800}]})
    rc, out = finish(start_line(config, scenario, env, '--lockstep'))
    assert rc == 0, out
    bag = the_bag(tmp_path)
    sizes = {p.name: p.stat().st_size for p in bag.glob('*.mcap')}
    meta = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    deleted = int(meta['custom_data']['strip_bag.deleted_splits'])
    print(f'{len(sizes)} splits kept ({sum(sizes.values()) / 1e6:.2f} MB), {deleted} '
          f'deleted by retention')
    assert deleted >= 2, (sizes, deleted)
    assert sum(sizes.values()) <= (keep_mb + 0.25) * 1e6, sizes  # a chunk over at most
    numbers = sorted(int(name.rsplit('_', 1)[1].split('.')[0]) for name in sizes)
    assert numbers == list(range(deleted, deleted + len(numbers)))  # the newest, unbroken
    assert meta['relative_file_paths'] == sorted(sizes, key=lambda n: int(
        n.rsplit('_', 1)[1].split('.')[0]))
    info = bag_info(bag)
    assert info.duration_s > 0.0 and info.messages > 0
    assert all(r.complete for r in info.reports), [r.problems for r in info.reports]
    # the newest split holds the end of the run: the last seconds of line time
    from rosbags.highlevel import AnyReader
    with AnyReader([bag]) as reader:
        stamps = [reader.deserialize(raw, c.msgtype).header.stamp.sec
                  for c, _, raw in reader.messages() if c.topic == '/strip/gaps']
    assert max(stamps) >= 19, max(stamps)
