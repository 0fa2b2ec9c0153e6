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
                      freq_hz=15.0):
    """Two phases: open loop (force commands 0) then control (non-zero commands).

    Truth displacement is a sinusoid of open_amp_m then ctrl_amp_m per channel, at freq_hz;
    stamps are the sample times, log times 1 ms later.  Returns the switch time [s].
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
    n = int(2 * phase_s * rate_hz)
    for k in range(n):
        t = k / rate_hz
        stamp = T0_NS + int(round(t * 1e9))
        amp = open_amp_m if t < phase_s else ctrl_amp_m
        z = amp * np.sin(2 * np.pi * freq_hz * t + np.arange(5))
        bag.write(truth, stamp + 10**6, joint_state(stamp, k, z, names=gap_names))
        u = np.zeros(5) if t < phase_s else -2000.0 * z + 0.5
        bag.write(force, stamp + 2 * 10**6, joint_state(stamp, k, efforts=u, names=act_names))
        if (k + 1) % 100 == 0:
            bag.flush()
    bag.close()
    return phase_s
