"""strip_opcua: the OPC UA server process (docs/opcua.md).

A separate process, never on the control path: it subscribes only to /strip/line_status
(10 Hz) and /strip/gap_trend (10 Hz blocks), calls the nodes' command services for the
OPC UA methods, and publishes the strip data of SetStripData.  rclpy spins in a thread
of its own; asyncua's event loop runs in the main thread (Jazzy's executors are not
asyncio; spinning rclpy from the event loop every 10 ms cost three times the CPU).

    strip_opcua [--ros-args ...]                       # serve (ros2 run strip_opcua strip_opcua)
    strip_opcua --export-nodeset FILE.xml              # write the NodeSet2 file, no ROS
"""

from __future__ import annotations

import asyncio
import logging
import math
import signal
import sys
import threading
import time
from pathlib import Path

from . import model
from .server import CommandError, ServerConfig, Snapshot, StripOpcServer

log = logging.getLogger('strip_opcua')

# name: (default, description)
PARAMETERS = {
    'host': ('127.0.0.1', 'address to bind (127.0.0.1: this machine only)'),
    'port': (4840, 'TCP port (4840 is the OPC UA default)'),
    'security_policies': (['Basic256Sha256_SignAndEncrypt'],
                          'endpoint security: Basic256Sha256_SignAndEncrypt, '
                          'Basic256Sha256_Sign, Aes256Sha256RsaPss_SignAndEncrypt, None'),
    'allow_anonymous': (False, 'accept anonymous sessions (as viewers)'),
    'pki_dir': ('opcua/pki', 'own certificate (own/), trusted/ and rejected/ client '
                'certificates'),
    'users_file': ('opcua/users.yaml', 'logins and roles (strip-opcua-user)'),
    'stale_after_s': (1.0, 'values turn Bad_NoCommunication when their ROS source is older '
                      'than this [s] (wall clock)'),
    'refresh_period_s': (0.1, 'address space refresh period [s]'),
    'tension_source': ('scenario', 'scenario: SetStripData is refused (the scenario or the '
                       'tension meter publishes /strip/tension); opcua: SetStripData publishes '
                       'it'),
    'tension_min_n': (3922.66, "lowest tension SetStripData accepts [N] (the scheduler's)"),
    'tension_max_n': (14709.98, "highest tension SetStripData accepts [N] (the scheduler's)"),
    'controller_nodes': (['/strip_ppf_controller'], 'controller node names (their command '
                         'services)'),
    'plant_node': ('/strip_sim', 'plant node name (reset service)'),
    'scheduler_node': ('/gain_scheduler', 'gain scheduler node name ("" = none)'),
    'status_node': ('/strip_status', 'line status node name (acknowledge service)'),
    'service_timeout_s': (5.0, 'wall time to wait for a command service [s]'),
}


