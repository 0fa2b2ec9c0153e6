"""Names of the statuses and keys of the graph's status messages (plain Python, no rclpy).

Readers (strip-bag analyze, the HMI bridges, the launcher's monitor, tests) and the nodes
that publish them use these constants instead of string literals, so a renamed key fails
loudly in one place.  Values are text in SI units unless the key says otherwise;
docs/plant.md, docs/controller.md, docs/scheduler.md and docs/status.md describe each key.

* the node statuses: :class:`Plant` (``/strip/plant_status`` and ``/diagnostics``),
  :class:`Controller` (one status per channel on ``/diagnostics``), :class:`Scheduler`
  (``/strip/schedule`` and ``/diagnostics``);
* the line status (``/strip/line_status``): the module-level names below.
"""

from __future__ import annotations

# --- /strip/line_status (diagnostic_msgs/DiagnosticArray, 10 Hz, latched) -------------
# status names: LINE, channel_status_name(n) for each channel, node_status_name(node)
# for each node reporting on /diagnostics, alarm_status_name(source) for each alarm.
LINE = 'line'
CHANNEL_PREFIX = 'channel '
NODE_PREFIX = 'node: '
ALARM_PREFIX = 'alarm: '


def channel_status_name(channel: int) -> str:
    return f'{CHANNEL_PREFIX}{channel}'


def node_status_name(node: str) -> str:
    return f'{NODE_PREFIX}{node}'


def alarm_status_name(source: str) -> str:
    return f'{ALARM_PREFIX}{source}'


# keys of the LINE status
LINE_TIME_S = 'line_time_s'                 # line (simulated) time of the newest sample [s]
LINE_STATE = 'state'                        # starting | running | fault
CONTROL_MODE = 'control_mode'               # vibration+flatness | vibration | flatness | off
VIBRATION_CONTROL = 'vibration_control'     # true | false | unknown
FLATNESS_CONTROL = 'flatness_control'       # true | false | unknown
TENSION_N = 'tension_n'
WIDTH_M = 'width_m'
THICKNESS_M = 'thickness_m'
LINE_SPEED_M_S = 'line_speed_m_s'
K_PPF_N_PER_M = 'k_ppf_n_per_m'
K_CRIT_N_PER_M = 'k_crit_n_per_m'           # the limit the margin applies to (K_crit_true)
MARGIN = 'margin'
BOW_M = 'bow_m'                             # largest deviation from the straight line [m]
BOW_DEVIATION_M = 'bow_deviation_m'         # JSON list, one per channel [m]
VIBRATION_RMS_M = 'vibration_rms_m'         # RMS over the channels of their RMS [m]
REFERENCE_RMS_M = 'reference_rms_m'         # last control-off reference [m]
REFERENCE_AT_S = 'reference_at_s'           # line time the reference was taken [s]
OUTCOME_DB = 'outcome_db'                   # 20 log10(now / reference), < 0 is better
OUTCOME_PCT = 'outcome_pct'                 # vibration removed [%]
ALARMS_ACTIVE = 'alarms_active'
ALARMS_UNACKNOWLEDGED = 'alarms_unacknowledged'
TOPLEVEL_LEVEL = 'toplevel_level'           # 0 OK, 1 WARN, 2 ERROR, 3 STALE
HEALTH = 'health'                           # NAMUR NE 107 value 0-4 (also per channel/node)
HEALTH_NAME = 'health_name'                 # NORMAL | FAILURE | CHECK_FUNCTION | ...
SOURCE_AGE_S = 'source_age_s'               # JSON {source: seconds since last update}

# keys of each channel status
GAP_MEAN_M = 'gap_mean_m'
POSITION_M = 'position_m'                   # nominal gap - gap mean [m]
VIBRATION_PEAK_M = 'vibration_peak_m'
FORCE_USE_PCT = 'force_use_pct'             # peak |force| in the window / limit [%]
CHANNEL_STATE = 'state'                     # controlling | saturated | faulted | waiting |
#                                             off | no data
STALE = 'stale'                             # true: no trend block within stale_after_s
SAMPLES = 'samples'
# (VIBRATION_RMS_M, CONTROL_MODE: the channel's own, HEALTH, HEALTH_NAME as above)

# keys of each alarm status (level = severity: 1 WARN, 2 ERROR, 3 STALE)
ALARM_SOURCE = 'source'
ALARM_ACTIVE = 'active'
ALARM_ACKNOWLEDGED = 'acknowledged'
ALARM_STATE = 'alarm_state'
ALARM_RAISED_S = 'raised_s'                 # line time it was raised [s]
ALARM_CHANGED_S = 'changed_s'


# --- node statuses ---------------------------------------------------------------------

