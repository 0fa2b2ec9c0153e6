"""Reading bags, damaged ones included (no rclpy).

A bag is a folder (metadata.yaml + *.mcap) or one .mcap file.  An intact file is read
through the mcap indexed reader (its summary and chunk index); `scan_file` walks the
records of an MCAP file itself instead of trusting its summary, so that a file cut
mid-chunk (recorder killed), with garbage bytes inside, or without its index still gives
every intact chunk (`iter_bag` uses it for a file without summary and index, `strip-bag
recover` for every file): a record that does not parse, or a chunk whose decompression
or CRC fails, is reported and the scan resynchronises on the next plausible record.
"""

import mmap
import re
import struct
import zlib
from dataclasses import dataclass, field
from io import BytesIO
from pathlib import Path

import yaml
from mcap.data_stream import ReadDataStream
from mcap.exceptions import McapError
from mcap.opcode import Opcode
from mcap.reader import make_reader
from mcap.records import (
    Attachment,
    Channel,
    Chunk,
    DataEnd,
    Footer,
    Header,
    Message,
    Metadata,
    Schema,
)
from mcap.stream_reader import get_chunk_data_stream

MAGIC = b'\x89MCAP0\r\n'
OPCODES = {int(o) for o in Opcode}
# Records a resynchronising scan may restart on (they are what the data section holds).
# Bare messages and message indexes are too weakly checkable to restart on: a false match
# inside garbage would inject junk.  Chunks carry a CRC; the others are checked by content.
RESYNC_OPCODES = {Opcode.CHUNK, Opcode.SCHEMA, Opcode.CHANNEL, Opcode.ATTACHMENT,
                  Opcode.METADATA}
SCHEMA_ENCODINGS = {'ros2msg', 'ros2idl', 'ros1msg', 'jsonschema', 'protobuf', 'flatbuffer',
                    'omgidl', ''}
MESSAGE_ENCODINGS = {'cdr', 'ros1', 'json', 'protobuf', 'flatbuffer', 'cbor', 'msgpack'}
_RESYNC_RE = re.compile(b'[' + b''.join(bytes([o]) for o in sorted(RESYNC_OPCODES)) + b']')
_HEADER = struct.Struct('<BQ')
MAX_PROBLEMS = 20


SKIPPED = object()
"""Stands for a message of an unwanted channel inside a chunk (not parsed)."""


class BagError(Exception):
    """A bag that cannot be read at all (missing, empty, not MCAP): one clear sentence."""


@dataclass
class ScanReport:
    """What a scan of one file found."""
    path: Path
    size: int = 0
    complete: bool = False  # footer reached without any problem
    has_footer: bool = False
    chunks: int = 0
    bad_chunks: int = 0
    bytes_skipped: int = 0
    messages: int = 0
    orphan_messages: int = 0  # messages whose channel was lost
    compression: set = field(default_factory=set)
    problems: list = field(default_factory=list)

    def problem(self, text):
        if len(self.problems) < MAX_PROBLEMS:
            self.problems.append(text)
        elif len(self.problems) == MAX_PROBLEMS:
            self.problems.append('... (more problems not listed)')

    @property
    def damaged(self) -> bool:
        return bool(self.problems) or not self.has_footer


@dataclass
class Bag:
    """A bag on disk: its folder (or None), its .mcap files and its metadata.yaml (or None)."""
    path: Path
    files: list
    metadata: dict | None = None
    metadata_problem: str | None = None


def open_bag(path) -> Bag:
    """Finds the .mcap files of a bag folder or file; BagError when there is nothing to read."""
    path = Path(path)
    if not path.exists():
        raise BagError(f'{path} does not exist')
    if path.is_file():
        if path.stat().st_size == 0:
            raise BagError(f'{path} is empty')
        return Bag(path, [path], None)
    metadata, problem = None, None
    meta_path = path / 'metadata.yaml'
    if meta_path.is_file():
        try:
            metadata = yaml.safe_load(meta_path.read_text())['rosbag2_bagfile_information']
        except (yaml.YAMLError, KeyError, TypeError, UnicodeDecodeError) as exc:
            problem = f'metadata.yaml unreadable ({type(exc).__name__}); using the .mcap files'
    # a split set: the files metadata.yaml names and any it does not know yet (the split
    # a killed recorder was writing), in split order; splits deleted by retention are gone
    files = []
    if metadata:
        files = [path / f for f in metadata.get('relative_file_paths', [])
                 if (path / f).is_file()]
    files = sorted(set(files) | set(path.glob('*.mcap')), key=_split_index)
    if not files:
        raise BagError(f'{path} holds no .mcap file (not a bag folder, or an empty bag)')
    if all(f.stat().st_size == 0 for f in files):
        raise BagError(f'{path}: every .mcap file is empty')
    return Bag(path, files, metadata, problem)


