"""Scenario timelines for `strip-line run` and `strip-bag analyze` (ROS-free: parsing,
validation, evaluation).

A scenario file (YAML) is a timeline in simulated seconds::

    name: demo
    duration_s: 60            # the run ends here
    initial_tension_kgf: 600  # or initial_tension_n
    events:
      - {at_s: 5.0, tension_kgf: 800, ramp_s: 2.0}   # ramp from the present value
      - {at_s: 12.0, tension_kgf: 1300}              # step (ramp_s 0)
      - {at_s: 20.0, set: {plant: {crossbow.enabled: true}}}
      - {at_s: 30.0, set: {controllers: {k_int: 0.0}}, log: 'flatness loop off'}
      - {at_s: 40.0, tension_reading_kgf: 1300}      # the meter reads 1300 kgf ...
      - {at_s: 50.0, tension_reading_kgf: null}      # ... until here (the fault ends)
      - {at_s: 40.0, line_speed_m_s: 2.4, speed_ramp_s: 2.0}  # needs initial_line_speed_m_s
      - {at_s: 36.0, command: {controllers: {set_vibration_control: false}}}
      - {at_s: 55.0, command: {controllers: [reset_faults], scheduler: [reset_guard]}}

``set`` maps a target to parameters: the aliases ``plant``, ``controllers`` (every
controller node of the arrangement), ``scheduler``, or an absolute node name
('/strip_sim').  ``command`` calls the target's operator command services (the ones an
HMI calls, :data:`COMMANDS`): a mapping of SetBool commands to true / false, or a list
of Trigger commands (a mapping entry with the value null is a Trigger too), in the
order written.  A command the node refuses counts as a rejected change.  Each event may
carry a ``log`` text.  Tensions are in kgf or N
(``tension_n``): the strip's true tension, which the scenario node publishes on
/strip/tension_true in N (the plant follows it; its tension meter reports it on
/strip/tension).  ``tension_reading_kgf`` (or ``tension_reading_n``) is a faulty meter:
from that event /strip/tension says that value while the strip keeps its true tension;
``null`` ends the fault.  It becomes a parameter change of the plant
(``tension_reading.override_n``, 0 = no fault).
``initial_line_speed_m_s`` (optional) makes the scenario node publish the line speed on
/strip/line_speed [m/s]; events change it with ``line_speed_m_s``, a ramp over
``speed_ramp_s`` (else a step).  The roll tone follows it, f = v / (pi D): the plant's
eccentricity and the controllers' tone rejection.
An optional top-level ``parameters:`` (the form of the line configuration's: node kind
-> parameters) is merged over the configuration before the nodes start, so a scenario
that needs a start state (commissioning: control off, the gain scheduler at its lowest
margin) has it from the first sample.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from .schema import ParameterError, check_number

KGF_TO_N = 9.80665
TARGET_ALIASES = ('plant', 'controllers', 'scheduler')
EVENT_KEYS = {'at_s', 'tension_kgf', 'tension_n', 'ramp_s', 'set', 'command', 'log',
              'tension_reading_kgf', 'tension_reading_n', 'line_speed_m_s', 'speed_ramp_s'}
READING_PARAMETER = 'tension_reading.override_n'
"""The plant parameter a ``tension_reading_kgf`` event sets (0.0 ends the fault)."""
LINE_SPEED_RANGE_M_S = (0.0, 20.0)
COMMANDS = {'set_vibration_control': 'SetBool', 'set_flatness_control': 'SetBool',
            'reset_faults': 'Trigger', 'reset_guard': 'Trigger', 'reset': 'Trigger',
            'acknowledge_alarms': 'Trigger', 'snapshot': 'Trigger'}
"""Operator command services (std_srvs type) a scenario may call: the controllers'
set_vibration_control / set_flatness_control / reset_faults, the scheduler's
reset_guard, the plant's reset, strip_status's acknowledge_alarms, the recorder's
snapshot (docs/line.md)."""
TENSION_RANGE_N = (1.0, 2.0e5)


class ScenarioError(ValueError):
    """A scenario file is invalid; the message names the file, event and field."""


@dataclass(frozen=True)
class TensionSegment:
    """Tension goes linearly from start_n at start_s to end_n at end_s [N, s]."""

    start_s: float
    end_s: float
    start_n: float
    end_n: float


@dataclass(frozen=True)
class ParameterAction:
    """At at_s set ``parameters`` on ``target`` (alias or node name)."""

    at_s: float
    target: str
    parameters: dict


@dataclass(frozen=True)
class CommandAction:
    """At at_s call the operator command ``name`` (a :data:`COMMANDS` service) of
    ``target`` (alias or node name); ``value`` is the SetBool data, None for a Trigger."""

    at_s: float
    target: str
    name: str
    value: bool | None = None

    @property
    def service_type(self) -> str:
        return COMMANDS[self.name]

    @property
    def call(self) -> str:
        """How the node records the call, e.g. 'set_vibration_control(false)'."""
        return self.name if self.value is None else f'{self.name}({str(self.value).lower()})'


@dataclass(frozen=True)
class Scenario:
    name: str
    duration_s: float
    initial_tension_n: float
    segments: tuple = ()
    actions: tuple = ()
    commands: tuple = ()  # CommandAction, in time order
    logs: tuple = ()  # (at_s, text)
    source: str = ''
    extra: dict = field(default_factory=dict)
    start_parameters: dict = field(default_factory=dict)  # node kind -> parameters
    initial_line_speed_m_s: float | None = None  # None: the scenario gives no line speed
    speed_segments: tuple = ()  # TensionSegment of the line speed [s, m/s]

    def tension_at(self, t_s: float) -> float:
        """Scheduled line tension [N] at simulated time t [s]."""
        value = self.initial_tension_n
        for seg in self.segments:
            if t_s < seg.start_s:
                break
            if t_s >= seg.end_s:
                value = seg.end_n
            else:
                w = (t_s - seg.start_s) / (seg.end_s - seg.start_s)
                value = seg.start_n + w * (seg.end_n - seg.start_n)
        return value

    def line_speed_at(self, t_s: float) -> float | None:
        """Scheduled line speed [m/s] at t [s], None when the scenario gives none."""
        if self.initial_line_speed_m_s is None:
            return None
        value = self.initial_line_speed_m_s
        for seg in self.speed_segments:
            if t_s < seg.start_s:
                break
            if t_s >= seg.end_s:
                value = seg.end_n
            else:
                w = (t_s - seg.start_s) / (seg.end_s - seg.start_s)
                value = seg.start_n + w * (seg.end_n - seg.start_n)
        return value

    def actions_between(self, t0_s: float, t1_s: float) -> list:
        """Parameter actions due in (t0, t1] (t0 < 0 includes those at 0)."""
        return [a for a in self.actions if t0_s < a.at_s <= t1_s]

    def commands_between(self, t0_s: float, t1_s: float) -> list:
        """Operator commands due in (t0, t1] (t0 < 0 includes those at 0), in order."""
        return [c for c in self.commands if t0_s < c.at_s <= t1_s]

    def logs_between(self, t0_s: float, t1_s: float) -> list:
        return [(t, text) for t, text in self.logs if t0_s < t <= t1_s]

    def ramping(self, t_s: float) -> bool:
        return any(s.start_s <= t_s < s.end_s for s in self.segments)


def _number(where: str, value, low: float | None = None, high: float | None = None) -> float:
    """The project's range check (schema.check_number), failing as a ScenarioError."""
    try:
        return check_number(where, value, low, high)
    except ParameterError as exc:
        raise ScenarioError(str(exc)) from None