class Plant:
    """Keys of the plant status (``/strip/plant_status`` and ``/diagnostics``)."""

    NAME = 'strip_sim: plant'
    HARDWARE_ID = 'strip_sim'
    MODE = 'mode'
    SIM_TIME_S = 'sim_time_s'
    REALTIME_FACTOR = 'realtime_factor'
    TENSION_N = 'tension_n'
    TENSION_KGF = 'tension_kgf'
    TENSION_READING_N = 'tension_reading_n'  # what the plant's tension meter reports
    ACTUATOR_MODEL = 'actuator_model'
    NEGATIVE_STIFFNESS_N_PER_M = 'negative_stiffness_n_per_m'
    K_CRIT_IDEAL_N_PER_M = 'k_crit_ideal_n_per_m'
    K_CRIT_TRUE_N_PER_M = 'k_crit_true_n_per_m'
    VIBRATION_RMS_M = 'vibration_rms_m'
    VIBRATION_RMS_PER_CHANNEL_M = 'vibration_rms_per_channel_m'
    MEAN_DISPLACEMENT_PER_CHANNEL_M = 'mean_displacement_per_channel_m'
    CONTACT = 'contact'
    TIMED_OUT_CHANNELS = 'timed_out_channels'
    DEAD_CHANNELS = 'dead_channels'
    REJECTED_COMMANDS = 'rejected_commands'
    REJECTED_TENSIONS = 'rejected_tensions'
    TENSION_CLAMPED = 'tension_clamped'
    ECCENTRICITY = 'eccentricity'
    AIR_KNIFE = 'air_knife'
    CROSSBOW = 'crossbow'
    SAMPLES_IN_PERIOD = 'samples_in_period'
    LOOPS_CLOSED_PCT = 'loops_closed_pct'
    LATENCY_P50_US = 'latency_p50_us'
    LATENCY_P99_US = 'latency_p99_us'
    LATENCY_MAX_US = 'latency_max_us'
    OVERRUNS = 'overruns'


class Controller:
    """Keys of a controller channel's status on ``/diagnostics`` (one per channel).

    Status name ``<node name>: channel <n>`` (:func:`controller_status_name`),
    hardware id ``actuator_<n>``.
    """

    HARDWARE_ID_PREFIX = 'actuator_'
    K_PPF = 'k_ppf'
    FILTER_FREQUENCY_HZ = 'filter_frequency_hz'
    FILTER_DAMPING = 'filter_damping'
    K_INT = 'k_int'
    W_REF_M = 'w_ref_m'
    FORCE_N = 'force_n'
    INTEGRATOR_N = 'integrator_n'
    DISPLACEMENT_M = 'displacement_m'
    SECONDS_SINCE_GOOD_SAMPLE = 'seconds_since_good_sample'
    FILTER_RESTARTS = 'filter_restarts'
    TONE_FREQUENCY_HZ = 'tone_frequency_hz'     # roll tone followed [Hz], 0: no line speed
    TONE_AMPLITUDE_N = 'tone_amplitude_n'       # amplitude of the tone force |Theta| [N]
    SAMPLES = 'samples'
    BAD_SAMPLES = 'bad_samples'
    STALE_SAMPLES = 'stale_samples'
    TIME_RESETS = 'time_resets'
    SATURATED_SAMPLES = 'saturated_samples'
    DEADLINE_MISSED = 'deadline_missed'
    VIBRATION_CONTROL = 'vibration_control'  # true | false: the operator's mode
    FLATNESS_CONTROL = 'flatness_control'    # true | false
    FAULT_LATCHED = 'fault_latched'          # true: output zero until ~/reset_faults
    COUNTS = (SAMPLES, BAD_SAMPLES, STALE_SAMPLES, TIME_RESETS, SATURATED_SAMPLES,
              DEADLINE_MISSED)
    """The counters of a channel (each a non-negative integer)."""


