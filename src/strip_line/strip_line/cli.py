"""strip-line: start, watch and stop the whole strip stabilizer graph (docs/line.md).

    strip-line run [--config FILE] [--scenario FILE] [--no-record] [--lockstep|--realtime]
    strip-line show-config [--config FILE] [--scenario FILE] [--lockstep|--realtime]
    strip-line check-scenario FILE
    strip-line param list|get|set|dump NODE [NAME [VALUE]]    (strip_line/ros_tools.py)
    strip-line echo TOPIC [--rate HZ] [--count N] [--once]
    strip-line monitor [--rate HZ] [--once]                   (strip_line/terminal_monitor.py)

Every node is its own process (``.venv/bin/<executable> --ros-args --params-file
<generated yaml> -r __node:=<name>``) in its own process group.  The run ends when the
scenario finishes (exit 0), on Ctrl-C (exit 130) or when a critical node dies (exit 1,
naming it; with ``line.on_node_exit.critical: continue`` the others keep running until the
scenario ends).  A non-critical process (the recorder) that dies is restarted with a
back-off and reported on /diagnostics (``strip_line: supervisor``); it never ends the run
nor changes its exit code.
"""

from __future__ import annotations

import argparse
import datetime
import os
import resource
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

from strip_ros_common import dds

from . import live_view, ros_tools
from .config import (
    NON_CRITICAL,
    ConfigError,
    default_scenario_path,
    load_config,
    node_specs,
    on_node_exit_policy,
    params_file_text,
    with_start_parameters,
)
from .process import CRITICAL, Child, ProcessManager, RestartPolicy
from .process import NON_CRITICAL as NON_CRITICAL_CLASS
from .scenario import ScenarioError, load_scenario

RECORDER = 'strip-bag'
PARTS = ('plant', 'controllers', 'scheduler', 'scenario', 'status', 'opcua', 'recorder',
         'foxglove')
PART_KINDS = {'plant': 'strip_sim', 'controllers': 'strip_ppf_controller',
              'scheduler': 'gain_scheduler', 'scenario': 'strip_scenario',
              'status': 'strip_status', 'opcua': 'strip_opcua'}
DEFAULT_DOMAIN_ID = dds.DEFAULT_DOMAIN_ID
RECORDER_NODE = 'strip_bag_record'
RECORDER_STOP_TIMEOUT_S = 30.0
RECORDING_WAIT_S = 10.0
"""A recorded lockstep run: the plant's first step waits up to this (wall) for the recorder
to match every publisher of the loop (strip_sim lockstep.wait_for_recording_s)."""
SUPERVISOR_STATUS = 'strip_line: supervisor'
EXIT_OK, EXIT_NODE_DIED, EXIT_USAGE, EXIT_INTERRUPTED = 0, 1, 2, 130


def _bin_dir() -> Path:
    return Path(sys.prefix) / 'bin'


def _say(text: str) -> None:
    print(f'strip-line: {text}', flush=True)


def _parts(text: str) -> tuple:
    parts = tuple(p.strip() for p in text.split(',') if p.strip())
    bad = [p for p in parts if p not in PARTS]
    if bad or not parts:
        raise argparse.ArgumentTypeError(f'unknown part(s) {bad or text!r}; parts: '
                                         f'{", ".join(PARTS)}')
    return parts


def ros_environment(environ, line) -> tuple[dict, list[str]]:
    """The DDS settings the line runs with, and what to say about them.

    Unless the environment sets them: domain ``line.ros_domain_id`` (42, not ROS's
    default 0), discovery ``line.discovery_range`` (LOCALHOST) and the peers of
    ``line.static_peers``.  A line on domain 0 or with discovery beyond this host is
    never silent: the launcher warns (docs/deploy.md, Security).
    """
    notes = []
    env = dds.line_environment(environ, line.get('ros_domain_id', DEFAULT_DOMAIN_ID),
                               line.get('discovery_range', dds.DEFAULT_DISCOVERY_RANGE),
                               line.get('static_peers') or [])
    merged = dict(environ, **env)
    domain = merged['ROS_DOMAIN_ID']
    scope = merged['ROS_AUTOMATIC_DISCOVERY_RANGE'].upper()
    where = {k: ('line configuration' if k in env else 'environment')
             for k in ('ROS_DOMAIN_ID', 'ROS_AUTOMATIC_DISCOVERY_RANGE')}
    notes.append(f'DDS domain {domain} ({where["ROS_DOMAIN_ID"]}), discovery {scope} '
                 f'({where["ROS_AUTOMATIC_DISCOVERY_RANGE"]})'
                 + (f', static peers {merged["ROS_STATIC_PEERS"]}'
                    if merged.get('ROS_STATIC_PEERS') else ''))
    if scope in ('SUBNET', 'SYSTEM_DEFAULT'):
        notes.append(f'warning: discovery range {scope}: every ROS participant on the '
                     f'subnet on domain {domain} sees this line and can publish to it (a '
                     'tension, a force command); DDS traffic is not authenticated with '
                     'these wheels. Prefer LOCALHOST with ROS_STATIC_PEERS (docs/deploy.md)')
    if domain.strip() in ('0', ''):
        notes.append('warning: domain 0 is the default of every ROS installation: any '
                     'participant started without settings joins this line')
    return env, notes


