"""Scenario timelines, line configuration, status line and the process manager (no ROS)."""

import signal
import sys
import textwrap
import time

import pytest
import yaml
from strip_line.config import (
    ConfigError,
    default_scenario_path,
    load_config,
    nest,
    node_specs,
    params_file_text,
)
from strip_line.monitor import format_status
from strip_line.process import Child, ProcessManager
from strip_line.scenario import ScenarioError, load_scenario, parse_scenario

KGF = 9.80665


def test_tension_steps_and_ramps():
    sc = parse_scenario({'duration_s': 20, 'initial_tension_kgf': 600, 'events': [
        {'at_s': 2.0, 'tension_kgf': 800, 'ramp_s': 2.0},
        {'at_s': 6.0, 'tension_kgf': 1300},
        {'at_s': 10.0, 'tension_n': 600 * KGF, 'ramp_s': 4.0}]})
    assert sc.tension_at(0.0) == pytest.approx(600 * KGF)
    assert sc.tension_at(1.999) == pytest.approx(600 * KGF)
    assert sc.tension_at(3.0) == pytest.approx(700 * KGF)
    assert sc.tension_at(5.0) == pytest.approx(800 * KGF)
    assert sc.tension_at(6.0) == pytest.approx(1300 * KGF)
    assert sc.tension_at(12.0) == pytest.approx(950 * KGF)
    assert sc.tension_at(19.0) == pytest.approx(600 * KGF)
    assert sc.ramping(3.0) and not sc.ramping(7.0)


def test_parameter_actions_and_logs_are_due_once():
    sc = parse_scenario({'duration_s': 10, 'events': [
        {'at_s': 0.0, 'set': {'plant': {'eccentricity.enabled': True}}},
        {'at_s': 5.0, 'set': {'controllers': {'k_int': 0}, '/other': {'x': [1, 2.5]}},
         'log': 'flatness off'}]})
    assert [a.target for a in sc.actions_between(-1.0, 0.0)] == ['plant']
    due = sc.actions_between(4.9, 5.0)
    assert [a.target for a in due] == ['controllers', '/other']
    assert due[1].parameters == {'x': [1.0, 2.5]}
    assert sc.actions_between(5.0, 10.0) == []
    assert sc.logs_between(0.0, 5.0) == [(5.0, 'flatness off')]


def test_command_events_call_operator_services_in_order():
    sc = parse_scenario({'duration_s': 10, 'events': [
        {'at_s': 2.0, 'command': {'controllers': {'set_vibration_control': False,
                                                  'set_flatness_control': False}},
         'log': 'control off'},
        {'at_s': 4.0, 'command': {'controllers': ['reset_faults'],
                                  'scheduler': {'reset_guard': None}}},
        {'at_s': 6.0, 'command': {'/strip_ppf_controller_3': {'set_vibration_control': True}}}]})
    first = sc.commands_between(-1.0, 2.0)
    assert [(c.target, c.call, c.service_type) for c in first] == [
        ('controllers', 'set_vibration_control(false)', 'SetBool'),
        ('controllers', 'set_flatness_control(false)', 'SetBool')]
    assert [(c.target, c.name, c.value) for c in sc.commands_between(2.0, 4.0)] == [
        ('controllers', 'reset_faults', None), ('scheduler', 'reset_guard', None)]
    assert sc.commands_between(4.0, 10.0)[0].call == 'set_vibration_control(true)'
    assert sc.actions == () and sc.logs == ((2.0, 'control off'),)


@pytest.mark.parametrize('data, match', [
    ({'duration_s': 5, 'events': [{'at_s': 1, 'command': {'pump': ['reset_faults']}}]},
     'command target'),
    ({'duration_s': 5, 'events': [{'at_s': 1, 'command': {'controllers': ['explode']}}]},
     "unknown command 'explode'"),
    ({'duration_s': 5, 'events': [{'at_s': 1, 'command': {
        'controllers': {'set_vibration_control': 'off'}}}]}, 'needs true or false'),
    ({'duration_s': 5, 'events': [{'at_s': 1, 'command': {
        'controllers': {'reset_faults': True}}}]}, 'is a Trigger'),
    ({'duration_s': 5, 'events': [{'at_s': 1, 'command': {'controllers': []}}]},
     'must be a list of Trigger'),
    ({'duration_s': 5, 'events': [{'at_s': 1, 'command': 'off'}]}, 'map targets'),
    ({'duration_s': 'five'}, 'duration_s must be a number'),
    ({'duration_s': 5, 'events': [{'at_s': 1, 'tension_kgf': True}]}, 'must be a number'),
])
def test_bad_command_events_name_the_event_and_field(data, match):
    with pytest.raises(ScenarioError, match=match):
        parse_scenario(data, 'test.yaml')


