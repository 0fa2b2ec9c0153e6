"""Parameter schemas (strip_model.schema): rules, messages, one range per quantity, docs."""

import math
import subprocess
import sys
from pathlib import Path

import pytest
from strip_line.config import ConfigError, load_config
from strip_model import quantities
from strip_model.control import ChannelSettings
from strip_model.controller_schema import CONTROLLER_SCHEMA
from strip_model.params import StripParameters, TENSION_RANGE_N, validate_tension
from strip_model.plant_schema import PLANT_SCHEMA
from strip_model.guard import GuardSettings
from strip_model.schedule import GainSchedule, ScheduleSettings
from strip_model.scheduler_schema import SCHEDULER_SCHEMA
from strip_model.schema import Param, ParameterError, Rule, Schema, check_number
from strip_model.schema_docs import SCHEMAS, blocks, render, stale
from strip_model.simulation import RuntimeSettings

REPO = Path(__file__).resolve().parents[2]


def test_param_checks_type_range_open_ends_choices_and_length():
    p = Param('force_limit_n', 180.0, 'force limit', unit='N', low=0.0, high=1000.0,
              low_open=True)
    assert p.validate(5) == 5.0 and isinstance(p.validate(5), float)
    for bad, words in ((0.0, '(0, 1000] N'), (1000.5, 'out of range'), (math.nan, 'finite'),
                       (True, 'number'), ('5', 'number')):
        with pytest.raises(ParameterError, match=r'force_limit_n') as info:
            p.validate(bad)
        assert words in str(info.value)
    assert p.validate(1000.0) == 1000.0
    choice = Param('mode', 'realtime', 'clock', choices=('realtime', 'lockstep'))
    with pytest.raises(ParameterError, match="did you mean 'lockstep'"):
        choice.validate('lokstep')
    arr = Param('offsets', [0.0] * 5, 'offsets', unit='m', low=-0.01, high=0.01, length=5)
    assert arr.validate([0, 0, 0.01, 0, 0]) == (0.0, 0.0, 0.01, 0.0, 0.0)
    with pytest.raises(ParameterError, match='5 values'):
        arr.validate([0.0] * 4)
    with pytest.raises(ParameterError, match=r'offsets\[2\] = 0.02 m'):
        arr.validate([0, 0, 0.02, 0, 0])
    count = Param('n', 3, 'count', low=1, high=8)
    with pytest.raises(ParameterError, match='integer'):
        count.validate(2.0)
    with pytest.raises(ValueError):  # a default outside its own range is a bug
        Param('x', 5.0, 'x', low=0.0, high=1.0)


def test_schema_validates_a_set_with_rules_and_names_the_nearest_parameter():
    schema = Schema('demo', (Param('low_m', 0.0, 'low', unit='m', low=0.0, high=1.0),
                             Param('high_m', 0.5, 'high', unit='m', low=0.0, high=1.0),
                             Param('frozen', 1, 'set at start', low=0, high=9,
                                   read_only=True)),
                    rules=(Rule(('low_m', 'high_m'), 'low_m < high_m',
                                quantities.ordered('low_m', 'high_m')),))
    assert schema.validate({'low_m': 0.1}) == {'low_m': 0.1, 'high_m': 0.5, 'frozen': 1}
    with pytest.raises(ParameterError, match=r'must be below high_m .*rule: low_m < high_m'):
        schema.validate({'low_m': 0.7})
    with pytest.raises(ParameterError, match="did you mean 'high_m'"):
        schema.validate({'hihg_m': 0.7})
    assert schema.validate_change({'frozen': 2}, schema.defaults()).endswith('read-only '
                                                                             '(set at start only)')
    assert schema.validate_change({'high_m': 0.9}, schema.defaults()) == ''
    assert 'low_m < high_m' in schema.markdown_table()
    with pytest.raises(ValueError, match='defaults break a rule'):
        Schema('bad', (Param('a', 1.0, 'a'), Param('b', 0.0, 'b')),
               rules=(Rule(('a', 'b'), 'a < b', quantities.ordered('a', 'b')),))


@pytest.mark.parametrize('schema', list(SCHEMAS.values()), ids=list(SCHEMAS))
def test_node_schemas_defaults_valid_and_documented(schema):
    assert schema.validate({}) == schema.defaults()
    suffix_units = {'_n_per_m': 'N/m', '_n_per_m_s': 'N/m/s', '_m': 'm', '_s': 's',
                    '_n': 'N', '_hz': 'Hz', '_a': 'A', '_pct': '%', '_rad': 'rad',
                    '_per_s': '1/s', '_m_per_n': 'm/N', '_m_s': 'm/s'}
    for p in schema:
        assert p.description, p.name
        if p.item_type in ('int', 'float'):
            suffix = max((s for s in suffix_units if p.name.endswith(s)), key=len,
                         default=None)
            if suffix:  # a name that says its unit declares it (docs, descriptors)
                assert p.unit == suffix_units[suffix], p.name


