"""strip_sim: plant simulator node (docs/plant.md).

Plumbing around the ROS-free core: parameters from strip_model.plant_schema, the physics
in :class:`strip_model.simulation.StripSimulation`, the loop bookkeeping (answers, dead
channels, latencies) and the health levels in strip_model.plant_supervision, the inputs'
checks in strip_sim.inputs, the status values in strip_sim.status.  The node runs its
own loop instead of a timer (strip_sim.pacing): ``mode: realtime`` steps every
``sample_period_s`` of wall time (overruns counted); ``mode: lockstep`` steps once every
live channel has answered (with ``computation_delay_samples`` 1, the default, pipelined:
once they answered the sample before), a channel silent for ``lockstep.channel_timeout_s``
(wall) is dead until it answers again, and with ``lockstep.wait_for_recording_s`` the
first step waits for the recorder.
"""

from __future__ import annotations

import time

import rclpy
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64
from strip_model.params import n_to_kgf
from strip_model.plant_schema import PLANT_SCHEMA
from strip_model.plant_supervision import (LoopCoordinator, PlantLineSpeed, TensionMeter,
                                           plant_config)
from strip_model.simulation import StripSimulation

from strip_ros_common import qos, topics
from strip_ros_common.cdr import JointStateBlock
from strip_ros_common.commands import OperatorCommands
from strip_ros_common.main import run_node
from strip_ros_common.params import declare_schema
from strip_ros_common.status_keys import Plant as Keys
from strip_ros_common.status_keys import Recorder as RecorderKeys
from strip_ros_common.status_keys import recorder_streams