@pytest.mark.parametrize('data, match', [
    ({'events': []}, 'duration_s is required'),
    ({'duration_s': -1}, 'duration_s'),
    ({'duration_s': 5, 'events': [{'at_s': 6, 'log': 'x'}]}, 'at_s'),
    ({'duration_s': 5, 'events': [{'at_s': 2, 'log': 'x'}, {'at_s': 1, 'log': 'y'}]},
     'time order'),
    ({'duration_s': 5, 'events': [{'at_s': 1, 'tension_kgf': -600}]}, 'tension_kgf'),
    ({'duration_s': 5, 'events': [{'at_s': 1, 'tension_kgf': float('nan')}]}, 'tension_kgf'),
    ({'duration_s': 5, 'events': [{'at_s': 1, 'tension_kgf': 800, 'ramp_s': 3},
                                  {'at_s': 2, 'tension_kgf': 900}]}, 'during the ramp'),
    ({'duration_s': 5, 'events': [{'at_s': 1, 'set': {'pump': {'x': 1}}}]}, 'set target'),
    ({'duration_s': 5, 'events': [{'at_s': 1, 'set': {'plant': {'x': None}}}]}, 'plant.x'),
    ({'duration_s': 5, 'events': [{'at_s': 1, 'speed': 3}]}, 'unknown key'),
    ({'duration_s': 5, 'events': [{'at_s': 1}]}, 'does nothing'),
    ({'duration_s': 5, 'events': [{'at_s': 1, 'ramp_s': 2}]}, 'ramp_s needs'),
])
def test_bad_scenarios_name_the_event_and_field(data, match):
    with pytest.raises(ScenarioError, match=match):
        parse_scenario(data, 'test.yaml')


def test_scenario_files(tmp_path):
    sc = load_scenario(default_scenario_path())
    assert 30 <= sc.duration_s <= 120
    kgf = sorted({round(s.end_n / KGF) for s in sc.segments})
    assert kgf == [600, 800, 1300]
    targets = {a.target for a in sc.actions}
    assert 'plant' in targets
    # control off and on by the operator's commands (no longer the scheduler's margin)
    calls = [(c.at_s, c.target, c.call) for c in sc.commands]
    off = [t for t, target, call in calls if call == 'set_vibration_control(false)']
    on = [t for t, target, call in calls if call == 'set_vibration_control(true)']
    assert off and on and off[0] < on[0]
    assert not any('margin' in a.parameters for a in sc.actions)
    bad = tmp_path / 'bad.yaml'
    bad.write_text('duration_s: [1, 2\n')
    with pytest.raises(ScenarioError, match='not valid YAML'):
        load_scenario(bad)
    with pytest.raises(ScenarioError, match='cannot read'):
        load_scenario(tmp_path / 'missing.yaml')


def test_config_merges_over_the_default_and_generates_one_params_file(tmp_path):
    user = tmp_path / 'line.yaml'
    user.write_text(textwrap.dedent("""
        line: {controllers: per_channel, channels: [1, 3]}
        parameters:
          strip_sim: {eccentricity: {amplitude_n: 2.0}}
    """))
    cfg = load_config(user)
    assert cfg['line']['record'] is True  # from the default
    specs = node_specs(cfg, 'realtime', '/x/s.yaml')
    names = [s.name for s in specs]
    assert names == ['strip_sim', 'strip_ppf_controller_1', 'strip_ppf_controller_3',
                     'gain_scheduler', 'strip_status', 'strip_opcua', 'strip_scenario']
    doc = yaml.safe_load(params_file_text(specs))
    assert doc['/strip_status']['ros__parameters']['channels'] == [1, 3]
    opcua = doc['/strip_opcua']['ros__parameters']
    assert opcua['controller_nodes'] == ['/strip_ppf_controller_1', '/strip_ppf_controller_3']
    assert opcua['tension_source'] == 'scenario' and opcua['port'] == 4840
    assert opcua['tension_min_n'] == 3922.66   # SetStripData: the scheduler's range
    assert doc['/strip_scenario']['ros__parameters']['publish_tension'] is True
    plant = doc['/strip_sim']['ros__parameters']
    assert plant['mode'] == 'realtime' and plant['use_sim_time'] is False
    assert plant['eccentricity'] == {'enabled': True, 'amplitude_n': 2.0, 'frequency_hz': 5.0}
    assert plant['lockstep']['channels'] == [1, 3]
    assert doc['/strip_ppf_controller_3']['ros__parameters']['channel'] == 3
    assert doc['/gain_scheduler']['ros__parameters']['controller_nodes'] == [
        '/strip_ppf_controller_1', '/strip_ppf_controller_3']
    assert '&' not in params_file_text(specs)  # no YAML anchors for the ROS parser
    assert nest({'a.b': 1, 'a.c': 2, 'd': 3}) == {'a': {'b': 1, 'c': 2}, 'd': 3}


