"""The OPC UA methods' logic without ROS (strip_opcua.commands): the command services each
method calls and in what order, the roll-back of a refused switch, the reset targets, the
named recording, SetStripData's checks and what it publishes; the trend rings."""

import asyncio
import math
import re

import numpy as np
import pytest

from strip_opcua import model
from strip_opcua.commands import (
    STRIP_DATA_TOPICS,
    CommandError,
    OperatorCommands,
    TrendRings,
    server_health,
)
from strip_opcua.parameters import PARAMETERS
from strip_ros_common.status_keys import Plant as PlantKeys
from strip_ros_common.status_keys import alarm_status_name

CONTROLLERS = ['/strip_ppf_controller_a', '/strip_ppf_controller_b']


class FakeServices:
    """The injected service call: records (kind, service, fields, required) and answers
    from ``answers`` (service: answer, or a list of answers taken in turn); a service in
    ``missing`` is not there; any other accepts."""

    def __init__(self, answers=None, missing=()):
        self.calls, self.answers, self.missing = [], dict(answers or {}), set(missing)

    async def __call__(self, kind, service, fields, required=True):
        self.calls.append((kind, service, fields, required))
        await asyncio.sleep(0)  # a real call yields to the event loop
        if service in self.missing:
            if not required:
                return None
            raise CommandError('BadNotConnected', f'service {service} not available')
        answer = self.answers.get(service)
        if isinstance(answer, list):
            answer = answer.pop(0)
        if answer is not None:
            return answer
        return [(True, '')] if kind == 'SetParameters' else (True, f'{service}: done')

    def services(self):
        return [(kind, service) for kind, service, _, _ in self.calls]


def make(answers=None, missing=(), status=None, topics=STRIP_DATA_TOPICS, **overrides):
    """(OperatorCommands over the default parameters with two controller nodes, the fake
    services, the published [(topic, value)], the log lines)."""
    p = {name: default for name, (default, _) in PARAMETERS.items()}
    p.update(controller_nodes=CONTROLLERS, **overrides)
    services, published, logged = FakeServices(answers, missing), [], []
    publish = {topic: (lambda value, topic=topic: published.append((topic, value)))
               for topic in topics}
    commands = OperatorCommands(p, services, publish, lambda: status, logged.append)
    return commands, services, published, logged


def run(commands, name, *args):
    return asyncio.run(commands.call(name, *args))


def refusal(commands, name, *args) -> CommandError:
    with pytest.raises(CommandError) as refused:
        run(commands, name, *args)
    return refused.value


def contact_status(active='true'):
    return {'line': {'state': 'running', '_level': 2, '_message': 'contact'},
            alarm_status_name(PlantKeys.NAME): {
                'source': PlantKeys.NAME, 'active': active, 'acknowledged': 'false',
                '_level': 2,
                '_message': 'contact fault: channel 3 touched the upper magnet at t=4.200 s'},
            alarm_status_name('strip_ppf_controller_a: channel 2'): {
                'source': 'strip_ppf_controller_a: channel 2', 'active': 'true',
                '_level': 2, '_message': 'input timeout'}}


# --- every method's service sequence ----------------------------------------------------
@pytest.mark.parametrize('method, service', [('SetVibrationControl', 'set_vibration_control'),
                                             ('SetFlatnessControl', 'set_flatness_control')])
@pytest.mark.parametrize('on', [True, False])
def test_switches_call_every_controller_in_order(method, service, on):
    commands, services, _, logged = make()
    text = run(commands, method, on)
    assert services.calls == [('SetBool', f'{n}/{service}', {'data': on}, True)
                              for n in CONTROLLERS]
    assert text == '; '.join(f'{n}: {n}/{service}: done' for n in CONTROLLERS)
    assert commands.last_command == f'{method}({on},)'
    assert logged == [f'OPC UA command {method}({on},)']


def test_acknowledge_alarms_calls_the_status_node():
    commands, services, _, _ = make(status_node='/line_status')
    assert run(commands, 'AcknowledgeAlarms') == '/line_status/acknowledge_alarms: done'
    assert services.calls == [('Trigger', '/line_status/acknowledge_alarms', {}, True)]
    commands, _, _, _ = make(answers={'/strip_status/acknowledge_alarms': (
        False, 'status node not running')})
    refused = refusal(commands, 'AcknowledgeAlarms')
    assert (refused.code, refused.reason) == ('BadInvalidState', 'status node not running')


