"""Topic names of the strip stabilizer graph (REP 144 names, SI units, REP 103).

Every topic, its type, units and QoS is listed in README.md ("Interface for the plant
HMI"); keep the two in step.
"""

GAPS = '/strip/gaps'
"""sensor_msgs/JointState: names gap_1..gap_5, position = measured gap [m] to the
+z magnet of each pair (nominal 0.015 m, strip centred between magnets 0.030 m apart).
Stamp = sample time.  Published by strip_sim at the sample rate (default 1 kHz)."""

FORCE_COMMAND = '/strip/force_command'
"""sensor_msgs/JointState: names actuator_1..actuator_5 (any subset), effort = commanded
force [N], positive towards the +z magnet.  Stamp = stamp of the gap sample answered."""

FORCE_APPLIED = '/strip/force_applied'
"""sensor_msgs/JointState: effort = force the plant applied [N] after saturation and
command timeout (zero for a timed-out channel)."""

DISPLACEMENT_TRUE = '/strip/displacement_true'
"""sensor_msgs/JointState: position = true strip displacement [m] at the sensors
(no noise, no offset), velocity [m/s].  For analysis only."""

TENSION = '/strip/tension'
"""std_msgs/Float64: line tension [N] as the tension meter reads it (the PLC, an OPC UA
write; in simulation strip_sim's meter model).  Latched, published on change."""

TENSION_TRUE = '/strip/tension_true'
"""std_msgs/Float64: the strip's true tension [N], simulation only: the scenario (the
line's bridles) publishes it and strip_sim's dynamics follow it, so a faulty reading on
/strip/tension does not move the simulated strip.  Latched."""

COIL = '/strip/coil'
"""std_msgs/Float64MultiArray: data = [width_m, thickness_m] of the coil in the line."""

SCHEDULE = '/strip/schedule'
"""Gain schedule decision (see gain_scheduler): tension, g, K_crit, K applied, margin."""

PLANT_STATUS = '/strip/plant_status'
"""Plant status (see strip_sim): contact fault, timed-out channels, disturbances."""

GAP_TREND = '/strip/gap_trend'
"""std_msgs/Float64MultiArray, one block per controller node every 100 samples (10 Hz at
1 kHz, line time): layout.data_offset header = [start_time_s, sample_period_s, channel
numbers...], then per channel (dim 0) the gaps [m] and the forces sent [N] (dim 1) of
each sample (dim 2).  A missing or rejected gap is NaN.  Low rate: for status and trends."""

LINE_STATUS = '/strip/line_status'
"""diagnostic_msgs/DiagnosticArray, 10 Hz, latched: the line status for HMIs (keys in
strip_ros_common.status_keys): a 'line' status, one per channel, one per alarm."""

OPERATOR_COMMANDS = '/strip/operator_commands'
"""diagnostic_msgs/DiagnosticStatus, one per operator command a node answered (its
services set_vibration_control, set_flatness_control, reset_faults, reset_guard,
acknowledge_alarms, ...): level OK = done, WARN = refused; message = the answer; keys in
strip_ros_common.status_keys.Command.  Reliable; recorded, listed by strip-bag analyze."""

LINE_SPEED = '/strip/line_speed'
"""std_msgs/Float64: line speed [m/s]."""

DIAGNOSTICS = '/diagnostics'
DIAGNOSTICS_AGG = '/diagnostics_agg'
"""diagnostic_msgs/DiagnosticArray: /diagnostics grouped by path (diagnostic_aggregator
convention), 1 Hz and at once on a change to ERROR."""
DIAGNOSTICS_TOPLEVEL = '/diagnostics_toplevel_state'
"""diagnostic_msgs/DiagnosticStatus: the line's overall level (latched)."""
CLOCK = '/clock'

N_CHANNELS = 5


def gap_names(n: int = N_CHANNELS) -> list[str]:
    return [f'gap_{i + 1}' for i in range(n)]


def actuator_names(n: int = N_CHANNELS) -> list[str]:
    return [f'actuator_{i + 1}' for i in range(n)]
