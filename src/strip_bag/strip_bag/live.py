"""`strip-bag live`: the Foxglove WebSocket server on the running line (started by
`strip-line run`).

A sibling of the recorder: it discovers the graph's topics the same way (the project's
topics at once, the rest by polling the graph) and advertises each as a Foxglove channel
with its ros2msg schema and cdr encoding.  It subscribes to a topic raw (serialized CDR,
never deserialized in Python) only while at least one client is subscribed to it, so with
no client it holds no data subscription at all; each received sample goes to the SDK,
which queues it per client and drops the oldest for a client that cannot keep up.
`--max-rate-hz` decimates every topic to that rate for all clients (the 1 kHz streams;
the slow topics are below it).  With `--parameters` the ROS parameters of every node are
read and set through the protocol (`/node.name`, through the standard parameter services,
so the nodes validate and refuse as for `ros2 param set`) and the graph's std_srvs
Trigger/SetBool services can be called; it is off by default.
"""

from __future__ import annotations

import queue
import signal
import threading
import time

import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.parameter import Parameter as RosParameter
from rclpy.parameter import parameter_value_to_python
from rclpy.parameter_client import AsyncParameterClient

from foxglove.websocket import ServerListener

from strip_bag import foxglove_server as fs
from strip_bag import msgdefs
from strip_bag.record import ALWAYS, known_topics, message_class, subscription_qos

NODE_NAME = 'strip_foxglove_bridge'
SERVICE_TYPES = ('std_srvs/srv/Trigger', 'std_srvs/srv/SetBool')
CALL_TIMEOUT_S = 10.0


class _Listener(ServerListener):
    """The SDK's ServerListener: called on the server's threads."""

    def __init__(self, bridge: LiveBridge):
        self.bridge = bridge

    def on_subscribe(self, client, channel):
        if self.bridge.subscribers.add(channel.id, client.id):
            self.bridge.requests.put(('subscribe', channel.topic))

    def on_unsubscribe(self, client, channel):
        if self.bridge.subscribers.remove(channel.id, client.id):
            self.bridge.requests.put(('unsubscribe', channel.topic))

    def on_get_parameters(self, client, param_names, request_id=None):
        return self.bridge.params.get(param_names)

    def on_set_parameters(self, client, parameters, request_id=None):
        return self.bridge.params.set(parameters)