def _commands(where: str, at: float, commands) -> list:
    """CommandActions of an event's ``command:`` mapping (module docstring)."""
    if not isinstance(commands, dict) or not commands:
        raise ScenarioError(f'{where}: command must map targets to commands')
    out = []
    for target, calls in commands.items():
        if not isinstance(target, str) or not (target in TARGET_ALIASES
                                               or target.startswith('/')):
            raise ScenarioError(f'{where}: command target {target!r} must be one of '
                                f'{TARGET_ALIASES} or an absolute node name')
        if isinstance(calls, list):
            calls = {name: None for name in calls} if all(
                isinstance(n, str) for n in calls) else calls
        if not isinstance(calls, dict) or not calls:
            raise ScenarioError(f'{where}: command.{target} must be a list of Trigger '
                                'commands or map SetBool commands to true / false')
        for name, value in calls.items():
            kind = COMMANDS.get(name)
            if kind is None:
                raise ScenarioError(f'{where}: command.{target}: unknown command {name!r} '
                                    f'(commands: {", ".join(COMMANDS)})')
            if kind == 'SetBool' and not isinstance(value, bool):
                raise ScenarioError(f'{where}: command.{target}.{name} needs true or false, '
                                    f'got {value!r}')
            if kind == 'Trigger' and value is not None:
                raise ScenarioError(f'{where}: command.{target}.{name} is a Trigger: list it '
                                    f'(or give it null), got {value!r}')
            out.append(CommandAction(at, target, name, value))
    return out


