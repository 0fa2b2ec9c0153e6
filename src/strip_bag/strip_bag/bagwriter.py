"""MCAP bag writer in the layout of `ros2 bag record -s mcap` (rosbag2 metadata version 9).

A bag is a folder holding `metadata.yaml` (written at close) and `<name>_<i>.mcap` files
(profile 'ros2', schemas 'pkg/msg/Type' in 'ros2msg', channels 'cdr' with
`offered_qos_profiles` and `topic_type_hash` metadata, a 'rosbag2' metadata record).
Messages are raw CDR bytes; nothing is deserialized.  Chunks are compressed and closed at
least every `chunk_interval_s` of wall time, which bounds what a SIGKILL can lose.

`QueuedBagWriter` runs the writer in its own thread fed by a bounded queue, so the
subscriptions (and the control loop beside them) never wait on compression or the disk.

For recordings of weeks: splits by size or duration, a retention budget (the newest
splits within `keep_bytes` or `keep_duration_s`; the oldest whole splits are deleted,
never the one being written), metadata.yaml rewritten at every split (a killed recorder
leaves it current up to the last closed split), `resume` (a restarted recorder continues
the same bag in a new split), a free-space reserve below which the open split is closed
cleanly and writing stops, and a `SnapshotRing` that writes the time around each fault
to a bag of its own.  No rclpy here.
"""

import collections
import logging
import os
import queue
import shutil
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import yaml
from mcap.writer import CompressionType, Writer

from strip_bag import msgdefs

LOG = logging.getLogger(__name__)

METADATA_VERSION = 9
ROS_DISTRO = 'jazzy'
INFINITE_DURATION = {'sec': 9223372036, 'nsec': 854775807}
COMPRESSIONS = {'zstd': CompressionType.ZSTD, 'lz4': CompressionType.LZ4,
                'none': CompressionType.NONE}


def default_qos(reliability='reliable', durability='volatile', depth=10) -> dict:
    """A QoS profile as rosbag2 (metadata version 9) writes it."""
    return {'history': 'keep_last', 'depth': depth, 'reliability': reliability,
            'durability': durability, 'deadline': dict(INFINITE_DURATION),
            'lifespan': dict(INFINITE_DURATION), 'liveliness': 'automatic',
            'liveliness_lease_duration': dict(INFINITE_DURATION),
            'avoid_ros_namespace_conventions': False}


def qos_yaml(profiles: list[dict]) -> str:
    """The `offered_qos_profiles` string of an MCAP channel (YAML list of profiles)."""
    if not profiles:
        return ''
    return yaml.safe_dump(profiles, default_flow_style=False, sort_keys=False).strip()


@dataclass
class TopicInfo:
    """One recorded topic: name, 'pkg/msg/Type', offered QoS profiles (rosbag2 dicts)."""
    name: str
    type: str
    qos_profiles: list = field(default_factory=list)
    type_hash: str = ''
    count: int = 0
    schema_encoding: str = 'ros2msg'
    schema_data: bytes | None = None  # None: the definition of msgdefs


class DiskFull(OSError):
    """Free space fell below the reserve: the open split was closed cleanly."""


