"""Line configuration: arrangement of the graph and the parameters of every node.

The file (YAML; the packaged default is strip_line/config/line.yaml) has two parts::

    line:          # how the graph is arranged and run
      clock: lockstep | realtime
      controllers: single | per_channel
      ...
    parameters:    # ROS parameters per node kind (dotted or nested names)
      strip_sim: {...}
      strip_ppf_controller: {...}   # every controller node gets these
      gain_scheduler: {...}
      strip_scenario: {...}

Every name and value under ``parameters`` is checked against the node kind's schema
(:data:`SCHEMAS`): a misspelt name is refused with the nearest valid one, a bad value
with its rule.

A user file is merged over the packaged default (mappings merged key by key), so it
only needs what it changes.  From it the launcher writes one ROS parameter file with an
entry per node name.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import yaml
from strip_model.controller_schema import CONTROLLER_SCHEMA
from strip_model.plant_schema import PLANT_SCHEMA
from strip_model.scenario_schema import SCENARIO_SCHEMA
from strip_model.scheduler_schema import SCHEDULER_SCHEMA
from strip_model.status_schema import STATUS_SCHEMA
from strip_model.schema import ParameterError

CLOCKS = ('lockstep', 'realtime')
ARRANGEMENTS = ('single', 'per_channel')
ON_EXIT = ('stop', 'continue')
ON_EXIT_NON_CRITICAL = ('restart', 'continue', 'stop')
NODE_KINDS = ('strip_sim', 'strip_ppf_controller', 'gain_scheduler', 'strip_scenario',
              'strip_status', 'strip_opcua')
SCHEMAS = {'strip_sim': PLANT_SCHEMA, 'strip_ppf_controller': CONTROLLER_SCHEMA,
           'gain_scheduler': SCHEDULER_SCHEMA, 'strip_scenario': SCENARIO_SCHEMA,
           'strip_status': STATUS_SCHEMA}
"""The parameter schema of each node kind (strip_model.*_schema); a kind without one is
passed through unchecked."""
ROS_PARAMETERS = ('use_sim_time',)
"""Parameters every rclpy node declares itself."""
TENSION_SOURCES = ('scenario', 'opcua')
NON_CRITICAL = ('strip_status', 'strip_opcua')
"""Node kinds off the control path (process class non-critical, like the recorder and
the Foxglove server): when one dies it is restarted with a back-off (line.on_node_exit),
the line goes on."""
LINE_KEYS = {
    'clock': (str, CLOCKS),
    'controllers': (str, ARRANGEMENTS),
    'record': (bool, None),
    'scheduler': (bool, None),
    'status': (bool, None),
    'opcua': (bool, None),
    'tension_source': (str, TENSION_SOURCES),
    'bag_dir': (str, None),
    'log_dir': (str, None),
    'status_period_s': (float, (0.1, 60.0)),
    'startup_timeout_s': (float, (1.0, 600.0)),
    'stop_timeout_s': (float, (0.1, 60.0)),
    'on_node_exit': ((str, dict), ON_EXIT),
    'restart_delay_s': (float, (0.0, 600.0)),
    'restart_delay_max_s': (float, (0.0, 3600.0)),
    'channels': (list, None),
    'fifo_priority': (int, None),
    'foxglove': (bool, None),
    'foxglove_host': (str, None),
    'foxglove_port': (int, None),
    'foxglove_allow_remote': (bool, None),
    'foxglove_max_rate_hz': (float, (0.0, 1e6)),
    'foxglove_parameters': (bool, None),
    'foxglove_tls_cert': (str, None),
    'foxglove_tls_key': (str, None),
    'recording': (dict, None),
    'ros_domain_id': (int, None),
    'discovery_range': (str, ('off', 'localhost', 'subnet', 'system_default')),
    'static_peers': (list, None),
}
RECORDING_KEYS = {  # line.recording: what strip-bag record is told (docs/recording.md)
    'continuous': (bool, None),
    'split_duration_s': (float, (0.0, 1e7)),
    'split_size_mb': (float, (0.0, 1e7)),
    'keep_gb': (float, (0.0, 1e6)),
    'keep_hours': (float, (0.0, 1e6)),
    'snapshot': (bool, None),
    'snapshot_before_s': (float, (0.0, 3600.0)),
    'snapshot_after_s': (float, (0.0, 3600.0)),
    'min_free_mb': (float, (0.0, 1e6)),
}


class ConfigError(ValueError):
    """The configuration is invalid; the message names the file and key."""


@dataclass(frozen=True)
class NodeSpec:
    """One process to start: its executable (console script) and node name."""

    kind: str
    executable: str
    name: str
    parameters: dict


def default_config_path() -> Path:
    return Path(str(resources.files('strip_line') / 'config' / 'line.yaml'))


def default_scenario_path() -> Path:
    return Path(str(resources.files('strip_line') / 'scenarios' / 'default.yaml'))


def _merge(base: dict, over: dict) -> dict:
    out = copy.deepcopy(base)
    for k, v in over.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = _merge(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


def _read_yaml(path: Path) -> dict:
    try:
        data = yaml.safe_load(Path(path).read_text())
    except OSError as exc:
        raise ConfigError(f'cannot read config {path}: {exc.strerror}') from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, 'problem_mark', None)
        at = f' (line {mark.line + 1})' if mark is not None else ''
        raise ConfigError(f'{path}: not valid YAML{at}') from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(f'{path}: the config must be a mapping with line: and parameters:')
    return data


def flatten(params: dict, prefix: str = '') -> dict:
    """Nested parameter mappings to dotted names."""
    out = {}
    for k, v in params.items():
        name = f'{prefix}{k}'
        if isinstance(v, dict):
            out.update(flatten(v, name + '.'))
        else:
            out[name] = v
    return out


def nest(params: dict) -> dict:
    """Dotted parameter names to nested mappings (the ROS parameter-file layout)."""
    out: dict = {}
    for name, v in params.items():
        parts = name.split('.')
        d = out
        for p in parts[:-1]:
            d = d.setdefault(p, {})
        d[parts[-1]] = v
    return out


def load_config(path=None) -> dict:
    """The packaged default merged with the file at ``path`` (if any), validated."""
    cfg = _read_yaml(default_config_path())
    source = str(default_config_path())
    if path is not None:
        user = _read_yaml(Path(path))
        unknown = set(user) - {'line', 'parameters'}
        if unknown:
            raise ConfigError(f'{path}: unknown top-level key(s) {sorted(unknown)} '
                              '(allowed: line, parameters)')
        cfg = _merge(cfg, user)
        source = str(path)
    validate(cfg, source)
    return cfg


def with_start_parameters(cfg: dict, parameters: dict, source: str) -> dict:
    """The configuration with a scenario's start ``parameters:`` merged over it
    (validated like a config file's; ConfigError naming ``source``)."""
    if not parameters:
        return cfg
    out = _merge(cfg, {'parameters': parameters})
    validate(out, source)
    return out


def validate(cfg: dict, source: str) -> None:
    line = cfg.get('line') or {}
    for key, value in line.items():
        if key not in LINE_KEYS:
            raise ConfigError(f'{source}: unknown line.{key} (allowed: {sorted(LINE_KEYS)})')
        kind, allowed = LINE_KEYS[key]
        if kind is float:
            if isinstance(value, bool) or not isinstance(value, (int, float)) \
                    or not math.isfinite(value) or not allowed[0] <= value <= allowed[1]:
                raise ConfigError(f'{source}: line.{key} must be a number in '
                                  f'[{allowed[0]:g}, {allowed[1]:g}], got {value!r}')
        elif key == 'on_node_exit':
            on_node_exit_policy(value, source)
        elif key == 'recording':
            _validate_recording(value, source)
        elif key == 'ros_domain_id':
            if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= 232:
                raise ConfigError(f'{source}: line.ros_domain_id must be an integer 0-232 '
                                  f'(Fast DDS maps 0-232 to UDP ports), got {value!r}')
        elif key == 'static_peers':
            if not isinstance(value, list) or not all(isinstance(v, str) and v.strip()
                                                      for v in value):
                raise ConfigError(f'{source}: line.static_peers must be a list of host '
                                  f'names or addresses, got {value!r}')
        elif key == 'fifo_priority':
            if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= 99:
                raise ConfigError(f'{source}: line.fifo_priority must be an integer 0-99 '
                                  f'(0 = normal scheduling), got {value!r}')
        elif not isinstance(value, kind):
            raise ConfigError(f'{source}: line.{key} must be a {kind.__name__}, got {value!r}')
        elif allowed is not None and value not in allowed:
            raise ConfigError(f'{source}: line.{key} must be one of {allowed}, got {value!r}')
    channels = line.get('channels', [1, 2, 3, 4, 5])
    if not channels or any(not isinstance(c, int) or not 1 <= c <= 5 for c in channels) \
            or len(set(channels)) != len(channels):
        raise ConfigError(f'{source}: line.channels must be distinct channels 1..5, '
                          f'got {channels!r}')
    params = cfg.get('parameters') or {}
    for kind in params:
        if kind not in NODE_KINDS:
            raise ConfigError(f'{source}: unknown parameters.{kind} (node kinds: '
                              f'{list(NODE_KINDS)})')
        if not isinstance(params[kind] or {}, dict):
            raise ConfigError(f'{source}: parameters.{kind} must be a mapping')
        check_parameters(kind, flatten(params[kind] or {}), source)


def check_parameters(kind: str, values: dict, source: str) -> None:
    """Refuse a misspelt name (naming the nearest valid one) or a bad value of a node kind."""
    schema = SCHEMAS.get(kind)
    if schema is None:
        return
    for name, value in values.items():
        if name in ROS_PARAMETERS:
            continue
        if name not in schema:
            raise ConfigError(f'{source}: parameters.{kind}.{name}: '
                              f'{schema.unknown_message(name)}')
        try:
            schema.check(name, value)
        except ParameterError as exc:
            hint = ''
            if isinstance(value, str) and schema[name].item_type in ('int', 'float'):
                hint = (' (YAML 1.1 reads a number such as 1e6 without a decimal point as '
                        'text: write 1.0e6)')
            raise ConfigError(f'{source}: parameters.{kind}: {exc}{hint}') from None
    try:
        schema.validate({k: v for k, v in values.items() if k not in ROS_PARAMETERS})
    except ParameterError as exc:
        raise ConfigError(f'{source}: parameters.{kind}: {exc}') from None


def _typed(kind: str, params: dict) -> dict:
    """Whole numbers given for double parameters as floats (ROS refuses an int for a
    double parameter)."""
    schema = SCHEMAS.get(kind)
    if schema is None:
        return dict(params)
    out = {}
    for name, value in params.items():
        if name in schema and schema[name].item_type == 'float':
            if isinstance(value, int) and not isinstance(value, bool):
                value = float(value)
            elif isinstance(value, list):
                value = [float(v) if isinstance(v, int) and not isinstance(v, bool) else v
                         for v in value]
        out[name] = value
    return out


def _validate_recording(rec, source: str) -> None:
    if not isinstance(rec, dict):
        raise ConfigError(f'{source}: line.recording must be a mapping, got {rec!r}')
    for key, value in rec.items():
        if key not in RECORDING_KEYS:
            raise ConfigError(f'{source}: unknown line.recording.{key} (allowed: '
                              f'{sorted(RECORDING_KEYS)})')
        kind, bounds = RECORDING_KEYS[key]
        if kind is bool:
            if not isinstance(value, bool):
                raise ConfigError(f'{source}: line.recording.{key} must be true or false, '
                                  f'got {value!r}')
        elif isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not math.isfinite(value) or not bounds[0] <= value <= bounds[1]:
            raise ConfigError(f'{source}: line.recording.{key} must be a number in '
                              f'[{bounds[0]:g}, {bounds[1]:g}], got {value!r}')
    if rec.get('continuous', True) is False and not rec.get('snapshot', False):
        raise ConfigError(f'{source}: line.recording has continuous: false and no snapshot: '
                          'nothing would be recorded (use record: false or --no-record)')


def on_node_exit_policy(value, source: str = 'line') -> dict:
    """line.on_node_exit as {'critical': stop|continue, 'non_critical': restart|continue|stop}.

    A plain string is the policy of the critical processes (the form before process
    classes); the non-critical ones then restart.
    """
    policy = {'critical': 'stop', 'non_critical': 'restart'}
    if isinstance(value, str):
        value = {'critical': value}
    if not isinstance(value, dict):
        raise ConfigError(f'{source}: line.on_node_exit must be stop|continue or a mapping '
                          f'critical: stop|continue, non_critical: restart|continue|stop; '
                          f'got {value!r}')
    allowed = {'critical': ON_EXIT, 'non_critical': ON_EXIT_NON_CRITICAL}
    for cls, action in value.items():
        if cls not in allowed:
            raise ConfigError(f'{source}: unknown process class line.on_node_exit.{cls} '
                              f'(classes: critical, non_critical)')
        if action not in allowed[cls]:
            raise ConfigError(f'{source}: line.on_node_exit.{cls} must be one of '
                              f'{allowed[cls]}, got {action!r}')
        policy[cls] = action
    return policy


def node_specs(cfg: dict, clock: str, scenario_file: str) -> list[NodeSpec]:
    """The processes of the line, in start order (plant, controllers, scheduler, scenario)."""
    line = cfg['line']
    params = {k: _typed(k, flatten(v or {})) for k, v in (cfg.get('parameters') or {}).items()}
    sim_time = True  # in both clocks the plant's /clock drives every other node
    channels = list(line.get('channels', [1, 2, 3, 4, 5]))
    plant = dict(params.get('strip_sim', {}), mode=clock, use_sim_time=False)
    plant['lockstep.channels'] = channels
    specs = [NodeSpec('strip_sim', 'strip_sim', 'strip_sim', plant)]
    ctrl = dict(params.get('strip_ppf_controller', {}), use_sim_time=sim_time)
    if clock == 'lockstep':
        # The controller judges its input timeout on the wall clock; in lockstep a stall
        # of the machine is not a dead plant (the plant waits), so allow a longer one.
        ctrl.setdefault('input_timeout_s', 1.0)
    if line['controllers'] == 'single':
        names = ['strip_ppf_controller']
        specs.append(NodeSpec('strip_ppf_controller', 'strip_ppf_controller', names[0],
                              dict(ctrl, channels=channels)))
    else:
        names = [f'strip_ppf_controller_{c}' for c in channels]
        for c, name in zip(channels, names):
            specs.append(NodeSpec('strip_ppf_controller', 'strip_ppf_controller', name,
                                  dict(ctrl, channel=c)))
    if line.get('scheduler', True):
        sched = dict(params.get('gain_scheduler', {}), use_sim_time=sim_time)
        sched['controller_nodes'] = ['/' + n for n in names]
        specs.append(NodeSpec('gain_scheduler', 'gain_scheduler', 'gain_scheduler', sched))
    if line.get('status', True):
        status = dict(params.get('strip_status', {}), use_sim_time=sim_time, channels=channels)
        for key in ('force_limit_n', 'nominal_gap_m', 'sample_period_s'):
            if key in ctrl:  # judge force use and position as the controllers do
                status.setdefault(key, ctrl[key])
        specs.append(NodeSpec('strip_status', 'strip_status', 'strip_status', status))
    opcua_source = line.get('tension_source', 'scenario') == 'opcua'
    if line.get('opcua', True):
        sched_p = params.get('gain_scheduler', {})
        # the OPC UA server does not follow /clock (its /diagnostics carry the line time of
        # the line status; its values the wall-clock time HMIs expect)
        opc = dict(params.get('strip_opcua', {}), use_sim_time=False,
                   tension_source=line.get('tension_source', 'scenario'),
                   controller_nodes=['/' + n for n in names],
                   scheduler_node='/gain_scheduler' if line.get('scheduler', True) else '',
                   status_node='/strip_status' if line.get('status', True) else '',
                   recorder_node='/strip_bag_recorder' if line.get('record', True) else '')
        for key in ('tension_min_n', 'tension_max_n'):  # SetStripData: the scheduler's range
            if key in sched_p:
                opc.setdefault(key, sched_p[key])
        specs.append(NodeSpec('strip_opcua', 'strip_opcua', 'strip_opcua', opc))
    if opcua_source:  # one publisher of /strip/tension: the OPC UA server (SetStripData)
        specs[0].parameters['tension_reading.publish'] = False
    scen = dict(params.get('strip_scenario', {}), use_sim_time=True,
                scenario_file=str(scenario_file))
    scen['targets.plant'] = '/strip_sim'
    scen['targets.controllers'] = ['/' + n for n in names]
    scen['targets.scheduler'] = '/gain_scheduler' if line.get('scheduler', True) else ''
    scen['publish_tension'] = not opcua_source
    specs.append(NodeSpec('strip_scenario', 'strip_scenario', 'strip_scenario', scen))
    return specs


def params_file_text(specs: list[NodeSpec]) -> str:
    """The ROS parameter file for these nodes (one entry per node name)."""
    doc = {f'/{s.name}': {'ros__parameters': nest(s.parameters)} for s in specs}
    return yaml.dump(doc, Dumper=_PlainDumper, sort_keys=False, default_flow_style=None)


class _PlainDumper(yaml.SafeDumper):
    """No anchors/aliases: the ROS parameter-file parser does not read them."""

    def ignore_aliases(self, data):
        return True
