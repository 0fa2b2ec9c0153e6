"""`strip-line param` and `strip-line echo`: what `ros2 param` and `ros2 topic echo` do,
for the PyPI install that has no ros2cli.

    strip-line param list [NODE]              every parameter name (of every node)
    strip-line param get NODE NAME            'Double value is: 2000.0'
    strip-line param set NODE NAME VALUE      through SetParameters: the node validates;
                                              a refusal prints its reason, exit 1
    strip-line param dump NODE                the node's parameters as a parameter file
    strip-line echo TOPIC [--rate HZ] [--count N] [--once]

Both run a short-lived rclpy node on the current ROS_DOMAIN_ID (so they see the line the
shell's environment points at), talk through the standard parameter services or a normal
subscription, and print YAML as ros2cli does.  Exit codes: 0 done, 1 refused or failed,
2 usage (unknown node or topic, bad value).
"""

from __future__ import annotations

import math
import os
import sys
import time

import yaml

TYPE_NAMES = {1: 'Boolean', 2: 'Integer', 3: 'Double', 4: 'String', 5: 'Byte array',
              6: 'Boolean', 7: 'Integer', 8: 'Double', 9: 'String'}


class ToolError(Exception):
    """Unknown node or topic, no answer, bad value: one line, exit 2."""


CONFIG_HELP = ('line configuration whose line.ros_domain_id and discovery to use (default: '
               'the packaged one; ROS_DOMAIN_ID etc. in the environment win)')


def add_parsers(sub) -> None:
    param = sub.add_parser('param', help='list, get, set or dump the parameters of a node '
                           '(standard parameter services, like ros2 param)')
    pp = param.add_subparsers(dest='param_command', required=True)
    lst = pp.add_parser('list', help='parameter names of NODE (or of every node)')
    lst.add_argument('node', nargs='?')
    get = pp.add_parser('get', help='the value of one parameter')
    get.add_argument('node')
    get.add_argument('name')
    st = pp.add_parser('set', help='set one parameter (the node validates it)')
    st.add_argument('node')
    st.add_argument('name')
    st.add_argument('value', help='YAML value: 2000.0, true, [1, 2], text')
    dump = pp.add_parser('dump', help="the node's parameters as a ROS parameter file")
    dump.add_argument('node')
    for p in (lst, get, st, dump):
        p.add_argument('--timeout', type=float, default=5.0, metavar='S',
                       help='wait this long for the node (default 5 s)')
        p.add_argument('--config', help=CONFIG_HELP)

    echo = sub.add_parser('echo', help='print the messages of a topic, decoded (like ros2 '
                          'topic echo)')
    echo.add_argument('topic')
    echo.add_argument('--rate', type=float, default=0.0, metavar='HZ',
                      help='print at most HZ messages a second (0 = every message)')
    echo.add_argument('--count', type=int, default=0, metavar='N',
                      help='exit after N messages')
    echo.add_argument('--once', action='store_true', help='print one message and exit')
    echo.add_argument('--timeout', type=float, default=10.0, metavar='S',
                      help='wait this long for the topic to appear (default 10 s)')
    echo.add_argument('--config', help=CONFIG_HELP)


class _Session:
    """An rclpy context and a hidden node for one command."""

    def __init__(self, name: str):
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        self.rclpy = rclpy
        self.ctx = rclpy.Context()
        rclpy.init(context=self.ctx)
        self.node = rclpy.create_node(f'_strip_line_{name}_{os.getpid()}', context=self.ctx,
                                      start_parameter_services=False)
        self.executor = SingleThreadedExecutor(context=self.ctx)
        self.executor.add_node(self.node)

    def wait(self, predicate, timeout_s: float):
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            value = predicate()
            if value:
                return value
            self.executor.spin_once(timeout_sec=0.05)
        return predicate()

    def result(self, future, timeout_s: float, what: str):
        if not self.wait(future.done, timeout_s):
            raise ToolError(f'no answer from {what} within {timeout_s:g} s')
        return future.result()

    def close(self):
        try:
            self.executor.remove_node(self.node)
            self.node.destroy_node()
        finally:
            self.rclpy.try_shutdown(context=self.ctx)


def _fqn(node: str) -> str:
    return node if node.startswith('/') else '/' + node


def _nodes(session) -> list[str]:
    out = []
    for name, ns in session.node.get_node_names_and_namespaces():
        if not name.startswith('_'):
            out.append(ns.rstrip('/') + '/' + name)
    return sorted(set(out))


def _client(session, node: str, timeout_s: float):
    from rclpy.parameter_client import AsyncParameterClient
    client = AsyncParameterClient(session.node, node)
    if not session.wait(client.services_are_ready, timeout_s):
        known = ', '.join(_nodes(session)) or 'none'
        raise ToolError(f'node {node} not found or has no parameter services (nodes on '
                        f'domain {os.environ.get("ROS_DOMAIN_ID", "0")}: {known})')
    return client


def describe_value(value) -> str:
    """'Double value is: 2000.0', as ros2 param get prints it."""
    from rclpy.parameter import parameter_value_to_python
    native = parameter_value_to_python(value)
    kind = TYPE_NAMES.get(value.type, 'Unknown')
    if value.type == 0:
        return 'Parameter not set.'
    if isinstance(native, (list, tuple)) or value.type >= 5:
        return f'{kind} values are: {list(native)}'
    return f'{kind} value is: {native}'


