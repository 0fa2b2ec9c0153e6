"""gain_scheduler.status.schedule_status without ROS: every scheduler key of
status_keys with the values of the decision, the guard, the links and the counters;
the level and message of schedule_health over the problems and the links' errors."""

import json

import numpy as np
import pytest

from strip_model.guard import GuardSettings
from strip_model.params import kgf_to_n
from strip_model.schedule import GainSchedule, ScheduleSettings, StabilityLimits
from strip_model.schedule_supervision import GuardedSchedule, LinkState
from strip_model.tension_check import CrossCheckRunner, TensionCheckSettings

from strip_ros_common.status_keys import Scheduler as Keys, keys_of

from gain_scheduler.status import schedule_status

T600, T1500 = kgf_to_n(600.0), kgf_to_n(1500.0)
COUNTERS = {'rejected_tensions': 3, 'guard_samples': 120, 'model_calibration_file': ''}


@pytest.fixture(scope='module')
def limits():
    return StabilityLimits()


@pytest.fixture
def schedule(limits):
    return GainSchedule(ScheduleSettings(tension_min_n=T600, tuning='paper'), limits=limits)


def test_every_key_with_the_decisions_values(schedule):
    guarded = GuardedSchedule(schedule, GuardSettings())
    check = CrossCheckRunner(TensionCheckSettings(enabled=False), (T600, T1500), 0.0,
                             None, schedule.params, schedule)
    links = [LinkState('/a', acked=schedule.k_applied), LinkState('/b')]
    level, message, values = schedule_status(schedule, guarded.guard, links, ['', ''],
                                             COUNTERS, check.status())
    every = keys_of(Keys)
    own = every[:every.index(Keys.TENSION_CHECK)]  # then the cross-check's own keys
    assert set(values) == set(own) | set(check.status()) and Keys.TENSION_CHECK in values
    d = schedule.decision()
    assert level == 0 and message.startswith(f'K_PPF {d.k_applied:.1f} N/m')
    assert values[Keys.K_APPLIED] == d.k_applied and values[Keys.K_CRIT] == d.k_crit
    assert values[Keys.CAP] == 'none' and values[Keys.GUARD_TRIPPED] is False
    assert values[Keys.GUARD_TRIP_TIME_S] == 'none'
    assert values[Keys.GUARD_REASON] == '' and values[Keys.REJECTED_TENSIONS] == 3
    assert values[Keys.GUARD_SAMPLES] == 120 and values[Keys.MODEL_CALIBRATION] == 'none'
    assert json.loads(values[Keys.CONTROLLERS_ACKED]) == {'/a': d.k_applied, '/b': None}
    assert np.allclose(json.loads(values[Keys.G_M_PER_N]), d.g, rtol=0, atol=1e-12)
    assert values[Keys.TUNING] == 'paper' and values[Keys.PREDICTED_BROADBAND_DB] == 'none'
    # paper: the controllers keep their own filter
    assert values[Keys.FILTER_FREQUENCY_HZ] == values[Keys.FILTER_DAMPING] == 'controllers'
    assert values[Keys.TENSION_CHECK] == 'off'


def test_problems_warn_and_a_trip_is_an_error(schedule):
    guarded = GuardedSchedule(schedule, GuardSettings())
    links = [LinkState('/a', last_error='/a: parameter service not available')]
    level, message, _ = schedule_status(schedule, guarded.guard, links,
                                        ['', 'coil rejected: too wide'], COUNTERS, {})
    assert (level, message) == (1, 'coil rejected: too wide; /a: parameter service not '
                                   'available')
    k = schedule.k_applied
    w = np.zeros(5)
    w[1] = 2 * guarded.guard.settings.excursion_limit_m
    trip, _, cap = guarded.observe(w, 1.0)
    level, message, values = schedule_status(schedule, guarded.guard, links, [], COUNTERS, {})
    assert level == 2 and message == f'GUARD TRIPPED: {trip.reason}'
    assert values[Keys.GUARD_TRIPPED] is True and values[Keys.GUARD_REASON] == trip.reason
    assert values[Keys.GUARD_TRIP_TIME_S] == pytest.approx(trip.time_s, abs=1e-4)
    assert values[Keys.CAP] == cap == pytest.approx(
        guarded.guard.settings.trip_gain_fraction * k)
