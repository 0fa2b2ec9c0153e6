"""CDR (little endian) of sensor_msgs/JointState with fixed names and array lengths,
written without building a message object (no rclpy here).

The plant publishes these bytes (rclpy's ``Publisher.publish`` takes serialized bytes) and
``strip-line simulate`` writes blocks of them into its bag: building a JointState object
(five name strings, ``tolist()`` of the arrays) and converting it cost more than the rest
of a publication.
"""

from __future__ import annotations

import struct

import numpy as np

CDR_LE = b'\x00\x01\x00\x00'
_STAMP = struct.Struct('<iI')


def _align(n: int, a: int) -> int:
    return (n + a - 1) // a * a


class JointStateBlock:
    """The layout is computed once; one message is the template with its stamp and values
    written in (:meth:`one`), a block of messages a numpy array of templates
    (:meth:`encode`).  Padding is zero; the header's frame_id is empty."""

    def __init__(self, names, n_position: int, n_velocity: int, n_effort: int):
        body = bytearray(8)  # stamp sec, nanosec
        body += struct.pack('<I', 1) + b'\x00'  # frame_id ''
        body += b'\x00' * (_align(len(body), 4) - len(body))
        body += struct.pack('<I', len(names))
        for name in names:
            body += b'\x00' * (_align(len(body), 4) - len(body))
            raw = name.encode() + b'\x00'
            body += struct.pack('<I', len(raw)) + raw
        self.offsets = []
        for count in (n_position, n_velocity, n_effort):
            body += b'\x00' * (_align(len(body), 4) - len(body))
            body += struct.pack('<I', count)
            if count:
                body += b'\x00' * (_align(len(body), 8) - len(body))
            self.offsets.append(len(body) + 4)
            body += b'\x00' * (8 * count)
        self.counts = (n_position, n_velocity, n_effort)
        self._template = CDR_LE + bytes(body)
        self.template = np.frombuffer(self._template, dtype=np.uint8)
        self.size = self.template.size

    def one(self, stamp_ns: int, position=None, velocity=None, effort=None) -> bytes:
        """One message stamped ``stamp_ns`` [ns]; each array given must have its length."""
        buf = bytearray(self._template)
        _STAMP.pack_into(buf, 4, *divmod(int(stamp_ns), 1_000_000_000))
        for values, off, count in zip((position, velocity, effort), self.offsets, self.counts):
            if count:
                raw = np.asarray(values, dtype='<f8').tobytes()
                if len(raw) != 8 * count:
                    raise ValueError(f'expected {count} values, got {len(raw) // 8}')
                buf[off:off + 8 * count] = raw
        return bytes(buf)

    def encode(self, stamps_ns: np.ndarray, position=None, velocity=None, effort=None):
        """(n, size) uint8 array: one message per row."""
        n = len(stamps_ns)
        out = np.tile(self.template, (n, 1))
        stamps_ns = np.asarray(stamps_ns, dtype=np.int64)
        out[:, 4:8] = (stamps_ns // 1_000_000_000).astype('<i4').view(np.uint8).reshape(n, 4)
        out[:, 8:12] = (stamps_ns % 1_000_000_000).astype('<u4').view(np.uint8).reshape(n, 4)
        for values, off, count in zip((position, velocity, effort), self.offsets, self.counts):
            if count:
                raw = np.ascontiguousarray(values, dtype='<f8').view(np.uint8)
                out[:, off:off + 8 * count] = raw.reshape(n, 8 * count)
        return out
