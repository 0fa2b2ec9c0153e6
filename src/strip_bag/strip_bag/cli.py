"""`strip-bag`: record, play, info, analyze, identify and recover strip stabilizer sessions;
serve the live line or a recording to Foxglove.

User errors print one line `strip-bag: error: ...` and exit 2; rclpy is imported only by
`record`, `play` and `live`.
"""

import argparse
import os
import platform
import sys
import time
from pathlib import Path


class UsageError(Exception):
    """A bad path, option or file, reported in one line."""


def _positive(kind):
    def parse(text):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f'not a number: {text!r}') from None
        if value < 0:
            raise argparse.ArgumentTypeError(f'must be >= 0: {text!r}')
        return value
    return parse


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog='strip-bag', description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest='command', required=True)

    rec = sub.add_parser('record', help='record the graph to DIR/NAME (MCAP, rosbag2 layout)')
    rec.add_argument('--output', required=True, metavar='DIR', help='parent folder of the bag')
    rec.add_argument('--name', help='bag folder name (default: local time)')
    rec.add_argument('--topics', nargs='+', metavar='T', help='record only these topics')
    rec.add_argument('--params-file', metavar='FILE', help='parameter file to store in the bag')
    rec.add_argument('--scenario', metavar='FILE', help='scenario file to store in the bag')
    rec.add_argument('--compression', choices=('zstd', 'lz4', 'none'), default='zstd')
    rec.add_argument('--chunk-interval', type=_positive(float), default=0.5, metavar='S',
                     help='close a chunk at least every S seconds (bounds SIGKILL loss)')
    rec.add_argument('--chunk-size', type=_positive(int), default=1 << 20, metavar='BYTES')
    rec.add_argument('--max-bag-size', type=_positive(int), default=0, metavar='BYTES')
    rec.add_argument('--max-bag-duration', type=_positive(float), default=0.0, metavar='S')
    rec.add_argument('--keep-size', type=_positive(int), default=0, metavar='BYTES',
                     help='retention: delete the oldest whole splits beyond this size')
    rec.add_argument('--keep-duration', type=_positive(float), default=0.0, metavar='S',
                     help='retention: delete the splits that ended more than S before the '
                     'newest message')
    rec.add_argument('--min-free-space', type=_positive(int), default=64_000_000,
                     metavar='BYTES', help='below this free space, close the bag cleanly, '
                     'stop writing and raise an alarm')
    rec.add_argument('--resume', action='store_true',
                     help='continue the bag DIR/NAME in a new split (a restarted recorder)')
    rec.add_argument('--gap-reason', metavar='TEXT', help='why the recording was interrupted '
                     '(with --resume; stored with the gap)')
    rec.add_argument('--no-continuous', action='store_true',
                     help='no continuous recording (with --snapshot: only the fault bags)')
    rec.add_argument('--snapshot', action='store_true',
                     help='ring buffer: a bag of the time around every fault (a status '
                     'turning ERROR) and every call of ~/snapshot, in DIR/NAME/snapshots/')
    rec.add_argument('--snapshot-before', type=_positive(float), default=60.0, metavar='S')
    rec.add_argument('--snapshot-after', type=_positive(float), default=60.0, metavar='S')
    rec.add_argument('--queue-size', type=_positive(int), default=200_000, metavar='N')
    rec.add_argument('--discovery-period', type=_positive(float), default=0.5, metavar='S')

    play = sub.add_parser('play', help='republish a recording with its original timing')
    play.add_argument('bag', metavar='BAG')
    play.add_argument('--rate', type=_positive(float), default=1.0, help='speed factor')
    play.add_argument('--topics', nargs='+', metavar='T', help='play only these topics')
    play.add_argument('--loop', action='store_true', help='play again and again')
    play.add_argument('--clock', action='store_true',
                      help='publish /clock from the recording time (for use_sim_time)')
    play.add_argument('--clock-rate', type=_positive(float), default=100.0, metavar='HZ')
    play.add_argument('--start-delay', type=_positive(float), default=0.5, metavar='S',
                      help='wait this long after creating publishers (discovery)')

    info = sub.add_parser('info', help='duration, topics, types, counts, rates, size')
    info.add_argument('bag', metavar='BAG')

    ana = sub.add_parser('analyze', help='vibration, spectra, flatness, gains, faults')
    ana.add_argument('bag', metavar='BAG')
    ana.add_argument('--out', metavar='DIR', help='output folder (default: BAG/analysis)')
    ana.add_argument('--window', type=_positive(float), default=0.5, metavar='S',
                     help='sliding window of RMS and peak [s]')
    ana.add_argument('--no-progress', action='store_true')

    ident = sub.add_parser('identify', help='DC gain, K_crit, modes and a calibrated model '
                           'from a commissioning recording')
    ident.add_argument('bag', metavar='BAG')
    ident.add_argument('--out', metavar='DIR', help='output folder (default: '
                       'BAG/identification)')
    ident.add_argument('--json', action='store_true', help='print the result as JSON')
    ident.add_argument('--roll-hz', type=_positive(float), metavar='HZ',
                       help='roll-tone frequency to fit out (default: the plant parameter '
                       'in the recording)')
    ident.add_argument('--tension-offset', type=float, metavar='N',
                       help='a known offset of the tension reading [N], held in the fit '
                       '(default: fitted when the recording has 3 tensions or more, else 0)')

    from strip_bag.serve_cli import add_server_parsers
    add_server_parsers(sub, _positive)

    recv = sub.add_parser('recover', help='rebuild a complete, indexed copy of a damaged bag')
    recv.add_argument('bag', metavar='BAG')
    recv.add_argument('--output', metavar='NEW_BAG',
                      help='new bag folder (default: BAG-recovered)')
    return parser


