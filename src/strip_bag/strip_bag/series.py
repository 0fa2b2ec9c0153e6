"""Time series of a recorded session, extracted from the CDR bytes (no rclpy).

JointState (1 kHz streams) is decoded by a small dedicated CDR parser (about ten times
faster than a generic decoder); every other type by `mcap_ros2`'s decoder from the
schema stored in the file.  Times: JointState samples keep their header stamp (the sample
time, simulated in lockstep mode); messages without a stamp get their receive time mapped
onto the sample-time axis through the (receive time, stamp) pairs of the densest stamped
stream, so that every series shares one axis.
"""

import struct
from collections import defaultdict
from dataclasses import dataclass, field

import numpy as np

from strip_bag.bagreader import Exclude, FileContents, iter_bag, read_summary
from strip_ros_common import topics

NOT_ANALYSED = (topics.CLOCK, '/rosout', topics.FORCE_APPLIED)

_U32 = struct.Struct('<I')
_TIME = struct.Struct('<iI')


class CdrError(ValueError):
    pass


def _align(offset, n):
    return (offset + n - 1) // n * n


def decode_joint_state(data: bytes):
    """(stamp_ns, frame_id, names, position, velocity, effort) of a JointState in CDR LE."""
    if len(data) < 8 or data[1] != 0x01:
        raise CdrError('not little-endian CDR')
    buf = memoryview(data)[4:]
    sec, nsec = _TIME.unpack_from(buf, 0)
    off = 8
    (n,) = _U32.unpack_from(buf, off)
    frame_id = bytes(buf[off + 4:off + 4 + n - 1]).decode() if n else ''
    off = _align(off + 4 + n, 4)
    (count,) = _U32.unpack_from(buf, off)
    off += 4
    names = []
    for _ in range(count):
        off = _align(off, 4)
        (n,) = _U32.unpack_from(buf, off)
        names.append(bytes(buf[off + 4:off + 4 + n - 1]).decode())
        off += 4 + n
    arrays = []
    for _ in range(3):
        off = _align(off, 4)
        (count,) = _U32.unpack_from(buf, off)
        off += 4
        if count:
            off = _align(off, 8)
        end = off + 8 * count
        if end > len(buf):
            raise CdrError('JointState array runs past the message')
        arrays.append(np.frombuffer(buf[off:end], dtype='<f8').copy())
        off = end
    return sec * 10**9 + nsec, frame_id, names, arrays[0], arrays[1], arrays[2]


@dataclass
class JointSeries:
    """One JointState topic: stamps [ns], receive times [ns], values per joint name."""
    stamps: list = field(default_factory=list)
    log_times: list = field(default_factory=list)
    position: dict = field(default_factory=lambda: defaultdict(dict))
    effort: dict = field(default_factory=lambda: defaultdict(dict))
    velocity: dict = field(default_factory=lambda: defaultdict(dict))

    def add(self, log_time, stamp, names, position, velocity, effort):
        i = len(self.stamps)
        self.stamps.append(stamp)
        self.log_times.append(log_time)
        for store, values in ((self.position, position), (self.velocity, velocity),
                              (self.effort, effort)):
            for name, value in zip(names, values):
                store[name][i] = value

    def matrix(self, kind: str, names: list) -> np.ndarray:
        """(n_samples, len(names)) array; NaN where a sample lacks a name."""
        store = getattr(self, kind)
        out = np.full((len(self.stamps), len(names)), np.nan)
        for j, name in enumerate(names):
            entries = store.get(name, {})
            if entries:
                idx = np.fromiter(entries.keys(), int, len(entries))
                out[idx, j] = np.fromiter(entries.values(), float, len(entries))
        return out


@dataclass
class Recording:
    """Everything analyze needs from a bag."""
    joints: dict = field(default_factory=lambda: defaultdict(JointSeries))
    scalars: dict = field(default_factory=lambda: defaultdict(list))  # topic -> [(log, v)]
    events: list = field(default_factory=list)  # (log_ns, source, level, name, message, kv)
    parameters: list = field(default_factory=list)  # (log_ns, node, name, value)
    attachments: dict = field(default_factory=dict)
    reports: list = field(default_factory=list)
    counts: dict = field(default_factory=lambda: defaultdict(int))
    undecodable: dict = field(default_factory=lambda: defaultdict(int))


def _parameter_value(value):
    """The Python value of an rcl_interfaces/ParameterValue (None for unset)."""
    kinds = {1: 'bool_value', 2: 'integer_value', 3: 'double_value', 4: 'string_value',
             5: 'byte_array_value', 6: 'bool_array_value', 7: 'integer_array_value',
             8: 'double_array_value', 9: 'string_array_value'}
    attr = kinds.get(value.type)
    if attr is None:
        return None
    v = getattr(value, attr)
    return v if isinstance(v, (str, bool, int, float)) else list(v)


