"""GainSchedule with the scheduled PPF tuning (apply_tuning, tuning.ScheduledTunings): the
tuned gain is the target, falls stay at once and never above margin K_crit, stale tunings
are ignored, 'paper' keeps the paper's 5 Hz / 0.7 / margin K_crit."""

import pytest

from strip_model.control import ToneSettings
from strip_model.params import kgf_to_n
from strip_model.schedule import GainSchedule, ScheduleSettings, StabilityLimits
from strip_model.tuning import BandSettings, ScheduledTunings

T600, T1300 = kgf_to_n(600.0), kgf_to_n(1300.0)


@pytest.fixture(scope='module')
def tunings():
    return ScheduledTunings(BandSettings(k_int=5000.0), tone_base=ToneSettings(),
                            check_sampled=False)


def _apply(schedule, tunings):
    d = schedule.decision()
    tuning, tones = tunings.compute(schedule.params, d.tension_used_n, d.k_crit_true,
                                    d.margin, schedule.settings.tuning)
    schedule.apply_tuning(tuning, 'tuned')
    return tuning, tones


def test_tuned_gain_is_the_target_and_falls_at_once(tunings):
    limits = StabilityLimits()
    schedule = GainSchedule(ScheduleSettings(tension_min_n=T600, rise_hold_s=0.0,
                                             rise_deadband_n=0.0), limits=limits)
    tuning, tones = _apply(schedule, tunings)
    d = schedule.decision()
    assert d.tuning == 'broadband' and d.k_applied == pytest.approx(tuning.k_ppf)
    assert d.k_applied < 0.8 * d.k_crit_true and 6.5 < d.filter_frequency_hz < 7.3
    assert d.predicted_broadband_db < -6.0
    assert len(tones) == 5 and len(tones[0].path_freqs_hz) > 50
    # rise to 1300 kgf: the new limit first keeps the old tuned gain as its bound
    assert schedule.update_tension(T1300, 0.0) == 'rise'
    assert schedule.k_target <= tuning.k_ppf + 1e-9
    high, _ = _apply(schedule, tunings)
    assert schedule.k_target == pytest.approx(high.k_ppf) and high.k_ppf > tuning.k_ppf
    schedule.advance(100.0)
    assert schedule.k_applied == pytest.approx(high.k_ppf)
    # fall back to 600 kgf: at once below margin K_crit(600), then the tuned gain
    assert schedule.update_tension(T600, 1.0) == 'fall'
    assert schedule.k_applied <= 0.8 * schedule.k_crit_true + 1e-9
    _apply(schedule, tunings)
    assert schedule.k_applied == pytest.approx(tuning.k_ppf)
    # a tuning for another tension (overtaken) is ignored
    assert schedule.apply_tuning(high) == pytest.approx(tuning.k_ppf)
    assert schedule.decision().filter_frequency_hz == pytest.approx(
        tuning.filter_frequency_hz)


def test_paper_tuning_one_switch_away(tunings):
    schedule = GainSchedule(ScheduleSettings(tension_min_n=T600, tuning='paper'))
    tuning, _ = _apply(schedule, tunings)
    d = schedule.decision()
    assert (d.tuning, d.filter_frequency_hz, d.filter_damping) == ('paper', 5.0, 0.7)
    assert d.k_applied == pytest.approx(0.8 * d.k_crit_true)
    broadband, _ = tunings.compute(schedule.params, d.tension_used_n, d.k_crit_true, 0.8,
                                   'broadband')
    assert schedule.apply_tuning(broadband) == pytest.approx(d.k_applied)  # wrong method
    with pytest.raises(ValueError, match='tuning must be'):
        ScheduleSettings(tuning='magic')


def test_cached_answers_at_once_and_refuses_no_stable_gain(tunings):
    schedule = GainSchedule(ScheduleSettings(tension_min_n=T600))
    d = schedule.decision()
    assert tunings.cached(schedule.params, d.tension_used_n + 10.0, d.k_crit_true, 0.8,
                          'broadband') is None
    tunings.compute(schedule.params, d.tension_used_n, d.k_crit_true, 0.8, 'broadband')
    assert tunings.cached(schedule.params, d.tension_used_n, d.k_crit_true, 0.8,
                          'broadband') is not None
    with pytest.raises(ValueError, match='no stable gain'):
        tunings.compute(schedule.params, d.tension_used_n, -5.0, 0.8, 'broadband')


def test_tuning_plan_sends_the_tuning_with_the_gain_and_paper_puts_the_paper_back(tunings):
    """schedule_supervision.TuningPlan + GainPush: what the scheduler node does, without
    ROS.  A new tuning goes to a controller with the gain in one request (at once, not
    waiting for a resync); its tables carry every channel's path; a tuning computed for a
    limit no longer in use is ignored; paper restores 5 Hz / 0.7 / tone off / default
    path; a controller whose service went away gets the tuning again."""
    from strip_model.controller_schema import CONTROLLER_SCHEMA
    from strip_model.schedule_supervision import GainPush, LinkState, TuningPlan
    schedule = GainSchedule(ScheduleSettings(tension_min_n=T600, rise_hold_s=0.0,
                                             rise_deadband_n=0.0))
    plan = TuningPlan(schedule, tunings)
    push, link = GainPush(0.1, 2.0), LinkState('/c')
    assert plan.parameters() is None  # nothing to send before the first tuning
    args = plan.wanted()
    assert args[1] == schedule.limit.tension_n and args[-1] == 'broadband'
    result = tunings.compute(*args)
    schedule.update_tension(T1300, 0.0)  # the limit moved on meanwhile: stale
    assert plan.apply(args, result) == '' and schedule.tuning is None
    args = plan.wanted()
    assert 'broadband tuning' in plan.apply(args, tunings.compute(*args))
    assert plan.wanted() is None  # in force
    wanted = plan.parameters()
    assert wanted['tone.enabled'] is True
    n = len(wanted['tone.path_freqs_hz'])
    assert n > 50 and len(wanted['tone.path_gain_m_per_n']) == 5 * n
    CONTROLLER_SCHEMA.validate(wanted)  # the controller accepts it
    k = schedule.k_applied
    push.sent(link, k, 0.0)
    push.replied(link, k, True)
    tuning = link.tuning_to_send(wanted)
    assert tuning == wanted and push.due(link, k, 0.01, falling=False, tuning=tuning)
    push.sent(link, k, 0.01, tuning)
    assert not push.due(link, k, 0.02, falling=False, tuning=tuning)  # one in flight
    push.replied(link, k, True)
    assert link.tuning_to_send(plan.parameters()) is None
    plan.tone_rejection = False
    assert plan.parameters()['tone.enabled'] is False
    push.available(link, ready=False)
    assert link.tuning_to_send(plan.parameters()) is not None  # restarted: send again
    schedule.set_settings(schedule.settings.with_(tuning='paper'))
    paper = plan.parameters()
    defaults = CONTROLLER_SCHEMA.defaults()
    assert (paper['filter_frequency_hz'], paper['filter_damping'], paper['tone.enabled']) == \
        (5.0, 0.7, False)
    assert paper['tone.path_gain_m_per_n'] == defaults['tone.path_gain_m_per_n']
    assert plan.wanted() is None and schedule.tuning is None
    assert schedule.k_target == pytest.approx(0.8 * schedule.k_crit_true)