from .inputs import PlantInputs
from .pacing import Pacer, PacingSettings, recording_gate_missing
from .status import LoopCounters, StatusPeriod, plant_status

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
        self.loop = LoopCoordinator(N_CH, p['lockstep.channels'], pipelined=(
            self.mode == 'lockstep' and self.sim.delay_samples > 0))
        self.gap_names = topics.gap_names(N_CH)
        self.act_names = topics.actuator_names(N_CH)
        self.inputs = PlantInputs(self.sim, self.loop, self.act_names, self.dt_ns,
                                  line_speed=PlantLineSpeed(p))  # the roll follows the line
        self.pacer = Pacer(PacingSettings.from_values(p), self.loop, self, self.get_logger())
        self.period = StatusPeriod(time.monotonic())
        # the JointState streams go out as CDR bytes written into a template (no message
        # objects: building and converting them was most of a publication's cost)
        self._gap_cdr = JointStateBlock(self.gap_names, N_CH, 0, 0)
        self._truth_cdr = JointStateBlock(self.gap_names, N_CH, N_CH, 0)
        self._force_cdr = JointStateBlock(self.act_names, 0, 0, N_CH)
        self._gap_bytes = None  # the current sample as published, and its stamp
        self._gap_stamp = None
        self._contact_reported = False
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
        # the line's true tension in; the tension meter's reading out (docs/plant.md)
        self.create_subscription(Float64, topics.TENSION_TRUE, self._on_tension, qos.latched())
        self.tension_pub = (self.create_publisher(Float64, topics.TENSION, qos.latched())
                            if p['tension_reading.publish'] else None)
        self.meter = TensionMeter(int(round(p['tension_reading.period_s'] * 1e9)))
        self.create_subscription(Float64, topics.LINE_SPEED, self._on_line_speed,
                                 qos.latched())
        OperatorCommands(self).trigger('reset', self._reset)
        self._recorder_matched = None  # topic -> publishers, from the recorder's status
        self._recorder_sub = None
        if self.pacer.gate_open:
            self._recorder_sub = self.create_subscription(
                DiagnosticArray, topics.DIAGNOSTICS, self._on_diagnostics, qos.events())
        self._command_sub = self.create_subscription(JointState, topics.FORCE_COMMAND,
                                                     self._on_command, cs)
        self.params.on_change(self._apply_parameters)

    @property
    def dead(self) -> set:
        """Channels lockstep no longer waits for (no answer within the timeout)."""
        return self.loop.dead

    # -- inputs -----------------------------------------------------------------
    def _on_diagnostics(self, msg: DiagnosticArray) -> None:
        for st in msg.status:
            if st.name == RecorderKeys.NAME:
                self._recorder_matched = recorder_streams({kv.key: kv.value
                                                           for kv in st.values})

    def recording_missing(self) -> list[str]:
        """Loop topics the recorder does not receive yet (pacing.recording_gate_missing)."""
        writers = {pub.topic_name: (pub.get_subscription_count(),
                                    self.count_subscribers(pub.topic_name))
                   for pub in (self.truth_pub, self.force_pub)}
        return recording_gate_missing(self._recorder_matched,
                                      self._command_sub.get_publisher_count(), writers)

    def recording_gate_done(self) -> None:
        self.destroy_subscription(self._recorder_sub)
        self._recorder_sub = None

    def _on_command(self, msg: JointState) -> None:
        wall = time.perf_counter()
        for ch in self.inputs.command(_stamp_ns(msg.header.stamp), msg.name, msg.effort, wall):
            self.get_logger().info(f'channel {ch} answers again')

    def _on_tension(self, msg: Float64) -> None:
        refusal, warning = self.inputs.tension(msg.data)
        if refusal:
            self.get_logger().warning(refusal, throttle_duration_sec=1.0)
        if warning:
            self.get_logger().warning(warning)

    def _on_line_speed(self, msg: Float64) -> None:
        problem, f = self.inputs.line_speed(msg.data)
        if problem:
            self.get_logger().warning(problem, throttle_duration_sec=1.0)
        else:
            self.get_logger().info(f'line speed {msg.data:g} m/s: eccentricity at {f:.3f} Hz',
                                   throttle_duration_sec=1.0)

    def _reset(self) -> tuple:
        """~/reset (operator command): clear the contact latch, strip at rest."""
        was = self.sim.contact
        self.sim.reset()
        self._contact_reported = False
        return True, ('contact fault cleared, strip at rest' if was
                      else 'strip at rest (no contact fault was latched)'), True

    def _apply_parameters(self, changed: dict) -> None:
        changed = dict(changed)
        if 'lockstep.max_speed' in changed:  # PACING_PARAMETERS: the loop's, not the plant's
            self.pacer.set_max_speed(changed.pop('lockstep.max_speed'))
        changes = {PLANT_SCHEMA[name].field: value for name, value in changed.items()}
        if changes:
            self.sim.update_settings(**changes)
            self.get_logger().info('plant settings: ' + ', '.join(
                f'{k}={v}' for k, v in changes.items()))

    # -- outputs ----------------------------------------------------------------
    def resend(self) -> None:
        """Publish the current sample again (lockstep: lost or undiscovered)."""
        self.clock_pub.publish(Clock(clock=self._gap_stamp))
        self.gap_pub.publish(self._gap_bytes)

    def _publish_sample(self, sample) -> None:
        ns = self.sim.step_index * self.dt_ns
        stamp = _stamp(ns)
        if self.sim.step_index % self.clock_every == 0:
            self.clock_pub.publish(Clock(clock=stamp))
        self._gap_bytes = self._gap_cdr.one(ns, position=sample.gaps_m)
        self._gap_stamp = stamp
        self.loop.sample_sent(ns, time.perf_counter())
        self.gap_pub.publish(self._gap_bytes)
        reading = self.sim.tension_reading_n
        if self.tension_pub is not None and self.meter.due(reading, ns):
            self.tension_pub.publish(Float64(data=reading))
        if self.sim.step_index % self.truth_every:
            return
        self.truth_pub.publish(self._truth_cdr.one(ns, position=sample.displacement_m,
                                                   velocity=sample.velocity_m_s))
        self.force_pub.publish(self._force_cdr.one(ns, effort=sample.force_applied_n))

    def status(self) -> DiagnosticStatus:
        """The plant's status (also on /diagnostics): faults, tension, limits, stats."""
        i = self.inputs
        level, message, values = plant_status(
            self.sim, self.loop, self.mode, self.p['realtime.min_loops_closed_pct'],
            LoopCounters(self.period.realtime_factor, i.rejected_tensions, i.tension_clamped,
                         self.pacer.overruns, i.last_problem))
        return DiagnosticStatus(level=LEVELS[level], name=Keys.NAME, message=message,
                                hardware_id=Keys.HARDWARE_ID,
                                values=[KeyValue(key=k, value=v) for k, v in values.items()])

    def publish_status(self) -> None:
        self.period.measure(time.monotonic(), self.sim.time_s)
        st = self.status()
        self.status_pub.publish(st)
        arr = DiagnosticArray(status=[st])
        arr.header.stamp = _stamp(self.sim.step_index * self.dt_ns)
        self.diag_pub.publish(arr)
        if self.period.changed(st.level, st.message):
            if st.level == DiagnosticStatus.OK:  # one call per severity (rclpy)
                self.get_logger().info(f'status: {st.message}')
            elif st.level == DiagnosticStatus.WARN:
                self.get_logger().warning(f'status: {st.message}')
            else:
                self.get_logger().error(f'status: {st.message}')
        self.loop.new_period()
        self.inputs.last_problem = ''

    # -- the loop (strip_sim.pacing) ------------------------------------------------
    def step(self) -> None:
        """Step the plant and publish the next sample (reporting a new contact fault)."""
        if self.sim.contact is not None and not self._contact_reported:
            self._contact_reported = True
            self.get_logger().error(f'contact fault latched: channel {self.sim.contact[1]} '
                                    f'touched the {self.sim.contact[2]} magnet')
            self.publish_status()
        self._publish_sample(self.sim.step())

    def run(self, executor, should_run=lambda: True) -> None:
        """Run the plant loop until rclpy shuts down or ``should_run()`` is False."""
        self._publish_sample(self.sim.current_sample())
        self.pacer.run(lambda timeout_s: executor.spin_once(timeout_sec=timeout_s),
                       lambda: rclpy.ok(context=self.context) and should_run())


def main(args=None) -> int:
    return run_node('strip_sim', StripSimNode, args=args,
                    run=lambda node, executor, keep_running: node.run(executor, keep_running))


if __name__ == '__main__':
    raise SystemExit(main())
