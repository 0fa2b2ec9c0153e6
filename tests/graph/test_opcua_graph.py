"""The OPC UA server on a running line (lockstep, strip-line run, own domain and port).

One line is shared by the tests of this module (module-scoped fixture): browse, values
against the ROS topics, subscription rate, SetStripData, refusals, vibration and flatness
control off and on, a failed sensor, a killed and restarted server, and node-opcua as an
independent client.
"""

import asyncio
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

# appended, not prepended: `conftest` must stay tests/graph's for the other graph tests
sys.path.append(str(Path(__file__).resolve().parents[1] / 'opcua'))
from opcua_helpers import PASSWORDS, client_certificate, free_port, secure_client, write_users  # noqa: E402

from asyncua import ua  # noqa: E402
from strip_opcua import model  # noqa: E402

pytestmark = [pytest.mark.graph, pytest.mark.slow]
BIN = Path(sys.prefix) / 'bin'
KGF = 9.80665


class RosWatch:
    """Test-side rclpy node: /strip/line_status, /strip/schedule; parameters."""

    def __init__(self, domain_id):
        import rclpy
        from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
        from rclpy.experimental import EventsExecutor

        from strip_ros_common import qos, topics
        self.rclpy = rclpy
        self.ctx = rclpy.Context()
        rclpy.init(context=self.ctx, domain_id=domain_id)
        self.node = rclpy.create_node('opcua_test_probe', context=self.ctx)
        self.ex = EventsExecutor(context=self.ctx)
        self.ex.add_node(self.node)
        self.line, self.schedule, self.plant = {}, {}, {}
        self.node.create_subscription(DiagnosticStatus, topics.PLANT_STATUS, lambda m: setattr(
            self, 'plant', {kv.key: kv.value for kv in m.values}), qos.latched())
        self.node.create_subscription(DiagnosticArray, topics.LINE_STATUS, self._on_line,
                                      qos.latched())
        self.node.create_subscription(DiagnosticStatus, topics.SCHEDULE, self._on_schedule,
                                      qos.latched())
        self.commands = []  # (line time [s], name, message, level) of each operator command
        self.node.create_subscription(DiagnosticStatus, topics.OPERATOR_COMMANDS, lambda m:
                                      self.commands.append(({kv.key: kv.value for kv in
                                                             m.values}, m)), qos.events())
        self.forces = []  # (stamp [s], efforts) while record_forces() is on

    def record_forces(self):
        """Start keeping every /strip/force_command (1 kHz: only for one test)."""
        from sensor_msgs.msg import JointState

        from strip_ros_common import qos, topics
        forces = self.forces = []
        self._force_sub = self.node.create_subscription(
            JointState, topics.FORCE_COMMAND, lambda m: forces.append(
                (m.header.stamp.sec + m.header.stamp.nanosec * 1e-9, list(m.effort))),
            qos.control_stream(depth=100, deadline_s=None))

    def stop_forces(self):
        self.node.destroy_subscription(self._force_sub)

    def command_time(self, call):
        """Line time [s] at which a controller answered ``call`` (its record)."""
        self.until(lambda: any(k.get('command') == call for k, _ in self.commands), 20,
                   f'the record of {call}')
        return max(float(k['line_time_s']) for k, _ in self.commands
                   if k.get('command') == call)

    def _on_line(self, msg):
        doc = {}
        for st in msg.status:
            d = {kv.key: kv.value for kv in st.values}
            d['_message'] = st.message
            doc[st.name] = d
        self.line = doc

    def _on_schedule(self, msg):
        self.schedule = {kv.key: kv.value for kv in msg.values}

    def spin(self, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.ex.spin_once(timeout_sec=0.02)

    def until(self, pred, timeout, what):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            self.ex.spin_once(timeout_sec=0.05)
            if pred():
                return
        raise AssertionError(f'timed out after {timeout:g} s waiting for {what}')

    def set_param(self, node_name, name, value):
        from rclpy.parameter import Parameter
        from rclpy.parameter_client import AsyncParameterClient
        cli = AsyncParameterClient(self.node, node_name)
        self.until(cli.services_are_ready, 20, f'parameters of {node_name}')
        fut = cli.set_parameters([Parameter(name, value=value)])
        self.until(fut.done, 20, 'set_parameters')
        return fut.result().results[0]

    def close(self):
        self.ex.remove_node(self.node)
        self.node.destroy_node()
        self.rclpy.try_shutdown(context=self.ctx)


@pytest.fixture(scope='module')
def line(module_ros_env, tmp_path_factory):
    env, domain = module_ros_env
    tmp = tmp_path_factory.mktemp('opcua_line')
    port = free_port()
    users = write_users(tmp / 'users.yaml')
    cert, key = asyncio.run(client_certificate(tmp / 'client'))
    (tmp / 'pki' / 'trusted').mkdir(parents=True)
    shutil.copy(cert, tmp / 'pki' / 'trusted' / 'test_client.der')
    config = tmp / 'line.yaml'
    config.write_text(yaml.safe_dump({
        'line': {'record': False, 'tension_source': 'opcua', 'log_dir': str(tmp / 'log'),
                 'on_node_exit': 'continue'},
        'parameters': {'strip_opcua': {'port': port, 'pki_dir': str(tmp / 'pki'),
                                       'users_file': str(users)},
                       'strip_sim': {'status_period_s': 0.25},
                       # OPC UA transport, not the tension cross-check: without it the
                       # gain follows SetStripData at once and then stays (no air knife
                       # here, where the check would hold every rise)
                       'gain_scheduler': {'tension_check.enabled': False}}}))
    scenario = tmp / 'scenario.yaml'
    scenario.write_text(yaml.safe_dump({'name': 'opcua', 'duration_s': 600.0,
                                        'initial_tension_kgf': 600, 'events': []}))
    out = open(tmp / 'strip-line.out', 'w')
    proc = subprocess.Popen([str(BIN / 'strip-line'), 'run', '--config', str(config),
                             '--scenario', str(scenario), '--lockstep', '--quiet'], env=env,
                            stdout=out, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True, cwd=tmp)
    watch = RosWatch(domain)
    info = {'proc': proc, 'watch': watch, 'tmp': tmp, 'env': env,
            'url': f'opc.tcp://127.0.0.1:{port}/strip-stabilizer/', 'cert': cert, 'key': key}
    try:
        watch.until(lambda: watch.line.get('line', {}).get('state') == 'running', 180,
                    'the line status to say running')
        _wait_listening(port, 60.0, lambda: logs(info))
        yield info
    finally:
        watch.close()
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGINT)
            try:
                proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
        for p in info.get('extra', []):
            if p.poll() is None:
                p.kill()
        out.close()