def recording_plan(line: dict, no_record: bool, only) -> tuple[bool, bool]:
    """(record on this host, hold a lockstep plant's first step for the recorder).  The
    line records unless ``line.record`` is false or ``--no-record`` is given; with
    ``--only`` the recorder runs here only when named, but a plant here still waits for
    the line's recorder on the other host."""
    line_records = bool(line.get('record', True)) and not no_record
    return line_records and (not only or 'recorder' in only), line_records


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
    run.add_argument('--only', type=_parts, metavar='PART[,PART...]',
                     help='start only these parts of the line on this host: '
                     f'{", ".join(PARTS)} (docs/deploy.md)')
    show = sub.add_parser('show-config', help='print the generated ROS parameter file')
    common(show)
    chk = sub.add_parser('check-scenario', help='validate a scenario file')
    chk.add_argument('file')
    sim = sub.add_parser('simulate', help='run the scenario in this process, no DDS, and '
                         'write it as a recording (strip_line/simulate.py)')
    sim.add_argument('--config', help='line configuration YAML (merged over the default)')
    sim.add_argument('--scenario', help='scenario YAML (default: the packaged demo)')
    sim.add_argument('--out', help='bag folder to write (must not exist); without it '
                     'nothing is recorded')
    sim.add_argument('--engine', choices=('compiled', 'python'), default='compiled',
                     help='compiled loop (default) or the core classes sample by sample')
    sim.add_argument('--json', action='store_true', help='print the timings as JSON')
    ros_tools.add_parsers(sub)
    mon = sub.add_parser('monitor', help='live terminal view of a running line (line status '
                         'and diagnostics topics only; strip_line/terminal_monitor.py)')
    mon.add_argument('--rate', type=float, default=4.0, metavar='HZ',
                     help='redraws a second (default 4)')
    mon.add_argument('--once', action='store_true',
                     help='print one view as soon as the line status arrives, then exit')
    mon.add_argument('--config', help='line configuration whose line.ros_domain_id and '
                     'discovery to use (default: the packaged one; the environment wins)')
    mon.add_argument('--timeout', type=float, default=30.0, metavar='S',
                     help='with --once: give up after S seconds without a line status')
    mon.add_argument('--diagnostics-wait', type=float, default=2.5, metavar='S',
                     help='with --once: after the line status, wait up to S seconds for the '
                     'first /diagnostics (published every diagnostics_period_s, default 1 s; '
                     'default 2.5)')
    return ap


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    if args.command in ('param', 'echo', 'monitor'):
        _join_the_line(args)
    if args.command in ('param', 'echo'):
        return ros_tools.main(args)
    if args.command == 'monitor':
        from .terminal_monitor import run as run_monitor
        return run_monitor(args)
    if args.command == 'simulate':
        return _simulate(args)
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


def _simulate(args) -> int:
    import json

    from .simulate import simulate
    if args.out and Path(args.out).exists():
        print(f'strip-line: error: {args.out} exists; give a new folder for the recording',
              file=sys.stderr)
        return EXIT_USAGE
    try:
        result = simulate(args.config, args.scenario, args.out, engine=args.engine,
                          record=bool(args.out), echo=(lambda _t: None) if args.json else
                          print)
    except (ConfigError, ScenarioError, ValueError) as exc:
        print(f'strip-line: error: {exc}', file=sys.stderr)
        return EXIT_USAGE
    if args.json:
        print(json.dumps(result, indent=1))
    return EXIT_OK


