"""When the plant steps (no rclpy): strip_sim's real-time and lockstep loops.

* ``realtime``: a step every ``sample_period_s`` on absolute deadlines, serving the
  node's callbacks (``spin``) until the next one, so simulated time (and /clock) runs at
  wall speed unless the machine cannot keep up: a loop more than 20 samples behind
  resynchronizes and counts an overrun.
* ``lockstep``: after each sample the loop waits until every live channel has answered
  it (pipelined, with the computation delay: the sample before;
  :meth:`strip_model.plant_supervision.LoopCoordinator.lockstep_action`), re-sends the
  unanswered sample every ``resend_period_s``, declares the missing channels dead after
  the timeout (``startup_timeout_s`` for the first sample, ``channel_timeout_s`` after)
  and steps.  With ``wait_for_recording_s`` > 0 the first step also waits, re-sending
  the first sample, until the recorder receives every stream of the loop or that time
  has passed.  With ``max_speed`` > 0 a step also waits until simulated time is no
  more than ``max_speed`` times the wall time since the loop started (a loop slower
  than that takes no credit: it is never let run faster to catch up).

The node supplies the plant side (:class:`PacedPlant`), the executor's ``spin`` and a
logger; times are seconds of the injected monotonic clock (wall time).  The status goes
out every ``status_period_s`` (the first after at most 0.2 s).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from typing import Callable, Protocol

from strip_model.plant_supervision import recording_missing

from strip_ros_common import topics

RESYNC_SAMPLES = 20
"""Real time: a loop this many samples behind its deadline resynchronizes (an overrun)."""
FIRST_STATUS_S = 0.2
"""The first status goes out after at most this long [s], whatever the status period."""
LOCKSTEP_SPIN_S = 0.002
RECORDING_SPIN_S = 0.005


@dataclass(frozen=True)
class PacingSettings:
    """The loop's timing, from the plant's (read-only) parameters; seconds of wall time."""

    mode: str
    sample_period_s: float
    status_period_s: float
    startup_timeout_s: float = 20.0
    channel_timeout_s: float = 1.0
    resend_period_s: float = 0.02
    wait_for_recording_s: float = 0.0
    max_speed: float = 0.0

    @classmethod
    def from_values(cls, p: dict) -> PacingSettings:
        """From the plant node's parameter values (strip_model.plant_schema)."""
        return cls(p['mode'], p['sample_period_s'], p['status_period_s'],
                   p['lockstep.startup_timeout_s'], p['lockstep.channel_timeout_s'],
                   p['lockstep.resend_period_s'], p['lockstep.wait_for_recording_s'],
                   p['lockstep.max_speed'])

    @property
    def gates_recording(self) -> bool:
        """Lockstep holds its first step for the recorder."""
        return self.mode == 'lockstep' and self.wait_for_recording_s > 0


class PacedPlant(Protocol):
    """What the loop asks of the node."""

    def step(self) -> None:
        """Step the plant and publish the new sample."""

    def resend(self) -> None:
        """Publish the current sample again (lost or not yet discovered)."""

    def publish_status(self) -> None:
        """Publish the status and start a new status period."""

    def recording_missing(self) -> list[str]:
        """The loop's topics the recorder does not receive yet (empty: all of them)."""

    def recording_gate_done(self) -> None:
        """The recording gate is passed: its inputs are no longer needed."""


