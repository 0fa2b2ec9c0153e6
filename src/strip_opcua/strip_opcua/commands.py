"""The OPC UA methods as operator commands (docs/opcua.md), without rclpy or asyncua.

Which command services a method calls and in what order, the roll-back when one controller
refuses, the reset targets, the named recording and SetStripData's checks and what it
publishes.  The ROS side hands in an async ``call(kind, service, fields, required=True)``
that carries out one service call, and one publish callback per strip-data topic.

``kind`` and ``fields`` of a call, and what the call returns:

- ``'SetBool'``, ``{'data': bool}`` and ``'Trigger'``, ``{}`` (std_srvs): ``(success,
  message)``;
- ``'SetParameters'``, ``{'parameters': {name: string value}}`` (rcl_interfaces): one
  ``(successful, reason)`` per parameter;
- a service that is not there raises CommandError (BadNotConnected, BadTimeout); with
  ``required=False`` (a node that may not offer it) the call returns None instead.
"""

from __future__ import annotations

import asyncio
import math

import numpy as np

from . import model

TENSION_SOURCES = ('scenario', 'opcua')
STRIP_DATA_TOPICS = ('coil', 'tension', 'tension_true', 'line_speed')


class CommandError(Exception):
    """A refused command: status code name (e.g. 'BadOutOfRange') and reason."""

    def __init__(self, code: str, reason: str):
        super().__init__(reason)
        self.code, self.reason = code, reason


class OperatorCommands:
    """The methods' logic over the node names and ranges of ``p`` (strip_opcua.node's
    PARAMETERS: controller_nodes, plant_node, scheduler_node, status_node, recorder_node,
    tension_source, tension_min_n, tension_max_n).

    ``publish`` maps each of STRIP_DATA_TOPICS to a callback (``tension_true``, the
    plant's true tension in simulation, may be missing): coil gets [width m, thickness
    m], the others one float.  ``line_status()`` returns the latest /strip/line_status as
    {status name: {key: value, '_level', '_message'}} (or None); ``log`` takes one line.
    """

    def __init__(self, p: dict, call, publish: dict, line_status, log=lambda text: None):
        if p['tension_source'] not in TENSION_SOURCES:
            raise ValueError(f'tension_source must be scenario or opcua, got '
                             f'{p["tension_source"]!r}')
        self.p, self._call, self._publish = p, call, publish
        self._line_status, self._log = line_status, log
        self._recording_lock = asyncio.Lock()  # the name and the start belong together
        self.last_command = ''

    def services(self) -> list[tuple[str, str]]:
        """(kind, service) of every command service a method may call, so that the
        clients are made at start and matched long before an operator calls."""
        p = self.p
        out = []
        for n in p['controller_nodes']:
            out += [('SetBool', f'{n}/set_vibration_control'),
                    ('SetBool', f'{n}/set_flatness_control'), ('Trigger', f'{n}/reset_faults')]
        out += [('Trigger', p['plant_node'] + '/reset'),
                ('Trigger', p['status_node'] + '/acknowledge_alarms')]
        if p['scheduler_node']:
            out.append(('Trigger', p['scheduler_node'] + '/reset_guard'))
        if p['recorder_node']:
            out += [('SetParameters', p['recorder_node'] + '/set_parameters'),
                    ('Trigger', p['recorder_node'] + '/start_named_recording'),
                    ('Trigger', p['recorder_node'] + '/stop_named_recording')]
        return out

    async def call(self, name: str, *args) -> str:
        """The text of method ``name`` done, or CommandError with the status code."""
        self._log(f'OPC UA command {name}{args}')
        self.last_command = f'{name}{args}'
        if name in ('SetVibrationControl', 'SetFlatnessControl'):
            if len(args) != 1 or not isinstance(args[0], bool):
                raise CommandError('BadTypeMismatch', f'{name} takes one Boolean, got {args!r}')
            service = 'set_vibration_control' if name == 'SetVibrationControl' else \
                'set_flatness_control'
            return await self._on_every(service, args[0])
        if name == 'AcknowledgeAlarms':
            ok, text = await self._call('Trigger', self.p['status_node'] +
                                        '/acknowledge_alarms', {})
            if not ok:
                raise CommandError('BadInvalidState', text)
            return text
        if name == 'ResetFaults':
            return await self._reset_faults()
        if name in ('StartRecording', 'StopRecording'):
            return await self._named_recording(name, *args)
        if name == 'SetStripData':
            return self._set_strip_data(*args)
        raise CommandError('BadMethodInvalid', f'unknown method {name}')

    async def _on_every(self, service: str, data: bool) -> str:
        """The SetBool on every controller node; a refusal by one switches back those
        that had changed before it, so a refused command changes nothing."""
        results, changed = [], []
        for node_name in self.p['controller_nodes']:
            name = f'{node_name}/{service}'
            ok, text = await self._call('SetBool', name, {'data': data})
            if not ok:
                for done in changed:
                    await self._call('SetBool', done, {'data': not data})
                back = f' ({len(changed)} node(s) switched back)' if changed else ''
                raise CommandError('BadInvalidState', f'{node_name}: {text}{back}')
            if ' already ' not in text:  # the controllers say 'already on' for a no-op
                changed.append(name)
            results.append(f'{node_name}: {text}')
        return '; '.join(results)

    def reset_targets(self) -> list[str]:
        """The Trigger services ResetFaults calls, in order: the plant's reset only for a
        latched contact among the line status alarms (it puts the simulated strip at
        rest), the scheduler's guard, every controller's faults."""
        alarms = [e for name, e in (self._line_status() or {}).items()
                  if name.startswith('alarm: ')]
        targets = []
        if any(e.get('source', '').startswith('strip_sim') and e.get('active') == 'true'
               and 'contact' in e.get('_message', '') for e in alarms):
            targets.append(self.p['plant_node'] + '/reset')
        if self.p['scheduler_node']:
            targets.append(self.p['scheduler_node'] + '/reset_guard')
        return targets + [n + '/reset_faults' for n in self.p['controller_nodes']]

    async def _reset_faults(self) -> str:
        done, refused = [], []
        for target in self.reset_targets():
            answer = await self._call('Trigger', target, {}, required=False)
            if answer is None:
                continue
            (done if answer[0] else refused).append(f'{target}: {answer[1]}')
        if refused:
            raise CommandError('BadInvalidState', '; '.join(refused))
        return '; '.join(done) or 'no latched fault to reset'

    async def _named_recording(self, name: str, *args) -> str:
        """StartRecording(Name) / StopRecording() on the recorder's operator services:
        the name is set as the recorder's named_recording_name parameter, then the start
        triggered, both under one lock."""
        recorder = self.p['recorder_node']
        if not recorder:
            raise CommandError('BadNotSupported', 'this server has no recorder_node')
        async with self._recording_lock:
            if name == 'StartRecording':
                if len(args) != 1 or not isinstance(args[0], str):
                    raise CommandError('BadTypeMismatch', f'StartRecording takes one String, '
                                       f'got {args!r}')
                results = await self._call('SetParameters', recorder + '/set_parameters',
                                           {'parameters': {'named_recording_name': args[0]}})
                if not results or not results[0][0]:
                    raise CommandError('BadInvalidArgument', 'the recorder refused the name: '
                                       + (results[0][1] if results else '?'))
                service = 'start_named_recording'
            else:
                if args:
                    raise CommandError('BadTooManyArguments', 'StopRecording takes none')
                service = 'stop_named_recording'
            ok, text = await self._call('Trigger', f'{recorder}/{service}', {})
        if not ok:
            raise CommandError('BadInvalidState', text)
        return text

    def _set_strip_data(self, *args) -> str:
        """SetStripData(width m, thickness m, tension N, line speed m/s): checked as the
        ROS inputs are (model.validate_strip_data), then /strip/coil, /strip/tension (and
        the plant's true tension) and /strip/line_speed published."""
        if self.p['tension_source'] != 'opcua':
            raise CommandError('BadInvalidState', 'SetStripData is refused: line.tension_source '
                               'is "scenario" (set it to "opcua" to let the PLC set the strip '
                               'data)')
        if len(args) != 4:
            raise CommandError('BadArgumentsMissing', f'SetStripData takes 4 values (width m, '
                               f'thickness m, tension N, line speed m/s), got {len(args)}')
        try:
            w, h, t, v = model.validate_strip_data(
                *args, tension_range_n=(self.p['tension_min_n'], self.p['tension_max_n']))
        except TypeError as exc:
            raise CommandError('BadTypeMismatch', str(exc)) from None
        except ValueError as exc:
            raise CommandError('BadOutOfRange', str(exc)) from None
        self._publish['coil']([w, h])
        self._publish['tension'](t)
        if 'tension_true' in self._publish:  # simulation: the plant follows it
            self._publish['tension_true'](t)
        self._publish['line_speed'](v)
        text = f'strip {w:g} m x {h * 1e3:g} mm, tension {t:.1f} N, line speed {v:g} m/s'
        self._log(f'SetStripData: {text}')
        return text


