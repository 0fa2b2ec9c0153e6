"""strip_sim: plant simulator node (docs/plant.md).

Plumbing around the ROS-free core: parameters from strip_model.plant_schema, the physics
in :class:`strip_model.simulation.StripSimulation`, the loop bookkeeping (answers, dead
channels, latencies) and the health levels in strip_model.plant_supervision.  The node
runs its own loop instead of a timer:

* ``mode: realtime``: a sample every ``sample_period_s`` of wall time (absolute
  deadlines, spin_once in between); /clock follows the simulated time, which runs at
  wall speed unless the machine cannot keep up (counted as overruns).
* ``mode: lockstep``: after publishing sample k the plant waits until every live
  channel has answered that sample (force_command with the same stamp), then steps at
  once; a channel that does not answer within ``lockstep.channel_timeout_s`` (wall) is
  declared dead and no longer waited for (its force then times out to zero), until it
  answers again.
"""

from __future__ import annotations

import math
import time

import numpy as np
import rclpy
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64
from std_srvs.srv import Trigger
from strip_model.params import n_to_kgf
from strip_model.plant_schema import PLANT_SCHEMA
from strip_model.plant_supervision import (LoopCoordinator, late_loops_problem,
                                           parse_command, plant_config, plant_health)
from strip_model.simulation import StripSimulation
from strip_model.stability import NoStableGain, k_crit_with_negative_stiffness

from strip_ros_common import qos, topics
from strip_ros_common.main import run_node
from strip_ros_common.params import declare_schema
from strip_ros_common.status_keys import Plant as Keys

LEVELS = (DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR)
N_CH = topics.N_CHANNELS


def _stamp(ns: int) -> Time:
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def _stamp_ns(stamp) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