def _join_the_line(args) -> None:
    """param, echo and monitor join the line where `strip-line run` puts it: the domain
    and discovery of --config (default: the packaged line.yaml) unless the environment
    sets them."""
    try:
        line = load_config(getattr(args, 'config', None))['line']
    except ConfigError as exc:
        print(f'strip-line: warning: {exc}; using domain {DEFAULT_DOMAIN_ID}, LOCALHOST',
              file=sys.stderr)
        line = {}
    os.environ.update(ros_environment(os.environ, line)[0])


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
    only = getattr(args, 'only', None)
    if only:  # a part of the line on this host; the rest runs elsewhere on the same domain
        kinds = {PART_KINDS[p] for p in only if p in PART_KINDS}
        specs = [s for s in specs if s.kind in kinds]
    stamp = datetime.datetime.now().strftime('%Y-%m-%d_%H-%M-%S')
    record, gate = recording_plan(line, args.no_record, only)
    recorder_exe = _bin_dir() / RECORDER
    if record and not recorder_exe.exists():
        _say('warning: strip-bag is not installed: not recording')
        record = gate = False
    if gate and clock == 'lockstep':
        for s in specs:
            if s.kind == 'strip_sim':
                s.parameters.setdefault('lockstep.wait_for_recording_s', RECORDING_WAIT_S)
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
    ros_env, notes = ros_environment(os.environ, line)
    for note in notes:
        _say(note)
    os.environ.update(ros_env)  # the launcher's own monitor node joins the same graph
    env = dict(os.environ, PYTHONUNBUFFERED='1', OPENBLAS_NUM_THREADS='1',
               OMP_NUM_THREADS='1')
    policy = on_node_exit_policy(line.get('on_node_exit', 'stop'))
    restart = None
    if policy['non_critical'] == 'restart':
        restart = RestartPolicy(initial_s=line.get('restart_delay_s', 0.5),
                                max_s=line.get('restart_delay_max_s', 30.0))
    pm = ProcessManager(line.get('stop_timeout_s', 5.0), restart_policy=restart)
    _say(f'{clock} run of scenario {scenario.name!r} ({scenario.duration_s:g} s simulated), '
         f'{len(specs)} nodes' + (f' ({", ".join(only)} of the line)' if only else '')
         + f'; logs in {log_dir}' + (f', bag {run_dir}' if record else ''))
    interrupted = {'flag': False}

    def on_signal(signum, frame):
        interrupted['flag'] = True

    old_int = signal.signal(signal.SIGINT, on_signal)
    old_term = signal.signal(signal.SIGTERM, on_signal)
    code = EXIT_OK
    dead_reported = set()
    monitor = node = ctx = executor = supervisor_pub = None
    fifo = _fifo_prefixes(line.get('fifo_priority', 0)) if clock == 'realtime' else {}
    try:
        if record:
            rec_argv = recorder_argv(recorder_exe, bag_parent, stamp, params_path,
                                     scenario_path, line.get('recording') or {})
            rec = Child(RECORDER_NODE, rec_argv, log_dir / f'{RECORDER_NODE}.log', env=env,
                        ready_line='strip-bag: recording to',
                        process_class=NON_CRITICAL_CLASS,
                        restart_argv=lambda c: rec_argv + [
                            '--resume', '--gap-reason',
                            f'{c.name} exited with code {c.last_exit}; restarted by strip-line'])
            pm.start(rec, ready_timeout_s=line.get('startup_timeout_s', 60.0))
        live_argv = live_view.command(line, args, str(recorder_exe))
        if live_argv is not None and recorder_exe.exists() and (
                not only or 'foxglove' in only):
            pm.start(Child(live_view.NAME, live_argv, log_dir / f'{live_view.NAME}.log',
                           env=env, process_class=NON_CRITICAL_CLASS))
        for s in specs:
            argv = [str(_bin_dir() / s.executable), '--ros-args', '--params-file',
                    str(params_path), '-r', f'__node:={s.name}']
            argv = fifo.get(s.kind, []) + argv
            pm.start(Child(s.name, argv, log_dir / f'{s.name}.log', env=env,
                           process_class=NON_CRITICAL_CLASS if s.kind in NON_CRITICAL
                           else CRITICAL))
        _write_pids(log_dir, pm)
        monitor, node, ctx, executor = _start_monitor()
        if node is not None:
            supervisor_pub = _supervisor_publisher(node)
        period = line.get('status_period_s', 1.0)
        next_line = next_diag = time.monotonic() + period
        while True:
            if executor is not None:
                executor.spin_once(timeout_sec=0.05)
            else:
                time.sleep(0.05)
            scen = next((c for c in pm.children if c.name == 'strip_scenario'), None)
            if interrupted['flag']:
                # a host without the scenario serves until it is stopped: that is its end
                _say('interrupted: stopping the line' if scen is not None else
                     'stopping this part of the line')
                code = EXIT_INTERRUPTED if scen is not None else EXIT_OK
                break
            if scen is not None and scen.poll() == 0:
                scen.expected_exit = True
                _say(f'scenario {scenario.name!r} finished')
                if any(pm_child_critical(pm, n) for n in dead_reported):
                    code = EXIT_NODE_DIED
                break
            events = pm.supervise()
            for e in events:
                _say(('warning: ' if e.kind != 'restarted' else '') + e.text)
            if any(e.kind == 'restarted' for e in events):
                _write_pids(log_dir, pm)
            # a scenario that ended between its check above and now has finished: the next
            # turn of the loop ends the run (it was reported as a dead node)
            died = [c for c in pm.exited() if c.name not in dead_reported
                    and not (c.name == 'strip_scenario' and c.poll() == 0)]
            for c in died:
                dead_reported.add(c.name)
                _say(f'error: node {c.name} (pid {c.pid}) exited with code {c.poll()}'
                     + ''.join(f'\n    | {t}' for t in c.tail(4)))
            stop_now = False
            for c in died:
                action = policy['critical' if c.critical else 'non_critical']
                if c.critical:
                    code = EXIT_NODE_DIED
                if action == 'stop' or c.name in ('strip_sim', 'strip_scenario'):
                    stop_now = True
                    code = EXIT_NODE_DIED
            if stop_now:
                _say('stopping the line')
                break
            now = time.monotonic()
            if supervisor_pub is not None and (events or died or now >= next_diag):
                _publish_supervisor(supervisor_pub, node, pm, dead_reported)
                next_diag = now + 1.0
            if now >= next_line and monitor is not None and not args.quiet:
                print(monitor.line(), flush=True)
                next_line = now + period
    except RuntimeError as exc:
        _say(f'error: {exc}')
        code = EXIT_NODE_DIED
    except OSError as exc:  # a node that cannot be started (permissions, missing file)
        _say(f'error: cannot start {exc.filename or "a node"}: {exc.strerror or exc}')
        code = EXIT_NODE_DIED
    finally:
        if executor is not None:
            _stop_monitor(node, ctx, executor)
        # the recorder last, with time to write out its queue and close the split: after
        # a long run on a loaded machine that took more than 2 x 5 s, and a SIGKILL
        # leaves the split without its index
        codes = pm.stop_all(last=(RECORDER_NODE,),
                            last_timeout_s=max(RECORDER_STOP_TIMEOUT_S,
                                               line.get('stop_timeout_s', 5.0)))
        signal.signal(signal.SIGINT, old_int)
        signal.signal(signal.SIGTERM, old_term)
    bad = {n: c for n, c in codes.items()
           if c not in (0, -signal.SIGINT, 130) and n not in dead_reported
           and not next((ch.given_up for ch in pm.children if ch.name == n), False)}
    for n, c in bad.items():
        critical = pm_child_critical(pm, n)
        _say(f'{"error" if critical else "warning"}: node {n} stopped with code {c} '
             f'(see {log_dir / (n + ".log")})')
        if critical and code == EXIT_OK:
            code = EXIT_NODE_DIED
    restarts = {c.name: c.restarts for c in pm.children if c.restarts}
    if restarts:
        _say('restarted: ' + ', '.join(f'{n} {k} time(s)' for n, k in sorted(restarts.items())))
    if dead_reported:
        _say('dead node(s): ' + ', '.join(sorted(dead_reported)))
    if record:
        _say(f'bag: {run_dir}')
    return code


