"""The asyncua server: address space, security, users and roles, value refresh, methods.

No ROS here: the ROS side (strip_opcua.node) hands in snapshots of /strip/line_status and
the trend blocks, and a command object whose coroutines carry out the operator commands.
"""

from __future__ import annotations

import asyncio
import datetime
import logging
import math
import socket
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from asyncua import Server, ua
from asyncua.crypto.cert_gen import setup_self_signed_certificate
from asyncua.crypto.permission_rules import PermissionRuleset, User, UserRole
from asyncua.crypto.validator import CertificateValidator, CertificateValidatorOptions
from asyncua.server.user_managers import UserManager
from cryptography import x509
from cryptography.hazmat.primitives import hashes
from cryptography.hazmat.primitives.serialization import Encoding
from cryptography.x509.oid import ExtendedKeyUsageOID

from . import model
from .commands import CommandError
from .users import UserStore

log = logging.getLogger('strip_opcua')

POLICIES = {
    'Basic256Sha256_SignAndEncrypt': ua.SecurityPolicyType.Basic256Sha256_SignAndEncrypt,
    'Basic256Sha256_Sign': ua.SecurityPolicyType.Basic256Sha256_Sign,
    'Aes256Sha256RsaPss_SignAndEncrypt':
        ua.SecurityPolicyType.Aes256Sha256RsaPss_SignAndEncrypt,
    'None': ua.SecurityPolicyType.NoSecurity,
}

_READ_IDS = {ua.NodeId(i) for i in (
    ua.ObjectIds.CreateSessionRequest_Encoding_DefaultBinary,
    ua.ObjectIds.CloseSessionRequest_Encoding_DefaultBinary,
    ua.ObjectIds.ActivateSessionRequest_Encoding_DefaultBinary,
    ua.ObjectIds.ReadRequest_Encoding_DefaultBinary,
    ua.ObjectIds.BrowseRequest_Encoding_DefaultBinary,
    ua.ObjectIds.BrowseNextRequest_Encoding_DefaultBinary,
    ua.ObjectIds.GetEndpointsRequest_Encoding_DefaultBinary,
    ua.ObjectIds.FindServersRequest_Encoding_DefaultBinary,
    ua.ObjectIds.TranslateBrowsePathsToNodeIdsRequest_Encoding_DefaultBinary,
    ua.ObjectIds.CreateSubscriptionRequest_Encoding_DefaultBinary,
    ua.ObjectIds.ModifySubscriptionRequest_Encoding_DefaultBinary,
    ua.ObjectIds.DeleteSubscriptionsRequest_Encoding_DefaultBinary,
    ua.ObjectIds.CreateMonitoredItemsRequest_Encoding_DefaultBinary,
    ua.ObjectIds.ModifyMonitoredItemsRequest_Encoding_DefaultBinary,
    ua.ObjectIds.DeleteMonitoredItemsRequest_Encoding_DefaultBinary,
    ua.ObjectIds.PublishRequest_Encoding_DefaultBinary,
    ua.ObjectIds.RepublishRequest_Encoding_DefaultBinary,
    ua.ObjectIds.CloseSecureChannelRequest_Encoding_DefaultBinary,
    ua.ObjectIds.SetMonitoringModeRequest_Encoding_DefaultBinary,
    ua.ObjectIds.SetPublishingModeRequest_Encoding_DefaultBinary,
    ua.ObjectIds.RegisterNodesRequest_Encoding_DefaultBinary,
    ua.ObjectIds.UnregisterNodesRequest_Encoding_DefaultBinary,
)}
_OPERATOR_IDS = {ua.NodeId(i) for i in (ua.ObjectIds.CallRequest_Encoding_DefaultBinary,
                                        ua.ObjectIds.WriteRequest_Encoding_DefaultBinary)}


@dataclass
class ServerConfig:
    """What docs/opcua.md calls the opcua: section of the line configuration."""

    host: str = '127.0.0.1'
    port: int = 4840
    security_policies: tuple = ('Basic256Sha256_SignAndEncrypt',)
    allow_anonymous: bool = False
    pki_dir: Path = Path('opcua/pki')
    users_file: Path = Path('opcua/users.yaml')
    stale_after_s: float = 1.0
    refresh_period_s: float = 0.1
    tension_range_n: tuple = (3922.66, 14709.98)
    server_name: str = 'Strip stabilizer'

    def __post_init__(self):
        self.pki_dir, self.users_file = Path(self.pki_dir), Path(self.users_file)
        unknown = [p for p in self.security_policies if p not in POLICIES]
        if unknown or not self.security_policies:
            raise ValueError(f'opcua.security_policies: unknown {unknown} (choose from '
                             f'{sorted(POLICIES)})')
        if not isinstance(self.port, int) or not 1 <= self.port <= 65535:
            raise ValueError(f'opcua.port must be 1-65535, got {self.port!r}')

    @property
    def endpoint(self) -> str:
        return f'opc.tcp://{self.host}:{self.port}/strip-stabilizer/'


