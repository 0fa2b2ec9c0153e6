"""strip_sim node in-process (private rclpy context): topics, lockstep, inputs, parameters."""

import math
import time

import pytest

pytestmark = pytest.mark.ros

rclpy = pytest.importorskip('rclpy')


def _make(context, **overrides):
    from rclpy.parameter import Parameter
    from strip_sim.node import StripSimNode

    import strip_sim  # noqa: F401  (one BLAS thread)
    params = {'mode': 'lockstep', 'lockstep.startup_timeout_s': 0.0,
              'lockstep.channel_timeout_s': 0.2, 'status_period_s': 0.1}
    params.update(overrides)
    return StripSimNode(context=context,
                        parameter_overrides=[Parameter(k, value=v) for k, v in params.items()])


class Probe:
    def __init__(self, context):
        from diagnostic_msgs.msg import DiagnosticStatus
        from rosgraph_msgs.msg import Clock
        from sensor_msgs.msg import JointState
        from std_msgs.msg import Float64

        from strip_ros_common import qos, topics
        self.node = rclpy.create_node('probe', context=context)
        self.gaps, self.applied, self.clock, self.status = [], [], [], None
        self.answer = None  # (names, forces) to answer each gap sample with
        self.answer_every = 1  # answer only every n-th sample
        n = self.node
        cs = qos.control_stream(depth=100, deadline_s=None)
        n.create_subscription(JointState, topics.GAPS, self._on_gaps, cs)
        n.create_subscription(JointState, topics.FORCE_APPLIED,
                              lambda m: self.applied.append(list(m.effort)), cs)
        n.create_subscription(Clock, topics.CLOCK, lambda m: self.clock.append(
            m.clock.sec + m.clock.nanosec * 1e-9), cs)
        n.create_subscription(DiagnosticStatus, topics.PLANT_STATUS, self._on_status,
                              qos.latched())
        self.cmd_pub = n.create_publisher(JointState, topics.FORCE_COMMAND, qos.control_stream())
        # the line's true tension in; the plant's tension meter out on /strip/tension
        self.tension_pub = n.create_publisher(Float64, topics.TENSION_TRUE, qos.latched())
        self.readings = []
        n.create_subscription(Float64, topics.TENSION, lambda m: self.readings.append(m.data),
                              qos.latched())

    def _on_gaps(self, msg):
        from sensor_msgs.msg import JointState
        self.gaps.append((msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9,
                          list(msg.position)))
        if self.answer is not None and len(self.gaps) % self.answer_every == 0:
            cmd = JointState()
            cmd.header.stamp = msg.header.stamp
            cmd.name, cmd.effort = self.answer
            self.cmd_pub.publish(cmd)

    def _on_status(self, msg):
        self.status = {kv.key: kv.value for kv in msg.values}
        self.status['_message'] = msg.message


def _run(plant, executor, until, timeout_s=20.0):
    end = time.monotonic() + timeout_s
    plant.run(executor, lambda: time.monotonic() < end and not until())
    assert until(), 'condition not reached in time'


@pytest.fixture
def graph(rclpy_context):
    from rclpy.experimental import EventsExecutor
    made = []

    def build(**overrides):
        plant = _make(rclpy_context, **overrides)
        probe = Probe(rclpy_context)
        ex = EventsExecutor(context=rclpy_context)
        ex.add_node(plant)
        ex.add_node(probe.node)
        made.append((plant, probe, ex))
        return plant, probe, ex

    yield build
    for plant, probe, ex in made:
        ex.shutdown()
        probe.node.destroy_node()
        plant.destroy_node()


def test_lockstep_alone_publishes_and_reports_dead_channels(graph):
    plant, probe, ex = graph()
    _run(plant, ex, lambda: len(probe.gaps) > 300 and probe.status is not None
         and probe.status['dead_channels'] == '1 2 3 4 5')
    stamps = [t for t, _ in probe.gaps]
    assert stamps[0] == 0.0
    steps = [round((b - a) * 1e6) for a, b in zip(stamps, stamps[1:])]
    # 1 ms samples, in order (best effort: the probe may miss some; 0: a re-send)
    assert all(s >= 0 and s % 1000 == 0 for s in steps) and 1000 in steps
    assert all(abs(g - 0.015) < 1e-3 for _, gaps in probe.gaps for g in gaps)
    assert probe.clock and probe.clock[-1] <= stamps[-1] + 1e-9
    assert probe.status['timed_out_channels'] == '1 2 3 4 5'
    # the reduced plant's limit against the full FE model's at 600 kgf, computed here
    from strip_model.fem import build_fe_model
    from strip_model.params import StripParameters, kgf_to_n
    from strip_model.stability import k_crit
    full = k_crit(build_fe_model(StripParameters()), kgf_to_n(600.0))
    assert float(probe.status['k_crit_ideal_n_per_m']) == pytest.approx(full, rel=2e-3)