def _tension(where: str, item: dict) -> float | None:
    has_kgf, has_n = 'tension_kgf' in item, 'tension_n' in item
    if has_kgf and has_n:
        raise ScenarioError(f'{where}: give tension_kgf or tension_n, not both')
    lo, hi = TENSION_RANGE_N
    if has_kgf:
        return _number(f'{where}: tension_kgf', item['tension_kgf'], lo / KGF_TO_N,
                       hi / KGF_TO_N) * KGF_TO_N
    if has_n:
        return _number(f'{where}: tension_n', item['tension_n'], lo, hi)
    return None


def _reading(where: str, item: dict) -> float | None:
    """The meter fault of an event [N] (0.0: the fault ends), None when it has none."""
    keys = [k for k in ('tension_reading_kgf', 'tension_reading_n') if k in item]
    if not keys:
        return None
    if len(keys) == 2:
        raise ScenarioError(f'{where}: give tension_reading_kgf or tension_reading_n, not both')
    value = item[keys[0]]
    if value is None:
        return 0.0
    lo, hi = TENSION_RANGE_N
    if keys[0] == 'tension_reading_kgf':
        return _number(f'{where}: tension_reading_kgf (a tension or null)', value,
                       lo / KGF_TO_N, hi / KGF_TO_N) * KGF_TO_N
    return _number(f'{where}: tension_reading_n (a tension or null)', value, lo, hi)


def _check_value(where: str, value):
    if isinstance(value, (bool, int, str)):
        return value
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ScenarioError(f'{where} must be finite, got {value!r}')
        return value
    if isinstance(value, list) and value and all(isinstance(v, type(value[0])) for v in value):
        return [_check_value(where, v) for v in value]
    if isinstance(value, list) and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                       for v in value) and value:
        return [float(v) for v in value]
    raise ScenarioError(f'{where} must be a bool, number, string or a non-empty list of one '
                        f'type, got {value!r}')


