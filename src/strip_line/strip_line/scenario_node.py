"""strip_scenario: executes a scenario timeline on simulated time (strip_line.scenario).

Publishes the strip's true tension on /strip/tension_true (std_msgs/Float64 [N],
reliable transient-local; the plant follows it and its tension meter reports on
/strip/tension) every ``tension_period_s`` of simulated time and at every step, sets
parameters on the plant, controllers and scheduler at their times through the standard
parameter services, calls their operator command services (``command:`` events), and
exits with code 0 when the scenario's duration is reached (the
launcher then stops the line).  A parameter change or a command that a node rejects is
logged as an error with its reason and counted; ``fail_on_rejected`` makes the node exit
with code 3 at the end.
"""

from __future__ import annotations

import signal
import sys
import time

import rclpy
from rcl_interfaces.msg import ParameterType
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from rclpy.signals import SignalHandlerOptions
from std_msgs.msg import Float64
from std_srvs.srv import SetBool, Trigger
from strip_model.scenario import CommandQueue
from strip_model.scenario_schema import SCENARIO_SCHEMA

from strip_ros_common import qos, topics
from strip_ros_common.params import declare_schema

from .scenario import KGF_TO_N, ScenarioError, load_scenario


class ScenarioNode(Node):
    def __init__(self, **kwargs):
        super().__init__('strip_scenario', **kwargs)

        v = declare_schema(self, SCENARIO_SCHEMA).values
        path = v['scenario_file']
        self.targets = {'plant': [v['targets.plant']],
                        'controllers': list(v['targets.controllers']),
                        'scheduler': [n for n in [v['targets.scheduler']] if n]}
        self.tension_period_s = v['tension_period_s']
        self.service_timeout_s = v['service_timeout_s']
        self.publish_tension_enabled = v['publish_tension']
        self.fail_on_rejected = v['fail_on_rejected']
        if not path:
            raise ValueError('scenario_file is required (-p scenario_file:=FILE)')
        self.scenario = load_scenario(path)
        self.pub = self.create_publisher(Float64, topics.TENSION_TRUE, qos.latched())
        self._param_clients = {}
        self._service_clients = {}
        self.pending = []  # (action, node_name, first_try_wall)
        self.commands = CommandQueue(self.service_timeout_s)
        self._rejected = 0
        self.last_t = -1.0
        self.next_tension_t = 0.0
        self.last_tension = None
        self.done = False
        self.publish_tension(self.scenario.tension_at(0.0))
        self.speed_pub, self.last_speed = None, None
        if self.scenario.initial_line_speed_m_s is not None and self.publish_tension_enabled:
            self.speed_pub = self.create_publisher(Float64, topics.LINE_SPEED, qos.latched())
            self.publish_speed(self.scenario.line_speed_at(0.0))
        self.get_logger().info(
            f'scenario {self.scenario.name!r}: {self.scenario.duration_s:g} s, '
            f'{len(self.scenario.actions)} parameter changes, '
            f'{len(self.scenario.commands)} commands, '
            f'{len(self.scenario.segments)} tension changes')

    def publish_tension(self, value_n: float) -> None:
        if not self.publish_tension_enabled:
            return
        self.pub.publish(Float64(data=float(value_n)))
        if self.last_tension is None or abs(value_n - self.last_tension) > 0.5 * KGF_TO_N \
                and not self.scenario.ramping(self.last_t):
            self.get_logger().info(f'true tension {value_n / KGF_TO_N:.0f} kgf')
        self.last_tension = value_n

    @property
    def rejected(self) -> int:
        """Parameter changes and commands refused or not delivered."""
        return self._rejected + self.commands.rejected

    def service(self, node: str, command):
        key = (node, command.name)
        if key not in self._service_clients:
            srv = SetBool if command.service_type == 'SetBool' else Trigger
            self._service_clients[key] = self.create_client(srv, f'{node}/{command.name}')
        return self._service_clients[key]

    def _send_commands(self) -> None:
        send, errors = self.commands.due(time.monotonic(),
                                         lambda n, c: self.service(n, c).service_is_ready())
        for text in errors:
            self.get_logger().error(text)
        for node, command in send:
            request = (SetBool.Request(data=command.value) if command.value is not None
                       else Trigger.Request())
            self.service(node, command).call_async(request).add_done_callback(
                lambda f, node=node: self._answered(node, f))

    def _answered(self, node: str, future) -> None:
        try:
            res = future.result()
            success, message = res.success, res.message
        except Exception as exc:  # noqa: BLE001 - a failed call is a refused command
            success, message = False, str(exc)
        text = self.commands.answered(node, success, message)
        if success:
            self.get_logger().info(text)
        else:
            self.get_logger().error(text)

    def publish_speed(self, value_m_s: float) -> None:
        """Line speed [m/s] on /strip/line_speed (latched: on change only)."""
        self.speed_pub.publish(Float64(data=float(value_m_s)))
        if self.last_speed is None or not self.scenario.speed_segments or all(
                not seg.start_s <= self.last_t < seg.end_s
                for seg in self.scenario.speed_segments):
            self.get_logger().info(f'line speed {value_m_s:g} m/s')
        self.last_speed = value_m_s

    def client(self, name: str) -> AsyncParameterClient:
        if name not in self._param_clients:
            self._param_clients[name] = AsyncParameterClient(self, name)
        return self._param_clients[name]

    def tick(self) -> None:
        now = self.get_clock().now().nanoseconds * 1e-9
        if now <= self.last_t:
            self._retry_pending()
            return
        for at, text in self.scenario.logs_between(self.last_t, now):
            self.get_logger().info(f't={at:g} s: {text}')
        for action in self.scenario.actions_between(self.last_t, now):
            for name in self._node_names(action.target, action.parameters):
                self.pending.append((action, name, time.monotonic()))
        for command in self.scenario.commands_between(self.last_t, now):
            for name in self._node_names(command.target, command.call):
                self.commands.add(command, name, time.monotonic())
        tension = self.scenario.tension_at(now)
        if now >= self.next_tension_t or tension != self.last_tension:
            self.publish_tension(tension)
            self.next_tension_t = now + self.tension_period_s
            if self.speed_pub is not None:
                speed = self.scenario.line_speed_at(now)
                if speed != self.last_speed:
                    self.publish_speed(speed)
        self.last_t = now
        self._retry_pending()
        if now >= self.scenario.duration_s and not self.pending and not self.commands:
            self.get_logger().info(f'scenario {self.scenario.name!r} finished at t={now:.2f} s'
                                   + (f' ({self.rejected} change(s) rejected)'
                                      if self.rejected else ''))
            self.done = True

    def _node_names(self, target: str, what) -> list:
        """The nodes a scenario event for ``target`` goes to (a warning when none)."""
        names = self.targets.get(target, [target])
        if not names:
            self.get_logger().warning(f'no {target} in this line: skipping {what}')
        return names

    def _retry_pending(self) -> None:
        self._send_commands()
        still = []
        for action, name, since in self.pending:
            cli = self.client(name)
            if not cli.services_are_ready():
                if time.monotonic() - since > self.service_timeout_s:
                    self._rejected += 1
                    self.get_logger().error(f'{name} is not reachable: could not set '
                                            f'{action.parameters}')
                else:
                    still.append((action, name, since))
                continue
            self._send(cli, action, name)
        self.pending = still

    def _send(self, cli, action, name) -> None:
        names = list(action.parameters)
        future = cli.describe_parameters(names)

        def described(fut):
            types = {}
            try:
                for n, d in zip(names, fut.result().descriptors):
                    types[n] = d.type
            except Exception:  # noqa: BLE001 - describe failed: send as written
                pass
            params = [Parameter(n, value=_coerce(v, types.get(n))) for n, v in
                      action.parameters.items()]
            set_future = cli.set_parameters(params)
            set_future.add_done_callback(lambda f: self._result(f, action, name, params))

        future.add_done_callback(described)

    def _result(self, future, action, name, params) -> None:
        try:
            results = future.result().results
        except Exception as exc:  # noqa: BLE001
            self._rejected += 1
            self.get_logger().error(f'setting {action.parameters} on {name} failed: {exc}')
            return
        for p, r in zip(params, results):
            if r.successful:
                self.get_logger().info(f't={action.at_s:g} s: {name} {p.name} = {p.value}')
            else:
                self._rejected += 1
                self.get_logger().error(f't={action.at_s:g} s: {name} rejected {p.name} = '
                                        f'{p.value}: {r.reason}')


def _coerce(value, ptype):
    """Integers written for double parameters (YAML 0 for 0.0) become floats."""
    if ptype == ParameterType.PARAMETER_DOUBLE and isinstance(value, int) \
            and not isinstance(value, bool):
        return float(value)
    if ptype == ParameterType.PARAMETER_DOUBLE_ARRAY and isinstance(value, list):
        return [float(v) for v in value]
    return value


def main(args=None) -> int:
    stop = []  # SIGINT/SIGTERM end the loop between callbacks
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.append(True))
    node = None
    code = 0
    try:
        node = ScenarioNode()
        executor = EventsExecutor()
        executor.add_node(node)
        while rclpy.ok() and not node.done and not stop:
            executor.spin_once(timeout_sec=0.005)
            node.tick()
        if node.done and node.fail_on_rejected and node.rejected:
            code = 3
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (ValueError, ScenarioError, ParameterException) as exc:
        print(f'strip_scenario: {exc}', file=sys.stderr)
        code = 2
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return code


if __name__ == '__main__':
    raise SystemExit(main())
