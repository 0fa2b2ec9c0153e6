"""`strip-bag serve`: a recording served over the Foxglove protocol, and its player."""

import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest
from fox_ws_client import FoxgloveClient, free_port, typestore_for

from strip_bag.bagreader import BagMessage, iter_bag, open_bag
from strip_bag.serve import MAX_SPEED, MIN_SPEED, Player

REPO = Path(__file__).resolve().parents[2]
SAMPLE = REPO / 'bags' / 'sample'
STRIP_BAG = str(Path(sys.prefix) / 'bin' / 'strip-bag')


class FakeClock:
    def __init__(self):
        self.ns = 0

    def __call__(self):
        return self.ns


def _player(n=11, step_ns=100_000_000):
    clock = FakeClock()
    msgs = [BagMessage('/t', 'std_msgs/msg/Float64', 10**9 + i * step_ns, 0, bytes([i]))
            for i in range(n)]
    return Player(msgs, clock=clock), clock


def test_player_starts_paused_and_plays_at_the_recorded_pace():
    p, clock = _player()
    assert p.due() == ([], 10**9, None) and p.status == 'paused'
    p.play()
    batch, now, wait = p.due()
    assert [m.data for m in batch] == [b'\x00'] and wait == pytest.approx(0.1)
    clock.ns += 250_000_000
    batch, now, wait = p.due()
    assert [m.data[0] for m in batch] == [1, 2] and now == 10**9 + 250_000_000
    assert wait == pytest.approx(0.05)


def test_player_pause_speed_seek_and_end():
    p, clock = _player()
    p.play()
    clock.ns += 200_000_000
    p.due()
    p.pause()
    clock.ns += 10**9  # paused: recording time stands still
    assert p.due() == ([], 10**9 + 200_000_000, None)
    p.set_speed(2.0)
    p.play()
    clock.ns += 100_000_000  # 0.1 s of wall time at 2x = 0.2 s of recording
    assert [m.data[0] for m in p.due()[0]] == [3, 4]
    p.seek(10**9 + 800_000_000)
    assert [m.data[0] for m in p.due()[0]] == [8]
    clock.ns += 10**9
    batch, now, wait = p.due()
    assert [m.data[0] for m in batch] == [9, 10] and p.status == 'ended' and wait is None
    p.seek(0)  # clamped to the start; an ended playback can be played again
    assert p.status == 'paused' and p.now_ns() == 10**9
    p.set_speed(float('nan'))
    assert p.speed == MIN_SPEED
    p.set_speed(1e9)
    assert p.speed == MAX_SPEED


