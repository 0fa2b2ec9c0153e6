"""The recorder node: raw subscriptions to every topic of the graph, written to an MCAP bag.

Topics are discovered by polling the graph every `discovery_period_s`; each new topic gets
a raw (serialized CDR) subscription whose QoS matches its publishers the way rosbag2
chooses it: reliable only if every publisher is reliable (a best-effort subscription
receives from both), transient-local only if every publisher is (to get latched values).
Callbacks only put bytes in a queue; a writer thread compresses and writes.

With a snapshot ring (``--snapshot``), every status on /diagnostics that turns ERROR (guard
trip, contact, a channel's fault, a dead channel) and every call of the
``~/snapshot`` service (std_srvs/Trigger: an operator's request) writes the time around
it to a bag of its own.  A recorder restarted into its bag (``--resume``) records the
gap as a WARN status on /diagnostics in the bag and in metadata.yaml.
"""

import signal
import sys
import threading
import time
from importlib import import_module
from pathlib import Path

import rclpy
import yaml
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rcl_interfaces.msg import ParameterDescriptor, ParameterEvent
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.parameter import parameter_value_to_python
from rclpy.parameter_client import AsyncParameterClient
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import serialize_message
from std_srvs.srv import Trigger

from strip_bag import msgdefs
from strip_bag.bagwriter import INFINITE_DURATION, QueuedBagWriter
from strip_ros_common import qos as graph_qos
from strip_ros_common import topics as graph_topics
from strip_ros_common.commands import OperatorCommands
from strip_ros_common.status_keys import Recorder as Keys

ALWAYS = ('/diagnostics', '/rosout', '/parameter_events', '/clock')
MATCH_CHECK_PERIOD_S = 0.05
"""How often the recorder looks for a newly matched publisher (to tell a waiting plant)."""
SUBSCRIPTION_DEPTH = 10000
"""Keep-last depth of every subscription: rides out a stall of the recorder process of
up to 10 s at 1 kHz (a few MB at most) before DDS overwrites unread samples."""


def known_topics() -> dict:
    """Project topics of known type, subscribed at start (no discovery delay).

    Maps name -> (type, QoS their publishers offer per strip_ros_common.qos).  The
    subscription QoS follows from that QoS the same way as for a discovered topic.
    """
    joint, stream = 'sensor_msgs/msg/JointState', graph_qos.control_stream()
    return {graph_topics.GAPS: (joint, stream),
            graph_topics.FORCE_COMMAND: (joint, stream),
            graph_topics.FORCE_APPLIED: (joint, stream),
            graph_topics.DISPLACEMENT_TRUE: (joint, stream),
            graph_topics.TENSION: ('std_msgs/msg/Float64', graph_qos.latched()),
            graph_topics.TENSION_TRUE: ('std_msgs/msg/Float64', graph_qos.latched()),
            graph_topics.COIL: ('std_msgs/msg/Float64MultiArray', graph_qos.latched()),
            graph_topics.DIAGNOSTICS: ('diagnostic_msgs/msg/DiagnosticArray',
                                       graph_qos.events()),
            graph_topics.OPERATOR_COMMANDS: ('diagnostic_msgs/msg/DiagnosticStatus',
                                             graph_qos.events(depth=20))}


def message_class(type_name: str):
    """The Python class of 'pkg/msg/Type'."""
    pkg, kind, name = msgdefs.split_type(type_name)
    return getattr(import_module(f'{pkg}.{kind}'), name)


