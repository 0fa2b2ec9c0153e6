"""Recording for weeks without ROS: splits, retention, resume after a kill, the free-space
reserve, the snapshot ring, split sets read as one recording."""

import time

import yaml
from mcap.reader import make_reader
from strip_bag.bagreader import iter_bag, open_bag, read_summary
from strip_bag.bagwriter import (BagWriter, DiskFull, NamedRecordings, QueuedBagWriter,
                                 SnapshotRing, default_qos)
from strip_bag.info import bag_info
from strip_bag.recover import recover
from synthetic import T0_NS, joint_state

import pytest

JOINT = 'sensor_msgs/msg/JointState'
NAMES = [f'gap_{i}' for i in range(1, 6)]


def _fill(bag, topic, k0, n, rate_hz=1000.0):
    for k in range(k0, k0 + n):
        t = T0_NS + int(k * 1e9 / rate_hz)
        bag.write(topic, t, joint_state(t, k, [0.015 + 1e-6 * (k % 97)] * 5, names=NAMES))


def _sizes(folder):
    return sum(p.stat().st_size for p in folder.glob('*.mcap'))


def test_retention_keeps_the_newest_splits_within_the_size_budget(tmp_path):
    split, keep = 60_000, 200_000
    bag = BagWriter(tmp_path / 'b', chunk_size=8_000, max_bag_size=split, keep_bytes=keep)
    gaps = bag.add_topic('/strip/gaps', JOINT, [default_qos('best_effort')])
    peak = 0
    for block in range(40):
        _fill(bag, gaps, block * 500, 500)
        bag.flush()
        peak = max(peak, _sizes(tmp_path / 'b'))
        assert (tmp_path / 'b' / bag.files[-1]['path']).exists()  # never the open split
    bag.close()
    assert peak <= keep + 8_000 * 2, peak  # within the budget (a chunk's overshoot)
    assert len(bag.deleted) > 5
    meta = yaml.safe_load((tmp_path / 'b' / 'metadata.yaml').read_text())
    info = meta['rosbag2_bagfile_information']
    kept = sorted(p.name for p in (tmp_path / 'b').glob('*.mcap'))
    assert sorted(info['relative_file_paths']) == kept
    # the newest messages are the ones kept, and the counts agree with the files
    messages = list(iter_bag(open_bag(tmp_path / 'b')))
    assert info['message_count'] == len(messages) == sum(f['message_count']
                                                        for f in info['files'])
    assert messages[-1].log_time == T0_NS + int((40 * 500 - 1) * 1e6)
    assert info['custom_data']['strip_bag.deleted_splits'] == str(len(bag.deleted))


def test_retention_by_duration(tmp_path):
    bag = BagWriter(tmp_path / 'b', max_bag_duration_s=1.0, keep_duration_s=3.0)
    gaps = bag.add_topic('/strip/gaps', JOINT, [default_qos('best_effort')])
    _fill(bag, gaps, 0, 10_000)  # 10 s at 1 kHz
    bag.close()
    info = bag_info(tmp_path / 'b')
    assert 3.0 <= info.duration_s <= 5.0, info.duration_s