def _key_values(values) -> dict:
    return {kv.key: kv.value for kv in values}


def load_recording(bag, progress=None) -> Recording:
    """Reads the session's streams from a bag (see the module docstring)."""
    from mcap_ros2.decoder import DecoderFactory
    rec = Recording()
    factory = DecoderFactory()
    decoders = {}
    contents: list[FileContents] = []
    skip = set(NOT_ANALYSED)
    summaries = [read_summary(f) for f in bag.files]
    if all(s is not None for s in summaries) and any(
            c.topic == topics.DISPLACEMENT_TRUE for s in summaries
            for c in s.channels.values()):
        skip.add(topics.GAPS)  # the truth is there: the gaps are not needed
    for m in iter_bag(bag, topics=Exclude(skip), reports=rec.reports, contents=contents):
        rec.counts[m.topic] += 1
        if progress is not None:
            progress.update(1)
        try:
            if m.type == 'sensor_msgs/msg/JointState':
                stamp, _, names, pos, vel, eff = decode_joint_state(m.data)
                rec.joints[m.topic].add(m.log_time, stamp, names, pos, vel, eff)
                continue
            msg = _decode(m, contents[-1], factory, decoders)
        except Exception:  # noqa: BLE001 - a message that does not decode is counted
            rec.undecodable[m.topic] += 1
            continue
        _take_decoded(rec, m, msg)
    for c in contents:
        for a in c.attachments:
            rec.attachments.setdefault(a.name, bytes(a.data))
    return rec


def _decode(m, contents, factory, decoders):
    key = (id(contents), m.topic, m.type)
    decoder = decoders.get(key)
    if decoder is None:
        schema = next((s for s in contents.schemas.values() if s.name == m.type), None)
        if schema is None:
            raise CdrError(f'no schema for {m.type}')
        decoder = factory.decoder_for('cdr', schema)
        decoders[key] = decoder
    return decoder(m.data)


def _take_decoded(rec, m, msg):
    if m.type in ('std_msgs/msg/Float64', 'std_msgs/msg/Float32'):
        rec.scalars[m.topic].append((m.log_time, float(msg.data)))
    elif m.type == 'std_msgs/msg/Float64MultiArray':
        rec.scalars[m.topic].append((m.log_time, list(msg.data)))
    elif m.type == 'diagnostic_msgs/msg/DiagnosticArray':
        for s in msg.status:
            rec.events.append((m.log_time, m.topic, int(s.level), s.name, s.message,
                               _key_values(s.values)))
    elif m.type == 'diagnostic_msgs/msg/DiagnosticStatus':
        rec.events.append((m.log_time, m.topic, int(msg.level), msg.name, msg.message,
                           _key_values(msg.values)))
    elif m.type == 'rcl_interfaces/msg/ParameterEvent':
        for p in list(msg.new_parameters) + list(msg.changed_parameters):
            rec.parameters.append((m.log_time, msg.node, p.name, _parameter_value(p.value)))
    elif hasattr(msg, 'values') and isinstance(getattr(msg, 'values'), list):
        try:
            kv = _key_values(msg.values)
        except AttributeError:
            return
        rec.events.append((m.log_time, m.topic, int(getattr(msg, 'level', 0) or 0),
                           getattr(msg, 'name', m.topic), getattr(msg, 'message', ''), kv))


def time_map(rec: Recording):
    """A function log_time [ns] -> sample time [s from the first sample] and t0 [ns].

    Uses the densest stamped stream; without one, receive time from the first message.
    """
    best = max(rec.joints.values(), key=lambda s: len(s.stamps), default=None)
    if best is None or len(best.stamps) < 2:
        logs = [t for s in rec.scalars.values() for t, _ in s] + [e[0] for e in rec.events]
        t0 = min(logs) if logs else 0
        return (lambda log: (np.asarray(log, float) - t0) * 1e-9), t0
    logs = np.asarray(best.log_times, float)
    stamps = np.asarray(best.stamps, float)
    order = np.argsort(logs, kind='stable')
    logs, stamps = logs[order], np.maximum.accumulate(stamps[order])
    t0 = float(np.min(best.stamps))

    def to_sample_time(log):
        log = np.asarray(log, float)
        t = np.interp(log, logs, stamps)
        # outside the stamped span: extrapolate at wall speed
        t = np.where(log < logs[0], stamps[0] + (log - logs[0]), t)
        t = np.where(log > logs[-1], stamps[-1] + (log - logs[-1]), t)
        return (t - t0) * 1e-9
    return to_sample_time, t0
