"""The live view on a running line: the Foxglove server `strip-line run` starts, and
`strip-line param` / `strip-line echo`.

One lockstep line (module fixture, started by `strip-line run` as a user would) carries
three Foxglove clients from start to end: one subscribed to every topic at full rate,
one that subscribed to everything and then never reads (stalled), and one that connects
and disconnects over and over.  The tests that need the running line run first; then the
received messages are checked against the recording, and a second run of the same
scenario with no client gives the reference results.
"""

import signal
import subprocess
import sys
import threading
import time
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest
import yaml
from fox_ws_client import (OLD_SUBPROTOCOL, SUBPROTOCOL, FoxgloveClient, StalledClient,
                           free_port, plain, typestore_for)

pytestmark = [pytest.mark.graph, pytest.mark.slow]

STRIP_LINE = str(Path(sys.prefix) / 'bin' / 'strip-line')
EVENTS = [{'at_s': 0.0, 'log': '600 kgf, PPF + flatness'}]
LONG = {'name': 'live', 'duration_s': 600.0, 'initial_tension_kgf': 600, 'events': EVENTS}
SHORT = dict(LONG, duration_s=12.0)
"""The line with clients runs LONG until the tests that need it are done and simulated
time has passed 12 s, then gets Ctrl-C; the reference run without clients runs SHORT, the
same events, to its end.  Results are compared over [STEADY_FROM_S, STEADY_TO_S]."""
GRAPH_TOPICS = ('/strip/gaps', '/strip/force_command', '/strip/force_applied',
                '/strip/displacement_true', '/strip/tension', '/strip/plant_status',
                '/strip/schedule', '/diagnostics', '/clock', '/strip/line_status')
STEADY_FROM_S, STEADY_TO_S = 5.0, 11.5
"""Simulated time after which the gain schedule has settled (K_PPF ramps up in ~2 s)."""


def _start_line(tmp: Path, env: dict, port: int, tag: str, scenario_doc: dict):
    config = tmp / f'{tag}.line.yaml'
    # the tension cross-check off: its rise from the lowest tension's gain comes when a
    # verdict agrees, computed in the scheduler's worker thread at a wall-clock pace, so
    # two lockstep runs would not settle at the same simulated time (STEADY_FROM_S)
    config.write_text(yaml.safe_dump({
        'line': {'log_dir': str(tmp / f'{tag}-log'), 'bag_dir': str(tmp / f'{tag}-bags')},
        'parameters': {'gain_scheduler': {'tension_check.enabled': False}}}))
    scenario = tmp / f'{tag}.scenario.yaml'
    scenario.write_text(yaml.safe_dump(scenario_doc))
    out = open(tmp / f'{tag}.out', 'w')
    proc = subprocess.Popen([STRIP_LINE, 'run', '--config', str(config), '--scenario',
                             str(scenario), '--lockstep', '--quiet', '--foxglove-port',
                             str(port)], env=env, stdout=out, stderr=subprocess.STDOUT)
    return proc, tmp / f'{tag}-bags', tmp / f'{tag}.out'


def _connect(url: str, proc, timeout_s: float = 60.0) -> FoxgloveClient:
    end = time.monotonic() + timeout_s
    while True:
        assert proc.poll() is None, 'strip-line exited before its Foxglove server answered'
        try:
            return FoxgloveClient(url)
        except OSError:
            if time.monotonic() > end:
                raise
            time.sleep(0.3)


def _finish(proc, out_path, timeout_s=300):
    try:
        proc.wait(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        proc.terminate()
        proc.wait(timeout=30)
    return proc.returncode, out_path.read_text()


class Churn:
    """A client that connects, subscribes to everything and disconnects, again and again."""

    def __init__(self, url):
        self.url, self.cycles, self.stop_event = url, 0, threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self):
        while not self.stop_event.is_set():
            try:
                c = FoxgloveClient(self.url, timeout_s=5)
                c.pump(0.2)
                c.subscribe()
                c.pump(0.3)
                c.close()
                self.cycles += 1
            except Exception:  # noqa: BLE001 - the server goes away at the end
                time.sleep(0.2)

    def stop(self):
        self.stop_event.set()
        self.thread.join(timeout=10)


