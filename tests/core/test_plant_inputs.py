"""strip_sim's inputs and status period without ROS: force commands and the line's
tension checked, applied and counted (strip_sim.inputs); the realtime factor and the
status changes (strip_sim.status)."""

import math

import pytest
from strip_model.params import kgf_to_n
from strip_model.plant_supervision import LoopCoordinator
from strip_model.simulation import PlantConfig, StripSimulation

from strip_ros_common import topics
from strip_sim.inputs import PlantInputs
from strip_sim.status import StatusPeriod

MS = 1_000_000


@pytest.fixture(scope='module')
def sim():
    return StripSimulation(PlantConfig())


def test_commands_refused_counted_and_answering_the_loop(sim):
    loop = LoopCoordinator(5, [1, 2, 3])
    inputs = PlantInputs(sim, loop, topics.actuator_names(5), MS)
    loop.sample_sent(0, 1.0)
    before = sim.rejected_commands
    assert inputs.command(0, ['actuator_1', 'bogus', 'actuator_2'], [2.0, 1.0], 1.001) == []
    assert sim.rejected_commands == before + 2  # the unknown name and the missing effort
    assert list(loop.answered[:3]) == [True, False, False] and inputs.last_problem == ''
    inputs.command(0, ['actuator_3'], [math.nan], 1.002)
    assert inputs.last_problem == 'non-finite force command rejected'
    assert not loop.answered[2]  # a non-finite force answers nothing
    assert inputs.command(5 * MS, ['actuator_3'], [1.0], 1.003) == []  # from the future
    assert sim.rejected_commands == before + 4 and not loop.answered[2]
    loop.dead.add(3)
    assert inputs.command(0, ['actuator_3'], [1.0], 1.004) == [3]  # answers again
    assert loop.dead == set() and loop.missing() == [2]


def test_tension_refused_counted_and_clamped_with_one_warning(sim):
    inputs = PlantInputs(sim, LoopCoordinator(5, []), topics.actuator_names(5), MS)
    t600 = kgf_to_n(600.0)
    sim.set_tension(t600)
    for i, bad in enumerate((-100.0, math.nan, math.inf, 0.0)):
        refusal, warning = inputs.tension(bad)
        assert refusal.startswith('rejected tension') and 'finite and > 0' in refusal
        assert warning == '' and inputs.rejected_tensions == i + 1
    assert sim.tension_n == pytest.approx(t600) and inputs.last_problem == refusal
    high = sim.config.tension_max_n * 1.5
    refusal, warning = inputs.tension(high)
    assert refusal == '' and 'outside the modelled range' in warning and inputs.tension_clamped
    assert inputs.tension(high) == ('', '')  # still clamped: warned once
    assert sim.tension_n == pytest.approx(sim.config.tension_max_n)
    assert inputs.tension(t600) == ('', '') and not inputs.tension_clamped
    assert inputs.tension(high)[1]  # clamped again: warned again
    sim.set_tension(t600)


def test_status_period_realtime_factor_and_changes():
    period = StatusPeriod(wall_s=10.0)
    assert period.measure(11.0, 0.5) == pytest.approx(0.5)
    assert period.measure(11.0, 0.7) == pytest.approx(0.5)  # no wall time: kept
    assert period.measure(13.0, 4.7) == pytest.approx(2.0)
    assert period.changed(0, 'running') and not period.changed(0, 'running')
    assert period.changed(1, 'running') and period.changed(1, 'x')


def test_line_speed_moves_the_roll_and_a_bad_reading_is_refused(sim):
    """/strip/line_speed (issue 15): the eccentricity follows f = v / (pi D); a NaN or
    too fast reading is refused with the reason for the status, the last speed kept."""
    from strip_model.plant_schema import PLANT_SCHEMA
    from strip_model.plant_supervision import PlantLineSpeed
    inputs = PlantInputs(sim, LoopCoordinator(5, []), topics.actuator_names(5), MS,
                         line_speed=PlantLineSpeed(PLANT_SCHEMA.defaults()))
    assert inputs.line_speed(2.4) == ('', pytest.approx(6.0))
    assert sim.settings.eccentricity_frequency_hz == pytest.approx(6.0)
    for bad in (math.nan, 9.0):
        problem, f = inputs.line_speed(bad)
        assert 'line speed rejected' in problem and inputs.last_problem == problem
        assert math.isnan(f) and sim.settings.eccentricity_frequency_hz == pytest.approx(6.0)
    assert 'no line speed input' in PlantInputs(sim, LoopCoordinator(5, []),
                                                topics.actuator_names(5), MS).line_speed(2.0)[0]
    assert inputs.line_speed(2.0)[1] == pytest.approx(5.0)