def _duration_dict(duration) -> dict:
    ns = duration.nanoseconds
    if ns <= 0 or ns >= INFINITE_DURATION['sec'] * 10**9:
        return dict(INFINITE_DURATION)
    return {'sec': ns // 10**9, 'nsec': ns % 10**9}


def qos_to_dict(qos) -> dict:
    """An rclpy QoSProfile as rosbag2 writes it in metadata version 9."""
    def enum_name(value):
        return value.name.lower()
    return {'history': enum_name(qos.history), 'depth': int(qos.depth),
            'reliability': enum_name(qos.reliability), 'durability': enum_name(qos.durability),
            'deadline': _duration_dict(qos.deadline), 'lifespan': _duration_dict(qos.lifespan),
            'liveliness': enum_name(qos.liveliness),
            'liveliness_lease_duration': _duration_dict(qos.liveliness_lease_duration),
            'avoid_ros_namespace_conventions': bool(qos.avoid_ros_namespace_conventions)}


def subscription_qos(publisher_qos: list) -> QoSProfile:
    """QoS that receives from all these publishers (rosbag2's adaptation rule)."""
    reliable = bool(publisher_qos) and all(
        q.reliability == ReliabilityPolicy.RELIABLE for q in publisher_qos)
    latched = bool(publisher_qos) and all(
        q.durability == DurabilityPolicy.TRANSIENT_LOCAL for q in publisher_qos)
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=SUBSCRIPTION_DEPTH,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)


