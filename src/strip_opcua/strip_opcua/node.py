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

from .commands import CommandError, OperatorCommands, TrendRings, server_health
from .parameters import PARAMETERS
from .server import ServerConfig, Snapshot, StripOpcServer

log = logging.getLogger('strip_opcua')


class RosSide:
    """The rclpy node: latest line status and trend blocks, command services, publishers;
    the methods' logic is commands.OperatorCommands."""

    def __init__(self, node):
        from diagnostic_msgs.msg import DiagnosticArray
        from rcl_interfaces.srv import SetParameters
        from std_msgs.msg import Float64, Float64MultiArray
        from std_srvs.srv import SetBool, Trigger

        from strip_ros_common import qos, topics
        self.node = node
        self.p = {name: node.get_parameter(name).value for name in PARAMETERS}
        self._lock = threading.Lock()
        self._line_status = None
        self._line_status_wall = math.nan
        self._line_time_s = 0.0  # line (simulated) time of the newest line status
        self.rings = TrendRings()
        node.create_subscription(DiagnosticArray, topics.LINE_STATUS, self._on_line_status,
                                 qos.latched())
        node.create_subscription(Float64MultiArray, topics.GAP_TREND, self._on_trend,
                                 qos.events(depth=10))
        publish = {}  # SetStripData's topics (TENSION_TRUE: the simulated plant's tension)
        for key, msg_type, topic in (('coil', Float64MultiArray, topics.COIL),
                                     ('tension', Float64, topics.TENSION),
                                     ('tension_true', Float64, topics.TENSION_TRUE),
                                     ('line_speed', Float64, topics.LINE_SPEED)):
            pub = node.create_publisher(msg_type, topic, qos.latched())
            publish[key] = lambda value, pub=pub, t=msg_type: pub.publish(t(data=value))
        self.diag_pub = node.create_publisher(DiagnosticArray, topics.DIAGNOSTICS, qos.events())
        self.commands = OperatorCommands(self.p, self._call, publish, self._latest_status,
                                         node.get_logger().info)
        self._types = {'SetBool': SetBool, 'Trigger': Trigger, 'SetParameters': SetParameters}
        self._clients = {}
        for kind, name in self.commands.services():  # matched long before an operator calls
            self._client(kind, name)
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
        line_time = _seconds(doc.get('line', {}).get('line_time_s'))
        with self._lock:
            self._line_status, self._line_status_wall = doc, time.time()
            if line_time is not None:
                self._line_time_s = line_time

    def _latest_status(self):
        with self._lock:
            return self._line_status

    def _on_trend(self, msg) -> None:
        from strip_ros_common.trend import decode_trend
        try:
            blocks = decode_trend(msg)
            period = float(msg.data[1])
        except (ValueError, IndexError) as exc:
            self.node.get_logger().warning(f'trend block rejected: {exc}',
                                           throttle_duration_sec=5.0)
            return
        now = time.time()
        with self._lock:
            self.rings.add(blocks, period, now)

    def snapshot(self) -> Snapshot:
        with self._lock:
            return Snapshot(self._line_status, self._line_status_wall, dict(self.rings.trends),
                            time.time())

    # --- commands -------------------------------------------------------------------------
    async def call(self, name: str, *args) -> str:
        return await self.commands.call(name, *args)

    def _client(self, kind: str, name: str):
        key = (kind, name)
        if key not in self._clients:
            self._clients[key] = self.node.create_client(self._types[kind], name)
        return self._clients[key]

    def _request(self, kind: str, fields: dict):
        if kind != 'SetParameters':
            return self._types[kind].Request(**fields)
        from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
        return self._types[kind].Request(parameters=[Parameter(name=name, value=ParameterValue(
            type=ParameterType.PARAMETER_STRING, string_value=value))
            for name, value in fields['parameters'].items()])

    async def _call(self, kind: str, name: str, fields: dict, required: bool = True):
        """One service call as commands.OperatorCommands expects it: (success, message) of
        a std_srvs call, [(successful, reason)] of SetParameters; CommandError when the
        service is not there (None if not required)."""
        cli = self._client(kind, name)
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
        future = cli.call_async(self._request(kind, fields))
        while not future.done():
            if time.monotonic() > end + timeout:
                raise CommandError('BadTimeout', f'no answer from {name} within {timeout:g} s')
            await asyncio.sleep(0.005)
        res = future.result()
        if kind == 'SetParameters':
            return [(r.successful, r.reason) for r in res.results]
        return res.success, res.message

    def _publish_diagnostics(self) -> None:
        from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
        from builtin_interfaces.msg import Time
        with self._lock:
            age = time.time() - self._line_status_wall
            line_ns = int(round(self._line_time_s * 1e9))
        level, message = server_health(age, self.p['stale_after_s'])
        arr = DiagnosticArray()
        # stamped with the line's time as the other nodes' /diagnostics are, from the line
        # status (at most one status period old) rather than /clock: following the plant's
        # 200 Hz /clock cost this process about 4 % of a core (bench/bench_graph.py)
        arr.header.stamp = Time(sec=line_ns // 10**9, nanosec=line_ns % 10**9)
        arr.status.append(DiagnosticStatus(
            level=bytes([level]), name=f'{self.node.get_name()}: server',
            hardware_id='strip_opcua', message=message, values=[
                KeyValue(key='endpoint', value=self.endpoint),
                KeyValue(key='last_command', value=self.commands.last_command)]))
        self.diag_pub.publish(arr)

    endpoint = ''


def _seconds(text) -> float | None:
    """A line time [s] from its /strip/line_status text; None unless finite and >= 0."""
    try:
        value = float(text)
    except (TypeError, ValueError):
        return None
    return value if math.isfinite(value) and value >= 0 else None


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
        ros = RosSide(node)  # ValueError for a tension_source other than scenario, opcua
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