def test_resume_after_a_kill_continues_the_bag_in_a_new_split(tmp_path):
    folder = tmp_path / 'b'
    first = BagWriter(folder, max_bag_size=150_000, chunk_size=8_000, compression='none')
    gaps = first.add_topic('/strip/gaps', JOINT, [default_qos('best_effort')])
    _fill(first, gaps, 0, 3000)
    first.flush()
    first.write_metadata()  # as every metadata_interval_s; then SIGKILL: no summary
    n_first = len(first.files)
    assert n_first >= 2 and (folder / 'metadata.yaml').exists()  # written at each split
    second = BagWriter(folder, resume=True, max_bag_size=150_000, chunk_size=8_000,
                       compression='none')
    assert second.resumed_after_ns == T0_NS + int(2999 * 1e6)
    gaps2 = second.add_topic('/strip/gaps', JOINT, [default_qos('best_effort')])
    tension = second.add_topic('/strip/tension', 'std_msgs/msg/Float64',
                               [default_qos('reliable', 'transient_local', 1)])
    _fill(second, gaps2, 5000, 1000)
    from synthetic import float64
    second.write(tension, T0_NS + int(6e9), float64(5884.0))
    second.close()
    info = yaml.safe_load((folder / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    names = [f['path'] for f in info['files']]
    assert names[:n_first] == [f['path'] for f in first.files]  # kept, then new splits
    assert names == [f'b_{i}.mcap' for i in range(len(names))] and len(names) > n_first
    counts = {t['topic_metadata']['name']: t['message_count']
              for t in info['topics_with_message_count']}
    assert counts == {'/strip/gaps': 4000, '/strip/tension': 1}
    bag = open_bag(folder)
    assert len(list(iter_bag(bag))) == 4001
    report = recover(folder, tmp_path / 'r')
    assert report.ok and report.written == 4001, report.text()


def test_open_bag_takes_splits_metadata_does_not_know(tmp_path):
    folder = tmp_path / 'b'
    bag = BagWriter(folder, max_bag_size=100_000, chunk_size=8_000, compression='none')
    gaps = bag.add_topic('/strip/gaps', JOINT, [default_qos('best_effort')])
    _fill(bag, gaps, 0, 2000)
    bag.flush()  # killed: metadata.yaml lists the closed splits only
    listed = yaml.safe_load((folder / 'metadata.yaml').read_text())[
        'rosbag2_bagfile_information']['relative_file_paths']
    assert len(listed) == len(bag.files) - 1
    assert [f.name for f in open_bag(folder).files] == [f['path'] for f in bag.files]
    assert bag_info(folder).messages >= 2000 - 500  # the cut split counts too


def test_free_space_reserve_closes_the_split_cleanly(tmp_path, monkeypatch):
    bag = BagWriter(tmp_path / 'b', min_free_bytes=10_000_000)
    gaps = bag.add_topic('/strip/gaps', JOINT, [default_qos('best_effort')])
    _fill(bag, gaps, 0, 500)
    monkeypatch.setattr(bag, 'free_bytes', lambda: 5_000_000)
    with pytest.raises(DiskFull, match='below the reserve of 10.0 MB'):
        bag.flush()
    with pytest.raises(DiskFull):
        _fill(bag, gaps, 500, 1)
    summary = read_summary(tmp_path / 'b' / 'b_0.mcap')  # footer and summary written
    assert summary is not None and summary.statistics.message_count == 500
    assert (tmp_path / 'b' / 'metadata.yaml').exists()


def test_snapshot_ring_writes_the_time_around_each_trigger(tmp_path):
    ring = SnapshotRing(tmp_path / 'snap', 'run_snapshot', before_s=2.0, after_s=1.0)
    ring.add_topic('/strip/gaps', JOINT, [default_qos('best_effort')])
    ring.add_attachment('params.yaml', b'a: 1\n')
    rate = 100.0
    for k in range(1500):  # 15 s
        t = T0_NS + int(k * 1e9 / rate)
        if k == 500:
            ring.trigger(t, 'guard tripped')
        if k == 550:
            ring.trigger(t, 'contact')  # inside the open snapshot: extends it to 6.5 s
        if k == 1200:
            ring.trigger(t, 'operator')
        ring.add(1, t, joint_state(t, k, [0.015] * 5, names=NAMES))
    ring.close()
    assert [p.name for p in ring.written] == ['run_snapshot_0', 'run_snapshot_1']
    spans = []
    for folder in ring.written:
        times = [m.log_time for m in iter_bag(open_bag(folder))]
        spans.append(((times[0] - T0_NS) / 1e9, (times[-1] - T0_NS) / 1e9))
    assert spans[0] == (pytest.approx(3.0, abs=0.011), pytest.approx(6.5, abs=0.011))
    assert spans[1] == (pytest.approx(10.0, abs=0.011), pytest.approx(13.0, abs=0.011))
    with open(ring.written[0] / 'run_snapshot_0_0.mcap', 'rb') as handle:
        summary = make_reader(handle).get_summary()
    assert {a.name for a in summary.attachment_indexes} == {'params.yaml'}
    meta = yaml.safe_load((ring.written[0] / 'metadata.yaml').read_text())
    triggers = meta['rosbag2_bagfile_information']['custom_data'][
        'strip_bag.snapshot_triggers']
    assert 'guard tripped' in triggers and 'contact' in triggers
    assert len(ring.buffer) <= 2 * rate + 1  # memory: the last before_s only


def test_named_recording_holds_what_came_between_start_and_stop(tmp_path):
    bag = BagWriter(tmp_path / 'session')
    named = NamedRecordings(tmp_path / 'session' / 'named')
    writer = QueuedBagWriter(bag, named=named)
    gaps = writer.add_topic('/strip/gaps', JOINT, [default_qos('best_effort')])
    writer.add_attachment('params.yaml', b'a: 1\n')
    # refused, nothing changed: a bad name, a stop with none open
    for bad in ('', '..', 'a/b', 'coil 4711'):
        with pytest.raises(ValueError, match='plain folder name'):
            writer.start_named(bad)
    with pytest.raises(ValueError, match='no named recording is open'):
        writer.stop_named()

    def put(k0, n):
        for k in range(k0, k0 + n):
            t = T0_NS + k * 1_000_000
            writer.put(gaps, bytes(joint_state(t, k, [0.015] * 5, names=NAMES)), t)
        while not writer.queue.empty():
            time.sleep(0.01)
        time.sleep(0.1)  # the writer thread has written what it took

    put(0, 100)
    folder = writer.start_named('coil_4711')
    with pytest.raises(ValueError, match='is open'):
        writer.start_named('another')
    later = writer.add_topic('/strip/tension', 'std_msgs/msg/Float64',
                             [default_qos('reliable')])  # a topic found while it is open
    put(100, 250)
    done, messages, _ = writer.stop_named()
    put(350, 50)
    assert writer.close()
    assert done == folder == tmp_path / 'session' / 'named' / 'coil_4711'
    assert messages == 250
    stamps = [m.log_time for m in iter_bag(open_bag(folder))]
    assert stamps == [T0_NS + k * 1_000_000 for k in range(100, 350)]
    assert len(list(iter_bag(open_bag(tmp_path / 'session')))) == 400  # the session: all
    with open(next(folder.glob('*.mcap')), 'rb') as handle:
        summary = make_reader(handle).get_summary()
    assert {a.name for a in summary.attachment_indexes} == {'params.yaml'}
    assert {c.topic for c in summary.channels.values()} == {'/strip/gaps', '/strip/tension'}
    assert later == 2
    with pytest.raises(ValueError, match='exists already'):
        NamedRecordings(tmp_path / 'session' / 'named').start('coil_4711', T0_NS)


def test_a_writer_that_lags_behind_keeps_whole_chunks(tmp_path):
    """A writer seconds behind its subscriptions (a loaded machine) closes a chunk per half
    chunk interval of receive time, not after every second message: that (a zstd frame
    and index state per two messages) made a lagging writer ever slower and its memory
    grow until the split closed."""
    writer = QueuedBagWriter(BagWriter(tmp_path / 'lag', chunk_interval_s=0.5))
    gaps = writer.add_topic('/strip/gaps', JOINT, [default_qos('best_effort')])
    received_0 = time.time_ns() - 60 * 10**9  # received a minute ago: the writer lags
    seconds, rate = 4, 1000
    started = time.monotonic()
    for k in range(seconds * rate):
        t = received_0 + k * 1_000_000
        writer.put(gaps, bytes(joint_state(t, k, [0.015] * 5, names=NAMES)), t)
    assert writer.close()
    elapsed_s = time.monotonic() - started
    with open(next((tmp_path / 'lag').glob('*.mcap')), 'rb') as handle:
        summary = make_reader(handle).get_summary()
    chunks = summary.chunk_indexes
    assert summary.statistics.message_count == seconds * rate
    # what a SIGKILL loses beyond the queue: at most half a chunk interval of receive time
    assert max(c.message_end_time - c.message_start_time for c in chunks) <= 250_000_000
    # 4 s of receive time in 0.25 s chunks, plus what the 0.5 s wall-clock rule closed
    assert len(chunks) <= seconds / 0.25 + elapsed_s / 0.5 + 2, len(chunks)


def test_gaps_of_earlier_sessions_survive_further_kills(tmp_path):
    folder = tmp_path / 'b'
    t = T0_NS
    for session in range(3):
        bag = BagWriter(folder, resume=session > 0)
        gaps = bag.add_topic('/strip/gaps', JOINT, [default_qos('best_effort')])
        if session:
            bag.add_gap(bag.resumed_after_ns, t, f'kill {session}')
        _fill(bag, gaps, session * 1000, 100)
        t = T0_NS + int((session + 1) * 1e9)
        bag.flush()  # killed each time
    bag = BagWriter(folder, resume=True)
    assert [g['reason'] for g in bag.gaps] == ['kill 1', 'kill 2']
    bag.close()
    custom = yaml.safe_load((folder / 'metadata.yaml').read_text())[
        'rosbag2_bagfile_information']['custom_data']
    assert custom['strip_bag.gaps'].count('kill') == 2


def test_a_split_set_whose_sessions_saw_different_qos_recovers(tmp_path):
    """A restarted recorder may see a topic's publishers with other QoS; the split set
    still describes the topic one way, and a recovered copy opens with rosbags whole."""
    folder = tmp_path / 'b'
    first = BagWriter(folder)
    gaps = first.add_topic('/strip/gaps', JOINT, [default_qos('best_effort')])
    clock = first.add_topic('/clock', 'rosgraph_msgs/msg/Clock', [])  # no publisher yet
    _fill(first, gaps, 0, 100)
    first.write(clock, T0_NS, b'\x00\x01\x00\x00' + bytes(8))
    first.flush()
    second = BagWriter(folder, resume=True)
    clock = second.add_topic('/clock', 'rosgraph_msgs/msg/Clock', [default_qos('best_effort')])
    second.write(clock, T0_NS + 10**9, b'\x00\x01\x00\x00' + bytes(8))
    gaps = second.add_topic('/strip/gaps', JOINT, [default_qos('best_effort'),
                                                   default_qos('reliable')])
    _fill(second, gaps, 100, 100)
    second.close()
    report = recover(folder, tmp_path / 'r')
    assert report.ok and report.verified_rosbags == 202, report.text()


def test_analysis_windows_never_straddle_a_gap_in_the_recording():
    """A restarted recorder leaves a hole: no statistics window mixes the two sides."""
    import numpy as np
    from strip_bag.analysis.signals import sliding_stats
    t = np.r_[np.arange(0.0, 5.0, 0.001), np.arange(8.0, 10.0, 0.001)]
    w = np.column_stack([np.sin(2 * np.pi * 5 * t) + (t > 6)] * 5)  # offset after the gap
    tw, rms, _, _, _ = sliding_stats(t, w, 0.5)
    assert not np.any((tw > 5.0) & (tw < 8.5 - 0.002))
    assert rms.max() == pytest.approx(np.sqrt(0.5), rel=1e-3)  # the sine alone
