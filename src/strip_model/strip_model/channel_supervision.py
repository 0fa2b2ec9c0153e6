"""Input supervision of the PPF controller channels: validation, faults, resume (ROS-free).

:class:`InputSupervisor` answers each gap sample of the channels one controller node
hosts, with the fault-safe rules of docs/controller.md ("Faults"):

* a sample whose stamp equals the previous one is answered with the same forces (no
  second step); a stamp earlier than the previous one (replay, simulation reset) resets
  every filter and integrator;
* a stale sample (|clock - stamp| > ``max_sample_age_s``) or a gap that is missing, not
  finite or outside [``gap_valid_min_m``, ``gap_valid_max_m``] gives force 0 for that
  sample, states held, and is counted;
* no good sample for ``input_timeout_s`` (wall clock), or the DDS deadline of the gap
  stream missed, faults the channel: output 0 and states reset, and a zero command is
  due at once if it was applying a force.  Under simulated time (lockstep) a wall-clock
  silence is a paused plant: the states are kept, no zero command is due, and control
  resumes without a reset when the next sample follows the last good one within
  ``input_timeout_s`` of simulated time;
* good data after a fault restarts the channel (from zero states, or resumed as above),
  unless the fault latches (``latch_faults``, the default): a channel that faulted after
  good data and did not resume as a paused plant (real time, or its sensor delivered
  rejected readings) keeps output 0 when its data is good again, until an operator's
  :meth:`InputSupervisor.reset_faults`.

Operator commands (docs/controller.md, "Operator commands"):
:meth:`InputSupervisor.set_vibration_control`, :meth:`~InputSupervisor.set_flatness_control`
(bumpless over ``mode_transfer_time_s``) and :meth:`~InputSupervisor.reset_faults` answer
a :class:`CommandResult`; a refused command changes nothing.  Enabling a control while a
hosted channel's sensor is faulted is refused, as is a reset while a latched channel's
data is still bad.

Times come in as numbers: stamps and the node clock in integer nanoseconds, the wall
clock in seconds.  Levels per channel: OK, WARN (waiting for the first sample; bad,
stale, saturated samples or a time reset since the last report), ERROR (faulted after
good data).  What a node should log is queued in :attr:`InputSupervisor.events`.

Roll-tone rejection (issue 15): :func:`tone_settings` builds a channel's
:class:`~strip_model.control.ToneSettings` from the node's ``tone.*`` parameters (its
slice of the scheduler's secondary-path tables), and :class:`LineSpeedFollower` takes the
``/strip/line_speed`` readings: a valid one sets every hosted channel's tone f = v / (pi
D); a bad one (NaN, negative, above ``line_speed_max_m_s``) is refused with the reason,
the last valid speed kept, and the channels report WARN until a good reading comes.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

from .control import ChannelController, LineSpeedInput, ToneSettings
from .controller_schema import TONE_PATH_TABLES
from .health import ERROR, OK, WARN

COUNTERS = ('samples', 'bad_samples', 'stale_samples', 'time_resets', 'saturated_samples',
            'deadline_missed')
"""Per-channel counters (reported on /diagnostics)."""
_WARN_COUNTERS = COUNTERS[1:]


@dataclass(frozen=True)
class SupervisionRules:
    """The input rules of one controller node (SI units; see the controller schema)."""

    nominal_gap_m: float = 0.015
    gap_valid_min_m: float = 0.0
    gap_valid_max_m: float = 0.030
    max_sample_age_s: float = 0.02
    input_timeout_s: float = 0.1
    sample_period_s: float = 0.001
    sim_time: bool = False
    waiting_reason: str = 'waiting for gap samples'
    latch_faults: bool = True
    mode_transfer_time_s: float = 0.05

    @classmethod
    def from_values(cls, values: dict, sim_time: bool, waiting_reason: str):
        """From the controller node's parameter values."""
        return cls(**{k: values[k] for k in ('nominal_gap_m', 'gap_valid_min_m',
                                             'gap_valid_max_m', 'max_sample_age_s',
                                             'input_timeout_s', 'sample_period_s',
                                             'latch_faults', 'mode_transfer_time_s')},
                   sim_time=sim_time, waiting_reason=waiting_reason)