def cmd_record(args) -> int:
    from strip_bag.bagwriter import (BagWriter, NamedRecordings, QueuedBagWriter, SnapshotRing,
                                     copy_into_bag)
    from strip_bag.record import bag_folder
    output = Path(args.output)
    for label, path in (('parameter file', args.params_file), ('scenario', args.scenario)):
        if path and not Path(path).is_file():
            raise UsageError(f'{label} {path} does not exist')
    if args.name and (os.sep in args.name or args.name in ('.', '..')):
        raise UsageError(f'--name must be a plain folder name, not {args.name!r}')
    if args.no_continuous and not args.snapshot:
        raise UsageError('--no-continuous without --snapshot would record nothing')
    if args.resume and not args.name:
        raise UsageError('--resume needs the --name of the bag to continue')
    folder = bag_folder(output, args.name)
    if folder.exists() and not args.resume:
        raise UsageError(f'{folder} exists already; choose another --name')
    try:
        output.mkdir(parents=True, exist_ok=True)
        if not os.access(output, os.W_OK):
            raise PermissionError(13, 'Permission denied')
        options = dict(compression=args.compression, chunk_size=args.chunk_size,
                       chunk_interval_s=args.chunk_interval)
        ring = None
        if args.snapshot:
            ring = SnapshotRing(folder / 'snapshots', folder.name + '_snapshot',
                                args.snapshot_before, args.snapshot_after,
                                bag_options=options)
        if args.no_continuous:
            bag = None
            folder.mkdir(exist_ok=True)
        else:
            bag = BagWriter(folder, max_bag_size=args.max_bag_size,
                            max_bag_duration_s=args.max_bag_duration, keep_bytes=args.keep_size,
                            keep_duration_s=args.keep_duration,
                            min_free_bytes=args.min_free_space, resume=args.resume, **options)
        for label, path, stored in (('parameter file', args.params_file, 'params.yaml'),
                                    ('scenario', args.scenario, 'scenario.yaml')):
            if path and bag is not None:
                if not (args.resume and (folder / stored).exists()):
                    copy_into_bag(bag, path, stored)
                else:
                    bag.add_attachment(stored, Path(path).read_bytes())
            if path and ring is not None:
                ring.add_attachment(stored, Path(path).read_bytes())
        session = {'started': time.strftime('%Y-%m-%dT%H:%M:%S%z'),
                   'host': platform.node(), 'command': ' '.join(sys.argv),
                   'params_file': str(args.params_file or ''),
                   'scenario_file': str(args.scenario or ''),
                   'ros_domain_id': os.environ.get('ROS_DOMAIN_ID', '0')}
        if bag is not None:
            bag.add_metadata('strip_bag_session', session)
            bag.custom_data.update({'strip_bag.' + k: v for k, v in session.items()})
        if ring is not None:
            ring.metadata.append(('strip_bag_session', session))
        named = NamedRecordings(folder / 'named', bag_options=options)
        named.metadata.append(('strip_bag_session', session))
        for label, path, stored in (('parameter file', args.params_file, 'params.yaml'),
                                    ('scenario', args.scenario, 'scenario.yaml')):
            if path:
                named.add_attachment(stored, Path(path).read_bytes())
    except OSError as exc:
        raise UsageError(f'cannot write the bag in {output}: {exc.strerror or exc}') from None
    from strip_bag.record import run
    return run(QueuedBagWriter(bag, args.queue_size, snapshot=ring, named=named), args.topics,
               args.discovery_period, args.gap_reason)