class BagWriter:
    """Writes one bag folder; not thread-safe (QueuedBagWriter serialises access).

    Args:
        bag_dir: the bag folder (created; must not exist unless `exist_ok` or `resume`).
        compression: 'zstd', 'lz4' or 'none' (per chunk).
        chunk_size: a chunk is closed past this uncompressed size [bytes].
        chunk_interval_s: a chunk is closed at least this often [s] of wall time.
        max_bag_size: split to a new file past this size [bytes] (0: never).
        max_bag_duration_s: split past this much recorded time [s] (0: never).
        keep_bytes: retention: at every split, delete the oldest closed splits while the
            bag is larger than this [bytes] (0: keep all).
        keep_duration_s: retention: ... and those that ended more than this [s] of
            recorded time before the newest message (0: keep all).
        min_free_bytes: when the file system has less free space than this [bytes], the
            open split is closed cleanly and `write` raises DiskFull (0: no check).
        resume: continue a bag folder that exists (a restarted recorder): its .mcap files
            are kept as the first splits and writing goes on in a new one.
        metadata_interval_s: metadata.yaml is rewritten at least this often [s] of wall
            time while recording (and at every split and at close).
    """

    def __init__(self, bag_dir, compression='zstd', chunk_size=1 << 20, chunk_interval_s=0.5,
                 max_bag_size=0, max_bag_duration_s=0.0, exist_ok=False, keep_bytes=0,
                 keep_duration_s=0.0, min_free_bytes=0, resume=False,
                 metadata_interval_s=2.0):
        if compression not in COMPRESSIONS:
            raise ValueError(f'compression must be one of {sorted(COMPRESSIONS)}')
        self.bag_dir = Path(bag_dir)
        self.bag_dir.mkdir(parents=True, exist_ok=exist_ok or resume)
        self.compression = compression
        self.chunk_size = int(chunk_size)
        self.chunk_interval_s = float(chunk_interval_s)
        self.max_bag_size = int(max_bag_size)
        self.max_bag_duration_ns = int(max_bag_duration_s * 1e9)
        self.keep_bytes = int(keep_bytes)
        self.keep_duration_ns = int(keep_duration_s * 1e9)
        self.min_free_bytes = int(min_free_bytes)
        self.topics: dict[int, TopicInfo] = {}
        self.attachments: list[tuple[str, str, bytes]] = []
        self.custom_data: dict[str, str] = {}
        self.files: list[dict] = []
        self.deleted: list[str] = []  # splits removed by the retention budget
        self.bytes_written = 0
        self.resumed_after_ns: int | None = None  # last message before this session
        self._old_gaps: list[dict] = []
        self._new_gaps: list[dict] = []
        self._old_custom: dict = {}
        self.metadata_interval_s = float(metadata_interval_s)
        self._last_metadata = time.monotonic()
        self._writer = None
        self._stream = None
        self._file_channel = {}
        self._last_flush = time.monotonic()
        self._old_topics: dict[tuple, TopicInfo] = {}
        if resume:
            self._adopt_existing()
        self._open_file()

    # -- files ---------------------------------------------------------------------------
    @property
    def current_path(self) -> Path:
        return self.bag_dir / self.files[-1]['path']

    def _adopt_existing(self):
        """The splits a previous recorder left, without reading them through (a restarted
        recorder must record again within a second): what its metadata.yaml says
        (rewritten every `metadata_interval_s` while it ran: files, per-split topic
        counts, QoS, gaps), and for the split it was writing the time of its last
        complete chunk from the chunk headers.  Counts of a cut split are those of its
        last metadata.yaml (up to `metadata_interval_s` behind; `strip-bag recover` counts
        exactly)."""
        from strip_bag.bagreader import _split_index as split_index
        listed, split_counts = {}, {}
        meta_path = self.bag_dir / 'metadata.yaml'
        if meta_path.is_file():
            try:
                info = yaml.safe_load(meta_path.read_text())['rosbag2_bagfile_information']
                self._old_custom = dict(info.get('custom_data') or {})
                listed = {f['path']: f for f in info.get('files') or []}
                for t in info.get('topics_with_message_count') or []:
                    m = t['topic_metadata']
                    self._old_topics[(m['name'], m['type'])] = TopicInfo(
                        m['name'], m['type'], m.get('offered_qos_profiles') or [],
                        m.get('type_description_hash', ''))
                split_counts = yaml.safe_load(
                    self._old_custom.get('strip_bag.split_topic_counts', '') or '{}') or {}
                self._old_gaps = _parse_gaps(self._old_custom.get('strip_bag.gaps', ''))
            except (yaml.YAMLError, KeyError, TypeError, AttributeError):
                pass
        for path in sorted(self.bag_dir.glob('*.mcap'), key=split_index):
            entry = {'path': path.name, 'start': None, 'end': None, 'count': 0,
                     'topic_counts': collections.Counter()}
            for text, n in (split_counts.get(path.name) or {}).items():
                name, _, type_name = text.rpartition(' ')
                entry['topic_counts'][(name, type_name)] = int(n)
            entry['count'] = sum(entry['topic_counts'].values())
            old = listed.get(path.name)
            if old is not None and old.get('message_count'):
                entry['start'] = int(old['starting_time']['nanoseconds_since_epoch'])
                entry['end'] = entry['start'] + int(old['duration']['nanoseconds'])
            start, end = _quick_span(path)
            if start is not None:
                entry['start'] = start if entry['start'] is None else min(entry['start'], start)
                entry['end'] = end if entry['end'] is None else max(entry['end'], end)
            self.files.append(entry)
        ends = [f['end'] for f in self.files if f['end'] is not None]
        self.resumed_after_ns = max(ends) if ends else None

    @property
    def gaps(self) -> list[dict]:
        """Interruptions of the recording: gap_start_ns, gap_end_ns, reason (earlier
        sessions', then this session's)."""
        return list(self._old_gaps) + list(self._new_gaps)

    def add_gap(self, start_ns: int, end_ns: int, reason: str):
        """Records an interruption of the recording (in this split and metadata.yaml)."""
        gap = {'gap_start_ns': str(start_ns), 'gap_end_ns': str(end_ns), 'reason': reason}
        self._new_gaps.append(gap)
        self.add_metadata('strip_bag_gap', gap)
        self.write_metadata()

    def _old_topic(self, channel, schema) -> tuple:
        key = (channel.topic, schema.name if schema is not None else '')
        if key not in self._old_topics:
            text = channel.metadata.get('offered_qos_profiles', '')
            try:
                profiles = yaml.safe_load(text) if text else []
            except yaml.YAMLError:
                profiles = []
            self._old_topics[key] = TopicInfo(key[0], key[1], profiles or [],
                                              channel.metadata.get('topic_type_hash', ''))
        return key

    def _next_index(self) -> int:
        from strip_bag.bagreader import _split_index as split_index
        used = [split_index(Path(f['path']))[1] for f in self.files] + [
            split_index(Path(name))[1] for name in self.deleted]
        return max(used, default=-1) + 1

    def _open_file(self):
        name = f'{self.bag_dir.name}_{self._next_index()}.mcap'
        self._stream = open(self.bag_dir / name, 'wb')
        self._writer = Writer(self._stream, chunk_size=self.chunk_size,
                              compression=COMPRESSIONS[self.compression])
        self._writer.start(profile='ros2', library='strip_bag (mcap python)')
        self.files.append({'path': name, 'start': None, 'end': None, 'count': 0,
                           'topic_counts': collections.Counter()})
        self._file_channel = {}
        self._schema_ids = {}
        for name_, media, data in self.attachments:
            self._writer.add_attachment(time.time_ns(), time.time_ns(), name_, media, data)
        for topic_id in self.topics:
            self._register(topic_id)

    def _close_file(self):
        self._writer.add_metadata('rosbag2', {'serialized_metadata': self._metadata_text(),
                                              'ROS_DISTRO': ROS_DISTRO})
        self._writer.finish()
        self._stream.close()
        self._writer = None

    def split(self):
        """Closes the open file, writes metadata.yaml, applies the retention budget and
        opens the next split."""
        self._close_file()
        write_metadata_yaml(self.bag_dir, self._metadata())
        self._open_file()
        self.apply_retention()

    def apply_retention(self) -> list[str]:
        """Deletes the oldest closed splits beyond the budget; returns their names."""
        removed = []
        while len(self.files) > 1:
            oldest = self.files[0]
            sizes = list(self._sizes())
            # the open split counts at the size it may reach before the next split
            over_size = self.keep_bytes and (sum(sizes[:-1]) + max(sizes[-1], self.max_bag_size)
                                             > self.keep_bytes)
            newest = max((f['end'] for f in self.files if f['end'] is not None), default=None)
            too_old = (self.keep_duration_ns and newest is not None
                       and oldest['end'] is not None
                       and newest - oldest['end'] > self.keep_duration_ns)
            if not (over_size or too_old):
                break
            (self.bag_dir / oldest['path']).unlink(missing_ok=True)
            self.files.pop(0)
            self.deleted.append(oldest['path'])
            removed.append(oldest['path'])
            LOG.info('retention: deleted %s', oldest['path'])
        if removed:
            self.custom_data['strip_bag.deleted_splits'] = str(len(self.deleted))
            write_metadata_yaml(self.bag_dir, self._metadata())
        return removed

    def _register(self, topic_id):
        topic = self.topics[topic_id]
        if not topic.type:
            self._schema_ids[''] = 0  # a channel whose schema was lost (recover)
        elif topic.type not in self._schema_ids:
            data = (topic.schema_data if topic.schema_data is not None
                    else msgdefs.schema_text(topic.type).encode())
            self._schema_ids[topic.type] = self._writer.register_schema(
                name=topic.type, encoding=topic.schema_encoding, data=data)
        self._file_channel[topic_id] = self._writer.register_channel(
            topic=topic.name, message_encoding='cdr', schema_id=self._schema_ids[topic.type],
            metadata={'offered_qos_profiles': qos_yaml(topic.qos_profiles),
                      'topic_type_hash': topic.type_hash})

    # -- content ---------------------------------------------------------------------------
    def add_topic(self, name: str, type_name: str, qos_profiles=None, schema=None,
                  type_hash=None) -> int:
        """Registers a topic; returns its id for `write`.

        The schema is the definition of msgdefs (MessageDefinitionError if it has none),
        unless ``schema`` = (encoding, data) gives the one of another recording (recover;
        an empty type_name with schema ('', b'') is a channel whose schema was lost).
        """
        if schema is None:
            msgdefs.schema_text(type_name)  # fail early if the definition is missing
            info = TopicInfo(name, type_name, list(qos_profiles or []),
                             msgdefs.type_hash(type_name) if type_hash is None else type_hash)
        else:
            info = TopicInfo(name, type_name, list(qos_profiles or []), type_hash or '',
                             schema_encoding=schema[0], schema_data=bytes(schema[1]))
        topic_id = len(self.topics) + 1
        old = self._old_topics.get((name, type_name))
        if old is not None:
            # one channel description per topic across the split set (readers such as
            # rosbags match each file's channels against metadata.yaml's topics)
            info.qos_profiles = list(old.qos_profiles)
        self.topics[topic_id] = info
        self._register(topic_id)
        return topic_id

    def start_file(self):
        """Closes the open file and continues in the next `<name>_<i>.mcap`."""
        self._close_file()
        self._open_file()

    def add_attachment(self, name: str, data: bytes, media_type='application/yaml'):
        """Stores a file (parameters, scenario) in this and every later split file."""
        self.attachments.append((name, media_type, data))
        self._writer.add_attachment(time.time_ns(), time.time_ns(), name, media_type, data)

    def add_metadata(self, name: str, data: dict[str, str]):
        self._writer.add_metadata(name, {str(k): str(v) for k, v in data.items()})

    def write(self, topic_id: int, log_time_ns: int, data: bytes, publish_time_ns=None):
        """Appends one serialized message; splits and flushes as configured."""
        if self._writer is None:
            raise DiskFull(28, f'recording stopped: {self.stopped_reason}')
        current = self.files[-1]
        if self._must_split(log_time_ns):
            self.split()
            current = self.files[-1]
        self._writer.add_message(self._file_channel[topic_id], log_time_ns, data,
                                 publish_time_ns if publish_time_ns is not None else log_time_ns)
        if current['start'] is None or log_time_ns < current['start']:
            current['start'] = log_time_ns
        if current['end'] is None or log_time_ns > current['end']:
            current['end'] = log_time_ns
        current['count'] += 1
        current['topic_counts'][(self.topics[topic_id].name, self.topics[topic_id].type)] += 1
        self.topics[topic_id].count += 1
        self.maybe_flush()

    def _must_split(self, log_time_ns) -> bool:
        current = self.files[-1]
        if current['count'] == 0:
            return False
        if self.max_bag_size and self._stream.tell() >= self.max_bag_size:
            return True
        return bool(self.max_bag_duration_ns and current['start'] is not None
                    and log_time_ns - current['start'] >= self.max_bag_duration_ns)

    def maybe_flush(self, now=None):
        """Closes the open chunk and flushes the file if `chunk_interval_s` has passed."""
        now = time.monotonic() if now is None else now
        if now - self._last_flush >= self.chunk_interval_s:
            self.flush()

    stopped_reason = ''

    def flush(self):
        if self._writer is None:
            return
        self._writer.flush()
        self._last_flush = time.monotonic()
        self.bytes_written = sum(self._sizes())
        self._check_free_space()
        if time.monotonic() - self._last_metadata >= self.metadata_interval_s:
            self.write_metadata()

    def free_bytes(self) -> int:
        st = os.statvfs(self.bag_dir)
        return st.f_bavail * st.f_frsize

    def _check_free_space(self):
        """Below the reserve: close the open split (footer, summary) and metadata.yaml
        while there is still room for them, then refuse further writes."""
        if not self.min_free_bytes:
            return
        free = self.free_bytes()
        if free >= self.min_free_bytes:
            return
        self.stopped_reason = (f'{free / 1e6:.1f} MB free on the disk of {self.bag_dir}, '
                               f'below the reserve of {self.min_free_bytes / 1e6:.1f} MB')
        self.close()
        raise DiskFull(28, f'recording stopped cleanly: {self.stopped_reason}')

    def _sizes(self):
        for f in self.files[:-1]:
            try:
                yield (self.bag_dir / f['path']).stat().st_size
            except FileNotFoundError:
                yield 0
        yield self._stream.tell() if self._writer is not None else 0

    # -- metadata ---------------------------------------------------------------------------
    def _metadata(self) -> dict:
        """metadata.yaml of the split set: counts per topic summed over the splits kept."""
        counts = collections.Counter()
        for f in self.files:
            counts.update(f['topic_counts'])
        infos = {}
        for key, t in list(self._old_topics.items()) + [
                ((t.name, t.type), t) for t in self.topics.values()]:
            if key not in infos:
                infos[key] = TopicInfo(t.name, t.type, list(t.qos_profiles), t.type_hash)
        current = {(t.name, t.type) for t in self.topics.values()}
        topics = []
        for key, info in infos.items():
            info.count = counts.get(key, 0)
            if info.count or key in current:
                topics.append(info)
        if self.gaps:
            self.custom_data['strip_bag.gaps'] = '\n'.join(
                f"{g['gap_start_ns']}..{g['gap_end_ns']} "
                f"({(int(g['gap_end_ns']) - int(g['gap_start_ns'])) * 1e-9:.3f} s): "
                f"{g['reason']}" for g in self.gaps)
        self.custom_data['strip_bag.split_topic_counts'] = yaml.safe_dump(
            {f['path']: {f'{n} {t}': int(c) for (n, t), c in f['topic_counts'].items()}
             for f in self.files}, default_flow_style=None, sort_keys=False)
        return build_metadata(topics, self.files, self.compression,
                              dict(self._old_custom, **self.custom_data))

    def write_metadata(self):
        """metadata.yaml as of now (also while the split is open: what a restarted
        recorder continues from)."""
        write_metadata_yaml(self.bag_dir, self._metadata())
        self._last_metadata = time.monotonic()

    def _metadata_text(self) -> str:
        return yaml.safe_dump(self._metadata()['rosbag2_bagfile_information'],
                              default_flow_style=False, sort_keys=False)

    def close(self):
        """Finishes the open file and writes metadata.yaml."""
        if self._writer is None:
            return
        self._close_file()
        write_metadata_yaml(self.bag_dir, self._metadata())


