"""The OPC UA server without ROS: address space, units, security, roles, methods, status."""

import asyncio
import math
import shutil
import time

import pytest
from asyncua import ua
from opcua_helpers import PASSWORDS, client_certificate, free_port, secure_client, write_users

from strip_opcua import model
from strip_opcua.server import CommandError, ServerConfig, Snapshot, StripOpcServer
from strip_opcua.users import UserStore, hash_password, verify_password


class FakeCommands:
    def __init__(self):
        self.calls = []

    async def call(self, name, *args):
        self.calls.append((name, args))
        if name == 'SetStripData':
            try:
                w, h, t, v = model.validate_strip_data(*args, tension_range_n=(3922.66, 14709.98))
            except TypeError as exc:
                raise CommandError('BadTypeMismatch', str(exc)) from None
            except ValueError as exc:
                raise CommandError('BadOutOfRange', str(exc)) from None
            return f'tension {t:.1f} N'
        if name == 'SetVibrationControl' and args[0]:
            raise CommandError('BadInvalidState', 'channel 2: sensor faulted')
        return 'done'


def line_status(tension='5884', stale_channel=None):
    doc = {'line': {'state': 'running', 'control_mode': 'vibration+flatness',
                    'vibration_control': 'true', 'flatness_control': 'true',
                    'tension_n': tension, 'width_m': '1.2', 'thickness_m': '0.0008',
                    'line_speed_m_s': 'nan', 'k_ppf_n_per_m': '1998.5', 'k_crit_n_per_m': '2498',
                    'margin': '0.8', 'bow_m': '1e-4', 'vibration_rms_m': '1.4e-5',
                    'health': '0', 'health_name': 'NORMAL', 'alarms_active': '1',
                    'alarms_unacknowledged': '1', 'line_time_s': '5.2', '_level': 0,
                    '_message': 'running'}}
    for n in range(1, 6):
        doc[f'channel {n}'] = {'gap_mean_m': '0.015', 'position_m': '0', 'state': 'controlling',
                               'vibration_rms_m': f'{n}e-6', 'health': '0', 'stale': 'false',
                               'health_name': 'NORMAL', '_message': 'controlling', '_level': 0}
    if stale_channel:
        doc[f'channel {stale_channel}'].update(stale='true', state='no data', health='1')
    doc['alarm: strip_ppf_controller: channel 2'] = {
        'source': 'strip_ppf_controller: channel 2', 'active': 'true', 'acknowledged': 'false',
        '_level': 2, '_message': 'input timeout'}
    doc['node: strip_sim'] = {'health': '0', 'health_name': 'NORMAL', '_message': 'OK'}
    return doc


def test_unit_ids_pack_the_ascii_code():
    assert model.unit_id('MTR') == (ord('M') << 16) | (ord('T') << 8) | ord('R') == 5067858
    assert model.unit_id('NEW') == 5129559 and model.unit_id('P1') == 20529
    with pytest.raises(ValueError):
        model.unit_id('ABCD')


def test_strip_data_validation_as_the_ros_inputs():
    assert model.validate_strip_data(1.2, 0.8e-3, 5884.0, 2.0, (3922.66, 14709.98)) == (
        1.2, 0.0008, 5884.0, 2.0)
    for args, match in [((1.2, 0.8e-3, math.nan, 2.0), 'tension nan N rejected'),
                        ((1.2, 0.8e-3, -5.0, 2.0), 'outside the configured range'),
                        ((1.2, 0.8e-3, 20000.0, 2.0), 'outside the configured range'),
                        ((0.0, 0.8e-3, 5884.0, 2.0), 'width'),
                        ((0.9, 0.8e-3, 5884.0, 2.0), 'off the strip'),
                        ((1.2, 0.06, 5884.0, 2.0), 'thickness'),
                        ((1.2, 0.8e-3, 5884.0, -1.0), 'line speed')]:
        with pytest.raises(ValueError, match=match):
            model.validate_strip_data(*args, tension_range_n=(3922.66, 14709.98))
    with pytest.raises(TypeError, match='must be a number'):
        model.validate_strip_data('1.2', 0.8e-3, 5884.0, 2.0, (3922.66, 14709.98))


def test_passwords_are_stored_hashed(tmp_path):
    h = hash_password('secret-pass')
    assert h.startswith('scrypt$') and 'secret-pass' not in h
    assert verify_password('secret-pass', h) and not verify_password('wrong', h)
    store = UserStore()
    store.add('op', 'operator', 'long-enough')
    store.save(tmp_path / 'u.yaml')
    assert 'long-enough' not in (tmp_path / 'u.yaml').read_text()
    again = UserStore.load(tmp_path / 'u.yaml')
    assert again.role_of('op', 'long-enough') == 'operator'
    assert again.role_of('op', 'wrong') is None and again.role_of('nobody', 'x') is None
    with pytest.raises(ValueError, match='at least 8'):
        store.add('x', 'viewer', 'short')