def _wait_listening(port: int, timeout_s: float, tails) -> None:
    """Until the OPC UA server accepts TCP connections on ``port`` (it starts beside the
    line and may come up after the line status says running)."""
    import socket
    deadline = time.monotonic() + timeout_s
    while True:
        try:
            with socket.create_connection(('127.0.0.1', port), timeout=1.0):
                return
        except OSError:
            if time.monotonic() > deadline:
                raise AssertionError(f'the OPC UA server is not listening on port {port} '
                                     f'after {timeout_s:g} s\n{tails()}') from None
            time.sleep(0.2)


def logs(line, names=('strip_sim', 'strip_status', 'strip_opcua')) -> str:
    """The tails of the line's output and node logs, for a failure message."""
    tmp = line['tmp']
    text = (tmp / 'strip-line.out').read_text()[-1500:]
    for name in names:
        for path in (tmp / 'log').glob(f'*/{name}.log'):
            text += f'\n--- {name}\n' + path.read_text()[-1500:]
    return text


def run(coro, timeout=120):
    return asyncio.run(asyncio.wait_for(coro, timeout))


async def _connect(line, user='plc'):
    return await secure_client(line['url'], line['cert'], line['key'], user, PASSWORDS[user][1])


async def _node(client, *path):
    idx = await client.get_namespace_index(model.NAMESPACE_URI)
    root = await client.nodes.objects.get_child(f'{idx}:{model.ROOT}')
    return await root.get_child([f'{idx}:{p}' for p in path]) if path else root, idx


async def _initial_data(nodes, timeout_s=60.0):
    """Wait until every node has its first value from ROS (BadWaitingForInitialData
    before: the server is up before the first line status reaches it)."""
    deadline = time.monotonic() + timeout_s
    for n in nodes:
        while True:
            try:
                await n.read_value()
                break
            except ua.uaerrors.BadWaitingForInitialData:
                if time.monotonic() > deadline:
                    raise
                await asyncio.sleep(0.2)