def test_named_recording_sets_the_name_then_starts_and_stops():
    commands, services, _, _ = make(recorder_node='/rec')
    assert run(commands, 'StartRecording', 'coil_4711') == '/rec/start_named_recording: done'
    assert run(commands, 'StopRecording') == '/rec/stop_named_recording: done'
    assert services.calls == [
        ('SetParameters', '/rec/set_parameters',
         {'parameters': {'named_recording_name': 'coil_4711'}}, True),
        ('Trigger', '/rec/start_named_recording', {}, True),
        ('Trigger', '/rec/stop_named_recording', {}, True)]


def test_set_strip_data_publishes_coil_tension_and_speed_and_calls_nothing():
    commands, services, published, logged = make(tension_source='opcua')
    text = run(commands, 'SetStripData', 1.2, 0.8e-3, 5884, 2.0)
    assert text == 'strip 1.2 m x 0.8 mm, tension 5884.0 N, line speed 2 m/s'
    assert services.calls == []
    assert published == [('coil', [1.2, 0.0008]), ('tension', 5884.0),
                         ('tension_true', 5884.0), ('line_speed', 2.0)]
    assert all(type(v) is float for _, v in published[1:])  # an Int32 argument as a Double
    assert logged[-1] == f'SetStripData: {text}'
    # a line without a simulated plant has no true tension to publish
    commands, _, published, _ = make(tension_source='opcua',
                                     topics=('coil', 'tension', 'line_speed'))
    run(commands, 'SetStripData', 1.2, 0.8e-3, 5884.0, 2.0)
    assert [topic for topic, _ in published] == ['coil', 'tension', 'line_speed']


def test_every_service_a_method_calls_is_made_at_start():
    commands, services, _, _ = make(recorder_node='/rec',
                                    status=contact_status())
    for method, args in [('SetVibrationControl', (True,)), ('SetFlatnessControl', (False,)),
                         ('AcknowledgeAlarms', ()), ('ResetFaults', ()),
                         ('StartRecording', ('coil_1',)), ('StopRecording', ())]:
        run(commands, method, *args)
    called = set(services.services())
    assert called == set(commands.services())  # all of them, nothing more
    assert len(commands.services()) == 3 * len(CONTROLLERS) + 6
    assert not {s for _, s in make(recorder_node='', scheduler_node='')[0].services()} & {
        '/gain_scheduler/reset_guard', '/strip_bag_recorder/set_parameters'}


# --- a refused switch changes nothing ----------------------------------------------------
def test_a_refusal_by_the_second_controller_switches_the_first_back():
    b = CONTROLLERS[1]
    reason = ('channel 4: sensor faulted (gap out of range): vibration control not switched '
              'on (clear the fault and call reset_faults first)')
    commands, services, _, _ = make(answers={f'{b}/set_vibration_control': (False, reason)})
    refused = refusal(commands, 'SetVibrationControl', True)
    assert refused.code == 'BadInvalidState'
    assert refused.reason == f'{b}: {reason} (1 node(s) switched back)'
    a_service = f'{CONTROLLERS[0]}/set_vibration_control'
    assert services.calls == [('SetBool', a_service, {'data': True}, True),
                              ('SetBool', f'{b}/set_vibration_control', {'data': True}, True),
                              ('SetBool', a_service, {'data': False}, True)]


def test_a_controller_that_was_already_there_is_not_switched_back():
    a, b = CONTROLLERS
    commands, services, _, _ = make(answers={
        f'{a}/set_flatness_control': (True, 'flatness control already off: channels [1, 2]'),
        f'{b}/set_flatness_control': (False, 'not now')})
    refused = refusal(commands, 'SetFlatnessControl', False)
    assert refused.reason == f'{b}: not now'  # no "switched back"
    assert len(services.calls) == 2
    # the first controller refusing: nobody else is asked
    commands, services, _, _ = make(answers={f'{a}/set_flatness_control': (False, 'no')})
    assert refusal(commands, 'SetFlatnessControl', True).reason == f'{a}: no'
    assert services.services() == [('SetBool', f'{a}/set_flatness_control')]


def test_a_missing_controller_service_is_refused_with_its_status():
    b = CONTROLLERS[1]
    commands, services, _, _ = make(missing={f'{b}/set_vibration_control'})
    assert refusal(commands, 'SetVibrationControl', True).code == 'BadNotConnected'