@pytest.fixture(scope='module')
def line(module_ros_env, tmp_path_factory):
    env, _ = module_ros_env
    tmp = tmp_path_factory.mktemp('live')
    port = free_port()
    proc, bags, out = _start_line(tmp, env, port, 'with-clients', LONG)
    url = f'ws://127.0.0.1:{port}'
    state = {'proc': proc, 'bags': bags, 'out': out, 'url': url, 'port': port, 'tmp': tmp,
             'env': env}
    full = stalled = churn = None
    try:
        full = _connect(url, proc)
        full.wait_for_topics(GRAPH_TOPICS)
        full.subscribe()
        full.start()
        stalled = StalledClient('127.0.0.1', port)
        churn = Churn(url)
        state.update(full=full, stalled=stalled, churn=churn)
        yield state
    finally:
        for c in (churn, full, stalled):
            if c is not None:
                (c.stop if hasattr(c, 'stop') else c.close)()
        if proc.poll() is None:
            proc.terminate()
            proc.wait(timeout=30)


def test_handshake_advertises_every_topic_with_its_full_schema(line):
    from strip_bag import msgdefs
    client = _connect(line['url'], line['proc'])
    try:
        assert client.ws.subprotocol == SUBPROTOCOL
        channels = client.wait_for_topics(GRAPH_TOPICS)
        assert client.server_info['op'] == 'serverInfo'
        # parameters and services are off by default
        assert not {'parameters', 'services'} & set(client.server_info['capabilities'])
        for topic in GRAPH_TOPICS:
            c = channels[topic]
            assert c['encoding'] == 'cdr' and c['schemaEncoding'] == 'ros2msg', c
            assert c['schema'] == msgdefs.schema_text(c['schemaName']), topic
        gaps = channels['/strip/gaps']
        store = typestore_for(gaps['schemaName'], gaps['schema'])
        client.subscribe(['/strip/gaps'])
        deadline = time.monotonic() + 30
        while len(client.by_topic('/strip/gaps')) < 20 and time.monotonic() < deadline:
            client.pump(0.2)
        received = client.by_topic('/strip/gaps')
        assert len(received) >= 20
        for _, data in received[:20]:
            msg = store.deserialize_cdr(data, gaps['schemaName'])
            assert list(msg.name) == [f'gap_{i}' for i in range(1, 6)]
            assert np.all(np.abs(np.asarray(msg.position) - 0.015) < 0.005)
    finally:
        client.close()


def test_old_subprotocol_is_answered_400_as_the_sdk_does(line):
    from websockets.exceptions import InvalidStatus
    with pytest.raises(InvalidStatus) as info:
        FoxgloveClient(line['url'], subprotocols=(OLD_SUBPROTOCOL,))
    assert info.value.response.status_code == 400


def _node_reason(env, node, name, value):
    """What the node itself answers to SetParameters (a direct rclpy client)."""
    import rclpy
    from rclpy.parameter import Parameter
    from rclpy.parameter_client import AsyncParameterClient
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=int(env['ROS_DOMAIN_ID']))
    try:
        n = rclpy.create_node('live_probe', context=ctx)
        client = AsyncParameterClient(n, node)
        from rclpy.executors import SingleThreadedExecutor
        ex = SingleThreadedExecutor(context=ctx)
        ex.add_node(n)
        end = time.monotonic() + 20
        while not client.services_are_ready() and time.monotonic() < end:
            ex.spin_once(timeout_sec=0.1)
        fut = client.set_parameters([Parameter(name, value=value)])
        while not fut.done() and time.monotonic() < end:
            ex.spin_once(timeout_sec=0.1)
        return fut.result().results[0]
    finally:
        rclpy.try_shutdown(context=ctx)