def _parse_gaps(text: str) -> list[dict]:
    """The `strip_bag.gaps` lines of metadata.yaml back into gap records."""
    import re
    gaps = []
    for line in (text or '').splitlines():
        m = re.match(r'(\d+)\.\.(\d+) \([^)]*\): (.*)', line)
        if m:
            gaps.append({'gap_start_ns': m.group(1), 'gap_end_ns': m.group(2),
                         'reason': m.group(3)})
    return gaps


def _quick_span(path) -> tuple:
    """(first, last) log time [ns] of a file without decompressing it: from its summary,
    else from the headers of its complete chunks (a cut file); (None, None) if empty."""
    import struct
    from strip_bag.bagreader import read_summary
    summary = read_summary(path)
    if summary is not None:
        stats = summary.statistics
        return ((stats.message_start_time, stats.message_end_time) if stats.message_count
                else (None, None))
    first = last = None
    try:
        with open(path, 'rb') as f:
            size = os.fstat(f.fileno()).st_size
            pos = 8  # magic
            while pos + 9 <= size:
                f.seek(pos)
                opcode, length = struct.unpack('<BQ', f.read(9))
                if pos + 9 + length > size or length > size:
                    break  # the record the kill cut
                if opcode == 0x06 and length >= 16:  # chunk: message start, end time
                    start, end = struct.unpack('<QQ', f.read(16))
                    if start or end:
                        first = start if first is None else min(first, start)
                        last = end if last is None else max(last, end)
                pos += 9 + length
    except OSError:
        pass
    return first, last


