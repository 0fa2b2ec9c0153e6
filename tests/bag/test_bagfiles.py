"""Bag files without ROS: layout, independent readers, info, damage and recovery."""

import os
import subprocess
import sys
from collections import Counter
from pathlib import Path

import pytest
import yaml
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader
from strip_bag.bagreader import BagError, iter_bag, open_bag
from strip_bag.bagwriter import BagWriter, QueuedBagWriter
from strip_bag.info import bag_info
from strip_bag.recover import recover
from synthetic import write_bag

from strip_bag import msgdefs

STRIP_BAG = [sys.executable, '-m', 'strip_bag.cli']


def run_cli(*args):
    return subprocess.run(STRIP_BAG + [str(a) for a in args], capture_output=True, text=True,
                          timeout=60)


def read_ros2_messages(path):
    """(channel, decoded message) of every message, decoded by mcap_ros2."""
    with open(path, 'rb') as handle:
        reader = make_reader(handle, decoder_factories=[DecoderFactory()])
        return [(channel, msg) for _, channel, _, msg in reader.iter_decoded_messages()]


def rosbags_counts(folder):
    with AnyReader([Path(folder)]) as reader:
        counts = Counter()
        for conn, _, raw in reader.messages():
            reader.deserialize(raw, conn.msgtype)
            counts[conn.topic] += 1
    return dict(counts)


def test_schema_text_is_the_rosbag2_layout():
    text = msgdefs.schema_text('sensor_msgs/msg/JointState')
    assert text.startswith(msgdefs.msg_text('sensor_msgs/msg/JointState').rstrip('\n'))
    assert '=' * 80 + '\nMSG: std_msgs/Header\n' in text
    assert '=' * 80 + '\nMSG: builtin_interfaces/Time\n' in text
    assert msgdefs.type_hash('sensor_msgs/msg/JointState').startswith('RIHS01_')
    with pytest.raises(msgdefs.MessageDefinitionError):
        msgdefs.schema_text('no_such_pkg/msg/Nothing')


def test_bag_opens_with_rosbags_and_mcap_ros2(tmp_path):
    expected = write_bag(tmp_path / 'b')
    assert rosbags_counts(tmp_path / 'b') == expected
    mcap_file = tmp_path / 'b' / 'b_0.mcap'
    values = [m.position[0] for c, m in read_ros2_messages(mcap_file)
              if c.topic == '/strip/displacement_true']
    assert len(values) == expected['/strip/displacement_true']
    assert values[0] == pytest.approx(1e-3 * 0.0)  # z_1(t=0) = 1e-3 sin(0)
    # metadata.yaml version 9 and the rosbag2 record inside the file
    meta = yaml.safe_load((tmp_path / 'b' / 'metadata.yaml').read_text())
    info = meta['rosbag2_bagfile_information']
    assert info['version'] == 9 and info['storage_identifier'] == 'mcap'
    assert info['message_count'] == sum(expected.values())
    with open(mcap_file, 'rb') as handle:
        reader = make_reader(handle)
        assert reader.get_header().profile == 'ros2'
        summary = reader.get_summary()
        names = {m.name for m in summary.metadata_indexes}
        assert 'rosbag2' in names
        channel = next(c for c in summary.channels.values() if c.topic == '/strip/tension')
        assert 'transient_local' in channel.metadata['offered_qos_profiles']
        assert channel.metadata['topic_type_hash'].startswith('RIHS01_')
        schema = summary.schemas[channel.schema_id]
        assert schema.name == 'std_msgs/msg/Float64' and schema.encoding == 'ros2msg'


def test_mcap_alone_without_metadata_yaml(tmp_path):
    expected = write_bag(tmp_path / 'b')
    (tmp_path / 'b' / 'metadata.yaml').unlink()
    assert rosbags_counts(tmp_path / 'b' / 'b_0.mcap') == expected
    assert bag_info(tmp_path / 'b').messages == sum(expected.values())


def test_split_by_size(tmp_path):
    expected = write_bag(tmp_path / 'b', max_bag_size=20_000)
    bag = open_bag(tmp_path / 'b')
    assert len(bag.files) > 2
    assert rosbags_counts(tmp_path / 'b') == expected
    counts = Counter(m.topic for m in iter_bag(bag))
    assert dict(counts) == expected


def test_split_by_duration(tmp_path):
    expected = write_bag(tmp_path / 'b', duration_s=2.0, rate_hz=200.0,
                         max_bag_duration_s=0.5)
    bag = open_bag(tmp_path / 'b')
    assert [f.name for f in bag.files] == [f'b_{i}.mcap' for i in range(4)]
    meta = yaml.safe_load((tmp_path / 'b' / 'metadata.yaml').read_text())
    files = meta['rosbag2_bagfile_information']['files']
    assert [f['duration']['nanoseconds'] for f in files] == [495_000_000] * 4
    assert rosbags_counts(tmp_path / 'b') == expected


