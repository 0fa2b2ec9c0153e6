"""strip_scenario: executes a scenario timeline on simulated time (strip_line.scenario).

Publishes /strip/tension (std_msgs/Float64 [N], reliable transient-local) every
``tension_period_s`` of simulated time and at every step, sets parameters on the plant,
controllers and scheduler at their times through the standard parameter services, and
exits with code 0 when the scenario's duration is reached (the launcher then stops the
line).  A parameter change that a node rejects is logged as an error with its reason
and counted; ``fail_on_rejected`` makes the node exit with code 3 at the end.
"""

from __future__ import annotations

import signal
import sys
import time

import rclpy
from rcl_interfaces.msg import ParameterDescriptor, ParameterType
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from rclpy.signals import SignalHandlerOptions
from std_msgs.msg import Float64

from strip_ros_common import qos, topics

from .scenario import KGF_TO_N, ScenarioError, load_scenario


class ScenarioNode(Node):
    def __init__(self, **kwargs):
        super().__init__('strip_scenario', **kwargs)

        def declare(name, default, text, read_only=True):
            return self.declare_parameter(
                name, default, ParameterDescriptor(description=text, read_only=read_only)).value

        path = declare('scenario_file', '', 'scenario YAML file (read-only)')
        self.targets = {
            'plant': [declare('targets.plant', '/strip_sim', 'plant node name')],
            'controllers': list(declare('targets.controllers', ['/strip_ppf_controller'],
                                        'controller node names')),
            'scheduler': [n for n in [declare('targets.scheduler', '/gain_scheduler',
                                              'scheduler node name ("" = none)')] if n],
        }
        self.tension_period_s = declare('tension_period_s', 0.01,
                                        'tension publishing period [s] (simulated time)')
        self.service_timeout_s = declare('service_timeout_s', 10.0,
                                         'wall time to wait for a target node [s]')
        self.publish_tension_enabled = declare(
            'publish_tension', True, "publish the scenario's tension (false when the line "
            'PLC sets it through the OPC UA server: line.tension_source opcua)')
        self.fail_on_rejected = declare('fail_on_rejected', False,
                                        'exit with code 3 if a node rejected a change')
        if not path:
            raise ValueError('scenario_file is required (-p scenario_file:=FILE)')
        self.scenario = load_scenario(path)
        self.pub = self.create_publisher(Float64, topics.TENSION, qos.latched())
        self._param_clients = {}
        self.pending = []  # (action, node_name, first_try_wall)
        self.rejected = 0
        self.last_t = -1.0
        self.next_tension_t = 0.0
        self.last_tension = None
        self.done = False
        self.publish_tension(self.scenario.tension_at(0.0))
        self.get_logger().info(
            f'scenario {self.scenario.name!r}: {self.scenario.duration_s:g} s, '
            f'{len(self.scenario.actions)} parameter changes, '
            f'{len(self.scenario.segments)} tension changes')

    def publish_tension(self, value_n: float) -> None:
        if not self.publish_tension_enabled:
            return
        self.pub.publish(Float64(data=float(value_n)))
        if self.last_tension is None or abs(value_n - self.last_tension) > 0.5 * KGF_TO_N \
                and not self.scenario.ramping(self.last_t):
            self.get_logger().info(f'tension {value_n / KGF_TO_N:.0f} kgf')
        self.last_tension = value_n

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
            names = self.targets.get(action.target, [action.target])
            if not names:
                self.get_logger().warning(f'no {action.target} in this line: '
                                          f'skipping {action.parameters}')
            for name in names:
                self.pending.append((action, name, time.monotonic()))
        tension = self.scenario.tension_at(now)
        if now >= self.next_tension_t or tension != self.last_tension:
            self.publish_tension(tension)
            self.next_tension_t = now + self.tension_period_s
        self.last_t = now
        self._retry_pending()
        if now >= self.scenario.duration_s and not self.pending:
            self.get_logger().info(f'scenario {self.scenario.name!r} finished at t={now:.2f} s'
                                   + (f' ({self.rejected} change(s) rejected)'
                                      if self.rejected else ''))
            self.done = True

    def _retry_pending(self) -> None:
        still = []
        for action, name, since in self.pending:
            cli = self.client(name)
            if not cli.services_are_ready():
                if time.monotonic() - since > self.service_timeout_s:
                    self.rejected += 1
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
            self.rejected += 1
            self.get_logger().error(f'setting {action.parameters} on {name} failed: {exc}')
            return
        for p, r in zip(params, results):
            if r.successful:
                self.get_logger().info(f't={action.at_s:g} s: {name} {p.name} = {p.value}')
            else:
                self.rejected += 1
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