def test_browse_the_documented_paths_and_read_what_ros_says(line):
    watch = line['watch']

    async def check():
        client = await _connect(line, 'hmi')
        async with client:
            root, idx = await _node(client)
            for var in model.VARIABLES:
                await root.get_child([f'{idx}:{p}' for p in var.path])
            for name in model.METHODS:
                await root.get_child(f'{idx}:{name}')
            nodes = [(await _node(client, *path))[0] for path in (
                ('Scheduler', 'KPpf'), ('Channels', 'Channel2', 'VibrationRms'),
                ('Line', 'State'), ('Channels', 'Channel2', 'Trend', 'Gap'))]
            await _initial_data(nodes)
            seen = []  # a loaded machine can stall the lockstep line into a short fault
            for _ in range(10):
                watch.spin(0.3)
                ros = watch.line
                k_ppf, rms, state, gap = [await n.read_value() for n in nodes]
                if state == ros['line']['state'] == 'running':
                    break
                seen.append((state, ros['line']['state'], ros['line'].get('_message')))
                await asyncio.sleep(1.0)
            return ros, k_ppf, rms, state, gap, seen
    ros, k_ppf, rms, state, gap, seen = run(check())
    if seen:
        print(f'line not running at a read (OPC UA state, ROS state, message): {seen}')
    assert state == ros['line']['state'] == 'running', seen
    assert k_ppf == pytest.approx(float(ros['line']['k_ppf_n_per_m']), rel=1e-3)
    # the same moment within one refresh: the 1 s window moves little in 0.1 s
    assert rms == pytest.approx(float(ros['channel 2']['vibration_rms_m']), rel=0.2)
    assert len(gap) == model.TREND_SAMPLES and all(0.0 < g < 0.03 for g in gap)


def test_subscription_delivers_at_the_refresh_rate(line):
    async def count():
        client = await _connect(line, 'hmi')
        got = []

        class Handler:
            def datachange_notification(self, node, val, data):
                got.append(time.monotonic())
        async with client:
            beat, _ = await _node(client, 'Line', 'Heartbeat')
            sub = await client.create_subscription(100, Handler())
            await sub.subscribe_data_change([beat], sampling_interval=100)
            await asyncio.sleep(1.0)
            n0, t0 = len(got), time.monotonic()
            await asyncio.sleep(4.0)
            return (len(got) - n0) / (time.monotonic() - t0)
    rate = run(count())
    print(f'heartbeat notifications: {rate:.1f} per s (refresh 10 Hz)')
    assert 5.0 <= rate <= 11.0


def test_set_strip_data_moves_the_scheduler_and_bad_writes_change_nothing(line):
    watch = line['watch']

    async def call(*args, user='plc'):
        client = await _connect(line, user)
        async with client:
            root, idx = await _node(client)
            try:
                out = await root.call_method(f'{idx}:SetStripData', *args)
            except Exception as exc:  # noqa: BLE001
                out = exc
            last = await (await _node(client, 'Commands', 'LastResult'))[0].read_value()
            return out, last
    target = 800 * KGF
    out, _ = run(call(1.2, 0.8e-3, target, 2.0))
    assert 'tension' in out, out
    watch.until(lambda: abs(float(watch.schedule.get('tension_n', 'nan')) - target) < 1.0, 60,
                'the scheduler to see the new tension')
    watch.until(lambda: watch.line['line']['line_speed_m_s'] != 'nan', 10, 'the line speed')
    assert float(watch.line['line']['line_speed_m_s']) == 2.0
    for args, code in [((1.2, 0.8e-3, math.nan, 2.0), 'BadOutOfRange'),
                       ((1.2, 0.8e-3, -1.0, 2.0), 'BadOutOfRange'),
                       ((1.2, 0.8e-3, 1e6, 2.0), 'BadOutOfRange'),
                       ((0.5, 0.8e-3, target, 2.0), 'BadOutOfRange'),
                       (('wide', 0.8e-3, target, 2.0), 'BadTypeMismatch')]:
        out, last = run(call(*args))
        assert code in type(out).__name__, (args, out)
        assert last.startswith(code), last
    out, _ = run(call(1.2, 0.8e-3, 1000 * KGF, 2.0, user='hmi'))   # a viewer may not
    assert 'BadUserAccessDenied' in type(out).__name__
    watch.spin(1.0)
    assert abs(float(watch.schedule['tension_n']) - target) < 1.0    # nothing changed
    assert abs(float(watch.line['line']['tension_n']) - target) < 1.0