class Pacer:
    """Runs the plant's loop (module doc) until ``running()`` turns False."""

    def __init__(self, settings: PacingSettings, loop, plant: PacedPlant, logger,
                 clock: Callable[[], float] = time.monotonic):
        self.settings, self.loop, self.plant, self.log = settings, loop, plant, logger
        self.clock = clock
        self.overruns = 0
        self.gate_open = settings.gates_recording  # the first step still waits for it
        self._next_status = 0.0
        self._paced_from, self._paced_steps = None, 0  # lockstep speed cap's reference

    def run(self, spin: Callable[[float], None], running: Callable[[], bool]) -> None:
        """``spin(timeout_s)`` serves the node's callbacks for at most that long."""
        self._next_status = self.clock() + min(self.settings.status_period_s, FIRST_STATUS_S)
        if self.settings.mode == 'realtime':
            self._run_realtime(spin, running)
        else:
            self._run_lockstep(spin, running)

    def _status_due(self, now: float) -> None:
        if now >= self._next_status:
            self.plant.publish_status()
            self._next_status = now + self.settings.status_period_s

    def _step(self) -> None:
        self.loop.stepped()  # counts the sample (closed or not) for the status period
        self.plant.step()

    def _run_realtime(self, spin, running) -> None:
        period = self.settings.sample_period_s
        deadline = self.clock() + period
        while running():
            now = self.clock()
            if now < deadline:
                spin(deadline - now)
                continue
            self._step()
            deadline += period
            if now - deadline > RESYNC_SAMPLES * period:  # fell far behind: resynchronize
                self.overruns += 1
                deadline = now + period
            self._status_due(now)

    def _run_lockstep(self, spin, running) -> None:
        timeout = self.settings.startup_timeout_s  # the first sample waits longer
        while running():
            if not self._wait_for_answers(spin, running, timeout):
                return
            timeout = self.settings.channel_timeout_s
            if self.settings.max_speed > 0:
                self._hold_to_speed(spin, running)
            self._step()
            if not self.loop.live():  # nobody to wait for: still serve parameters, services
                spin(0)
            self._status_due(self.clock())

    def set_max_speed(self, max_speed: float) -> None:
        """A new lockstep speed cap (0: none), from the next step on."""
        self.settings = replace(self.settings, max_speed=float(max_speed))
        self._paced_from = None

    def _hold_to_speed(self, spin, running) -> None:
        """Lockstep no faster than ``max_speed`` x wall time: wait (serving callbacks)
        until the next step is due."""
        period = self.settings.sample_period_s / self.settings.max_speed
        now = self.clock()
        start, steps = self._paced_from, self._paced_steps
        if start is None or now - (start + steps * period) > RESYNC_SAMPLES * period:
            self._paced_from, self._paced_steps = now, 1  # no credit to catch up
            return
        due = start + steps * period
        while now < due and running():
            self._status_due(now)
            spin(due - now)
            now = self.clock()
        self._paced_steps = steps + 1

    def _wait_for_answers(self, spin, running, timeout_s: float) -> bool:
        """Wait until the step may go (answered, or the missing declared dead); False
        when ``running()`` turned False meanwhile."""
        waited_from = last_send = self.clock()
        while True:
            now = self.clock()
            action = self.loop.lockstep_action(now, waited_from, last_send, timeout_s,
                                               self.settings.resend_period_s)
            if action == 'step':
                if self.gate_open:
                    self._wait_for_recording(spin, running)
                return True
            if action == 'dead':
                missing = self.loop.declare_dead()
                self.log.error(
                    f'lockstep: no answer from channel(s) {missing} for {timeout_s:g} s; '
                    'no longer waiting for them (their force times out to zero)')
                return True
            if action == 'resend':
                self.plant.resend()
                last_send = now
            self._status_due(now)
            spin(LOCKSTEP_SPIN_S)
            if not running():
                return False

    def _wait_for_recording(self, spin, running) -> None:
        """Hold the first step until the recorder has matched every publisher of the loop
        (DDS discovery between the recorder and a controller can finish seconds after
        the loop closed, and lockstep would step the first samples unrecorded)."""
        s = self.settings
        t0 = last_send = self.clock()
        missing = self.plant.recording_missing()
        while missing and running() and self.clock() - t0 < s.wait_for_recording_s:
            now = self.clock()
            if now - last_send > s.resend_period_s:
                self.plant.resend()  # keeps the gap stream (and its DDS deadline) alive
                last_send = now
            self._status_due(now)
            spin(RECORDING_SPIN_S)
            missing = self.plant.recording_missing()
        waited = self.clock() - t0
        if missing:
            self.log.warning(
                f'lockstep: the recorder has not matched {", ".join(missing)} after '
                f'{waited:.1f} s; stepping anyway: the recording may miss the first samples')
        else:
            self.log.info(f'lockstep: the recorder receives every stream of the '
                          f'loop (waited {waited:.2f} s); stepping')
        self.gate_open = False
        self.plant.recording_gate_done()


def recording_gate_missing(recorder: dict[str, tuple[int, bool]] | None,
                           command_publishers: int,
                           writers: dict[str, tuple[int, int]]) -> list[str]:
    """The loop's topics a recorder does not receive yet (the lockstep recording gate).

    The gaps (re-sent while the plant holds) and every controller's answers
    (``command_publishers`` seen by the plant, at least one) must have reached the
    recorder; the truth streams, published once per sample, need the recorder matched
    and, per topic in ``writers`` (matched subscriptions, subscribers known), this
    plant's writer matched to every subscriber it knows.  ``recorder``: as
    strip_model.plant_supervision.recording_missing.
    """
    need = {topics.GAPS: (1, True), topics.FORCE_COMMAND: (max(1, command_publishers), True)}
    for topic, (matched, known) in writers.items():
        need[topic] = (1, False)
        if matched < known:
            return [f'{topic} (not yet sending to every subscriber)']
    return recording_missing(recorder, need)