@pytest.mark.parametrize('delay', [1, 0])
def test_lockstep_waits_for_the_controller_and_applies_its_force(graph, delay):
    plant, probe, ex = graph(**{'lockstep.channels': [1], 'lockstep.startup_timeout_s': 10.0,
                                'lockstep.channel_timeout_s': 1.0,
                                'computation_delay_samples': delay})
    probe.answer = (['actuator_1'], [5.0])
    _run(plant, ex, lambda: plant.sim.step_index >= 200)
    assert plant.dead == set()
    answered = [round(t * 1000) for t, _ in probe.gaps]
    # the default (computation_delay_samples 1) pipelines: at most one step ahead of the
    # answers, as the answer to k acts from t_k+1 on; without the delay never ahead
    assert plant.sim.delay_samples == delay and plant.loop.pipelined == bool(delay)
    assert plant.sim.step_index <= len(set(answered)) + delay
    assert probe.applied[-1][0] == pytest.approx(5.0)
    assert probe.applied[-1][1:] == [0.0, 0.0, 0.0, 0.0]
    # the answer stops: after channel_timeout_s the plant goes on without channel 1
    probe.answer = None
    n = plant.sim.step_index
    # (50 ms command timeout: with the delay the last answer acts one sample later)
    _run(plant, ex, lambda: plant.dead == {1} and plant.sim.step_index > n + 60, 30.0)
    assert plant.sim.last_force_n[0] == 0.0  # command timed out: zero force
    assert plant.sim.timed_out_channels()[0]


def test_recorded_lockstep_holds_the_first_step_until_the_recorder_hears_the_loop(graph):
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

    from strip_ros_common import qos, topics
    from strip_ros_common.status_keys import Recorder as Keys
    plant, probe, ex = graph(**{'lockstep.channels': [1], 'lockstep.startup_timeout_s': 10.0,
                                'lockstep.channel_timeout_s': 1.0,
                                'lockstep.wait_for_recording_s': 20.0})
    probe.answer = (['actuator_1'], [5.0])
    pub = probe.node.create_publisher(DiagnosticArray, topics.DIAGNOSTICS, qos.events())
    state = {'t0': None, 'heard': False, 'step_at_release': None}

    def recorder_status():
        now = time.monotonic()
        state['t0'] = state['t0'] or now
        if not state['heard'] and now - state['t0'] > 1.0 and len(probe.gaps) > 20:
            state['heard'] = True
            state['step_at_release'] = plant.sim.step_index
        heard = str(state['heard']).lower()
        values = {Keys.PUBLISHERS_PREFIX + topics.GAPS: '1',
                  Keys.HEARD_PREFIX + topics.GAPS: 'true',
                  Keys.PUBLISHERS_PREFIX + topics.FORCE_COMMAND: '1',
                  Keys.HEARD_PREFIX + topics.FORCE_COMMAND: heard,  # the answers not yet
                  Keys.PUBLISHERS_PREFIX + topics.DISPLACEMENT_TRUE: '1',
                  Keys.PUBLISHERS_PREFIX + topics.FORCE_APPLIED: '1'}
        pub.publish(DiagnosticArray(status=[DiagnosticStatus(
            name=Keys.NAME, values=[KeyValue(key=k, value=v) for k, v in values.items()])]))

    probe.node.create_timer(0.05, recorder_status)
    _run(plant, ex, lambda: plant.sim.step_index >= 100, 30.0)
    # answered, but held (the first sample re-sent) until the recorder heard the answers
    assert state['step_at_release'] == 0
    assert sum(1 for t, _ in probe.gaps if t == 0.0) > 10
    assert probe.applied[-1][0] == pytest.approx(5.0)


def test_realtime_plant_warns_when_loops_close_late(graph):
    plant, probe, ex = graph(mode='realtime', command_timeout_s=0.2, status_period_s=0.2)
    probe.answer = ([f'actuator_{n}' for n in range(1, 6)], [1.0] * 5)
    probe.answer_every = 3  # two samples of three go unanswered: a third closed at most

    def warned():
        return probe.status and probe.status['_message'].startswith('real time: only')
    _run(plant, ex, warned, 20.0)
    assert float(probe.status['loops_closed_pct']) < 40.0
    assert 'SCHED_FIFO' in probe.status['_message'] and '--lockstep' in probe.status['_message']


