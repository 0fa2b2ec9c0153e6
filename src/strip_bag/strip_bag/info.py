"""`strip-bag info`: duration, topics, types, counts, rates, size and compression (no rclpy).

A complete file is summarised from its own summary section (fast); a damaged one is
scanned record by record and the damage is reported.
"""

from collections import defaultdict
from dataclasses import dataclass, field

from strip_bag.bagreader import (
    Bag,
    BagError,
    FileContents,
    ScanReport,
    describe_damage,
    open_bag,
    read_summary,
    scan_file,
)

EXACT_SCAN_BYTES = 64 << 20
"""Files up to this size are scanned for exact per-topic rates; larger ones use the
file's summary (counts exact, rates from chunk time spans, marked '~')."""


@dataclass
class TopicStats:
    type: str
    count: int = 0
    first_ns: int | None = None
    last_ns: int | None = None

    @property
    def rate_hz(self) -> float:
        if self.count < 2 or self.first_ns is None or self.last_ns <= self.first_ns:
            return 0.0
        return (self.count - 1) / ((self.last_ns - self.first_ns) * 1e-9)


@dataclass
class BagInfo:
    bag: Bag
    size_bytes: int = 0
    start_ns: int | None = None
    end_ns: int | None = None
    messages: int = 0
    chunks: int = 0
    compression: set = field(default_factory=set)
    topics: dict = field(default_factory=dict)
    attachments: list = field(default_factory=list)
    metadata_names: list = field(default_factory=list)
    reports: list = field(default_factory=list)
    approximate_rates: bool = False

    @property
    def duration_s(self) -> float:
        if self.start_ns is None:
            return 0.0
        return (self.end_ns - self.start_ns) * 1e-9


def _span(info, start, end):
    info.start_ns = start if info.start_ns is None else min(info.start_ns, start)
    info.end_ns = end if info.end_ns is None else max(info.end_ns, end)


def bag_info(path) -> BagInfo:
    """Gathers BagInfo for a bag folder or .mcap file."""
    bag = open_bag(path)
    info = BagInfo(bag)
    per_topic = defaultdict(lambda: None)
    for file in bag.files:
        info.size_bytes += file.stat().st_size
        summary = read_summary(file) if file.stat().st_size > EXACT_SCAN_BYTES else None
        if summary is not None:
            info.approximate_rates = True
            _from_summary(info, summary, per_topic)
            continue
        report = ScanReport(file)
        info.reports.append(report)
        contents = FileContents()
        for channel, message in scan_file(file, contents, report):
            schema = contents.schemas.get(channel.schema_id)
            stats = info.topics.setdefault(channel.topic,
                                           TopicStats(schema.name if schema else '?'))
            stats.count += 1
            t = message.log_time
            stats.first_ns = t if stats.first_ns is None else min(stats.first_ns, t)
            stats.last_ns = t if stats.last_ns is None else max(stats.last_ns, t)
            _span(info, t, t)
            info.messages += 1
        for channel in contents.channels.values():
            schema = contents.schemas.get(channel.schema_id)
            info.topics.setdefault(channel.topic, TopicStats(schema.name if schema else '?'))
        if not contents.channels and report.problems and 'MCAP magic' in report.problems[0]:
            raise BagError(f'{file} is not an MCAP recording (no MCAP magic bytes, '
                           'no readable record)')
        info.chunks += report.chunks
        info.compression |= report.compression
        info.attachments += [a.name for a in contents.attachments]
        info.metadata_names += [m.name for m in contents.metadata]
    return info


def _from_summary(info, summary, per_topic):
    stats = summary.statistics
    info.messages += stats.message_count
    info.chunks += stats.chunk_count
    if stats.message_count:
        _span(info, stats.message_start_time, stats.message_end_time)
    info.compression |= {c.compression or 'none' for c in summary.chunk_indexes}
    # per-channel first/last times from the chunk indexes (a bound, exact enough for rates)
    spans = {}
    for index in summary.chunk_indexes:
        for channel_id in index.message_index_offsets:
            lo, hi = spans.get(channel_id, (index.message_start_time, index.message_end_time))
            spans[channel_id] = (min(lo, index.message_start_time),
                                 max(hi, index.message_end_time))
    for channel_id, channel in summary.channels.items():
        schema = summary.schemas.get(channel.schema_id)
        topic = info.topics.setdefault(channel.topic, TopicStats(schema.name if schema else '?'))
        count = stats.channel_message_counts.get(channel_id, 0)
        topic.count += count
        if count and channel_id in spans:
            lo, hi = spans[channel_id]
            topic.first_ns = lo if topic.first_ns is None else min(topic.first_ns, lo)
            topic.last_ns = hi if topic.last_ns is None else max(topic.last_ns, hi)
    info.attachments += [a.name for a in summary.attachment_indexes]
    info.metadata_names += [m.name for m in summary.metadata_indexes]


def _human_bytes(n: float) -> str:
    for unit in ('B', 'KiB', 'MiB', 'GiB'):
        if n < 1024 or unit == 'GiB':
            return f'{n:.1f} {unit}' if unit != 'B' else f'{int(n)} B'
        n /= 1024
    return f'{n:.1f} GiB'


def format_info(info: BagInfo) -> str:
    """The text `strip-bag info` prints."""
    import datetime
    start = ('-' if info.start_ns is None else datetime.datetime.fromtimestamp(
        info.start_ns * 1e-9, datetime.timezone.utc).strftime('%Y-%m-%d %H:%M:%S.%f UTC'))
    lines = [f'Bag:          {info.bag.path}',
             f'Files:        {", ".join(f.name for f in info.bag.files)}',
             f'Size:         {_human_bytes(info.size_bytes)}',
             f'Storage:      mcap, chunk compression {", ".join(sorted(info.compression)) or "-"}'
             f', {info.chunks} chunks',
             f'Duration:     {info.duration_s:.3f} s',
             f'Start:        {start}',
             f'Messages:     {info.messages}']
    if info.attachments:
        lines.append(f'Attachments:  {", ".join(info.attachments)}')
    if info.metadata_names:
        lines.append(f'Metadata:     {", ".join(sorted(set(info.metadata_names)))}')
    if info.bag.metadata_problem:
        lines.append(f'Warning:      {info.bag.metadata_problem}')
    lines.append('Topics:')
    width = max([len(t) for t in info.topics] + [5])
    type_width = max([len(s.type) for s in info.topics.values()] + [4])
    approx = '~' if info.approximate_rates else ' '
    for name in sorted(info.topics):
        s = info.topics[name]
        lines.append(f'  {name:<{width}}  {s.type:<{type_width}}  {s.count:>9} msgs  '
                     f'{approx}{s.rate_hz:>9.1f} Hz')
    damage = describe_damage(info.reports)
    if damage:
        lines.append('Damage:')
        lines += ['  ' + line for line in damage.splitlines()]
    return '\n'.join(lines)
