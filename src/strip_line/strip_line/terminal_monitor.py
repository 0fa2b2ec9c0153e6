"""`strip-line monitor`: a live terminal view of a running line (works over SSH).

Attaches to the line on the shell's ROS_DOMAIN_ID (started by `strip-line run`, node by
node with `ros2 run`, or replayed by `strip-bag play`) and reads only two topics: the
line status `/strip/line_status` (keys in strip_ros_common.status_keys) and
`/diagnostics`.  Shows the line (state, mode, time, tension, K_PPF against K_crit, bow,
vibration, alarms), one row per channel (gap, position, vibration, force use, state) and
every node status that is not OK; redrawn with rich a few times a second.
:func:`render` is ROS-free (a dict of statuses in, a rich renderable out).
"""

from __future__ import annotations

import math
import sys
import time

from rich.console import Console, Group
from rich.live import Live
from rich.table import Table
from rich.text import Text

from strip_ros_common import status_keys as K

LEVELS = {0: ('OK', 'green'), 1: ('WARN', 'yellow'), 2: ('ERROR', 'bold red'),
          3: ('STALE', 'magenta')}
KGF = 9.80665


def _num(values: dict, key: str) -> float:
    try:
        return float(values[key])
    except (KeyError, TypeError, ValueError):
        return math.nan


def _fmt(value: float, scale: float = 1.0, digits: int = 1, unit: str = '') -> str:
    if not math.isfinite(value):
        return '-'
    return f'{value * scale:.{digits}f}{unit}'


def _level(level) -> Text:
    name, style = LEVELS.get(int(level), (str(level), ''))
    return Text(name, style=style)


def split_statuses(statuses: dict) -> tuple[dict, dict, list]:
    """{name: (level, message, values)} of /strip/line_status -> (line values, channel
    number -> (level, message, values), alarms [(name, level, message, values)])."""
    line = statuses.get(K.LINE, (0, '', {}))[2]
    channels, alarms = {}, []
    for name, status in statuses.items():
        if name.startswith(K.CHANNEL_PREFIX):
            try:
                channels[int(name[len(K.CHANNEL_PREFIX):])] = status
            except ValueError:
                continue
        elif name.startswith(K.ALARM_PREFIX):
            alarms.append((name[len(K.ALARM_PREFIX):],) + tuple(status))
    return line, dict(sorted(channels.items())), sorted(alarms)


def render(statuses: dict, diagnostics: dict, age_s: float | None = None):
    """The view: line summary, channel table, alarms, node statuses that are not OK.

    statuses: the last /strip/line_status as {name: (level, message, {key: value})};
    diagnostics: the last status per name from /diagnostics, same shape; age_s: seconds
    since the line status arrived (None: never)."""
    if not statuses:
        return Text('waiting for /strip/line_status (is the line running on this '
                    'ROS_DOMAIN_ID?)', style='yellow')
    line, channels, alarms = split_statuses(statuses)
    level = statuses.get(K.LINE, (0, '', {}))[0]
    tension = _num(line, K.TENSION_N)
    k_ppf, k_crit = _num(line, K.K_PPF_N_PER_M), _num(line, K.K_CRIT_N_PER_M)
    ratio = k_ppf / k_crit if k_crit and math.isfinite(k_crit) else math.nan
    head = Text()
    head.append('strip line  ', style='bold')
    head.append(f"{line.get(K.LINE_STATE, '?')}", style='bold')
    head.append('  ')
    head.append_text(_level(level))
    head.append(f"  mode {line.get(K.CONTROL_MODE, '?')}"
                f"  t={_fmt(_num(line, K.LINE_TIME_S), digits=1)} s"
                f"  health {line.get(K.HEALTH_NAME, '?')}")
    if age_s is not None and age_s > 2.0:
        head.append(f'  (status {age_s:.0f} s old)', style='magenta')
    second = Text(
        f'tension {_fmt(tension, 1 / KGF, 0)} kgf ({_fmt(tension, digits=0)} N)   '
        f'K_PPF {_fmt(k_ppf, digits=0)} / K_crit {_fmt(k_crit, digits=0)} N/m '
        f'(= {_fmt(ratio, digits=2)}, margin {_fmt(_num(line, K.MARGIN), digits=2)})')
    third = Text(
        f'bow {_fmt(_num(line, K.BOW_M), 1e3, 3)} mm   vibration '
        f'{_fmt(_num(line, K.VIBRATION_RMS_M), 1e6, 1)} um rms   outcome '
        f'{_fmt(_num(line, K.OUTCOME_DB), digits=1)} dB '
        f'({_fmt(_num(line, K.OUTCOME_PCT), digits=0)} % removed)   alarms '
        f"{line.get(K.ALARMS_ACTIVE, '0')} active, "
        f"{line.get(K.ALARMS_UNACKNOWLEDGED, '0')} unacknowledged")
    table = Table(expand=False, header_style='bold')
    for col in ('channel', 'gap mean [mm]', 'position [mm]', 'vib. rms [um]',
                'peak [um]', 'force use [%]', 'state', 'level'):
        table.add_column(Text(col), justify='left' if col in ('state', 'level') else 'right',
                         no_wrap=True)  # Text: '[mm]' is no markup
    for n, (lv, message, values) in channels.items():
        state = values.get(K.CHANNEL_STATE, '?')
        if values.get(K.STALE) == 'true':
            state += ' (stale)'
        table.add_row(str(n), _fmt(_num(values, K.GAP_MEAN_M), 1e3, 3),
                      _fmt(_num(values, K.POSITION_M), 1e3, 3),
                      _fmt(_num(values, K.VIBRATION_RMS_M), 1e6, 1),
                      _fmt(_num(values, K.VIBRATION_PEAK_M), 1e6, 1),
                      _fmt(_num(values, K.FORCE_USE_PCT), digits=1), Text(state), _level(lv))
    parts = [head, second, third, table]
    active = [a for a in alarms if a[3].get(K.ALARM_ACTIVE) == 'true'
              or a[3].get(K.ALARM_ACKNOWLEDGED) == 'false']
    if active:
        alarm_table = Table(title='alarms', header_style='bold')
        for col in ('source', 'severity', 'state', 'message'):
            alarm_table.add_column(col)
        for source, lv, message, values in active:
            alarm_table.add_row(Text(source), _level(lv), Text(values.get(K.ALARM_STATE, '')),
                                Text(message))
        parts.append(alarm_table)
    faults = [(name, lv, msg) for name, (lv, msg, _) in sorted(diagnostics.items()) if lv]
    if faults:
        diag = Table(title='/diagnostics not OK', header_style='bold')
        diag.add_column('status')
        diag.add_column('level')
        diag.add_column('message')
        for name, lv, msg in faults:
            diag.add_row(Text(name), _level(lv), Text(msg))
        parts.append(diag)
    return Group(*parts)