def build_metadata(topics, files, compression, custom_data=None) -> dict:
    """The metadata.yaml content (rosbag2 version 9) for topics and per-file spans."""
    starts = [f['start'] for f in files if f['start'] is not None]
    ends = [f['end'] for f in files if f['end'] is not None]
    start = min(starts) if starts else 0
    end = max(ends) if ends else 0
    return {'rosbag2_bagfile_information': {
        'version': METADATA_VERSION,
        'storage_identifier': 'mcap',
        'duration': {'nanoseconds': int(end - start)},
        'starting_time': {'nanoseconds_since_epoch': int(start)},
        'message_count': int(sum(t.count for t in topics)),
        'topics_with_message_count': [
            {'topic_metadata': {'name': t.name, 'type': t.type,
                                'serialization_format': 'cdr',
                                'offered_qos_profiles': t.qos_profiles,
                                'type_description_hash': t.type_hash},
             'message_count': int(t.count)} for t in topics],
        # chunk compression is inside MCAP ('storage' level): rosbag2 reports nothing here
        'compression_format': '',
        'compression_mode': '',
        'relative_file_paths': [f['path'] for f in files],
        'files': [{'path': f['path'],
                   'starting_time': {'nanoseconds_since_epoch': int(f['start'] or 0)},
                   'duration': {'nanoseconds': int((f['end'] or 0) - (f['start'] or 0))},
                   'message_count': int(f['count'])} for f in files],
        'custom_data': dict(custom_data) if custom_data else None,
        'ros_distro': ROS_DISTRO,
    }}