def test_param_set_out_of_range_is_refused_with_the_nodes_reason(line):
    env = line['env']

    def tool(*args):
        return subprocess.run([STRIP_LINE, 'param', *args], env=env, capture_output=True,
                              text=True, timeout=60)
    listed = tool('list', '/strip_ppf_controller')
    assert listed.returncode == 0, listed.stderr
    assert '  filter_damping' in listed.stdout.splitlines()
    before = tool('get', '/strip_ppf_controller', 'filter_damping')
    assert before.returncode == 0 and before.stdout.startswith('Double value is: '), before
    refused = tool('set', '/strip_ppf_controller', 'filter_damping', '-3')
    assert refused.returncode == 1, refused
    direct = _node_reason(env, '/strip_ppf_controller', 'filter_damping', -3.0)
    assert not direct.successful
    assert refused.stdout.strip() == f'Setting parameter failed: {direct.reason}'
    after = tool('get', '/strip_ppf_controller', 'filter_damping')
    assert after.stdout == before.stdout
    unknown = tool('get', '/no_such_node', 'x', '--timeout', '1')
    assert unknown.returncode == 2 and 'not found' in unknown.stderr


def test_echo_gaps_at_10_hz_prints_about_ten_decoded_messages_a_second(line):
    proc = subprocess.Popen([STRIP_LINE, 'echo', '/strip/gaps', '--rate', '10', '--count',
                             '25'], env=line['env'], stdout=subprocess.PIPE, text=True)
    arrivals, block, blocks = [], [], []
    try:
        for text in proc.stdout:
            if text.strip() == '---':
                arrivals.append(time.monotonic())
                blocks.append(yaml.safe_load(''.join(block)))
                block = []
            else:
                block.append(text)
        assert proc.wait(timeout=60) == 0
    finally:
        if proc.poll() is None:
            proc.kill()
    assert len(blocks) == 25
    rate = (len(arrivals) - 1) / (arrivals[-1] - arrivals[0])
    assert 7.0 < rate <= 10.5, f'{rate:.2f} messages/s'
    for msg in blocks:
        assert msg['name'] == [f'gap_{i}' for i in range(1, 6)]
        assert all(abs(p - 0.015) < 0.005 for p in msg['position'])
        assert set(msg['header']['stamp']) == {'sec', 'nanosec'}
    stamps = [b['header']['stamp']['sec'] + b['header']['stamp']['nanosec'] * 1e-9
              for b in blocks]
    assert all(b >= a for a, b in zip(stamps, stamps[1:])), stamps