class Scheduler:
    """Keys of the gain schedule (``/strip/schedule`` and the scheduler's ``/diagnostics``).

    Status name = the scheduler's node name (``gain_scheduler``).
    """

    HARDWARE_ID = 'gain_schedule'
    TENSION_N = 'tension_n'
    TENSION_USED_N = 'tension_used_n'
    K_CRIT = 'k_crit'
    K_CRIT_TRUE = 'k_crit_true'
    K_NEG = 'k_neg'
    MARGIN = 'margin'
    K_TARGET = 'k_target'
    K_APPLIED = 'k_applied'
    CAP = 'cap'
    COMPUTE_S = 'compute_s'
    WIDTH_M = 'width_m'
    THICKNESS_M = 'thickness_m'
    GUARD_TRIPPED = 'guard_tripped'
    GUARD_REASON = 'guard_reason'
    GUARD_TRIP_TIME_S = 'guard_trip_time_s'  # stamp of the sample that tripped, or 'none'
    EVENT = 'event'
    REJECTED_TENSIONS = 'rejected_tensions'
    MODEL_CALIBRATION = 'model_calibration'  # calibration file in use, or 'none'
    GUARD_SAMPLES = 'guard_samples'
    CONTROLLERS_ACKED = 'controllers_acked'
    G_M_PER_N = 'g_m_per_n'
    TUNING = 'tuning'                           # broadband | paper
    FILTER_FREQUENCY_HZ = 'filter_frequency_hz'  # the tuning's filter, or 'controllers'
    FILTER_DAMPING = 'filter_damping'           # (their own filter: paper, or not yet)
    PREDICTED_BROADBAND_DB = 'predicted_broadband_db'  # 0-50 Hz vs control off, or 'none'
    # the tension cross-check (strip_model.tension_check.TensionSupervisor.status)
    TENSION_CHECK = 'tension_check'  # agree | disagree | pending | unseen | off
    TENSION_CHECK_MESSAGE = 'tension_check_message'
    RESONANCE_HZ = 'resonance_hz'  # first resonance measured in the gaps
    RESONANCE_PREDICTED_HZ = 'resonance_predicted_hz'  # the model's, at the reading
    RESONANCE_TOLERANCE_HZ = 'resonance_tolerance_hz'
    TENSION_SHOWN_N = 'tension_shown_n'  # the tension whose resonance the strip shows
    TENSION_CEILING_N = 'tension_ceiling_n'  # highest tension the gain may follow, or none
    TENSION_CHECK_TIME_S = 'tension_check_time_s'
    TENSION_CHECK_DATA_SINCE_S = 'tension_check_data_since_s'
    TENSION_CHECK_K_PPF = 'tension_check_k_ppf'
    TENSION_CHECK_COMPUTE_S = 'tension_check_compute_s'


class Command:
    """Keys of an operator command record (``/strip/operator_commands``).

    Status name ``<node name>: command``, hardware id = the node's full name; level OK
    when the command was done, WARN when it was refused (message = the reason).
    """

    NAME_SUFFIX = ': command'
    COMMAND = 'command'        # e.g. set_vibration_control(false)
    SERVICE = 'service'        # the service's full name
    SUCCESS = 'success'        # true | false
    CHANGED = 'changed'        # true: the command changed something
    LINE_TIME_S = 'line_time_s'


class Recorder:
    """The recorder's status on ``/diagnostics`` (strip-bag record, docs/bag.md).

    Besides its counters it gives, per recorded topic, the number of publishers its
    subscription has matched (key ``PUBLISHERS_PREFIX + topic``) and whether a message
    came in on it (``HEARD_PREFIX + topic``: true/false), published again at once when
    one changes: a lockstep plant holds its first step until the recorder receives every
    stream of the loop (docs/plant.md, lockstep.wait_for_recording_s).
    """

    NAME = 'strip_bag: recorder'
    HARDWARE_ID = 'strip_bag'
    TOPICS = 'topics'
    RECEIVED = 'received'
    WRITTEN = 'written'
    DROPPED = 'dropped'
    NAMED_RECORDING = 'named_recording'  # the open named recording's folder, or 'none'
    PUBLISHERS_PREFIX = 'publishers '
    HEARD_PREFIX = 'heard '


def recorder_streams(values: dict) -> dict[str, tuple[int, bool]]:
    """Topic -> (publishers matched, a message heard) from the recorder's key values."""
    n = len(Recorder.PUBLISHERS_PREFIX)
    return {key[n:]: (int(value), values.get(Recorder.HEARD_PREFIX + key[n:]) == 'true')
            for key, value in values.items()
            if key.startswith(Recorder.PUBLISHERS_PREFIX) and value.isdigit()}


def command_status_name(node_name: str) -> str:
    return f'{node_name}{Command.NAME_SUFFIX}'


def keys_of(group) -> tuple[str, ...]:
    """Every key constant of a group (Plant, Controller, Scheduler), in declaration order."""
    return tuple(v for k, v in vars(group).items()
                 if k.isupper() and isinstance(v, str) and k not in
                 ('NAME', 'HARDWARE_ID', 'HARDWARE_ID_PREFIX'))


def controller_status_name(node_name: str, channel: int) -> str:
    """The status name of one controller channel, e.g. 'strip_ppf_controller: channel 3'."""
    return f'{node_name}: channel {channel}'


def is_controller_status(name: str) -> bool:
    return ': channel ' in name


def is_scheduler_status(hardware_id: str) -> bool:
    return hardware_id == Scheduler.HARDWARE_ID
