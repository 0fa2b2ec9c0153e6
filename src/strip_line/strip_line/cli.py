"""strip-line: start, watch and stop the whole strip stabilizer graph (docs/line.md).

    strip-line run [--config FILE] [--scenario FILE] [--no-record] [--lockstep|--realtime]
    strip-line show-config [--config FILE] [--scenario FILE] [--lockstep|--realtime]
    strip-line check-scenario FILE
    strip-line param list|get|set|dump NODE [NAME [VALUE]]    (strip_line/ros_tools.py)
    strip-line echo TOPIC [--rate HZ] [--count N] [--once]
    strip-line monitor [--rate HZ] [--once]                   (strip_line/terminal_monitor.py)

Every node is its own process (``.venv/bin/<executable> --ros-args --params-file
<generated yaml> -r __node:=<name>``) in its own process group.  The run ends when the
scenario finishes (exit 0), on Ctrl-C (exit 130) or when a node dies (exit 1, naming it;
with ``line.on_node_exit: continue`` the others keep running until the scenario ends).
"""

from __future__ import annotations

import argparse
import datetime
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

from . import live_view, ros_tools
from .config import (
    NON_CRITICAL,
    ConfigError,
    default_scenario_path,
    load_config,
    node_specs,
    params_file_text,
    with_start_parameters,
)
from .process import Child, ProcessManager
from .scenario import ScenarioError, load_scenario

RECORDER = 'strip-bag'
EXIT_OK, EXIT_NODE_DIED, EXIT_USAGE, EXIT_INTERRUPTED = 0, 1, 2, 130


def _bin_dir() -> Path:
    return Path(sys.prefix) / 'bin'


def _say(text: str) -> None:
    print(f'strip-line: {text}', flush=True)


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog='strip-line', description='Run the strip stabilizer '
                                 'line: plant, controllers, scheduler, scenario, recorder.')
    sub = ap.add_subparsers(dest='command', required=True)

    def common(p):
        p.add_argument('--config', help='line configuration YAML (merged over the default)')
        p.add_argument('--scenario', help='scenario YAML (default: the packaged demo)')
        g = p.add_mutually_exclusive_group()
        g.add_argument('--lockstep', dest='clock', action='store_const', const='lockstep',
                       help='simulated time, the plant steps when every controller answered')
        g.add_argument('--realtime', dest='clock', action='store_const', const='realtime',
                       help='the plant steps on the wall clock')

    run = sub.add_parser('run', help='run the line until the scenario ends or Ctrl-C')
    common(run)
    run.add_argument('--no-record', action='store_true', help='do not start the recorder')
    run.add_argument('--bag-dir', help='parent folder of the bags (default: line.bag_dir)')
    run.add_argument('--quiet', action='store_true', help='no live status line')
    live_view.add_options(run)
    show = sub.add_parser('show-config', help='print the generated ROS parameter file')
    common(show)
    chk = sub.add_parser('check-scenario', help='validate a scenario file')
    chk.add_argument('file')
    ros_tools.add_parsers(sub)
    mon = sub.add_parser('monitor', help='live terminal view of a running line (line status '
                         'and diagnostics topics only; strip_line/terminal_monitor.py)')
    mon.add_argument('--rate', type=float, default=4.0, metavar='HZ',
                     help='redraws a second (default 4)')
    mon.add_argument('--once', action='store_true',
                     help='print one view as soon as the line status arrives, then exit')
    mon.add_argument('--timeout', type=float, default=30.0, metavar='S',
                     help='with --once: give up after S seconds without a line status')
    return ap


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    if args.command in ('param', 'echo'):
        return ros_tools.main(args)
    if args.command == 'monitor':
        from .terminal_monitor import run as run_monitor
        return run_monitor(args)
    try:
        if args.command == 'check-scenario':
            sc = load_scenario(args.file)
            _say(f'{args.file}: scenario {sc.name!r} is valid: {sc.duration_s:g} s, '
                 f'{len(sc.segments)} tension changes, {len(sc.actions)} parameter changes')
            return EXIT_OK
        cfg = load_config(args.config)
        clock = args.clock or cfg['line'].get('clock', 'lockstep')
        scenario_path = Path(args.scenario) if args.scenario else default_scenario_path()
        scenario = load_scenario(scenario_path)
        cfg = with_start_parameters(cfg, scenario.start_parameters, str(scenario_path))
        specs = node_specs(cfg, clock, str(scenario_path.resolve()))
    except (ConfigError, ScenarioError) as exc:
        print(f'strip-line: error: {exc}', file=sys.stderr)
        return EXIT_USAGE
    if args.command == 'show-config':
        sys.stdout.write(params_file_text(specs))
        return EXIT_OK
    return run(cfg, clock, scenario, scenario_path, specs, args)