class RoleUserManager(UserManager):
    """Users from the user file; anonymous only when configured (then a viewer)."""

    def __init__(self, store: UserStore, allow_anonymous: bool):
        self.store, self.allow_anonymous = store, allow_anonymous
        self.roles: dict[str, str] = {}

    def get_user(self, iserver, username=None, password=None, certificate=None):
        if username is None:
            return User(role=UserRole.Anonymous) if self.allow_anonymous else None
        role = self.store.role_of(username, password)
        if role is None:
            log.warning('login refused for user %r (unknown user or wrong password)', username)
            return None
        self.roles[username] = role
        return User(role=UserRole.User, name=username)


class RoleRuleset(PermissionRuleset):
    """viewer (and an allowed anonymous): read, browse, subscribe; operator: also call
    methods and write.  (asyncua's own rules let every logged-in user write.)"""

    def __init__(self, users: RoleUserManager):
        self.users = users

    def check_validity(self, user, action_type_id, body):
        if action_type_id in _READ_IDS:
            return user.role == UserRole.User or (user.role == UserRole.Anonymous
                                                  and self.users.allow_anonymous)
        if action_type_id in _OPERATOR_IDS:
            return user.role == UserRole.User and \
                self.users.roles.get(user.name) == 'operator'
        return user.role == UserRole.Admin


class FolderTrust:
    """Client certificates trusted by file: pki/trusted/*.der.  A client presenting an
    unknown certificate is refused and its certificate saved in pki/rejected/, from where
    a plant engineer moves it to trusted/ (the folder is read again on every check)."""

    def __init__(self, pki: Path):
        self.trusted, self.rejected = pki / 'trusted', pki / 'rejected'
        self.trusted.mkdir(parents=True, exist_ok=True)
        self.rejected.mkdir(parents=True, exist_ok=True)

    def trusted_fingerprints(self) -> set:
        prints = set()
        for path in sorted(self.trusted.iterdir()):
            try:
                data = path.read_bytes()
                cert = (x509.load_pem_x509_certificate(data) if data.startswith(b'-----')
                        else x509.load_der_x509_certificate(data))
            except (OSError, ValueError):
                log.warning('%s is not a certificate (DER or PEM): ignored', path)
                continue
            prints.add(cert.fingerprint(hashes.SHA256()))
        return prints

    async def __call__(self, cert: x509.Certificate, app_description):
        validator = CertificateValidator(
            CertificateValidatorOptions.TIME_RANGE | CertificateValidatorOptions.URI
            | CertificateValidatorOptions.PEER_CLIENT)
        try:
            await validator.validate(cert, app_description)
            if cert.fingerprint(hashes.SHA256()) not in self.trusted_fingerprints():
                raise ua.UaStatusCodeError(ua.StatusCodes.BadCertificateUntrusted)
        except ua.UaError as exc:
            name = cert.fingerprint(hashes.SHA1()).hex()
            path = self.rejected / f'{name}.der'
            path.write_bytes(cert.public_bytes(Encoding.DER))
            log.warning('client certificate %s (%s) refused: %s; saved as %s (move it to %s '
                        'to trust it)', cert.subject.rfc4514_string(),
                        app_description.ApplicationUri, exc, path, self.trusted)
            raise


_VARIANT_TYPES = {'Double': ua.VariantType.Double, 'Boolean': ua.VariantType.Boolean,
                  'String': ua.VariantType.String, 'Int32': ua.VariantType.Int32,
                  'UInt32': ua.VariantType.UInt32, 'UInt16': ua.VariantType.UInt16,
                  'DateTime': ua.VariantType.DateTime, 'DoubleArray': ua.VariantType.Double}


def _variant(datatype: str, value):
    return ua.Variant(value, _VARIANT_TYPES[datatype])