# --- ResetFaults -----------------------------------------------------------------------
def test_reset_faults_without_a_latched_contact_leaves_the_plant_alone():
    for status in (None, contact_status(active='false')):
        commands, services, _, _ = make(status=status)
        text = run(commands, 'ResetFaults')
        targets = ['/gain_scheduler/reset_guard'] + [f'{n}/reset_faults' for n in CONTROLLERS]
        assert services.calls == [('Trigger', t, {}, False) for t in targets]
        assert text == '; '.join(f'{t}: {t}: done' for t in targets)


def test_reset_faults_with_a_latched_contact_resets_the_plant_first():
    commands, services, _, _ = make(status=contact_status())
    run(commands, 'ResetFaults')
    assert services.services()[0] == ('Trigger', '/strip_sim/reset')
    assert [s for _, s in services.services()[1:]] == ['/gain_scheduler/reset_guard'] + [
        f'{n}/reset_faults' for n in CONTROLLERS]
    # a latched fault of another source (not the plant) is not a contact
    status = contact_status()
    status[alarm_status_name(PlantKeys.NAME)]['source'] = 'strip_ppf_controller_a: channel 3'
    commands, services, _, _ = make(status=status, scheduler_node='')
    assert services.services() == [] and commands.reset_targets() == [
        f'{n}/reset_faults' for n in CONTROLLERS]


def test_reset_faults_skips_absent_services_and_reports_refusals():
    a, b = CONTROLLERS
    commands, _, _, _ = make(missing={'/gain_scheduler/reset_guard', f'{a}/reset_faults'})
    assert run(commands, 'ResetFaults') == f'{b}/reset_faults: {b}/reset_faults: done'
    commands, _, _, _ = make(missing={t for t in make()[0].reset_targets()})
    assert run(commands, 'ResetFaults') == 'no latched fault to reset'
    commands, services, _, _ = make(answers={f'{a}/reset_faults': (
        False, 'channel 1: data still bad, nothing reset')})
    refused = refusal(commands, 'ResetFaults')
    assert refused.code == 'BadInvalidState'
    assert refused.reason == f'{a}/reset_faults: channel 1: data still bad, nothing reset'
    assert len(services.calls) == 3  # every target asked, the refusal named


# --- StartRecording / StopRecording ------------------------------------------------------
def test_start_recording_with_a_bad_name_starts_nothing():
    reason = ('a recording name is a plain folder name of letters, digits, ., _ and -, '
              "got 'coil 4711'")
    commands, services, _, _ = make(answers={'/strip_bag_recorder/set_parameters': [
        [(False, reason)], []]})
    refused = refusal(commands, 'StartRecording', 'coil 4711')
    assert (refused.code, refused.reason) == ('BadInvalidArgument',
                                              f'the recorder refused the name: {reason}')
    refused = refusal(commands, 'StartRecording', 'coil_1')  # an answer without results
    assert refused.reason == 'the recorder refused the name: ?'
    for args in [(), (4711,), ('a', 'b')]:
        assert refusal(commands, 'StartRecording', *args).code == 'BadTypeMismatch'
    assert [s for _, s in services.services()] == ['/strip_bag_recorder/set_parameters'] * 2


def test_recorder_refusals_and_no_recorder():
    rec = '/strip_bag_recorder'
    commands, services, _, _ = make(answers={
        f'{rec}/start_named_recording': (False, "the named recording 'coil_1' is open: "
                                                'stop it first'),
        f'{rec}/stop_named_recording': (False, 'no named recording is open')})
    refused = refusal(commands, 'StartRecording', 'coil_2')
    assert refused.code == 'BadInvalidState' and 'is open' in refused.reason
    refused = refusal(commands, 'StopRecording')
    assert (refused.code, refused.reason) == ('BadInvalidState', 'no named recording is open')
    assert refusal(commands, 'StopRecording', 'x').code == 'BadTooManyArguments'
    commands, services, _, _ = make(recorder_node='')
    for method, args in [('StartRecording', ('coil_1',)), ('StopRecording', ())]:
        assert refusal(commands, method, *args).code == 'BadNotSupported'
    assert services.calls == []


def test_two_starts_at_once_do_not_mix_their_names():
    commands, services, _, _ = make()

    async def both():
        return await asyncio.gather(commands.call('StartRecording', 'first'),
                                    commands.call('StartRecording', 'second'))

    asyncio.run(both())
    rec = '/strip_bag_recorder'
    assert [(s, f) for _, s, f, _ in services.calls] == [
        (f'{rec}/set_parameters', {'parameters': {'named_recording_name': 'first'}}),
        (f'{rec}/start_named_recording', {}),
        (f'{rec}/set_parameters', {'parameters': {'named_recording_name': 'second'}}),
        (f'{rec}/start_named_recording', {})]


