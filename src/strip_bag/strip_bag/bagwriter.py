"""MCAP bag writer in the layout of `ros2 bag record -s mcap` (rosbag2 metadata version 9).

A bag is a folder holding `metadata.yaml` (written at close) and `<name>_<i>.mcap` files
(profile 'ros2', schemas 'pkg/msg/Type' in 'ros2msg', channels 'cdr' with
`offered_qos_profiles` and `topic_type_hash` metadata, a 'rosbag2' metadata record).
Messages are raw CDR bytes; nothing is deserialized.  Chunks are compressed and closed at
least every `chunk_interval_s` of wall time, which bounds what a SIGKILL can lose.

`QueuedBagWriter` runs the writer in its own thread fed by a bounded queue, so the
subscriptions (and the control loop beside them) never wait on compression or the disk.
No rclpy here.
"""

import logging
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


class BagWriter:
    """Writes one bag folder; not thread-safe (QueuedBagWriter serialises access).

    Args:
        bag_dir: the bag folder (created; must not exist unless `exist_ok`).
        compression: 'zstd', 'lz4' or 'none' (per chunk).
        chunk_size: a chunk is closed past this uncompressed size [bytes].
        chunk_interval_s: a chunk is closed at least this often [s] of wall time.
        max_bag_size: split to a new file past this size [bytes] (0: never).
        max_bag_duration_s: split past this much recorded time [s] (0: never).
    """

    def __init__(self, bag_dir, compression='zstd', chunk_size=1 << 20, chunk_interval_s=0.5,
                 max_bag_size=0, max_bag_duration_s=0.0, exist_ok=False):
        if compression not in COMPRESSIONS:
            raise ValueError(f'compression must be one of {sorted(COMPRESSIONS)}')
        self.bag_dir = Path(bag_dir)
        self.bag_dir.mkdir(parents=True, exist_ok=exist_ok)
        self.compression = compression
        self.chunk_size = int(chunk_size)
        self.chunk_interval_s = float(chunk_interval_s)
        self.max_bag_size = int(max_bag_size)
        self.max_bag_duration_ns = int(max_bag_duration_s * 1e9)
        self.topics: dict[int, TopicInfo] = {}
        self.attachments: list[tuple[str, str, bytes]] = []
        self.custom_data: dict[str, str] = {}
        self.files: list[dict] = []
        self.bytes_written = 0
        self._writer = None
        self._stream = None
        self._file_channel = {}
        self._last_flush = time.monotonic()
        self._open_file()

    # -- files ---------------------------------------------------------------------------
    @property
    def current_path(self) -> Path:
        return self.bag_dir / self.files[-1]['path']

    def _open_file(self):
        name = f'{self.bag_dir.name}_{len(self.files)}.mcap'
        self._stream = open(self.bag_dir / name, 'wb')
        self._writer = Writer(self._stream, chunk_size=self.chunk_size,
                              compression=COMPRESSIONS[self.compression])
        self._writer.start(profile='ros2', library='strip_bag (mcap python)')
        self.files.append({'path': name, 'start': None, 'end': None, 'count': 0})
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
        current = self.files[-1]
        if self._must_split(log_time_ns):
            self._close_file()
            self._open_file()
            current = self.files[-1]
        self._writer.add_message(self._file_channel[topic_id], log_time_ns, data,
                                 publish_time_ns if publish_time_ns is not None else log_time_ns)
        if current['start'] is None or log_time_ns < current['start']:
            current['start'] = log_time_ns
        if current['end'] is None or log_time_ns > current['end']:
            current['end'] = log_time_ns
        current['count'] += 1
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

    def flush(self):
        self._writer.flush()
        self._last_flush = time.monotonic()
        self.bytes_written = sum(self._sizes())

    def _sizes(self):
        for f in self.files[:-1]:
            yield (self.bag_dir / f['path']).stat().st_size
        yield self._stream.tell()

    # -- metadata ---------------------------------------------------------------------------
    def _metadata(self) -> dict:
        return build_metadata(list(self.topics.values()), self.files, self.compression,
                              self.custom_data)

    def _metadata_text(self) -> str:
        return yaml.safe_dump(self._metadata()['rosbag2_bagfile_information'],
                              default_flow_style=False, sort_keys=False)

    def close(self):
        """Finishes the open file and writes metadata.yaml."""
        if self._writer is None:
            return
        self._close_file()
        write_metadata_yaml(self.bag_dir, self._metadata())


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


class QueuedBagWriter:
    """A BagWriter driven by its own thread through a bounded queue.

    `put()` never blocks: when the queue is full the message is dropped and counted.  A
    write error (disk full, folder gone) is kept in `error`; later messages are discarded
    and counted in `lost` so the producers keep running.
    """

    def __init__(self, bag: BagWriter, queue_size=200_000):
        self.bag = bag
        self.queue = queue.Queue(maxsize=int(queue_size))
        self.received = 0
        self.dropped = 0
        self.lost = 0
        self.written = 0
        self.error: str | None = None
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self._thread = threading.Thread(target=self._run, name='bag-writer', daemon=True)
        self._thread.start()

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

    def _run(self):
        while not (self._stop.is_set() and self.queue.empty()):
            try:
                item = self.queue.get(timeout=0.05)
            except queue.Empty:
                item = None
            with self._lock:
                if self.error is not None:
                    if item is not None:
                        self.lost += 1
                    continue
                try:
                    if item is None:
                        self.bag.maybe_flush()
                    else:
                        self.bag.write(item[0], item[2], item[1])
                        self.written += 1
                except OSError as exc:
                    self._fail(exc)
                    if item is not None:
                        self.lost += 1

    def _fail(self, exc):
        self.error = f'cannot write {self.bag.bag_dir}: {exc.strerror or exc}'
        LOG.error('%s; recording stopped, messages are now discarded', self.error)

    def close(self, timeout_s=30.0) -> bool:
        """Drains the queue, closes the bag (metadata.yaml).  True when all went well."""
        self._stop.set()
        self._thread.join(timeout_s)
        with self._lock:
            if self.error is None:
                try:
                    self.bag.close()
                except OSError as exc:
                    self._fail(exc)
        return self.error is None


def copy_into_bag(bag: BagWriter, source, stored_name: str):
    """Copies a file into the bag folder and stores it as an MCAP attachment too."""
    source = Path(source)
    data = source.read_bytes()
    shutil.copyfile(source, bag.bag_dir / stored_name)
    bag.add_attachment(stored_name, data)
