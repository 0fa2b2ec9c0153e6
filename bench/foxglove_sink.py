"""A Foxglove WebSocket client that subscribes to every channel at full rate and counts
what it receives (bench_graph.py runs it as its own process, like a Foxglove app would).

    python bench/foxglove_sink.py ws://127.0.0.1:8765

Keeps subscribing to channels as they are advertised; on SIGINT/SIGTERM prints one JSON
line: messages and bytes received, per topic and in total, over the connected time.
"""

import json
import signal
import struct
import sys
import time


def main(url: str) -> int:
    from websockets.sync.client import connect
    stop = {'flag': False}
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.update(flag=True))
    deadline = time.monotonic() + 60
    while True:
        try:
            ws = connect(url, subprotocols=['foxglove.sdk.v1'], max_size=None).__enter__()
            break
        except OSError:
            if time.monotonic() > deadline or stop['flag']:
                raise
            time.sleep(0.3)
    topics, subs, counts, nbytes = {}, {}, {}, 0
    t0 = time.monotonic()
    while not stop['flag']:
        try:
            frame = ws.recv(timeout=0.2)
        except TimeoutError:
            continue
        except Exception:  # noqa: BLE001 - the server went away
            break
        if isinstance(frame, str):
            msg = json.loads(frame)
            if msg['op'] == 'advertise':
                new = []
                for c in msg['channels']:
                    topics[c['id']] = c['topic']
                    sub_id = len(subs) + 1
                    subs[sub_id] = c['topic']
                    new.append({'id': sub_id, 'channelId': c['id']})
                ws.send(json.dumps({'op': 'subscribe', 'subscriptions': new}))
        elif frame[0] == 0x01:
            (sub_id,) = struct.unpack_from('<I', frame, 1)
            topic = subs.get(sub_id, '?')
            counts[topic] = counts.get(topic, 0) + 1
            nbytes += len(frame)
    wall = time.monotonic() - t0
    print(json.dumps({'seconds': round(wall, 2), 'messages': sum(counts.values()),
                      'bytes': nbytes, 'per_topic': counts}), flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1]))