def _split_index(path: Path):
    stem = path.stem
    tail = stem.rsplit('_', 1)[-1]
    return (stem.rsplit('_', 1)[0], int(tail) if tail.isdigit() else -1, stem)


@dataclass
class FileContents:
    """Records of one file in file order (schemas/channels deduplicated by id)."""
    schemas: dict = field(default_factory=dict)
    channels: dict = field(default_factory=dict)
    attachments: list = field(default_factory=list)
    metadata: list = field(default_factory=list)
    header: Header | None = None


def _read(cls, content: bytes, *extra):
    return cls.read(ReadDataStream(BytesIO(content)), *extra)


def _chunk_records(chunk: Chunk, skip_channels=frozenset()):
    """Records inside a chunk; raises on a bad decompression or CRC.

    Messages of channels in `skip_channels` are not parsed (yielded as SKIPPED).
    """
    stream, length = get_chunk_data_stream(chunk, validate_crc=True)
    while stream.count < length:
        opcode = stream.read1()
        rec_len = stream.read8()
        if opcode == Opcode.MESSAGE:
            if skip_channels:
                content = stream.read(rec_len)
                if struct.unpack_from('<H', content)[0] in skip_channels:
                    yield SKIPPED
                    continue
                yield _read(Message, content, rec_len)
                continue
            yield Message.read(stream, rec_len)
        elif opcode == Opcode.CHANNEL:
            yield Channel.read(stream)
        elif opcode == Opcode.SCHEMA:
            yield Schema.read(stream)
        else:
            stream.read(rec_len)


def _parse(opcode: int, content: bytes, skip_channels=frozenset()):
    if opcode == Opcode.CHUNK:
        chunk = _read(Chunk, content)
        if chunk.compression not in ('', 'zstd', 'lz4'):
            raise ValueError(f'unknown compression {chunk.compression!r}')
        return chunk, list(_chunk_records(chunk, skip_channels))
    table = {Opcode.SCHEMA: Schema, Opcode.CHANNEL: Channel, Opcode.ATTACHMENT: Attachment,
             Opcode.METADATA: Metadata, Opcode.DATA_END: DataEnd, Opcode.FOOTER: Footer,
             Opcode.HEADER: Header}
    if opcode == Opcode.MESSAGE:
        return _read(Message, content, len(content)), None
    if opcode in table:
        return _read(table[opcode], content), None
    return None, None  # index and statistics records: not needed, rebuilt on recovery


def _plausible(data, pos: int, n: int):
    """(record, inner, end) if a valid record starts at pos, else None."""
    if n - pos < 9:
        return None
    opcode, length = _HEADER.unpack_from(data, pos)
    end = pos + 9 + length
    if opcode not in RESYNC_OPCODES or end > n:
        return None
    if end < n and data[end] not in OPCODES:
        return None
    try:
        record, inner = _parse(opcode, bytes(data[pos + 9:end]))
    except Exception:  # noqa: BLE001 - any parse failure means "not a record here"
        return None
    if not _believable(record):
        return None
    return record, inner, end


def _printable(text) -> bool:
    return isinstance(text, str) and 0 < len(text) < 1000 and text.isprintable()


def _believable(record) -> bool:
    """Content checks for a record found by resynchronisation (chunks passed their CRC)."""
    if isinstance(record, Chunk):
        return record.uncompressed_crc != 0 or record.compression == ''
    if isinstance(record, Schema):
        return _printable(record.name) and record.encoding in SCHEMA_ENCODINGS
    if isinstance(record, Channel):
        return (record.topic.startswith('/') and _printable(record.topic)
                and record.message_encoding in MESSAGE_ENCODINGS)
    if isinstance(record, (Metadata, Attachment)):
        return _printable(record.name)
    return False