class Recorder(Node):
    """Subscribes raw to the graph's topics and feeds a QueuedBagWriter."""

    def __init__(self, writer: QueuedBagWriter, topics=None, discovery_period_s=0.5,
                 gap_reason=None, **kwargs):
        super().__init__('strip_bag_recorder', **kwargs)
        self.writer = writer
        self.wanted = set(topics) if topics else None
        self.topic_ids: dict[tuple, int] = {}
        self.skipped: dict[tuple, str] = {}
        self._raw_subscriptions = []
        self._reported_error = False
        self.parameters: dict[str, dict] = {}  # node -> {name: value}, kept up to date
        self._param_clients = {}
        self._param_busy = set()
        self._param_tries = {}
        self.create_subscription(ParameterEvent, '/parameter_events', self._on_parameter_event,
                                 QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE))
        self.diagnostics_pub = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self.create_timer(discovery_period_s, self.discover)
        self.create_timer(1.0, self.publish_diagnostics)
        self._matched: dict[str, tuple[int, bool]] = {}
        self._heard: set[int] = set()  # topic ids a message came in on
        self._subscription_topic_ids: list[int] = []
        self.create_timer(MATCH_CHECK_PERIOD_S, self._check_matches)
        self.snapshots_requested = 0
        self._levels: dict[str, int] = {}
        if writer.snapshot is not None:
            self.create_subscription(DiagnosticArray, graph_topics.DIAGNOSTICS,
                                     self._watch_faults, graph_qos.events())
            self.create_service(Trigger, '~/snapshot', self._on_snapshot_request)
        if writer.named is not None:
            self.declare_parameter('named_recording_name', '', ParameterDescriptor(
                description='name (a plain folder name) of the next named recording '
                '~/start_named_recording opens in <bag>/named/; empty: named_<date_time>'))
            commands = OperatorCommands(self, after=lambda changed: self.publish_diagnostics())
            commands.trigger('start_named_recording', self._start_named)
            commands.trigger('stop_named_recording', self._stop_named)
        for name, (type_name, offered) in known_topics().items():
            if self.wanted is None or name in self.wanted:
                self.subscribe(name, type_name, [offered])
        self.gap = None
        bag = writer.bag
        if bag is not None and bag.resumed_after_ns is not None:
            self._record_gap(bag.resumed_after_ns, gap_reason or 'recorder restarted')
        self.discover()

    def _record_gap(self, last_ns, reason):
        """The hole a restart left: WARN status written into the bag and published."""
        now = time.time_ns()
        gap_s = (now - last_ns) * 1e-9
        self.gap = (last_ns, now, reason)
        status = DiagnosticStatus(level=DiagnosticStatus.WARN, name='strip_bag: recorder',
                                  hardware_id='strip_bag',
                                  message=f'gap in the recording: {gap_s:.2f} s ({reason})')
        status.values = [KeyValue(key='gap_start_ns', value=str(last_ns)),
                         KeyValue(key='gap_end_ns', value=str(now)),
                         KeyValue(key='gap_s', value=f'{gap_s:.3f}'),
                         KeyValue(key='reason', value=reason)]
        msg = DiagnosticArray(status=[status])
        msg.header.stamp = self.get_clock().now().to_msg()
        self.writer.call(self.writer.bag.add_gap, last_ns, now, reason)
        topic_id = self.topic_ids.get((graph_topics.DIAGNOSTICS,
                                       'diagnostic_msgs/msg/DiagnosticArray'))
        if topic_id is not None:
            self.writer.put(topic_id, serialize_message(msg), now)
        self.diagnostics_pub.publish(msg)
        self.get_logger().warning(status.message)

    def matched_publishers(self) -> dict[str, tuple[int, bool]]:
        """Recorded topic -> (publishers its subscription has matched (DDS, not the
        graph), whether a message came in on it)."""
        counts: dict[str, tuple[int, bool]] = {}
        for sub, tid in zip(self._raw_subscriptions, self._subscription_topic_ids):
            n, heard = counts.get(sub.topic_name, (0, False))
            counts[sub.topic_name] = (n + sub.get_publisher_count(), heard or tid in self._heard)
        return counts

    def _check_matches(self):
        """A publisher matched or gone: publish the status at once (a lockstep plant
        waits for it before its first step)."""
        counts = self.matched_publishers()
        if counts != self._matched:
            self._matched = counts
            self.publish_diagnostics()

    def _watch_faults(self, msg):
        """A status that turns ERROR is a fault: snapshot around it."""
        for st in msg.status:
            level = st.level[0] if isinstance(st.level, bytes) else int(st.level)
            before = self._levels.get(st.name, 0)
            self._levels[st.name] = level
            if level == DiagnosticStatus.ERROR[0] and before != level \
                    and st.name != 'strip_bag: recorder':
                self.writer.trigger_snapshot(f'{st.name}: {st.message}')
                self.get_logger().info(f'snapshot: {st.name}: {st.message}')

    def _start_named(self) -> tuple:
        """~/start_named_recording (operator command): open the named recording."""
        name = self.get_parameter('named_recording_name').value or time.strftime(
            'named_%Y-%m-%d_%H-%M-%S')
        try:
            folder = self.writer.start_named(name)
        except (ValueError, OSError) as exc:
            return False, f'not started: {exc}', False
        return True, f'named recording {name!r} started in {folder}', True

    def _stop_named(self) -> tuple:
        """~/stop_named_recording (operator command): close the open named recording."""
        try:
            folder, messages, seconds = self.writer.stop_named()
        except (ValueError, OSError) as exc:
            return False, f'not stopped: {exc}', False
        return True, (f'named recording {folder.name!r} stopped: {messages} messages over '
                      f'{seconds:.1f} s in {folder}'), True

    def _on_snapshot_request(self, request, response):
        self.snapshots_requested += 1
        self.writer.trigger_snapshot(f'requested on {self.get_fully_qualified_name()}'
                                     '/snapshot')
        response.success = True
        response.message = 'snapshot of the time around now will be written'
        return response

    def discover(self):
        """Subscribes to every new (wanted) topic of a known message type; asks every new
        node for its parameters."""
        self._discover_nodes()
        for name, types in self.get_topic_names_and_types():
            if self.wanted is not None and name not in self.wanted:
                continue
            for type_name in types:
                key = (name, type_name)
                if key in self.topic_ids or key in self.skipped:
                    continue
                infos = [i for i in self.get_publishers_info_by_topic(name)
                         if i.topic_type == type_name]
                if not infos and name not in ALWAYS:
                    continue  # only subscribers so far: wait for a publisher to learn its QoS
                self.subscribe(name, type_name, [i.qos_profile for i in infos])

    def subscribe(self, name, type_name, offered_qos):
        """A raw subscription feeding the writer queue; a bag channel for it."""
        key = (name, type_name)
        try:
            cls = message_class(type_name)
            topic_id = self.writer.add_topic(name, type_name,
                                             [qos_to_dict(q) for q in offered_qos])
        except (ImportError, AttributeError, msgdefs.MessageDefinitionError) as exc:
            self.skipped[key] = str(exc)
            self.get_logger().warning(f'not recording {name} ({type_name}): {exc}')
            return
        except OSError as exc:
            self.skipped[key] = str(exc)
            self.get_logger().error(f'cannot add {name} to the bag: {exc}')
            return
        self.topic_ids[key] = topic_id
        put = self.writer.put
        heard = self._heard

        def on_message(data, tid=topic_id):
            put(tid, data, time.time_ns())
            if tid not in heard:
                heard.add(tid)

        self._raw_subscriptions.append(self.create_subscription(
            cls, name, on_message, subscription_qos(offered_qos), raw=True))
        self._subscription_topic_ids.append(topic_id)
        self.get_logger().info(f'recording {name} [{type_name}]')

    # -- parameters in force ------------------------------------------------------------
    def _discover_nodes(self):
        me = self.get_fully_qualified_name()
        for name, namespace in self.get_node_names_and_namespaces():
            fqn = (namespace.rstrip('/') + '/' + name) if namespace != '/' else '/' + name
            if (fqn == me or fqn in self.parameters or fqn in self._param_busy
                    or self._param_tries.get(fqn, 0) > 40):
                continue
            client = self._param_clients.get(fqn)
            if client is None:
                client = self._param_clients[fqn] = AsyncParameterClient(self, fqn)
            if not client.services_are_ready():
                self._param_tries[fqn] = self._param_tries.get(fqn, 0) + 1
                continue
            self._param_busy.add(fqn)
            client.list_parameters().add_done_callback(
                lambda future, fqn=fqn: self._on_list(fqn, future))

    def _on_list(self, fqn, future):
        result = future.result()
        if result is None:
            self._param_busy.discard(fqn)
            return
        names = list(result.result.names)
        self._param_clients[fqn].get_parameters(names).add_done_callback(
            lambda f, fqn=fqn, names=names: self._on_get(fqn, names, f))

    def _on_get(self, fqn, names, future):
        self._param_busy.discard(fqn)
        result = future.result()
        if result is None:
            return
        values = {n: parameter_value_to_python(v) for n, v in zip(names, result.values)}
        self.parameters[fqn] = values
        text = yaml.safe_dump({fqn: {'ros__parameters': values}}, sort_keys=True)
        try:
            self.writer.add_attachment(f'parameters/{fqn.strip("/")}.yaml', text.encode())
        except OSError as exc:
            self.get_logger().error(f'cannot store the parameters of {fqn}: {exc}')
            return
        self.get_logger().info(f'stored {len(values)} parameters of {fqn}')

    def _on_parameter_event(self, event):
        if event.node not in self.parameters:
            return  # the snapshot, when it comes, already holds the new value
        for p in list(event.new_parameters) + list(event.changed_parameters):
            self.parameters[event.node][p.name] = parameter_value_to_python(p.value)
        for p in event.deleted_parameters:
            self.parameters[event.node].pop(p.name, None)

    def parameters_yaml(self) -> str:
        """The parameters in force now, as a ROS parameter file of every node seen."""
        return yaml.safe_dump({n: {'ros__parameters': v} for n, v in self.parameters.items()},
                              sort_keys=True)

    def publish_diagnostics(self):
        w = self.writer
        status = DiagnosticStatus(name=Keys.NAME, hardware_id=Keys.HARDWARE_ID)
        if w.error:
            status.level, status.message = DiagnosticStatus.ERROR, w.error
            if not self._reported_error:
                self._reported_error = True
                self.get_logger().error(f'{w.error}: messages are being discarded')
        elif w.snapshot_error:
            status.level, status.message = DiagnosticStatus.ERROR, w.snapshot_error
        elif w.named_error:
            status.level, status.message = DiagnosticStatus.ERROR, w.named_error
        elif w.dropped:
            status.level = DiagnosticStatus.WARN
            status.message = f'{w.dropped} messages dropped (writer queue full)'
        elif self.gap is not None and time.time_ns() - self.gap[1] < 10e9:
            status.level = DiagnosticStatus.WARN
            status.message = (f'recording again after a gap of '
                              f'{(self.gap[1] - self.gap[0]) * 1e-9:.2f} s ({self.gap[2]})')
        else:
            status.level = DiagnosticStatus.OK
            status.message = 'recording' if w.bag is not None else 'snapshots only'
        values = {Keys.TOPICS: len(self.topic_ids), Keys.RECEIVED: w.received,
                  Keys.WRITTEN: w.written, Keys.DROPPED: w.dropped, 'lost_after_error': w.lost,
                  'queue_depth': w.queue.qsize()}
        for topic, (n, heard) in sorted(self._matched.items()):
            values[Keys.PUBLISHERS_PREFIX + topic] = n
            values[Keys.HEARD_PREFIX + topic] = str(heard).lower()
        if w.bag is not None:
            values.update({'bag': str(w.bag.bag_dir), 'file': w.bag.files[-1]['path'],
                           'splits': len(w.bag.files), 'deleted_splits': len(w.bag.deleted),
                           'bytes': w.bag.bytes_written})
        if w.named is not None:
            values[Keys.NAMED_RECORDING] = (str(w.named.active.bag_dir)
                                            if w.named.active is not None else 'none')
        if w.snapshot is not None:
            values.update({'snapshots': len(w.snapshot.written),
                           'snapshot_open': w.snapshot.active is not None,
                           'snapshot_dir': str(w.snapshot.parent)})
        status.values = [KeyValue(key=k, value=str(v)) for k, v in values.items()]
        msg = DiagnosticArray(status=[status])
        msg.header.stamp = self.get_clock().now().to_msg()
        self.diagnostics_pub.publish(msg)


