"""Parameter schema of the PPF controller node ``strip_ppf_controller`` (docs/controller.md).

The per-channel fields of :class:`strip_model.control.ChannelSettings` check their
values against these ranges (one range per quantity for the node and the core).
"""

from __future__ import annotations

from . import quantities as q
from .schema import Param, Rule, Schema, same_quantity

NYQUIST_FRACTION = 0.45
"""The PPF filter must stay below this fraction of the sample rate."""


def _filter_below_nyquist(values) -> str:
    limit = NYQUIST_FRACTION / values['sample_period_s']
    f = values['filter_frequency_hz']
    return '' if f < limit else (f'filter_frequency_hz {f:g} Hz must be below {limit:g} Hz '
                                 f'({NYQUIST_FRACTION} / sample_period_s)')


DEFAULT_TONE_PATH_GAIN_M_PER_N = 2.5e-4
DEFAULT_TONE_PATH_PHASE_RAD = -0.7
"""The constant secondary path of the tone rejector (force to washed-out displacement of
its own channel, PPF loops closed) below the first mode at 600-1500 kgf, used until the
scheduler sends its model's tables."""
DEFAULT_TONE_PATH_FREQS_HZ = (1.0, 100.0)

TONE_PATH_TABLES = ('tone.path_gain_m_per_n', 'tone.path_phase_rad')
"""Secondary-path tables: len(tone.path_freqs_hz) values per channel, channel 1 first."""


def _tone_tables(values) -> str:
    freqs = list(values['tone.path_freqs_hz'])
    if len(freqs) < 2 or any(b <= a for a, b in zip(freqs, freqs[1:])):
        return f'tone.path_freqs_hz must be two or more increasing frequencies, got {freqs}'
    want = q.N_CHANNELS * len(freqs)
    for name in TONE_PATH_TABLES:
        if len(values[name]) != want:
            return (f'{name} must have {q.N_CHANNELS} x len(tone.path_freqs_hz) = {want} '
                    f'values (channel 1 first), got {len(values[name])}')
    return ''


def _nominal_inside_valid(values) -> str:
    lo, nominal, hi = (values['gap_valid_min_m'], values['nominal_gap_m'],
                       values['gap_valid_max_m'])
    return '' if lo < nominal < hi else \
        (f'nominal_gap_m = {nominal:g} m must lie inside (gap_valid_min_m, gap_valid_max_m)'
         f' = ({lo:g}, {hi:g}) m')


