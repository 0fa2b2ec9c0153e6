"""Parameter schema of the plant simulator node ``strip_sim`` (docs/plant.md).

Read-only parameters build :class:`strip_model.simulation.PlantConfig`; the dynamic ones
are the fields of :class:`strip_model.simulation.RuntimeSettings` ('.' -> '_'), whose
checks use these ranges.
"""

from __future__ import annotations

import math

import numpy as np

from . import quantities as q
from .disturbance import CROSSBOW_SHAPES
from .params import FIXED_LAYOUT_MIN_WIDTH_M, kgf_to_n
from .schema import Param, Rule, Schema, same_quantity

MODES = ('realtime', 'lockstep')
DEFAULT_ENTRY_X = [round(float(x), 6) for x in np.linspace(0.0, 1.2, 13)]
"""Eccentricity entry points across the 1.2 m strip [m]; scaled to the strip's width."""
SPAN_LENGTH_M = 2.0
"""Free span between the rollers [m] (Table 1)."""
TEST_FORCE_LIMIT_N = 20.0
"""Largest test force per actuator [N]: commissioning excites, it never holds the strip."""
TENSION_HIGH_N = q.TENSION_N.high


def _tension(name: str, default: float, text: str) -> Param:
    return same_quantity(q.TENSION_N, name=name, default=default, description=text,
                         read_only=True)


def _entry_points_on_strip(values) -> str:
    entry = list(values['eccentricity.entry_x_m'])
    if entry == DEFAULT_ENTRY_X:
        return ''  # the default is scaled to the strip's width
    width = values['strip.width_m']
    off = [x for x in entry if not 0.0 <= x <= width]
    return f'eccentricity.entry_x_m {off} m lie off the {width:g} m strip' if off else ''


def _covers_the_magnets(values) -> str:
    width = values['strip.width_m']
    if width >= FIXED_LAYOUT_MIN_WIDTH_M:
        return ''
    return (f'strip.width_m = {width:g} m leaves the outer magnets (fixed at +-0.5 m) '
            f'uncovered: at least {FIXED_LAYOUT_MIN_WIDTH_M:g} m')


def _contact_inside_gap(values) -> str:
    if values['contact_gap_m'] < values['nominal_gap_m']:
        return ''
    return (f"contact_gap_m = {values['contact_gap_m']!r} m must be below nominal_gap_m = "
            f"{values['nominal_gap_m']!r} m")


def _initial_in_range(values) -> str:
    lo, hi, t0 = (values['tension_min_n'], values['tension_max_n'],
                  values['initial_tension_n'])
    return '' if lo <= t0 <= hi else \
        f'initial_tension_n = {t0:g} N must lie in [tension_min_n, tension_max_n] = ' \
        f'[{lo:g}, {hi:g}] N'


PACING_PARAMETERS = ('lockstep.max_speed',)
"""Dynamic parameters of the node's loop (strip_sim.pacing), not plant settings."""

