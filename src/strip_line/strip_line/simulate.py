"""`strip-line simulate`: the line in one process, no DDS, written as a recording.

Runs :class:`strip_model.line_simulation.LineSimulation` (the nodes' core classes on
simulated time) on a scenario and a line configuration, and writes what the line would
have published as a bag in the recorder's format (strip_bag.bagwriter: metadata.yaml,
MCAP with ros2msg schemas and CDR messages, the parameter file and the scenario
attached), so ``strip-bag info`` and ``strip-bag analyze`` read it unchanged.  Topics:
/strip/gaps, /strip/displacement_true, /strip/force_applied, /strip/force_command
(JointState, one per sample), /strip/tension_true, /strip/tension (the plant's meter),
/strip/plant_status, /strip/schedule,
/diagnostics, /parameter_events (the gains and parameters the scheduler and the
scenario set) and /strip/operator_commands (the answers to the scenario's ``command:``
events, executed on the same core objects the nodes' services call).  No rclpy: the
1 kHz JointStates are encoded in blocks from a fixed CDR layout, the rest by mcap_ros2's
encoder from the stored schemas.
"""

from __future__ import annotations

import json
import math
import struct
import time
from pathlib import Path

import numpy as np

from strip_ros_common import topics
from strip_ros_common.cdr import CDR_LE, JointStateBlock
from strip_ros_common.status_keys import (Command as CommandKeys, Plant as PlantKeys,
                                         Scheduler as SchedKeys, command_status_name)

