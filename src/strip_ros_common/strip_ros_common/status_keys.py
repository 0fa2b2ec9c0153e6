"""Names of the statuses and keys of the graph's status messages (plain Python, no rclpy).

Readers (strip-bag analyze, the HMI bridges, tests) use these constants instead of
string literals, so a renamed key fails loudly in one place.
"""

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
# (VIBRATION_RMS_M, HEALTH, HEALTH_NAME as above)

# keys of each alarm status (level = severity: 1 WARN, 2 ERROR, 3 STALE)
ALARM_SOURCE = 'source'
ALARM_ACTIVE = 'active'
ALARM_ACKNOWLEDGED = 'acknowledged'
ALARM_STATE = 'alarm_state'
ALARM_RAISED_S = 'raised_s'                 # line time it was raised [s]
ALARM_CHANGED_S = 'changed_s'