@dataclass
class SupervisedChannel:
    """One hosted channel: its controller and what supervision knows about its input."""

    number: int
    controller: ChannelController
    last_good_wall: float
    last_good_stamp_ns: int | None = None
    faulted: bool = False
    fault_reason: str = 'no gap sample received yet'
    ever_good: bool = False
    displacement_m: float = math.nan
    counts: dict = field(default_factory=lambda: dict.fromkeys(COUNTERS, 0))
    reported: dict = field(default_factory=lambda: dict.fromkeys(COUNTERS, 0))
    level: int = WARN
    last_problem: str = ''
    latched: bool = False  # faulted, held at output 0 until reset_faults
    bad_since_good: int = 0  # rejected readings since the last good one (a stale sample
    # is late transport, e.g. a lagging /clock in lockstep, not the sensor's fault)
    last_sample_good: bool = False

    def sensor_faulted(self, sim_time: bool) -> bool:
        """Faulted after good data for a reason other than a paused lockstep plant (under
        simulated time a silence without rejected readings is a pause)."""
        return self.faulted and self.ever_good and (
            self.latched or self.bad_since_good > 0 or not sim_time)

    def mode_text(self) -> str:
        c = self.controller
        if c.vibration_on and c.flatness_on:
            return 'controlling'
        if c.vibration_on:
            return 'controlling: PPF only (flatness off)'
        if c.flatness_on:
            return 'controlling: flatness only (PPF off)'
        return 'control off: vibration and flatness switched off'

    def level_now(self) -> int:
        """ERROR when faulted after good data, WARN before any good sample or when a
        bad, stale, saturated sample or a time reset came since the last report."""
        if self.faulted and self.ever_good:
            return ERROR
        if not self.ever_good:
            return WARN
        changed = any(self.counts[k] != self.reported[k] for k in _WARN_COUNTERS)
        return WARN if changed else OK

    def message(self, level: int) -> str:
        if self.latched:
            return self.fault_reason + ('; fault latched, gap data good again: reset_faults '
                                        'to resume' if self.last_sample_good else
                                        '; fault latched, gap data still bad') + \
                '; output zero'
        if self.faulted:
            return self.fault_reason + '; output zero'
        off = not (self.controller.vibration_on or self.controller.flatness_on)
        if level != WARN or off:  # switched off: no force, the mode is what matters
            return self.mode_text()
        text = self.last_problem or ('no gap sample received yet' if not self.ever_good
                                     else 'output saturated')
        only_saturated = (self.counts['saturated_samples'] != self.reported['saturated_samples']
                          and self.counts['bad_samples'] == self.reported['bad_samples']
                          and self.counts['stale_samples'] == self.reported['stale_samples'])
        if only_saturated:
            text = f'output saturated at +-{self.controller.settings.force_limit_n:g} N'
        return text


@dataclass
class Answer:
    """What to publish for one gap sample: the forces of the hosted channels [N]."""

    efforts: list
    duplicate: bool = False  # the same stamp again: the previous answer, no step
    recovered: bool = False  # a channel came back from a fault (report at once)
    time_jumped: bool = False  # the stamp went back: every state was reset


@dataclass(frozen=True)
class CommandResult:
    """The answer to an operator command (std_srvs SetBool / Trigger response)."""

    success: bool
    message: str
    changed: bool = False  # the command changed something (False: refused or no-op)


@dataclass
class Fault:
    """Channels just faulted; ``zero_command``: publish force 0 for them at once."""

    numbers: list
    zero_command: bool