def test_inputs_and_parameters_are_validated(graph):
    from rclpy.parameter import Parameter
    from std_msgs.msg import Float64
    plant, probe, ex = graph()
    _run(plant, ex, lambda: plant.sim.step_index > 50)
    for i, value in enumerate((-100.0, float('nan'), float('inf'))):
        probe.tension_pub.publish(Float64(data=value))
        _run(plant, ex, lambda: plant.inputs.rejected_tensions > i, 5.0)
    assert plant.sim.tension_n == pytest.approx(600 * 9.80665)
    probe.tension_pub.publish(Float64(data=1300 * 9.80665))
    _run(plant, ex, lambda: abs(plant.sim.tension_n - 1300 * 9.80665) < 1e-6, 5.0)
    bad = [Parameter('eccentricity.amplitude_n', value=-1.0),
           Parameter('air_knife.band_hz', value=[30.0, 1.0]),
           Parameter('sensor.offset_m', value=[0.0, 0.0]),
           Parameter('mode', value='realtime'),
           Parameter('sensor.fault_channel', value=7)]
    for p in bad:
        result = plant.set_parameters([p])[0]
        assert not result.successful and result.reason, p.name
    assert plant.sim.settings.eccentricity_amplitude_n == 1.0
    ok = plant.set_parameters([Parameter('eccentricity.frequency_hz', value=7.0),
                               Parameter('crossbow.enabled', value=True)])
    assert all(r.successful for r in ok)
    assert plant.sim.settings.eccentricity_frequency_hz == 7.0
    assert plant.sim.settings.crossbow_enabled
    # commands with NaN or unknown names are rejected, never applied
    from sensor_msgs.msg import JointState
    cmd = JointState()
    cmd.name, cmd.effort = ['actuator_2', 'actuator_9'], [math.nan, 3.0]
    before = plant.sim.rejected_commands
    plant._on_command(cmd)
    assert plant.sim.rejected_commands == before + 2
    assert plant.sim.command_n[1] == 0.0


def test_bad_structural_configuration_is_refused(rclpy_context):
    with pytest.raises(ValueError, match='mode'):
        _make(rclpy_context, mode='fast')
    with pytest.raises(ValueError, match='lockstep.channels'):
        _make(rclpy_context, **{'lockstep.channels': [1, 1]})


def test_the_tension_meter_reports_the_reading_and_the_strip_keeps_its_true_tension(graph):
    """/strip/tension is the meter: on change only with period 0 (a PLC), its fault
    (tension_reading.override_n, the scenario's tension_reading_kgf) moves the reading and
    never the strip; /strip/tension_true moves both."""
    from rclpy.parameter import Parameter
    from std_msgs.msg import Float64
    t600, t1300 = 600 * 9.80665, 1300 * 9.80665
    plant, probe, ex = graph(**{'tension_reading.period_s': 0.0})
    _run(plant, ex, lambda: plant.sim.step_index > 300 and probe.readings)
    assert probe.readings == [pytest.approx(t600)]  # once, however many samples
    assert plant.set_parameters([Parameter('tension_reading.override_n', value=t1300)])[0] \
        .successful
    _run(plant, ex, lambda: len(probe.readings) >= 2, 5.0)
    assert probe.readings[-1] == pytest.approx(t1300)
    assert plant.sim.tension_n == pytest.approx(t600)  # the strip did not change
    _run(plant, ex, lambda: probe.status and probe.status.get('tension_reading_n', '')
         .startswith('12748'), 5.0)
    assert float(probe.status['tension_n']) == pytest.approx(t600, abs=0.1)
    plant.set_parameters([Parameter('tension_reading.override_n', value=0.0)])
    probe.tension_pub.publish(Float64(data=800 * 9.80665))
    _run(plant, ex, lambda: probe.readings[-1] == pytest.approx(800 * 9.80665), 5.0)
    assert plant.sim.tension_n == pytest.approx(800 * 9.80665)
    assert not plant.set_parameters([Parameter('tension_reading.scale', value=0.0)])[0] \
        .successful
    assert not plant.set_parameters([Parameter('tension_reading.period_s', value=1.0)])[0] \
        .successful  # read-only


def test_a_mismatch_that_buckles_the_strip_is_reported_not_a_wrong_limit(graph):
    """Issue 9: with a per-actuator mismatch the true K_crit came from k_crit_equal of the
    modified g, which skips its negative eigenvalue (2353 N/m here, for a strip that is
    statically unstable before any gain)."""
    plant, probe, ex = graph(**{'mismatch.negative_stiffness_n_per_m':
                                [0.0, 4000.0, 4000.0, 4000.0, 0.0]})
    _run(plant, ex, lambda: probe.status is not None and len(probe.gaps) > 10)
    assert probe.status['k_crit_true_n_per_m'] == 'nan'
    assert 'no stable gain' in probe.status['_message']
    assert 'statically unstable' in probe.status['_message']
