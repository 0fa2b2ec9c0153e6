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
* good data after a fault restarts the channel (from zero states, or resumed as above).

Times come in as numbers: stamps and the node clock in integer nanoseconds, the wall
clock in seconds.  Levels per channel: OK, WARN (waiting for the first sample; bad,
stale, saturated samples or a time reset since the last report), ERROR (faulted after
good data).  What a node should log is queued in :attr:`InputSupervisor.events`.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

from .control import ChannelController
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

    @classmethod
    def from_values(cls, values: dict, sim_time: bool, waiting_reason: str):
        """From the controller node's parameter values."""
        return cls(**{k: values[k] for k in ('nominal_gap_m', 'gap_valid_min_m',
                                             'gap_valid_max_m', 'max_sample_age_s',
                                             'input_timeout_s', 'sample_period_s')},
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
        if self.faulted:
            return self.fault_reason + '; output zero'
        if level != WARN:
            return 'controlling'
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
                efforts.append(0.0)
                continue
            if not (math.isfinite(gap) and r.gap_valid_min_m <= gap <= r.gap_valid_max_m):
                ch.counts['bad_samples'] += 1
                ch.last_problem = (f'rejected gap {gap!r} m (missing, non-finite or outside '
                                   f'[{r.gap_valid_min_m:g}, {r.gap_valid_max_m:g}] m)')
                efforts.append(0.0)
                continue
            if ch.faulted:
                self._recover(ch, stamp_ns)
                recovered = True
            efforts.append(self._step(ch, stamp_ns, gap, now_wall))
        efforts = [f if math.isfinite(f) else 0.0 for f in efforts]
        self.last_answer = efforts
        return Answer(efforts, recovered=recovered, time_jumped=jumped)

    def _recover(self, ch: SupervisedChannel, stamp_ns: int) -> None:
        r = self.rules
        sim_gap_s = None if ch.last_good_stamp_ns is None else \
            (stamp_ns - ch.last_good_stamp_ns) * 1e-9
        resume = (r.sim_time and sim_gap_s is not None
                  and 0 < sim_gap_s <= r.input_timeout_s)
        if not resume:
            ch.controller.reset()
            ch.last_good_stamp_ns = None
        ch.faulted = False
        self._event('info', f'channel {ch.number}: good gap data, controlling ' +
                    ('(states kept: simulated time did not pass the timeout)' if resume
                     else '(from zero states)'))

    def _step(self, ch: SupervisedChannel, stamp_ns: int, gap: float, now_wall: float):
        dt = self.rules.sample_period_s if ch.last_good_stamp_ns is None else \
            (stamp_ns - ch.last_good_stamp_ns) * 1e-9
        w = self.rules.nominal_gap_m - gap
        force = ch.controller.step(w, dt)
        ch.displacement_m = w
        ch.last_good_stamp_ns = stamp_ns
        ch.last_good_wall = now_wall
        ch.ever_good = True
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