def test_misspelt_names_have_a_nearest_valid_one():
    assert PLANT_SCHEMA.nearest('ecentricity.amplitude_n') == 'eccentricity.amplitude_n'
    assert PLANT_SCHEMA.nearest('amplitude_n') == 'eccentricity.amplitude_n'
    assert CONTROLLER_SCHEMA.nearest('k_pff') == 'k_ppf'
    assert SCHEDULER_SCHEMA.nearest('guard_window') == 'guard_window_s'


def test_one_range_per_quantity_in_nodes_and_core():
    """The ranges the issue found in disagreement are the schema's, in node and core."""
    k_ppf = CONTROLLER_SCHEMA['k_ppf']
    assert (k_ppf.low, k_ppf.high) == (0.0, 50000.0)
    ChannelSettings(k_ppf=50000.0)
    with pytest.raises(ValueError, match='k_ppf'):
        ChannelSettings(k_ppf=50001.0)
    with pytest.raises(ValueError, match='filter_frequency_hz'):
        ChannelSettings(filter_frequency_hz=500.0)
    with pytest.raises(ValueError, match='force_limit_n'):
        ChannelSettings(force_limit_n=2000.0)
    for name in ('force_limit_n', 'nominal_gap_m'):
        plant, ctrl = PLANT_SCHEMA[name], CONTROLLER_SCHEMA[name]
        assert (plant.low, plant.high, plant.low_open) == (ctrl.low, ctrl.high, ctrl.low_open)
    gap = SCHEDULER_SCHEMA['magnet_nominal_gap_m']
    assert (gap.low, gap.high) == (PLANT_SCHEMA['nominal_gap_m'].low,
                                   PLANT_SCHEMA['nominal_gap_m'].high)
    for name in ('tension_min_n', 'tension_max_n'):
        for schema in (PLANT_SCHEMA, SCHEDULER_SCHEMA):
            assert (schema[name].low, schema[name].high) == TENSION_RANGE_N
    assert (PLANT_SCHEMA['strip.width_m'].low, PLANT_SCHEMA['strip.width_m'].high) == \
        (SCHEDULER_SCHEMA['width_m'].low, SCHEDULER_SCHEMA['width_m'].high)
    with pytest.raises(ValueError, match='margin'):
        ScheduleSettings(margin=0.005)
    with pytest.raises(ValueError, match='guard_excursion_limit_m|excursion_limit_m'):
        GuardSettings(excursion_limit_m=0.5)
    with pytest.raises(ValueError, match='eccentricity_amplitude_n'):
        RuntimeSettings().validated(eccentricity_amplitude_n=201.0)


def test_coil_check_uses_the_width_and_thickness_ranges():
    sched = GainSchedule(ScheduleSettings(rise_hold_s=0.0))
    assert sched.coil_params(1.5, 2e-3).width_m == 1.5
    for bad in ((10.0, 0.8e-3), (1.2, 0.05), (1.2, 1e-9), (0.5, 0.8e-3)):
        with pytest.raises(ValueError, match='coil'):
            sched.coil_params(*bad)
    with pytest.raises(ValueError, match='off the strip'):  # the fixed magnets at +-0.5 m
        sched.coil_params(0.9, 0.8e-3)


def test_tension_message_states_the_range_accepted():
    validate_tension(2.0e5)
    with pytest.raises(ValueError, match=r'20394 kgf'):
        validate_tension(2.0e5 + 1.0)


def test_check_number_is_the_one_checker():
    assert check_number('dt', 1, 0.0, 1.0, unit='s') == 1.0
    with pytest.raises(ParameterError, match=r'dt = 2 s is out of range: must be in '
                                              r'\[0, 1\] s'):
        check_number('dt', 2, 0.0, 1.0, unit='s')


def test_docs_tables_are_generated_from_the_schemas():
    docs = REPO / 'docs'
    assert stale(docs) == [], 'run: python -m strip_model.schema_docs docs'
    plant = (docs / 'plant.md').read_text()
    assert blocks(plant) == [('strip_sim', 'read-only'), ('strip_sim', 'dynamic')]
    # a change of the schema would be caught: a doctored table is stale
    doctored = plant.replace('(0, 1000] N', '[1, 1000] N', 1)
    assert doctored != plant and render(doctored) == plant


def test_schema_docs_check_exits_nonzero_on_a_stale_table(tmp_path):
    for name in ('plant.md', 'controller.md', 'scheduler.md', 'status.md'):
        text = (REPO / 'docs' / name).read_text()
        if name == 'controller.md':
            text = text.replace('[0, 50000] N/m', '[0, 1e6] N/m')
        (tmp_path / name).write_text(text)
    run = subprocess.run([sys.executable, '-m', 'strip_model.schema_docs', '--check',
                          str(tmp_path)], capture_output=True, text=True)
    assert run.returncode == 1 and 'controller.md' in run.stderr
    assert 'plant.md' not in run.stderr and 'status.md' not in run.stderr
    fix = subprocess.run([sys.executable, '-m', 'strip_model.schema_docs', str(tmp_path)],
                         capture_output=True, text=True)
    assert fix.returncode == 0 and 'updated' in fix.stdout
    assert stale(tmp_path) == []