async def _call_method(line, name, *args):
    """Call a method as the operator: (output or the exception, Commands/LastResult)."""
    client = await _connect(line)
    async with client:
        root, idx = await _node(client)
        try:
            out = await root.call_method(f'{idx}:{name}', *args)
        except Exception as exc:  # noqa: BLE001
            out = exc
        last = await (await _node(client, 'Commands', 'LastResult'))[0].read_value()
        return out, last


async def _read_values(line, *paths):
    client = await _connect(line, 'hmi')
    async with client:
        return [await (await _node(client, *path))[0].read_value() for path in paths]


def _forces_between(watch, t0, t1):
    return np.array([e for t, e in watch.forces if t0 <= t < t1 and len(e) == 5])


def test_set_vibration_control_off_removes_ppf_within_100_ms_and_on_is_bumpless(line):
    """Issue 11: SetVibrationControl(false) removes the PPF part of every channel's force
    within 100 ms of line time; with flatness control off too the forces are zero; true
    brings them back bumplessly.  Flatness goes off first, so what is left of the forces
    is the PPF part alone and its removal is seen exactly (zero)."""
    watch = line['watch']
    watch.record_forces()
    try:
        out, last = run(_call_method(line, 'SetFlatnessControl', False))
        assert last.startswith('Good') and 'flatness control off' in out, (out, last)
        t_flat = watch.command_time('set_flatness_control(false)')
        watch.until(lambda: watch.forces and watch.forces[-1][0] > t_flat + 1.0, 60,
                    'a second of PPF-only forces')
        before = _forces_between(watch, t_flat + 0.5, t_flat + 1.0)
        assert np.all(np.ptp(before, axis=0) > 0.0)  # PPF at work on every channel
        out, last = run(_call_method(line, 'SetVibrationControl', False))
        assert last.startswith('Good') and 'vibration control off' in out, (out, last)
        t_off = watch.command_time('set_vibration_control(false)')
        watch.until(lambda: watch.forces[-1][0] > t_off + 0.5, 60, 'forces after the off')
        after = [(t, e) for t, e in watch.forces if t >= t_off and len(e) == 5]
        nonzero = [t for t, e in after if any(f != 0.0 for f in e)]
        gone_s = (max(nonzero) - t_off) if nonzero else 0.0
        print(f'PPF force gone {gone_s * 1e3:.0f} ms of line time after the command '
              '(target: within 100 ms)')
        assert gone_s <= 0.1 and len(after) > 300
        watch.until(lambda: watch.line['line']['control_mode'] == 'off'
                    and all(watch.line[f'channel {n}']['state'] == 'off' for n in range(1, 6))
                    and watch.line['channel 2']['control_mode'] == 'off', 10, 'mode off')
        # the per-channel mode on OPC UA too (the server refreshes every 0.1 s)
        time.sleep(0.5)
        modes = run(_read_values(line, *[('Channels', f'Channel{n}', 'ControlMode')
                                         for n in range(1, 6)]))
        assert modes == ['off'] * 5, modes
        # on again: the PPF force comes back as a ramp (50 ms), not a step: no sample
        # changes by more than a small share of the swing (a switch would step by up
        # to the whole amplitude)
        out, last = run(_call_method(line, 'SetVibrationControl', True))
        assert last.startswith('Good'), last
        t_on = watch.command_time('set_vibration_control(true)')
        watch.until(lambda: watch.forces[-1][0] > t_on + 1.0, 60, 'forces after the on')
        back = _forces_between(watch, t_on - 0.01, t_on + 1.0)
        amplitude = np.abs(back).max(axis=0)
        jumps = np.abs(np.diff(_forces_between(watch, t_on - 0.01, t_on + 0.2),
                               axis=0)).max(axis=0)
        print(f'switching on: largest force step per sample {np.round(jumps, 5)} N, '
              f'PPF amplitude {np.round(amplitude, 4)} N')
        assert np.all(jumps <= 0.15 * amplitude), (jumps, amplitude)
        again = _forces_between(watch, t_on + 0.5, t_on + 1.0)
        assert np.all(np.ptp(again, axis=0) > 0.0)  # the PPF force is back
        out, last = run(_call_method(line, 'SetFlatnessControl', True))
        assert last.startswith('Good'), last
        watch.until(lambda: watch.line['line']['control_mode'] == 'vibration+flatness', 10,
                    'mode back on')
    finally:
        watch.stop_forces()