def run(cfg, clock, scenario, scenario_path, specs, args) -> int:
    line = cfg['line']
    missing = [s for s in specs if not (_bin_dir() / s.executable).exists()]
    for s in missing:
        if s.kind == 'gain_scheduler':
            _say(f'warning: {s.executable} is not installed: running without the gain '
                 'scheduler (controllers keep their configured k_ppf)')
        else:
            print(f'strip-line: error: {_bin_dir() / s.executable} not found (run '
                  'scripts/bootstrap.sh)', file=sys.stderr)
            return EXIT_USAGE
    specs = [s for s in specs if s not in missing]
    if not any(s.kind == 'gain_scheduler' for s in specs):
        for s in specs:
            if s.kind == 'strip_scenario':
                s.parameters['targets.scheduler'] = ''
    stamp = datetime.datetime.now().strftime('%Y-%m-%d_%H-%M-%S')
    record = line.get('record', True) and not args.no_record
    recorder_exe = _bin_dir() / RECORDER
    if record and not recorder_exe.exists():
        _say('warning: strip-bag is not installed: not recording')
        record = False
    bag_parent = Path(args.bag_dir or line.get('bag_dir', 'bags'))
    run_dir = (bag_parent / stamp) if record else Path(line.get('log_dir', 'log')) / stamp
    try:
        if record:
            bag_parent.mkdir(parents=True, exist_ok=True)
        log_dir = Path(line.get('log_dir', 'log')) / stamp
        log_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        print(f'strip-line: error: cannot create {exc.filename}: {exc.strerror}',
              file=sys.stderr)
        return EXIT_USAGE
    params_path = log_dir / 'params.yaml'
    params_path.write_text(params_file_text(specs))
    shutil.copyfile(scenario_path, log_dir / 'scenario.yaml')
    env = dict(os.environ, PYTHONUNBUFFERED='1', OPENBLAS_NUM_THREADS='1',
               OMP_NUM_THREADS='1')
    pm = ProcessManager(line.get('stop_timeout_s', 5.0))
    _say(f'{clock} run of scenario {scenario.name!r} ({scenario.duration_s:g} s simulated), '
         f'{len(specs)} nodes; logs in {log_dir}' + (f', bag {run_dir}' if record else ''))
    interrupted = {'flag': False}

    def on_signal(signum, frame):
        interrupted['flag'] = True

    old_int = signal.signal(signal.SIGINT, on_signal)
    old_term = signal.signal(signal.SIGTERM, on_signal)
    code = EXIT_OK
    dead_reported = set()
    off_path_exited = set()  # NON_CRITICAL processes that ended: reported, not fatal
    monitor = node = ctx = executor = None
    fifo = _fifo_prefixes(line.get('fifo_priority', 0)) if clock == 'realtime' else {}
    try:
        if record:
            rec = Child('strip_bag_record',
                        [str(recorder_exe), 'record', '--output', str(bag_parent), '--name',
                         stamp, '--params-file', str(params_path), '--scenario',
                         str(scenario_path)],
                        log_dir / 'strip_bag_record.log', env=env,
                        ready_line='strip-bag: recording to')
            pm.start(rec, ready_timeout_s=line.get('startup_timeout_s', 60.0))
        live_argv = live_view.command(line, args, str(recorder_exe))
        if live_argv is not None and recorder_exe.exists():
            pm.start(Child(live_view.NAME, live_argv, log_dir / f'{live_view.NAME}.log',
                           env=env))
        for s in specs:
            argv = [str(_bin_dir() / s.executable), '--ros-args', '--params-file',
                    str(params_path), '-r', f'__node:={s.name}']
            argv = fifo.get(s.kind, []) + argv
            pm.start(Child(s.name, argv, log_dir / f'{s.name}.log', env=env))
        (log_dir / 'pids.yaml').write_text(''.join(
            f'{c.name}: {c.pid}\n' for c in pm.children))
        monitor, node, ctx, executor = _start_monitor()
        period = line.get('status_period_s', 1.0)
        next_line = time.monotonic() + period
        on_exit = line.get('on_node_exit', 'stop')
        while True:
            if executor is not None:
                executor.spin_once(timeout_sec=0.05)
            else:
                time.sleep(0.05)
            if interrupted['flag']:
                _say('interrupted: stopping the line')
                code = EXIT_INTERRUPTED
                break
            scen = next(c for c in pm.children if c.name == 'strip_scenario')
            if scen.poll() is not None and scen.poll() == 0:
                scen.expected_exit = True
                _say(f'scenario {scenario.name!r} finished')
                if dead_reported:
                    code = EXIT_NODE_DIED
                break
            for c in pm.exited():
                if c.name == live_view.NAME:  # optional: the line runs on without it
                    c.expected_exit = True
                    _say(f'warning: the Foxglove server stopped (code {c.poll()}); the line '
                         'runs on without it' + ''.join(f'\n    | {t}' for t in c.tail(2)))
            died = [c for c in pm.exited()
                    if c.name not in dead_reported and c.name not in off_path_exited]
            for c in [c for c in died if c.name in NON_CRITICAL]:
                off_path_exited.add(c.name)
                _say(f'warning: {c.name} (pid {c.pid}) exited with code {c.poll()}; it is off '
                     'the control path: the line goes on' +
                     ''.join(f'\n    | {t}' for t in c.tail(4)))
            died = [c for c in died if c.name not in NON_CRITICAL]
            for c in died:
                dead_reported.add(c.name)
                _say(f'error: node {c.name} (pid {c.pid}) exited with code {c.poll()}'
                     + ''.join(f'\n    | {t}' for t in c.tail(4)))
            if died:
                code = EXIT_NODE_DIED
                if on_exit == 'stop' or any(c.name in ('strip_sim', 'strip_scenario',
                                                       'strip_bag_record') for c in died):
                    _say('stopping the line')
                    break
            now = time.monotonic()
            if now >= next_line and monitor is not None and not args.quiet:
                print(monitor.line(), flush=True)
                next_line = now + period
    except RuntimeError as exc:
        _say(f'error: {exc}')
        code = EXIT_NODE_DIED
    finally:
        if executor is not None:
            _stop_monitor(node, ctx, executor)
        codes = pm.stop_all(last=('strip_bag_record',))
        signal.signal(signal.SIGINT, old_int)
        signal.signal(signal.SIGTERM, old_term)
    bad = {n: c for n, c in codes.items()
           if c not in (0, -signal.SIGINT, 130) and n not in dead_reported
           and n != live_view.NAME and n not in off_path_exited}
    if code == EXIT_OK and bad:
        for n, c in bad.items():
            _say(f'error: node {n} stopped with code {c} (see {log_dir / (n + ".log")})')
        code = EXIT_NODE_DIED
    if dead_reported:
        _say('dead node(s): ' + ', '.join(sorted(dead_reported)))
    if record:
        _say(f'bag: {run_dir}')
    return code