def run(writer: QueuedBagWriter, topics, discovery_period_s, gap_reason=None) -> int:
    """Spins the recorder until SIGINT/SIGTERM; closes the bag.  Returns the exit code."""
    from rclpy.experimental import EventsExecutor
    stop = threading.Event()
    rclpy.init(signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    node = None
    try:
        node = Recorder(writer, topics, discovery_period_s, gap_reason)
        executor = EventsExecutor()
        executor.add_node(node)
        where = writer.folder if writer.folder is not None else writer.snapshot.parent
        print(f'strip-bag: recording to {where}', flush=True)
        while not stop.is_set() and rclpy.ok():
            executor.spin_once(timeout_sec=0.1)
        _drain(executor, writer)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        try:
            if node is not None:
                _store_final_parameters(node, writer)
                node.destroy_node()
            rclpy.try_shutdown()
        finally:
            ok = writer.close()
    bag = writer.bag
    if bag is not None:
        print(f'strip-bag: {writer.written} messages in {bag.bag_dir} '
              f'({len(bag.files)} file(s), {len(bag.deleted)} deleted by retention); '
              f'dropped {writer.dropped}', file=sys.stderr)
    if writer.snapshot is not None:
        print(f'strip-bag: {len(writer.snapshot.written)} snapshot(s) in '
              f'{writer.snapshot.parent}', file=sys.stderr)
    if writer.named is not None and writer.named.written:
        print(f'strip-bag: {len(writer.named.written)} named recording(s) in '
              f'{writer.named.parent}', file=sys.stderr)
    if not ok:
        print(f'strip-bag: error: {writer.error or writer.snapshot_error}', file=sys.stderr)
        return 1
    return 0


def _drain(executor, writer, idle_s: float = 0.3, limit_s: float = 4.0) -> None:
    """After a stop signal, take what DDS still holds for us (a recorder that fell behind
    on a loaded machine has seconds of samples queued): spin until nothing arrived for
    idle_s, at most limit_s."""
    end = time.monotonic() + limit_s
    last_count, last_change = writer.received, time.monotonic()
    while rclpy.ok() and time.monotonic() < end:
        executor.spin_once(timeout_sec=0.05)
        now = time.monotonic()
        if writer.received != last_count:
            last_count, last_change = writer.received, now
        elif now - last_change >= idle_s:
            return


def _store_final_parameters(node, writer):
    """parameters.yaml (bag folder and attachment): every node's parameters at the end."""
    if not node.parameters or writer.error or writer.bag is None:
        return
    text = node.parameters_yaml()
    try:
        (writer.bag.bag_dir / 'parameters.yaml').write_text(text)
        writer.add_attachment('parameters.yaml', text.encode())
    except OSError as exc:
        node.get_logger().error(f'cannot write parameters.yaml: {exc}')


def bag_folder(output, name) -> Path:
    """DIR/NAME, NAME defaulting to the local time YYYY-MM-DD_HH-MM-SS."""
    return Path(output) / (name or time.strftime('%Y-%m-%d_%H-%M-%S'))
