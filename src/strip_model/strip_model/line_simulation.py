"""The whole line in one process, without DDS: plant, channel controllers, gain scheduler,
instability guard and scenario stepped together on simulated time (ROS-free).

Built from the core classes the nodes use (no second copy of their rules):
:class:`strip_model.simulation.StripSimulation` (the plant node's physics, here with the
modal plant), :class:`strip_model.channel_supervision.InputSupervisor` around one
:class:`strip_model.control.ChannelController` per channel (the controller node),
:class:`strip_model.schedule.GainSchedule` under
:class:`strip_model.schedule_supervision.GuardedSchedule` with the
:class:`strip_model.schedule_supervision.GainPush` policy (the scheduler node), and the
scenario timeline of :mod:`strip_model.scenario` (the scenario node).  Parameters are the
nodes' own (the schemas' values), so a line configuration and a scenario run here as they
do under ``strip-line run --lockstep``.

Timing, as on a lockstep line: the controllers answer sample k at once, the plant steps
when every channel has answered (the force acts over [t_k+1, t_k+2] with the plant's
``computation_delay_samples`` 1, the default of the plant node too, as a pipelined
lockstep line applies it; over [t_k, t_k+1] with 0); the scenario publishes the
true tension every ``tension_period_s`` and at every step (and with it the scenario's
line speed when it changed: the plant's eccentricity and the controllers' tone follow it,
as they follow /strip/line_speed), the plant's meter the reading the scheduler follows
(at a change and every ``tension_reading.period_s``); the scheduler ticks every
``SCHEDULER_TICK_S`` of simulated time (its timer) and its K_crit computations are done
at once (the node's worker thread finishes them some ms of wall time later); gains and
parameters reach the nodes without the service round trip.  The guard sees every sample,
checked in blocks of at most ``GUARD_BLOCK_S``: a trip is found at its exact sample time
and its cut applies at the end of that block (a node's parameter call takes some ms too).

Two engines step the samples between events: 'python' calls the core classes sample by
sample (the reference), 'compiled' runs the same arithmetic in one compiled loop per
block (strip_model.line_kernel, numba); a test keeps the two equal.  What the line
publishes goes to a ``sink`` (strip_line.simulate writes it as a recording).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from .channel_supervision import InputSupervisor, SupervisedChannel, SupervisionRules
from .control import ChannelController, ChannelSettings
from .controller_schema import CONTROLLER_SCHEMA
from .health import ERROR, OK, WARN
from .plant_schema import PACING_PARAMETERS, PLANT_SCHEMA
from .plant_supervision import PlantLineSpeed, TensionMeter, plant_config, plant_health
from .scenario import Scenario
from .scheduler_schema import SCHEDULER_SCHEMA
from .simulation import StripSimulation

SCHEDULER_TICK_S = 0.02
"""The scheduler node's timer period (ramp and gain push) [s]."""
GUARD_BLOCK_S = 0.1
"""Longest block of samples the guard is given at once [s] (see the module docstring)."""
SETTINGS_FIELDS = ('k_ppf', 'filter_frequency_hz', 'filter_damping', 'k_int', 'force_limit_n',
                   'gain_transfer_time_s')
"""Controller parameters that are ChannelSettings fields of the same name."""
RULE_PARAMETERS = ('nominal_gap_m', 'gap_valid_min_m', 'gap_valid_max_m', 'max_sample_age_s',
                   'input_timeout_s', 'sample_period_s')
ENGINES = ('compiled', 'python')


def channel_settings(values: dict, number: int) -> ChannelSettings:
    """The core settings of controller channel ``number`` from the controller node's
    parameter values (controller_schema)."""
    fields = {name: float(values[name]) for name in SETTINGS_FIELDS}
    return ChannelSettings(w_ref_m=float(values['flatness_reference_m'][number - 1]),
                           restart_interval_s=10 * values['sample_period_s'], **fields)


