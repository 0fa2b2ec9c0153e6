"""ROS 2 node: online PPF gain limit from the strip model, and the instability guard.

On each tension (and coil) change it computes g(T) and K_crit(T) (eqs. 48-50) with the
core and sets ``k_ppf = margin (K_crit - k_neg)`` on every controller node through their
parameter services.  The node is plumbing: parameters from strip_model.scheduler_schema,
the scheduling rules in strip_model.schedule.GainSchedule, the gain-push policy, the
guard's cap and the health level in strip_model.schedule_supervision.  Interface:
docs/scheduler.md.
"""

from __future__ import annotations

import json
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64, Float64MultiArray
from std_srvs.srv import Trigger
from strip_model.calibration import load_calibration
from strip_model.params import StripParameters
from strip_model.schedule import GainSchedule, StabilityLimits
from strip_model.schedule_supervision import (GainPush, GuardedSchedule, LinkState,
                                              guard_settings, schedule_health,
                                              schedule_settings, settings_problem)
from strip_model.scheduler_schema import SCHEDULER_SCHEMA

from strip_ros_common import qos, topics
from strip_ros_common.main import run_node
from strip_ros_common.params import declare_schema
from strip_ros_common.status_keys import Scheduler as Keys

LEVELS = (DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR)


class GainSchedulerNode(Node):
    """Schedules k_ppf on the controllers and guards against instability."""

    def __init__(self, node_name: str = 'gain_scheduler', **kwargs):
        super().__init__(node_name, **kwargs)
        self.params = declare_schema(self, SCHEDULER_SCHEMA, check=settings_problem)
        v = self._values = self.params.values
        names = [n if n.startswith('/') else '/' + n for n in v['controller_nodes']]
        settings = schedule_settings(v)
        params = StripParameters(width_m=v['width_m'], thickness_m=v['thickness_m'])
        path = v['model_calibration_file']
        self._calibration = load_calibration(path) if path else None
        self._limits = StabilityLimits(v['tension_resolution_n'], calibration=self._calibration)
        self.schedule = GainSchedule(settings, params, self._limits)
        self.guarded = GuardedSchedule(self.schedule, guard_settings(v))
        self._worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix='k_crit')
        # background fill of the cache in its own thread: never queues ahead of a request
        self._filler = ThreadPoolExecutor(max_workers=1, thread_name_prefix='k_crit_fill')
        self._jobs = []  # (future, kind, params, tension)
        self._push = GainPush(v['update_period_s'], v['resync_period_s'])
        self._links = [LinkState(n) for n in names]
        self._param_clients = {n: AsyncParameterClient(self, n) for n in names}
        self._requests = {}  # controller name -> future of the request in flight
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._last_ramp_ns: int | None = None
        self._last_publish = -float('inf')
        self._published = None
        self._problems: dict[str, str] = {}
        self._rejected_tensions = 0
        self._guard_samples = 0
        self._ticks = 0
        step = v['precompute_step_n']
        t = settings.tension_min_n + step
        while step > 0 and t <= settings.tension_max_n:
            self._filler.submit(self._limits.limit, params, t)
            t += step

        self.params.on_change(self._after_set_parameters)
        self._schedule_pub = self.create_publisher(DiagnosticStatus, topics.SCHEDULE,
                                                   qos.latched())
        self._diag_pub = self.create_publisher(DiagnosticArray, topics.DIAGNOSTICS,
                                               qos.events())
        self.create_subscription(Float64, topics.TENSION, self._on_tension, qos.latched(10))
        self.create_subscription(Float64MultiArray, topics.COIL, self._on_coil, qos.latched())
        self._gap_sub = None
        self._set_guard_subscription(v['guard_enabled'])
        self.create_service(Trigger, '~/reset_guard', self._on_reset_guard)
        self._timer = self.create_timer(0.02, self._tick, clock=self._steady)
        self.create_timer(v['diagnostics_period_s'], self._publish_diagnostics,
                          clock=self._steady)
        d = self.schedule.decision()
        self.get_logger().info(
            f'gain scheduler for {names}: initial K_PPF {d.k_applied:.1f} N/m (margin '
            f'{d.margin:g} x (K_crit {d.k_crit:.1f} - k_neg {d.k_neg:.1f}) N/m at the lowest '
            f'tension {d.tension_used_n:.1f} N)')
        if self._calibration is not None:
            c = self._calibration
            self.get_logger().info(
                f'model calibration {path}: negative stiffness '
                f'{", ".join(f"{k:.0f}" for k in c.negative_stiffness_n_per_m)} N/m, tension '
                f'reading scale {c.tension_reading_scale:.4f}, thickness scale '
                f'{c.thickness_scale:.4f}')
        self._publish_schedule(force=True)

    # --- parameters --------------------------------------------------------------------
    def _after_set_parameters(self, changed: dict) -> None:
        if not changed:
            return
        before = self.schedule.k_applied
        if 'model_calibration_file' in changed:  # validated by settings_problem
            path = self._values['model_calibration_file']
            self._calibration = load_calibration(path) if path else None
            self.schedule.set_calibration(self._calibration)  # limit at the tension in use
        self.schedule.set_settings(schedule_settings(self._values))
        self.guarded.set_guard_settings(guard_settings(self._values))
        self._set_guard_subscription(self._values['guard_enabled'])
        self.schedule.event = 'parameters: ' + ', '.join(f'{k}={v}' for k, v in changed.items())
        self.get_logger().info(self.schedule.event)
        self._send_if_changed(falling=self.schedule.k_applied < before)

    def _set_guard_subscription(self, enabled: bool) -> None:
        if enabled and self._gap_sub is None:
            self._gap_sub = self.create_subscription(JointState, topics.GAPS, self._on_gaps,
                                                     qos.control_stream())
        elif not enabled and self._gap_sub is not None:
            self.destroy_subscription(self._gap_sub)
            self._gap_sub = None

    # --- inputs ------------------------------------------------------------------------
    def _on_tension(self, msg: Float64) -> None:
        before = self.schedule.k_applied
        kind, tension = self.schedule.observe(msg.data,
                                              self.get_clock().now().nanoseconds * 1e-9)
        if kind == 'reject':
            reason = self.schedule.reject(msg.data)
            self._rejected_tensions += 1
            self._problems['tension'] = reason
            self.get_logger().error(reason, throttle_duration_sec=5.0)
            self._send_if_changed(falling=self.schedule.k_applied < before)
            return
        self._problems.pop('tension', None)
        if kind == 'fall':
            self.schedule.fall_at_once(tension)
            self._send_if_changed(falling=self.schedule.k_applied < before)
        if kind in ('fall', 'rise'):
            self._compute(kind, self.schedule.params, tension)

    def _compute(self, kind: str, params, tension: float) -> None:
        """K_crit for (coil, tension) in the worker thread; applied by _tick."""
        self._jobs.append((self._worker.submit(self._limits.limit, params, tension),
                           kind, params, tension))

    def _on_coil(self, msg: Float64MultiArray) -> None:
        data = list(msg.data)
        try:
            if len(data) != 2:
                raise ValueError(f'/strip/coil must carry [width_m, thickness_m], got {data}')
            params = self.schedule.coil_params(*data)
        except ValueError as exc:
            self._problems['coil'] = f'coil rejected: {exc}'
            self.get_logger().error(self._problems['coil'] + '; keeping the model of '
                                    f'{self.schedule.params.width_m:g} m x '
                                    f'{self.schedule.params.thickness_m * 1e3:g} mm')
            return
        self._problems.pop('coil', None)
        if params == self.schedule.params:
            return
        self.get_logger().info(f'new coil {params.width_m:g} m x {params.thickness_m * 1e3:g} '
                               'mm: rebuilding the strip model')
        self._compute('coil', params, self.schedule.limit.tension_n)

    def _on_gaps(self, msg: JointState) -> None:
        if len(msg.position) != len(msg.name):
            return
        index = {n: i for i, n in enumerate(msg.name)}
        w = np.full(topics.N_CHANNELS, np.nan)
        for c, name in enumerate(topics.gap_names()):
            i = index.get(name)
            if i is not None:
                w[c] = self._values['nominal_gap_m'] - msg.position[i]
        self._guard_samples += 1
        tripped = self.guarded.observe(w, msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9)
        if tripped is not None:
            trip, gain, cap = tripped
            self.get_logger().error(f'instability guard tripped: {trip.reason}; K_PPF cut '
                                    f'from {gain:.1f} to {cap:.1f} N/m (latched; call '
                                    f'{self.get_fully_qualified_name()}/reset_guard)')
            self._send_if_changed(falling=True)
            self._publish_diagnostics()

    def _on_reset_guard(self, request, response):
        reason = self.guarded.reset()
        response.success = True
        if reason is None:
            response.message = 'guard was not tripped'
            return response
        self.get_logger().warn(f'instability guard reset (was: {reason}); K_PPF rises at '
                               f'{self.schedule.settings.rise_rate_n_per_m_s:g} N/m/s')
        self._publish_schedule(force=True)
        response.message = f'guard reset (was: {reason})'
        return response

    # --- periodic work -----------------------------------------------------------------
    def _tick(self) -> None:
        self._ticks += 1
        before = self.schedule.k_applied
        still = []
        for job in self._jobs:
            future, kind, params, tension = job
            if not future.done():
                still.append(job)
                continue
            try:
                lim = future.result()
            except Exception as exc:  # a failed model build must not kill the node
                self._problems['model'] = f'K_crit computation failed: {exc}'
                self.get_logger().error(self._problems['model'])
                continue
            self._problems.pop('model', None)
            if kind == 'coil':
                self.schedule.set_params(params, lim)
            else:
                self.schedule.apply_limit(lim, f'tension {kind} to {tension:.1f} N')
        self._jobs = still
        now_ns = self.get_clock().now().nanoseconds
        if self._last_ramp_ns is not None and now_ns > self._last_ramp_ns:
            self.schedule.advance((now_ns - self._last_ramp_ns) * 1e-9)
        self._last_ramp_ns = now_ns
        self._send_if_changed(falling=self.schedule.k_applied < before)

    def _send_if_changed(self, falling: bool) -> None:
        """Send K applied to the controllers as GainPush decides."""
        k = self.schedule.k_applied
        now = time.monotonic()
        for link in self._links:
            future = self._requests.get(link.name)
            if future is not None and future.done():
                self._collect(link, self._requests.pop(link.name))
            elif future is not None and self._push.overdue(link, now):
                self._requests.pop(link.name).cancel()  # a reply lost in discovery
            if not self._push.available(link, self._param_clients[link.name].services_are_ready()):
                continue
            if self._push.due(link, k, now, falling):
                self._requests[link.name] = self._param_clients[link.name].set_parameters(
                    [Parameter('k_ppf', value=float(k))])
                self._push.sent(link, k, now)
        self._publish_schedule(falling)

    def _collect(self, link: LinkState, future) -> None:
        value = link.pending
        try:
            results = future.result().results
        except Exception as exc:
            self._push.failed(link, exc)
            return
        ok = bool(results) and results[0].successful
        error = self._push.replied(link, value, ok,
                                   results[0].reason if results else 'no result')
        if error:
            self.get_logger().error(error, throttle_duration_sec=5.0)

    # --- outputs -----------------------------------------------------------------------
    def _status(self) -> DiagnosticStatus:
        d = self.schedule.decision()
        guard = self.guarded.guard
        level, message = schedule_health(
            d, guard.trip, list(self._problems.values()) + [link.last_error
                                                            for link in self._links])
        values = {Keys.TENSION_N: d.tension_n, Keys.TENSION_USED_N: d.tension_used_n,
                  Keys.K_CRIT: d.k_crit, Keys.K_CRIT_TRUE: d.k_crit_true, Keys.K_NEG: d.k_neg,
                  Keys.MARGIN: d.margin, Keys.K_TARGET: d.k_target,
                  Keys.K_APPLIED: d.k_applied, Keys.CAP: 'none' if d.cap is None else d.cap,
                  Keys.COMPUTE_S: d.compute_s, Keys.WIDTH_M: d.width_m,
                  Keys.THICKNESS_M: d.thickness_m, Keys.GUARD_TRIPPED: guard.tripped,
                  Keys.GUARD_REASON: guard.trip.reason if guard.tripped else '',
                  Keys.EVENT: d.event, Keys.REJECTED_TENSIONS: self._rejected_tensions,
                  Keys.MODEL_CALIBRATION: self._values['model_calibration_file'] or 'none',
                  Keys.GUARD_SAMPLES: self._guard_samples,
                  Keys.CONTROLLERS_ACKED: json.dumps({link.name: link.acked
                                                      for link in self._links}),
                  Keys.G_M_PER_N: json.dumps(np.asarray(d.g).round(12).tolist())}
        return DiagnosticStatus(level=LEVELS[level], name=self.get_name(),
                                hardware_id=Keys.HARDWARE_ID, message=message,
                                values=[KeyValue(key=k, value=str(v))
                                        for k, v in values.items()])

    def _publish_schedule(self, force: bool = False) -> None:
        """Publish the decision on a change (paced while ramping) and periodically."""
        d = (self.schedule.k_applied, self.schedule.event)
        now = time.monotonic()
        since = now - self._last_publish
        if force or (d != self._published and since >= self._values['update_period_s']) or \
                since >= self._values['diagnostics_period_s']:
            self._schedule_pub.publish(self._status())
            self._published = d
            self._last_publish = now

    def _publish_diagnostics(self) -> None:
        arr = DiagnosticArray()
        arr.header.stamp = self.get_clock().now().to_msg()
        arr.status.append(self._status())
        self._diag_pub.publish(arr)

    def destroy_node(self):
        self._worker.shutdown(wait=False, cancel_futures=True)
        self._filler.shutdown(wait=False, cancel_futures=True)
        return super().destroy_node()


def main(args=None) -> int:
    return run_node('gain_scheduler', GainSchedulerNode, args=args)


if __name__ == '__main__':
    raise SystemExit(main())
