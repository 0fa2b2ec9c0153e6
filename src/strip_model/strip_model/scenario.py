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

``set`` maps a target to parameters: the aliases ``plant``, ``controllers`` (every
controller node of the arrangement), ``scheduler``, or an absolute node name
('/strip_sim').  Each event may carry a ``log`` text.  Tensions are in kgf or N
(``tension_n``); the scenario node publishes the tension on /strip/tension in N.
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

KGF_TO_N = 9.80665
TARGET_ALIASES = ('plant', 'controllers', 'scheduler')
EVENT_KEYS = {'at_s', 'tension_kgf', 'tension_n', 'ramp_s', 'set', 'log'}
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
class Scenario:
    name: str
    duration_s: float
    initial_tension_n: float
    segments: tuple = ()
    actions: tuple = ()
    logs: tuple = ()  # (at_s, text)
    source: str = ''
    extra: dict = field(default_factory=dict)
    start_parameters: dict = field(default_factory=dict)  # node kind -> parameters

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

    def actions_between(self, t0_s: float, t1_s: float) -> list:
        """Parameter actions due in (t0, t1] (t0 < 0 includes those at 0)."""
        return [a for a in self.actions if t0_s < a.at_s <= t1_s]

    def logs_between(self, t0_s: float, t1_s: float) -> list:
        return [(t, text) for t, text in self.logs if t0_s < t <= t1_s]

    def ramping(self, t_s: float) -> bool:
        return any(s.start_s <= t_s < s.end_s for s in self.segments)


def _number(where: str, value, low: float = -math.inf, high: float = math.inf) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) \
            or not math.isfinite(value) or not low <= value <= high:
        raise ScenarioError(f'{where} must be a number in [{low:g}, {high:g}], got {value!r}')
    return float(value)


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
                           'initial_tension_n', 'events', 'parameters'}
    if unknown:
        raise ScenarioError(f'{source}: unknown key(s) {sorted(unknown)}')
    if 'duration_s' not in data:
        raise ScenarioError(f'{source}: duration_s is required')
    duration = _number(f'{source}: duration_s', data['duration_s'], 0.0, 1e6)
    if duration <= 0:
        raise ScenarioError(f'{source}: duration_s must be positive')
    init = {k[len('initial_'):]: v for k, v in data.items() if k.startswith('initial_')}
    initial = _tension(f'{source}: initial', init) if init else 600.0 * KGF_TO_N
    events = data.get('events') or []
    if not isinstance(events, list):
        raise ScenarioError(f'{source}: events must be a list')
    segments, actions, logs = [], [], []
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
        if 'log' in item:
            logs.append((at, str(item['log'])))
        if target_n is None and 'set' not in item and 'log' not in item:
            raise ScenarioError(f'{where}: does nothing (give a tension, set or log)')
    start = data.get('parameters') or {}
    if not isinstance(start, dict) or not all(
            isinstance(k, str) and isinstance(v, dict) for k, v in start.items()):
        raise ScenarioError(f'{source}: parameters must map node kinds (strip_sim, '
                            'strip_ppf_controller, gain_scheduler) to parameter mappings')
    name = str(data.get('name', Path(source).stem))
    return Scenario(name=name, duration_s=duration, initial_tension_n=initial,
                    segments=tuple(segments), actions=tuple(actions), logs=tuple(logs),
                    source=source, start_parameters=start)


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
