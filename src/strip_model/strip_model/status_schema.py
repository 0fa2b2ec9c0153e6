"""Parameter schema of the line status node ``strip_status`` (strip_line, docs/status.md).

The quantities it shares with the controllers (force limit, nominal gap, sample period)
are theirs (one range per quantity): the launcher passes the controllers' values on.
"""

from __future__ import annotations

from . import quantities as q
from .schema import Param, Rule, Schema, same_quantity

STATUS_SCHEMA = Schema('strip_status', (
    same_quantity(q.CHANNEL_LIST, description='channels of the line, 1-5', read_only=True),
    Param('actuator_offsets_m', [-0.5, -0.25, 0.0, 0.25, 0.5], 'positions of actuators 1-5 '
          'across the width from the centreline (index n-1 for channel n; for the bow)',
          unit='m', low=-5.0, high=5.0, length=q.N_CHANNELS, read_only=True),
    Param('publish_period_s', 0.1, 'period of /strip/line_status (wall clock)', unit='s',
          low=0.02, high=10.0, read_only=True),
    Param('window_s', 1.0, 'sliding window of the vibration figures (line time)', unit='s',
          low=0.01, high=60.0, read_only=True),
    same_quantity(q.SAMPLE_PERIOD_S, description='sample period of the gap samples (the '
                  "controllers')", read_only=True),
    same_quantity(q.NOMINAL_GAP_M, description='gap of a centred strip (position = nominal '
                  "- gap; the controllers')", read_only=True),
    same_quantity(q.FORCE_LIMIT_N, description="actuator force limit (force use in % of it; "
                  "the controllers')", read_only=True),
    Param('trend_stale_s', 1.0, 'a channel without a trend block for this long (wall '
          'clock) is stale', unit='s', low=0.05, high=60.0, read_only=True),
    Param('diagnostics_stale_s', 5.0, 'a /diagnostics status not repeated for this long '
          '(wall clock) turns STALE', unit='s', low=0.5, high=600.0, read_only=True),
    Param('aggregate_period_s', 1.0, 'period of /diagnostics_agg', unit='s', low=0.05,
          high=60.0, read_only=True),
), rules=(
    Rule(('channels',), 'channels: distinct channels 1-5', q.channel_list('channels')),
    Rule(('window_s', 'sample_period_s'), 'window_s holds at least two samples',
         lambda v: '' if v['window_s'] >= 2 * v['sample_period_s'] else
         f"window_s {v['window_s']:g} s must hold at least two samples of "
         f"{v['sample_period_s']:g} s"),
))
"""The line status node's parameters."""