class _SharedDataValue(ua.DataValue):
    """A DataValue that nobody changes after the server writes it.  asyncua deep-copies a
    written value once per monitored item (MonitoredItemValues.set_current_datavalue);
    with two clients those copies were the server's largest cost.  Every write makes
    a new value, so the monitored items may share it."""

    __slots__ = ()

    def __deepcopy__(self, memo):
        return self


_INITIAL = {'Double': math.nan, 'Boolean': False, 'String': '', 'Int32': 0, 'UInt32': 0,
            'UInt16': 0, 'DateTime': datetime.datetime(1970, 1, 1, tzinfo=datetime.UTC),
            'DoubleArray': [math.nan] * model.TREND_SAMPLES}


@dataclass
class Snapshot:
    """What the ROS side knows, as the refresh loop reads it."""

    line_status: dict | None = None      # {status name: {key: value, '_level', '_message'}}
    line_status_wall: float = math.nan   # time.time() of its receipt
    trends: dict = field(default_factory=dict)  # channel -> (start_s, period_s, gaps, forces,
    #                                                         received time.time())
    now_wall: float = math.nan


class StripOpcServer:
    """Builds and serves the address space of docs/opcua.md."""

    def __init__(self, config: ServerConfig, commands=None):
        self.config = config
        self.commands = commands
        self.server: Server | None = None
        self.idx = 0
        self.nodes: dict[tuple, object] = {}
        self._last: dict[tuple, tuple] = {}
        self._raw: dict[tuple, object] = {}  # path -> its /strip/line_status text last seen
        # analog scalars are written when they move by 1e-4 of their EURange (an absolute
        # deadband: HMIs show 4 digits; every change of a 9-digit value would notify)
        self._resolution = {v.path: 1e-4 * (v.eu_range[1] - v.eu_range[0])
                            for v in model.VARIABLES
                            if v.analog and v.datatype == 'Double' and v.source is not None}
        self.heartbeat = 0
        self._alarm_state: dict[str, tuple] = {}
        self._event_gen = None
        self.started = False

    # --- construction -------------------------------------------------------------------
    async def build(self, secure: bool = True) -> Server:
        """Create the server and its address space (start() adds security and serves)."""
        cfg = self.config
        store = UserStore.load(cfg.users_file)
        self.user_manager = RoleUserManager(store, cfg.allow_anonymous)
        server = Server(user_manager=self.user_manager)
        await server.init()
        server.set_endpoint(cfg.endpoint)
        server.set_server_name(cfg.server_name)
        await server.set_application_uri(model.APPLICATION_URI)
        server.product_uri = model.PRODUCT_URI
        self.server = server
        self.idx = await server.register_namespace(model.NAMESPACE_URI)
        await self._build_address_space()
        return server

    def _nid(self, path: tuple) -> ua.NodeId:
        return ua.NodeId('.'.join((model.ROOT,) + tuple(path)), self.idx)

    def _qn(self, name: str) -> ua.QualifiedName:
        return ua.QualifiedName(name, self.idx)

    async def _object(self, path: tuple):
        if path in self.nodes:
            return self.nodes[path]
        parent = await self._object(path[:-1]) if path else None
        if parent is None:
            node = await self.server.nodes.objects.add_object(self._nid(()), self._qn(model.ROOT))
        else:
            node = await parent.add_object(self._nid(path), self._qn(path[-1]))
        self.nodes[path] = node
        return node

    async def _build_address_space(self) -> None:
        root = await self._object(())
        await root.set_event_notifier([ua.EventNotifier.SubscribeToEvents])
        for var in model.VARIABLES:
            parent = await self._object(var.path[:-1])
            node = await parent.add_variable(self._nid(var.path), self._qn(var.path[-1]),
                                             _variant(var.datatype, _INITIAL[var.datatype]))
            if var.description:
                await node.write_attribute(ua.AttributeIds.Description, ua.DataValue(
                    ua.Variant(ua.LocalizedText(var.description), ua.VariantType.LocalizedText)))
            if var.datatype == 'DoubleArray':
                await node.write_value_rank(1)
                await node.write_array_dimensions([model.TREND_SAMPLES])
            if var.analog:
                await self._make_analog(node, var)
            self.nodes[var.path] = node
        for name, (args, text) in model.METHODS.items():
            inputs = [ua.Argument(Name=a, DataType=ua.NodeId(getattr(ua.ObjectIds, t)),
                                  ValueRank=-1, Description=ua.LocalizedText(a))
                      for a, t in args]
            outputs = [ua.Argument(Name='Result', DataType=ua.NodeId(ua.ObjectIds.String),
                                   ValueRank=-1, Description=ua.LocalizedText('what was done'))]
            node = await root.add_method(self._nid((name,)), self._qn(name),
                                         self._method(name), inputs, outputs)
            await node.write_attribute(ua.AttributeIds.Description, ua.DataValue(
                ua.Variant(ua.LocalizedText(text), ua.VariantType.LocalizedText)))
            self.nodes[(name,)] = node
        try:
            self._event_gen = await self.server.get_event_generator(
                ua.ObjectIds.AlarmConditionType, root)
        except Exception as exc:  # noqa: BLE001 - events are an extra: keep serving
            log.warning('alarm events unavailable (%s); alarms stay as variables', exc)

    async def _make_analog(self, node, var: model.Var) -> None:
        """AnalogUnitRangeType: its type definition, EURange and EngineeringUnits."""
        await node.delete_reference(ua.NodeId(ua.ObjectIds.BaseDataVariableType),
                                    ua.ObjectIds.HasTypeDefinition)
        await node.add_reference(ua.NodeId(ua.ObjectIds.AnalogUnitRangeType),
                                 ua.ObjectIds.HasTypeDefinition)
        low, high = var.eu_range
        if var.path == ('Line', 'Tension'):
            low, high = self.config.tension_range_n
        await node.add_property(ua.NodeId(self._nid(var.path).Identifier + '.EURange', self.idx),
                                ua.QualifiedName('EURange', 0), ua.Range(Low=low, High=high))
        display, text = model.UNITS[var.unit]
        await node.add_property(
            ua.NodeId(self._nid(var.path).Identifier + '.EngineeringUnits', self.idx),
            ua.QualifiedName('EngineeringUnits', 0),
            ua.EUInformation(NamespaceUri=model.CEFACT_NAMESPACE, UnitId=model.unit_id(var.unit),
                             DisplayName=ua.LocalizedText(display),
                             Description=ua.LocalizedText(text)))

    async def _security(self) -> None:
        cfg = self.config
        pki = cfg.pki_dir
        pki.mkdir(parents=True, exist_ok=True)
        (pki / 'own').mkdir(exist_ok=True)
        key, cert = pki / 'own' / 'server_key.pem', pki / 'own' / 'server_cert.der'
        await setup_self_signed_certificate(
            key, cert, model.APPLICATION_URI, socket.gethostname(),
            [ExtendedKeyUsageOID.CLIENT_AUTH, ExtendedKeyUsageOID.SERVER_AUTH],
            {'countryName': 'DE', 'organizationName': 'Strip stabilizer',
             'commonName': 'strip_opcua'})
        await self.server.load_certificate(str(cert))
        await self.server.load_private_key(str(key))
        self.server.set_security_policy([POLICIES[p] for p in cfg.security_policies],
                                        permission_ruleset=RoleRuleset(self.user_manager))
        tokens = [ua.UserNameIdentityToken]
        if cfg.allow_anonymous:
            tokens.append(ua.AnonymousIdentityToken)
        self.server.set_identity_tokens(tokens)
        if any(p != 'None' for p in cfg.security_policies):
            self.server.set_certificate_validator(FolderTrust(pki))

    async def start(self) -> None:
        if self.server is None:
            await self.build()
        await self._security()
        await self.server.start()
        self.started = True
        log.info('OPC UA server on %s (%s; anonymous %s)', self.config.endpoint,
                 ', '.join(self.config.security_policies),
                 'allowed' if self.config.allow_anonymous else 'refused')

    async def stop(self) -> None:
        if self.server is not None and self.started:
            await self.server.stop()
            self.started = False

    async def export_nodeset(self, path: Path) -> None:
        await self.server.export_xml_by_ns(str(path), [self.idx])

    # --- methods --------------------------------------------------------------------------
    def _method(self, name: str):
        """The method callback: a Bad status code (and Commands/LastResult with the reason)
        when the command is refused, else the result text as the output argument."""
        async def call(parent, *variants):
            args = tuple(v.Value if isinstance(v, ua.Variant) else v for v in variants)
            when = datetime.datetime.now(datetime.UTC).isoformat(timespec='milliseconds')
            await self._set(('Commands', 'LastCommand'), 'String',
                            f'{name}({", ".join(repr(a) for a in args)}) at {when}')
            try:
                if self.commands is None:
                    raise CommandError('BadNotImplemented', 'no command handler')
                result = await self.commands.call(name, *args)
            except CommandError as exc:
                await self._set(('Commands', 'LastResult'), 'String',
                                f'{exc.code}: {exc.reason}')
                log.warning('method %s%r refused: %s: %s', name, args, exc.code, exc.reason)
                return ua.StatusCode(getattr(ua.StatusCodes, exc.code))
            await self._set(('Commands', 'LastResult'), 'String', f'Good: {result}')
            log.info('method %s%r: %s', name, args, result)
            return [ua.Variant(result, ua.VariantType.String)]
        call.__name__ = name
        return call

    # --- refresh --------------------------------------------------------------------------
    async def _set(self, path: tuple, datatype: str, value, status: str = 'Good',
                   source_time: datetime.datetime | None = None) -> None:
        if isinstance(value, np.ndarray):  # a trend block: compared as bytes, sent as a list
            key, value = (value.tobytes(), status), value.tolist()
        else:
            key = (value if not isinstance(value, list) else tuple(value), status)
        last = self._last.get(path)
        if last == key and path != ('Line', 'Heartbeat'):
            return
        step = self._resolution.get(path)
        if step and last is not None and last[1] == status and isinstance(value, float) \
                and math.isfinite(value) and math.isfinite(last[0]) \
                and abs(value - last[0]) < step:
            return  # below the display resolution: no notification
        self._last[path] = key
        dv = _SharedDataValue(_variant(datatype, value),
                              StatusCode=ua.StatusCode(getattr(ua.StatusCodes, status)),
                              SourceTimestamp=source_time,
                              ServerTimestamp=datetime.datetime.now(datetime.UTC))
        await self.server.write_attribute_value(self.nodes[path].nodeid, dv)

    async def refresh(self, snap: Snapshot) -> None:
        """Write every variable from the snapshot (only those that changed)."""
        self.heartbeat = (self.heartbeat + 1) % 2 ** 32
        now = snap.now_wall
        await self._set(('Line', 'Heartbeat'), 'UInt32', self.heartbeat,
                        source_time=_utc(now))
        ls = snap.line_status
        age = now - snap.line_status_wall
        stale = ls is None or not age <= self.config.stale_after_s
        stamp = _utc(snap.line_status_wall)
        for var in model.VARIABLES:
            if var.source is None:
                continue
            status_name, key = var.source
            entry = (ls or {}).get(status_name)
            if stale or entry is None:
                self._raw.pop(var.path, None)
                code = 'BadWaitingForInitialData' if ls is None else 'BadNoCommunication'
                await self._set(var.path, var.datatype, _INITIAL[var.datatype], code, stamp)
                continue
            if var.path[0] == 'Channels' and entry.get('stale') == 'true' and \
                    key not in ('state', 'health', 'health_name', '_message'):
                self._raw.pop(var.path, None)
                await self._set(var.path, var.datatype, _INITIAL[var.datatype],
                                'BadNoCommunication', stamp)
                continue
            raw = entry.get(key, 'nan')
            if self._raw.get(var.path) == raw:
                continue  # the same text as written last: nothing to convert or compare
            self._raw[var.path] = raw
            value, known = model.convert(var.datatype, raw)
            await self._set(var.path, var.datatype, value,
                            'Good' if known else 'BadWaitingForInitialData', stamp)
        await self._refresh_trends(snap)
        await self._refresh_alarms(ls, stale, now, stamp)
        await self._refresh_health(ls, stale, stamp)

    async def _refresh_trends(self, snap: Snapshot) -> None:
        for n in range(1, 6):
            base = ('Channels', f'Channel{n}', 'Trend')
            block = snap.trends.get(n)
            if block is None:
                for name, dt in (('Gap', 'DoubleArray'), ('Force', 'DoubleArray'),
                                 ('StartTime', 'Double'), ('SamplePeriod', 'Double')):
                    await self._set(base + (name,), dt, _INITIAL[dt], 'BadWaitingForInitialData')
                continue
            start, period, gaps, forces, received = block
            code = 'Good' if snap.now_wall - received <= self.config.stale_after_s else \
                'BadNoCommunication'
            stamp = _utc(received)
            await self._set(base + ('Gap',), 'DoubleArray', np.asarray(gaps, float), code,
                            stamp)
            await self._set(base + ('Force',), 'DoubleArray', np.asarray(forces, float), code,
                            stamp)
            await self._set(base + ('StartTime',), 'Double', float(start), code, stamp)
            await self._set(base + ('SamplePeriod',), 'Double', float(period), code, stamp)

    async def _refresh_alarms(self, ls, stale: bool, now: float, stamp) -> None:
        per_object: dict[str, tuple] = {}
        for name, entry in (ls or {}).items():
            if not name.startswith('alarm: '):
                continue
            obj = model.alarm_object(entry.get('source', name[len('alarm: '):]))
            active = entry.get('active') == 'true'
            item = (active, entry.get('acknowledged') == 'true', int(entry.get('_level', 1)),
                    entry.get('_message', ''))
            old = per_object.get(obj)
            if old is None or (item[0], item[2]) > (old[0], old[2]):
                per_object[obj] = item
        if stale:
            text = 'no /strip/line_status received yet' if ls is None else \
                '/strip/line_status is stale: the ROS side does not answer'
            per_object['Communication'] = (True, False, 2, text)
        for obj in model.ALARM_OBJECTS:
            active, acked, level, message = per_object.get(obj, (False, True, 0, ''))
            base = ('Alarms', obj)
            before = self._alarm_state.get(obj)
            raised = before[4] if before and before[0] and active else (
                datetime.datetime.now(datetime.UTC) if active else
                (before[4] if before else _INITIAL['DateTime']))
            state = (active, acked, level, message, raised)
            await self._set(base + ('Active',), 'Boolean', active)
            await self._set(base + ('Acknowledged',), 'Boolean', acked)
            await self._set(base + ('Severity',), 'UInt16', model.SEVERITY.get(level, 0))
            await self._set(base + ('Message',), 'String', message)
            await self._set(base + ('Time',), 'DateTime', raised)
            if before is not None and before[:2] != state[:2] or before is None and active:
                await self._emit(obj, state)
            self._alarm_state[obj] = state

    async def _emit(self, obj: str, state: tuple) -> None:
        if self._event_gen is None:
            return
        active, acked, level, message, raised = state
        ev = self._event_gen.event
        ev.Message = ua.LocalizedText(f'{obj}: {message}' if active else f'{obj}: cleared')
        ev.Severity = model.SEVERITY.get(level, 100) if active else 100
        ev.SourceName = obj
        try:
            ev.ConditionName = obj
            ev.Retain = active or not acked
        except AttributeError:
            pass
        await self._event_gen.trigger()

    async def _refresh_health(self, ls, stale: bool, stamp) -> None:
        per: dict[str, tuple] = {}
        for name, entry in (ls or {}).items():
            if not name.startswith('node: '):
                continue
            obj = model.health_object(name[len('node: '):])
            if obj is None:
                continue
            h = int(entry.get('health', 1))
            if obj not in per or h == 1 or per[obj][0] == 0:
                per[obj] = (h, entry.get('health_name', ''), entry.get('_message', ''))
        for obj in model.HEALTH_OBJECTS:
            base = ('Health', obj)
            if stale or obj not in per:
                code = 'BadWaitingForInitialData' if ls is None or obj not in per else \
                    'BadNoCommunication'
                await self._set(base + ('Health',), 'Int32', 1, code, stamp)
                await self._set(base + ('HealthName',), 'String', 'FAILURE', code, stamp)
                await self._set(base + ('Message',), 'String', '', code, stamp)
                continue
            h, hname, message = per[obj]
            await self._set(base + ('Health',), 'Int32', h, 'Good', stamp)
            await self._set(base + ('HealthName',), 'String', hname, 'Good', stamp)
            await self._set(base + ('Message',), 'String', message, 'Good', stamp)

    async def serve(self, snapshot_fn, stop: asyncio.Event) -> None:
        """Refresh from snapshot_fn() every refresh_period_s until stop is set."""
        period = self.config.refresh_period_s
        loop = asyncio.get_running_loop()
        next_t = loop.time()
        while not stop.is_set():
            try:
                await self.refresh(snapshot_fn())
            except Exception:  # noqa: BLE001 - a refresh failure must not end the server
                log.exception('refresh failed')
            next_t += period
            delay = next_t - loop.time()
            if delay < -period:
                next_t = loop.time()
                delay = 0
            try:
                await asyncio.wait_for(stop.wait(), timeout=max(0.0, delay))
            except TimeoutError:
                pass


def _utc(wall: float):
    if wall is None or not math.isfinite(wall):
        return None
    return datetime.datetime.fromtimestamp(wall, datetime.UTC)