def test_tension_source_opcua_leaves_the_tension_to_the_opcua_server(tmp_path):
    user = tmp_path / 'line.yaml'
    user.write_text('line: {tension_source: opcua}\n')
    doc = yaml.safe_load(params_file_text(node_specs(load_config(user), 'lockstep', '/s.yaml')))
    assert doc['/strip_opcua']['ros__parameters']['tension_source'] == 'opcua'
    assert doc['/strip_scenario']['ros__parameters']['publish_tension'] is False
    assert doc['/strip_sim']['ros__parameters']['tension_reading']['publish'] is False
    bad = tmp_path / 'bad.yaml'
    bad.write_text('line: {tension_source: plc}\n')
    with pytest.raises(ConfigError, match='tension_source'):
        load_config(bad)
    off = tmp_path / 'off.yaml'
    off.write_text('line: {opcua: false, status: false}\n')
    names = [s.name for s in node_specs(load_config(off), 'lockstep', '/s.yaml')]
    assert 'strip_opcua' not in names and 'strip_status' not in names


@pytest.mark.parametrize('text, match', [
    ('line: {clock: fast}', 'line.clock'),
    ('line: {controllers: many}', 'line.controllers'),
    ('line: {status_period_s: -1}', 'status_period_s'),
    ('line: {channels: [1, 1]}', 'channels'),
    ('line: {colour: red}', 'unknown line.colour'),
    ('parameters: {strip_pump: {}}', 'unknown parameters.strip_pump'),
    ('lines: {}', 'unknown top-level'),
    ('line: [1, 2', 'not valid YAML'),
])
def test_bad_configs_are_rejected(tmp_path, text, match):
    path = tmp_path / 'c.yaml'
    path.write_text(text)
    with pytest.raises(ConfigError, match=match):
        load_config(path)


def test_status_line():
    plant = {'sim_time_s': '12.04', 'realtime_factor': '2.1', 'tension_kgf': '800.2',
             'k_crit_ideal_n_per_m': '3267.5', 'k_crit_true_n_per_m': '2704.2',
             'vibration_rms_m': '1.23e-05'}
    line = format_status(plant, [2612.0] * 5, 3265.0, [])
    assert 't=   12.0 s' in line and 'T=  800 kgf' in line and 'K_PPF= 2612' in line
    assert 'K_crit=3265 (plant 2704)' in line and 'vib=  12.3 um' in line
    assert line.endswith('faults: none')
    line = format_status(None, [], None, ['a', 'b', 'c', 'd'])
    assert 'waiting for the plant' in line and 'faults: a; b; +2 more' in line


# A child inherits an ignored or blocked SIGINT from the test process (seen in the full
# suite): each child takes the default KeyboardInterrupt handler first, as a fresh
# interactive start would give it.
_SIGINT_DEFAULT = ('import signal as _s\n_s.signal(_s.SIGINT, _s.default_int_handler)\n'
                   '_s.pthread_sigmask(_s.SIG_UNBLOCK, {_s.SIGINT})\n')


def _child(tmp_path, name, code):
    return Child(name, [sys.executable, '-c', _SIGINT_DEFAULT + code],
                 tmp_path / f'{name}.log', ready_line='ready')


def test_process_manager_escalates_and_reaps(tmp_path):
    pm = ProcessManager(stop_timeout_s=0.5)
    polite = ('import time, sys\ntry:\n    print("ready", flush=True)\n    time.sleep(60)\n'
              'except KeyboardInterrupt:\n    sys.exit(0)\n')
    stubborn = ('import signal, time\nsignal.signal(signal.SIGINT, signal.SIG_IGN)\n'
                'signal.signal(signal.SIGTERM, signal.SIG_IGN)\nprint("ready", flush=True)\n'
                'time.sleep(60)\n')
    pm.start(_child(tmp_path, 'polite', polite), ready_timeout_s=20)
    pm.start(_child(tmp_path, 'stubborn', stubborn), ready_timeout_s=20)
    t0 = time.monotonic()
    codes = pm.stop_all()
    assert codes == {'polite': 0, 'stubborn': -signal.SIGKILL}
    assert time.monotonic() - t0 < 10
    assert all(c.poll() is not None for c in pm.children)
    assert 'ready' in (tmp_path / 'polite.log').read_text()


