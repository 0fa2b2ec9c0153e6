"""`strip-bag recover`: a complete, indexed copy of a damaged bag (no rclpy).

Every readable record of every file (see bagreader.scan_file) is rewritten into a new bag
folder with a summary, indexes, a 'rosbag2' metadata record and metadata.yaml.  The copy is
then opened with the indexed mcap reader and with the independent `rosbags` reader, and
its message count is checked against what was salvaged: a copy that does not open is a
failure (exit 1), never a silent success.
"""

import shutil
from dataclasses import dataclass, field
from pathlib import Path

import yaml
from mcap.reader import make_reader
from mcap.writer import CompressionType, Writer

from strip_bag.bagreader import BagError, FileContents, ScanReport, open_bag, scan_file
from strip_bag.bagwriter import ROS_DISTRO, TopicInfo, build_metadata, write_metadata_yaml

SIDE_FILES = ('params.yaml', 'scenario.yaml')


@dataclass
class RecoverReport:
    source: Path
    output: Path | None = None
    reports: list = field(default_factory=list)
    written: int = 0
    verified_mcap: int | None = None
    verified_rosbags: int | None = None
    errors: list = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return (not self.errors and self.verified_mcap == self.written
                and self.verified_rosbags == self.written)

    def text(self) -> str:
        lines = []
        for r in self.reports:
            state = 'intact' if not r.damaged else 'damaged'
            lines.append(f'{r.path.name}: {state}; {r.messages} messages salvaged from '
                         f'{r.chunks} chunks, {r.bad_chunks} chunk(s) lost, '
                         f'{r.bytes_skipped} bytes skipped, {r.orphan_messages} message(s) '
                         f'without channel')
            lines += [f'  - {p}' for p in r.problems]
        if self.output is not None:
            lines.append(f'wrote {self.written} messages to {self.output}')
            lines.append(f'verified: mcap indexed reader {self.verified_mcap}, '
                         f'rosbags {self.verified_rosbags} messages')
        lines += [f'error: {e}' for e in self.errors]
        lines.append('recovery OK' if self.ok else 'recovery FAILED')
        return '\n'.join(lines)


def _default_output(source: Path) -> Path:
    base = source.with_suffix('') if source.is_file() else source
    return base.parent / f'{base.name}-recovered'


def recover(source, output=None) -> RecoverReport:
    """Rewrites every readable message of `source` into the bag folder `output`."""
    bag = open_bag(source)
    output = Path(output) if output else _default_output(Path(source))
    if output.exists():
        raise BagError(f'{output} exists already; choose another --output')
    result = RecoverReport(Path(source), output)
    output.mkdir(parents=True)
    # pass 1 counts (the rosbag2 record of each file needs the totals), pass 2 writes
    topics: dict[tuple, TopicInfo] = {}
    files = []
    for index, path in enumerate(bag.files):
        span = {'path': f'{output.name}_{index}.mcap', 'start': None, 'end': None, 'count': 0}
        report = ScanReport(path)
        result.reports.append(report)
        _copy_file(path, None, report, span, topics)
        files.append(span)
        result.written += span['count']
    if result.written == 0:
        shutil.rmtree(output)
        result.output = None
        result.errors.append(f'no readable message in {source}: nothing to recover '
                             '(not an MCAP recording, or damaged beyond its first chunk)')
        return result
    metadata = build_metadata(list(topics.values()), files, 'zstd',
                              (bag.metadata or {}).get('custom_data'))
    text = yaml.safe_dump(metadata['rosbag2_bagfile_information'], default_flow_style=False,
                          sort_keys=False)
    for path, span in zip(bag.files, files):
        _copy_file(path, output / span['path'], ScanReport(path),
                   dict(span, count=0), {}, text)
    write_metadata_yaml(output, metadata)
    if bag.path.is_dir():
        for side in SIDE_FILES:
            if (bag.path / side).is_file():
                shutil.copyfile(bag.path / side, output / side)
    _verify(result, output, [output / f['path'] for f in files])
    return result


def _copy_file(source, target, report, span, topics, rosbag2_text=None):
    """Scans `source`; counts into `span`/`topics`, and writes `target` unless None."""
    contents = FileContents()
    with open(target, 'wb') if target is not None else _NullStream() as stream:
        writer = Writer(stream, compression=CompressionType.ZSTD)
        writer.start(profile='ros2', library='strip_bag recover')
        schema_map, channel_map = {}, {}
        for channel, message in scan_file(source, contents, report):
            if channel.id not in channel_map:
                schema = contents.schemas.get(channel.schema_id)
                if schema is not None and schema.id not in schema_map:
                    schema_map[schema.id] = writer.register_schema(schema.name, schema.encoding,
                                                                   schema.data)
                channel_map[channel.id] = writer.register_channel(
                    channel.topic, channel.message_encoding,
                    schema_map.get(channel.schema_id, 0), dict(channel.metadata))
                key = (channel.topic, schema.name if schema else '')
                if key not in topics:
                    topics[key] = TopicInfo(channel.topic, key[1],
                                            _qos_list(channel.metadata),
                                            channel.metadata.get('topic_type_hash', ''))
                contents_topic = topics[key]
                channel_map[channel.id] = (channel_map[channel.id], contents_topic)
            new_id, topic = channel_map[channel.id]
            writer.add_message(new_id, message.log_time, message.data, message.publish_time,
                               message.sequence)
            topic.count += 1
            span['count'] += 1
            t = message.log_time
            span['start'] = t if span['start'] is None else min(span['start'], t)
            span['end'] = t if span['end'] is None else max(span['end'], t)
        for attachment in contents.attachments:
            writer.add_attachment(attachment.create_time, attachment.log_time,
                                  attachment.name, attachment.media_type, attachment.data)
        for metadata in contents.metadata:
            if metadata.name != 'rosbag2':
                writer.add_metadata(metadata.name, dict(metadata.metadata))
        if rosbag2_text is not None:
            writer.add_metadata('rosbag2', {'serialized_metadata': rosbag2_text,
                                            'ROS_DISTRO': ROS_DISTRO})
        writer.finish()


class _NullStream:
    """A write-only sink for the counting pass."""

    def __init__(self):
        self.position = 0

    def write(self, data):
        self.position += len(data)
        return len(data)

    def tell(self):
        return self.position

    def flush(self):
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


def _qos_list(metadata) -> list:
    text = metadata.get('offered_qos_profiles', '')
    try:
        value = yaml.safe_load(text) if text else []
    except yaml.YAMLError:
        return []
    return value if isinstance(value, list) else []


def _verify(result: RecoverReport, folder: Path, files):
    """Opens the copy with two independent indexed readers and counts its messages."""
    try:
        count = 0
        for path in files:
            with open(path, 'rb') as handle:
                reader = make_reader(handle)
                if reader.get_summary() is None:
                    raise ValueError(f'{path.name} has no summary')
                count += sum(1 for _ in reader.iter_messages())
        result.verified_mcap = count
    except Exception as exc:  # noqa: BLE001 - any failure to read the copy is reported
        result.errors.append(f'the copy does not open with the mcap reader: {exc}')
    try:
        from rosbags.highlevel import AnyReader
        with AnyReader([folder]) as reader:
            result.verified_rosbags = sum(1 for _ in reader.messages())
    except Exception as exc:  # noqa: BLE001
        result.errors.append(f'the copy does not open with rosbags: {exc}')
