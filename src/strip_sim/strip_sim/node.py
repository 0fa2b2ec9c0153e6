"""strip_sim: plant simulator node (docs/plant.md).

A thin wrapper around :class:`strip_model.simulation.StripSimulation`: parameters,
topics, the two clocks.  The node runs its own loop instead of a timer:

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
from strip_model.params import StripParameters, n_to_kgf
from strip_model.plant_schema import DEFAULT_ENTRY_X, PLANT_SCHEMA
from strip_model.simulation import PlantConfig, RuntimeSettings, StripSimulation

from strip_ros_common.main import run_node
from strip_ros_common.params import declare_schema
from strip_ros_common import qos, topics

OK, WARN, ERROR = DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR
N_CH = topics.N_CHANNELS
RUNTIME = [p for p in PLANT_SCHEMA if not p.read_only]
"""The parameters that may change while running: RuntimeSettings fields."""

def _stamp(ns: int) -> Time:
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def _stamp_ns(stamp) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


class StripSimNode(Node):
    """The plant simulator (module docstring)."""

    def __init__(self, **kwargs):
        super().__init__('strip_sim', **kwargs)
        self.params = declare_schema(self, PLANT_SCHEMA)
        p = self.params.values
        self.mode = p['mode']
        channels = list(p['lockstep.channels'])
        band = list(p['air_knife.band_y_m'])
        strip = StripParameters(thickness_m=p['strip.thickness_m'], width_m=p['strip.width_m'])
        entry_x = list(p['eccentricity.entry_x_m'])
        if entry_x == DEFAULT_ENTRY_X:  # default: the full width of this strip
            entry_x = [x * strip.width_m / 1.2 for x in entry_x]
        config = PlantConfig(
            strip=strip, sample_period_s=p['sample_period_s'], substeps=p['substeps'],
            tension_min_n=p['tension_min_n'], tension_max_n=p['tension_max_n'],
            krylov_q=p['krylov_q'], expansion_tensions=p['expansion_tensions'],
            nominal_gap_m=p['nominal_gap_m'], contact_gap_m=p['contact_gap_m'],
            actuator_model=p['actuator_model'], force_limit_n=p['force_limit_n'],
            bias_current_a=p['bias_current_a'], eccentricity_x_m=tuple(entry_x),
            eccentricity_y_m=p['eccentricity.entry_y_m'], air_knife_band_m=tuple(band),
            crossbow_shape=p['crossbow.shape'],
            crossbow_reference_tension_n=p['crossbow.reference_tension_n'], seed=p['seed'],
            mismatch_negative_stiffness_n_per_m=tuple(p['mismatch.negative_stiffness_n_per_m']),
            mismatch_thickness_scale=p['mismatch.thickness_scale'])
        settings = RuntimeSettings().validated(**{prm.field: p[prm.name] for prm in RUNTIME})
        t0 = time.monotonic()
        self.sim = StripSimulation(config, p['initial_tension_n'], settings)
        self.sim.plant.precompute()
        self.get_logger().info(
            f'plant ready in {time.monotonic() - t0:.1f} s: {self.mode}, '
            f'{config.actuator_model} actuators (k_neg {self.sim.negative_stiffness_n_per_m:.1f}'
            f' N/m), reduced order {self.sim.reduced.order}, tension range '
            f'{n_to_kgf(config.tension_min_n):.0f}-{n_to_kgf(config.tension_max_n):.0f} kgf')
        self.p = p
        self.dt_ns = int(round(config.sample_period_s * 1e9))
        self.lock_channels = sorted(channels)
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
        # per-sample bookkeeping
        self.answered = np.zeros(N_CH, dtype=bool)
        self.current_ns = 0
        self.published_wall = 0.0
        # publish time of recent samples, to time late answers too (stamp ns -> wall s)
        self._sent_wall: dict[int, float] = {}
        self._timed: set[int] = set()
        self.dead = set()
        self.seen = set()
        self.latencies = []
        self.samples_in_period = 0
        self.closed_in_period = 0
        self.rejected_tensions = 0
        self.clamped_tension = False
        self.overruns = 0
        self.last_problem = ''
        self.level = OK
        self._reported = None
        self._status_wall = time.monotonic()
        self._status_sim = 0.0
        self._realtime_factor = 0.0
        self._contact_reported = False

    # -- inputs -----------------------------------------------------------------
    def _on_command(self, msg: JointState) -> None:
        now_wall = time.perf_counter()
        stamp = _stamp_ns(msg.header.stamp)
        chans, forces = [], []
        for name, f in zip(msg.name, msg.effort):
            i = self._index.get(name)
            if i is None:
                self.sim.rejected_commands += 1
                continue
            chans.append(i + 1)
            forces.append(f)
        if len(msg.effort) < len(msg.name):
            self.sim.rejected_commands += len(msg.name) - len(msg.effort)
        if not chans:
            return
        if stamp > self.current_ns:
            # from the future: not an answer to a sample of this plant (another graph?)
            self.sim.rejected_commands += len(chans)
            return
        accepted = self.sim.set_command(chans, forces, self.sim.time_s)
        if accepted < len(chans):
            self.last_problem = 'non-finite force command rejected'
        for ch, f in zip(chans, forces):
            if not math.isfinite(f):
                continue
            if ch in self.dead:
                self.dead.discard(ch)
                self.get_logger().info(f'channel {ch} answers again')
            self.seen.add(ch)
            if stamp == self.current_ns and not self.answered[ch - 1]:
                self.answered[ch - 1] = True
        if stamp in self._sent_wall and stamp not in self._timed:
            # first answer to that sample, in time or late
            self._timed.add(stamp)
            self.latencies.append(now_wall - self._sent_wall[stamp])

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

    def _publish_sample(self, sample) -> None:
        ns = self.sim.step_index * self.dt_ns
        stamp = _stamp(ns)
        if self.sim.step_index % self.clock_every == 0:
            self.clock_pub.publish(Clock(clock=stamp))
        msg = JointState()
        msg.header.stamp = stamp
        msg.name = self.gap_names
        msg.position = sample.gaps_m.tolist()
        self.current_ns = ns
        self.answered[:] = False
        self._gap_msg = msg
        self.published_wall = time.perf_counter()
        self._sent_wall[ns] = self.published_wall
        if len(self._sent_wall) > 200:  # keep the last 0.2 s at 1 kHz
            oldest = next(iter(self._sent_wall))
            del self._sent_wall[oldest]
            self._timed.discard(oldest)
        self.gap_pub.publish(msg)
        if self.sim.step_index % self.truth_every:
            return
        truth = JointState()
        truth.header.stamp = stamp
        truth.name = self.gap_names
        truth.position = sample.displacement_m.tolist()
        truth.velocity = sample.velocity_m_s.tolist()
        self.truth_pub.publish(truth)
        force = JointState()
        force.header.stamp = stamp
        force.name = self.act_names
        force.effort = sample.force_applied_n.tolist()
        self.force_pub.publish(force)

    def status(self) -> DiagnosticStatus:
        """The plant's status (also on /diagnostics): faults, tension, limits, stats."""
        sim = self.sim
        k_ideal, k_true = sim.k_crit()
        rms = sim.monitor.rms()
        mean = sim.monitor.mean()
        timed_out = [i + 1 for i in np.flatnonzero(sim.timed_out_channels())]
        lat = np.array(self.latencies) * 1e6 if self.latencies else np.zeros(1)
        s = sim.settings
        values = {
            'mode': self.mode,
            'sim_time_s': f'{sim.time_s:.3f}',
            'realtime_factor': f'{self._realtime_factor:.2f}',
            'tension_n': f'{sim.tension_n:.1f}',
            'tension_kgf': f'{n_to_kgf(sim.tension_n):.1f}',
            'actuator_model': sim.config.actuator_model,
            'negative_stiffness_n_per_m': f'{sim.negative_stiffness_n_per_m:.1f}',
            'k_crit_ideal_n_per_m': f'{k_ideal:.1f}',
            'k_crit_true_n_per_m': f'{k_true:.1f}',
            'vibration_rms_m': f'{rms.max():.3e}',
            'vibration_rms_per_channel_m': ' '.join(f'{v:.3e}' for v in rms),
            'mean_displacement_per_channel_m': ' '.join(f'{v:.3e}' for v in mean),
            'contact': ('none' if sim.contact is None else
                        f'channel {sim.contact[1]} touched the {sim.contact[2]} magnet at '
                        f't={sim.contact[0]:.3f} s'),
            'timed_out_channels': ' '.join(map(str, timed_out)) or 'none',
            'dead_channels': ' '.join(map(str, sorted(self.dead))) or 'none',
            'rejected_commands': str(sim.rejected_commands),
            'rejected_tensions': str(self.rejected_tensions),
            'tension_clamped': str(self.clamped_tension).lower(),
            'eccentricity': (f'on {s.eccentricity_amplitude_n:g} N {s.eccentricity_frequency_hz:g}'
                             ' Hz' if s.eccentricity_enabled else 'off'),
            'air_knife': f'on {s.air_knife_rms_n:g} N rms' if s.air_knife_enabled else 'off',
            'crossbow': f'on {s.crossbow_depth_m * 1e3:g} mm' if s.crossbow_enabled else 'off',
            'samples_in_period': str(self.samples_in_period),
            'loops_closed_pct': (f'{100.0 * self.closed_in_period / self.samples_in_period:.2f}'
                                 if self.samples_in_period else 'nan'),
            'latency_p50_us': f'{np.percentile(lat, 50):.0f}',
            'latency_p99_us': f'{np.percentile(lat, 99):.0f}',
            'latency_max_us': f'{lat.max():.0f}',
            'overruns': str(self.overruns),
        }
        if sim.contact is not None:
            level, message = ERROR, 'contact fault: ' + values['contact']
        elif self.dead:
            level, message = ERROR, f"no answer from channel(s) {values['dead_channels']}"
        elif timed_out and sim.step_index > 0:
            level, message = WARN, f"command timeout on channel(s) {values['timed_out_channels']}"
        elif self.last_problem:
            level, message = WARN, self.last_problem
        elif late := self._late_loops(values):
            level, message = WARN, late
        else:
            level, message = OK, 'running'
        return DiagnosticStatus(level=level, name='strip_sim: plant', message=message,
                                hardware_id='strip_sim',
                                values=[KeyValue(key=k, value=v) for k, v in values.items()])

    def _late_loops(self, values: dict) -> str:
        """Real time only: why this period's results depart from lockstep, or ''."""
        if self.mode != 'realtime' or self.samples_in_period < 10 or not self.seen:
            return ''
        closed = 100.0 * self.closed_in_period / self.samples_in_period
        if closed >= self.p['realtime.min_loops_closed_pct']:
            return ''
        return (f'real time: only {closed:.1f} % of loops closed within one sample (p99 '
                f"latency {values['latency_p99_us']} us): late forces add delay, so results "
                'depart from lockstep; SCHED_FIFO for the plant and controllers '
                '(line.fifo_priority) helps, --lockstep does not depend on timing')

    def publish_status(self) -> None:
        now = time.monotonic()
        span = now - self._status_wall
        if span > 0:
            self._realtime_factor = (self.sim.time_s - self._status_sim) / span
        st = self.status()
        self.status_pub.publish(st)
        arr = DiagnosticArray()
        arr.header.stamp = _stamp(self.sim.step_index * self.dt_ns)
        arr.status = [st]
        self.diag_pub.publish(arr)
        key = (st.level, st.message)
        if key != self._reported:
            if st.level == OK:
                self.get_logger().info(f'status: {st.message}')
            elif st.level == WARN:
                self.get_logger().warning(f'status: {st.message}')
            else:
                self.get_logger().error(f'status: {st.message}')
            self._reported = key
        self._status_wall, self._status_sim = now, self.sim.time_s
        self.latencies = []
        self.samples_in_period = self.closed_in_period = 0
        self.last_problem = ''

    # -- the loop -------------------------------------------------------------------
    def _after_step_bookkeeping(self) -> None:
        live = [c for c in self.lock_channels if c not in self.dead]
        self.samples_in_period += 1
        if live and all(self.answered[c - 1] for c in live):
            self.closed_in_period += 1
        if self.sim.contact is not None and not self._contact_reported:
            self._contact_reported = True
            self.get_logger().error(f'contact fault latched: channel {self.sim.contact[1]} '
                                    f'touched the {self.sim.contact[2]} magnet')
            self.publish_status()

    def run(self, executor, should_run=lambda: True) -> None:
        """Run the plant loop until rclpy shuts down or ``should_run()`` is False."""
        period = self.p['sample_period_s']
        status_period = self.p['status_period_s']
        next_status = time.monotonic() + min(status_period, 0.2)
        self._publish_sample(self.sim.current_sample())
        if self.mode == 'realtime':
            deadline = time.monotonic() + period
            while rclpy.ok(context=self.context) and should_run():
                now = time.monotonic()
                if now < deadline:
                    executor.spin_once(timeout_sec=deadline - now)
                    continue
                self._after_step_bookkeeping()
                sample = self.sim.step()
                self._publish_sample(sample)
                deadline += period
                if now - deadline > 20 * period:  # fell far behind: resynchronize
                    self.overruns += 1
                    deadline = now + period
                if now >= next_status:
                    self.publish_status()
                    next_status = now + status_period
            return
        first = True
        while rclpy.ok(context=self.context) and should_run():
            waited_from = time.monotonic()
            last_send = waited_from
            timeout = (self.p['lockstep.startup_timeout_s'] if first
                       else self.p['lockstep.channel_timeout_s'])
            while True:
                live = [c for c in self.lock_channels if c not in self.dead]
                if all(self.answered[c - 1] for c in live):
                    break
                now = time.monotonic()
                if now - waited_from > timeout:
                    missing = [c for c in live if not self.answered[c - 1]]
                    self.dead.update(missing)
                    self.get_logger().error(
                        f'lockstep: no answer from channel(s) {missing} for {timeout:g} s; '
                        'no longer waiting for them (their force times out to zero)')
                    break
                if now - last_send > self.p['lockstep.resend_period_s']:
                    self._resend_sample()
                    last_send = now
                if now >= next_status:
                    self.publish_status()
                    next_status = now + status_period
                executor.spin_once(timeout_sec=0.002)
                if not (rclpy.ok(context=self.context) and should_run()):
                    return
            first = False
            self._after_step_bookkeeping()
            sample = self.sim.step()
            self._publish_sample(sample)
            if not live:  # nobody to wait for: still serve parameters, tension, services
                executor.spin_once(timeout_sec=0)
            now = time.monotonic()
            if now >= next_status:
                self.publish_status()
                next_status = now + status_period


def main(args=None) -> int:
    return run_node('strip_sim', StripSimNode, args=args,
                    run=lambda node, executor, keep_running: node.run(executor, keep_running))


if __name__ == '__main__':
    raise SystemExit(main())
