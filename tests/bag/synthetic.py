"""Small synthetic bags written with strip_bag's BagWriter (no ROS, no DDS).

Messages are serialized with the independent `rosbags` CDR serializer, so the bytes are
exactly what a ROS publisher sends.
"""

import math

from rosbags.typesys import Stores, get_typestore
from strip_bag.bagwriter import BagWriter, default_qos

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
T0_NS = 1_700_000_000 * 10**9


def joint_state(t_ns, k, positions=(), efforts=(), names=()):
    JointState = TYPESTORE.types['sensor_msgs/msg/JointState']
    Header = TYPESTORE.types['std_msgs/msg/Header']
    Time = TYPESTORE.types['builtin_interfaces/msg/Time']
    import numpy as np
    msg = JointState(header=Header(stamp=Time(sec=t_ns // 10**9, nanosec=t_ns % 10**9),
                                   frame_id=str(k)),
                     name=list(names), position=np.asarray(positions, float),
                     velocity=np.zeros(0), effort=np.asarray(efforts, float))
    return TYPESTORE.serialize_cdr(msg, 'sensor_msgs/msg/JointState')


def float64(value):
    Float64 = TYPESTORE.types['std_msgs/msg/Float64']
    return TYPESTORE.serialize_cdr(Float64(data=float(value)), 'std_msgs/msg/Float64')


def write_bag(folder, duration_s=2.0, rate_hz=200.0, chunk_every=20, **kwargs):
    """A bag of gaps and truth (JointState) at rate_hz plus a latched tension.

    Log times are evenly spaced from T0_NS; a chunk is closed every `chunk_every` samples.
    Returns the number of messages per topic.
    """
    bag = BagWriter(folder, chunk_interval_s=1e9, **kwargs)
    gaps = bag.add_topic('/strip/gaps', 'sensor_msgs/msg/JointState',
                         [default_qos('best_effort', depth=2)])
    truth = bag.add_topic('/strip/displacement_true', 'sensor_msgs/msg/JointState',
                          [default_qos('best_effort', depth=2)])
    tension = bag.add_topic('/strip/tension', 'std_msgs/msg/Float64',
                            [default_qos('reliable', 'transient_local', depth=1)])
    names = [f'gap_{i + 1}' for i in range(5)]
    bag.write(tension, T0_NS, float64(5884.0))
    n = int(duration_s * rate_hz)
    for k in range(n):
        t = T0_NS + int(k * 1e9 / rate_hz)
        z = [1e-3 * math.sin(2 * math.pi * 5 * k / rate_hz + i) for i in range(5)]
        bag.write(gaps, t, joint_state(t, k, [0.015 - v for v in z], names=names))
        bag.write(truth, t, joint_state(t, k, z, names=names))
        if (k + 1) % chunk_every == 0:
            bag.flush()
    bag.close()
    return {'/strip/gaps': n, '/strip/displacement_true': n, '/strip/tension': 1}


def write_session_bag(folder, rate_hz=500.0, phase_s=4.0, open_amp_m=1e-3, ctrl_amp_m=2.5e-4,
                      freq_hz=15.0, commands=(), command_hole_s=None, fault_at_s=None,
                      controller_reports=(), recording_hole_s=None, tension_steps=()):
    """Two phases: open loop (force commands 0) then control (non-zero commands).

    Truth displacement is a sinusoid of open_amp_m then ctrl_amp_m per channel, at freq_hz;
    stamps are the sample times, log times 1 ms later.  ``commands``: (t_s, level, name,
    message) records on /strip/operator_commands; ``command_hole_s``: (t0, t1), no force
    command recorded in between; ``fault_at_s``: an ERROR on /diagnostics then;
    ``controller_reports``: (t_s, vibration on) statuses of controller channel 1 on
    /diagnostics (K_PPF 2000 N/m); ``recording_hole_s``: (t0, t1), neither displacement
    nor command recorded in between (a restarted recorder); ``tension_steps``: (t_s, kgf)
    readings after the first (600 kgf at 0 s).  Returns the switch time [s].
    """
    import numpy as np
    bag = BagWriter(folder, chunk_interval_s=1e9)
    truth = bag.add_topic('/strip/displacement_true', 'sensor_msgs/msg/JointState',
                          [default_qos('best_effort', depth=2)])
    force = bag.add_topic('/strip/force_command', 'sensor_msgs/msg/JointState',
                          [default_qos('best_effort', depth=2)])
    tension = bag.add_topic('/strip/tension', 'std_msgs/msg/Float64',
                            [default_qos('reliable', 'transient_local', depth=1)])
    gap_names = [f'gap_{i + 1}' for i in range(5)]
    act_names = [f'actuator_{i + 1}' for i in range(5)]
    bag.write(tension, T0_NS, float64(600 * 9.80665))
    for t_s, kgf in tension_steps:
        bag.write(tension, T0_NS + int(t_s * 1e9), float64(kgf * 9.80665))
    if fault_at_s is not None or controller_reports:
        diag = bag.add_topic('/diagnostics', 'diagnostic_msgs/msg/DiagnosticArray',
                             [default_qos('reliable', depth=50)])
    if fault_at_s is not None:
        bag.write(diag, T0_NS + int(fault_at_s * 1e9),
                  diagnostic_error('strip_ppf_controller: channel 1', 'input timeout'))
    for t_s, on in controller_reports:
        bag.write(diag, T0_NS + int(t_s * 1e9), diagnostic_array(
            0, 'strip_ppf_controller: channel 1', 'controlling',
            {'k_ppf': '2000.0', 'vibration_control': str(on).lower()}))
    if commands:
        topic = bag.add_topic('/strip/operator_commands', 'diagnostic_msgs/msg/DiagnosticStatus',
                              [default_qos('reliable', depth=20)])
        for t_s, level, name, message in commands:
            bag.write(topic, T0_NS + int(t_s * 1e9) + 10**6,
                      diagnostic_status(level, name, message))
    n = int(2 * phase_s * rate_hz)
    for k in range(n):
        t = k / rate_hz
        stamp = T0_NS + int(round(t * 1e9))
        if recording_hole_s is not None and recording_hole_s[0] <= t < recording_hole_s[1]:
            continue
        amp = open_amp_m if t < phase_s else ctrl_amp_m
        z = amp * np.sin(2 * np.pi * freq_hz * t + np.arange(5))
        bag.write(truth, stamp + 10**6, joint_state(stamp, k, z, names=gap_names))
        u = np.zeros(5) if t < phase_s else -2000.0 * z + 0.5
        if command_hole_s is None or not command_hole_s[0] <= t < command_hole_s[1]:
            bag.write(force, stamp + 2 * 10**6, joint_state(stamp, k, efforts=u,
                                                            names=act_names))
        if (k + 1) % 100 == 0:
            bag.flush()
    bag.close()
    return phase_s


def parameter_event(node, name, values):
    """rcl_interfaces/ParameterEvent: node changed `name` to a double array."""
    import numpy as np
    T = TYPESTORE.types
    value = T['rcl_interfaces/msg/ParameterValue'](
        type=8, bool_value=False, integer_value=0, double_value=0.0, string_value='',
        byte_array_value=np.zeros(0, np.uint8), bool_array_value=np.zeros(0, np.bool_),
        integer_array_value=np.zeros(0, np.int64),
        double_array_value=np.asarray(values, float), string_array_value=[])
    stamp = T['builtin_interfaces/msg/Time'](sec=0, nanosec=0)
    msg = T['rcl_interfaces/msg/ParameterEvent'](
        stamp=stamp, node=node, new_parameters=[],
        changed_parameters=[T['rcl_interfaces/msg/Parameter'](name=name, value=value)],
        deleted_parameters=[])
    return TYPESTORE.serialize_cdr(msg, 'rcl_interfaces/msg/ParameterEvent')


def diagnostic_status(level, name, message):
    T = TYPESTORE.types
    status = T['diagnostic_msgs/msg/DiagnosticStatus'](level=level, name=name, message=message,
                                                       hardware_id='/' + name, values=[])
    return TYPESTORE.serialize_cdr(status, 'diagnostic_msgs/msg/DiagnosticStatus')


def diagnostic_array(level, name, message, values: dict):
    T = TYPESTORE.types
    stamp = T['builtin_interfaces/msg/Time'](sec=0, nanosec=0)
    header = T['std_msgs/msg/Header'](stamp=stamp, frame_id='')
    kvs = [T['diagnostic_msgs/msg/KeyValue'](key=k, value=v) for k, v in values.items()]
    status = T['diagnostic_msgs/msg/DiagnosticStatus'](level=level, name=name, message=message,
                                                       hardware_id='actuator_1', values=kvs)
    msg = T['diagnostic_msgs/msg/DiagnosticArray'](header=header, status=[status])
    return TYPESTORE.serialize_cdr(msg, 'diagnostic_msgs/msg/DiagnosticArray')


def diagnostic_error(name, message):
    T = TYPESTORE.types
    stamp = T['builtin_interfaces/msg/Time'](sec=0, nanosec=0)
    header = T['std_msgs/msg/Header'](stamp=stamp, frame_id='')
    status = T['diagnostic_msgs/msg/DiagnosticStatus'](level=b'\x02'[0], name=name,
                                                       message=message, hardware_id='',
                                                       values=[])
    msg = T['diagnostic_msgs/msg/DiagnosticArray'](header=header, status=[status])
    return TYPESTORE.serialize_cdr(msg, 'diagnostic_msgs/msg/DiagnosticArray')


def write_commissioning_bag(folder, data, plant_parameters, with_test_force=True,
                            fault_at_s=None):
    """A commissioning recording from an identification.ExcitationData record.

    Gaps (nominal 15 mm - y) stamped with simulated time from T0_NS, logged 1 ms later;
    the tension readings; the plant's test-force changes as parameter events (unless
    ``with_test_force`` is False); the plant's parameter snapshot as the recorder stores
    it; optionally an ERROR on /diagnostics at ``fault_at_s``.
    """
    import numpy as np
    import yaml
    bag = BagWriter(folder, chunk_interval_s=1e9)
    best = [default_qos('best_effort', depth=2)]
    gaps = bag.add_topic('/strip/gaps', 'sensor_msgs/msg/JointState', best)
    tension = bag.add_topic('/strip/tension', 'std_msgs/msg/Float64',
                            [default_qos('reliable', 'transient_local', depth=1)])
    events = bag.add_topic('/parameter_events', 'rcl_interfaces/msg/ParameterEvent',
                           [default_qos('reliable', depth=1000)])
    diag = bag.add_topic('/diagnostics', 'diagnostic_msgs/msg/DiagnosticArray',
                         [default_qos('reliable', depth=10)])
    snapshot = {'/strip_sim': {'ros__parameters': dict(plant_parameters)}}
    bag.add_attachment('parameters/strip_sim.yaml', yaml.safe_dump(snapshot).encode())
    pending = []
    for t, v in data.tension:
        pending.append((t, tension, float64(v)))
    if with_test_force:
        for c in data.changes[1:]:
            pending.append((c.time_s, events,
                            parameter_event('/strip_sim', 'test_force.n', c.force_n)))
    if fault_at_s is not None:
        pending.append((fault_at_s, diag, diagnostic_error(
            'strip_sim', 'contact: the strip touched the +z magnet of channel 3')))
    pending.sort(key=lambda p: p[0])
    names = [f'gap_{i + 1}' for i in range(5)]
    j = 0
    for k, (t, y) in enumerate(zip(data.time_s, data.displacement_m)):
        stamp = T0_NS + int(round(t * 1e9))
        while j < len(pending) and pending[j][0] <= t:
            bag.write(pending[j][1], stamp + 10**6, pending[j][2])
            j += 1
        bag.write(gaps, stamp + 10**6, joint_state(stamp, k, 0.015 - np.asarray(y),
                                                   names=names))
        if (k + 1) % 2000 == 0:
            bag.flush()
    bag.close()