def parse_value(text: str, current=None):
    """A YAML value; an integer for a double parameter becomes a double."""
    from rcl_interfaces.msg import ParameterType
    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError:
        value = text
    if value is None:
        raise ToolError(f'empty value {text!r}')
    if current is not None:
        if current.type == ParameterType.PARAMETER_DOUBLE and isinstance(value, int) \
                and not isinstance(value, bool):
            value = float(value)
        elif current.type == ParameterType.PARAMETER_DOUBLE_ARRAY and isinstance(value, list):
            value = [float(v) for v in value]
    return value


def cmd_param(args) -> int:
    session = _Session('param')
    try:
        if args.param_command == 'list':
            nodes = [_fqn(args.node)] if args.node else _nodes(session)
            for node in nodes:
                client = _client(session, node, args.timeout)
                names = session.result(client.list_parameters(), args.timeout,
                                       node).result.names
                if not args.node:
                    print(f'{node}:')
                for name in sorted(names):
                    print(f'  {name}')
            return 0
        node = _fqn(args.node)
        client = _client(session, node, args.timeout)
        if args.param_command == 'dump':
            from rclpy.parameter import parameter_value_to_python
            names = list(session.result(client.list_parameters(), args.timeout,
                                        node).result.names)
            values = session.result(client.get_parameters(names), args.timeout, node).values
            params = {n: parameter_value_to_python(v) for n, v in zip(names, values)}
            print(yaml.safe_dump({node: {'ros__parameters': params}}, sort_keys=True),
                  end='')
            return 0
        current = session.result(client.get_parameters([args.name]), args.timeout,
                                 node).values[0]
        if args.param_command == 'get':
            if current.type == 0:
                print('Parameter not set.')
                return 1
            print(describe_value(current))
            return 0
        from rclpy.parameter import Parameter
        value = parse_value(args.value, current if current.type else None)
        try:
            param = Parameter(args.name, value=value)
        except (TypeError, ValueError) as exc:
            raise ToolError(f'cannot send {args.value!r} as a parameter value: {exc}') \
                from None
        result = session.result(client.set_parameters([param]), args.timeout,
                                node).results[0]
        if result.successful:
            print('Set parameter successful')
            return 0
        print(f'Setting parameter failed: {result.reason}')
        return 1
    finally:
        session.close()


def message_to_dict(msg):
    """A ROS message as plain YAML-able data, fields in definition order."""
    if hasattr(msg, 'get_fields_and_field_types'):
        return {f: message_to_dict(getattr(msg, f)) for f in msg.get_fields_and_field_types()}
    if isinstance(msg, (list, tuple)) or type(msg).__name__ in ('ndarray', 'array'):
        return [message_to_dict(v) for v in msg]
    if isinstance(msg, bytes):
        return list(msg) if len(msg) != 1 else msg[0]
    if hasattr(msg, 'item'):  # numpy scalar
        return msg.item()
    return msg


def message_to_yaml(msg) -> str:
    return yaml.safe_dump(message_to_dict(msg), sort_keys=False, default_flow_style=False,
                          allow_unicode=True)


def _echo_qos(infos):
    """Receives from every publisher of the topic (reliable/transient local only if all
    publishers are), keep last 10."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    reliable = bool(infos) and all(i.qos_profile.reliability == ReliabilityPolicy.RELIABLE
                                   for i in infos)
    latched = bool(infos) and all(
        i.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for i in infos)
    return QoSProfile(depth=10,
                      reliability=ReliabilityPolicy.RELIABLE if reliable
                      else ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if latched
                      else DurabilityPolicy.VOLATILE)


def cmd_echo(args) -> int:
    from importlib import import_module
    if args.rate < 0 or not math.isfinite(args.rate):
        raise ToolError(f'--rate must be >= 0 Hz, got {args.rate}')
    session = _Session('echo')
    try:
        node = session.node

        def publishers():
            return [i for i in node.get_publishers_info_by_topic(args.topic)]
        infos = session.wait(publishers, args.timeout)
        if not infos:
            topics = ', '.join(sorted(n for n, _ in node.get_topic_names_and_types()))
            raise ToolError(f'no publisher of {args.topic} within {args.timeout:g} s '
                            f'(topics: {topics or "none"})')
        type_name = infos[0].topic_type
        pkg, kind, name = type_name.split('/')
        cls = getattr(import_module(f'{pkg}.{kind}'), name)
        period = 1.0 / args.rate if args.rate > 0 else 0.0
        limit = 1 if args.once else args.count
        state = {'printed': 0, 'due': -math.inf}

        def on_message(msg):
            now = time.monotonic()
            if period:
                if now < state['due']:
                    return
                # on schedule: at most `rate` a second on average, no burst after a stall
                due = now if state['due'] == -math.inf else state['due']
                state['due'] = max(due + period, now + 0.5 * period)
            sys.stdout.write(message_to_yaml(msg) + '---\n')
            sys.stdout.flush()
            state['printed'] += 1
        node.create_subscription(cls, args.topic, on_message,
                                 _echo_qos([i for i in infos if i.topic_type == type_name]))
        while session.rclpy.ok(context=session.ctx) and (not limit
                                                         or state['printed'] < limit):
            session.executor.spin_once(timeout_sec=0.1)
        return 0
    finally:
        session.close()


def main(args) -> int:
    """Runs `param` or `echo`; maps errors to exit codes."""
    try:
        return cmd_param(args) if args.command == 'param' else cmd_echo(args)
    except ToolError as exc:
        print(f'strip-line: error: {exc}', file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        return 0