def parse_scenario(data, source: str = '<scenario>') -> Scenario:
    """Validate a scenario mapping and build the timeline (ScenarioError if bad)."""
    if not isinstance(data, dict):
        raise ScenarioError(f'{source}: a scenario must be a mapping with duration_s and '
                            'events')
    unknown = set(data) - {'name', 'description', 'duration_s', 'initial_tension_kgf',
                           'initial_tension_n', 'initial_line_speed_m_s', 'events',
                           'parameters'}
    if unknown:
        raise ScenarioError(f'{source}: unknown key(s) {sorted(unknown)}')
    if 'duration_s' not in data:
        raise ScenarioError(f'{source}: duration_s is required')
    duration = _number(f'{source}: duration_s', data['duration_s'], 0.0, 1e6)
    if duration <= 0:
        raise ScenarioError(f'{source}: duration_s must be positive')
    init = {k[len('initial_'):]: v for k, v in data.items()
            if k.startswith('initial_tension')}
    speed = None
    if 'initial_line_speed_m_s' in data:
        speed = _number(f'{source}: initial_line_speed_m_s', data['initial_line_speed_m_s'],
                        *LINE_SPEED_RANGE_M_S)
    speed_segments, speed_end = [], 0.0
    initial = _tension(f'{source}: initial', init) if init else 600.0 * KGF_TO_N
    events = data.get('events') or []
    if not isinstance(events, list):
        raise ScenarioError(f'{source}: events must be a list')
    segments, actions, commands, logs = [], [], [], []
    current, last_at, ramp_end = initial, 0.0, 0.0
    for i, item in enumerate(events):
        where = f'{source}: event {i + 1}'
        if not isinstance(item, dict):
            raise ScenarioError(f'{where} must be a mapping, got {item!r}')
        bad = set(item) - EVENT_KEYS
        if bad:
            raise ScenarioError(f'{where}: unknown key(s) {sorted(bad)} '
                                f'(allowed: {sorted(EVENT_KEYS)})')
        if 'at_s' not in item:
            raise ScenarioError(f'{where}: at_s is required')
        at = _number(f'{where}: at_s', item['at_s'], 0.0, duration)
        if at < last_at:
            raise ScenarioError(f'{where}: at_s={at:g} is earlier than the event before '
                                f'({last_at:g}); list events in time order')
        last_at = at
        target_n = _tension(where, item)
        ramp = _number(f'{where}: ramp_s', item.get('ramp_s', 0.0), 0.0, 1e5)
        if 'ramp_s' in item and target_n is None:
            raise ScenarioError(f'{where}: ramp_s needs tension_kgf or tension_n')
        if target_n is not None:
            if at < ramp_end:
                raise ScenarioError(f'{where}: starts at {at:g} s, during the ramp that ends '
                                    f'at {ramp_end:g} s')
            end = at + ramp
            segments.append(TensionSegment(at, end if ramp > 0 else at, current, target_n))
            current, ramp_end = target_n, end
        if 'speed_ramp_s' in item and 'line_speed_m_s' not in item:
            raise ScenarioError(f'{where}: speed_ramp_s needs line_speed_m_s')
        if 'line_speed_m_s' in item:
            if speed is None:
                raise ScenarioError(f'{where}: line_speed_m_s needs initial_line_speed_m_s')
            target = _number(f'{where}: line_speed_m_s', item['line_speed_m_s'],
                             *LINE_SPEED_RANGE_M_S)
            if at < speed_end:
                raise ScenarioError(f'{where}: starts at {at:g} s, during the speed ramp '
                                    f'that ends at {speed_end:g} s')
            sramp = _number(f'{where}: speed_ramp_s', item.get('speed_ramp_s', 0.0), 0.0, 1e5)
            start_v = speed_segments[-1].end_n if speed_segments else speed
            speed_segments.append(TensionSegment(at, at + sramp, start_v, target))
            speed_end = at + sramp
        if 'set' in item:
            sets = item['set']
            if not isinstance(sets, dict) or not sets:
                raise ScenarioError(f'{where}: set must map targets to parameters')
            for target, params in sets.items():
                if not isinstance(target, str) or not (target in TARGET_ALIASES
                                                       or target.startswith('/')):
                    raise ScenarioError(f'{where}: set target {target!r} must be one of '
                                        f'{TARGET_ALIASES} or an absolute node name')
                if not isinstance(params, dict) or not params:
                    raise ScenarioError(f'{where}: set.{target} must map parameter names to '
                                        'values')
                checked = {}
                for name, value in params.items():
                    if not isinstance(name, str) or not name:
                        raise ScenarioError(f'{where}: parameter names must be strings')
                    checked[name] = _check_value(f'{where}: set.{target}.{name}', value)
                actions.append(ParameterAction(at, target, checked))
        reading = _reading(where, item)
        if reading is not None:
            actions.append(ParameterAction(at, 'plant', {READING_PARAMETER: reading}))
        if 'command' in item:
            commands.extend(_commands(where, at, item['command']))
        if 'log' in item:
            logs.append((at, str(item['log'])))
        if target_n is None and not {'set', 'command', 'log'} & set(item) and \
                reading is None and 'line_speed_m_s' not in item:
            raise ScenarioError(f'{where}: does nothing (give a tension, tension_reading, '
                                'line speed, set, command or log)')
    start = data.get('parameters') or {}
    if not isinstance(start, dict) or not all(
            isinstance(k, str) and isinstance(v, dict) for k, v in start.items()):
        raise ScenarioError(f'{source}: parameters must map node kinds (strip_sim, '
                            'strip_ppf_controller, gain_scheduler) to parameter mappings')
    name = str(data.get('name', Path(source).stem))
    return Scenario(name=name, duration_s=duration, initial_tension_n=initial,
                    segments=tuple(segments), actions=tuple(actions),
                    commands=tuple(commands), logs=tuple(logs),
                    source=source, start_parameters=start, initial_line_speed_m_s=speed,
                    speed_segments=tuple(speed_segments))


