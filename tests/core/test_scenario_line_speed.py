"""Scenario line speed (issue 15): initial_line_speed_m_s, line_speed_m_s with
speed_ramp_s, bad values named."""

import pytest

from strip_model.scenario import ScenarioError, parse_scenario


def test_line_speed_steps_and_ramps():
    sc = parse_scenario({'duration_s': 20, 'initial_line_speed_m_s': 2.0, 'events': [
        {'at_s': 5.0, 'line_speed_m_s': 2.4, 'speed_ramp_s': 2.0},
        {'at_s': 10.0, 'line_speed_m_s': 1.0, 'tension_kgf': 1300}]})
    assert sc.line_speed_at(0.0) == 2.0 and sc.line_speed_at(4.99) == 2.0
    assert sc.line_speed_at(6.0) == pytest.approx(2.2)
    assert sc.line_speed_at(8.0) == pytest.approx(2.4)
    assert sc.line_speed_at(10.0) == 1.0 and sc.tension_at(10.0) == pytest.approx(
        1300 * 9.80665)
    assert parse_scenario({'duration_s': 1}).line_speed_at(0.5) is None


@pytest.mark.parametrize('data, match', [
    ({'duration_s': 5, 'events': [{'at_s': 1, 'line_speed_m_s': 2.0}]},
     'needs initial_line_speed_m_s'),
    ({'duration_s': 5, 'initial_line_speed_m_s': -1}, 'initial_line_speed_m_s'),
    ({'duration_s': 5, 'initial_line_speed_m_s': 2,
      'events': [{'at_s': 1, 'line_speed_m_s': 'fast'}]}, 'line_speed_m_s'),
    ({'duration_s': 5, 'initial_line_speed_m_s': 2,
      'events': [{'at_s': 1, 'speed_ramp_s': 2}]}, 'speed_ramp_s needs line_speed_m_s'),
    ({'duration_s': 9, 'initial_line_speed_m_s': 2,
      'events': [{'at_s': 1, 'line_speed_m_s': 3, 'speed_ramp_s': 4},
                 {'at_s': 2, 'line_speed_m_s': 1}]}, 'during the speed ramp'),
])
def test_bad_line_speed_events_are_named(data, match):
    with pytest.raises(ScenarioError, match=match):
        parse_scenario(data, 'x.yaml')


def test_shipped_beyond_scenario_is_valid_and_names_real_parameters():
    """scenarios/beyond.yaml (issue 15): control off, paper, broadband, broadband + tone
    rejection at 600 and 1300 kgf, the 5 -> 6 Hz speed ramp; every parameter it sets is
    one the node's schema declares, with a valid value."""
    from pathlib import Path

    import strip_line
    from strip_model.controller_schema import CONTROLLER_SCHEMA
    from strip_model.plant_schema import PLANT_SCHEMA
    from strip_model.scenario import load_scenario
    from strip_model.scheduler_schema import SCHEDULER_SCHEMA
    path = Path(strip_line.__file__).parent / 'scenarios' / 'beyond.yaml'
    sc = load_scenario(path)
    assert sc.line_speed_at(0.0) == 2.0 and sc.line_speed_at(59.0) == pytest.approx(2.2)
    assert sc.line_speed_at(61.0) == 2.4 and sc.line_speed_at(70.0) == 2.0
    assert sc.tension_at(100.0) == pytest.approx(1300 * 9.80665)
    schemas = {'plant': PLANT_SCHEMA, 'controllers': CONTROLLER_SCHEMA,
               'scheduler': SCHEDULER_SCHEMA}
    for action in sc.actions:
        schemas[action.target].validate(action.parameters)
    logs = [text for _, text in sc.logs]
    for kgf in (600, 1300):
        for phase in ('control off', "paper's tuning", 'broadband tuning',
                      'broadband + tone rejection'):
            assert f'{phase}, {kgf} kgf' in logs