class TrendRings:
    """The last model.TREND_SAMPLES gaps [m] and forces [N] of each channel, from the
    /strip/gap_trend blocks (NaN until filled; a block starting earlier than the ring,
    a restarted line, starts it again)."""

    def __init__(self, samples: int = model.TREND_SAMPLES):
        self.samples = samples
        self._rings: dict[int, tuple] = {}
        # channel: (first sample's time s, period s, gaps, forces, wall time received s)
        self.trends: dict[int, tuple] = {}

    def add(self, blocks, period_s: float, wall: float) -> None:
        """``blocks`` as strip_ros_common.trend.decode_trend returns them."""
        n = self.samples
        for channel, start, gaps, forces in blocks:
            ring = self._rings.get(channel)
            if ring is None or start < ring[0]:
                ring = (start, np.full(n, np.nan), np.full(n, np.nan))
            g = np.concatenate([ring[1], gaps])[-n:]
            f = np.concatenate([ring[2], forces])[-n:]
            first = start + (len(gaps) - n) * period_s
            self._rings[channel] = (start, g, f)
            self.trends[channel] = (first, period_s, g, f, wall)


def server_health(age_s: float, stale_after_s: float) -> tuple[int, str]:
    """(diagnostic level, message) of the server for a line status ``age_s`` old (NaN:
    none yet)."""
    if not age_s <= stale_after_s:
        return 1, ('no /strip/line_status yet' if math.isnan(age_s) else
                   f'/strip/line_status {age_s:.1f} s old: values Bad')
    return 0, 'serving'