def test_process_manager_stops_the_recorder_last(tmp_path):
    """The recorder gets its stop signal only once the others have exited."""
    pm = ProcessManager(stop_timeout_s=2.0)
    marker = tmp_path / 'node-alive'
    # "ready" is printed inside the try: a SIGINT right after it must reach the handler
    node = (f'import time, sys, pathlib\np = pathlib.Path({str(marker)!r})\np.touch()\n'
            'try:\n    print("ready", flush=True)\n    time.sleep(60)\n'
            'except KeyboardInterrupt:\n    time.sleep(0.3)\n    p.unlink()\n    sys.exit(0)\n')
    recorder = (f'import time, sys, pathlib\np = pathlib.Path({str(marker)!r})\n'
                'try:\n    print("ready", flush=True)\n    time.sleep(60)\n'
                'except KeyboardInterrupt:\n'
                '    print("node alive at stop:", p.exists(), flush=True)\n    sys.exit(0)\n')
    pm.start(_child(tmp_path, 'rec', recorder), ready_timeout_s=20)
    pm.start(_child(tmp_path, 'node', node), ready_timeout_s=20)
    assert marker.exists()
    assert pm.stop_all(last=('rec',)) == {'rec': 0, 'node': 0}
    assert 'node alive at stop: False' in (tmp_path / 'rec.log').read_text()


def test_process_manager_reports_a_child_that_dies(tmp_path):
    pm = ProcessManager(stop_timeout_s=0.5)
    pm.start(_child(tmp_path, 'short', 'print("ready", flush=True)\nraise SystemExit(3)'))
    deadline = time.monotonic() + 20
    while not pm.exited() and time.monotonic() < deadline:
        time.sleep(0.02)
    assert [c.name for c in pm.exited()] == ['short'] and pm.exited()[0].poll() == 3
    pm.stop_all()
    with pytest.raises(RuntimeError, match='exited with code 3 while starting'):
        ProcessManager().start(_child(tmp_path, 'dies', 'raise SystemExit(3)'),
                               ready_timeout_s=20)


def test_cli_usage_errors_are_one_line_and_exit_2(tmp_path, capsys):
    from strip_line.cli import main
    bad = tmp_path / 'bad.yaml'
    bad.write_text('line: {clock: sometimes}\n')
    assert main(['run', '--config', str(bad), '--no-record']) == 2
    err = capsys.readouterr().err
    assert err.count('\n') == 1 and 'line.clock' in err and 'Traceback' not in err
    assert main(['run', '--scenario', str(tmp_path / 'none.yaml'), '--no-record']) == 2
    assert 'cannot read scenario' in capsys.readouterr().err
    assert main(['check-scenario', str(default_scenario_path())]) == 0
    assert main(['show-config', '--realtime']) == 0
    assert 'mode: realtime' in capsys.readouterr().out


def test_realtime_scheduling_prefixes(monkeypatch, capsys):
    """SCHED_FIFO for the loop (plant, controllers) only; a warning and none where
    chrt is refused; nothing for priority 0."""
    from strip_line import cli
    monkeypatch.setattr(cli.shutil, 'which', lambda name: '/usr/bin/chrt')
    ran = []

    def permitted(returncode):
        def run(argv, **kwargs):
            ran.append(argv)
            return type('Done', (), {'returncode': returncode})()
        return run

    monkeypatch.setattr(cli.subprocess, 'run', permitted(0))
    prefixes = cli._fifo_prefixes(50)
    assert ran[-1] == ['/usr/bin/chrt', '-f', '50', 'true']
    assert prefixes['strip_sim'] == prefixes['strip_ppf_controller'] == \
        ['/usr/bin/chrt', '-f', '50']
    assert set(prefixes) == {'strip_sim', 'strip_ppf_controller'}
    monkeypatch.setattr(cli.subprocess, 'run', permitted(1))
    capsys.readouterr()
    monkeypatch.setattr(cli.resource, 'getrlimit', lambda which: (0, 0))
    assert cli._fifo_prefixes(50) == {}
    out = capsys.readouterr().out  # the limit the user has and how to raise it
    assert 'not permitted' in out and 'rtprio limit of at least 50, here 0' in out, out
    assert 'docs/deploy.md "Real time without root"' in out, out
    monkeypatch.setattr(cli.resource, 'getrlimit',
                        lambda which: (cli.resource.RLIM_INFINITY,) * 2)
    assert cli._fifo_prefixes(50) == {}
    assert 'here unlimited' in capsys.readouterr().out
    assert cli._fifo_prefixes(0) == {}
    assert load_config(None)['line']['fifo_priority'] == 50