def test_shipped_nodeset_is_the_address_space(tmp_path):
    from importlib import resources

    async def export():
        server = StripOpcServer(ServerConfig(pki_dir=tmp_path / 'pki'))
        await server.build()
        await server.export_nodeset(tmp_path / 'fresh.xml')
    asyncio.run(export())
    shipped = resources.files('strip_opcua') / 'nodeset' / 'StripStabilizer.NodeSet2.xml'
    import xml.etree.ElementTree as ET

    def ids(path):
        root = ET.parse(path).getroot()
        return sorted((e.tag.split('}')[1], e.get('NodeId'), e.get('BrowseName'))
                      for e in root if e.get('NodeId'))
    assert ids(str(shipped)) == ids(tmp_path / 'fresh.xml'), \
        'regenerate: strip_opcua --export-nodeset src/strip_opcua/strip_opcua/nodeset/' \
        'StripStabilizer.NodeSet2.xml'


@pytest.fixture
def opcua_dirs(tmp_path):
    return {'pki': tmp_path / 'pki', 'users': write_users(tmp_path / 'users.yaml'),
            'client': tmp_path / 'client'}


@pytest.fixture
def served(opcua_dirs):
    """(url, server, commands, loop runner) of a secure server on a free port."""
    port = free_port()
    cfg = ServerConfig(port=port, pki_dir=opcua_dirs['pki'], users_file=opcua_dirs['users'],
                       stale_after_s=0.5)
    return cfg, opcua_dirs


def run(coro):
    return asyncio.run(asyncio.wait_for(coro, 120))


