"""The plant's loop bookkeeping and health (ROS-free; times come in as numbers).

:class:`LoopCoordinator` knows, for the sample the plant published last, which channels
have answered it (a force command with that stamp), which channels are dead (lockstep:
no answer within the channel timeout; live again when they answer), how long answers
took and how many loops closed within one sample in a status period.
:meth:`LoopCoordinator.lockstep_action` is the lockstep rule: step when every live
channel has answered, re-send an unanswered sample every ``resend_period_s``, declare
the missing channels dead after the timeout.  :func:`plant_health` turns the plant's
state into a level and a message.  :class:`TensionMeter` decides when the plant's
tension meter publishes its reading.

Stamps are integer nanoseconds of simulated time; ``wall`` values are seconds of a
monotonic clock.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .health import ERROR, OK, WARN

SENT_HISTORY = 200
"""Publication times kept for the latency of late answers (0.2 s at 1 kHz)."""


def parse_command(names, efforts, index: dict) -> tuple[list, list, int]:
    """(channels 1-based, forces [N], rejected count) of a force command.

    Unknown actuator names and names without an effort are rejected (counted).
    """
    chans, forces, rejected = [], [], 0
    for name, f in zip(names, efforts):
        i = index.get(name)
        if i is None:
            rejected += 1
            continue
        chans.append(i + 1)
        forces.append(f)
    rejected += max(0, len(names) - len(efforts))
    return chans, forces, rejected


@dataclass
class PeriodStats:
    """One status period: samples stepped, loops closed, latencies [us]."""

    samples: int
    closed: int
    latency_p50_us: float
    latency_p99_us: float
    latency_max_us: float

    @property
    def closed_pct(self) -> float:
        return 100.0 * self.closed / self.samples if self.samples else math.nan


class LoopCoordinator:
    """Answers to the current sample, dead channels and loop statistics (module doc).

    ``pipelined`` (lockstep with the plant's one-sample computation delay): the force
    answering sample k acts from t_k+1 on, so the plant may step k -> k+1 as soon as
    every live channel has answered sample k-1 (it steps while the controllers answer
    k); an answer to k stands in for a lost answer to k-1.  The first step still waits
    for the answers to sample 0 (the start-up wait: the loop closes before the pipeline
    runs, and a controller still starting is not declared dead after the shorter channel
    timeout).  In real time the deadline stays one sample (an answer to k must be in
    before t_k+1), so there it is off.
    """

    def __init__(self, n_channels: int, lock_channels, pipelined: bool = False):
        self.n_channels = n_channels
        self.lock_channels = sorted(lock_channels)
        self.pipelined = bool(pipelined)
        self.answered = np.zeros(n_channels, dtype=bool)
        self.answered_previous = np.zeros(n_channels, dtype=bool)  # sample 0 waits for its own
        self.previous_ns = None
        self._started = False
        self.current_ns = 0
        self.dead: set = set()
        self.seen: set = set()
        self._sent_wall: dict = {}
        self._timed: set = set()
        self.latencies: list = []
        self.samples_in_period = 0
        self.closed_in_period = 0

    # --- samples and answers ------------------------------------------------------------
    def sample_sent(self, stamp_ns: int, wall: float) -> None:
        """A new sample went out at ``wall``: nobody has answered it yet."""
        if self._started:  # the answers to the sample before stay for a pipelined step
            self.previous_ns = self.current_ns
            self.answered_previous = self.answered.copy()
        self._started = True
        self.current_ns = stamp_ns
        self.answered[:] = False
        self._sent_wall[stamp_ns] = wall
        if len(self._sent_wall) > SENT_HISTORY:
            oldest = next(iter(self._sent_wall))
            del self._sent_wall[oldest]
            self._timed.discard(oldest)

    def from_future(self, stamp_ns: int) -> bool:
        """A command stamped after the current sample answers no sample of this plant."""
        return stamp_ns > self.current_ns

    def answer(self, stamp_ns: int, channels, wall: float) -> list[int]:
        """Channels (1-based) answered ``stamp_ns`` with a finite force at ``wall``.

        Returns the channels that were dead and answer again.
        """
        revived = []
        for ch in channels:
            if ch in self.dead:
                self.dead.discard(ch)
                revived.append(ch)
            self.seen.add(ch)
            if stamp_ns == self.current_ns:
                self.answered[ch - 1] = True
            elif stamp_ns == self.previous_ns:
                self.answered_previous[ch - 1] = True
        if stamp_ns in self._sent_wall and stamp_ns not in self._timed:
            self._timed.add(stamp_ns)  # first answer to that sample, in time or late
            self.latencies.append(wall - self._sent_wall[stamp_ns])
        return revived

    def live(self) -> list[int]:
        return [c for c in self.lock_channels if c not in self.dead]

    def _ready(self, c: int) -> bool:
        if self.pipelined:
            return bool(self.answered_previous[c - 1] or self.answered[c - 1])
        return bool(self.answered[c - 1])

    def all_answered(self) -> bool:
        """Every live channel answered what the next step needs (the current sample, or
        pipelined the one before)."""
        return all(self._ready(c) for c in self.live())

    def missing(self) -> list[int]:
        return [c for c in self.live() if not self._ready(c)]

    def lockstep_action(self, now: float, waited_from: float, last_send: float,
                        timeout_s: float, resend_period_s: float) -> str:
        """'step' (every live channel answered), 'dead' (the timeout passed: call
        :meth:`declare_dead`), 'resend' (re-publish the sample) or 'wait'."""
        if self.all_answered():
            return 'step'
        if now - waited_from > timeout_s:
            return 'dead'
        if now - last_send > resend_period_s:
            return 'resend'
        return 'wait'

    def declare_dead(self) -> list[int]:
        """The live channels that did not answer are dead; returns them."""
        missing = self.missing()
        self.dead.update(missing)
        return missing

    def stepped(self) -> None:
        """The plant steps past the current sample: count it for the period."""
        self.samples_in_period += 1
        live = self.live()
        if live and all(self._ready(c) for c in live):
            self.closed_in_period += 1

    # --- statistics ---------------------------------------------------------------------
    def period(self) -> PeriodStats:
        lat = np.array(self.latencies) * 1e6 if self.latencies else np.zeros(1)
        return PeriodStats(self.samples_in_period, self.closed_in_period,
                           float(np.percentile(lat, 50)), float(np.percentile(lat, 99)),
                           float(lat.max()))

    def new_period(self) -> None:
        self.latencies = []
        self.samples_in_period = self.closed_in_period = 0


def recording_missing(recorder: dict[str, tuple[int, bool]] | None,
                      need: dict[str, tuple[int, bool]]) -> list[str]:
    """The loop topics a recorder does not receive yet (a lockstep plant's start gate).

    ``recorder``: per topic, the publishers the recorder's subscription has matched and
    whether a message came in (None: no recorder status seen yet); ``need``: per topic,
    the publishers it must have matched and whether a message must have come in (a
    reader matches a best-effort writer before that writer sends to it: only a message
    proves the path).  An empty list: stepping loses nothing from the recording.
    """
    if recorder is None:
        return ['(no recorder status yet)']
    missing = []
    for topic, (publishers, must_hear) in need.items():
        matched, heard = recorder.get(topic, (0, False))
        if matched < publishers or (must_hear and not heard):
            missing.append(topic)
    return missing


class TensionMeter:
    """When the simulated tension meter publishes its reading on /strip/tension: at the
    first sample, on every change of the reading, and every ``period_ns`` of simulated
    time since its last publication (0 = on a change only, as a PLC or an OPC UA write
    that sends a value once)."""

    def __init__(self, period_ns: int):
        if period_ns < 0:
            raise ValueError(f'tension meter period {period_ns} ns must be >= 0')
        self.period_ns = int(period_ns)
        self.sent: tuple[float, int] | None = None  # (reading [N], stamp [ns])
        self.published = 0

    def due(self, reading_n: float, stamp_ns: int) -> bool:
        """True when the reading [N] must be published at this sample (then counted as
        sent).  A non-finite reading is never due (the plant validates its inputs)."""
        if not math.isfinite(reading_n):
            return False
        last = self.sent
        if last is not None and reading_n == last[0] and (
                self.period_ns == 0 or stamp_ns - last[1] < self.period_ns):
            return False
        self.sent = (float(reading_n), int(stamp_ns))
        self.published += 1
        return True


def late_loops_problem(mode: str, stats: PeriodStats, answered_ever: bool,
                       min_closed_pct: float) -> str:
    """Real time only: why this period's results depart from lockstep, or ''."""
    if mode != 'realtime' or stats.samples < 10 or not answered_ever:
        return ''
    closed = stats.closed_pct
    if closed >= min_closed_pct:
        return ''
    return (f'real time: only {closed:.1f} % of loops closed within one sample (p99 '
            f'latency {stats.latency_p99_us:.0f} us): late forces add delay, so results '
            'depart from lockstep; SCHED_FIFO for the plant and controllers '
            '(line.fifo_priority) helps, --lockstep does not depend on timing')


def plant_health(contact: str | None, dead, timed_out, started: bool, last_problem: str,
                 late_loops: str, no_stable_gain: str = '') -> tuple[int, str]:
    """(level, message) of the plant, worst first: contact fault and dead channels are
    ERROR; a statically unstable strip (the magnets' negative stiffness at or above
    K_crit: no gain can hold it), a command timeout (after the first step), a rejected
    input or loops closing late in real time are WARN."""
    if contact is not None:  # with its likely cause when no gain can hold the strip
        return ERROR, 'contact fault: ' + contact + (f'; {no_stable_gain}' if no_stable_gain
                                                      else '')
    if dead:
        return ERROR, f"no answer from channel(s) {' '.join(map(str, sorted(dead)))}"
    if no_stable_gain:
        return WARN, no_stable_gain
    if timed_out and started:
        return WARN, f"command timeout on channel(s) {' '.join(map(str, timed_out))}"
    if last_problem:
        return WARN, last_problem
    if late_loops:
        return WARN, late_loops
    return OK, 'running'


def plant_config(values: dict):
    """(PlantConfig, RuntimeSettings) from the plant node's parameter values
    (plant_schema); the default eccentricity entry points span the strip's width."""
    from .params import StripParameters
    from .plant_schema import DEFAULT_ENTRY_X, PACING_PARAMETERS, PLANT_SCHEMA
    from .simulation import PlantConfig, RuntimeSettings

    p = values
    strip = StripParameters(thickness_m=p['strip.thickness_m'], width_m=p['strip.width_m'])
    entry_x = list(p['eccentricity.entry_x_m'])
    if entry_x == DEFAULT_ENTRY_X:
        entry_x = [x * strip.width_m / 1.2 for x in entry_x]
    config = PlantConfig(
        strip=strip, sample_period_s=p['sample_period_s'], substeps=p['substeps'],
        tension_min_n=p['tension_min_n'], tension_max_n=p['tension_max_n'],
        krylov_q=p['krylov_q'], expansion_tensions=p['expansion_tensions'],
        nominal_gap_m=p['nominal_gap_m'], contact_gap_m=p['contact_gap_m'],
        actuator_model=p['actuator_model'], force_limit_n=p['force_limit_n'],
        bias_current_a=p['bias_current_a'], eccentricity_x_m=tuple(entry_x),
        eccentricity_y_m=p['eccentricity.entry_y_m'],
        air_knife_band_m=tuple(p['air_knife.band_y_m']), crossbow_shape=p['crossbow.shape'],
        crossbow_reference_tension_n=p['crossbow.reference_tension_n'], seed=p['seed'],
        mismatch_negative_stiffness_n_per_m=tuple(p['mismatch.negative_stiffness_n_per_m']),
        mismatch_thickness_scale=p['mismatch.thickness_scale'],
        computation_delay_samples=p['computation_delay_samples'],
        roll_diameter_m=p['roll_diameter_m'])
    settings = RuntimeSettings().validated(**{prm.field: p[prm.name] for prm in PLANT_SCHEMA
                                              if not prm.read_only
                                              and prm.name not in PACING_PARAMETERS})
    return config, settings


class PlantLineSpeed:
    """The plant's /strip/line_speed input: the roll turns with the line, so its
    eccentricity frequency follows f = v / (pi D) (phase continuous).  A reading is
    validated like the tension (control.LineSpeedInput: finite, in [0,
    ``line_speed_max_m_s``]); a bad one is refused with the reason and the last valid
    speed kept."""

    def __init__(self, values: dict):
        from .control import LineSpeedInput
        self.speed = LineSpeedInput(roll_diameter_m=values['roll_diameter_m'],
                                    max_m_s=values['line_speed_max_m_s'])

    def apply(self, sim, speed_m_s) -> tuple[str, float]:
        """('', f [Hz]) after the plant followed the reading, or (reason, nan)."""
        try:
            self.speed.update(speed_m_s)
            return '', sim.set_line_speed(self.speed.speed_m_s)
        except ValueError as exc:
            return f'line speed rejected: {exc}', math.nan