def write_metadata_yaml(bag_dir, metadata: dict):
    """Writes metadata.yaml atomically (temporary file, then rename)."""
    path = Path(bag_dir) / 'metadata.yaml'
    tmp = path.with_suffix('.yaml.tmp')
    tmp.write_text(yaml.safe_dump(metadata, default_flow_style=False, sort_keys=False))
    tmp.replace(path)


class SnapshotRing:
    """The black box: the last `before_s` of messages in memory; on a trigger (a fault)
    the span [trigger - before_s, trigger + after_s] goes to a bag of its own, as rosbag2's
    snapshot mode does.  Times are receive (log) times [ns].  A trigger while a snapshot
    is open extends it (up to `max_span_s`); every reason is kept in its metadata.

    Args:
        parent: folder that receives the snapshot bags `<prefix>_<k>` (created).
        bag_options: keyword arguments of their BagWriter (compression, chunks).
    """

    def __init__(self, parent, prefix, before_s=60.0, after_s=60.0, max_span_s=None,
                 bag_options=None):
        self.parent = Path(parent)
        self.prefix = prefix
        self.before_ns = int(before_s * 1e9)
        self.after_ns = int(after_s * 1e9)
        self.max_span_ns = int((max_span_s or 10 * (before_s + after_s) or 600.0) * 1e9)
        self.bag_options = dict(bag_options or {})
        self.buffer = collections.deque()
        self.topics: list[tuple] = []  # (name, type, qos) in topic-id order
        self.attachments: list[tuple] = []
        self.metadata: list[tuple] = []
        self.active: BagWriter | None = None
        self._active_start_ns = 0
        self._active_end_ns = 0
        self._reasons: list[str] = []
        self.written: list[Path] = []

    def add_topic(self, name, type_name, qos_profiles):
        self.topics.append((name, type_name, list(qos_profiles or [])))
        if self.active is not None:
            self.active.add_topic(name, type_name, qos_profiles)

    def add_attachment(self, name, data, media_type='application/yaml'):
        self.attachments.append((name, data, media_type))

    def add(self, topic_id, log_time_ns, data):
        self.buffer.append((topic_id, log_time_ns, data))
        horizon = log_time_ns - self.before_ns
        while self.buffer and self.buffer[0][1] < horizon:
            self.buffer.popleft()
        if self.active is not None:
            self.active.write(topic_id, log_time_ns, data)
        self.tick(log_time_ns)

    def tick(self, now_ns):
        """Closes the open snapshot once its end has passed."""
        if self.active is not None and now_ns >= self._active_end_ns:
            self.close()

    def trigger(self, time_ns, reason):
        self._reasons.append(f'{time_ns}: {reason}')
        if self.active is not None:
            self._active_end_ns = min(max(self._active_end_ns, time_ns + self.after_ns),
                                      self._active_start_ns + self.max_span_ns)
            return
        k = len(self.written)
        while (self.parent / f'{self.prefix}_{k}').exists():
            k += 1
        bag = BagWriter(self.parent / f'{self.prefix}_{k}', **self.bag_options)
        for name, type_name, qos in self.topics:
            bag.add_topic(name, type_name, qos)
        for name, data, media in self.attachments:
            bag.add_attachment(name, data, media)
        for name, values in self.metadata:
            bag.add_metadata(name, values)
        self.active = bag
        self._active_start_ns = time_ns - self.before_ns
        self._active_end_ns = time_ns + self.after_ns
        for topic_id, t, data in self.buffer:
            if t >= self._active_start_ns:
                bag.write(topic_id, t, data)

    def close(self):
        if self.active is None:
            return
        bag, self.active = self.active, None
        bag.custom_data['strip_bag.snapshot_triggers'] = '\n'.join(self._reasons)
        bag.custom_data['strip_bag.snapshot_window_s'] = (
            f'{self.before_ns / 1e9:g} before, {self.after_ns / 1e9:g} after')
        bag.add_metadata('strip_bag_snapshot', {'triggers': '\n'.join(self._reasons)})
        self._reasons = []
        bag.close()
        self.written.append(bag.bag_dir)
        LOG.info('snapshot written: %s', bag.bag_dir)


