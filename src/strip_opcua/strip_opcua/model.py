"""The OPC UA interface as data: variables, units, ranges, sources; value conversion and
SetStripData validation.  No ROS and no asyncua here (tested on their own).

Every variable is a row of :data:`VARIABLES`: its browse path under the StripStabilizer
object, data type, UN/CEFACT unit code and EURange for analog values, and its source in
/strip/line_status (status name, key).  docs/opcua.md is generated from the same table's
content by hand and tested against it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from strip_model.control import LineSpeedInput
from strip_model.params import StripParameters

NAMESPACE_URI = 'http://strip-stabilizer.invalid/UA/StripStabilizer/'
APPLICATION_URI = 'urn:strip-stabilizer:opcua-server'
PRODUCT_URI = 'urn:strip-stabilizer'
CEFACT_NAMESPACE = 'http://www.opcfoundation.org/UA/units/un/cefact'
ROOT = 'StripStabilizer'
TREND_SAMPLES = 100

# UN/CEFACT Recommendation 20 common codes used here: (code, display name, description)
UNITS = {
    'MTR': ('m', 'metre'),
    'NEW': ('N', 'newton'),
    'MTS': ('m/s', 'metre per second'),
    'SEC': ('s', 'second'),
    '4P': ('N/m', 'newton per metre'),
    'P1': ('%', 'percent'),
    '2N': ('dB', 'decibel'),
    'C62': ('1', 'one'),
}


def unit_id(code: str) -> int:
    """UnitId of a UN/CEFACT code: its ASCII bytes packed into an Int32 (OPC UA Part 8)."""
    if not 1 <= len(code) <= 3 or not code.isascii():
        raise ValueError(f'UN/CEFACT common codes have 1-3 ASCII characters, got {code!r}')
    value = 0
    for ch in code:
        value = (value << 8) | ord(ch)
    return value


@dataclass(frozen=True)
class Var:
    """One variable: path under ROOT, type, unit, range, source in /strip/line_status."""

    path: tuple
    datatype: str                 # Double | Boolean | String | Int32 | UInt32 | DoubleArray
    source: tuple | None          # (status name, key) or None (set by the server itself)
    unit: str | None = None       # UN/CEFACT code for analog values
    eu_range: tuple | None = None
    description: str = ''

    @property
    def analog(self) -> bool:
        return self.unit is not None


def _channel_vars(n: int) -> list[Var]:
    ch = ('Channels', f'Channel{n}')
    src = f'channel {n}'
    return [
        Var(ch + ('GapMean',), 'Double', (src, 'gap_mean_m'), 'MTR', (0.0, 0.03),
            'mean gap to the +z magnet over the window'),
        Var(ch + ('Position',), 'Double', (src, 'position_m'), 'MTR', (-0.015, 0.015),
            'strip position: nominal gap - gap mean'),
        Var(ch + ('VibrationRms',), 'Double', (src, 'vibration_rms_m'), 'MTR', (0.0, 0.005),
            'RMS of the gap about its window mean'),
        Var(ch + ('VibrationPeak',), 'Double', (src, 'vibration_peak_m'), 'MTR',
            (0.0, 0.015), 'largest |gap - mean| in the window'),
        Var(ch + ('ForceUse',), 'Double', (src, 'force_use_pct'), 'P1', (0.0, 100.0),
            'largest |force| in the window in % of the force limit'),
        Var(ch + ('State',), 'String', (src, 'state'), description='controlling | saturated | '
            'waiting | off | faulted | no data'),
        Var(ch + ('ControlMode',), 'String', (src, 'control_mode'),
            description='vibration+flatness | vibration | flatness | off | unknown: the '
            "operator's mode of this channel (SetVibrationControl, SetFlatnessControl)"),
        Var(ch + ('Health',), 'Int32', (src, 'health'), description='NAMUR NE 107: 0 NORMAL, '
            '1 FAILURE, 2 CHECK_FUNCTION, 3 OFF_SPEC, 4 MAINTENANCE_REQUIRED'),
        Var(ch + ('HealthName',), 'String', (src, 'health_name')),
        Var(ch + ('Message',), 'String', (src, '_message'),
            description="the controller's status text (the reason of a fault)"),
        Var(ch + ('Trend', 'Gap'), 'DoubleArray', None, 'MTR', (0.0, 0.03),
            f'the last {TREND_SAMPLES} gap samples (NaN = missing or rejected)'),
        Var(ch + ('Trend', 'Force'), 'DoubleArray', None, 'NEW', (-180.0, 180.0),
            f'the forces sent with the last {TREND_SAMPLES} samples'),
        Var(ch + ('Trend', 'StartTime'), 'Double', None, 'SEC', (0.0, 1e9),
            'line time of the first sample of the block'),
        Var(ch + ('Trend', 'SamplePeriod'), 'Double', None, 'SEC', (0.0, 0.1),
            'constant time step between the samples (x axis)'),
    ]


ALARM_OBJECTS = ('Channel1', 'Channel2', 'Channel3', 'Channel4', 'Channel5', 'Plant',
                 'Scheduler', 'Recorder', 'LineStatus', 'Communication', 'Other')


def _alarm_vars(name: str) -> list[Var]:
    a = ('Alarms', name)
    return [Var(a + ('Active',), 'Boolean', None), Var(a + ('Acknowledged',), 'Boolean', None),
            Var(a + ('Severity',), 'UInt16', None,
                description='OPC UA severity 1-1000: 500 WARN, 700 STALE, 800 ERROR'),
            Var(a + ('Message',), 'String', None), Var(a + ('Time',), 'DateTime', None,
                                                        description='when it was raised')]


HEALTH_OBJECTS = ('Plant', 'Controllers', 'Scheduler', 'Recorder', 'LineStatus')


VARIABLES: list[Var] = [
    Var(('Line', 'State'), 'String', ('line', 'state'), description='starting | running | fault'),
    Var(('Line', 'ControlMode'), 'String', ('line', 'control_mode'),
        description='vibration+flatness | vibration | flatness | off | unknown'),
    Var(('Line', 'VibrationControl'), 'Boolean', ('line', 'vibration_control')),
    Var(('Line', 'FlatnessControl'), 'Boolean', ('line', 'flatness_control')),
    Var(('Line', 'LineTime'), 'Double', ('line', 'line_time_s'), 'SEC', (0.0, 1e9),
        'line (simulated) time of the newest sample'),
    Var(('Line', 'Tension'), 'Double', ('line', 'tension_n'), 'NEW', (3922.66, 14709.98),
        'strip tension'),
    Var(('Line', 'Width'), 'Double', ('line', 'width_m'), 'MTR', (0.0, 10.0), 'strip width'),
    Var(('Line', 'Thickness'), 'Double', ('line', 'thickness_m'), 'MTR', (0.0, 0.05),
        'strip thickness'),
    Var(('Line', 'LineSpeed'), 'Double', ('line', 'line_speed_m_s'), 'MTS', (0.0, 5.0),
        'line speed'),
    Var(('Line', 'Bow'), 'Double', ('line', 'bow_m'), 'MTR', (-0.01, 0.01),
        'crossbow: largest deviation of the positions from the chord of the edges'),
    Var(('Line', 'VibrationRms'), 'Double', ('line', 'vibration_rms_m'), 'MTR', (0.0, 0.005),
        'RMS over the channels of their vibration RMS'),
    Var(('Line', 'ReferenceRms'), 'Double', ('line', 'reference_rms_m'), 'MTR', (0.0, 0.005),
        'vibration RMS of the last control-off reference'),
    Var(('Line', 'OutcomeDb'), 'Double', ('line', 'outcome_db'), '2N', (-60.0, 20.0),
        '20 log10(vibration now / control-off reference); negative = less vibration'),
    Var(('Line', 'OutcomePercent'), 'Double', ('line', 'outcome_pct'), 'P1', (-100.0, 100.0),
        'vibration removed against the control-off reference'),
    Var(('Line', 'Health'), 'Int32', ('line', 'health'), description='NAMUR NE 107'),
    Var(('Line', 'HealthName'), 'String', ('line', 'health_name')),
    Var(('Line', 'Heartbeat'), 'UInt32', None,
        description='counts up at every refresh (10 Hz) while the server is serving'),
    Var(('Scheduler', 'KPpf'), 'Double', ('line', 'k_ppf_n_per_m'), '4P', (0.0, 50000.0),
        'PPF gain applied'),
    Var(('Scheduler', 'KCrit'), 'Double', ('line', 'k_crit_n_per_m'), '4P', (0.0, 50000.0),
        'stability limit the margin applies to (K_crit_true)'),
    Var(('Scheduler', 'Margin'), 'Double', ('line', 'margin'), 'C62', (0.0, 1.0),
        'K_PPF / K_crit_true target'),
    Var(('Alarms', 'ActiveCount'), 'UInt32', ('line', 'alarms_active')),
    Var(('Alarms', 'UnacknowledgedCount'), 'UInt32', ('line', 'alarms_unacknowledged')),
    Var(('Commands', 'LastCommand'), 'String', None, description='method, caller and time'),
    Var(('Commands', 'LastResult'), 'String', None,
        description='Good, or the Bad status code and the reason'),
] + [v for n in range(1, 6) for v in _channel_vars(n)] + \
    [v for name in ALARM_OBJECTS for v in _alarm_vars(name)] + \
    [v for name in HEALTH_OBJECTS for v in (
        Var(('Health', name, 'Health'), 'Int32', None, description='NAMUR NE 107'),
        Var(('Health', name, 'HealthName'), 'String', None),
        Var(('Health', name, 'Message'), 'String', None))]

METHODS = {
    'SetVibrationControl': ([('Enable', 'Boolean')], 'vibration (PPF) control on/off'),
    'SetFlatnessControl': ([('Enable', 'Boolean')], 'flatness (integral) control on/off'),
    'AcknowledgeAlarms': ([], 'acknowledge every unacknowledged alarm'),
    'ResetFaults': ([], 'reset latched faults (contact, guard, timed-out channels)'),
    'StartRecording': ([('Name', 'String')], 'start a named recording of the whole line (a '
                       'plain folder name; empty: named_<date_time>)'),
    'StopRecording': ([], 'stop the open named recording'),
    'SetStripData': ([('Width', 'Double'), ('Thickness', 'Double'), ('Tension', 'Double'),
                      ('LineSpeed', 'Double')],
                     'coil set-up data from the line PLC or Level 2 [m, m, N, m/s]'),
}

SEVERITY = {1: 500, 2: 800, 3: 700}  # diagnostic level -> OPC UA severity


def alarm_object(source: str) -> str:
    """The Alarms/<object> a /strip/line_status alarm source belongs to."""
    if ': channel ' in source:
        n = source.rsplit(' ', 1)[1]
        if n in '12345':
            return f'Channel{n}'
    for prefix, name in (('strip_sim', 'Plant'), ('gain_scheduler', 'Scheduler'),
                         ('strip_bag', 'Recorder'), ('strip_status', 'LineStatus')):
        if source.startswith(prefix):
            return name
    return 'Other'


def health_object(node: str) -> str | None:
    for prefix, name in (('strip_sim', 'Plant'), ('strip_ppf_controller', 'Controllers'),
                         ('gain_scheduler', 'Scheduler'), ('strip_bag', 'Recorder'),
                         ('strip_status', 'LineStatus')):
        if node.startswith(prefix):
            return name
    return None


def convert(datatype: str, text: str):
    """(value, known) of a /strip/line_status string for a variable of this type."""
    if datatype == 'String':
        return text, True
    if datatype == 'Boolean':
        if text in ('true', 'false'):
            return text == 'true', True
        return False, False
    try:
        number = float(text)
    except (TypeError, ValueError):
        return (0.0 if datatype == 'Double' else 0), False
    if not math.isfinite(number):
        return (math.nan if datatype == 'Double' else 0), False
    if datatype == 'Double':
        return number, True
    return int(round(number)), True


# --- SetStripData --------------------------------------------------------------------
LINE_SPEED_RANGE_M_S = (0.0, 5.0)  # control.LineSpeedInput's default range


def validate_strip_data(width_m, thickness_m, tension_n, line_speed_m_s,
                        tension_range_n: tuple, base: StripParameters | None = None
                        ) -> tuple[float, float, float, float]:
    """Validated (width, thickness, tension, line speed) or ValueError with the reason.

    The same rules as the ROS inputs: the coil geometry as the gain scheduler's
    /strip/coil (GainSchedule.coil_params: width in (0, 10] m, thickness in (0, 0.05] m,
    then StripParameters.validate: every actuator on the strip, a thin plate), the
    tension as its /strip/tension (finite, within [tension_min_n, tension_max_n]), the
    line speed as the plant's and controllers' /strip/line_speed (control.LineSpeedInput:
    finite, in [0, 5] m/s).
    """
    values = {}
    for name, value in (('width_m', width_m), ('thickness_m', thickness_m),
                        ('tension_n', tension_n), ('line_speed_m_s', line_speed_m_s)):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise TypeError(f'{name} must be a number, got {type(value).__name__} {value!r}')
        values[name] = float(value)
    w, h = values['width_m'], values['thickness_m']
    if not (math.isfinite(w) and 0.0 < w <= 10.0):
        raise ValueError(f'coil width_m [m] must be finite and in (0, 10], got {w!r}')
    if not (math.isfinite(h) and 0.0 < h <= 0.05):
        raise ValueError(f'coil thickness_m [m] must be finite and in (0, 0.05], got {h!r}')
    (base or StripParameters()).with_(width_m=w, thickness_m=h)  # raises with the reason
    t = values['tension_n']
    lo, hi = tension_range_n
    if not math.isfinite(t) or not lo <= t <= hi:
        raise ValueError(f'tension {t!r} N rejected: outside the configured range '
                         f'[{lo:.1f}, {hi:.1f}] N')
    v = values['line_speed_m_s']
    LineSpeedInput(min_m_s=LINE_SPEED_RANGE_M_S[0], max_m_s=LINE_SPEED_RANGE_M_S[1]).update(v)
    return w, h, t, v