def scan_file(path, contents: FileContents | None = None, report: ScanReport | None = None,
              topics=None):
    """Yields (channel, message) of every readable message of one MCAP file, in file order.

    `topics` (a set, or an Exclude) selects topics; `contents` collects schemas,
    channels, attachments and metadata as they are met;
    `report` collects problems.  Never raises on damage, only on a file it cannot open.
    """
    path = Path(path)
    contents = contents if contents is not None else FileContents()
    report = report if report is not None else ScanReport(path)
    try:
        handle = open(path, 'rb')
    except OSError as exc:
        raise BagError(f'cannot open {path}: {exc.strerror or exc}') from None
    with handle:
        report.size = n = path.stat().st_size
        if n == 0:
            report.problem('the file is empty')
            return
        data = mmap.mmap(handle.fileno(), 0, access=mmap.ACCESS_READ)
        try:
            yield from _scan(data, n, contents, report, topics)
        finally:
            data.close()


class Exclude:
    """A topic filter 'every topic except these' (for scan_file's `topics`)."""

    def __init__(self, topics):
        self.topics = frozenset(topics)

    def __contains__(self, topic):
        return topic not in self.topics


def _skip_set(contents, topics):
    if topics is None:
        return frozenset()
    return frozenset(cid for cid, c in contents.channels.items() if c.topic not in topics)


def _scan(data, n, contents, report, topics):
    pos = 0
    if data[:8] == MAGIC:
        pos = 8
    else:
        report.problem('the file does not start with the MCAP magic bytes')
    while pos < n:
        if n - pos < 9:
            report.problem(f'file ends inside a record header at byte {pos} of {n}')
            report.bytes_skipped += n - pos
            break
        opcode, length = _HEADER.unpack_from(data, pos)
        end = pos + 9 + length
        parsed = None
        if opcode in OPCODES and end <= n:
            try:
                parsed = _parse(opcode, bytes(data[pos + 9:end]), _skip_set(contents, topics))
            except Exception as exc:  # noqa: BLE001 - reported, then resynchronised
                if opcode == Opcode.CHUNK:
                    report.bad_chunks += 1
                report.problem(f'bad {Opcode(opcode).name.lower()} record at byte {pos}: '
                               f'{type(exc).__name__}')
        elif opcode in OPCODES and length < n:
            report.problem(f'file cut inside a {Opcode(opcode).name.lower()} record at byte '
                           f'{pos}: {end - n} bytes missing (recorder killed or copy cut)')
            if opcode == Opcode.CHUNK:
                report.bad_chunks += 1
        else:
            report.problem(f'garbage at byte {pos} (opcode 0x{opcode:02x})')
        if parsed is None:
            found = _resync(data, pos + 1, n)
            if found is None:
                report.bytes_skipped += n - pos
                break
            new_pos, record, inner, end = found
            report.bytes_skipped += new_pos - pos
            report.problem(f'resumed at byte {new_pos} after skipping {new_pos - pos} bytes')
            opcode = data[new_pos]
            parsed = (record, inner)
        pos = end
        record, inner = parsed
        if opcode == Opcode.FOOTER:
            report.has_footer = True
            break
        yield from _take(record, inner, contents, report, topics)
    report.complete = report.has_footer and not report.problems


def _take(record, inner, contents, report, topics):
    if isinstance(record, Chunk):
        report.chunks += 1
        report.compression.add(record.compression or 'none')
        for sub in inner:
            yield from _take(sub, None, contents, report, topics)
    elif record is SKIPPED:  # a message of a channel not asked for
        report.messages += 1
    elif isinstance(record, Message):
        channel = contents.channels.get(record.channel_id)
        if channel is None:
            report.orphan_messages += 1
            return
        report.messages += 1
        if topics is None or channel.topic in topics:
            yield channel, record
    elif isinstance(record, Schema):
        contents.schemas.setdefault(record.id, record)
    elif isinstance(record, Channel):
        contents.channels.setdefault(record.id, record)
    elif isinstance(record, Attachment):
        contents.attachments.append(record)
    elif isinstance(record, Metadata):
        contents.metadata.append(record)
    elif isinstance(record, Header):
        contents.header = record