class StripSimNode(Node):
    """The plant simulator (module docstring)."""

    def __init__(self, **kwargs):
        super().__init__('strip_sim', **kwargs)
        self.params = declare_schema(self, PLANT_SCHEMA)
        p = self.p = self.params.values
        self.mode = p['mode']
        config, settings = plant_config(p)
        t0 = time.monotonic()
        self.sim = StripSimulation(config, p['initial_tension_n'], settings)
        self.sim.plant.precompute()
        self.get_logger().info(
            f'plant ready in {time.monotonic() - t0:.1f} s: {self.mode}, '
            f'{config.actuator_model} actuators (k_neg {self.sim.negative_stiffness_n_per_m:.1f}'
            f' N/m), reduced order {self.sim.reduced.order}, tension range '
            f'{n_to_kgf(config.tension_min_n):.0f}-{n_to_kgf(config.tension_max_n):.0f} kgf')
        self.dt_ns = int(round(config.sample_period_s * 1e9))
        self.loop = LoopCoordinator(N_CH, p['lockstep.channels'])
        self.truth_every = p['publish.truth_every']
        self.clock_every = p['publish.clock_every']

        cs = qos.control_stream()
        self.gap_pub = self.create_publisher(JointState, topics.GAPS, cs)
        self.force_pub = self.create_publisher(JointState, topics.FORCE_APPLIED, cs)
        self.truth_pub = self.create_publisher(JointState, topics.DISPLACEMENT_TRUE, cs)
        self.status_pub = self.create_publisher(DiagnosticStatus, topics.PLANT_STATUS,
                                                qos.latched())
        self.diag_pub = self.create_publisher(DiagnosticArray, topics.DIAGNOSTICS, qos.events())
        self.clock_pub = self.create_publisher(Clock, topics.CLOCK,
                                               qos.control_stream(depth=1, deadline_s=None))
        self.create_subscription(JointState, topics.FORCE_COMMAND, self._on_command, cs)
        self.create_subscription(Float64, topics.TENSION, self._on_tension, qos.latched())
        self.create_service(Trigger, '~/reset', self._on_reset)
        self.params.on_change(self._apply_parameters)

        self.gap_names = topics.gap_names(N_CH)
        self.act_names = topics.actuator_names(N_CH)
        self._index = {n: i for i, n in enumerate(self.act_names)}
        self._gap_msg = None
        self.rejected_tensions = 0
        self.clamped_tension = False
        self.overruns = 0
        self.last_problem = ''
        self._reported = None
        self._status_wall = time.monotonic()
        self._status_sim = 0.0
        self._realtime_factor = 0.0
        self._contact_reported = False

    @property
    def dead(self) -> set:
        """Channels lockstep no longer waits for (no answer within the timeout)."""
        return self.loop.dead

    # -- inputs -----------------------------------------------------------------
    def _on_command(self, msg: JointState) -> None:
        now_wall = time.perf_counter()
        stamp = _stamp_ns(msg.header.stamp)
        chans, forces, rejected = parse_command(msg.name, msg.effort, self._index)
        self.sim.rejected_commands += rejected
        if not chans:
            return
        if self.loop.from_future(stamp):  # answers no sample of this plant (another graph?)
            self.sim.rejected_commands += len(chans)
            return
        if self.sim.set_command(chans, forces, self.sim.time_s) < len(chans):
            self.last_problem = 'non-finite force command rejected'
        finite = [c for c, f in zip(chans, forces) if math.isfinite(f)]
        for ch in self.loop.answer(stamp, finite, now_wall):
            self.get_logger().info(f'channel {ch} answers again')

    def _on_tension(self, msg: Float64) -> None:
        value = msg.data
        if not math.isfinite(value) or value <= 0:
            self.rejected_tensions += 1
            self.last_problem = f'rejected tension {value!r} N (must be finite and > 0)'
            self.get_logger().warning(self.last_problem, throttle_duration_sec=1.0)
            return
        used = self.sim.set_tension(value)
        clamped = abs(used - value) > 1e-9 * value
        if clamped and not self.clamped_tension:
            self.get_logger().warning(
                f'tension {value:.0f} N is outside the modelled range; using {used:.0f} N')
        self.clamped_tension = clamped

    def _on_reset(self, request, response):
        was = self.sim.contact
        self.sim.reset()
        self._contact_reported = False
        response.success = True
        response.message = ('contact fault cleared, strip at rest' if was
                            else 'strip at rest (no contact fault was latched)')
        self.get_logger().info(response.message)
        return response

    def _apply_parameters(self, changed: dict) -> None:
        changes = {PLANT_SCHEMA[name].field: value for name, value in changed.items()}
        if changes:
            self.sim.update_settings(**changes)
            self.get_logger().info('plant settings: ' + ', '.join(
                f'{k}={v}' for k, v in changes.items()))

    # -- outputs ----------------------------------------------------------------
    def _resend_sample(self) -> None:
        """Publish the current sample again (lockstep: lost or undiscovered)."""
        self.clock_pub.publish(Clock(clock=self._gap_msg.header.stamp))
        self.gap_pub.publish(self._gap_msg)

    def _joint_state(self, stamp, names, **fields) -> JointState:
        msg = JointState()
        msg.header.stamp = stamp
        msg.name = names
        for key, value in fields.items():
            setattr(msg, key, value.tolist())
        return msg

    def _publish_sample(self, sample) -> None:
        ns = self.sim.step_index * self.dt_ns
        stamp = _stamp(ns)
        if self.sim.step_index % self.clock_every == 0:
            self.clock_pub.publish(Clock(clock=stamp))
        self._gap_msg = self._joint_state(stamp, self.gap_names, position=sample.gaps_m)
        self.loop.sample_sent(ns, time.perf_counter())
        self.gap_pub.publish(self._gap_msg)
        if self.sim.step_index % self.truth_every:
            return
        self.truth_pub.publish(self._joint_state(stamp, self.gap_names,
                                                 position=sample.displacement_m,
                                                 velocity=sample.velocity_m_s))
        self.force_pub.publish(self._joint_state(stamp, self.act_names,
                                                 effort=sample.force_applied_n))

    def status(self) -> DiagnosticStatus:
        """The plant's status (also on /diagnostics): faults, tension, limits, stats."""
        sim, s, stats = self.sim, self.sim.settings, self.loop.period()
        k_ideal, k_true = sim.k_crit()  # the true limit includes a plant mismatch
        unstable = ''
        try:
            k_crit_with_negative_stiffness(k_ideal, sim.negative_stiffness_n_per_m)
        except NoStableGain as exc:
            k_true, unstable = math.nan, str(exc)
        rms, mean = sim.monitor.rms(), sim.monitor.mean()
        timed_out = [int(i) + 1 for i in np.flatnonzero(sim.timed_out_channels())]
        contact = None if sim.contact is None else (
            f'channel {sim.contact[1]} touched the {sim.contact[2]} magnet at '
            f't={sim.contact[0]:.3f} s')
        values = {
            Keys.MODE: self.mode, Keys.SIM_TIME_S: f'{sim.time_s:.3f}',
            Keys.REALTIME_FACTOR: f'{self._realtime_factor:.2f}',
            Keys.TENSION_N: f'{sim.tension_n:.1f}',
            Keys.TENSION_KGF: f'{n_to_kgf(sim.tension_n):.1f}',
            Keys.ACTUATOR_MODEL: sim.config.actuator_model,
            Keys.NEGATIVE_STIFFNESS_N_PER_M: f'{sim.negative_stiffness_n_per_m:.1f}',
            Keys.K_CRIT_IDEAL_N_PER_M: f'{k_ideal:.1f}',
            Keys.K_CRIT_TRUE_N_PER_M: f'{k_true:.1f}',
            Keys.VIBRATION_RMS_M: f'{rms.max():.3e}',
            Keys.VIBRATION_RMS_PER_CHANNEL_M: ' '.join(f'{v:.3e}' for v in rms),
            Keys.MEAN_DISPLACEMENT_PER_CHANNEL_M: ' '.join(f'{v:.3e}' for v in mean),
            Keys.CONTACT: contact or 'none',
            Keys.TIMED_OUT_CHANNELS: ' '.join(map(str, timed_out)) or 'none',
            Keys.DEAD_CHANNELS: ' '.join(map(str, sorted(self.loop.dead))) or 'none',
            Keys.REJECTED_COMMANDS: str(sim.rejected_commands),
            Keys.REJECTED_TENSIONS: str(self.rejected_tensions),
            Keys.TENSION_CLAMPED: str(self.clamped_tension).lower(),
            Keys.ECCENTRICITY: (f'on {s.eccentricity_amplitude_n:g} N '
                                f'{s.eccentricity_frequency_hz:g} Hz'
                                if s.eccentricity_enabled else 'off'),
            Keys.AIR_KNIFE: f'on {s.air_knife_rms_n:g} N rms' if s.air_knife_enabled else 'off',
            Keys.CROSSBOW: (f'on {s.crossbow_depth_m * 1e3:g} mm' if s.crossbow_enabled
                            else 'off'),
            Keys.SAMPLES_IN_PERIOD: str(stats.samples),
            Keys.LOOPS_CLOSED_PCT: f'{stats.closed_pct:.2f}' if stats.samples else 'nan',
            Keys.LATENCY_P50_US: f'{stats.latency_p50_us:.0f}',
            Keys.LATENCY_P99_US: f'{stats.latency_p99_us:.0f}',
            Keys.LATENCY_MAX_US: f'{stats.latency_max_us:.0f}',
            Keys.OVERRUNS: str(self.overruns),
        }
        late = late_loops_problem(self.mode, stats, bool(self.loop.seen),
                                  self.p['realtime.min_loops_closed_pct'])
        level, message = plant_health(contact, self.loop.dead, timed_out,
                                      sim.step_index > 0, self.last_problem, late, unstable)
        return DiagnosticStatus(level=LEVELS[level], name=Keys.NAME, message=message,
                                hardware_id=Keys.HARDWARE_ID,
                                values=[KeyValue(key=k, value=v) for k, v in values.items()])

    def publish_status(self) -> None:
        now = time.monotonic()
        span = now - self._status_wall
        if span > 0:
            self._realtime_factor = (self.sim.time_s - self._status_sim) / span
        st = self.status()
        self.status_pub.publish(st)
        arr = DiagnosticArray(status=[st])
        arr.header.stamp = _stamp(self.sim.step_index * self.dt_ns)
        self.diag_pub.publish(arr)
        key = (st.level, st.message)
        if key != self._reported:
            if st.level == DiagnosticStatus.OK:  # one call per severity (rclpy)
                self.get_logger().info(f'status: {st.message}')
            elif st.level == DiagnosticStatus.WARN:
                self.get_logger().warning(f'status: {st.message}')
            else:
                self.get_logger().error(f'status: {st.message}')
            self._reported = key
        self._status_wall, self._status_sim = now, self.sim.time_s
        self.loop.new_period()
        self.last_problem = ''

    # -- the loop -------------------------------------------------------------------
    def _step(self) -> None:
        """Count the sample for the period, step the plant and publish the next one."""
        self.loop.stepped()
        if self.sim.contact is not None and not self._contact_reported:
            self._contact_reported = True
            self.get_logger().error(f'contact fault latched: channel {self.sim.contact[1]} '
                                    f'touched the {self.sim.contact[2]} magnet')
            self.publish_status()
        self._publish_sample(self.sim.step())

    def run(self, executor, should_run=lambda: True) -> None:
        """Run the plant loop until rclpy shuts down or ``should_run()`` is False."""
        period = self.p['sample_period_s']
        status_period = self.p['status_period_s']
        self._next_status = time.monotonic() + min(status_period, 0.2)
        self._publish_sample(self.sim.current_sample())

        def running() -> bool:
            return rclpy.ok(context=self.context) and should_run()

        def status_due(now: float) -> None:
            if now >= self._next_status:
                self.publish_status()
                self._next_status = now + status_period

        if self.mode == 'realtime':
            deadline = time.monotonic() + period
            while running():
                now = time.monotonic()
                if now < deadline:
                    executor.spin_once(timeout_sec=deadline - now)
                    continue
                self._step()
                deadline += period
                if now - deadline > 20 * period:  # fell far behind: resynchronize
                    self.overruns += 1
                    deadline = now + period
                status_due(now)
            return
        timeout = self.p['lockstep.startup_timeout_s']  # the first sample waits longer
        while running():
            waited_from = last_send = time.monotonic()
            while True:
                now = time.monotonic()
                action = self.loop.lockstep_action(now, waited_from, last_send, timeout,
                                                   self.p['lockstep.resend_period_s'])
                if action == 'step':
                    break
                if action == 'dead':
                    missing = self.loop.declare_dead()
                    self.get_logger().error(
                        f'lockstep: no answer from channel(s) {missing} for {timeout:g} s; '
                        'no longer waiting for them (their force times out to zero)')
                    break
                if action == 'resend':
                    self._resend_sample()
                    last_send = now
                status_due(now)
                executor.spin_once(timeout_sec=0.002)
                if not running():
                    return
            timeout = self.p['lockstep.channel_timeout_s']
            self._step()
            if not self.loop.live():  # nobody to wait for: still serve parameters, services
                executor.spin_once(timeout_sec=0)
            status_due(time.monotonic())


def main(args=None) -> int:
    return run_node('strip_sim', StripSimNode, args=args,
                    run=lambda node, executor, keep_running: node.run(executor, keep_running))


if __name__ == '__main__':
    raise SystemExit(main())
