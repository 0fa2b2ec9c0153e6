"""Actuator carriages that follow the strip width (strip_model.carriages) and the gain
schedule's coil change with them: narrow coil accepted, out-of-travel coil refused with
the reason and the last safe state kept, PPF off while the carriages move."""

import pytest

from strip_model.carriages import CarriageMove, CarriageSettings
from strip_model.params import kgf_to_n
from strip_model.schedule import GainSchedule, ScheduleSettings
from strip_model.tuning import BandSettings, ScheduledTunings


def test_placement_rule_gives_the_paper_layout_and_follows_the_width():
    c = CarriageSettings()
    assert c.offsets(1.2) == pytest.approx((-0.5, -0.25, 0.0, 0.25, 0.5))
    assert c.offsets(1.0) == pytest.approx((-0.4, -0.2, 0.0, 0.2, 0.4))
    with pytest.raises(ValueError, match='edge magnets.*travel 0.3-0.75 m'):
        c.offsets(0.7)
    with pytest.raises(ValueError, match='edge magnets'):
        c.offsets(1.8)
    with pytest.raises(ValueError, match='inner magnets'):
        CarriageSettings(inner_travel_m=(0.21, 0.3)).offsets(1.0)
    with pytest.raises(ValueError, match='edge_travel_m'):
        CarriageSettings(edge_travel_m=(0.5, 0.4))


def test_carriages_move_at_their_speed():
    move = CarriageMove((-0.5, -0.25, 0, 0.25, 0.5), (-0.4, -0.2, 0, 0.2, 0.4), 0.05, 10.0)
    assert move.duration_s == pytest.approx(2.0)
    assert move.positions(11.0) == pytest.approx((-0.45, -0.2, 0, 0.2, 0.45))
    assert move.positions(13.0) == pytest.approx((-0.4, -0.2, 0, 0.2, 0.4))
    assert not move.arrived(11.9) and move.arrived(12.0)


def test_schedule_accepts_the_narrow_coil_and_holds_ppf_while_the_carriages_move():
    t600 = kgf_to_n(600.0)
    tunings = ScheduledTunings(BandSettings(k_int=5000.0), check_sampled=False)
    schedule = GainSchedule(ScheduleSettings(tension_min_n=t600), carriages=CarriageSettings())
    wide = schedule.decision()
    with pytest.raises(ValueError, match='refused'):
        schedule.coil_params(0.7, 0.8e-3)
    assert schedule.params.width_m == 1.2  # the last safe state is kept
    narrow = schedule.coil_params(1.0, 0.8e-3)
    assert narrow.actuator_offsets_m == pytest.approx((-0.4, -0.2, 0.0, 0.2, 0.4))
    arrive = schedule.start_carriage_move(narrow, 5.0)
    assert arrive == pytest.approx(7.0) and schedule.k_applied == 0.0
    schedule.set_params(narrow)
    d = schedule.decision()
    assert d.width_m == 1.0 and d.k_crit != pytest.approx(wide.k_crit, rel=1e-3)
    tuning, _ = tunings.compute(narrow, d.tension_used_n, d.k_crit_true, 0.8, 'broadband')
    schedule.apply_tuning(tuning)
    schedule.update_time(6.0)
    assert schedule.advance(10.0) == 0.0  # still moving
    schedule.update_time(7.0)
    assert schedule.carriage_hold_until_s is None
    assert schedule.advance(10.0) == pytest.approx(tuning.k_ppf)
    assert tuning.k_ppf < 0.8 * d.k_crit_true and tuning.predicted_broadband_db < -5.0