def test_failed_sensor_shows_on_ros_and_opcua_and_reset_brings_it_back(line):
    watch = line['watch']
    assert watch.set_param('/strip_sim', 'sensor.fault_channel', 3).successful
    try:
        _failed_sensor(line, watch)
    finally:
        watch.set_param('/strip_sim', 'sensor.fault_channel', 0)


def _failed_sensor(line, watch):
    t0 = time.monotonic()
    watch.until(lambda: watch.line['channel 3']['state'] == 'faulted', 30,
                'channel 3 to be faulted on /strip/line_status')
    print(f'channel 3 faulted on /strip/line_status after {time.monotonic() - t0:.2f} s')
    assert watch.line['channel 3']['health_name'] == 'FAILURE'
    assert watch.line['channel 3']['_message']  # the reason
    others = {n: (watch.line[f'channel {n}']['state'], watch.line[f'channel {n}']['_message'])
              for n in (1, 2, 4, 5)}
    assert all(v[0] in ('controlling', 'saturated') for v in others.values()), others

    async def read():
        client = await _connect(line)
        async with client:
            health = await (await _node(client, 'Channels', 'Channel3', 'HealthName'))[0] \
                .read_value()
            message = await (await _node(client, 'Channels', 'Channel3', 'Message'))[0] \
                .read_value()
            alarm = await (await _node(client, 'Alarms', 'Channel3', 'Active'))[0].read_value()
            other = await (await _node(client, 'Channels', 'Channel1', 'State'))[0].read_value()
            return health, message, alarm, other
    health, message, alarm, other = run(read())
    assert health == 'FAILURE' and message and alarm is True
    assert other in ('controlling', 'saturated')
    # a refused command: enabling control while channel 3's sensor is faulted
    out, last = run(_call_method(line, 'SetVibrationControl', True))
    assert 'BadInvalidState' in type(out).__name__, out
    assert last.startswith('BadInvalidState') and 'channel 3: sensor faulted' in last, last
    def refused():
        return [m for k, m in watch.commands if k.get('command') ==
                'set_vibration_control(true)' and k.get('success') == 'false']
    watch.until(refused, 20, 'the record of the refused command')
    assert 'sensor faulted' in refused()[-1].message
    # and a reset refused while the data is still bad
    out, last = run(_call_method(line, 'ResetFaults'))
    assert 'BadInvalidState' in type(out).__name__ and 'still bad' in last, last
    assert watch.set_param('/strip_sim', 'sensor.fault_channel', 0).successful
    # good data again: the fault stays latched until the operator's reset
    watch.until(lambda: 'reset_faults to resume' in watch.line['channel 3']['_message'], 30,
                'channel 3 to report good data on a latched fault')
    assert watch.line['channel 3']['state'] == 'faulted'
    out, last = run(_call_method(line, 'ResetFaults'))
    assert last.startswith('Good') and 'channels [3] reset' in out, (out, last)
    out, _ = run(_call_method(line, 'AcknowledgeAlarms'))
    assert 'acknowledged' in out
    watch.until(lambda: watch.line['channel 3']['state'] == 'controlling', 30,
                'channel 3 to control again')
    # and the line as a whole: its state follows the controllers' next /diagnostics
    watch.until(lambda: watch.line['line']['state'] == 'running', 30,
                'the line to say running again')