def test_parameters_and_services_through_the_protocol_when_switched_on(line):
    """A second server with --parameters on the same line: get and set through the
    protocol (a refusal comes back as an error status with the node's reason and changes
    nothing), and a Trigger service call."""
    import json
    import struct

    from rclpy.serialization import serialize_message
    from std_srvs.srv import Trigger
    port = free_port()
    server = subprocess.Popen([str(Path(sys.prefix) / 'bin' / 'strip-bag'), 'live', '--port',
                               str(port), '--parameters'], env=line['env'],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        client = _connect(f'ws://127.0.0.1:{port}', server)
        client.pump(1.0)
        assert {'parameters', 'services'} <= set(client.server_info['capabilities'])
        name = '/strip_ppf_controller.filter_damping'

        def values(request_id):
            end = time.monotonic() + 30
            while time.monotonic() < end:
                for m in client.json:
                    if m['op'] == 'parameterValues' and m.get('id') == request_id:
                        return {p['name']: p['value'] for p in m['parameters']}
                client.pump(0.2)
            raise AssertionError(f'no parameterValues for {request_id}')
        client.ws.send(json.dumps({'op': 'getParameters', 'parameterNames': [name],
                                   'id': 'get'}))
        before = values('get')[name]
        client.ws.send(json.dumps({'op': 'setParameters', 'id': 'set',
                                   'parameters': [{'name': name, 'value': -3.0}]}))
        assert values('set')[name] == before
        direct = _node_reason(line['env'], '/strip_ppf_controller', 'filter_damping', -3.0)
        statuses = [m['message'] for m in client.json if m['op'] == 'status']
        assert any(direct.reason in s and m_level == 2 for s, m_level in zip(
            statuses, [m['level'] for m in client.json if m['op'] == 'status'])), statuses
        end = time.monotonic() + 30
        while time.monotonic() < end:
            services = {s['name']: s for m in client.json if m['op'] == 'advertiseServices'
                        for s in m['services']}
            if '/gain_scheduler/reset_guard' in services:
                break
            client.pump(0.3)
        service = services['/gain_scheduler/reset_guard']
        assert service['type'] == 'std_srvs/srv/Trigger'
        assert 'bool success' in service['response']['schema']
        payload = serialize_message(Trigger.Request())
        client.ws.send(struct.pack('<BIII', 0x02, service['id'], 7, 3) + b'cdr' + payload)
        end, response = time.monotonic() + 30, None
        while response is None and time.monotonic() < end:
            frame = client.ws.recv(timeout=30)
            if isinstance(frame, bytes) and frame[0] == 0x03:
                response = frame
            elif isinstance(frame, str) and 'serviceCallFailure' in frame:
                raise AssertionError(frame)
        sid, call_id, n = struct.unpack_from('<III', response, 1)
        assert (sid, call_id) == (service['id'], 7) and response[13:13 + n] == b'cdr'
        # rosbags names a message type pkg/msg/Name
        store = typestore_for('std_srvs/msg/Trigger_Response', service['response']['schema'])
        answer = store.deserialize_cdr(response[13 + n:], 'std_srvs/msg/Trigger_Response')
        assert answer.success and answer.message == 'guard was not tripped'
        client.close()
    finally:
        server.send_signal(signal.SIGINT)
        server.communicate(timeout=30)


def _bag_messages(bag_parent: Path):
    from strip_bag.bagreader import iter_bag, open_bag
    (bag,) = [p for p in bag_parent.iterdir() if p.is_dir()]
    return list(iter_bag(open_bag(bag)))


def _stamp(msg) -> int | str:
    """Header stamp [ns]; the plant status (no header) by its simulated time value."""
    if not hasattr(msg, 'header'):
        return next(kv.value for kv in msg.values if kv.key == 'sim_time_s')
    return msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec


def _key(msg):
    """What identifies one message of a topic: its stamp, and for a DiagnosticArray also
    the statuses it carries (every node publishes on /diagnostics, several with the same
    simulated stamp)."""
    if hasattr(msg, 'status'):
        return _stamp(msg), tuple(st.name for st in msg.status)
    return _stamp(msg)


def _sim_time_s(client: FoxgloveClient) -> float:
    """The line's simulated time: the last /clock the client received."""
    clock = next(c for c in client.channels.values() if c['topic'] == '/clock')
    received = client.by_topic('/clock')
    if not received:
        return -1.0
    msg = typestore_for(clock['schemaName'], clock['schema']).deserialize_cdr(
        received[-1][1], clock['schemaName'])
    return msg.clock.sec + msg.clock.nanosec * 1e-9


def test_every_received_message_equals_the_recorded_one_with_its_stamp(line):
    end = time.monotonic() + 240
    while _sim_time_s(line['full']) < SHORT['duration_s'] and time.monotonic() < end:
        assert line['proc'].poll() is None, line['out'].read_text()
        time.sleep(0.5)
    line['proc'].send_signal(signal.SIGINT)
    code, out = _finish(line['proc'], line['out'])
    assert code == 130, out
    assert 'Foxglove server stopped' not in out, out
    full = line['full']
    full.stop()
    line['churn'].stop()
    assert line['churn'].cycles >= 3
    recorded = defaultdict(lambda: defaultdict(list))  # topic -> stamp -> [data]
    stores = {}
    channels = {c['topic']: c for c in full.channels.values()}
    checked = ('/strip/gaps', '/strip/force_command', '/strip/force_applied',
               '/strip/displacement_true', '/strip/plant_status', '/diagnostics')
    for topic in checked:
        c = channels[topic]
        stores[topic] = (typestore_for(c['schemaName'], c['schema']), c['schemaName'])
    for m in _bag_messages(line['bags']):
        if m.topic in stores:
            store, name = stores[m.topic]
            msg = store.deserialize_cdr(m.data, name)
            recorded[m.topic][_key(msg)].append((plain(msg), m.data))
    same_bytes = compared = missed = 0
    for topic in checked:
        store, name = stores[topic]
        received = full.by_topic(topic)
        assert received, f'no message received on {topic}'
        for _, data in received:
            msg = store.deserialize_cdr(data, name)
            stamp = _key(msg)
            if topic == '/strip/plant_status' and stamp == '0.000':
                # the lockstep plant holds its first step for the recorder and publishes
                # its status meanwhile: several different ones at 0.000, some of them
                # before the recorder subscribed
                continue
            if stamp not in recorded[topic]:
                # best effort: the recorder lost this sample, the client did not (or, for
                # a latched topic, it came before the recorder's subscription)
                missed += 1
                continue
            candidates = recorded[topic].get(stamp, [])
            assert plain(msg) in [c for c, _ in candidates], \
                f'{topic}: a message {stamp} differs from the recording'
            compared += 1
            same_bytes += data in [d for _, d in candidates]
    n_gaps = len(full.by_topic('/strip/gaps'))
    n_recorded = sum(len(v) for v in recorded['/strip/gaps'].values())
    print(f'full-rate client: {n_gaps} gap samples (recorder: {n_recorded}); {compared} '
          f'messages equal to the recorded ones ({same_bytes} byte for byte), {missed} '
          f'received samples the recorder lost; churn client cycles: {line["churn"].cycles}')
    # the recorder is best effort too and loses samples when the machine is starved; the
    # comparison must still cover most of what the client got
    assert compared >= 0.5 * (compared + missed)
    # the client subscribed before the plant started: it got the gap stream at full rate
    assert n_gaps >= 0.9 * n_recorded


def test_layout_gain_script_reads_keys_the_schedule_carries(line):
    """The Foxglove layout's gain script (docs/foxglove/strip-line.json) reads keys that
    /strip/schedule really has, with numeric values."""
    from test_foxglove_layout import gain_script_keys
    full = line['full']
    c = next(c for c in full.channels.values() if c['topic'] == '/strip/schedule')
    store = typestore_for(c['schemaName'], c['schema'])
    received = full.by_topic('/strip/schedule')
    assert received
    msg = store.deserialize_cdr(received[-1][1], c['schemaName'])
    values = {kv.key: kv.value for kv in msg.values}
    for key in gain_script_keys():
        assert key in values, f'{key} not in /strip/schedule: {sorted(values)}'
        float(values[key])
    assert float(values['k_applied']) < float(values['k_crit_true'])


def _steady_rms(bag_parent: Path) -> np.ndarray:
    """Per-channel RMS of the true displacement about its mean over the steady window."""
    from rosbags.typesys import Stores, get_typestore
    store = get_typestore(Stores.ROS2_JAZZY)
    t, z = [], []
    for m in _bag_messages(bag_parent):
        if m.topic == '/strip/displacement_true':
            msg = store.deserialize_cdr(m.data, 'sensor_msgs/msg/JointState')
            t.append(_stamp(msg) * 1e-9)
            z.append(msg.position)
    t, z = np.array(t), np.array(z)
    z = z[(t >= STEADY_FROM_S) & (t <= STEADY_TO_S)]
    # 6500 samples in the window; the recorder (best effort) may lose some under load
    assert len(z) > 3000
    return np.sqrt(np.mean((z - z.mean(axis=0)) ** 2, axis=0))


def test_line_results_with_three_clients_equal_a_run_with_none(line):
    assert line['proc'].poll() is not None, 'run the previous test first'
    tmp, env = line['tmp'], line['env']
    proc, bags, out = _start_line(tmp, env, free_port(), 'no-clients', SHORT)
    code, text = _finish(proc, out)
    assert code == 0, text
    with_clients, without = _steady_rms(line['bags']), _steady_rms(bags)
    rel = np.abs(with_clients / without - 1.0)
    print(f'steady vibration RMS [um] with 3 clients {np.round(with_clients * 1e6, 3)}, '
          f'without {np.round(without * 1e6, 3)}, relative difference {np.round(rel, 4)}')
    # docs/line.md: steady lockstep windows repeat within 0.3 % run to run
    assert np.all(rel < 0.01)