class LiveBridge(Node):
    """Graph topics -> Foxglove channels; raw subscriptions while clients want them."""

    def __init__(self, options: fs.ServerOptions, topics=None, discovery_period_s=0.5,
                 **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        import foxglove
        from foxglove.websocket import Capability
        self.options = options
        self.wanted = set(topics) if topics else None
        self.limit = fs.RateLimit(options.max_rate_hz)
        self.subscribers = fs.Subscribers()
        self.requests: queue.SimpleQueue = queue.SimpleQueue()
        self.channels: dict[str, tuple] = {}  # topic -> (type, Channel, offered QoS)
        self.skipped: dict[str, str] = {}
        self._raw: dict[str, object] = {}
        self.forwarded = self.decimated = 0
        self.params = RosParameters(self) if options.parameters else None
        self._served_services: set = set()
        caps = [Capability.Parameters, Capability.Services] if options.parameters else []
        self.server = fs.start(options, listener=_Listener(self), capabilities=caps,
                               services=[] if options.parameters else None)
        self._foxglove = foxglove
        self.diagnostics_pub = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        for name, (type_name, offered) in known_topics().items():
            if self.wanted is None or name in self.wanted:
                self.advertise(name, type_name, [offered])
        self.create_timer(discovery_period_s, self.discover)
        self.create_timer(0.05, self.apply_requests)
        self.create_timer(1.0, self.publish_diagnostics)
        self.discover()

    @property
    def url(self) -> str:
        scheme = 'wss' if self.options.tls_cert else 'ws'
        return f'{scheme}://{self.options.host}:{self.server.port}'

    def discover(self):
        """Advertises every new topic (one type per topic: the first seen)."""
        for name, types in self.get_topic_names_and_types():
            if name in self.channels or name in self.skipped or not types:
                continue
            if self.wanted is not None and name not in self.wanted:
                continue
            infos = [i for i in self.get_publishers_info_by_topic(name)
                     if i.topic_type == types[0]]
            if not infos and name not in ALWAYS:
                continue  # no publisher yet: its QoS decides ours
            self.advertise(name, types[0], [i.qos_profile for i in infos])
        if self.params is not None:
            self._discover_services()

    def advertise(self, name: str, type_name: str, offered_qos: list) -> None:
        try:
            message_class(type_name)
            schema = fs.ros_schema(type_name)
        except (ImportError, AttributeError, msgdefs.MessageDefinitionError) as exc:
            self.skipped[name] = str(exc)
            self.get_logger().warning(f'not serving {name} ({type_name}): {exc}')
            return
        channel = self._foxglove.Channel(name, message_encoding='cdr', schema=schema)
        self.channels[name] = (type_name, channel, list(offered_qos))

    def apply_requests(self):
        """Subscribes/unsubscribes as the clients asked (on the executor's thread)."""
        while True:
            try:
                what, topic = self.requests.get_nowait()
            except queue.Empty:
                return
            if what == 'subscribe' and topic not in self._raw and topic in self.channels:
                type_name, channel, offered = self.channels[topic]
                infos = [i.qos_profile for i in self.get_publishers_info_by_topic(topic)
                         if i.topic_type == type_name]
                self._raw[topic] = self.create_subscription(
                    message_class(type_name), topic,
                    lambda data, c=channel, t=topic: self._forward(c, t, data),
                    subscription_qos(infos or offered), raw=True)
            elif what == 'unsubscribe' and topic in self._raw:
                self.destroy_subscription(self._raw.pop(topic))

    def _forward(self, channel, topic: str, data: bytes) -> None:
        now = time.time_ns()
        if self.limit.allow(topic, now):
            channel.log(data, log_time=now)
            self.forwarded += 1
        else:
            self.decimated += 1

    def _discover_services(self):
        new = []
        for name, types in self.get_service_names_and_types():
            if name in self._served_services or not types or types[0] not in SERVICE_TYPES:
                continue
            self._served_services.add(name)
            new.append(ros_service(self, name, types[0]))
        if new:
            self.server.add_services(new)

    def publish_diagnostics(self):
        status = DiagnosticStatus(name='strip_bag: foxglove bridge', hardware_id='strip_bag',
                                  level=DiagnosticStatus.OK,
                                  message=f'serving on {self.url}')
        values = {'url': self.url, 'clients': self.subscribers.count(),
                  'channels': len(self.channels), 'subscribed_topics': len(self._raw),
                  'forwarded': self.forwarded, 'decimated': self.decimated,
                  'max_rate_hz': self.options.max_rate_hz,
                  'parameters': self.options.parameters}
        status.values = [KeyValue(key=k, value=str(v)) for k, v in values.items()]
        msg = DiagnosticArray(status=[status])
        msg.header.stamp = self.get_clock().now().to_msg()
        self.diagnostics_pub.publish(msg)

    def close(self):
        self.server.stop()


def _wait(future, what: str):
    """Blocks a server thread until the executor (main thread) completes the future."""
    done = threading.Event()
    future.add_done_callback(lambda _: done.set())
    if not done.wait(CALL_TIMEOUT_S):
        future.cancel()
        raise TimeoutError(f'{what}: no answer within {CALL_TIMEOUT_S:g} s')
    return future.result()


class RosParameters:
    """Foxglove parameters `/node.name` <-> the nodes' standard parameter services."""

    def __init__(self, node: Node):
        self.node = node
        self._clients: dict[str, AsyncParameterClient] = {}
        self._lock = threading.Lock()

    def _client(self, fqn: str) -> AsyncParameterClient:
        with self._lock:
            if fqn not in self._clients:
                self._clients[fqn] = AsyncParameterClient(self.node, fqn)
            return self._clients[fqn]

    def _nodes(self) -> list[str]:
        me = self.node.get_fully_qualified_name()
        out = []
        for name, ns in self.node.get_node_names_and_namespaces():
            fqn = ns.rstrip('/') + '/' + name
            if fqn != me and not name.startswith('_'):
                out.append(fqn)
        return sorted(set(out))

    def _read(self, fqn: str, names=None) -> dict:
        client = self._client(fqn)
        if not client.wait_for_services(timeout_sec=CALL_TIMEOUT_S):
            self.node.get_logger().warning(f'{fqn}: no parameter services')
            return {}
        if names is None:
            names = list(_wait(client.list_parameters(), f'list {fqn}').result.names)
        result = _wait(client.get_parameters(names), f'get {fqn}')
        return {n: v for n, v in zip(names, result.values) if v.type}

    def get(self, param_names: list[str]) -> list:
        """Every parameter of every node for [], else the named ones."""
        wanted: dict[str, list | None] = {}
        if not param_names:
            wanted = {fqn: None for fqn in self._nodes()}
        for full in param_names:
            fqn, _, name = full.partition('.')
            if name:
                lst = wanted.setdefault(fqn, [])
                if lst is not None:
                    lst.append(name)
        out = []
        for fqn, names in wanted.items():
            try:
                values = self._read(fqn, names)
            except TimeoutError as exc:
                self.node.get_logger().warning(str(exc))
                continue
            out += [to_foxglove(f'{fqn}.{n}', v) for n, v in sorted(values.items())]
        return out

    def set(self, parameters: list) -> list:
        """Sets through SetParameters; a refusal is reported to the clients as a status
        with the node's reason; returns the values in force afterwards."""
        from foxglove import StatusLevel
        by_node: dict[str, list] = {}
        for p in parameters:
            fqn, _, name = p.name.partition('.')
            by_node.setdefault(fqn, []).append((name, p.get_value()))
        out = []
        for fqn, items in by_node.items():
            try:
                current = self._read(fqn, [n for n, _ in items])
                ros = [RosParameter(n, value=coerce(v, current.get(n))) for n, v in items]
                results = _wait(self._client(fqn).set_parameters(ros), f'set {fqn}').results
                for (name, _), r in zip(items, results):
                    if not r.successful:
                        self.node.server.publish_status(
                            f'{fqn}: {name} refused: {r.reason}', StatusLevel.Error)
                after = self._read(fqn, [n for n, _ in items])
            except (TimeoutError, TypeError, ValueError) as exc:
                self.node.server.publish_status(f'{fqn}: {exc}', StatusLevel.Error)
                continue
            out += [to_foxglove(f'{fqn}.{n}', v) for n, v in sorted(after.items())]
        return out


def coerce(value, current):
    """An integer from the client for a double parameter is a double (JSON has one number
    type); otherwise the value as given (the node refuses a wrong type)."""
    from rcl_interfaces.msg import ParameterType
    if current is not None and current.type == ParameterType.PARAMETER_DOUBLE \
            and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    if current is not None and current.type == ParameterType.PARAMETER_DOUBLE_ARRAY \
            and isinstance(value, list):
        return [float(v) for v in value]
    return value


def to_foxglove(name: str, value):
    """A rcl_interfaces ParameterValue as a foxglove Parameter."""
    from foxglove import Parameter, ParameterType
    from rcl_interfaces.msg import ParameterType as RosType
    native = parameter_value_to_python(value)
    if value.type == RosType.PARAMETER_DOUBLE:
        return Parameter(name, value=float(native), type=ParameterType.Float64)
    if value.type == RosType.PARAMETER_DOUBLE_ARRAY:
        return Parameter(name, value=[float(v) for v in native],
                         type=ParameterType.Float64Array)
    if value.type == RosType.PARAMETER_BYTE_ARRAY:
        return Parameter(name, value=bytes(native), type=ParameterType.ByteArray)
    if isinstance(native, (list, tuple)):
        native = list(native)
    return Parameter(name, value=native)


def _srv_schema(type_name: str):
    """ServiceSchema of a std_srvs type: request and response as ros2msg over cdr."""
    import foxglove
    pkg, _, name = type_name.split('/')
    text = None
    for share in msgdefs.share_dirs():
        path = share / pkg / 'srv' / f'{name}.srv'
        if path.is_file():
            text = path.read_text()
            break
    if text is None:
        raise msgdefs.MessageDefinitionError(f'no definition for {type_name}')
    lines = text.splitlines()
    cut = next((i for i, line in enumerate(lines) if line.strip() == '---'), len(lines))
    request, response = '\n'.join(lines[:cut]), '\n'.join(lines[cut + 1:])

    def part(suffix, body):
        return foxglove.MessageSchema(encoding='cdr', schema=foxglove.Schema(
            name=f'{pkg}/srv/{name}_{suffix}', encoding='ros2msg', data=body.strip().encode()))
    return foxglove.ServiceSchema(name=type_name, request=part('Request', request),
                                  response=part('Response', response))


def ros_service(node: Node, name: str, type_name: str):
    """A foxglove Service that forwards a call (CDR) to the ROS service `name`."""
    from importlib import import_module

    import foxglove
    from rclpy.serialization import deserialize_message, serialize_message
    pkg, _, cls_name = type_name.split('/')
    srv = getattr(import_module(f'{pkg}.srv'), cls_name)
    client = node.create_client(srv, name)

    def handler(request) -> bytes:
        if request.encoding != 'cdr':
            raise ValueError(f'{name}: request encoding {request.encoding!r}; only cdr')
        ros_request = deserialize_message(request.payload, srv.Request)
        if not client.service_is_ready():
            raise RuntimeError(f'{name} is not available')
        node.get_logger().info(f'service call {name} from client {request.client_id}')
        return serialize_message(_wait(client.call_async(ros_request), name))
    return foxglove.Service(name, schema=_srv_schema(type_name), handler=handler)


def run(options: fs.ServerOptions, topics=None, nice: int = 10) -> int:
    """Serves until SIGINT/SIGTERM; returns the exit code.

    nice: added to the process's niceness before any thread starts (the SDK's threads
    inherit it), so on a busy machine the loop's processes get the CPU first."""
    import os

    from rclpy.experimental import EventsExecutor
    if nice:
        try:
            os.nice(nice)
        except OSError as exc:
            fs.say(f'warning: cannot lower the priority (nice {nice}): {exc}', err=True)
    for warning in fs.check_options(options):
        fs.say(warning, err=True)
    stop = threading.Event()
    rclpy.init(signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    node = None
    try:
        node = LiveBridge(options, topics)
        executor = EventsExecutor()
        executor.add_node(node)
        rate = f'at most {options.max_rate_hz:g} Hz per topic' if options.max_rate_hz \
            else 'every message'
        fs.say(f'foxglove server on {node.url} ({fs.SUBPROTOCOL}; {rate}; parameters '
               f'and services {"on" if options.parameters else "off"})')
        while not stop.is_set() and rclpy.ok():
            executor.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.close()
            node.destroy_node()
        rclpy.try_shutdown()
    return 0