PLANT_SCHEMA = Schema('strip_sim', (
    Param('mode', 'realtime', "clock: 'realtime' (wall-clock pace) or 'lockstep' (step when "
          'every live controller has answered; publishes /clock)', choices=MODES,
          read_only=True),
    same_quantity(q.SAMPLE_PERIOD_S, description='sample period of the published gaps',
                  read_only=True),
    Param('substeps', 2, 'exact ZOH integration steps per sample', low=1, high=20,
          read_only=True),
    Param('computation_delay_samples', 1, 'computation delay of the controllers: the force '
          'answering sample k acts from t_k+n (1: as a DSP that reads at t_k and writes at '
          't_k+1; 0: at once, over [t_k, t_k+1])', low=0, high=1, read_only=True),
    same_quantity(q.ACTUATOR_MODEL, read_only=True),
    same_quantity(q.BIAS_CURRENT_A, read_only=True),
    same_quantity(q.FORCE_LIMIT_N, description='force limit per actuator (section 5.1)',
                  read_only=True),
    same_quantity(q.NOMINAL_GAP_M, description='gap of a centred strip to each magnet '
                  '(D/2, D = 30 mm)', read_only=True),
    Param('contact_gap_m', 5e-4, 'gap at which the strip counts as touching a magnet',
          unit='m', low=1e-5, high=5e-3, read_only=True),
    same_quantity(q.STRIP_THICKNESS_M, name='strip.thickness_m', read_only=True),
    same_quantity(q.STRIP_WIDTH_M, name='strip.width_m', read_only=True,
                  description='strip width (Table 1); the magnets stay at +-0.5 m'),
    _tension('tension_min_n', kgf_to_n(400.0), 'lowest modelled tension (reduced basis '
             'range)'),
    _tension('tension_max_n', kgf_to_n(1500.0), 'highest modelled tension'),
    _tension('initial_tension_n', kgf_to_n(600.0), 'true tension before the first '
             '/strip/tension_true'),
    Param('tension_reading.publish', True, "publish the tension meter's reading on "
          '/strip/tension (false when another source, e.g. the OPC UA server, is the '
          "line's tension)", read_only=True),
    Param('tension_reading.period_s', 1.0, 'the tension meter publishes on a change and '
          'every period (simulated time); 0 = on change only, as a PLC', unit='s', low=0.0,
          high=600.0, read_only=True),
    same_quantity(q.ROLL_DIAMETER_M, read_only=True,
                  description='diameter of the eccentric roll: /strip/line_speed v sets the '
                  'eccentricity frequency f = v / (pi D) (0.127 m: 2 m/s gives 5 Hz); '
                  'before the first speed eccentricity.frequency_hz holds'),
    same_quantity(q.LINE_SPEED_MAX_M_S, read_only=True),
    Param('krylov_q', 16, 'Krylov vectors per input and expansion tension (eq. 14)', low=4,
          high=40, read_only=True),
    Param('expansion_tensions', 3, 'expansion tensions of the reduced basis across the range',
          low=1, high=8, read_only=True),
    Param('eccentricity.entry_x_m', DEFAULT_ENTRY_X, 'eccentricity entry points across the '
          'width, from the edge x = 0; the force is shared equally (the default spans the '
          'strip whatever its width)', unit='m', low=0.0, high=q.STRIP_WIDTH_M.high,
          read_only=True),
    Param('eccentricity.entry_y_m', 0.2, 'height of the eccentricity entry points above the '
          'lower roller', unit='m', low=0.01, high=SPAN_LENGTH_M - 0.01, read_only=True),
    Param('air_knife.band_y_m', [0.05, 0.15], 'band [y_low, y_high] of the air-knife '
          'pressure above the lower roller', unit='m', low=0.0, high=SPAN_LENGTH_M,
          length=2, read_only=True),
    Param('crossbow.shape', 'parabolic', "stress-free crossbow shape: 'parabolic' (C) or "
          "'w_shape'", choices=CROSSBOW_SHAPES, read_only=True),
    _tension('crossbow.reference_tension_n', kgf_to_n(600.0), 'tension at which '
             'crossbow.depth_m is the bow seen at the sensor row'),
    Param('seed', 0, 'seed of the sensor noise and air-knife generators', low=0,
          high=2 ** 31 - 1, read_only=True),
    same_quantity(q.CHANNEL_LIST, name='lockstep.channels',
                  description='channels whose answers lockstep waits for', read_only=True),
    Param('lockstep.channel_timeout_s', 1.0, 'wall time after which an unanswering channel '
          'is dead in lockstep', unit='s', low=0.01, high=60.0, read_only=True),
    Param('lockstep.startup_timeout_s', 20.0, 'wall time the first sample waits for the '
          'controllers to start', unit='s', low=0.0, high=600.0, read_only=True),
    Param('lockstep.wait_for_recording_s', 0.0, 'lockstep: once every channel has answered '
          'the first sample, wait up to this long (wall) for the recorder to match every '
          'publisher of the loop before stepping, so the recording starts complete; 0: '
          'do not wait (strip-line run sets it when it records)', unit='s', low=0.0,
          high=600.0, read_only=True),
    Param('lockstep.max_speed', 0.0, 'lockstep: simulated time runs at most this many '
          'times faster than wall time (1: never ahead of a real line, so wall-clock '
          'nodes such as the gain scheduler and an HMI see real-time latencies); 0: as '
          'fast as the controllers answer', low=0.0, high=1000.0),
    Param('lockstep.resend_period_s', 0.02, 'a sample not yet answered is re-sent after this',
          unit='s', low=0.001, high=10.0, read_only=True),
    Param('publish.truth_every', 1, 'publish displacement_true and force_applied every n '
          'samples', low=1, high=1000, read_only=True),
    Param('publish.clock_every', 5, 'publish /clock every n samples (controllers reject '
          'samples more than 20 ms from their clock)', low=1, high=1000, read_only=True),
    Param('realtime.min_loops_closed_pct', 99.0, 'real time: below this share of loops '
          'closed within one sample in a status period the plant warns that its results '
          'depart from lockstep', unit='%', low=0.0, high=100.0, read_only=True),
    same_quantity(q.STATUS_PERIOD_S, name='status_period_s', description='period of '
                  '/strip/plant_status and /diagnostics (wall)'),
    Param('mismatch.negative_stiffness_n_per_m', [0.0] * q.N_CHANNELS, 'plant mismatch: '
          'extra negative stiffness per actuator that the models do not know (commissioning '
          'drills)', unit='N/m', low=-5000.0, high=5000.0, length=q.N_CHANNELS,
          read_only=True),
    Param('mismatch.thickness_scale', 1.0, 'plant mismatch: true thickness / ordered '
          'thickness', low=0.5, high=2.0, read_only=True),
    # run time: the fields of simulation.RuntimeSettings
    Param('eccentricity.enabled', True, 'roller eccentricity sinusoid on/off (eq. 63)'),
    Param('eccentricity.amplitude_n', 1.0, 'eccentricity force amplitude (eq. 63: 1 N)',
          unit='N', low=0.0, high=200.0),
    Param('eccentricity.frequency_hz', 5.0, 'eccentricity frequency f_d (eq. 63: 5 Hz)',
          unit='Hz', low=0.01, high=200.0),
    Param('eccentricity.phase_rad', 0.0, 'eccentricity phase', unit='rad',
          low=-2 * math.pi, high=2 * math.pi),
    Param('air_knife.enabled', False, 'band-limited random air-knife force on/off'),
    Param('air_knife.rms_n', 0.5, 'air-knife force RMS', unit='N', low=0.0, high=100.0),
    Param('air_knife.band_hz', [1.0, 30.0], 'air-knife pass band [f_low, f_high]',
          unit='Hz', low=0.0, high=200.0, low_open=True, length=2),
    Param('actuator_noise.enabled', False, 'broadband random force at the actuators on/off: '
          'the same force at all five (the disturbance the broadband tuning minimises, '
          'docs/tuning.md)'),
    Param('actuator_noise.rms_n', 0.1, 'actuator noise force RMS (each actuator)', unit='N',
          low=0.0, high=100.0),
    Param('actuator_noise.band_hz', [0.2, 50.0], 'actuator noise pass band [f_low, f_high] '
          '(Butterworth band-pass)', unit='Hz', low=0.0, high=200.0, low_open=True, length=2),
    Param('crossbow.enabled', False, 'static crossbow on/off (appears as a step of the '
          'static load)'),
    Param('crossbow.depth_m', 1e-3, 'crossbow depth at the sensor row: centre minus outer '
          'sensors, + towards the +z magnet', unit='m', low=-0.01, high=0.01),
    Param('sensor.noise_m', 2e-6, 'gap sensor noise standard deviation', unit='m', low=0.0,
          high=1e-3),
    Param('sensor.offset_m', [0.0] * q.N_CHANNELS, 'gap sensor offset per channel', unit='m',
          low=-0.01, high=0.01, length=q.N_CHANNELS),
    Param('sensor.fault_channel', 0, 'fault drill: this channel (1-5) reads NaN, as a lost '
          'laser reading; 0 = none', low=0, high=q.N_CHANNELS),
    Param('command_timeout_s', 0.05, 'a force command older than this counts as zero '
          "(simulated time; the control streams' DDS deadline)", unit='s', low=1e-4,
          high=10.0),
    Param('tension_reading.scale', 1.0, 'tension meter: reading = scale x true tension + '
          'offset', low=0.1, high=10.0),
    Param('tension_reading.offset_n', 0.0, 'tension meter offset', unit='N', low=-1e5,
          high=1e5),
    Param('tension_reading.override_n', 0.0, 'tension meter stuck at this reading when > 0 '
          '(a faulty meter); 0 = off', unit='N', low=0.0, high=TENSION_HIGH_N),
    Param('test_force.n', [0.0] * q.N_CHANNELS, 'commissioning test force per actuator, '
          'added to the command along a raised cosine', unit='N', low=-TEST_FORCE_LIMIT_N,
          high=TEST_FORCE_LIMIT_N, length=q.N_CHANNELS),
    Param('test_force.ramp_s', 0.3, 'duration of the raised-cosine move to a new test force',
          unit='s', low=0.0, high=10.0),
), rules=(
    Rule(('tension_min_n', 'tension_max_n'), 'tension_min_n < tension_max_n',
         q.ordered('tension_min_n', 'tension_max_n')),
    Rule(('tension_min_n', 'tension_max_n', 'initial_tension_n'),
         'initial_tension_n within [tension_min_n, tension_max_n]', _initial_in_range),
    Rule(('strip.width_m',), f'strip.width_m >= {FIXED_LAYOUT_MIN_WIDTH_M:g} m (fixed '
         'magnets)', _covers_the_magnets),
    Rule(('contact_gap_m', 'nominal_gap_m'), 'contact_gap_m < nominal_gap_m',
         _contact_inside_gap),
    Rule(('lockstep.channels',), 'lockstep.channels: distinct channels 1-5',
         q.channel_list('lockstep.channels')),
    Rule(('air_knife.band_y_m',), 'air_knife.band_y_m low < high',
         q.pair_ordered('air_knife.band_y_m')),
    Rule(('air_knife.band_hz',), 'air_knife.band_hz low < high',
         q.pair_ordered('air_knife.band_hz')),
    Rule(('eccentricity.entry_x_m', 'strip.width_m'),
         'eccentricity.entry_x_m on the strip (within strip.width_m)',
         _entry_points_on_strip),
))
"""The plant node's parameters."""