def _resync(data, start, n):
    for match in _RESYNC_RE.finditer(data, start):
        pos = match.start()
        found = _plausible(data, pos, n)
        if found is not None:
            return (pos,) + found
    return None


def read_summary(path):
    """The file's own summary (statistics, channels) if it is complete, else None."""
    try:
        with open(path, 'rb') as handle:
            summary = make_reader(handle).get_summary()
    except (McapError, OSError, struct.error, ValueError, KeyError, EOFError,
            zlib.error):
        return None
    except Exception:  # noqa: BLE001 - the mcap reader raises many kinds on bad files
        return None
    if summary is None or summary.statistics is None:
        return None
    return summary


@dataclass
class BagMessage:
    """One message: topic, 'pkg/msg/Type', receive time [ns], CDR bytes."""
    topic: str
    type: str
    log_time: int
    publish_time: int
    data: bytes


def iter_bag(bag: Bag, topics=None, reports=None, contents=None):
    """Yields BagMessage of every readable message of every file of the bag, file order.

    A complete file (summary and chunk index at its end) is read through the mcap indexed
    reader; any other through the resynchronising scan_file, which salvages what it can.
    """
    for path in bag.files:
        file_contents = FileContents()
        report = ScanReport(path)
        if reports is not None:
            reports.append(report)
        if contents is not None:
            contents.append(file_contents)
        for channel, message in _file_messages(path, file_contents, report, topics):
            schema = file_contents.schemas.get(channel.schema_id)
            type_name = schema.name if schema is not None else ''
            yield BagMessage(channel.topic, type_name, message.log_time, message.publish_time,
                             message.data)


def _file_messages(path, contents, report, topics):
    """The indexed reader for an intact file; should it fail inside (a chunk that does not
    decompress), the scan takes over after the messages already given (same file order)."""
    summary = read_summary(path)
    given = 0
    if summary is not None and summary.chunk_indexes:
        try:
            for item in _indexed_messages(path, summary, contents, report, topics):
                given += 1
                yield item
            return
        except Exception as exc:  # noqa: BLE001 - the mcap reader raises many kinds
            report.problem(f'the indexed reader failed after {given} messages '
                           f'({type(exc).__name__}); the rest of the file was scanned')
            report.has_footer = report.complete = False
            report.chunks = 0
            report.compression.clear()
    scanned = scan_file(path, FileContents() if given else contents, report, topics)
    for k, item in enumerate(scanned):
        if k >= given:
            yield item


def _indexed_messages(path, summary, contents, report, topics):
    """(channel, message) of an intact file, in file order, through the chunk index."""
    contents.schemas.update(summary.schemas)
    contents.channels.update(summary.channels)
    wanted = [c.topic for c in summary.channels.values()
              if topics is None or c.topic in topics]
    report.size = Path(path).stat().st_size
    report.chunks = len(summary.chunk_indexes)
    report.compression.update(i.compression or 'none' for i in summary.chunk_indexes)
    with open(path, 'rb') as handle:
        reader = make_reader(handle)
        contents.header = reader.get_header()
        contents.attachments.extend(reader.iter_attachments())
        contents.metadata.extend(reader.iter_metadata())
        if wanted:
            for _, channel, message in reader.iter_messages(topics=wanted,
                                                            log_time_order=False):
                yield channel, message
    report.messages = summary.statistics.message_count
    report.has_footer = report.complete = True


def describe_damage(reports) -> str:
    """One paragraph about damaged files, '' when every file is intact."""
    lines = []
    for r in reports:
        if not r.damaged:
            continue
        what = '; '.join(r.problems[:3]) if r.problems else 'no summary or index at the end'
        lines.append(f'{r.path.name}: damaged ({what}); {r.messages} messages readable, '
                     f'{r.bad_chunks} chunk(s) lost, {r.orphan_messages} message(s) without '
                     f'channel. Run `strip-bag recover` for a clean copy.')
    return '\n'.join(lines)