class RosSide:
    """The rclpy node: latest line status and trend blocks, command services, publishers."""

    def __init__(self, node):
        from diagnostic_msgs.msg import DiagnosticArray
        from std_msgs.msg import Float64, Float64MultiArray

        from strip_ros_common import qos, topics
        self.node = node
        self.p = {name: node.get_parameter(name).value for name in PARAMETERS}
        self._lock = threading.Lock()
        self._line_status = None
        self._line_status_wall = math.nan
        self._trends: dict[int, tuple] = {}
        self._rings: dict[int, tuple] = {}
        node.create_subscription(DiagnosticArray, topics.LINE_STATUS, self._on_line_status,
                                 qos.latched())
        node.create_subscription(Float64MultiArray, topics.GAP_TREND, self._on_trend,
                                 qos.events(depth=10))
        self.tension_pub = node.create_publisher(Float64, topics.TENSION, qos.latched())
        true_topic = getattr(topics, 'TENSION_TRUE', None)
        self.tension_true_pub = (node.create_publisher(Float64, true_topic, qos.latched())
                                 if true_topic else None)
        self.coil_pub = node.create_publisher(Float64MultiArray, topics.COIL, qos.latched())
        self.speed_pub = node.create_publisher(Float64, topics.LINE_SPEED, qos.latched())
        self.diag_pub = node.create_publisher(DiagnosticArray, topics.DIAGNOSTICS, qos.events())
        self._clients = {}
        # every command service's client made now, matched long before an operator calls
        from std_srvs.srv import SetBool, Trigger
        for n in self.p['controller_nodes']:
            for service in ('set_vibration_control', 'set_flatness_control'):
                self._client(SetBool, f'{n}/{service}')
            self._client(Trigger, f'{n}/reset_faults')
        for name in (self.p['plant_node'] + '/reset', self.p['status_node'] +
                     '/acknowledge_alarms') + ((self.p['scheduler_node'] + '/reset_guard',)
                                                if self.p['scheduler_node'] else ()):
            self._client(Trigger, name)
        self.last_command = ''
        self.sessions_note = ''
        node.create_timer(1.0, self._publish_diagnostics)

    # --- inputs -------------------------------------------------------------------------
    def _on_line_status(self, msg) -> None:
        doc = {}
        for st in msg.status:
            entry = {kv.key: kv.value for kv in st.values}
            lv = st.level
            entry['_level'] = lv[0] if isinstance(lv, (bytes, bytearray)) else int(lv)
            entry['_message'] = st.message
            doc[st.name] = entry
        with self._lock:
            self._line_status, self._line_status_wall = doc, time.time()

    def _on_trend(self, msg) -> None:
        import numpy as np

        from strip_ros_common.trend import decode_trend
        try:
            blocks = decode_trend(msg)
            period = float(msg.data[1])
        except (ValueError, IndexError) as exc:
            self.node.get_logger().warning(f'trend block rejected: {exc}',
                                           throttle_duration_sec=5.0)
            return
        now = time.time()
        n = model.TREND_SAMPLES
        with self._lock:
            for channel, start, gaps, forces in blocks:
                ring = self._rings.get(channel)
                if ring is None or start < ring[0]:
                    ring = (start, np.full(n, np.nan), np.full(n, np.nan))
                g = np.concatenate([ring[1], gaps])[-n:]
                f = np.concatenate([ring[2], forces])[-n:]
                first = start + (len(gaps) - n) * period
                self._rings[channel] = (start, g, f)
                self._trends[channel] = (first, period, g, f, now)

    def snapshot(self) -> Snapshot:
        with self._lock:
            return Snapshot(self._line_status, self._line_status_wall, dict(self._trends),
                            time.time())

    # --- commands -------------------------------------------------------------------------
    def _client(self, srv_type, name: str):
        key = (srv_type, name)
        if key not in self._clients:
            self._clients[key] = self.node.create_client(srv_type, name)
        return self._clients[key]

    async def _call(self, srv_type, name: str, request, required: bool = True):
        """(success, message) of one service call; CommandError when it is not there."""
        cli = self._client(srv_type, name)
        timeout = self.p['service_timeout_s']
        # an optional service (a node that may not offer it) is looked for briefly
        end = time.monotonic() + (timeout if required else min(timeout, 0.5))
        while not cli.service_is_ready():
            if time.monotonic() > end:
                if not required:
                    return None
                raise CommandError('BadNotConnected', f'service {name} not available '
                                   f'within {timeout:g} s')
            await asyncio.sleep(0.02)
        future = cli.call_async(request)
        while not future.done():
            if time.monotonic() > end + timeout:
                raise CommandError('BadTimeout', f'no answer from {name} within {timeout:g} s')
            await asyncio.sleep(0.005)
        res = future.result()
        return res.success, res.message

    async def call(self, name: str, *args) -> str:
        from std_srvs.srv import SetBool, Trigger
        self.node.get_logger().info(f'OPC UA command {name}{args}')
        self.last_command = f'{name}{args}'
        if name in ('SetVibrationControl', 'SetFlatnessControl'):
            if len(args) != 1 or not isinstance(args[0], bool):
                raise CommandError('BadTypeMismatch', f'{name} takes one Boolean, got {args!r}')
            service = 'set_vibration_control' if name == 'SetVibrationControl' else \
                'set_flatness_control'
            return await self._on_every(SetBool, service, SetBool.Request(data=args[0]))
        if name == 'AcknowledgeAlarms':
            ok, text = await self._call(Trigger, self.p['status_node'] + '/acknowledge_alarms',
                                        Trigger.Request())
            if not ok:
                raise CommandError('BadInvalidState', text)
            return text
        if name == 'ResetFaults':
            return await self._reset_faults()
        if name == 'SetStripData':
            return self._set_strip_data(*args)
        raise CommandError('BadMethodInvalid', f'unknown method {name}')

    async def _on_every(self, srv_type, service: str, request) -> str:
        results = []
        for node_name in self.p['controller_nodes']:
            ok, text = await self._call(srv_type, f'{node_name}/{service}', request)
            if not ok:
                raise CommandError('BadInvalidState', f'{node_name}: {text}')
            results.append(f'{node_name}: {text}')
        return '; '.join(results)

    async def _reset_faults(self) -> str:
        from std_srvs.srv import Trigger
        done, refused = [], []
        targets = []
        with self._lock:
            alarms = [e for name, e in (self._line_status or {}).items()
                      if name.startswith('alarm: ')]
        # the plant's reset puts the simulated strip at rest: only for a latched contact
        if any(e.get('source', '').startswith('strip_sim') and e.get('active') == 'true'
               and 'contact' in e.get('_message', '') for e in alarms):
            targets.append(self.p['plant_node'] + '/reset')
        if self.p['scheduler_node']:
            targets.append(self.p['scheduler_node'] + '/reset_guard')
        targets += [n + '/reset_faults' for n in self.p['controller_nodes']]
        for target in targets:
            answer = await self._call(Trigger, target, Trigger.Request(), required=False)
            if answer is None:
                continue
            (done if answer[0] else refused).append(f'{target}: {answer[1]}')
        if refused:
            raise CommandError('BadInvalidState', '; '.join(refused))
        return '; '.join(done) or 'no latched fault to reset'

    def _set_strip_data(self, *args) -> str:
        from std_msgs.msg import Float64, Float64MultiArray
        if self.p['tension_source'] != 'opcua':
            raise CommandError('BadInvalidState', 'SetStripData is refused: line.tension_source '
                               'is "scenario" (set it to "opcua" to let the PLC set the strip '
                               'data)')
        if len(args) != 4:
            raise CommandError('BadArgumentsMissing', f'SetStripData takes 4 values (width m, '
                               f'thickness m, tension N, line speed m/s), got {len(args)}')
        try:
            w, h, t, v = model.validate_strip_data(
                *args, tension_range_n=(self.p['tension_min_n'], self.p['tension_max_n']))
        except TypeError as exc:
            raise CommandError('BadTypeMismatch', str(exc)) from None
        except ValueError as exc:
            raise CommandError('BadOutOfRange', str(exc)) from None
        self.coil_pub.publish(Float64MultiArray(data=[w, h]))
        self.tension_pub.publish(Float64(data=t))
        if self.tension_true_pub is not None:  # simulation: the plant follows it
            self.tension_true_pub.publish(Float64(data=t))
        self.speed_pub.publish(Float64(data=v))
        text = f'strip {w:g} m x {h * 1e3:g} mm, tension {t:.1f} N, line speed {v:g} m/s'
        self.node.get_logger().info(f'SetStripData: {text}')
        return text

    def _publish_diagnostics(self) -> None:
        from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
        with self._lock:
            age = time.time() - self._line_status_wall
        if not age <= self.p['stale_after_s']:
            level, message = 1, ('no /strip/line_status yet' if math.isnan(age) else
                                 f'/strip/line_status {age:.1f} s old: values Bad')
        else:
            level, message = 0, 'serving'
        arr = DiagnosticArray()
        arr.header.stamp = self.node.get_clock().now().to_msg()
        arr.status.append(DiagnosticStatus(
            level=bytes([level]), name=f'{self.node.get_name()}: server',
            hardware_id='strip_opcua', message=message, values=[
                KeyValue(key='endpoint', value=self.endpoint),
                KeyValue(key='last_command', value=self.last_command)]))
        self.diag_pub.publish(arr)

    endpoint = ''