def test_security_roles_methods_values(served):
    cfg, dirs = served

    async def scenario():
        commands = FakeCommands()
        server = StripOpcServer(cfg, commands)
        await server.build()
        await server.start()
        try:
            snap = Snapshot(line_status(), time.time(), {}, time.time())
            await server.refresh(snap)
            cert, key = await client_certificate(dirs['client'])
            url = cfg.endpoint
            # untrusted certificate: refused, saved in rejected/
            client = await secure_client(url, cert, key, 'plc', PASSWORDS['plc'][1])
            with pytest.raises(Exception):
                await client.connect()
            rejected = list((cfg.pki_dir / 'rejected').glob('*.der'))
            assert len(rejected) == 1
            shutil.move(rejected[0], cfg.pki_dir / 'trusted' / rejected[0].name)
            # the None policy is not offered
            from asyncua import Client
            plain = Client(url, timeout=5)
            endpoints = await plain.connect_and_get_server_endpoints()
            assert {e.SecurityPolicyUri.rsplit('#', 1)[1] for e in endpoints} == {
                'Basic256Sha256'}
            assert {e.SecurityMode for e in endpoints} == {ua.MessageSecurityMode.SignAndEncrypt}
            # wrong password: refused
            client = await secure_client(url, cert, key, 'plc', 'wrong-password')
            with pytest.raises(ua.UaStatusCodeError) as err:
                await client.connect()
            assert 'BadUserAccessDenied' in type(err.value).__name__ + str(err.value)
            # anonymous: refused
            client = await secure_client(url, cert, key, None, None)
            with pytest.raises(ua.UaStatusCodeError):
                await client.connect()
            # viewer: reads, cannot call
            viewer = await secure_client(url, cert, key, 'hmi', PASSWORDS['hmi'][1])
            async with viewer:
                idx = await viewer.get_namespace_index(model.NAMESPACE_URI)
                root = await viewer.nodes.objects.get_child(f'{idx}:{model.ROOT}')
                tension = await root.get_child([f'{idx}:Line', f'{idx}:Tension'])
                assert await tension.read_value() == 5884.0
                dv = await tension.read_data_value()
                assert dv.SourceTimestamp is not None and dv.StatusCode.is_good()
                assert (await tension.read_type_definition()).Identifier == \
                    ua.ObjectIds.AnalogUnitRangeType
                eu = await (await tension.get_child('EngineeringUnits')).read_value()
                assert eu.UnitId == model.unit_id('NEW') and \
                    eu.NamespaceUri == model.CEFACT_NAMESPACE
                rng = await (await tension.get_child('EURange')).read_value()
                assert (rng.Low, rng.High) == cfg.tension_range_n
                prop = await tension.get_child('EURange')
                assert (await prop.read_type_definition()).Identifier == ua.ObjectIds.PropertyType
                speed = await root.get_child([f'{idx}:Line', f'{idx}:LineSpeed'])
                dv = await speed.read_data_value(raise_on_bad_status=False)
                assert dv.StatusCode.name == 'BadWaitingForInitialData'   # 'nan': unknown
                alarm = await root.get_child([f'{idx}:Alarms', f'{idx}:Channel2', f'{idx}:Active'])
                assert await alarm.read_value() is True
                sev = await root.get_child([f'{idx}:Alarms', f'{idx}:Channel2', f'{idx}:Severity'])
                assert await sev.read_value() == 800
                with pytest.raises(ua.UaStatusCodeError) as err:
                    await root.call_method(f'{idx}:AcknowledgeAlarms')
                assert 'BadUserAccessDenied' in type(err.value).__name__
                assert not commands.calls
            # operator: calls; a bad write is refused with the reason, nothing called through
            op = await secure_client(url, cert, key, 'plc', PASSWORDS['plc'][1])
            async with op:
                idx = await op.get_namespace_index(model.NAMESPACE_URI)
                root = await op.nodes.objects.get_child(f'{idx}:{model.ROOT}')
                assert 'tension 6000.0 N' in await root.call_method(
                    f'{idx}:SetStripData', 1.2, 0.8e-3, 6000.0, 2.0)
                with pytest.raises(ua.UaStatusCodeError) as err:
                    await root.call_method(f'{idx}:SetStripData', 1.2, 0.8e-3, math.nan, 2.0)
                assert 'BadOutOfRange' in type(err.value).__name__
                last = await root.get_child([f'{idx}:Commands', f'{idx}:LastResult'])
                assert 'tension nan N rejected' in await last.read_value()
                with pytest.raises(ua.UaStatusCodeError) as err:
                    await root.call_method(f'{idx}:SetVibrationControl', True)
                assert 'BadInvalidState' in type(err.value).__name__
                assert 'sensor faulted' in await last.read_value()
                # variables are read-only: commands are methods
                tension = await root.get_child([f'{idx}:Line', f'{idx}:Tension'])
                with pytest.raises(ua.UaStatusCodeError) as err:
                    await tension.write_value(ua.Variant(1.0, ua.VariantType.Double))
                assert 'BadNotWritable' in type(err.value).__name__ or \
                    'BadUserAccessDenied' in type(err.value).__name__
                # a new alarm: state variables and an AlarmConditionType event
                events = []

                class Handler:
                    def event_notification(self, event):
                        events.append(event)
                sub = await op.create_subscription(50, Handler())
                await sub.subscribe_events(root, ua.ObjectIds.AlarmConditionType)
                doc = line_status()
                doc['alarm: strip_ppf_controller: channel 4'] = {
                    'source': 'strip_ppf_controller: channel 4', 'active': 'true',
                    'acknowledged': 'false', '_level': 1, '_message': 'output saturated'}
                await server.refresh(Snapshot(doc, time.time(), {}, time.time()))
                for _ in range(50):
                    if events:
                        break
                    await asyncio.sleep(0.1)
                assert events and 'Channel4' in events[0].Message.Text
                assert events[0].Severity == 500
                a4 = await root.get_child([f'{idx}:Alarms', f'{idx}:Channel4', f'{idx}:Message'])
                assert await a4.read_value() == 'output saturated'
                tension = await root.get_child([f'{idx}:Line', f'{idx}:Tension'])
                # values go Bad when the ROS source is stale; a stale channel alone
                ch3 = await root.get_child([f'{idx}:Channels', f'{idx}:Channel3',
                                            f'{idx}:VibrationRms'])
                assert await ch3.read_value() == pytest.approx(3e-6)
                await server.refresh(Snapshot(line_status(stale_channel=3), time.time(), {},
                                              time.time()))
                dv = await ch3.read_data_value(raise_on_bad_status=False)
                assert dv.StatusCode.name == 'BadNoCommunication'
                ch1 = await root.get_child([f'{idx}:Channels', f'{idx}:Channel1',
                                            f'{idx}:VibrationRms'])
                assert (await ch1.read_data_value()).StatusCode.is_good()
                await server.refresh(Snapshot(line_status(), time.time() - 2, {}, time.time()))
                tension = await root.get_child([f'{idx}:Line', f'{idx}:Tension'])
                dv = await tension.read_data_value(raise_on_bad_status=False)
                assert dv.StatusCode.name == 'BadNoCommunication'
                comm = await root.get_child([f'{idx}:Alarms', f'{idx}:Communication',
                                             f'{idx}:Active'])
                assert await comm.read_value() is True
            assert [c[0] for c in commands.calls] == ['SetStripData', 'SetStripData',
                                                      'SetVibrationControl']
        finally:
            await server.stop()
    run(scenario())