def test_start_parameters_are_merged_over_the_config():
    from strip_line.config import ConfigError, load_config, with_start_parameters
    sc = parse_scenario({'duration_s': 5, 'parameters': {'gain_scheduler': {'margin': 0.01}},
                         'events': [{'at_s': 1.0, 'log': 'x'}]})
    cfg = with_start_parameters(load_config(), sc.start_parameters, 'sc.yaml')
    assert cfg['parameters']['gain_scheduler']['margin'] == 0.01
    assert cfg['parameters']['gain_scheduler']['tension_min_n'] == \
        load_config()['parameters']['gain_scheduler']['tension_min_n']
    with pytest.raises(ConfigError, match='sc.yaml: unknown parameters.bogus'):
        with_start_parameters(load_config(), {'bogus': {'a': 1}}, 'sc.yaml')
    with pytest.raises(ScenarioError, match='parameters must map'):
        parse_scenario({'duration_s': 5, 'parameters': {'strip_sim': 3}})


def test_a_tension_reading_fault_is_a_plant_parameter_and_null_ends_it():
    from strip_line.scenario import READING_PARAMETER
    sc = parse_scenario({'duration_s': 30, 'initial_tension_kgf': 600, 'events': [
        {'at_s': 5.0, 'tension_reading_kgf': 1300, 'log': 'meter fault'},
        {'at_s': 15.0, 'tension_reading_kgf': None},
        {'at_s': 20.0, 'tension_reading_n': 7000.0, 'tension_kgf': 800}]})
    assert [(a.at_s, a.target, a.parameters) for a in sc.actions] == [
        (5.0, 'plant', {READING_PARAMETER: pytest.approx(1300 * KGF)}),
        (15.0, 'plant', {READING_PARAMETER: 0.0}),
        (20.0, 'plant', {READING_PARAMETER: 7000.0})]
    assert sc.tension_at(10.0) == pytest.approx(600 * KGF)  # the true tension is unchanged
    assert sc.tension_at(21.0) == pytest.approx(800 * KGF)


@pytest.mark.parametrize('event, match', [
    ({'at_s': 1, 'tension_reading_kgf': -5}, 'tension_reading_kgf'),
    ({'at_s': 1, 'tension_reading_kgf': 'high'}, 'tension_reading_kgf'),
    ({'at_s': 1, 'tension_reading_kgf': 900, 'tension_reading_n': 9000}, 'not both'),
])
def test_bad_tension_reading_events_are_refused(event, match):
    with pytest.raises(ScenarioError, match=match):
        parse_scenario({'duration_s': 5, 'events': [event]})


def test_command_queue_sends_one_at_a_time_per_node_and_counts_refusals():
    from strip_model.scenario import CommandAction, CommandQueue
    off = CommandAction(36.0, 'controllers', 'set_vibration_control', False)
    flat = CommandAction(36.0, 'controllers', 'set_flatness_control', False)
    guard = CommandAction(36.0, 'scheduler', 'reset_guard')
    q = CommandQueue(timeout_s=10.0)
    for cmd, node in ((off, '/c1'), (flat, '/c1'), (off, '/c2'), (guard, '/gs')):
        q.add(cmd, node, now_s=0.0)
    send, errors = q.due(1.0, lambda node, cmd: node != '/gs')
    assert send == [('/c1', off), ('/c2', off)] and errors == []
    assert q.due(2.0, lambda node, cmd: True) == ([('/gs', guard)], [])  # c1, c2 busy
    assert q.answered('/c1', True, 'vibration control off') == \
        't=36 s: /c1 set_vibration_control(false): vibration control off'
    assert q.due(3.0, lambda node, cmd: True) == ([('/c1', flat)], [])  # the next, in order
    assert 'refused set_flatness_control(false): no' in q.answered('/c1', False, 'no')
    q.answered('/c2', True, 'ok')
    q.answered('/gs', True, 'guard was not tripped')
    assert not q and q.rejected == 1
    q.add(guard, '/missing', now_s=0.0)
    assert q.due(5.0, lambda node, cmd: False) == ([], [])
    send, errors = q.due(11.0, lambda node, cmd: False)
    assert send == [] and 'not reachable' in errors[0] and q.rejected == 2 and not q
