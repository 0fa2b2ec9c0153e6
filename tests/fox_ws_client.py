"""A plain Foxglove WebSocket protocol client for the tests (websockets, no app), and an
independent CDR decoder (rosbags) built from the schema text the server advertises.

Protocol (foxglove.sdk.v1): the server sends JSON `serverInfo` and `advertise` first; the
client sends `{"op": "subscribe", "subscriptions": [{"id": N, "channelId": C}]}`; each
data frame is binary: opcode 0x01, subscription id (uint32 LE), log time (uint64 LE, ns),
then the message payload (here raw CDR).
"""

from __future__ import annotations

import base64
import dataclasses
import json
import os
import socket
import struct
import threading
import time

SUBPROTOCOL = 'foxglove.sdk.v1'
OLD_SUBPROTOCOL = 'foxglove.websocket.v1'
SEPARATOR = '=' * 80


def free_port() -> int:
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def typestore_for(schema_name: str, schema_text: str):
    """A rosbags typestore knowing exactly the types of one ros2msg schema text."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore
    store = get_typestore(Stores.EMPTY)
    sections = schema_text.split('\n' + SEPARATOR + '\n')
    types = dict(get_types_from_msg(sections[0], schema_name))
    for section in sections[1:]:
        header, _, body = section.partition('\n')
        assert header.startswith('MSG: '), header
        pkg, name = header[5:].strip().split('/')
        types.update(get_types_from_msg(body, f'{pkg}/msg/{name}'))
    store.register(types)
    return store


def plain(value):
    """A rosbags message as nested dicts/lists of Python scalars (comparable)."""
    if dataclasses.is_dataclass(value):
        return {f.name: plain(getattr(value, f.name)) for f in dataclasses.fields(value)
                if f.name != '__msgtype__'}
    if hasattr(value, 'tolist'):
        return value.tolist()
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    return value


class FoxgloveClient:
    """Connects, reads serverInfo and advertisements, subscribes, collects data frames."""

    def __init__(self, url: str, subprotocols=(SUBPROTOCOL,), timeout_s: float = 10.0):
        from websockets.sync.client import connect
        self.ws = connect(url, subprotocols=list(subprotocols), max_size=None,
                          open_timeout=timeout_s).__enter__()
        self.server_info = None
        self.channels: dict[int, dict] = {}
        self.subscriptions: dict[int, int] = {}  # subscription id -> channel id
        self.messages: list[tuple[str, int, bytes]] = []  # (topic, log time, payload)
        self.other_binary: list[bytes] = []  # non-data binary messages (time, states)
        self.json: list[dict] = []
        self._stop = threading.Event()
        self._thread = None

    def _handle(self, frame) -> None:
        if isinstance(frame, str):
            msg = json.loads(frame)
            self.json.append(msg)
            if msg['op'] == 'serverInfo':
                self.server_info = msg
            elif msg['op'] == 'advertise':
                for c in msg['channels']:
                    self.channels[c['id']] = c
            elif msg['op'] == 'unadvertise':
                for cid in msg['channelIds']:
                    self.channels.pop(cid, None)
            return
        if frame[0] == 0x01:
            sub_id, log_time = struct.unpack_from('<IQ', frame, 1)
            cid = self.subscriptions.get(sub_id)
            if cid is not None:
                self.messages.append((self.channels[cid]['topic'], log_time, frame[13:]))
        else:
            self.other_binary.append(bytes(frame))

    def pump(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            try:
                self._handle(self.ws.recv(timeout=max(0.01, end - time.monotonic())))
            except TimeoutError:
                return

    def wait_for_topics(self, topics, timeout_s: float = 30.0) -> dict[str, dict]:
        """Reads until every topic is advertised; returns topic -> channel."""
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            have = {c['topic'] for c in self.channels.values()}
            if set(topics) <= have and self.server_info is not None:
                break
            self.pump(0.2)
        by_topic = {c['topic']: c for c in self.channels.values()}
        missing = set(topics) - set(by_topic)
        assert not missing, f'not advertised within {timeout_s:g} s: {sorted(missing)}'
        return by_topic

    def subscribe(self, topics=None) -> None:
        """Subscribes to these topics (all advertised ones for None) in one request."""
        subs = []
        for cid, c in self.channels.items():
            if topics is None or c['topic'] in topics:
                sub_id = len(self.subscriptions) + 1
                self.subscriptions[sub_id] = cid
                subs.append({'id': sub_id, 'channelId': cid})
        self.ws.send(json.dumps({'op': 'subscribe', 'subscriptions': subs}))

    def start(self) -> None:
        """Collects in a thread until stop()."""
        def loop():
            while not self._stop.is_set():
                try:
                    self._handle(self.ws.recv(timeout=0.2))
                except TimeoutError:
                    continue
                except Exception:  # noqa: BLE001 - closed by the server at the end
                    return
        self._thread = threading.Thread(target=loop, daemon=True)
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=5)
        self.close()

    def close(self) -> None:
        try:
            self.ws.close()
        except Exception:  # noqa: BLE001
            pass

    def by_topic(self, topic: str) -> list[tuple[int, bytes]]:
        return [(t, data) for tp, t, data in self.messages if tp == topic]


class StalledClient:
    """A raw-socket client that does the handshake, subscribes to every channel and then
    never reads again (its receive buffer kept small), until close()."""

    def __init__(self, host: str, port: int, settle_s: float = 2.0):
        self.sock = socket.socket()
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
        self.sock.connect((host, port))
        key = base64.b64encode(os.urandom(16)).decode()
        self.sock.sendall((f'GET / HTTP/1.1\r\nHost: {host}:{port}\r\nUpgrade: websocket\r\n'
                           f'Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\n'
                           f'Sec-WebSocket-Version: 13\r\n'
                           f'Sec-WebSocket-Protocol: {SUBPROTOCOL}\r\n\r\n').encode())
        head = b''
        while b'\r\n\r\n' not in head:
            head += self.sock.recv(1)
        self.status_line = head.split(b'\r\n')[0].decode()
        # read the JSON frames that arrive within settle_s to learn the channel ids
        self.sock.settimeout(0.5)
        buf, end = b'', time.monotonic() + settle_s
        while time.monotonic() < end:
            try:
                buf += self.sock.recv(65536)
            except TimeoutError:
                continue
        ids = sorted({c['id'] for text in self._texts(buf) if '"advertise"' in text
                      for c in json.loads(text)['channels']})
        self.channel_ids = ids
        self._send_text(json.dumps({'op': 'subscribe', 'subscriptions': [
            {'id': i + 1, 'channelId': cid} for i, cid in enumerate(ids)]}))

    @staticmethod
    def _texts(buf: bytes):
        pos, out = 0, []
        while pos + 2 <= len(buf):
            opcode, n = buf[pos] & 0x0F, buf[pos + 1] & 0x7F
            pos += 2
            if n == 126:
                n, pos = struct.unpack_from('>H', buf, pos)[0], pos + 2
            elif n == 127:
                n, pos = struct.unpack_from('>Q', buf, pos)[0], pos + 8
            if pos + n > len(buf):
                break
            if opcode == 1:
                out.append(buf[pos:pos + n].decode())
            pos += n
        return out

    def _send_text(self, text: str) -> None:
        data, mask = text.encode(), os.urandom(4)
        n = len(data)
        head = bytes([0x81]) + (bytes([0x80 | n]) if n < 126 else
                                bytes([0x80 | 126]) + struct.pack('>H', n))
        self.sock.sendall(head + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(data)))

    def close(self) -> None:
        self.sock.close()