# --- SetStripData's checks --------------------------------------------------------------
def test_set_strip_data_refused_while_the_scenario_owns_the_tension():
    commands, services, published, _ = make()  # tension_source: scenario (the default)
    refused = refusal(commands, 'SetStripData', 1.2, 0.8e-3, 5884.0, 2.0)
    assert refused.code == 'BadInvalidState' and 'line.tension_source' in refused.reason
    assert published == [] and services.calls == []


@pytest.mark.parametrize('args, code, match', [
    ((1.2, 0.8e-3, math.nan, 2.0), 'BadOutOfRange', 'tension nan N rejected'),
    ((math.nan, 0.8e-3, 5884.0, 2.0), 'BadOutOfRange', 'width'),
    ((1.2, 0.8e-3, 5884.0, math.nan), 'BadOutOfRange', 'line speed'),
    ((1.2, 0.8e-3, 20000.0, 2.0), 'BadOutOfRange', r'\[3922.7, 14710.0\] N'),
    ((1.2, '0.8e-3', 5884.0, 2.0), 'BadTypeMismatch', 'thickness_m must be a number'),
    ((1.2, 0.8e-3, True, 2.0), 'BadTypeMismatch', 'tension_n must be a number'),
    ((1.2, 0.8e-3, 5884.0), 'BadArgumentsMissing', 'takes 4 values .* got 3'),
])
def test_set_strip_data_refuses_bad_values_and_publishes_nothing(args, code, match):
    commands, _, published, _ = make(tension_source='opcua')
    refused = refusal(commands, 'SetStripData', *args)
    assert refused.code == code
    assert re.search(match, refused.reason), refused.reason
    assert published == []


# --- argument checks ---------------------------------------------------------------------
def test_argument_types_and_unknown_methods():
    commands, services, _, _ = make()
    for args in [(), (1,), ('true',), (True, False)]:
        refused = refusal(commands, 'SetVibrationControl', *args)
        assert refused.code == 'BadTypeMismatch' and 'takes one Boolean' in refused.reason
    assert refusal(commands, 'Explode').code == 'BadMethodInvalid'
    assert commands.last_command == 'Explode()'
    assert services.calls == []
    with pytest.raises(ValueError, match="tension_source must be scenario or opcua, got 'plc'"):
        make(tension_source='plc')


# --- the trend rings and the server's health ---------------------------------------------
def test_trend_rings_keep_the_last_samples_and_restart_with_the_line():
    n = model.TREND_SAMPLES
    rings = TrendRings()
    gaps, forces = np.arange(60) * 1e-4, np.arange(60) * 1.0
    rings.add([(1, 10.0, gaps, forces), (2, 10.0, gaps + 1, forces)], 0.01, 100.0)
    first, period, g, f, wall = rings.trends[1]
    assert len(g) == len(f) == n and np.isnan(g[:n - 60]).all()
    assert first == pytest.approx(10.0 - (n - 60) * 0.01) and (period, wall) == (0.01, 100.0)
    np.testing.assert_array_equal(g[n - 60:], gaps)
    rings.add([(1, 10.6, gaps + 5, forces + 5)], 0.01, 100.6)  # the next block
    first, _, g, f, _ = rings.trends[1]
    assert first == pytest.approx(10.6 + (60 - n) * 0.01) and not np.isnan(g).any()
    np.testing.assert_array_equal(g, np.concatenate([gaps, gaps + 5])[-n:])
    np.testing.assert_array_equal(f, np.concatenate([forces, forces + 5])[-n:])
    np.testing.assert_array_equal(rings.trends[2][2][n - 60:], gaps + 1)  # untouched
    rings.add([(1, 0.5, gaps[:10], forces[:10])], 0.01, 101.0)  # a restarted line
    g = rings.trends[1][2]
    assert np.isnan(g[:n - 10]).all()
    np.testing.assert_array_equal(g[n - 10:], gaps[:10])


def test_server_health_turns_stale():
    assert server_health(math.nan, 1.0) == (1, 'no /strip/line_status yet')
    assert server_health(2.5, 1.0) == (1, '/strip/line_status 2.5 s old: values Bad')
    assert server_health(0.3, 1.0) == (0, 'serving')
