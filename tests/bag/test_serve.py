"""`strip-bag serve`: a recording served over the Foxglove protocol, and its player."""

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
    assert 0x02 in client.other_binary  # the server's time messages
