"""The Foxglove WebSocket server shared by the live line and `strip-bag serve` (no rclpy).

Built on foxglove-sdk: its Rust core runs the server on its own threads, with one bounded
outgoing queue per client (`message_backlog_size` messages) that drops the oldest data
message when it is full, so a slow or stalled client only loses its own data and never
holds up the caller.  Every ROS topic becomes a channel with the `ros2msg` schema text the
recorder writes to MCAP (full definition with dependencies, strip_bag.msgdefs) and `cdr`
message encoding: the raw CDR bytes go through unchanged and Foxglove decodes them.
Subprotocol `foxglove.sdk.v1`; a client offering only the old `foxglove.websocket.v1`
gets HTTP 400 from the SDK.
"""

from __future__ import annotations

import ipaddress
import socket
import sys
import threading
from dataclasses import dataclass
from pathlib import Path

from strip_bag import msgdefs

DEFAULT_HOST = '127.0.0.1'
DEFAULT_PORT = 8765
DEFAULT_BACKLOG = 1024
SUBPROTOCOL = 'foxglove.sdk.v1'


class ServerConfigError(ValueError):
    """A bad server option (address, certificate), reported in one line."""


@dataclass
class ServerOptions:
    """How the server listens and what it lets a client do.

    max_rate_hz: upper limit of the message rate per topic sent to the clients (0 = every
    message); the 1 kHz topics are decimated to it, slower topics pass.  allow_remote: a
    host other than a loopback address is refused unless this is set (and then warned
    about: the protocol has no authentication).  parameters: offer the ROS parameters
    (get/set) and the Trigger/SetBool services of the graph through the protocol.
    """

    host: str = DEFAULT_HOST
    port: int = DEFAULT_PORT
    max_rate_hz: float = 0.0
    allow_remote: bool = False
    tls_cert: str | None = None
    tls_key: str | None = None
    parameters: bool = False
    backlog: int = DEFAULT_BACKLOG
    name: str = 'strip stabilizer'


def is_loopback(host: str) -> bool:
    """True for 127.0.0.0/8, ::1 and names that resolve only to them (localhost)."""
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        pass
    try:
        infos = socket.getaddrinfo(host, None)
    except OSError:
        return False
    return bool(infos) and all(ipaddress.ip_address(i[4][0]).is_loopback for i in infos)


def check_options(options: ServerOptions) -> list[str]:
    """Validates the options; returns the warnings to print (raises ServerConfigError)."""
    warnings = []
    if not 0 <= options.port <= 65535:
        raise ServerConfigError(f'port must be 0-65535, got {options.port}')
    if not options.max_rate_hz >= 0:
        raise ServerConfigError(f'max rate must be >= 0 Hz (0 = no limit), got '
                                f'{options.max_rate_hz}')
    if options.backlog < 1:
        raise ServerConfigError(f'backlog must be >= 1 message, got {options.backlog}')
    if not is_loopback(options.host):
        if not options.allow_remote:
            raise ServerConfigError(
                f'refusing to listen on {options.host}: the Foxglove protocol has no '
                'authentication, so the server binds to a loopback address unless '
                'allowed explicitly (strip-line run --foxglove-allow-remote, strip-bag '
                '--allow-remote), preferably with a TLS certificate')
        warnings.append(
            f'warning: the Foxglove server listens on {options.host}: anyone who reaches '
            'this port sees every topic' + (' and may set parameters' if options.parameters
                                            else '')
            + ('' if options.tls_cert else '; traffic is not encrypted (no TLS certificate)'))
    if bool(options.tls_cert) != bool(options.tls_key):
        raise ServerConfigError('TLS needs both a certificate and its key '
                                '(--tls-cert and --tls-key)')
    for label, path in (('certificate', options.tls_cert), ('key', options.tls_key)):
        if path and not Path(path).is_file():
            raise ServerConfigError(f'TLS {label} {path} does not exist')
    return warnings


def ros_schema(type_name: str):
    """A foxglove Schema for a ROS message type: 'ros2msg' with the full definition."""
    import foxglove
    return foxglove.Schema(name=type_name, encoding='ros2msg',
                           data=msgdefs.schema_text(type_name).encode())


def start(options: ServerOptions, listener=None, capabilities=(), context=None,
          playback_time_range=None, services=None):
    """Starts the SDK server (after check_options); returns it.  Raises ServerConfigError
    when the address is taken or the certificate is not valid."""
    import foxglove
    tls = {}
    if options.tls_cert:
        tls = {'tls_cert': Path(options.tls_cert).read_bytes(),
               'tls_key': Path(options.tls_key).read_bytes()}
    try:
        return foxglove.start_server(
            name=options.name, host=options.host, port=options.port,
            capabilities=list(capabilities) or None, server_listener=listener,
            supported_encodings=['cdr'] if services is not None else None,
            services=services, context=context, playback_time_range=playback_time_range,
            message_backlog_size=options.backlog, **tls)
    except Exception as exc:  # the SDK raises its own error types
        raise ServerConfigError(f'cannot start the Foxglove server on {options.host}:'
                                f'{options.port}: {exc}') from None


class RateLimit:
    """Per-topic decimation to at most max_rate_hz by receive (or log) time [ns].

    Messages pass on a schedule: the first one at or after each due time, the next due
    one period later (so 1 kHz limited to 100 Hz passes every 10th sample and the average
    never exceeds the limit), and after a gap of more than a period the schedule restarts
    half a period on.  max_rate_hz = 0 passes everything."""

    def __init__(self, max_rate_hz: float):
        self.period_ns = int(1e9 / max_rate_hz) if max_rate_hz > 0 else 0
        self._due: dict = {}

    def allow(self, key, t_ns: int) -> bool:
        if not self.period_ns:
            return True
        due = self._due.get(key)
        if due is not None and t_ns < due:
            return False
        due = t_ns if due is None else due
        self._due[key] = max(due + self.period_ns, t_ns + self.period_ns // 2)
        return True


class Subscribers:
    """Which channels have at least one client subscribed (the SDK calls on_subscribe and
    on_unsubscribe on its own threads)."""

    def __init__(self):
        self._lock = threading.Lock()
        self._clients: dict[int, set] = {}

    def add(self, channel_id: int, client_id: int) -> bool:
        """Returns True if this is the channel's first subscriber."""
        with self._lock:
            clients = self._clients.setdefault(channel_id, set())
            first = not clients
            clients.add(client_id)
            return first

    def remove(self, channel_id: int, client_id: int) -> bool:
        """Returns True if the channel has no subscriber left."""
        with self._lock:
            clients = self._clients.get(channel_id, set())
            clients.discard(client_id)
            return not clients

    def count(self) -> int:
        with self._lock:
            return len({c for cs in self._clients.values() for c in cs})


def say(text: str, err: bool = False) -> None:
    print(f'strip-bag: {text}', file=sys.stderr if err else sys.stdout, flush=True)
