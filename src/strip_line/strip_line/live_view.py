"""The Foxglove WebSocket server that `strip-line run` starts beside the line.

It is `strip-bag live` in its own process (not on the control path): line options and
configuration keys map to its command line.  It is optional: if it cannot start (port
taken, bad certificate) or dies, the launcher says so, the line runs on, and the server is
restarted with a back-off (a non-critical process, process.RestartPolicy).
"""

from __future__ import annotations

NAME = 'strip_foxglove'


def add_options(run) -> None:
    """strip-line run options of the live view (override line.foxglove_* of the config)."""
    g = run.add_argument_group('live view (Foxglove WebSocket server, docs/live.md)')
    g.add_argument('--no-foxglove', action='store_true',
                   help='do not start the Foxglove server')
    g.add_argument('--foxglove-port', type=int, metavar='PORT',
                   help='TCP port (default: line.foxglove_port, 8765)')
    g.add_argument('--foxglove-host', metavar='ADDR',
                   help='listen address (default 127.0.0.1); another address needs '
                   '--foxglove-allow-remote')
    g.add_argument('--foxglove-allow-remote', action='store_true',
                   help='permit a non-loopback --foxglove-host (prints a warning: the '
                   'protocol has no authentication)')
    g.add_argument('--max-rate-hz', type=float, metavar='HZ',
                   help='at most HZ messages a second per topic to the clients (0 = all)')
    g.add_argument('--foxglove-parameters', action='store_true',
                   help='let Foxglove clients set parameters and call services')


def command(line: dict, args, exe: str) -> list[str] | None:
    """argv of the server process, or None when it is off."""
    if getattr(args, 'no_foxglove', False) or not line.get('foxglove', True):
        return None
    port = args.foxglove_port if args.foxglove_port is not None \
        else line.get('foxglove_port', 8765)
    host = args.foxglove_host or line.get('foxglove_host', '127.0.0.1')
    rate = args.max_rate_hz if args.max_rate_hz is not None \
        else line.get('foxglove_max_rate_hz', 0.0)
    argv = [exe, 'live', '--host', str(host), '--port', str(port), '--max-rate-hz',
            f'{float(rate):g}']
    if args.foxglove_allow_remote or line.get('foxglove_allow_remote', False):
        argv.append('--allow-remote')
    if args.foxglove_parameters or line.get('foxglove_parameters', False):
        argv.append('--parameters')
    cert, key = line.get('foxglove_tls_cert', ''), line.get('foxglove_tls_key', '')
    if cert:
        argv += ['--tls-cert', cert, '--tls-key', key]
    return argv
