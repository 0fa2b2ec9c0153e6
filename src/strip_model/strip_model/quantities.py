"""Quantities several nodes share, declared once (one range per quantity).

Each is a :class:`strip_model.schema.Param`; a node schema takes it under its own name
with :func:`strip_model.schema.same_quantity`, so the plant, the controllers and the
scheduler cannot disagree about the range of a force limit, a gap or a tension.
"""

from __future__ import annotations

import math

from .actuator import (ACTUATOR_MODELS, PILOT_BIAS_CURRENT_A, PILOT_MAX_CURRENT_A,
                       PILOT_MAX_FORCE_N, PILOT_NOMINAL_GAP_M)
from .params import (LINE_THICKNESS_RANGE_M, LINE_WIDTH_RANGE_M, TENSION_RANGE_N,
                     kgf_to_n)
from .schema import Param

N_CHANNELS = 5
"""Actuator/sensor pairs of the line (section 5.1)."""

TENSION_N = Param('tension_n', kgf_to_n(600.0), 'line tension', unit='N',
                  low=TENSION_RANGE_N[0], high=TENSION_RANGE_N[1])
STRIP_WIDTH_M = Param('width_m', 1.2, 'strip width (Table 1)', unit='m',
                      low=LINE_WIDTH_RANGE_M[0], high=LINE_WIDTH_RANGE_M[1])
STRIP_THICKNESS_M = Param('thickness_m', 0.8e-3, 'strip thickness (Table 1)', unit='m',
                          low=LINE_THICKNESS_RANGE_M[0], high=LINE_THICKNESS_RANGE_M[1])
FORCE_LIMIT_N = Param('force_limit_n', PILOT_MAX_FORCE_N,
                      'actuator force limit; forces saturate at +-limit (section 5.1: 180 N)',
                      unit='N', low=0.0, high=1000.0, low_open=True)
NOMINAL_GAP_M = Param('nominal_gap_m', PILOT_NOMINAL_GAP_M,
                      'gap of a centred strip to each magnet (D/2, D = 30 mm); '
                      'w = nominal_gap - gap', unit='m', low=0.002, high=0.05)
BIAS_CURRENT_A = Param('bias_current_a', PILOT_BIAS_CURRENT_A,
                       'electromagnet bias current (section 5.1)', unit='A', low=0.0,
                       high=PILOT_MAX_CURRENT_A)
ACTUATOR_MODEL = Param('actuator_model', 'ideal',
                       "actuator: 'ideal' force source (paper) or 'electromagnet' (biased "
                       'pair of section 5.1, adds a negative stiffness)',
                       choices=ACTUATOR_MODELS)
SAMPLE_PERIOD_S = Param('sample_period_s', 1e-3, 'sample period (scan time T)', unit='s',
                        low=1e-4, high=1e-2)
STATUS_PERIOD_S = Param('diagnostics_period_s', 1.0, 'period of /diagnostics', unit='s',
                        low=0.05, high=60.0, read_only=True)
ROLL_DIAMETER_M = Param('roll_diameter_m', 0.4 / math.pi,
                        'diameter of the roll whose eccentricity is the roll tone: f = v / '
                        '(pi D) for line speed v (0.127 m: 2 m/s gives 5 Hz)', unit='m',
                        low=0.0, high=5.0, low_open=True)
LINE_SPEED_MAX_M_S = Param('line_speed_max_m_s', 5.0, 'largest valid /strip/line_speed '
                           'reading; a reading outside [0, max] is rejected and the last '
                           'valid one kept', unit='m/s', low=0.0, high=20.0, low_open=True)
CHANNEL_LIST = Param('channels', list(range(1, N_CHANNELS + 1)), 'channels 1-5')
"""A list of channel numbers; its rule is :func:`channel_list`."""


def distinct(name: str):
    """A rule body: the list parameter ``name`` has no duplicates and is not empty."""
    def check(values) -> str:
        items = list(values[name])
        if not items:
            return f'{name} must not be empty'
        if len(set(items)) != len(items):
            return f'{name} has duplicates: {items}'
        return ''
    return check


def channel_list(name: str):
    """A rule body: ``name`` lists distinct channel numbers 1-5, at least one."""
    def check(values) -> str:
        items = list(values[name])
        if not items or len(set(items)) != len(items) or \
                any(not 1 <= c <= N_CHANNELS for c in items):
            return f'{name} must be distinct numbers 1-{N_CHANNELS}, got {items}'
        return ''
    return check


def ordered(low_name: str, high_name: str, strict: bool = True):
    """A rule body: values[low_name] < values[high_name] (<= when not strict)."""
    def check(values) -> str:
        lo, hi = values[low_name], values[high_name]
        if lo < hi or (not strict and lo == hi):
            return ''
        return f'{low_name} = {lo!r} must be below {high_name} = {hi!r}'
    return check


def pair_ordered(name: str):
    """A rule body: the two-element list ``name`` is [low, high] with low < high."""
    def check(values) -> str:
        lo, hi = values[name]
        return '' if lo < hi else f'{name} must be [low, high] with low < high, got ' \
                                  f'{list(values[name])}'
    return check
