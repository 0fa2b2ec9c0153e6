"""ROS 2 node: online PPF gain limit from the strip model, and the instability guard.

On each tension (and coil) change it computes g(T) and K_crit(T) (eqs. 48-50) with the
core and sets ``k_ppf = margin (K_crit - k_neg)`` on every controller node through their
parameter services; the rules are strip_model.schedule.GainSchedule.  The guard
(strip_model.schedule.InstabilityGuard) watches /strip/gaps and cuts the gain when it
sees a loop going unstable.  Interface: docs/scheduler.md.
"""

from __future__ import annotations

import json
import math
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
from strip_model.actuator import electromagnet_negative_stiffness
from strip_model.calibration import load_calibration
from strip_model.guard import GuardSettings, InstabilityGuard
from strip_model.params import StripParameters
from strip_model.schedule import GainSchedule, ScheduleSettings, StabilityLimits
from strip_model.scheduler_schema import SCHEDULER_SCHEMA

from strip_ros_common.main import run_node
from strip_ros_common.params import declare_schema
from strip_ros_common import qos, topics

OK, WARN, ERROR = DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR
REQUEST_TIMEOUT_S = 3.0  # wall time before an unanswered parameter request is re-sent

def schedule_settings(values: dict) -> ScheduleSettings:
    """ScheduleSettings from the node's parameters (raises ValueError)."""
    if values['actuator_model'] == 'electromagnet':
        k_neg = electromagnet_negative_stiffness(
            bias_current_a=values['magnet_bias_current_a'],
            nominal_gap_m=values['magnet_nominal_gap_m'],
            static_force_n=values['magnet_static_force_n'])
    else:
        k_neg = values['magnet_negative_stiffness_n_per_m']
    return ScheduleSettings(margin=values['margin'], tension_min_n=values['tension_min_n'],
                            tension_max_n=values['tension_max_n'],
                            rise_rate_n_per_m_s=values['rise_rate_n_per_m_s'],
                            rise_deadband_n=values['rise_deadband_n'],
                            rise_hold_s=values['rise_hold_s'],
                            magnet_negative_stiffness_n_per_m=k_neg)


def guard_settings(values: dict) -> GuardSettings:
    return GuardSettings(window_s=values['guard_window_s'],
                         smoothing_s=values['guard_smoothing_s'],
                         growth_windows=int(values['guard_growth_windows']),
                         min_window_growth=values['guard_min_window_growth'],
                         growth_factor=values['guard_growth_factor'],
                         floor_m=values['guard_floor_m'],
                         excursion_limit_m=values['guard_excursion_limit_m'],
                         trip_gain_fraction=values['guard_trip_gain_fraction'])


def settings_problem(values: dict) -> str:
    """'' when the schedule and guard settings can be built from ``values`` and the
    calibration file (if any) reads and validates, else why (k_neg of the electromagnet
    model can leave its range)."""
    try:
        schedule_settings(values)
        guard_settings(values)
        if values.get('model_calibration_file'):
            load_calibration(values['model_calibration_file'])
    except ValueError as exc:  # CalibrationError is a ValueError
        return str(exc)
    return ''


class ControllerLink:
    """Parameter client of one controller node and what it acknowledged."""

    def __init__(self, node: Node, name: str):
        self.name = name
        self.client = AsyncParameterClient(node, name)
        self.acked: float | None = None
        self.pending = None  # (future, value)
        self.last_sent = -math.inf
        self.last_error = ''