def test_killed_server_leaves_the_line_running_and_a_restarted_one_serves(line):
    """The OPC UA server is non-critical: killed, the line goes on and the launcher
    restarts it (back-off 0.5 s); the restarted server serves."""
    watch, tmp = line['watch'], line['tmp']
    pids_file = next((tmp / 'log').glob('*/pids.yaml'))
    killed = yaml.safe_load(pids_file.read_text())['strip_opcua']
    os.kill(killed, signal.SIGKILL)
    watch.spin(0.5)
    t_line = float(watch.plant['sim_time_s'])
    try:
        watch.until(lambda: float(watch.plant['sim_time_s']) > t_line + 2.0, 60,
                    'the line to go on without the OPC UA server')
        watch.until(lambda: yaml.safe_load(pids_file.read_text())['strip_opcua'] != killed,
                    60, 'the launcher to restart the OPC UA server (a new pid in pids.yaml)')
    except AssertionError as exc:
        raise AssertionError(f'{exc}\n{logs(line)}') from None
    assert line['proc'].poll() is None, logs(line)
    assert 'strip_opcua restarted (pid' in (tmp / 'strip-line.out').read_text(), logs(line)
    log = next((tmp / 'log').glob('*/strip_opcua.log'))

    async def read():
        error = None
        deadline = time.monotonic() + 90.0  # within run()'s timeout: fail with the log
        while time.monotonic() < deadline:
            try:
                client = await _connect(line, 'hmi')
                async with client:
                    node, _ = await _node(client, 'Line', 'State')
                    await asyncio.sleep(0.5)
                    return await node.read_value()
            except Exception as exc:  # noqa: BLE001 - not serving yet: retry
                error = exc
                await asyncio.sleep(1.0)
        raise AssertionError(f'the restarted server did not serve in 90 s: {error!r}; '
                             f'{log.read_text()[-3000:]}\n{logs(line)}')
    assert run(read(), timeout=150) == 'running'


def _node_opcua(tmp: Path):
    """Path of an installed node-opcua-client (npm), or a skip with the reason."""
    node, npm = shutil.which('node'), shutil.which('npm')
    if node is None or npm is None:
        pytest.skip('Node.js/npm not installed: the node-opcua client test needs them')
    cache = Path(os.environ.get('STRIP_NODE_OPCUA_DIR', Path(sys.prefix) / 'node_opcua'))
    if not (cache / 'node_modules' / 'node-opcua-client').exists():
        cache.mkdir(parents=True, exist_ok=True)
        (cache / 'package.json').write_text(json.dumps(
            {'private': True, 'dependencies': {'node-opcua-client': '2.182.2'}}))
        proc = subprocess.run([npm, 'install', '--no-audit', '--no-fund'], cwd=cache,
                              capture_output=True, text=True, timeout=600)
        if proc.returncode != 0:
            pytest.skip(f'npm install node-opcua-client failed (no registry?): '
                        f'{proc.stderr.strip()[-300:]}')
    return node, cache


def test_node_opcua_reads_the_same_values(line):
    node, cache = _node_opcua(line['tmp'])
    from cryptography import x509
    from cryptography.hazmat.primitives.serialization import Encoding
    pem = line['tmp'] / 'client' / 'client_cert.pem'
    pem.write_bytes(x509.load_der_x509_certificate(line['cert'].read_bytes())
                    .public_bytes(Encoding.PEM))
    script = Path(__file__).with_name('node_opcua_read.js')
    watch = line['watch']
    proc = subprocess.run([node, str(script), line['url'], str(pem), str(line['key']),
                           'urn:strip-stabilizer:test-client', 'hmi', PASSWORDS['hmi'][1],
                           model.NAMESPACE_URI],
                          cwd=cache, capture_output=True, text=True, timeout=120,
                          env=dict(os.environ, NODE_PATH=str(cache / 'node_modules')))
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    results = [ln for ln in proc.stdout.splitlines() if ln.startswith('RESULT ')]
    assert results, proc.stdout[-2000:]
    got = json.loads(results[-1][len('RESULT '):])
    watch.spin(0.3)
    ros = watch.line
    assert got['State'] in ('running', 'fault') and ros['line']['state'] in ('running', 'fault')
    assert got['KPpf'] == pytest.approx(float(ros['line']['k_ppf_n_per_m']), rel=1e-3)
    assert got['Width'] == pytest.approx(float(ros['line']['width_m']), rel=1e-6)
    assert got['Margin'] == pytest.approx(float(ros['line']['margin']), rel=1e-6)
    assert got['TensionUnitId'] == model.unit_id('NEW')