class BagSink:
    """Writes what the simulated line publishes into a bag (module docstring)."""

    def __init__(self, bag_dir: Path, params_text: str, scenario_text: str,
                 channels, truth_every: int = 1):
        from mcap_ros2._dynamic import serialize_dynamic

        from strip_bag import msgdefs
        from strip_bag.bagwriter import BagWriter, default_qos
        self.writer = BagWriter(bag_dir, chunk_interval_s=3600.0, metadata_interval_s=3600.0)
        control = [default_qos('best_effort', 'volatile', 2)]
        latched = [default_qos('reliable', 'transient_local', 1)]
        events = [default_qos('reliable', 'volatile', 50)]
        add = self.writer.add_topic
        self.ids = {
            'gaps': add(topics.GAPS, 'sensor_msgs/msg/JointState', control),
            'truth': add(topics.DISPLACEMENT_TRUE, 'sensor_msgs/msg/JointState', control),
            'applied': add(topics.FORCE_APPLIED, 'sensor_msgs/msg/JointState', control),
            'command': add(topics.FORCE_COMMAND, 'sensor_msgs/msg/JointState', control),
            'tension': add(topics.TENSION, 'std_msgs/msg/Float64', latched),
            'tension_true': add(topics.TENSION_TRUE, 'std_msgs/msg/Float64', latched),
            'line_speed': add(topics.LINE_SPEED, 'std_msgs/msg/Float64', latched),
            'plant_status': add(topics.PLANT_STATUS, 'diagnostic_msgs/msg/DiagnosticStatus',
                                latched),
            'schedule': add(topics.SCHEDULE, 'diagnostic_msgs/msg/DiagnosticStatus', latched),
            'diagnostics': add(topics.DIAGNOSTICS, 'diagnostic_msgs/msg/DiagnosticArray',
                               events),
            'commands': add(topics.OPERATOR_COMMANDS, 'diagnostic_msgs/msg/DiagnosticStatus',
                            [default_qos('reliable', 'volatile', 20)]),
            'parameters': add('/parameter_events', 'rcl_interfaces/msg/ParameterEvent',
                              [default_qos('reliable', 'volatile', 1000)]),
        }
        self.writer.add_attachment('params.yaml', params_text.encode())
        self.writer.add_attachment('scenario.yaml', scenario_text.encode())
        self._enc = {}
        for type_name in ('diagnostic_msgs/msg/DiagnosticStatus',
                          'diagnostic_msgs/msg/DiagnosticArray',
                          'rcl_interfaces/msg/ParameterEvent'):
            name = type_name.replace('/msg/', '/')
            self._enc[type_name] = serialize_dynamic(name, msgdefs.schema_text(type_name))[name]
        n = topics.N_CHANNELS
        self.channels = list(channels)
        self.gap_block = JointStateBlock(topics.gap_names(n), n, 0, 0)
        self.truth_block = JointStateBlock(topics.gap_names(n), n, n, 0)
        self.act_block = JointStateBlock(topics.actuator_names(n), 0, 0, n)
        self.cmd_block = JointStateBlock([f'actuator_{c}' for c in self.channels], 0, 0,
                                         len(self.channels))
        self.truth_every = max(1, int(truth_every))
        self.dt_ns = 1_000_000
        self.encode_s = 0.0

    # --- the sink calls ---------------------------------------------------------------
    def samples(self, first_index, gaps, displacement, velocity, applied, commands):
        start = time.perf_counter()
        n = len(gaps)
        stamps = (first_index + np.arange(n, dtype=np.int64)) * self.dt_ns
        w = self.writer
        rows = self.gap_block.encode(stamps, position=gaps)
        idx = [c - 1 for c in self.channels]
        cmd = self.cmd_block.encode(stamps, effort=commands[:, idx])
        keep = (first_index + np.arange(n)) % self.truth_every == 0
        truth = self.truth_block.encode(stamps[keep], position=displacement[keep],
                                        velocity=velocity[keep])
        act = self.act_block.encode(stamps[keep], effort=applied[keep])
        ids = self.ids
        j = 0
        for i in range(n):
            t = int(stamps[i])
            w.write(ids['gaps'], t, rows[i].tobytes())
            if keep[i]:
                w.write(ids['truth'], t, truth[j].tobytes())
                w.write(ids['applied'], t, act[j].tobytes())
                j += 1
            w.write(ids['command'], t, cmd[i].tobytes())
        self.encode_s += time.perf_counter() - start

    def tension(self, t_s, value_n):
        self.writer.write(self.ids['tension'], _ns(t_s), CDR_LE + struct.pack('<d', value_n))

    def tension_true(self, t_s, value_n):
        self.writer.write(self.ids['tension_true'], _ns(t_s),
                          CDR_LE + struct.pack('<d', value_n))

    def line_speed(self, t_s, value_m_s):
        self.writer.write(self.ids['line_speed'], _ns(t_s),
                          CDR_LE + struct.pack('<d', value_m_s))

    def _status(self, level, name, message, hardware_id, values):
        return {'level': int(level), 'name': name, 'message': message,
                'hardware_id': hardware_id,
                'values': [{'key': k, 'value': str(v)} for k, v in values.items()]}

    def _publish_status(self, topic_key, t_s, status):
        enc = self._enc
        t = _ns(t_s)
        self.writer.write(self.ids[topic_key], t,
                          enc['diagnostic_msgs/msg/DiagnosticStatus'](status))
        arr = {'header': {'stamp': {'sec': t // 1_000_000_000, 'nanosec': t % 1_000_000_000},
                          'frame_id': ''}, 'status': [status]}
        self.writer.write(self.ids['diagnostics'], t,
                          enc['diagnostic_msgs/msg/DiagnosticArray'](arr))

    def plant_status(self, t_s, level, message, values):
        self._publish_status('plant_status', t_s, self._status(
            level, PlantKeys.NAME, message, PlantKeys.HARDWARE_ID, values))

    def schedule(self, t_s, level, message, d, guard):
        values = {SchedKeys.TENSION_N: d.tension_n, SchedKeys.TENSION_USED_N: d.tension_used_n,
                  SchedKeys.K_CRIT: d.k_crit, SchedKeys.K_CRIT_TRUE: d.k_crit_true,
                  SchedKeys.K_NEG: d.k_neg, SchedKeys.MARGIN: d.margin,
                  SchedKeys.K_TARGET: d.k_target, SchedKeys.K_APPLIED: d.k_applied,
                  SchedKeys.CAP: 'none' if d.cap is None else d.cap,
                  SchedKeys.COMPUTE_S: d.compute_s, SchedKeys.WIDTH_M: d.width_m,
                  SchedKeys.THICKNESS_M: d.thickness_m,
                  SchedKeys.GUARD_TRIPPED: guard.tripped,
                  SchedKeys.GUARD_REASON: guard.trip.reason if guard.tripped else '',
                  SchedKeys.GUARD_TRIP_TIME_S: (round(guard.trip.time_s, 4) if guard.tripped
                                                else 'none'),
                  SchedKeys.EVENT: d.event,
                  SchedKeys.G_M_PER_N: json.dumps(np.asarray(d.g).round(12).tolist())}
        self._publish_status('schedule', t_s, self._status(
            level, 'gain_scheduler', message, SchedKeys.HARDWARE_ID, values))

    def parameter(self, t_s, node, name, value):
        t = _ns(t_s)
        self.writer.write(self.ids['parameters'], t, self._enc[
            'rcl_interfaces/msg/ParameterEvent']({
                'stamp': {'sec': t // 1_000_000_000, 'nanosec': t % 1_000_000_000},
                'node': node, 'new_parameters': [],
                'changed_parameters': [{'name': name, 'value': _parameter_value(value)}],
                'deleted_parameters': []}))

    def log(self, t_s, text):
        pass

    def command(self, t_s, node, call, success, message, changed):
        """An operator command's answer, as the node's OperatorCommands records it."""
        text = f'{call}: {message}' if success else f'{call} refused: {message}'
        status = self._status(0 if success else 1, command_status_name(node.lstrip('/')),
                              text, node, {
                                  CommandKeys.COMMAND: call,
                                  CommandKeys.SERVICE: f'{node}/{call.split("(")[0]}',
                                  CommandKeys.SUCCESS: str(success).lower(),
                                  CommandKeys.CHANGED: str(changed).lower(),
                                  CommandKeys.LINE_TIME_S: f'{t_s:.6f}'})
        self.writer.write(self.ids['commands'], _ns(t_s),
                          self._enc['diagnostic_msgs/msg/DiagnosticStatus'](status))

    def close(self):
        self.writer.close()


def _ns(t_s: float) -> int:
    return int(round(t_s * 1e9))


def _parameter_value(value) -> dict:
    """rcl_interfaces/ParameterValue of a Python value."""
    out = {'type': 0, 'bool_value': False, 'integer_value': 0, 'double_value': 0.0,
           'string_value': '', 'byte_array_value': [], 'bool_array_value': [],
           'integer_array_value': [], 'double_array_value': [], 'string_array_value': []}
    if isinstance(value, bool):
        out.update(type=1, bool_value=value)
    elif isinstance(value, int):
        out.update(type=2, integer_value=value)
    elif isinstance(value, float):
        out.update(type=3, double_value=value)
    elif isinstance(value, str):
        out.update(type=4, string_value=value)
    elif isinstance(value, list) and value and all(isinstance(v, bool) for v in value):
        out.update(type=6, bool_array_value=list(value))
    elif isinstance(value, list) and all(isinstance(v, int) and not isinstance(v, bool)
                                         for v in value):
        out.update(type=7, integer_array_value=list(value))
    elif isinstance(value, list) and all(isinstance(v, (int, float)) for v in value):
        out.update(type=8, double_array_value=[float(v) for v in value])
    elif isinstance(value, list):
        out.update(type=9, string_array_value=[str(v) for v in value])
    return out


def simulate(config_path, scenario_path, out_dir, engine: str = 'compiled',
             record: bool = True, echo=print) -> dict:
    """Run the scenario in process; returns the timings (seconds) and the bag folder.

    ConfigError / ScenarioError for bad input (the caller prints one line).
    """
    from strip_model.line_simulation import LineSimulation, NullSink
    from strip_model.scenario import load_scenario

    from .config import (default_scenario_path, load_config, node_specs, params_file_text,
                         with_start_parameters)
    scenario_path = Path(scenario_path) if scenario_path else default_scenario_path()
    scenario = load_scenario(scenario_path)
    cfg = with_start_parameters(load_config(config_path), scenario.start_parameters,
                                str(scenario_path))
    specs = node_specs(cfg, 'lockstep', str(scenario_path))
    values = {s.kind: s.parameters for s in specs if s.kind != 'strip_ppf_controller'}
    ctrl = [s for s in specs if s.kind == 'strip_ppf_controller']
    values['strip_ppf_controller'] = dict(ctrl[0].parameters) if ctrl else {}
    channels = cfg['line'].get('channels', [1, 2, 3, 4, 5])
    start = time.perf_counter()
    line = LineSimulation(values, scenario, channels=channels,
                          scheduler=bool(cfg['line'].get('scheduler', True)), engine=engine)
    build_s = time.perf_counter() - start
    sink = NullSink()
    bag_dir = None
    if record:
        bag_dir = Path(out_dir)
        sink = BagSink(bag_dir, params_file_text(specs), scenario_path.read_text(), channels,
                       values['strip_sim'].get('publish.truth_every', 1))
    echo(f'strip-line: simulating scenario {scenario.name!r} ({scenario.duration_s:g} s) in '
         f'process ({engine} engine); model built in {build_s:.1f} s')
    timings = line.run(sink)
    close_s = 0.0
    if record:
        before = time.perf_counter()
        sink.close()
        close_s = time.perf_counter() - before
    sim_s = timings.samples * line.dt
    stepping = max(timings.stepping_s - timings.k_crit_s, 1e-9)
    result = {'scenario': scenario.name, 'simulated_s': round(sim_s, 3), 'engine': engine,
              'build_s': round(build_s, 3),
              'stepping_s': round(stepping, 3),
              'k_crit_s': round(timings.k_crit_s, 3),
              'recording_s': round(timings.sink_s + close_s, 3) if record else 0.0,
              'stepping_x_real_time': round(sim_s / stepping, 1),
              'whole_run_x_real_time': round(sim_s / (timings.stepping_s + timings.sink_s
                                                      + close_s), 1),
              'bag': str(bag_dir) if bag_dir else None,
              'contact': line.sim.contact}
    echo(f'strip-line: {sim_s:g} s simulated: stepping {stepping:.2f} s '
         f'({result["stepping_x_real_time"]:g}x real time), the scheduler\'s K_crit '
         f'computations {timings.k_crit_s:.2f} s, recording {result["recording_s"]:.2f} s')
    if record:
        echo(f'strip-line: bag: {bag_dir}')
    if not math.isfinite(sim_s):
        raise RuntimeError('no samples simulated')
    return result