class GainSchedulerNode(Node):
    """Schedules k_ppf on the controllers and guards against instability."""

    def __init__(self, node_name: str = 'gain_scheduler', **kwargs):
        super().__init__(node_name, **kwargs)
        self.params = declare_schema(self, SCHEDULER_SCHEMA, check=settings_problem)
        self._values = self.params.values
        names = [n if n.startswith('/') else '/' + n for n in self._values['controller_nodes']]
        settings = schedule_settings(self._values)
        self._guard = InstabilityGuard(guard_settings(self._values))
        params = StripParameters(width_m=self._values['width_m'],
                                 thickness_m=self._values['thickness_m'])
        path = self._values['model_calibration_file']
        self._calibration = load_calibration(path) if path else None
        self._limits = StabilityLimits(self._values['tension_resolution_n'],
                                       calibration=self._calibration)
        self.schedule = GainSchedule(settings, params, self._limits)
        self._worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix='k_crit')
        # background fill of the cache in its own thread: never queues ahead of a request
        self._filler = ThreadPoolExecutor(max_workers=1, thread_name_prefix='k_crit_fill')
        self._jobs = []  # (future, kind, params, tension)
        self._links = [ControllerLink(self, n) for n in names]
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._last_ramp_ns: int | None = None
        self._last_publish = -math.inf
        self._published = None
        self._problems: dict[str, str] = {}
        self._rejected_tensions = 0
        self._ticks = 0
        self._guard_samples = 0
        if self._values['precompute_step_n'] > 0:
            step = self._values['precompute_step_n']
            t = settings.tension_min_n + step
            while t <= settings.tension_max_n:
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
        self._set_guard_subscription(self._values['guard_enabled'])
        self.create_service(Trigger, '~/reset_guard', self._on_reset_guard)
        self._timer = self.create_timer(0.02, self._tick, clock=self._steady)
        self.create_timer(self._values['diagnostics_period_s'], self._publish_diagnostics,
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
        trip = self._guard.trip
        self._guard = InstabilityGuard(guard_settings(self._values), trip=trip)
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
    def _now_s(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _on_tension(self, msg: Float64) -> None:
        kind, tension = self.schedule.observe(msg.data, self._now_s())
        if kind == 'reject':
            before = self.schedule.k_applied
            reason = self.schedule.reject(msg.data)
            self._rejected_tensions += 1
            self._problems['tension'] = reason
            self.get_logger().error(reason, throttle_duration_sec=5.0)
            self._send_if_changed(falling=self.schedule.k_applied < before)
            return
        self._problems.pop('tension', None)
        if kind == 'fall':
            before = self.schedule.k_applied
            self.schedule.fall_at_once(tension)
            self._send_if_changed(falling=self.schedule.k_applied < before)
        if kind in ('fall', 'rise'):
            params = self.schedule.params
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
        tension = self.schedule.limit.tension_n
        self._jobs.append((self._worker.submit(self._limits.limit, params, tension),
                           'coil', params, tension))

    def _on_gaps(self, msg: JointState) -> None:
        if len(msg.position) != len(msg.name):
            return
        index = {n: i for i, n in enumerate(msg.name)}
        w = np.full(topics.N_CHANNELS, np.nan)
        for c, name in enumerate(topics.gap_names()):
            i = index.get(name)
            if i is not None:
                w[c] = self._values['nominal_gap_m'] - msg.position[i]
        t = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        self._guard_samples += 1
        trip = self._guard.update(w, t)
        if trip is not None:
            gain = self.schedule.k_applied
            cap = self._guard.settings.trip_gain_fraction * gain
            self.schedule.set_cap(cap)
            self.schedule.event = f'GUARD TRIP: {trip.reason}'
            self.get_logger().error(f'instability guard tripped: {trip.reason}; K_PPF cut '
                                    f'from {gain:.1f} to {cap:.1f} N/m (latched; call '
                                    f'{self.get_fully_qualified_name()}/reset_guard)')
            self._send_if_changed(falling=True)
            self._publish_diagnostics()

    def _on_reset_guard(self, request, response):
        if not self._guard.tripped:
            response.success, response.message = True, 'guard was not tripped'
            return response
        reason = self._guard.trip.reason
        self._guard.reset()
        self.schedule.set_cap(None)
        self.schedule.event = 'guard reset by operator: gain rises at the limited rate'
        self.get_logger().warn(f'instability guard reset (was: {reason}); K_PPF rises at '
                               f'{self.schedule.settings.rise_rate_n_per_m_s:g} N/m/s')
        self._publish_schedule(force=True)
        response.success, response.message = True, f'guard reset (was: {reason})'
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
        """Send K applied to the controllers: at once when falling, else paced."""
        k = self.schedule.k_applied
        now = time.monotonic()
        period = self._values['update_period_s']
        for link in self._links:
            if link.pending is not None and link.pending[0].done():
                self._collect(link, *link.pending)
            elif link.pending is not None and now - link.last_sent > REQUEST_TIMEOUT_S:
                # a reply can be lost while discovery is incomplete: ask again
                link.pending[0].cancel()
                link.pending = None
                link.last_error = f'{link.name}: no reply to set k_ppf within ' \
                    f'{REQUEST_TIMEOUT_S:g} s; retrying'
            if not link.client.services_are_ready():
                link.last_error = f'{link.name}: parameter service not available'
                continue
            if link.last_error.endswith('not available'):
                link.last_error = ''
            in_flight = link.pending[1] if link.pending is not None else None
            known = in_flight if in_flight is not None else link.acked
            lower = known is not None and k < known - 1e-6
            differs = known is None or abs(known - k) > 1e-6
            if lower and falling:
                due = True  # a cut never waits, not even for a reply in flight
            elif link.pending is not None:
                due = False
            else:
                due = (differs and now - link.last_sent >= period) or \
                    now - link.last_sent >= self._values['resync_period_s']
            if due:
                future = link.client.set_parameters([Parameter('k_ppf', value=float(k))])
                link.pending = (future, float(k))
                link.last_sent = now
        self._publish_schedule(falling)

    def _collect(self, link: ControllerLink, future, value: float) -> None:
        link.pending = None
        try:
            results = future.result().results
        except Exception as exc:
            link.last_error = f'{link.name}: set k_ppf failed: {exc}'
            return
        if results and results[0].successful:
            link.acked = value
            link.last_error = ''
        else:
            reason = results[0].reason if results else 'no result'
            link.last_error = f'{link.name} rejected k_ppf={value:.1f}: {reason}'
            self.get_logger().error(link.last_error, throttle_duration_sec=5.0)

    # --- outputs -----------------------------------------------------------------------
    def _level_and_message(self, d):
        if self._guard.tripped:
            return ERROR, f'GUARD TRIPPED: {self._guard.trip.reason}'
        if d.k_crit_true <= 0:
            return ERROR, (f'no stable gain: k_neg {d.k_neg:.1f} N/m >= K_crit '
                           f'{d.k_crit:.1f} N/m; K_PPF 0')
        errors = [link.last_error for link in self._links if link.last_error]
        if errors or self._problems:
            return WARN, '; '.join(list(self._problems.values()) + errors)
        return OK, (f'K_PPF {d.k_applied:.1f} N/m = {d.margin:g} x K_crit_true '
                    f'{d.k_crit_true:.1f} N/m at {d.tension_used_n:.0f} N')

    def _status(self) -> DiagnosticStatus:
        d = self.schedule.decision()
        level, message = self._level_and_message(d)
        values = dict(tension_n=d.tension_n, tension_used_n=d.tension_used_n,
                      k_crit=d.k_crit, k_crit_true=d.k_crit_true, k_neg=d.k_neg,
                      margin=d.margin, k_target=d.k_target, k_applied=d.k_applied,
                      cap='none' if d.cap is None else d.cap, compute_s=d.compute_s,
                      width_m=d.width_m, thickness_m=d.thickness_m,
                      guard_tripped=self._guard.tripped,
                      guard_reason=self._guard.trip.reason if self._guard.tripped else '',
                      event=d.event, rejected_tensions=self._rejected_tensions,
                      model_calibration=self._values['model_calibration_file'] or 'none',
                      guard_samples=self._guard_samples,
                      controllers_acked=json.dumps({link.name: link.acked
                                                    for link in self._links}),
                      g_m_per_n=json.dumps(np.asarray(d.g).round(12).tolist()))
        return DiagnosticStatus(level=level, name=self.get_name(), hardware_id='gain_schedule',
                                message=message,
                                values=[KeyValue(key=k, value=str(v))
                                        for k, v in values.items()])

    def _publish_schedule(self, force: bool = False) -> None:
        """Publish the decision on a change (paced while ramping) and periodically."""
        d = (self.schedule.k_applied, self.schedule.event)
        now = time.monotonic()
        since = now - self._last_publish
        changed = d != self._published
        if force or (changed and since >= self._values['update_period_s']) or \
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