def config_from(p: dict) -> ServerConfig:
    return ServerConfig(host=p['host'], port=int(p['port']),
                        security_policies=tuple(p['security_policies']),
                        allow_anonymous=bool(p['allow_anonymous']), pki_dir=Path(p['pki_dir']),
                        users_file=Path(p['users_file']), stale_after_s=p['stale_after_s'],
                        refresh_period_s=p['refresh_period_s'],
                        tension_range_n=(p['tension_min_n'], p['tension_max_n']))


async def _serve(ros: RosSide) -> None:
    server = StripOpcServer(config_from(ros.p), commands=ros)
    ros.endpoint = server.config.endpoint
    stop = asyncio.Event()
    loop = asyncio.get_running_loop()

    def on_signal(*_):
        loop.call_soon_threadsafe(stop.set)
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, on_signal)
    await server.build()
    if not server.user_manager.store.users:
        log.warning('no users in %s: nobody can log in (add one with strip-opcua-user add)',
                    server.config.users_file)
    await server.start()
    ros.node.get_logger().info(f'OPC UA server on {server.config.endpoint}')
    try:
        await server.serve(ros.snapshot, stop)
    finally:
        stop.set()
        try:
            await asyncio.wait_for(server.stop(), timeout=5.0)
        except TimeoutError:
            log.warning('the OPC UA server did not stop within 5 s')