class InputSupervisor:
    """Supervises the hosted channels' input (module docstring); ROS-free."""

    def __init__(self, channels: list[SupervisedChannel], rules: SupervisionRules):
        self.channels = channels
        self.rules = rules
        self.last_stamp_ns: int | None = None
        self.last_answer: list | None = None
        self.events: deque = deque()  # (severity 'info'|'warning'|'error', text)

    def _event(self, severity: str, text: str) -> None:
        self.events.append((severity, text))

    # --- samples ----------------------------------------------------------------------
    def answer(self, stamp_ns: int, gaps_m, clock_ns: int, now_wall: float) -> Answer:
        """Forces for one sample: ``gaps_m`` per hosted channel [m] (NaN if missing)."""
        if self.last_stamp_ns is not None and stamp_ns == self.last_stamp_ns \
                and self.last_answer is not None:
            return Answer(list(self.last_answer), duplicate=True)
        jumped = self.last_stamp_ns is not None and stamp_ns < self.last_stamp_ns
        if jumped:
            self.time_jumped_back(stamp_ns)
        self.last_stamp_ns = stamp_ns
        r = self.rules
        age_s = (clock_ns - stamp_ns) * 1e-9
        stale = abs(age_s) > r.max_sample_age_s
        efforts, recovered = [], False
        for ch, gap in zip(self.channels, gaps_m):
            ch.counts['samples'] += 1
            if stale:
                ch.counts['stale_samples'] += 1
                ch.last_problem = f'stale sample: stamp {age_s * 1e3:.1f} ms from the clock'
                ch.last_sample_good = False
                efforts.append(0.0)
                continue
            if not (math.isfinite(gap) and r.gap_valid_min_m <= gap <= r.gap_valid_max_m):
                ch.counts['bad_samples'] += 1
                ch.last_problem = (f'rejected gap {gap!r} m (missing, non-finite or outside '
                                   f'[{r.gap_valid_min_m:g}, {r.gap_valid_max_m:g}] m)')
                ch.bad_since_good += 1
                ch.last_sample_good = False
                efforts.append(0.0)
                continue
            ch.last_sample_good = True
            if ch.faulted and not ch.latched:
                recovered = self._recover(ch, stamp_ns) or recovered
            if ch.latched:  # alive again but held at zero until the operator's reset
                ch.last_good_wall = now_wall
                efforts.append(0.0)
                continue
            efforts.append(self._step(ch, stamp_ns, gap, now_wall))
        efforts = [f if math.isfinite(f) else 0.0 for f in efforts]
        self.last_answer = efforts
        return Answer(efforts, recovered=recovered, time_jumped=jumped)

    def _recover(self, ch: SupervisedChannel, stamp_ns: int) -> bool:
        """Good data on a faulted channel: resume, restart or latch; True unless latched."""
        r = self.rules
        sim_gap_s = None if ch.last_good_stamp_ns is None else \
            (stamp_ns - ch.last_good_stamp_ns) * 1e-9
        resume = (r.sim_time and sim_gap_s is not None and ch.bad_since_good == 0
                  and 0 < sim_gap_s <= r.input_timeout_s)
        if not resume and r.latch_faults and ch.ever_good:
            ch.latched = True
            ch.controller.reset()
            ch.last_good_stamp_ns = None
            self._event('warning', f'channel {ch.number}: good gap data again; the fault '
                        f'({ch.fault_reason}) is latched: output zero until reset_faults')
            return False
        if not resume:
            ch.controller.reset()
            ch.last_good_stamp_ns = None
        ch.faulted = False
        self._event('info', f'channel {ch.number}: good gap data, controlling ' +
                    ('(states kept: simulated time did not pass the timeout)' if resume
                     else '(from zero states)'))
        return True

    def _step(self, ch: SupervisedChannel, stamp_ns: int, gap: float, now_wall: float):
        dt = self.rules.sample_period_s if ch.last_good_stamp_ns is None else \
            (stamp_ns - ch.last_good_stamp_ns) * 1e-9
        w = self.rules.nominal_gap_m - gap
        force = ch.controller.step(w, dt)
        ch.displacement_m = w
        ch.last_good_stamp_ns = stamp_ns
        ch.last_good_wall = now_wall
        ch.ever_good = True
        ch.bad_since_good = 0
        if ch.controller.saturated:
            ch.counts['saturated_samples'] += 1
        return force

    def time_jumped_back(self, stamp_ns: int) -> None:
        """A stamp before the previous one: every filter and integrator restarts."""
        back_s = (self.last_stamp_ns - stamp_ns) * 1e-9
        self._event('warning', f'sample time jumped back by {back_s:.6f} s (replay or '
                    'simulation reset): filter and integrator states reset')
        for ch in self.channels:
            ch.controller.reset()
            ch.last_good_stamp_ns = None
            ch.counts['time_resets'] += 1
            ch.last_problem = f'time jumped back by {back_s:.6f} s: states reset'
        self.last_answer = None

    # --- faults -----------------------------------------------------------------------
    def expire(self, now_wall: float) -> Fault | None:
        """Fault the channels without a good sample for ``input_timeout_s`` (wall)."""
        timeout = self.rules.input_timeout_s
        dead = [ch for ch in self.channels
                if not ch.faulted and now_wall - ch.last_good_wall > timeout]
        if not dead:
            return None
        return self.fault(dead, f'input timeout: no good gap sample for more than '
                                f'{timeout:g} s')

    def deadline_missed(self, reason: str) -> Fault | None:
        """The gap stream's DDS deadline passed without a sample: fault every channel."""
        for ch in self.channels:
            ch.counts['deadline_missed'] += 1
        return self.fault([ch for ch in self.channels if not ch.faulted], reason)

    def fault(self, chans: list[SupervisedChannel], reason: str) -> Fault | None:
        if not chans:
            return None
        had_force = any(ch.controller.force_n != 0.0 for ch in chans)
        for ch in chans:
            ch.faulted = True
            ch.fault_reason = reason if ch.ever_good else self.rules.waiting_reason
            if not self.rules.sim_time:
                ch.controller.reset()
        lost = [ch.number for ch in chans if ch.ever_good]
        waiting = [ch.number for ch in chans if not ch.ever_good]
        if lost:
            self._event('error', f'channels {lost}: {reason}; output zero')
        if waiting:
            self._event('info', f'channels {waiting}: {self.rules.waiting_reason}; output '
                        'zero')
        # A real-time plant is told at once instead of keeping the last force; a lockstep
        # plant does not step without an answer, so it needs no zero command.
        return Fault([ch.number for ch in chans],
                     zero_command=had_force and not self.rules.sim_time)

    # --- operator commands --------------------------------------------------------------
    def _refuse_enable(self, what: str) -> str:
        faulted = [ch for ch in self.channels if ch.sensor_faulted(self.rules.sim_time)]
        if not faulted:
            return ''
        return '; '.join(f'channel {ch.number}: sensor faulted ({ch.fault_reason})'
                         for ch in faulted) + \
            f': {what} not switched on (clear the fault and call reset_faults first)'

    def set_vibration_control(self, enable: bool) -> CommandResult:
        """Vibration (PPF) control of every hosted channel on or off, bumpless."""
        return self._set_mode('vibration control', enable,
                              lambda c, ramp: c.set_vibration(enable, ramp))

    def set_flatness_control(self, enable: bool) -> CommandResult:
        """Flatness (integral) control of every hosted channel on or off, bumpless."""
        return self._set_mode('flatness control', enable,
                              lambda c, ramp: c.set_flatness(enable, ramp))

    def _set_mode(self, what: str, enable, apply) -> CommandResult:
        if not isinstance(enable, bool):
            return CommandResult(False, f'{what}: true or false, got {enable!r}')
        reason = self._refuse_enable(what) if enable else ''
        if reason:
            return CommandResult(False, reason)
        ramp = self.rules.mode_transfer_time_s
        changed = [ch.number for ch in self.channels if apply(ch.controller, ramp)]
        state = 'on' if enable else 'off'
        if not changed:
            return CommandResult(True, f'{what} already {state}: channels '
                                 f'{[ch.number for ch in self.channels]}')
        return CommandResult(True, f'{what} {state}: channels {changed} (bumpless over '
                             f'{ramp:g} s)', True)

    def reset_faults(self) -> CommandResult:
        """Operator reset: latched channels whose data is good again restart from zero
        states.  Refused (nothing reset) while a faulted channel's data is still bad."""
        bad = [ch for ch in self.channels if ch.faulted and ch.ever_good
               and not (ch.latched and ch.last_sample_good)]
        if bad:
            return CommandResult(False, '; '.join(
                f'channel {ch.number}: gap data still bad or missing '
                f'({ch.last_problem or ch.fault_reason})' for ch in bad) + ': nothing reset')
        latched = [ch for ch in self.channels if ch.latched]
        if not latched:
            return CommandResult(True, 'no latched fault on channels '
                                 f'{[ch.number for ch in self.channels]}')
        for ch in latched:
            ch.latched = ch.faulted = False
            ch.controller.reset()
            ch.last_good_stamp_ns = None
            ch.last_problem = ''
        return CommandResult(True, f'channels {[ch.number for ch in latched]} reset: '
                             'controlling from zero states', True)

    # --- reports ----------------------------------------------------------------------
    def report(self) -> list[tuple[SupervisedChannel, int, str]]:
        """(channel, level, message) per channel; marks the counts as reported."""
        out = []
        for ch in self.channels:
            level = ch.level_now()
            out.append((ch, level, ch.message(level)))
        return out

    def reported(self) -> None:
        """The report went out: later counts are compared with these."""
        for ch in self.channels:
            ch.level = ch.level_now()
            ch.reported = dict(ch.counts)
            if ch.level != WARN:
                ch.last_problem = ''