CONTROLLER_SCHEMA = Schema('strip_ppf_controller', (
    same_quantity(q.CHANNEL_LIST, description='channels hosted by this node, 1-5 (actuator_n '
                  'reads gap_n)', read_only=True),
    Param('channel', 0, 'host only this channel (1-5); 0 = use the channels parameter',
          low=0, high=q.N_CHANNELS, read_only=True),
    Param('k_ppf', 2000.0, 'PPF gain K_PPF: force per metre of filtered displacement '
          '(eq. 51); the gain scheduler sets it', unit='N/m', low=0.0, high=50000.0),
    Param('filter_frequency_hz', 5.0, 'PPF filter frequency w_f / 2 pi (eqs. 23, 64-65; '
          '5 Hz in section 5.2)', unit='Hz', low=0.1, high=200.0),
    Param('filter_damping', 0.7, 'PPF filter damping ratio xi_f', low=0.01, high=0.99),
    Param('k_int', 10.0, 'integral flatness gain K_int (eqs. 51, 66)', unit='N/(m s)',
          low=0.0, high=10000.0),
    Param('flatness_reference_m', [0.0] * q.N_CHANNELS, 'flatness reference w_ref per '
          'channel (index n-1), displacement from the centre', unit='m', low=-0.010,
          high=0.010, length=q.N_CHANNELS, field='w_ref_m'),
    same_quantity(q.FORCE_LIMIT_N, description='actuator force limit; commands saturate at '
                  '+-limit (section 5.1: 180 N)'),
    same_quantity(q.NOMINAL_GAP_M, description='gap of a centred strip; w = nominal_gap - '
                  'gap'),
    Param('gap_valid_min_m', 0.0, 'smallest plausible gap reading; below it the sample is '
          'rejected', unit='m', low=0.0, high=0.1),
    Param('gap_valid_max_m', 0.030, 'largest plausible gap reading; above it the sample is '
          'rejected', unit='m', low=0.0, high=0.2),
    same_quantity(q.SAMPLE_PERIOD_S, description='nominal scan time T; 10 T without a good '
                  'sample restarts the PPF filter (the integrator is kept)', read_only=True),
    Param('max_sample_age_s', 0.02, 'a sample whose stamp differs from the clock by more '
          'than this is stale and rejected', unit='s', low=0.0005, high=1.0),
    Param('input_timeout_s', 0.1, 'no good sample for this long: output zero, states reset, '
          'ERROR on /diagnostics', unit='s', low=0.001, high=10.0),
    Param('gain_transfer_time_s', 0.02, 'decay time of the force offset left by a k_ppf '
          'change (bumpless transfer); 0 = plain switch', unit='s', low=0.0, high=1.0),
    Param('latch_faults', True, 'a channel that faulted after good data (input timeout in '
          'real time, or rejected readings past input_timeout_s) stays at output zero when '
          'its data is good again, until ~/reset_faults; false: it restarts by itself',
          read_only=True),
    Param('mode_transfer_time_s', 0.05, 'ramp of the PPF force (vibration control) and of '
          'the integrator force (flatness control) when an operator switches them off or '
          'on (bumpless); 0 = at the next sample', unit='s', low=0.0, high=0.1,
          read_only=True),
    q.STATUS_PERIOD_S,
    Param('tone.enabled', False, 'roll-tone rejection on every hosted channel (adaptive '
          'feedforward at the tone f = v / (pi D) of /strip/line_speed, own gap only); the '
          'gain scheduler turns it on with its tuning and the path tables of its model '
          '(tuning broadband, tone_rejection true) and off for the paper', field='enabled'),
    Param('tone.rate_per_s', 0.5, 'decay rate of the tone amplitude error', unit='1/s',
          low=0.0, high=100.0, low_open=True, field='rate_per_s'),
    Param('tone.washout_hz', 0.5, 'corner of the washout before the tone rejector (no gain '
          'at DC: the DC stability condition is not moved)', unit='Hz', low=0.0, high=10.0,
          low_open=True, field='washout_hz'),
    Param('tone.force_limit_n', 60.0, 'largest tone force amplitude per channel', unit='N',
          low=0.0, high=1000.0),
    Param('tone.path_freqs_hz', list(DEFAULT_TONE_PATH_FREQS_HZ), 'frequency grid of the '
          "tone rejector's secondary-path tables (the gain scheduler sends its model's with "
          'the tuning; the default is a constant path, interpolation holds the end values)',
          unit='Hz', low=0.0, high=1000.0, low_open=True, field='path_freqs_hz'),
    Param('tone.path_gain_m_per_n', [DEFAULT_TONE_PATH_GAIN_M_PER_N] * 2 * q.N_CHANNELS,
          'secondary-path gain |G_nn(f)| (force of channel n to its washed-out displacement, '
          'PPF loops closed) per channel on that grid, channel 1 first', unit='m/N',
          low=0.0, high=1.0, low_open=True, field='path_gain_m_per_n'),
    Param('tone.path_phase_rad', [DEFAULT_TONE_PATH_PHASE_RAD] * 2 * q.N_CHANNELS,
          'secondary-path phase arg G_nn(f) per channel on that grid, channel 1 first '
          '(unwrapped)', unit='rad', low=-100.0, high=100.0, field='path_phase_rad'),
    same_quantity(q.ROLL_DIAMETER_M),
    same_quantity(q.LINE_SPEED_MAX_M_S),
    Param('trend_block_samples', 100, 'samples per channel in each /strip/gap_trend block '
          '(100 at 1 kHz = 10 blocks per second of line time); 0 = no trend', low=0,
          high=10000, read_only=True),
), rules=(
    Rule(('channels',), 'channels: distinct channels 1-5', q.channel_list('channels')),
    Rule(('filter_frequency_hz', 'sample_period_s'),
         f'filter_frequency_hz < {NYQUIST_FRACTION} / sample_period_s', _filter_below_nyquist),
    Rule(('tone.path_freqs_hz',) + TONE_PATH_TABLES, 'tone.path_freqs_hz increasing; '
         'tone.path_gain_m_per_n and tone.path_phase_rad: 5 x len(tone.path_freqs_hz) values',
         _tone_tables),
    Rule(('gap_valid_min_m', 'gap_valid_max_m'), 'gap_valid_min_m < gap_valid_max_m',
         q.ordered('gap_valid_min_m', 'gap_valid_max_m')),
    Rule(('gap_valid_min_m', 'nominal_gap_m', 'gap_valid_max_m'),
         'gap_valid_min_m < nominal_gap_m < gap_valid_max_m', _nominal_inside_valid),
))
"""The controller node's parameters."""