def pm_child_critical(pm: ProcessManager, name: str) -> bool:
    return next((c.critical for c in pm.children if c.name == name), True)


def _write_pids(log_dir: Path, pm: ProcessManager) -> None:
    """pids.yaml: node name -> pid (= process group) of its current process."""
    tmp = log_dir / 'pids.yaml.tmp'
    tmp.write_text(''.join(f'{c.name}: {c.pid}\n' for c in pm.children))
    tmp.replace(log_dir / 'pids.yaml')


def recorder_argv(exe, bag_parent, name, params_path, scenario_path, rec: dict) -> list:
    """The strip-bag record command line for line.recording (config.RECORDING_KEYS)."""
    argv = [str(exe), 'record', '--output', str(bag_parent), '--name', name,
            '--params-file', str(params_path), '--scenario', str(scenario_path)]
    options = (('split_duration_s', '--max-bag-duration', 1.0),
               ('split_size_mb', '--max-bag-size', 1e6),
               ('keep_gb', '--keep-size', 1e9),
               ('keep_hours', '--keep-duration', 3600.0),
               ('min_free_mb', '--min-free-space', 1e6))
    for key, flag, scale in options:
        if key in rec:
            value = rec[key] * scale
            argv += [flag, str(int(value)) if flag.endswith(('size', 'space')) else f'{value:g}']
    if not rec.get('continuous', True):
        argv.append('--no-continuous')
    if rec.get('snapshot', False):
        argv += ['--snapshot', '--snapshot-before', f"{rec.get('snapshot_before_s', 60.0):g}",
                 '--snapshot-after', f"{rec.get('snapshot_after_s', 60.0):g}"]
    return argv