def cmd_play(args) -> int:
    from strip_bag.bagreader import open_bag
    from strip_bag.play import play
    return play(open_bag(args.bag), rate=args.rate, topics=args.topics, loop=args.loop,
                clock=args.clock, clock_rate_hz=args.clock_rate, start_delay_s=args.start_delay)


def cmd_info(args) -> int:
    from strip_bag.info import bag_info, format_info
    print(format_info(bag_info(args.bag)))
    return 0


def cmd_analyze(args) -> int:
    from strip_bag.analyze import analyze
    out = Path(args.out) if args.out else None
    summary = analyze(args.bag, out, window_s=args.window, progress=not args.no_progress)
    print(summary)
    return 0


def cmd_identify(args) -> int:
    # one BLAS thread: the fit factors K(T) many times, multi-threaded OpenBLAS on busy
    # cores is several times slower
    os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
    import json

    from strip_bag.identify import identify, summary
    result = identify(args.bag, args.out, roll_hz=args.roll_hz,
                      tension_offset_n=args.tension_offset)
    print(json.dumps(result, indent=1) if args.json else summary(result))
    return 0


def cmd_recover(args) -> int:
    from strip_bag.recover import recover
    report = recover(args.bag, args.output)
    print(report.text())
    return 0 if report.ok else 1


def cmd_live(args) -> int:
    from strip_bag.serve_cli import cmd_live
    return cmd_live(args)


def cmd_serve(args) -> int:
    from strip_bag.serve_cli import cmd_serve
    return cmd_serve(args)


COMMANDS = {'record': cmd_record, 'play': cmd_play, 'info': cmd_info,
            'analyze': cmd_analyze, 'identify': cmd_identify, 'recover': cmd_recover,
            'live': cmd_live, 'serve': cmd_serve}


def main(argv=None) -> int:
    from strip_bag.bagreader import BagError
    from strip_bag.foxglove_server import ServerConfigError
    args = build_parser().parse_args(argv)
    if args.command in ('record', 'play', 'live'):
        from strip_ros_common.dds import join_the_line
        join_the_line()  # with nothing set, the domain and discovery strip-line uses
    try:
        return COMMANDS[args.command](args)
    except (UsageError, BagError, ServerConfigError) as exc:
        print(f'strip-bag: error: {exc}', file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        return 0


if __name__ == '__main__':
    sys.exit(main())