def _fifo_prefixes(priority: int) -> dict:
    """Node kind -> ['chrt', '-f', N] for a real-time run, where SCHED_FIFO is permitted.

    As ros2_control's controller manager does for its loop: the 1 kHz loop (plant,
    controllers) at `priority`, everything else at normal priority.  (With the recorder,
    scheduler and scenario under SCHED_FIFO too, their demand passed the two cores and a
    run stalled: the kernel's own threads starved.)  Where the user may not (no root,
    CAP_SYS_NICE or rtprio limit) a warning and normal scheduling.
    """
    if not priority:
        return {}
    chrt = shutil.which('chrt')
    if chrt is None or subprocess.run([chrt, '-f', str(priority), 'true'],
                                      capture_output=True).returncode != 0:
        _say(f'warning: SCHED_FIFO priority {priority} is not permitted here (needs '
             'CAP_SYS_NICE or an rtprio limit in /etc/security/limits.conf): normal '
             'scheduling, so loops may close late; the plant status reports the share')
        return {}
    _say(f'SCHED_FIFO priority {priority} for the plant and the controllers')
    loop = [chrt, '-f', str(priority)]
    return {'strip_sim': loop, 'strip_ppf_controller': loop}


def _start_monitor():
    """An rclpy context and monitor node in this process (None if rclpy is missing)."""
    try:
        import rclpy
        from rclpy.experimental import EventsExecutor

        from .monitor import LineMonitor
    except ImportError:
        return None, None, None, None
    ctx = rclpy.Context()
    rclpy.init(context=ctx, signal_handler_options=rclpy.SignalHandlerOptions.NO)
    node = rclpy.create_node('strip_line_monitor', context=ctx)
    executor = EventsExecutor(context=ctx)
    executor.add_node(node)
    return LineMonitor(node), node, ctx, executor


def _stop_monitor(node, ctx, executor) -> None:
    import rclpy
    try:
        executor.remove_node(node)
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=ctx)


if __name__ == '__main__':
    raise SystemExit(main())