def node_values(schema, given: dict) -> dict:
    """A node's full parameter values: the schema's defaults with ``given`` (validated)
    over them; ROS's own parameters (use_sim_time) are left out."""
    values = schema.defaults()
    for name, value in given.items():
        if name == 'use_sim_time':
            continue
        values[name] = schema.check(name, value)
    schema.validate(values)
    return values


class NullSink:
    """A sink that keeps nothing (speed runs); see :class:`RecordingSink` for the calls."""

    def samples(self, first_index, gaps, displacement, velocity, applied, commands):
        pass

    def tension(self, t_s, value_n):
        pass

    def tension_true(self, t_s, value_n):
        pass

    def line_speed(self, t_s, value_m_s):
        pass

    def plant_status(self, t_s, level, message, values):
        pass

    def schedule(self, t_s, level, message, decision, guard):
        pass

    def parameter(self, t_s, node, name, value):
        pass

    def log(self, t_s, text):
        pass

    def command(self, t_s, node, call, success, message, changed):
        pass


@dataclass
class RecordingSink(NullSink):
    """Keeps everything in memory (tests; strip_line.simulate streams instead)."""

    blocks: list = field(default_factory=list)
    tensions: list = field(default_factory=list)
    true_tensions: list = field(default_factory=list)
    line_speeds: list = field(default_factory=list)
    statuses: list = field(default_factory=list)
    schedules: list = field(default_factory=list)
    parameters: list = field(default_factory=list)
    logs: list = field(default_factory=list)
    commands: list = field(default_factory=list)

    def samples(self, first_index, gaps, displacement, velocity, applied, commands):
        self.blocks.append((first_index, gaps.copy(), displacement.copy(), velocity.copy(),
                            applied.copy(), commands.copy()))

    def tension(self, t_s, value_n):
        self.tensions.append((t_s, value_n))

    def tension_true(self, t_s, value_n):
        self.true_tensions.append((t_s, value_n))

    def line_speed(self, t_s, value_m_s):
        self.line_speeds.append((t_s, value_m_s))

    def plant_status(self, t_s, level, message, values):
        self.statuses.append((t_s, level, message, values))

    def schedule(self, t_s, level, message, decision, guard):
        self.schedules.append((t_s, level, message, decision, guard.tripped))

    def parameter(self, t_s, node, name, value):
        self.parameters.append((t_s, node, name, value))

    def log(self, t_s, text):
        self.logs.append((t_s, text))

    def command(self, t_s, node, call, success, message, changed):
        self.commands.append((t_s, node, call, success, message, changed))

    def array(self, which: int) -> np.ndarray:
        """All samples of one kind: 1 gaps, 2 displacement, 3 velocity, 4 applied force,
        5 force commands (rows: samples from index 0)."""
        return np.concatenate([b[which] for b in self.blocks])


@dataclass
class Timings:
    """Where the wall time of a run went [s]."""

    build_s: float = 0.0
    stepping_s: float = 0.0
    k_crit_s: float = 0.0  # the scheduler's K_crit computations (its worker thread's work)
    sink_s: float = 0.0
    samples: int = 0