def load_scenario(path) -> Scenario:
    """Read and validate a scenario file (ScenarioError with a one-line reason)."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise ScenarioError(f'cannot read scenario {path}: {exc.strerror}') from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, 'problem_mark', None)
        at = f' (line {mark.line + 1})' if mark is not None else ''
        raise ScenarioError(f'{path}: not valid YAML{at}') from None
    return parse_scenario(data, str(path))


class CommandQueue:
    """The scenario's operator commands in flight, per target node (ROS-free).

    Commands to one node go one at a time in the order written (a node answers its
    services in order, but a scenario's ``set_flatness_control`` after a
    ``set_vibration_control`` must not overtake it); a node that does not offer the
    service within ``timeout_s`` of wall time [s] fails the command.  ``rejected``
    counts refused, failed and unreachable commands.
    """

    def __init__(self, timeout_s: float):
        self.timeout_s = timeout_s
        self._queues: dict = {}  # node name -> [[CommandAction, first wall time [s]]]
        self._busy: set = set()
        self.rejected = 0

    def add(self, command: CommandAction, node: str, now_s: float) -> None:
        self._queues.setdefault(node, []).append([command, now_s])

    def __bool__(self) -> bool:
        return any(self._queues.values())

    def due(self, now_s: float, ready) -> tuple[list, list]:
        """(to send: [(node, command)], errors: [text]); ``ready(node, command)`` says
        whether the node's service is there.  The commands returned are in flight
        until :meth:`answered`."""
        send, errors = [], []
        for node, queue in self._queues.items():
            if node in self._busy or not queue:
                continue
            command, since = queue[0]
            if ready(node, command):
                self._busy.add(node)
                send.append((node, command))
            elif now_s - since > self.timeout_s:
                queue.pop(0)
                self.rejected += 1
                errors.append(f't={command.at_s:g} s: {node} is not reachable: '
                              f'{command.call} not done')
        return send, errors

    def answered(self, node: str, success: bool, message: str) -> str:
        """The node answered its command in flight; returns the line to log."""
        command, _ = self._queues[node].pop(0)
        self._busy.discard(node)
        if not success:
            self.rejected += 1
            return f't={command.at_s:g} s: {node} refused {command.call}: {message}'
        return f't={command.at_s:g} s: {node} {command.call}: {message}'
