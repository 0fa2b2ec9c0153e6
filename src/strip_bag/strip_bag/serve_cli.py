"""Options and commands of `strip-bag live` (the running line) and `strip-bag serve BAG`."""

from __future__ import annotations

from strip_bag import foxglove_server as fs


def add_server_options(p, positive) -> None:
    p.add_argument('--host', default=fs.DEFAULT_HOST,
                   help='address to listen on (default 127.0.0.1; another one needs '
                   '--allow-remote)')
    p.add_argument('--port', type=int, default=fs.DEFAULT_PORT,
                   help='TCP port (default 8765; 0 = any free port)')
    p.add_argument('--allow-remote', action='store_true',
                   help='permit a non-loopback --host (no authentication: prints a warning)')
    p.add_argument('--tls-cert', metavar='PEM', help='certificate: serve wss:// only')
    p.add_argument('--tls-key', metavar='PEM', help='private key (PKCS#8) of --tls-cert')
    p.add_argument('--backlog', type=int, default=fs.DEFAULT_BACKLOG, metavar='N',
                   help='messages queued per client before its oldest are dropped')
    p.add_argument('--topics', nargs='+', metavar='T', help='serve only these topics')


def add_server_parsers(sub, positive) -> None:
    live = sub.add_parser('live', help='Foxglove WebSocket server on the running line')
    add_server_options(live, positive)
    live.add_argument('--max-rate-hz', type=positive(float), default=0.0, metavar='HZ',
                      help='at most HZ messages per second per topic to the clients '
                      '(0 = every message)')
    live.add_argument('--nice', type=int, default=10, metavar='N',
                      help='run at niceness +N (default 10: the loop gets the CPU first)')
    live.add_argument('--parameters', action='store_true',
                      help="let clients get and set ROS parameters and call the graph's "
                      'Trigger/SetBool services (off by default)')

    serve = sub.add_parser('serve', help='serve a recording to Foxglove with playback '
                           'controls (play, pause, seek, speed)')
    serve.add_argument('bag', metavar='BAG')
    add_server_options(serve, positive)
    serve.add_argument('--rate', type=positive(float), default=1.0,
                       help='initial speed factor (Foxglove can change it)')
    serve.add_argument('--play', action='store_true',
                       help='start playing when the first client subscribes (default: '
                       'paused until a client presses play)')
    serve.add_argument('--loop', action='store_true', help='start again at the end')


def options_from(args, **extra) -> fs.ServerOptions:
    return fs.ServerOptions(host=args.host, port=args.port, allow_remote=args.allow_remote,
                            tls_cert=args.tls_cert, tls_key=args.tls_key,
                            backlog=args.backlog, **extra)


def cmd_live(args) -> int:
    from strip_bag.live import run
    options = options_from(args, max_rate_hz=args.max_rate_hz, parameters=args.parameters)
    fs.check_options(options)
    return run(options, args.topics, nice=args.nice)


def cmd_serve(args) -> int:
    from strip_bag.bagreader import open_bag
    from strip_bag.serve import serve
    options = options_from(args, name=f'strip-bag serve {args.bag}')
    fs.check_options(options)
    return serve(open_bag(args.bag), options, args.topics, speed=args.rate, play=args.play,
                 loop=args.loop)