NAMED_RECORDING_CHARS = frozenset('abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ'
                                  '0123456789_-.')


class NamedRecordings:
    """Recordings an operator starts and stops by name (e.g. a trial on one coil): from
    :meth:`start` to :meth:`stop` every message also goes to a bag ``<parent>/<name>`` of
    its own, with the topics and attachments of the session.  One is open at a time.

    Args:
        parent: folder that receives the named bags (created on the first start).
        bag_options: keyword arguments of their BagWriter (compression, chunks).
    """

    def __init__(self, parent, bag_options=None):
        self.parent = Path(parent)
        self.bag_options = dict(bag_options or {})
        self.topics: list[tuple] = []  # (session topic id, name, type, qos)
        self.attachments: list[tuple] = []
        self.metadata: list[tuple] = []
        self.active: BagWriter | None = None
        self.messages = 0
        self._ids: dict[int, int] = {}  # session topic id -> id in the named bag
        self._started_ns = 0
        self.written: list[Path] = []

    def add_topic(self, topic_id, name, type_name, qos_profiles):
        self.topics.append((topic_id, name, type_name, list(qos_profiles or [])))
        if self.active is not None:
            self._ids[topic_id] = self.active.add_topic(name, type_name, qos_profiles)

    def add_attachment(self, name, data, media_type='application/yaml'):
        self.attachments.append((name, data, media_type))

    @staticmethod
    def check_name(name: str) -> str:
        """The name as a folder name, or ValueError saying what is wrong with it."""
        if not name or name in ('.', '..') or not set(name) <= NAMED_RECORDING_CHARS:
            raise ValueError(f'a recording name is a plain folder name of letters, digits, '
                             f'"_", "-" and ".", not {name!r}')
        return name

    def start(self, name: str, time_ns: int) -> Path:
        """Opens ``<parent>/<name>``; ValueError (nothing changed) when one is open, the
        name is not a plain folder name or the bag exists."""
        if self.active is not None:
            raise ValueError(f'the named recording {self.active.bag_dir.name!r} is open: '
                             'stop it first')
        folder = self.parent / self.check_name(name)
        if folder.exists():
            raise ValueError(f'{folder} exists already; choose another name')
        self.parent.mkdir(parents=True, exist_ok=True)
        bag = BagWriter(folder, **self.bag_options)
        self._ids = {tid: bag.add_topic(n, t, q) for tid, n, t, q in self.topics}
        for attachment in self.attachments:
            bag.add_attachment(*attachment)
        for name_, values in self.metadata:
            bag.add_metadata(name_, values)
        bag.custom_data['strip_bag.named_recording'] = name
        self.active, self.messages, self._started_ns = bag, 0, time_ns
        return folder

    def add(self, topic_id, log_time_ns, data):
        if self.active is not None and topic_id in self._ids:
            self.active.write(self._ids[topic_id], log_time_ns, data)
            self.messages += 1

    def stop(self, time_ns: int) -> tuple[Path, int, float]:
        """Closes the open one: (its folder, messages, seconds); ValueError when none is."""
        if self.active is None:
            raise ValueError('no named recording is open')
        bag, self.active = self.active, None
        bag.close()
        self.written.append(bag.bag_dir)
        return bag.bag_dir, self.messages, (time_ns - self._started_ns) * 1e-9


