"""`strip-bag recover`: a complete, indexed copy of a damaged bag (no rclpy).

Every readable record of every file (see bagreader.scan_file) is rewritten into a new bag
folder by the recorder's writer (bagwriter.BagWriter): a summary, indexes, a 'rosbag2'
metadata record and metadata.yaml, as a recording has.  The copy is
then opened with the indexed mcap reader and with the independent `rosbags` reader, and
its message count is checked against what was salvaged: a copy that does not open is a
failure (exit 1), never a silent success.
"""

import math
import shutil
from dataclasses import dataclass, field
from pathlib import Path

import yaml
from mcap.reader import make_reader

from strip_bag.bagreader import BagError, FileContents, ScanReport, open_bag, scan_file
from strip_bag.bagwriter import BagWriter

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
    """Rewrites every readable message of `source` into the bag folder `output`, through
    the recorder's writer (bagwriter.BagWriter): one file per source file."""
    bag = open_bag(source)
    output = Path(output) if output else _default_output(Path(source))
    if output.exists():
        raise BagError(f'{output} exists already; choose another --output')
    result = RecoverReport(Path(source), output)
    writer = BagWriter(output, compression='zstd', chunk_interval_s=math.inf)
    writer.custom_data.update((bag.metadata or {}).get('custom_data') or {})
    topic_ids: dict[tuple, int] = {}
    attachments = set()
    try:
        for index, path in enumerate(bag.files):
            if index and writer.files[-1]['count']:
                writer.start_file()
            report = ScanReport(path)
            result.reports.append(report)
            contents = FileContents()
            for channel, message in scan_file(path, contents, report):
                schema = contents.schemas.get(channel.schema_id)
                key = (channel.topic, schema.name if schema else '')
                if key not in topic_ids:
                    topic_ids[key] = writer.add_topic(
                        channel.topic, key[1], _qos_list(channel.metadata),
                        schema=(schema.encoding, schema.data) if schema else ('', b''),
                        type_hash=channel.metadata.get('topic_type_hash', ''))
                writer.write(topic_ids[key], message.log_time, message.data,
                             message.publish_time)
                result.written += 1
            for attachment in contents.attachments:
                if attachment.name not in attachments:  # the writer repeats it in later files
                    attachments.add(attachment.name)
                    writer.add_attachment(attachment.name, attachment.data,
                                          attachment.media_type)
            for metadata in contents.metadata:
                if metadata.name != 'rosbag2':  # the writer writes its own
                    writer.add_metadata(metadata.name, dict(metadata.metadata))
    finally:
        writer.close()
    if result.written == 0:
        shutil.rmtree(output)
        result.output = None
        result.errors.append(f'no readable message in {source}: nothing to recover '
                             '(not an MCAP recording, or damaged beyond its first chunk)')
        return result
    if bag.path.is_dir():
        for side in SIDE_FILES:
            if (bag.path / side).is_file():
                shutil.copyfile(bag.path / side, output / side)
    _verify(result, output, [output / f['path'] for f in writer.files])
    return result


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
