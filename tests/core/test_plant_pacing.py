"""strip_sim's loop without ROS: real-time deadlines and overruns, lockstep waits,
re-sends, dead channels, pipelining and the recording gate (strip_sim.pacing) on a
simulated wall clock."""

import math

import pytest
from strip_model.plant_schema import PLANT_SCHEMA
from strip_model.plant_supervision import LoopCoordinator

from strip_ros_common import topics
from strip_sim.pacing import Pacer, PacingSettings, recording_gate_missing

MS = 1_000_000
DT = 1e-3


class Log:
    def __init__(self):
        self.lines = []

    def info(self, text):
        self.lines.append(('info', text))

    def warning(self, text):
        self.lines.append(('warning', text))

    def error(self, text):
        self.lines.append(('error', text))


class FakeLine:
    """A plant and its controllers on a simulated wall clock: ``spin`` lets the time pass
    and delivers the controllers' answers that are due (each ``delay_s`` after the
    sample went out, for the channels in ``answering``)."""

    def __init__(self, settings, lock_channels=(1, 2), pipelined=False, answering=(1, 2),
                 delay_s=0.0005, step_cost_s=0.0):
        self.t = 0.0
        self.loop = LoopCoordinator(5, lock_channels, pipelined=pipelined)
        self.log = Log()
        self.pacer = Pacer(settings, self.loop, self, self.log, clock=lambda: self.t)
        self.answering, self.delay_s, self.step_cost_s = set(answering), delay_s, step_cost_s
        self.k = 0
        self.step_times, self.resends, self.statuses, self.spins = [], [], [], []
        self.pending = []  # (due wall, stamp ns)
        self.missing_until = -1.0  # recording_missing() is non-empty before this wall time
        self.gate_done = 0
        self.answered_k = -1  # the newest sample answered
        self.ahead = []  # per step: samples stepped past beyond the newest answered
        self.slow_steps = {}  # step number -> its extra cost [s]
        self._send()

    def _send(self):
        self.loop.sample_sent(self.k * MS, self.t)
        self.pending.append((self.t + self.delay_s, self.k * MS))

    # PacedPlant
    def step(self):
        self.ahead.append(self.k - self.answered_k)
        self.k += 1
        self.step_times.append(self.t)
        self.t += self.step_cost_s + self.slow_steps.get(self.k, 0.0)
        self._send()

    def resend(self):
        self.resends.append((self.t, self.k))

    def publish_status(self):
        self.statuses.append(self.t)

    def recording_missing(self):
        return ['/strip/force_command'] if self.t < self.missing_until else []

    def recording_gate_done(self):
        self.gate_done += 1

    # the executor
    def spin(self, timeout_s):
        self.spins.append(timeout_s)
        self.t += max(timeout_s, 1e-9)
        due = [p for p in self.pending if p[0] <= self.t]
        self.pending = [p for p in self.pending if p[0] > self.t]
        for _, stamp in due:
            if self.answering:
                self.answered_k = max(self.answered_k, stamp // MS)
            self.loop.answer(stamp, sorted(self.answering), self.t)

    def run(self, until):
        self.pacer.run(self.spin, lambda: not until(self))


def realtime(**kw):
    return PacingSettings('realtime', DT, kw.pop('status_period_s', 1.0), **kw)


def lockstep(**kw):
    kw.setdefault('startup_timeout_s', 0.5)
    kw.setdefault('channel_timeout_s', 0.05)
    return PacingSettings('lockstep', DT, kw.pop('status_period_s', 1.0), **kw)


def test_settings_from_the_schema_defaults_and_the_recording_gate():
    values = dict(PLANT_SCHEMA.defaults())
    s = PacingSettings.from_values(values)
    assert (s.mode, s.sample_period_s, s.status_period_s) == ('realtime', 1e-3, 1.0)
    assert (s.startup_timeout_s, s.channel_timeout_s, s.resend_period_s) == (20.0, 1.0, 0.02)
    assert not s.gates_recording
    values.update({'lockstep.wait_for_recording_s': 10.0})
    assert not PacingSettings.from_values(values).gates_recording  # real time never waits
    values.update(mode='lockstep')
    assert PacingSettings.from_values(values).gates_recording


def test_realtime_steps_on_absolute_deadlines_and_resynchronizes_far_behind():
    line = FakeLine(realtime(status_period_s=0.0045))
    line.run(lambda ln: ln.t >= 0.0155)
    assert line.step_times == pytest.approx([k * DT for k in range(1, 16)])
    # slept to each deadline (and a rounding's worth more, at most)
    assert [s for s in line.spins if s > 1e-6] == pytest.approx([DT] * 16)
    assert line.statuses == pytest.approx([0.005, 0.010, 0.015])  # first after 4.5 ms
    # 10 samples behind: caught up back to back on the same deadlines, no overrun
    line = FakeLine(realtime())
    line.slow_steps = {3: 0.0100}
    line.run(lambda ln: ln.k >= 20)
    assert line.pacer.overruns == 0
    assert line.step_times[3:13] == pytest.approx([0.013] * 10)  # steps 4-13 at once
    assert line.step_times[13:] == pytest.approx([k * DT for k in range(14, 21)])
    # 30 samples behind: one late step, then a new deadline from now, one overrun
    line = FakeLine(realtime())
    line.slow_steps = {3: 0.030}
    line.run(lambda ln: ln.k >= 10)
    assert line.pacer.overruns == 1
    assert line.step_times[3] == pytest.approx(0.033)
    assert line.step_times[4:] == pytest.approx([0.033 + k * DT for k in range(1, 7)])


def test_realtime_first_status_after_at_most_0_2_s_then_every_period():
    line = FakeLine(realtime(status_period_s=1.0))
    line.run(lambda ln: ln.t >= 2.5)
    assert len(line.statuses) == 3 and line.statuses[0] == pytest.approx(0.2, abs=1e-3)
    gaps = [b - a for a, b in zip(line.statuses, line.statuses[1:])]
    assert all(1.0 <= g <= 1.0 + 1.5e-3 for g in gaps)  # from the status, to the next step


def test_lockstep_steps_when_answered_resends_and_declares_the_silent_dead():
    line = FakeLine(lockstep(resend_period_s=0.02), answering=(1, 2), delay_s=0.0005)

    dead_at = {}

    def scenario(ln):  # channel 2 silent for samples 5-7
        ln.answering = {1} if 5 <= ln.k < 8 else {1, 2}
        dead_at[ln.k] = set(ln.loop.dead)
        return ln.k >= 10
    line.run(scenario)
    # each step as soon as both answered (0.5 ms after the sample went out, 2 ms spins)
    assert line.step_times[:5] == pytest.approx([0.002, 0.004, 0.006, 0.008, 0.010])
    # sample 5 unanswered by channel 2: re-sent every 20 ms, channel 2 dead after the
    # channel timeout (50 ms; the first sample would have waited the startup timeout)
    waited = line.step_times[5] - line.step_times[4]
    assert 0.05 <= waited < 0.055
    assert len(line.resends) == 2 and all(k == 5 for _, k in line.resends)
    assert line.log.lines == [('error', 'lockstep: no answer from channel(s) [2] for 0.05 s; '
                                        'no longer waiting for them (their force times out '
                                        'to zero)')]
    # dead: not waited for any more (samples 6, 7), live again when it answers (8, 9)
    assert [round(b - a, 4) for a, b in zip(line.step_times[5:], line.step_times[6:])] == \
        [0.002] * 4
    assert dead_at[5] == set() and dead_at[7] == {2} and dead_at[10] == set()


def test_lockstep_first_sample_waits_the_startup_timeout_and_no_channel_runs_free():
    line = FakeLine(lockstep(startup_timeout_s=0.3), answering=())
    line.run(lambda ln: ln.k >= 3)
    assert 0.3 < line.step_times[0] < 0.305
    assert line.loop.dead == {1, 2}
    # nobody to wait for: the steps go on back to back, callbacks served between them
    assert line.step_times[1:] == pytest.approx([line.step_times[0]] * 2, abs=1e-4)
    assert 0 in line.spins


def test_lockstep_pipelined_steps_on_the_answers_to_the_sample_before():
    # answers take 3 ms, seen at the next 2 ms spin: each step waits for its own sample's
    plain = FakeLine(lockstep(), pipelined=False, delay_s=0.003)
    plain.run(lambda ln: ln.k >= 6)
    assert plain.step_times == pytest.approx([0.004, 0.008, 0.012, 0.016, 0.020, 0.024])
    assert plain.ahead == [0] * 6  # never past a sample not answered
    # pipelined the first step still waits for the answers to sample 0; then the plant
    # steps k -> k+1 once k-1 is answered, one sample ahead of the answers at most
    line = FakeLine(lockstep(), pipelined=True, delay_s=0.003)
    line.run(lambda ln: ln.k >= 6)
    assert line.step_times == pytest.approx([0.004, 0.004, 0.008, 0.008, 0.012, 0.012])
    assert line.ahead == [0, 1, 0, 1, 0, 1]
    assert line.resends == [] and line.loop.dead == set()


def test_lockstep_stops_waiting_when_running_turns_false():
    line = FakeLine(lockstep(startup_timeout_s=10.0), answering=())
    line.run(lambda ln: ln.t > 0.1)
    assert line.k == 0 and line.step_times == []


def test_recording_gate_holds_the_first_step_resending_until_the_recorder_hears():
    line = FakeLine(lockstep(wait_for_recording_s=5.0, resend_period_s=0.02))
    assert line.pacer.gate_open
    line.missing_until = 0.5
    line.run(lambda ln: ln.k >= 3)
    assert 0.5 <= line.step_times[0] < 0.51  # answered at 2 ms, held for the recorder
    # re-sent every 20-25 ms (the resend period, in 5 ms spins) while held
    assert all(k == 0 for _, k in line.resends) and 19 <= len(line.resends) <= 25
    assert line.gate_done == 1 and not line.pacer.gate_open
    assert line.log.lines[-1][0] == 'info' and 'receives every stream' in line.log.lines[-1][1]
    assert line.step_times[2] - line.step_times[1] < 0.003  # later steps are not gated
    assert line.statuses  # the status goes on while it holds


def test_recording_gate_gives_up_after_its_time_and_warns():
    line = FakeLine(lockstep(wait_for_recording_s=0.3))
    line.missing_until = math.inf
    line.run(lambda ln: ln.k >= 2)
    assert 0.3 <= line.step_times[0] < 0.31
    level, text = line.log.lines[-1]
    assert level == 'warning' and '/strip/force_command' in text and 'after 0.3 s' in text
    assert line.gate_done == 1


def test_recording_gate_missing_needs_gaps_commands_and_every_truth_subscriber():
    heard = {topics.GAPS: (1, True), topics.FORCE_COMMAND: (2, True),
             topics.DISPLACEMENT_TRUE: (1, False), topics.FORCE_APPLIED: (1, False)}
    writers = {topics.DISPLACEMENT_TRUE: (2, 2), topics.FORCE_APPLIED: (2, 2)}
    assert recording_gate_missing(heard, 2, writers) == []
    assert recording_gate_missing(heard, 3, writers) == [topics.FORCE_COMMAND]
    assert recording_gate_missing(None, 2, writers) == ['(no recorder status yet)']
    # a writer not yet matched to a subscriber the graph knows: wait, whatever the recorder
    late = dict(writers, **{topics.FORCE_APPLIED: (1, 2)})
    assert recording_gate_missing(heard, 2, late) == [
        f'{topics.FORCE_APPLIED} (not yet sending to every subscriber)']
    # no controller seen yet: the recorder must still hear one
    assert recording_gate_missing(dict(heard, **{topics.FORCE_COMMAND: (0, False)}), 0,
                                  writers) == [topics.FORCE_COMMAND]


def test_lockstep_max_speed_caps_simulated_time_to_a_multiple_of_wall_time():
    # the fake executor's wait costs 2 ms of wall time a sample: unpaced, 0.5 x wall speed
    line = FakeLine(lockstep(), delay_s=0.00005)
    line.run(lambda ln: ln.k >= 500)
    assert line.step_times[-1] - line.step_times[0] == pytest.approx(499 * 0.002, rel=0.01)
    for speed in (0.25, 0.1):
        line = FakeLine(lockstep(max_speed=speed), delay_s=0.00005)
        line.run(lambda ln: ln.k >= 500)
        wall = line.step_times[-1] - line.step_times[0]
        assert wall == pytest.approx(499 * DT / speed, rel=0.01)
    # a short stall is made up within the cap's 20-sample slack; a loop that fell further
    # behind takes no credit: it never runs faster than the cap to catch up
    line = FakeLine(lockstep(max_speed=0.25), delay_s=0.00005)
    line.slow_steps = {100: 0.2}
    line.run(lambda ln: ln.k >= 300)
    gaps = [b - a for a, b in zip(line.step_times[101:], line.step_times[102:])]
    assert min(gaps) >= 0.004 * 0.99


def test_lockstep_max_speed_changed_while_running():
    line = FakeLine(lockstep(), delay_s=0.00005)
    line.run(lambda ln: ln.k >= 100)
    line.pacer.set_max_speed(0.1)  # 10 ms a sample from the next step
    line.run(lambda ln: ln.k >= 200)
    assert line.step_times[199] - line.step_times[101] == pytest.approx(98 * 0.01, rel=0.01)
    line.pacer.set_max_speed(0.0)  # no cap: back to the executor's 2 ms
    line.run(lambda ln: ln.k >= 300)
    assert line.step_times[299] - line.step_times[201] == pytest.approx(98 * 0.002, rel=0.01)