@pytest.mark.parametrize('text, match', [
    ('parameters:\n  strip_sim:\n    ecentricity:\n      amplitude_n: 2.0\n',
     r"parameters\.strip_sim\.ecentricity\.amplitude_n: .*did you mean "
     r"'eccentricity\.amplitude_n'"),
    ('parameters:\n  strip_ppf_controller:\n    k_pff: 2000.0\n', "did you mean 'k_ppf'"),
    ('parameters:\n  gain_scheduler:\n    gaurd_enabled: false\n',
     "did you mean 'guard_enabled'"),
    ('parameters:\n  strip_scenario:\n    tension_period: 0.1\n',
     "did you mean 'tension_period_s'"),
    ('parameters:\n  strip_ppf_controller:\n    k_ppf: 60000.0\n', r'\[0, 50000\] N/m'),
    ('parameters:\n  strip_ppf_controller:\n    k_ppf: 1e6\n', 'write 1.0e6'),
    ('parameters:\n  gain_scheduler:\n    tension_min_n: 30000.0\n',
     'tension_min_n .* must be below tension_max_n'),
])
def test_line_config_refuses_misspelt_names_and_bad_values(tmp_path, text, match):
    path = tmp_path / 'line.yaml'
    path.write_text(text)
    with pytest.raises(ConfigError, match=match):
        load_config(path)


def test_line_config_writes_whole_numbers_of_double_parameters_as_floats(tmp_path):
    from strip_line.config import node_specs
    path = tmp_path / 'line.yaml'
    path.write_text('parameters:\n  strip_ppf_controller:\n    k_int: 5000\n'
                    '  strip_sim:\n    sensor:\n      offset_m: [0, 0, 0, 0, 0]\n')
    specs = node_specs(load_config(path), 'lockstep', 'scenario.yaml')
    ctrl = next(s for s in specs if s.kind == 'strip_ppf_controller')
    plant = next(s for s in specs if s.kind == 'strip_sim')
    assert isinstance(ctrl.parameters['k_int'], float)
    assert all(isinstance(v, float) for v in plant.parameters['sensor.offset_m'])


def test_strip_parameters_default_is_inside_the_line_ranges():
    p = StripParameters()
    assert PLANT_SCHEMA.check('strip.width_m', p.width_m) == p.width_m
    assert PLANT_SCHEMA.check('strip.thickness_m', p.thickness_m) == p.thickness_m
    with pytest.raises(ParameterError, match='outer magnets'):
        PLANT_SCHEMA.validate({'strip.width_m': 0.9})


def test_status_keys_import_without_rclpy():
    code = ('import sys; from strip_ros_common import status_keys as k; '
            "assert 'rclpy' not in sys.modules; print(len(k.keys_of(k.Plant)))")
    run = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert int(run.stdout) >= 25


def test_monitor_reads_the_keys_the_nodes_publish():
    """The monitor takes the scheduler's K_crit and the channels' k_ppf by the published
    keys (status_keys), and ignores the plant's own /diagnostics copy."""
    from types import SimpleNamespace

    from strip_line.monitor import LineMonitor
    from strip_ros_common.status_keys import Controller, Plant, Scheduler

    class FakeNode:
        def create_subscription(self, *args, **kwargs):
            return None

    def status(name, hardware_id, level, values, message=''):
        kv = [SimpleNamespace(key=k, value=str(v)) for k, v in values.items()]
        return SimpleNamespace(name=name, hardware_id=hardware_id, level=bytes([level]),
                               message=message, values=kv)

    mon = LineMonitor(FakeNode())
    mon._on_diag(SimpleNamespace(status=[
        status('gain_scheduler', Scheduler.HARDWARE_ID, 0,
               {Scheduler.K_CRIT: 2499.7, Scheduler.K_APPLIED: 1999.8}),
        status('strip_ppf_controller: channel 1', 'actuator_1', 1,
               {Controller.K_PPF: 1999.8}, 'output saturated'),
        status(Plant.NAME, Plant.HARDWARE_ID, 2, {Plant.TENSION_N: 5884.0}, 'contact'),
    ]))
    assert mon.k_crit_scheduler == 2499.7
    assert mon.k_ppf == {'strip_ppf_controller: channel 1': 1999.8}
    assert list(mon.faults) == ['strip_ppf_controller: channel 1']


def test_strip_status_parameters_are_checked_by_the_launcher(tmp_path):
    """Issue 9: strip_status has a schema, so a line configuration's misspelt or bad
    strip_status parameter is refused before anything starts."""
    bad = tmp_path / 'line.yaml'
    bad.write_text('parameters:\n  strip_status: {window: 2.0}\n')
    from strip_line.config import ConfigError, load_config
    with pytest.raises(ConfigError, match="did you mean 'window_s'"):
        load_config(bad)
    bad.write_text('parameters:\n  strip_status: {publish_period_s: 0.0}\n')
    with pytest.raises(ConfigError, match='publish_period_s'):
        load_config(bad)
    good = tmp_path / 'good.yaml'
    good.write_text('parameters:\n  strip_status: {window_s: 2.0}\n')
    assert load_config(good)['parameters']['strip_status']['window_s'] == 2.0
