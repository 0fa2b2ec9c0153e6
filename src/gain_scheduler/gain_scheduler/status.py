"""The scheduler's status as plain values (no rclpy): gain_scheduler publishes them on
/strip/schedule and /diagnostics (key names: strip_ros_common.status_keys.Scheduler,
described in docs/scheduler.md)."""

from __future__ import annotations

import json

import numpy as np
from strip_model.schedule_supervision import schedule_health

from strip_ros_common.status_keys import Scheduler as Keys


def _rounded(value, digits: int, absent: str):
    return absent if value is None else round(value, digits)


def schedule_status(schedule, guard, links, problems, counters: dict,
                    check_status: dict) -> tuple[int, str, dict]:
    """(level 0-2, message, key values) of the scheduler.  ``schedule``: GainSchedule,
    ``guard``: InstabilityGuard, ``links``: the controllers' LinkStates, ``problems``:
    the WARN texts of the inputs (empty ones ignored), ``counters``: rejected_tensions,
    guard_samples and model_calibration_file, ``check_status``: the tension
    cross-check's key values (CrossCheckRunner.status)."""
    d = schedule.decision()
    level, message = schedule_health(d, guard.trip, list(problems) + [link.last_error
                                                                      for link in links])
    values = {Keys.TENSION_N: d.tension_n, Keys.TENSION_USED_N: d.tension_used_n,
              Keys.K_CRIT: d.k_crit, Keys.K_CRIT_TRUE: d.k_crit_true, Keys.K_NEG: d.k_neg,
              Keys.MARGIN: d.margin, Keys.K_TARGET: d.k_target,
              Keys.K_APPLIED: d.k_applied, Keys.CAP: 'none' if d.cap is None else d.cap,
              Keys.COMPUTE_S: d.compute_s, Keys.WIDTH_M: d.width_m,
              Keys.THICKNESS_M: d.thickness_m, Keys.GUARD_TRIPPED: guard.tripped,
              Keys.GUARD_REASON: guard.trip.reason if guard.tripped else '',
              Keys.GUARD_TRIP_TIME_S: round(guard.trip.time_s, 4) if guard.tripped else 'none',
              Keys.EVENT: d.event, Keys.REJECTED_TENSIONS: counters['rejected_tensions'],
              Keys.MODEL_CALIBRATION: counters['model_calibration_file'] or 'none',
              Keys.GUARD_SAMPLES: counters['guard_samples'],
              Keys.CONTROLLERS_ACKED: json.dumps({link.name: link.acked for link in links}),
              Keys.G_M_PER_N: json.dumps(np.asarray(d.g).round(12).tolist()),
              Keys.TUNING: schedule.settings.tuning,
              Keys.FILTER_FREQUENCY_HZ: _rounded(d.filter_frequency_hz, 4, 'controllers'),
              Keys.FILTER_DAMPING: _rounded(d.filter_damping, 4, 'controllers'),
              Keys.PREDICTED_BROADBAND_DB: _rounded(d.predicted_broadband_db, 3, 'none'),
              **check_status}
    return level, message, values