# --- roll-tone rejection ------------------------------------------------------------------

TONE_PARAMETERS = ('tone.enabled', 'tone.rate_per_s', 'tone.washout_hz', 'tone.force_limit_n',
                   'tone.path_freqs_hz') + TONE_PATH_TABLES
"""The controller parameters that make up a channel's ToneSettings."""
LINE_SPEED_PARAMETERS = ('roll_diameter_m', 'line_speed_max_m_s')


def tone_settings(values: dict, number: int) -> ToneSettings:
    """Channel ``number``'s tone rejector settings from the controller's parameter values:
    the shared ``tone.*`` settings and its slice of the path tables (ValueError if bad)."""
    freqs = tuple(values['tone.path_freqs_hz'])
    m = len(freqs)
    part = slice((number - 1) * m, number * m)
    return ToneSettings(enabled=bool(values['tone.enabled']),
                        rate_per_s=float(values['tone.rate_per_s']),
                        washout_hz=float(values['tone.washout_hz']),
                        force_limit_n=float(values['tone.force_limit_n']),
                        path_freqs_hz=freqs,
                        path_gain_m_per_n=tuple(values['tone.path_gain_m_per_n'])[part],
                        path_phase_rad=tuple(values['tone.path_phase_rad'])[part])


class LineSpeedFollower:
    """The hosted channels' tone frequency from /strip/line_speed [m/s] (module docstring).

    ``problem`` is '' or why the last reading was refused (reported as WARN by
    :meth:`adjust` until a valid reading comes)."""

    def __init__(self, values: dict):
        self.speed = self._input(values)
        self.problem = ''

    @staticmethod
    def _input(values: dict, speed_m_s: float | None = None) -> LineSpeedInput:
        return LineSpeedInput(roll_diameter_m=values['roll_diameter_m'],
                              max_m_s=values['line_speed_max_m_s'], speed_m_s=speed_m_s)

    @property
    def frequency_hz(self) -> float:
        """The tone [Hz] of the last valid speed (0: none yet)."""
        return self.speed.frequency_hz

    def update(self, speed_m_s, channels) -> str:
        """One reading: the channels follow its tone, or '' -> the reason it was refused."""
        try:
            f = self.speed.update(speed_m_s)
        except ValueError as exc:
            self.problem = f'line speed rejected: {exc}'
            return self.problem
        self.problem = ''
        for ch in channels:
            ch.controller.set_tone_frequency(f)
        return ''

    def configure(self, values: dict, channels, changed) -> None:
        """After a parameter change: new tone settings per channel, and a new roll
        diameter or speed range (a kept speed above the new maximum is dropped: no tone
        until the next reading)."""
        if any(name in TONE_PARAMETERS for name in changed):
            for ch in channels:
                new = tone_settings(values, ch.number)
                if new != ch.controller.tone.settings:
                    ch.controller.tone.configure(new)
        if any(name in LINE_SPEED_PARAMETERS for name in changed):
            kept = self.speed.speed_m_s
            if kept is not None and kept > values['line_speed_max_m_s']:
                kept = None
            self.speed = self._input(values, kept)
            for ch in channels:
                ch.controller.set_tone_frequency(self.frequency_hz)

    def adjust(self, ch: SupervisedChannel, level: int, message: str) -> tuple[int, str]:
        """A channel's (level, message) with a refused line speed: at least WARN."""
        if self.problem and not ch.faulted and level < WARN:
            return WARN, self.problem
        if self.problem and not ch.faulted:
            return level, f'{message}; {self.problem}'
        return level, message