def test_info_cli(tmp_path):
    expected = write_bag(tmp_path / 'b', duration_s=2.0, rate_hz=200.0)
    result = run_cli('info', tmp_path / 'b')
    assert result.returncode == 0, result.stderr
    assert 'zstd' in result.stdout
    line = next(x for x in result.stdout.splitlines() if '/strip/gaps' in x)
    assert str(expected['/strip/gaps']) in line and '200.0 Hz' in line
    assert 'Duration:     1.995 s' in result.stdout


@pytest.mark.parametrize('args, message', [
    (['info', 'missing-bag'], 'does not exist'),
    (['analyze', 'missing-bag'], 'does not exist'),
    (['recover', 'missing-bag'], 'does not exist'),
])
def test_missing_path_is_one_line(tmp_path, args, message):
    result = subprocess.run(STRIP_BAG + args, capture_output=True, text=True, cwd=tmp_path,
                            timeout=60)
    assert result.returncode == 2
    assert message in result.stderr and 'Traceback' not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def test_empty_and_wrong_files(tmp_path):
    (tmp_path / 'empty').mkdir()
    with pytest.raises(BagError, match='no .mcap'):
        open_bag(tmp_path / 'empty')
    (tmp_path / 'zero.mcap').write_bytes(b'')
    with pytest.raises(BagError, match='empty'):
        open_bag(tmp_path / 'zero.mcap')
    wrong = tmp_path / 'notes.mcap'
    wrong.write_text('this is not a recording\n' * 50)
    result = run_cli('info', wrong)
    assert result.returncode == 2 and 'Traceback' not in result.stderr
    assert 'not an MCAP recording' in result.stderr
    result = run_cli('recover', wrong, '--output', tmp_path / 'rec')
    assert result.returncode == 1 and 'Traceback' not in result.stderr
    assert 'recovery FAILED' in result.stdout and 'nothing to recover' in result.stdout
    assert not (tmp_path / 'rec').exists()


def _chunk_offsets(path):
    with open(path, 'rb') as handle:
        return [c.chunk_start_offset for c in make_reader(handle).get_summary().chunk_indexes]


def test_truncated_mid_chunk_reads_and_recovers(tmp_path):
    write_bag(tmp_path / 'b', chunk_every=20)
    path = tmp_path / 'b' / 'b_0.mcap'
    offsets = _chunk_offsets(path)
    cut = offsets[10] + 40  # inside the 11th chunk
    data = path.read_bytes()
    path.write_bytes(data[:cut])
    (tmp_path / 'b' / 'metadata.yaml').unlink()
    # 10 intact chunks of 20 samples x 2 topics, plus the tension in the first one
    intact = 10 * 40 + 1
    info = bag_info(tmp_path / 'b')
    assert info.messages == intact
    assert 'file cut inside a chunk' in info.reports[0].problems[0]
    result = run_cli('recover', tmp_path / 'b')
    assert result.returncode == 0, result.stdout + result.stderr
    recovered = tmp_path / 'b-recovered'
    assert sum(rosbags_counts(recovered).values()) == intact
    meta = yaml.safe_load((recovered / 'metadata.yaml').read_text())
    assert meta['rosbag2_bagfile_information']['message_count'] == intact
    with open(recovered / 'b-recovered_0.mcap', 'rb') as handle:
        assert sum(1 for _ in make_reader(handle).iter_messages()) == intact
    assert sum(1 for _ in read_ros2_messages(recovered / 'b-recovered_0.mcap')) == intact


def test_garbage_inside_is_skipped(tmp_path):
    expected = write_bag(tmp_path / 'b', chunk_every=20)
    path = tmp_path / 'b' / 'b_0.mcap'
    offsets = _chunk_offsets(path)
    data = bytearray(path.read_bytes())
    # overwrite the middle of chunk 5 and insert junk before chunk 8
    data[offsets[5] + 30: offsets[5] + 90] = os.urandom(60)
    data[offsets[8]:offsets[8]] = b'\x06' + os.urandom(500)
    path.write_bytes(bytes(data))
    report = recover(tmp_path / 'b', tmp_path / 'out')
    assert report.ok, report.text()
    assert report.reports[0].bad_chunks >= 1
    # one chunk (20 samples x 2 topics) lost, the rest salvaged
    assert report.written == sum(expected.values()) - 40
    assert sum(rosbags_counts(tmp_path / 'out').values()) == report.written