def _statuses(msg) -> dict:
    out = {}
    for st in msg.status:
        lv = st.level[0] if isinstance(st.level, (bytes, bytearray)) else int(st.level)
        out[st.name] = (lv, st.message, {kv.key: kv.value for kv in st.values})
    return out


def run(args) -> int:
    """Subscribes and redraws until Ctrl-C (or, with --once, one view)."""
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.executors import SingleThreadedExecutor

    from strip_ros_common import qos, topics
    if not args.rate > 0:
        print('strip-line: error: --rate must be > 0', file=sys.stderr)
        return 2
    if not args.diagnostics_wait >= 0:
        print('strip-line: error: --diagnostics-wait must be >= 0', file=sys.stderr)
        return 2
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node(f'_strip_line_monitor_{id(ctx) % 100000}', context=ctx,
                             start_parameter_services=False)
    executor = SingleThreadedExecutor(context=ctx)
    executor.add_node(node)
    state = {'status': {}, 'at': None, 'diag': {}}

    def on_status(msg):
        state['status'], state['at'] = _statuses(msg), time.monotonic()

    def on_diag(msg):
        state['diag'].update(_statuses(msg))
    node.create_subscription(DiagnosticArray, topics.LINE_STATUS, on_status, qos.latched())
    node.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, on_diag, qos.events())

    def view():
        age = None if state['at'] is None else time.monotonic() - state['at']
        return render(state['status'], state['diag'], age)
    console = Console()
    try:
        if args.once:
            end = time.monotonic() + args.timeout
            while state['at'] is None and time.monotonic() < end:
                executor.spin_once(timeout_sec=0.1)
            # /diagnostics is volatile and slower than the line status: wait for the
            # first array of it too, or a view would miss the faults of the moment.
            end = min(end, time.monotonic() + args.diagnostics_wait)
            while state['at'] is not None and not state['diag'] and time.monotonic() < end:
                executor.spin_once(timeout_sec=0.1)
            console.print(view())
            return 0 if state['at'] is not None else 1
        period = 1.0 / args.rate
        with Live(view(), console=console, refresh_per_second=args.rate,
                  screen=False, transient=False) as live:
            next_draw = time.monotonic()
            while rclpy.ok(context=ctx):
                executor.spin_once(timeout_sec=min(0.05, period))
                if time.monotonic() >= next_draw:
                    live.update(view())
                    next_draw = time.monotonic() + period
        return 0
    except KeyboardInterrupt:
        return 0
    finally:
        executor.remove_node(node)
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)

