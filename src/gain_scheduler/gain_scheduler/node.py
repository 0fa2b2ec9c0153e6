"""ROS 2 node: online PPF gain limit from the strip model, and the instability guard.

On each tension (and coil) change it computes g(T) and K_crit(T) (eqs. 48-50) with the
core and sets ``k_ppf = margin (K_crit - k_neg)`` on every controller node through their
parameter services.  The node is plumbing: parameters from strip_model.scheduler_schema,
what it does on each input, timer tick and parameter change in
strip_model.scheduler_runtime.SchedulerRuntime (the worker jobs and the sending round in
strip_model.scheduler_work, the scheduling rules in strip_model.schedule.GainSchedule,
the gain-push policy and the guard's cap in strip_model.schedule_supervision, the tension
cross-check in strip_model.tension_check.CrossCheckRunner), the status values in
gain_scheduler.status.  Interface: docs/scheduler.md.
"""

from __future__ import annotations

import time
from concurrent.futures import ThreadPoolExecutor

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64, Float64MultiArray
from strip_model.schedule_supervision import settings_problem
from strip_model.scheduler_runtime import WORKERS, SchedulerRuntime
from strip_model.scheduler_schema import SCHEDULER_SCHEMA

from strip_ros_common import qos, topics
from strip_ros_common.commands import OperatorCommands
from strip_ros_common.main import run_node
from strip_ros_common.params import declare_schema
from strip_ros_common.status_keys import Scheduler as Keys

from gain_scheduler.status import schedule_status

LEVELS = (DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR)
TICK_PERIOD_S = 0.02
"""The timer that applies the worker's results, runs the hold and the ramp [s, wall]."""


class ControllerClients:
    """The controllers' parameter services (strip_model.scheduler_runtime.ControllerLinks)
    through rclpy's AsyncParameterClient (never blocking)."""

    def __init__(self, node: Node, names: list[str]):
        self.clients = {n: AsyncParameterClient(node, n) for n in names}

    def ready(self, name: str) -> bool:
        return self.clients[name].services_are_ready()

    def send(self, name: str, k: float, tuning: dict | None):
        request = [Parameter('k_ppf', value=float(k))]
        if tuning is None:
            return self.clients[name].set_parameters(request)
        request += [Parameter(n, value=v) for n, v in tuning.items()]
        return self.clients[name].set_parameters_atomically(request)  # filter, tables, gain

    def get_controls(self, name: str, names: list[str]):
        return self.clients[name].get_parameters(names)


class GainSchedulerNode(Node):
    """Schedules k_ppf on the controllers and guards against instability."""

    def __init__(self, node_name: str = 'gain_scheduler', **kwargs):
        super().__init__(node_name, **kwargs)
        self.params = declare_schema(self, SCHEDULER_SCHEMA, check=settings_problem)
        v = self.params.values
        names = [n if n.startswith('/') else '/' + n for n in v['controller_nodes']]
        self._pools = {name: ThreadPoolExecutor(max_workers=1, thread_name_prefix=name)
                       for name in WORKERS}
        self._param_clients = ControllerClients(self, names)
        self._schedule_pub = self.create_publisher(DiagnosticStatus, topics.SCHEDULE,
                                                   qos.latched())
        self._diag_pub = self.create_publisher(DiagnosticArray, topics.DIAGNOSTICS,
                                               qos.events())
        self.core = SchedulerRuntime(
            v, names, topics.gap_names(), {n: p.submit for n, p in self._pools.items()},
            self._param_clients, self._log, lambda: self._schedule_pub.publish(self._status()),
            time.monotonic, f'{self.get_fully_qualified_name()}/reset_guard')
        self.schedule, self.guarded = self.core.schedule, self.core.guarded

        self.params.on_change(self._after_set_parameters)
        self.create_subscription(Float64, topics.TENSION, self._on_tension, qos.latched(10))
        self.create_subscription(Float64MultiArray, topics.COIL,
                                 lambda msg: self.core.on_coil(msg.data), qos.latched())
        self._gap_sub = None
        self._set_guard_subscription(self.core.wants_gaps)
        OperatorCommands(self, after=self._after_command).trigger(
            'reset_guard', self.guarded.reset_command)
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._timer = self.create_timer(
            TICK_PERIOD_S, lambda: self.core.tick(self.get_clock().now().nanoseconds),
            clock=steady)
        self.create_timer(v['diagnostics_period_s'], self._publish_diagnostics, clock=steady)
        self.core.publish_schedule(force=True)

    # --- logging, parameters, inputs -------------------------------------------------
    def _log(self, severity: str, text: str) -> None:
        """One call per severity (the core throttles what repeats)."""
        log = self.get_logger()
        if severity == 'error':
            log.error(text)
        elif severity == 'warn':
            log.warn(text)
        else:
            log.info(text)

    def _after_set_parameters(self, changed: dict) -> None:
        self.core.set_parameters(changed)
        self._set_guard_subscription(self.core.wants_gaps)

    def _set_guard_subscription(self, enabled: bool) -> None:
        if enabled and self._gap_sub is None:
            self._gap_sub = self.create_subscription(JointState, topics.GAPS, self._on_gaps,
                                                     qos.control_stream())
        elif not enabled and self._gap_sub is not None:
            self.destroy_subscription(self._gap_sub)
            self._gap_sub = None

    def _on_tension(self, msg: Float64) -> None:
        self.core.on_tension(msg.data, self.get_clock().now().nanoseconds * 1e-9)

    def _on_gaps(self, msg: JointState) -> None:
        stamp_s = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        if self.core.on_gaps(msg.name, msg.position, stamp_s):
            self._publish_diagnostics()

    def _after_command(self, changed: bool) -> None:
        if changed:
            self.core.publish_schedule(force=True)

    # --- outputs -----------------------------------------------------------------------
    def _status(self) -> DiagnosticStatus:
        c = self.core
        level, message, values = schedule_status(c.schedule, c.guarded.guard, c.links,
                                                 c.problems.values(), c.counters(),
                                                 c.cross.status())
        return DiagnosticStatus(level=LEVELS[level], name=self.get_name(),
                                hardware_id=Keys.HARDWARE_ID, message=message,
                                values=[KeyValue(key=k, value=str(v))
                                        for k, v in values.items()])

    def _publish_diagnostics(self) -> None:
        arr = DiagnosticArray()
        arr.header.stamp = self.get_clock().now().to_msg()
        arr.status.append(self._status())
        self._diag_pub.publish(arr)

    def destroy_node(self):
        for pool in self._pools.values():
            pool.shutdown(wait=False, cancel_futures=True)
        return super().destroy_node()


def main(args=None) -> int:
    return run_node('gain_scheduler', GainSchedulerNode, args=args)


if __name__ == '__main__':
    raise SystemExit(main())