def test_recover_refuses_existing_output(tmp_path):
    write_bag(tmp_path / 'b')
    (tmp_path / 'out').mkdir()
    result = run_cli('recover', tmp_path / 'b', '--output', tmp_path / 'out')
    assert result.returncode == 2 and 'exists already' in result.stderr


def test_disk_full_is_reported_and_counted(tmp_path):
    folder = tmp_path / 'full'
    folder.mkdir()
    os.symlink('/dev/full', folder / 'full_0.mcap')
    bag = BagWriter(folder, exist_ok=True, chunk_size=1000, chunk_interval_s=0.01)
    tid = bag.add_topic('/strip/tension', 'std_msgs/msg/Float64')
    writer = QueuedBagWriter(bag, queue_size=100)
    from synthetic import float64
    for k in range(50):
        writer.put(tid, float64(k), 10**9 + k)
    ok = writer.close(timeout_s=10)
    assert not ok
    assert 'No space left on device' in writer.error
    assert writer.written + writer.lost + writer.dropped == 50


def test_a_writer_too_slow_to_drain_on_close_counts_what_it_abandons(tmp_path):
    """close() gives the writer its timeout, then stops it at its next message and says
    how many messages were never written; the bag is closed after it, readable."""
    import time
    bag = BagWriter(tmp_path / 'slow', chunk_interval_s=0.5)
    tid = bag.add_topic('/strip/tension', 'std_msgs/msg/Float64')
    write = bag.write

    def slow_write(*args):
        time.sleep(0.01)
        return write(*args)
    bag.write = slow_write
    writer = QueuedBagWriter(bag, queue_size=1000)
    from synthetic import float64
    for k in range(500):  # ~5 s of writing
        writer.put(tid, float64(k), 10**9 + k * 1000)
    ok = writer.close(timeout_s=0.5)
    assert not ok
    assert 300 < writer.abandoned < 500 and writer.lost == writer.abandoned
    assert writer.written + writer.abandoned == 500
    assert f'{writer.abandoned} queued messages not written' in writer.error
    recorded = list(iter_bag(open_bag(tmp_path / 'slow')))
    assert len(recorded) == writer.written


def test_unwritable_output_is_one_line(tmp_path):
    result = run_cli('record', '--output', '/proc/strip-bag-test', '--name', 'x')
    assert result.returncode == 2
    assert 'cannot write the bag' in result.stderr and 'Traceback' not in result.stderr
    (tmp_path / 'bags' / 'taken').mkdir(parents=True)
    result = run_cli('record', '--output', tmp_path / 'bags', '--name', 'taken')
    assert result.returncode == 2 and 'exists already' in result.stderr


def _scanned(path, topics=None):
    from strip_bag.bagreader import scan_file
    return [(c.topic, m.log_time, bytes(m.data)) for c, m in scan_file(path, topics=topics)]


def test_intact_file_through_the_index_gives_what_the_scan_gives(tmp_path):
    from strip_bag.bagreader import Exclude
    write_bag(tmp_path / 'b', chunk_every=20)
    path = tmp_path / 'b' / 'b_0.mcap'
    reports = []
    indexed = [(m.topic, m.log_time, m.data) for m in iter_bag(open_bag(tmp_path / 'b'),
                                                                reports=reports)]
    assert indexed == _scanned(path)
    assert reports[0].complete and reports[0].chunks == len(_chunk_offsets(path))
    skip = Exclude({'/strip/gaps'})
    only = [(m.topic, m.log_time, m.data) for m in iter_bag(open_bag(path), topics=skip)]
    assert only == _scanned(path, skip) and {t for t, _, _ in only} == {
        '/strip/displacement_true', '/strip/tension'}


def test_a_bad_chunk_in_an_indexed_file_is_scanned_past_without_duplicates(tmp_path):
    expected = write_bag(tmp_path / 'b', chunk_every=20)
    path = tmp_path / 'b' / 'b_0.mcap'
    offsets = _chunk_offsets(path)
    data = bytearray(path.read_bytes())
    data[offsets[5] + 60: offsets[5] + 120] = os.urandom(60)  # summary and index intact
    path.write_bytes(bytes(data))
    reports = []
    got = [(m.topic, m.log_time) for m in iter_bag(open_bag(path), reports=reports)]
    assert len(got) == len(set(got)) == sum(expected.values()) - 40
    assert got == [(t, lt) for t, lt, _ in _scanned(path)]
    assert reports[0].damaged and 'indexed reader failed' in reports[0].problems[0]