def test_serve_sample_sends_every_message_in_order_with_its_original_time(tmp_path):
    topics = ['/strip/gaps', '/strip/tension', '/diagnostics']
    bag = [m for m in iter_bag(open_bag(SAMPLE), set(topics))]
    bag.sort(key=lambda m: m.log_time)
    port = free_port()
    proc = subprocess.Popen([STRIP_BAG, 'serve', str(SAMPLE), '--port', str(port), '--play',
                             '--rate', '4', '--backlog', '100000', '--topics', *topics],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        deadline = time.monotonic() + 30
        while True:
            try:
                client = FoxgloveClient(f'ws://127.0.0.1:{port}')
                break
            except OSError:
                assert proc.poll() is None and time.monotonic() < deadline
                time.sleep(0.2)
        channels = client.wait_for_topics(topics)
        info = client.server_info
        assert 'playbackControl' in info['capabilities'] and 'time' in info['capabilities']
        start = info['dataStartTime']['sec'] * 10**9 + info['dataStartTime']['nsec']
        assert start == bag[0].log_time
        client.subscribe()
        deadline = time.monotonic() + 60
        while len(client.messages) < len(bag) and time.monotonic() < deadline:
            client.pump(0.5)
        client.close()
    finally:
        proc.terminate()
        out = proc.communicate(timeout=20)[0]
    received = [(t, topic, data) for topic, t, data in client.messages]
    assert len(received) == len(bag), out
    assert received == [(m.log_time, m.topic, m.data) for m in bag]
    gaps = channels['/strip/gaps']
    store = typestore_for(gaps['schemaName'], gaps['schema'])
    first = next(d for _, topic, d in received if topic == '/strip/gaps')
    assert list(store.deserialize_cdr(first, gaps['schemaName']).name)[0] == 'gap_1'
    assert any(f[0] == 0x02 for f in client.other_binary)  # the server's time messages


def _playback_request(command: int, speed: float, seek_ns, request_id: str) -> bytes:
    """Client binary message 0x03: command (0 play, 1 pause), speed (f32), had_seek,
    seek time (u64 ns), request id (u32 length + text)."""
    import struct
    rid = request_id.encode()
    return struct.pack('<BBfBQI', 0x03, command, speed, seek_ns is not None,
                       seek_ns or 0, len(rid)) + rid


def _playback_states(client) -> list[tuple]:
    """Server binary message 0x05: (status 0 playing/1 paused/3 ended, current time,
    speed, did_seek, request id)."""
    import struct
    out = []
    for frame in client.other_binary:
        if frame[0] == 0x05:
            status, now, speed, did_seek, n = struct.unpack_from('<BQfBI', frame, 1)
            out.append((status, now, round(speed, 3), bool(did_seek),
                        frame[19:19 + n].decode()))
    return out


def test_serve_play_pause_seek_and_speed_through_the_protocol():
    """Foxglove's playback controls as a client sends them: paused until play; a seek
    with play at 2x sends from the seek time on with did_seek; pause stops the data."""
    topic = '/strip/gaps'
    bag = sorted((m for m in iter_bag(open_bag(SAMPLE), {topic})), key=lambda m: m.log_time)
    port = free_port()
    proc = subprocess.Popen([STRIP_BAG, 'serve', str(SAMPLE), '--port', str(port), '--topics',
                             topic, '--backlog', '100000'], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    try:
        deadline = time.monotonic() + 30
        while True:
            try:
                client = FoxgloveClient(f'ws://127.0.0.1:{port}')
                break
            except OSError:
                assert proc.poll() is None and time.monotonic() < deadline
                time.sleep(0.2)
        client.wait_for_topics([topic])
        client.subscribe()
        client.pump(1.0)
        assert client.messages == []  # paused until a client presses play
        seek = bag[len(bag) // 2].log_time
        client.ws.send(_playback_request(0, 2.0, seek, 'play-1'))
        client.pump(1.5)
        states = _playback_states(client)
        assert states and states[0][0] == 0 and states[0][2:] == (2.0, True, 'play-1')
        assert abs(states[0][1] - seek) < 50_000_000
        times = [t for _, t, _ in client.messages]
        assert times and times[0] >= seek and times == sorted(times)
        expected = [m.log_time for m in bag if m.log_time >= seek][:len(times)]
        assert times == expected  # every message from the seek time on, none skipped
        # 1.5 s of wall time at 2x is about 3 s of recording
        assert 1.5e9 < times[-1] - seek < 4.5e9
        client.ws.send(_playback_request(1, 2.0, None, 'pause-1'))
        client.pump(0.5)
        n = len(client.messages)
        client.pump(1.0)
        assert len(client.messages) == n  # paused: nothing more
        assert _playback_states(client)[-1][0] == 1
        client.close()
    finally:
        proc.terminate()
        proc.communicate(timeout=20)


def test_a_non_loopback_address_is_refused_unless_allowed_and_then_warned_about():
    from strip_bag.foxglove_server import ServerConfigError, ServerOptions, check_options
    assert check_options(ServerOptions()) == []
    assert check_options(ServerOptions(host='localhost')) == []
    with pytest.raises(ServerConfigError, match='refusing to listen on 0.0.0.0'):
        check_options(ServerOptions(host='0.0.0.0'))
    (warning,) = check_options(ServerOptions(host='0.0.0.0', allow_remote=True))
    assert 'sees every topic' in warning and 'not encrypted' in warning
    with pytest.raises(ServerConfigError, match='both a certificate and its key'):
        check_options(ServerOptions(tls_cert='cert.pem'))
    run = subprocess.run([STRIP_BAG, 'serve', str(SAMPLE), '--host', '0.0.0.0'],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 2 and 'refusing to listen on 0.0.0.0' in run.stderr


@pytest.mark.skipif(shutil.which('openssl') is None, reason='needs openssl for a certificate')
def test_with_a_certificate_the_server_speaks_tls_only(tmp_path):
    import ssl
    cert, key = tmp_path / 'cert.pem', tmp_path / 'key.pem'
    subprocess.run(['openssl', 'req', '-x509', '-newkey', 'rsa:2048', '-nodes', '-keyout',
                    str(key), '-out', str(cert), '-days', '1', '-subj', '/CN=localhost',
                    '-addext', 'subjectAltName=IP:127.0.0.1'], check=True, capture_output=True)
    port = free_port()
    proc = subprocess.Popen([STRIP_BAG, 'serve', str(SAMPLE), '--port', str(port),
                             '--tls-cert', str(cert), '--tls-key', str(key)],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        assert 'wss://127.0.0.1' in proc.stdout.readline()
        from websockets.sync.client import connect
        context = ssl.create_default_context(cafile=str(cert))
        with connect(f'wss://127.0.0.1:{port}', subprotocols=['foxglove.sdk.v1'],
                     ssl=context, open_timeout=10) as ws:
            assert '"serverInfo"' in ws.recv(timeout=10)
        with pytest.raises(Exception):  # noqa: B017 - plain ws:// is not answered
            FoxgloveClient(f'ws://127.0.0.1:{port}', timeout_s=3)
    finally:
        proc.terminate()
        proc.communicate(timeout=20)


def test_rate_limit_decimates_1khz_to_at_most_the_limit_per_topic():
    import numpy as np

    from strip_bag.foxglove_server import RateLimit
    t = np.arange(0, 2_000_000_000, 1_000_000)  # 2 s at 1 kHz
    limit = RateLimit(100.0)
    passed = [int(x) for x in t if limit.allow('/strip/gaps', int(x))]
    assert len(passed) == 200 and set(np.diff(passed)) == {10_000_000}  # every 10th
    assert all(limit.allow('/strip/tension', int(x)) for x in t[::500])  # 2 Hz passes
    jitter = t + np.random.default_rng(1).integers(-400_000, 400_000, len(t))
    limit = RateLimit(100.0)
    kept = [x for x in np.sort(jitter) if limit.allow('k', int(x))]
    assert 190 <= len(kept) <= 201  # the average never exceeds the limit
    assert np.diff(kept).min() >= 5_000_000  # no bursts
    limit = RateLimit(0.0)
    assert all(limit.allow('k', int(x)) for x in t[:100])