class LineSimulation:
    """Plant, controllers, scheduler, guard and scenario in one process (module doc).

    ``values`` maps node kinds ('strip_sim', 'strip_ppf_controller', 'gain_scheduler',
    'strip_scenario') to the parameters given (as strip-line's parameter file has them:
    strip_line.config.node_specs); missing ones take the schema defaults.  ``channels``
    are the controlled channels (line.channels); ``scheduler`` False runs without one
    (the controllers keep their k_ppf).
    """

    def __init__(self, values: dict, scenario: Scenario, channels=(1, 2, 3, 4, 5),
                 scheduler: bool = True, engine: str = 'compiled', reduced=None):
        if engine not in ENGINES:
            raise ValueError(f'engine must be one of {ENGINES}, got {engine!r}')
        start = time.perf_counter()
        self.timings = Timings()
        self.engine_name = engine
        self.scenario = scenario
        self.channels = sorted(channels)
        plant = {k: v for k, v in values.get('strip_sim', {}).items()
                 if k in PLANT_SCHEMA}
        plant.setdefault('initial_tension_n', scenario.tension_at(0.0))
        self.plant_values = node_values(PLANT_SCHEMA, plant)
        config, settings = plant_config(self.plant_values)
        config = _replace(config, plant_form='modal')
        self.sim = StripSimulation(config, self.plant_values['initial_tension_n'], settings,
                                   reduced=reduced)
        self.dt = config.sample_period_s
        self.dt_ns = int(round(self.dt * 1e9))
        ctrl = dict(values.get('strip_ppf_controller', {}))
        ctrl.pop('channels', None)
        ctrl.pop('channel', None)
        self.controller_values = node_values(CONTROLLER_SCHEMA, ctrl)
        v = self.controller_values
        from .channel_supervision import LineSpeedFollower, tone_settings
        self.supervised = [SupervisedChannel(n, ChannelController(channel_settings(v, n),
                                                                  tone_settings(v, n)),
                                             last_good_wall=0.0) for n in self.channels]
        self.line_speed = LineSpeedFollower(v)
        self.plant_line_speed = PlantLineSpeed(self.plant_values)
        self.last_line_speed = None
        self.supervisor = InputSupervisor(self.supervised, SupervisionRules.from_values(
            v, True, 'waiting for gap samples'))
        self.scheduler = None
        if scheduler:
            from .scheduler_line import LineScheduler
            sched = {k: val for k, val in values.get('gain_scheduler', {}).items()
                     if k in SCHEDULER_SCHEMA}
            sched['controller_nodes'] = ['/strip_ppf_controller']
            self.scheduler = LineScheduler(node_values(SCHEDULER_SCHEMA, sched))
            self.scheduler.set_controls(self.controller_values)
        scen = values.get('strip_scenario', {})
        self.tension_period_s = float(scen.get('tension_period_s', 0.01))
        # the plant's tension meter publishes the reading the scheduler follows
        self.meter = TensionMeter(int(round(self.plant_values['tension_reading.period_s']
                                            * 1e9))) \
            if self.plant_values['tension_reading.publish'] else None
        self.status_period_s = float(self.plant_values['status_period_s'])
        self.delay = self.sim.delay_samples
        self.engine = None
        if engine == 'compiled':
            from .line_kernel import CompiledEngine
            self.engine = CompiledEngine(self)
        self.timings.build_s = time.perf_counter() - start

    # --- parameters from the scenario -------------------------------------------------
    def set_parameters(self, target: str, parameters: dict, t_s: float, sink) -> list[str]:
        """Apply a scenario ``set`` (target alias or node name); returns the refusals."""
        refused = []
        kind = {'plant': 'plant', '/strip_sim': 'plant', 'controllers': 'controllers',
                'scheduler': 'scheduler', '/gain_scheduler': 'scheduler'}.get(target)
        if kind is None and target.startswith('/strip_ppf_controller'):
            kind = 'controllers'
        for name, value in parameters.items():
            try:
                if kind == 'plant':
                    self._set_plant(name, value)
                    node = '/strip_sim'
                elif kind == 'controllers':
                    self._set_controllers({name: value})
                    node = '/strip_ppf_controller'
                elif kind == 'scheduler' and self.scheduler is not None:
                    self.scheduler.set_parameter(name, value, t_s)
                    node = '/gain_scheduler'
                    self._push_gain(t_s, sink)
                else:
                    raise ValueError(f'no node {target} in this line')
            except ValueError as exc:
                refused.append(f'{target} rejected {name} = {value!r}: {exc}')
                continue
            sink.parameter(t_s, node, name, value)
        return refused

    def _set_plant(self, name: str, value) -> None:
        param = PLANT_SCHEMA[name]
        if param.read_only:
            raise ValueError(f'{name} is read-only')
        value = param.validate(value, name)
        if name not in PACING_PARAMETERS:  # the loop's speed: simulated time here anyway
            self.sim.update_settings(**{param.field: value})
        self.plant_values[name] = value

    def _set_controllers(self, changes: dict) -> None:
        merged = dict(self.controller_values)
        for name, value in changes.items():
            param = CONTROLLER_SCHEMA[name]
            if param.read_only:
                raise ValueError(f'{name} is read-only')
            merged[name] = param.validate(value, name)
        CONTROLLER_SCHEMA.validate(merged)
        for ch in self.supervised:
            new = channel_settings(merged, ch.number)
            old = ch.controller.settings
            diff = {f: getattr(new, f) for f in SETTINGS_FIELDS + ('w_ref_m',)
                    if getattr(new, f) != getattr(old, f)}
            if diff:
                ch.controller.configure(**diff)
        self.controller_values = merged
        if self.scheduler is not None:
            self.scheduler.set_controls(merged)
        self.line_speed.configure(merged, self.supervised, changes)
        if any(n in RULE_PARAMETERS for n in changes):
            self.supervisor.rules = SupervisionRules.from_values(merged, True,
                                                                 'waiting for gap samples')
        if self.engine is not None:
            self.engine.controllers_changed()

    def _push_gain(self, t_s: float, sink) -> None:
        """The scheduler's GainPush decided to send K_PPF (and its tuning): the
        controllers take it."""
        sent = self.scheduler.gain_to_send(t_s)
        if sent is None:
            return
        k, tuning = sent
        changes = dict(tuning or {}, k_ppf=float(k))
        self._set_controllers(changes)
        for name, value in changes.items():
            sink.parameter(t_s, '/strip_ppf_controller', name, value)

    def _follow_line_speed(self, speed_m_s: float, t_s: float, sink) -> None:
        """The scenario's line speed (/strip/line_speed): the plant's eccentricity and
        every controller's tone follow it; a refused reading is logged, the last kept."""
        self.last_line_speed = speed_m_s
        problem, _ = self.plant_line_speed.apply(self.sim, speed_m_s)
        refused = self.line_speed.update(speed_m_s, self.supervised)
        sink.line_speed(t_s, speed_m_s)
        for text in (problem, refused):
            if text:
                sink.log(t_s, text)
        if self.engine is not None:
            self.engine.plant_changed()
            self.engine.controllers_changed()

    # --- operator commands from the scenario ------------------------------------------
    def command(self, action, t_s: float, sink) -> str:
        """Execute a scenario ``command:`` (strip_model.scenario.CommandAction) on the core
        object the node's service calls; returns the refusal ('' when done)."""
        kind = {'plant': 'plant', '/strip_sim': 'plant', 'controllers': 'controllers',
                'scheduler': 'scheduler', '/gain_scheduler': 'scheduler'}.get(action.target)
        if kind is None and action.target.startswith('/strip_ppf_controller'):
            kind = 'controllers'
        node = {'plant': '/strip_sim', 'controllers': '/strip_ppf_controller',
                'scheduler': '/gain_scheduler'}.get(kind, action.target)
        handlers = {
            ('controllers', 'set_vibration_control'): self.supervisor.set_vibration_control,
            ('controllers', 'set_flatness_control'): self.supervisor.set_flatness_control,
            ('controllers', 'reset_faults'): self.supervisor.reset_faults,
            ('plant', 'reset'): self._reset_plant}
        if self.scheduler is not None:
            handlers['scheduler', 'reset_guard'] = self.scheduler.guarded.reset_command
        handler = handlers.get((kind, action.name))
        if handler is None:
            success, message, changed = False, (
                f'no service {node}/{action.name} in the in-process line (it runs the '
                'plant, the controllers and the scheduler only)'), False
        else:
            result = handler() if action.value is None else handler(action.value)
            if isinstance(result, tuple):
                success, message, changed = result
            else:
                success, message, changed = result.success, result.message, result.changed
        sink.command(t_s, node, action.call, success, message, changed)
        if changed and kind == 'scheduler':
            self._push_gain(t_s, sink)
            self._emit_schedule(t_s, sink, force=True)
        if changed and kind == 'plant' and self.engine is not None:
            self.engine.plant_changed()
        return '' if success else f'{node}/{action.name} refused: {message}'

    def _reset_plant(self) -> tuple:
        """strip_sim's ~/reset: clear the contact latch, strip at rest."""
        was = self.sim.contact
        self.sim.reset()
        if not self._first:  # the present sample is the strip at rest
            self._sample = self.sim.current_sample()
        return True, ('contact fault cleared, strip at rest' if was
                      else 'strip at rest (no contact fault was latched)'), True

    # --- running ----------------------------------------------------------------------
    def run(self, sink=None) -> Timings:
        """Run the scenario to its end; returns where the time went."""
        sink = sink or NullSink()
        sc = self.scenario
        n_total = int(round(sc.duration_s / self.dt))
        last_t = -1.0
        next_tension_t = 0.0
        last_tension = None
        next_tick = 0.0
        next_status = min(self.status_period_s, 0.2)
        k = 0
        t_start = time.perf_counter()
        k_crit_s = 0.0
        if self.scheduler is not None:
            before = time.perf_counter()
            self.scheduler.start(0.0)
            k_crit_s += time.perf_counter() - before
            self._push_gain(0.0, sink)
            self._emit_schedule(0.0, sink, force=True)
        self._first = True
        while k < n_total:
            t = k * self.dt
            # the scenario node's tick at t: logs, parameter actions, tension
            for at, text in sc.logs_between(last_t, t):
                sink.log(at, text)
            for action in sc.actions_between(last_t, t):
                for problem in self.set_parameters(action.target, action.parameters, t, sink):
                    sink.log(t, problem)
            for action in sc.commands_between(last_t, t):
                problem = self.command(action, t, sink)
                if problem:
                    sink.log(t, problem)
            tension = sc.tension_at(t)
            changed = tension != last_tension
            if t >= next_tension_t - 1e-12 or changed:
                if changed:
                    self.sim.set_tension(tension)
                    if self.engine is not None:
                        self.engine.plant_changed()
                sink.tension_true(t, tension)
                last_tension = tension
                next_tension_t = t + self.tension_period_s
                speed = sc.line_speed_at(t)
                if speed is not None and speed != self.last_line_speed:
                    self._follow_line_speed(speed, t, sink)
            # the plant's meter: its reading at this sample, when due (/strip/tension)
            reading = self.sim.tension_reading_n
            if self.meter is not None and self.meter.due(reading, k * self.dt_ns):
                sink.tension(t, reading)
                if self.scheduler is not None:
                    before = time.perf_counter()
                    self.scheduler.on_tension(reading, t)
                    k_crit_s += time.perf_counter() - before
                    self._push_gain(t, sink)
            last_t = t
            if self.scheduler is not None and t >= next_tick - 1e-12:
                if self.scheduler.may_act():
                    self.scheduler.tick(t)
                    self._push_gain(t, sink)
                next_tick = t + SCHEDULER_TICK_S
            if self.scheduler is not None:
                self._emit_schedule(t, sink)
            if t >= next_status - 1e-12:
                self._emit_status(t, sink)
                next_status = t + self.status_period_s
            # the samples up to the next event
            stop = self._next_event(k, n_total, last_tension, next_tension_t, next_tick,
                                    next_status)
            n = max(1, stop - k)
            self._advance(k, n, sink)
            k += n
        self.timings.stepping_s = time.perf_counter() - t_start - self.timings.sink_s
        self.timings.k_crit_s = k_crit_s
        self.timings.samples = k
        return self.timings

    def _next_event(self, k, n_total, tension, next_tension_t, next_tick, next_status):
        """First sample index after k at which something may change."""
        dt, sc = self.dt, self.scenario
        t = k * dt
        times = [next_status, t + GUARD_BLOCK_S, sc.duration_s]
        later = [a.at_s for a in (*sc.actions, *sc.commands) if a.at_s > t] + \
            [at for at, _ in sc.logs if at > t]
        if later:
            times.append(min(later))
        if any(seg.start_s <= t < seg.end_s or t < seg.start_s <= t + 1.0
               for seg in (*sc.segments, *sc.speed_segments)):
            times.append(next_tension_t)
        if self.scheduler is not None and self.scheduler.may_act():
            times.append(next_tick)
            times.append(next_tension_t)
        if self.meter is not None and self.meter.sent is not None and self.meter.period_ns:
            times.append((self.meter.sent[1] + self.meter.period_ns) * 1e-9)
        stop = min(times)
        return min(n_total, max(k + 1, int(math.ceil(stop / dt - 1e-9))))

    def _advance(self, k: int, n: int, sink) -> None:
        """Step samples k .. k+n-1 (answer each, step the plant) and hand them over."""
        if self.engine is not None:
            out = self.engine.run(k, n)
        else:
            out = self._run_python(k, n)
        gaps, z, v, applied, commands = out
        if self.scheduler is not None:
            t0 = k * self.dt
            w = self.controller_values['nominal_gap_m'] - gaps[:, :]
            trip = self.scheduler.observe_block(w, t0 + self.dt * np.arange(n))
            if trip is not None:
                self._push_gain((k + n) * self.dt, sink)
                self._emit_schedule((k + n) * self.dt, sink, force=True)
        before = time.perf_counter()
        sink.samples(k, gaps, z, v, applied, commands)
        self.timings.sink_s += time.perf_counter() - before

    def _run_python(self, k: int, n: int):
        """The reference engine: the core classes, sample by sample."""
        sim, sup = self.sim, self.supervisor
        idx = [c - 1 for c in self.channels]
        n_ch = sim.n_act
        gaps = np.empty((n, n_ch))
        z = np.empty((n, n_ch))
        v = np.empty((n, n_ch))
        applied = np.empty((n, n_ch))
        commands = np.zeros((n, n_ch))
        if self._first:
            self._sample = sim.current_sample()
            self._first = False
        sample = self._sample
        for i in range(n):
            stamp = (k + i) * self.dt_ns
            gaps[i], z[i], v[i], applied[i] = (sample.gaps_m, sample.displacement_m,
                                              sample.velocity_m_s, sample.force_applied_n)
            answer = sup.answer(stamp, sample.gaps_m[idx], stamp, stamp * 1e-9)
            sup.events.clear()
            commands[i, idx] = answer.efforts
            sim.set_command(self.channels, answer.efforts, sim.time_s)
            sample = sim.step()
        self._sample = sample
        return gaps, z, v, applied, commands

    # --- status ------------------------------------------------------------------------
    def _emit_status(self, t_s: float, sink) -> None:
        sim = self.sim
        k_ideal, k_true = sim.k_crit()
        rms, mean = sim.monitor.rms(), sim.monitor.mean()
        contact = None if sim.contact is None else (
            f'channel {sim.contact[1]} touched the {sim.contact[2]} magnet at '
            f't={sim.contact[0]:.3f} s')
        values = {'mode': 'simulate', 'sim_time_s': f'{t_s:.3f}',
                  'tension_n': f'{sim.tension_n:.1f}',
                  'k_crit_ideal_n_per_m': f'{k_ideal:.1f}',
                  'k_crit_true_n_per_m': f'{k_true:.1f}',
                  'vibration_rms_m': f'{rms.max():.3e}',
                  'vibration_rms_per_channel_m': ' '.join(f'{x:.3e}' for x in rms),
                  'mean_displacement_per_channel_m': ' '.join(f'{x:.3e}' for x in mean),
                  'contact': contact or 'none', 'loops_closed_pct': '100.00'}
        level, message = plant_health(contact, set(), [], sim.step_index > 0, '', '')
        sink.plant_status(t_s, level, message, values)

    def _emit_schedule(self, t_s: float, sink, force: bool = False) -> None:
        out = self.scheduler.status_due(t_s, force)
        if out is not None:
            sink.schedule(t_s, *out)


def _replace(config, **changes):
    import dataclasses
    return dataclasses.replace(config, **changes)


__all__ = ['LineSimulation', 'NullSink', 'RecordingSink', 'Timings', 'channel_settings',
           'node_values', 'OK', 'WARN', 'ERROR']