class QueuedBagWriter:
    """A BagWriter (the continuous recording; None when it is off) and an optional
    SnapshotRing, driven by their own thread through a bounded queue.

    `put()` never blocks: when the queue is full the message is dropped and counted.  A
    write error of the continuous bag (disk full, folder gone) is kept in `error`; its
    later messages are discarded and counted in `lost` so the producers keep running (the
    snapshot ring goes on).
    """

    def __init__(self, bag: BagWriter | None, queue_size=200_000,
                 snapshot: SnapshotRing | None = None, named: NamedRecordings | None = None):
        self.bag = bag
        self.snapshot = snapshot
        self.named = named
        self.named_error: str | None = None
        self.queue = queue.Queue(maxsize=int(queue_size))
        self.received = 0
        self.dropped = 0
        self.lost = 0
        self.written = 0
        self.error: str | None = None
        self.snapshot_error: str | None = None
        self._triggers = collections.deque()
        self._topic_count = 0
        self._unflushed_since: int | None = None
        self.abandoned = 0  # messages still queued when close() gave up waiting
        self._stop = threading.Event()
        self._abandon = threading.Event()
        self._lock = threading.Lock()
        self._thread = threading.Thread(target=self._run, name='bag-writer', daemon=True)
        self._thread.start()

    @property
    def folder(self) -> Path | None:
        return self.bag.bag_dir if self.bag is not None else None

    def put(self, topic_id: int, data: bytes, log_time_ns: int):
        self.received += 1
        try:
            self.queue.put_nowait((topic_id, data, log_time_ns))
        except queue.Full:
            self.dropped += 1

    def call(self, fn, *args):
        """Runs a BagWriter method (add_topic, add_attachment...) under the writer lock."""
        with self._lock:
            return fn(*args)

    def add_topic(self, name, type_name, qos_profiles) -> int:
        """Registers a topic with the bag and the ring (same id in both)."""
        with self._lock:
            if self.bag is not None and self.bag._writer is not None:
                topic_id = self.bag.add_topic(name, type_name, qos_profiles)
            else:
                msgdefs.schema_text(type_name)
                topic_id = self._topic_count + 1
            self._topic_count = topic_id
            if self.snapshot is not None:
                self.snapshot.add_topic(name, type_name, qos_profiles)
            if self.named is not None:
                self.named.add_topic(topic_id, name, type_name, qos_profiles)
            return topic_id

    def add_attachment(self, name, data: bytes):
        with self._lock:
            if self.bag is not None and self.bag._writer is not None and self.error is None:
                self.bag.add_attachment(name, data)
            if self.snapshot is not None:
                self.snapshot.add_attachment(name, data)
            if self.named is not None:
                self.named.add_attachment(name, data)

    def start_named(self, name: str) -> Path:
        """Starts the named recording ``name`` (any thread); ValueError with the reason
        when it cannot (none configured, one open, a bad or taken name), OSError when its
        bag cannot be created."""
        if self.named is None:
            raise ValueError('this recorder has no folder for named recordings')
        with self._lock:
            folder = self.named.start(name, time.time_ns())
            self.named_error = None
            return folder

    def stop_named(self) -> tuple[Path, int, float]:
        """Stops the open named recording: (folder, messages, seconds); ValueError when
        none is open."""
        if self.named is None:
            raise ValueError('this recorder has no folder for named recordings')
        with self._lock:
            return self.named.stop(time.time_ns())

    def trigger_snapshot(self, reason: str, time_ns=None):
        """Asks for a snapshot around now (any thread); False without a snapshot ring."""
        if self.snapshot is None:
            return False
        self._triggers.append((time.time_ns() if time_ns is None else time_ns, reason))
        return True

    def _run(self):
        while not (self._stop.is_set() and self.queue.empty()):
            if self._abandon.is_set():
                self._drop_queue()
                break
            try:
                item = self.queue.get(timeout=0.05)
            except queue.Empty:
                item = None
            with self._lock:
                if self.snapshot is not None:
                    self._feed_snapshot(item)
                if self.named is not None and self.named.active is not None:
                    self._feed_named(item)
                if self.bag is None:
                    if item is not None:
                        self.written += 1
                    continue
                if self.error is not None:
                    if item is not None:
                        self.lost += 1
                    continue
                try:
                    if item is None:
                        self.bag.maybe_flush()
                    else:
                        flushes = self.bag._last_flush
                        self.bag.write(item[0], item[2], item[1])
                        self._flush_by_age(item[2], flushes)
                        self.written += 1
                except OSError as exc:
                    self._fail(exc)
                    if item is not None:
                        self.lost += 1
        with self._lock:
            if self.snapshot is not None:
                try:
                    self.snapshot.close()
                except OSError as exc:
                    self.snapshot_error = f'snapshot: {exc.strerror or exc}'

    def _flush_by_age(self, received_ns, flushes_before):
        """Also closes the chunk once it spans half a chunk interval of receive time: a
        writer that lags behind on a loaded machine still keeps what a SIGKILL loses
        beyond its queue within the chunk interval of receive time.

        The span is measured between the chunk's oldest and newest messages, not against
        the clock: a writer seconds behind would otherwise close a chunk after every
        second message (each zstd-compressed on its own, index state kept per chunk until
        the split closes), write ever slower and never catch up."""
        if self.bag._last_flush != flushes_before:
            self._unflushed_since = None
            return
        if self._unflushed_since is None:
            self._unflushed_since = received_ns
        elif received_ns - self._unflushed_since >= self.bag.chunk_interval_s * 0.5e9:
            self.bag.flush()
            self._unflushed_since = None

    def _feed_snapshot(self, item):
        try:
            while self._triggers:
                self.snapshot.trigger(*self._triggers.popleft())
            if item is None:
                self.snapshot.tick(time.time_ns())
                if self.snapshot.active is not None:
                    self.snapshot.active.maybe_flush()
            else:
                self.snapshot.add(item[0], item[2], item[1])
        except OSError as exc:
            if self.snapshot_error is None:
                LOG.error('snapshot: %s', exc.strerror or exc)
            self.snapshot_error = f'snapshot: {exc.strerror or exc}'
            self.snapshot.active = None

    def _feed_named(self, item):
        try:
            if item is None:
                self.named.active.maybe_flush()
            else:
                self.named.add(item[0], item[2], item[1])
        except OSError as exc:
            self.named_error = f'named recording: {exc.strerror or exc}'
            LOG.error('%s; it is closed', self.named_error)
            try:
                self.named.stop(time.time_ns())
            except OSError:
                self.named.active = None

    def _drop_queue(self):
        """close() gave up waiting: count what is still queued as abandoned (lost)."""
        while True:
            try:
                self.queue.get_nowait()
            except queue.Empty:
                break
            self.abandoned += 1
        self.lost += self.abandoned

    def _fail(self, exc):
        self.error = f'cannot write {self.bag.bag_dir}: {exc.strerror or exc}'
        LOG.error('%s; recording stopped, messages are now discarded', self.error)

    def close(self, timeout_s=30.0) -> bool:
        """Drains the queue, closes the bag (metadata.yaml), an open snapshot and an open
        named recording.  True when all went well.  A writer still busy after
        ``timeout_s`` [s] stops at its next message; what is still queued then is counted
        in ``abandoned`` (and ``lost``) and makes the close fail with that count, before
        the bag is closed (never under a writer still writing)."""
        self._stop.set()
        self._thread.join(timeout_s)
        if self._thread.is_alive():
            self._abandon.set()
            self._thread.join(timeout_s)  # one message (and the snapshot's close) more
        write_failed = self.error is not None
        if self.abandoned and not write_failed:
            self.error = (f'{self.abandoned} queued messages not written: the writer had '
                          f'not drained its queue {timeout_s:g} s after the stop')
            LOG.error('%s', self.error)
        with self._lock:
            if self.named is not None and self.named.active is not None:
                try:
                    self.named.stop(time.time_ns())
                except OSError as exc:
                    self.named_error = f'named recording: {exc.strerror or exc}'
            if not write_failed and self.bag is not None:
                try:
                    self.bag.close()
                except OSError as exc:
                    self._fail(exc)
        return self.error is None and self.snapshot_error is None


def copy_into_bag(bag: BagWriter, source, stored_name: str):
    """Copies a file into the bag folder and stores it as an MCAP attachment too."""
    source = Path(source)
    data = source.read_bytes()
    shutil.copyfile(source, bag.bag_dir / stored_name)
    bag.add_attachment(stored_name, data)
