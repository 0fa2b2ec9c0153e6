"""Parameter schema of the gain scheduler node ``gain_scheduler`` (docs/scheduler.md).

:class:`strip_model.schedule.ScheduleSettings`, :class:`~strip_model.schedule.GuardSettings`
and the coil check of :meth:`~strip_model.schedule.GainSchedule.coil_params` use these
ranges.
"""

from __future__ import annotations

from . import quantities as q
from .params import kgf_to_n
from .schema import Param, Rule, Schema, same_quantity


def _tension(name: str, default: float, text: str) -> Param:
    return same_quantity(q.TENSION_N, name=name, default=default, description=text)


def _controller_names(values) -> str:
    names = [n if n.startswith('/') else '/' + n for n in values['controller_nodes']]
    if not names or any(not n.strip('/') for n in names) or len(set(names)) != len(names):
        return f'controller_nodes must be distinct node names, got {names}'
    return ''


SCHEDULER_SCHEMA = Schema('gain_scheduler', (
    Param('controller_nodes', ['/strip_ppf_controller'], 'controller node names whose k_ppf '
          'parameter is set', read_only=True),
    Param('margin', 0.8, 'K_PPF = margin (K_crit - k_neg)', low=0.01, high=1.0),
    _tension('tension_min_n', kgf_to_n(600.0), 'lowest valid line tension; its gain is used '
             'before the first tension arrives'),
    _tension('tension_max_n', kgf_to_n(2000.0), 'highest valid line tension'),
    Param('rise_rate_n_per_m_s', 500.0, 'largest rise of K_PPF per second', unit='N/m/s',
          low=1.0, high=1.0e6),
    Param('rise_deadband_n', 50.0, 'tension rise needed before the gain follows upwards',
          unit='N', low=0.0, high=1.0e4),
    Param('rise_hold_s', 1.0, 'time every reading must stay above the deadband before a '
          'rise', unit='s', low=0.0, high=600.0),
    Param('tension_resolution_n', 10.0, 'tension grid; tensions are rounded down to it',
          unit='N', low=0.1, high=1000.0, read_only=True),
    same_quantity(q.ACTUATOR_MODEL, description="where k_neg comes from: 'ideal' (paper: "
                  "magnet_negative_stiffness_n_per_m) or 'electromagnet' (the section 5.1 "
                  'biased pair, strip_model.actuator.electromagnet_negative_stiffness)'),
    Param('magnet_negative_stiffness_n_per_m', 0.0, 'k_neg per actuator for actuator_model '
          'ideal; the limit becomes K_crit - k_neg', unit='N/m', low=0.0, high=1.0e5,
          field='magnet_negative_stiffness_n_per_m'),
    same_quantity(q.BIAS_CURRENT_A, name='magnet_bias_current_a',
                  description='bias current of the electromagnet pair'),
    same_quantity(q.NOMINAL_GAP_M, name='magnet_nominal_gap_m',
                  description='nominal magnet gap each side'),
    Param('magnet_static_force_n', 0.0, 'static force per actuator (e.g. flatness hold): '
          'raises k_neg by 2 |F| / gap (133 N/m per N at 15 mm)', unit='N', low=0.0,
          high=1000.0),
    same_quantity(q.STRIP_WIDTH_M, description='strip width until /strip/coil says '
                  'otherwise', read_only=True),
    same_quantity(q.STRIP_THICKNESS_M, description='strip thickness until /strip/coil says '
                  'otherwise', read_only=True),
    Param('update_period_s', 0.1, 'period of gain updates while ramping and of the schedule '
          'publication', unit='s', low=0.01, high=10.0, read_only=True),
    Param('resync_period_s', 2.0, 'period at which every controller is re-sent the gain (a '
          'restarted controller is corrected)', unit='s', low=0.1, high=600.0,
          read_only=True),
    Param('precompute_step_n', 500.0, 'tension step of limits precomputed at start so a fall '
          'acts at once from the cache; 0 = none', unit='N', low=0.0, high=1.0e5,
          read_only=True),
    Param('guard_enabled', True, 'run the instability guard on /strip/gaps'),
    Param('guard_window_s', 0.2, "interval between the guard's drift checks", unit='s',
          low=0.01, high=10.0, field='window_s'),
    Param('guard_smoothing_s', 0.1, 'time constant of the two-pole low-pass that removes the '
          'vibration before the drift test', unit='s', low=0.001, high=10.0,
          field='smoothing_s'),
    Param('guard_growth_windows', 4, 'consecutive windows of growing low-frequency '
          'displacement that trip the guard', low=2, high=50, field='growth_windows'),
    Param('guard_min_window_growth', 1.1, 'least growth of the window peak per window',
          low=1.001, high=100.0, field='min_window_growth'),
    Param('guard_growth_factor', 1.6, 'least total growth over those windows', low=1.001,
          high=1000.0, field='growth_factor'),
    Param('guard_floor_m', 0.5e-3, 'a low-frequency drift below this never trips', unit='m',
          low=0.0, high=0.1, field='floor_m'),
    Param('guard_excursion_limit_m', 6e-3, '|displacement| beyond this trips at once',
          unit='m', low=1e-4, high=0.1, field='excursion_limit_m'),
    Param('guard_trip_gain_fraction', 0.25, 'K_PPF after a trip, as a fraction of the gain '
          'at the trip', low=0.0, high=1.0, field='trip_gain_fraction'),
    same_quantity(q.NOMINAL_GAP_M),
    q.STATUS_PERIOD_S,
    Param('tuning', 'broadband', "PPF tuning: 'broadband' (per tension and coil the filter "
          'frequency, damping and K_PPF <= margin (K_crit - k_neg) that minimise the 0-50 Hz '
          'vibration, sent to the controllers together with the tone path tables; '
          "docs/tuning.md) or 'paper' (the paper's gain-only schedule K_PPF = margin (K_crit "
          "- k_neg) with 5 Hz / 0.7, for reproduction)", choices=('broadband', 'paper')),
    Param('tone_rejection', True, "with tuning broadband: turn the controllers' roll-tone "
          'rejection on, with the secondary-path tables of the tuned loop (docs/'
          'controller.md); tuning paper always turns it off'),
    Param('tuning_k_int', 5000.0, 'flatness gain K_int the controllers run beside the PPF, '
          'for the broadband tuning (the line runs 5000)', unit='N/(m s)', low=0.0,
          high=10000.0, read_only=True),
    Param('model_calibration_file', '', 'commissioning calibration (strip-bag identify, '
          'docs/commissioning.md): K_crit from the measured model, its negative stiffness '
          "included (replaces k_neg); '' = the nominal model", type='str'),
    # the tension cross-check (strip_model.tension_check.TensionCheckSettings)
    Param('tension_check.enabled', True, "cross-check the reported tension against the "
          "strip's first resonance in the gaps; a rise of K_PPF needs their agreement "
          "(false: the paper's scheme, the reading alone)", field='enabled'),
    Param('tension_check.window_s', 4.0, 'gap data after a change of the reading or of '
          'K_PPF that a verdict needs', unit='s', low=1.0, high=60.0, read_only=True,
          field='window_s'),
    Param('tension_check.tolerance', 0.10, 'largest relative difference of measured and '
          'predicted resonance that agrees', low=0.01, high=0.5, field='tolerance'),
    Param('tension_check.min_prominence', 8.0, 'fitted resonance peak over the noise floor '
          'below which the resonance is not visible', low=1.0, high=1000.0,
          field='min_prominence'),
    Param('tension_check.report_after_s', 1.5, 'a disagreement is reported (WARN), and may '
          'lower the gain, once it has lasted this long; rises are held at once', unit='s',
          low=0.0, high=600.0, field='report_after_s'),
    Param('tension_check.period_s', 1.0, 'interval between verdicts', unit='s', low=0.1,
          high=60.0, read_only=True, field='period_s'),
), rules=(
    Rule(('controller_nodes',), 'controller_nodes distinct, non-empty names',
         _controller_names),
    Rule(('tension_min_n', 'tension_max_n'), 'tension_min_n < tension_max_n',
         q.ordered('tension_min_n', 'tension_max_n')),
))
"""The scheduler node's parameters."""