async def _export(path: Path) -> None:
    server = StripOpcServer(ServerConfig())
    await server.build()
    await server.export_nodeset(path)


def main(args=None) -> int:
    argv = list(sys.argv[1:] if args is None else args)
    logging.basicConfig(level=logging.INFO, format='[%(levelname)s] [strip_opcua]: %(message)s')
    for noisy in ('asyncua', 'asyncua.server', 'asyncua.common'):
        logging.getLogger(noisy).setLevel(logging.WARNING)
    if argv[:1] == ['--export-nodeset']:
        if len(argv) < 2:
            print('strip_opcua: --export-nodeset needs a file name', file=sys.stderr)
            return 2
        asyncio.run(_export(Path(argv[1])))
        print(f'strip_opcua: NodeSet2 written to {argv[1]}')
        return 0
    import rclpy
    from rclpy.experimental import EventsExecutor
    from rclpy.signals import SignalHandlerOptions

    from strip_ros_common.params import descriptor
    rclpy.init(args=['strip_opcua'] + argv, signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node('strip_opcua')
    code = 0
    try:
        for name, (default, text) in PARAMETERS.items():
            node.declare_parameter(name, default, descriptor(name, default, text,
                                                             read_only=True))
        ros = RosSide(node)
        if ros.p['tension_source'] not in ('scenario', 'opcua'):
            raise ValueError(f'tension_source must be scenario or opcua, got '
                             f'{ros.p["tension_source"]!r}')
        config_from(ros.p)  # validate before serving
        executor = EventsExecutor()
        executor.add_node(node)
        running = threading.Event()
        running.set()

        def spin():
            while running.is_set() and rclpy.ok():
                executor.spin_once(timeout_sec=0.05)

        thread = threading.Thread(target=spin, name='rclpy', daemon=True)
        thread.start()
        try:
            asyncio.run(_serve(ros))
        finally:
            running.clear()
            thread.join(timeout=2.0)
    except (ValueError, OSError) as exc:
        print(f'strip_opcua: {exc}', file=sys.stderr)
        code = 2
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return code


if __name__ == '__main__':
    raise SystemExit(main())