def supervisor_status(pm: ProcessManager, dead: set) -> tuple[int, str, dict]:
    """(level 0/1/2, message, key values) of the process supervision (ROS-free).

    WARN while a non-critical process is down or after it was restarted (the message
    says which, how often and when); ERROR while a critical one is dead.
    """
    values, down, restarted, lost = {}, [], [], []
    now = time.monotonic()
    for c in pm.children:
        if c.expected_exit:
            state = 'finished'
        elif c.given_up:
            state = 'given up'
            lost.append(c.name)
        elif c.lost_s is not None:
            state = 'restarting'
            down.append(f'{c.name} lost (exit {c.last_exit}), restart in '
                        f'{max(0.0, c.restart_due_s - now):.1f} s')
        elif c.poll() is not None:
            state = 'dead'
            lost.append(c.name)
        else:
            state = 'running'
        values[f'{c.name}.class'] = c.process_class
        values[f'{c.name}.state'] = state
        values[f'{c.name}.pid'] = str(c.pid)
        values[f'{c.name}.restarts'] = str(c.restarts)
        if c.restarts:
            restarted.append(f'{c.name} restarted {c.restarts} time(s), last exit code '
                             f'{c.last_exit}')
    critical_dead = [n for n in lost if pm_child_critical(pm, n)]
    if critical_dead:
        return 2, 'critical process(es) dead: ' + ', '.join(critical_dead), values
    if down or lost:
        return 1, '; '.join(down + [f'{n} dead (not restarted, exit '
                                    f'{next(c.last_exit for c in pm.children if c.name == n)})'
                                    for n in lost]), values
    if restarted:
        return 1, '; '.join(restarted), values
    return 0, 'every process running', values


def _supervisor_publisher(node):
    from diagnostic_msgs.msg import DiagnosticArray

    from strip_ros_common import qos, topics
    return node.create_publisher(DiagnosticArray, topics.DIAGNOSTICS, qos.events())


def _publish_supervisor(pub, node, pm, dead) -> None:
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
    level, message, values = supervisor_status(pm, dead)
    status = DiagnosticStatus(level=bytes([level]), name=SUPERVISOR_STATUS, message=message,
                              hardware_id='strip_line',
                              values=[KeyValue(key=k, value=v) for k, v in values.items()])
    msg = DiagnosticArray(status=[status])
    msg.header.stamp = node.get_clock().now().to_msg()
    pub.publish(msg)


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
        soft = resource.getrlimit(resource.RLIMIT_RTPRIO)[0]
        limit = 'unlimited' if soft == resource.RLIM_INFINITY else str(soft)
        _say(f'warning: SCHED_FIFO priority {priority} is not permitted here (needs '
             f'CAP_SYS_NICE or an rtprio limit of at least {priority}, here {limit}: a '
             'limits.d entry for the user\'s group, docs/deploy.md "Real time without '
             'root"): normal scheduling, so loops may close late; the plant status '
             'reports the share')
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
