"""Whole graph in lockstep: plant + five-channel controller process (real DDS).

One graph is started for the module and reused: PPF damping against the frequency
response of the reduced model (1), the stability limit (2), crossbow removal (4),
garbage on the inputs (6), and the roll tone following the line speed and rejected
(issue 15).
"""

import math

import numpy as np
import pytest
from conftest import Graph, sine_amplitude

pytestmark = [pytest.mark.ros, pytest.mark.graph]

T600 = 600 * 9.80665
RATIO_TOLERANCE = 0.02  # measured amplitude ratio within this of the predicted one
CROSSBOW_TIME_S = 8.0   # the flatness loop (k_int 5000 N/(m s)) removes 95 % within this
K_INT_FLATNESS = 5000.0


@pytest.fixture(scope='module')
def line(module_ros_env, tmp_path_factory):
    env, domain = module_ros_env
    g = Graph(tmp_path_factory.mktemp('line'), env, domain)
    try:
        g.start({
            'strip_sim': ('strip_sim', {'mode': 'lockstep', 'lockstep.startup_timeout_s': 60.0,
                                        'status_period_s': 0.2, 'publish.truth_every': 5}),
            'strip_ppf_controller': ('strip_ppf_controller', {
                'use_sim_time': True, 'channels': [1, 2, 3, 4, 5], 'input_timeout_s': 2.0,
                'k_ppf': 0.0,
                'k_int': 0.0}),
        })
        g.probe.wait_sim(0.5, timeout_s=90.0)
        g.probe.spin_until(lambda: g.probe.status and 'k_crit_ideal_n_per_m' in g.probe.status,
                           10.0, 'plant status')
        yield g
    finally:
        codes = g.stop()
    assert codes.get('strip_sim') == 0, f'unclean exit of the plant: {codes}'


def _kc(line) -> float:
    return float(line.probe.status['k_crit_ideal_n_per_m'])


def _control(line, k_ppf: float, k_int: float) -> None:
    res = line.probe.set_params('/strip_ppf_controller', k_ppf=float(k_ppf),
                                k_int=float(k_int))
    assert all(r.successful for r in res), [r.reason for r in res]


def _plant(line, **params) -> None:
    res = line.probe.set_params('/strip_sim', **params)
    assert all(r.successful for r in res), [r.reason for r in res]


def _restart(line) -> None:
    assert line.probe.call_reset().success
    line.probe.spin(0.1)


def predicted_ratio(k_ppf: float, f_hz: float = 5.0):
    """|closed-loop / open-loop| eccentricity response at f_hz per sensor, and the
    open-loop amplitude [m/N], from the full FE model with the plant's damping and entry
    points and the controller's discrete PPF filter (5 Hz, 0.7, 1 ms), its force acting
    computation_delay_samples later (the plant's default 1: z^-1)."""
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla
    from strip_model.control import discrete_response, ppf_discrete
    from strip_model.disturbance import point_load_vector
    from strip_model.fem import build_fe_model
    from strip_model.params import StripParameters
    from strip_model.simulation import PlantConfig
    cfg = PlantConfig()
    model = build_fe_model(StripParameters())
    w = 2 * np.pi * f_hz
    dyn = model.stiffness(T600) * (1 + 1j * w * cfg.rayleigh_beta) - w * w * model.mass
    rhs = np.column_stack([model.inputs, point_load_vector(model, cfg.eccentricity_x_m,
                                                           cfg.eccentricity_y_m)])
    x = spla.splu(sp.csc_matrix(dyn)).solve(rhs.astype(complex))
    g = model.outputs @ x
    num, den = ppf_discrete(2 * np.pi * 5.0, 0.7, 1e-3)
    from strip_model.plant_schema import PLANT_SCHEMA
    delay = PLANT_SCHEMA['computation_delay_samples'].default
    h = discrete_response(num, den, [f_hz], 1e-3)[0] * np.exp(-1j * w * 1e-3 * delay)
    closed = np.linalg.solve(np.eye(5) - g[:, :5] * k_ppf * h, g[:, 5])
    return np.abs(closed) / np.abs(g[:, 5]), np.abs(g[:, 5])


def test_ppf_at_0_8_kcrit_damps_the_5_hz_vibration_as_the_model_predicts(line):
    kc = _kc(line)
    _plant(line, **{'eccentricity.enabled': True, 'crossbow.enabled': False})
    _control(line, 0.0, 0.0)
    _restart(line)
    line.probe.run_for(3.0)
    t, z = line.probe.run_for(2.0)
    off = sine_amplitude(t, z, 5.0)
    _control(line, 0.8 * kc, 0.0)
    line.probe.run_for(3.0)
    t, z = line.probe.clean_window(2.0)
    on = sine_amplitude(t, z, 5.0)
    ratio, open_loop = predicted_ratio(0.8 * kc)
    np.testing.assert_allclose(off, open_loop, rtol=0.05)  # the plant is the model
    measured = on / off
    print(f'5 Hz amplitude ratio on/off at 0.8 K_crit = {0.8 * kc:.0f} N/m: measured '
          f'{np.round(measured, 3)}, model {np.round(ratio, 3)}')
    assert np.all(np.abs(measured - ratio) <= RATIO_TOLERANCE), (measured, ratio)
    line.assert_alive()


def test_loop_is_bounded_at_0_95_and_grows_at_1_05_kcrit(line):
    kc = _kc(line)
    _plant(line, **{'eccentricity.enabled': True, 'crossbow.enabled': False})
    _control(line, 0.0, 0.0)
    _restart(line)
    line.probe.run_for(1.0)
    _control(line, 0.95 * kc, 0.0)
    t, z = line.probe.run_for(4.0)
    t_late, z_late = line.probe.clean_window(2.0)
    early, late = np.abs(z[(t - t[0]) < 2.0]).max(), np.abs(z_late).max()
    # bounded: no growth beyond the 5 Hz response the model predicts at this gain
    on = sine_amplitude(t_late, z_late, 5.0)
    ratio, open_loop = predicted_ratio(0.95 * kc)
    print(f'0.95 K_crit: peak {early * 1e6:.1f} um in 0-2 s, {late * 1e6:.1f} um in 4-6 s; '
          f'5 Hz ratio to open loop {np.round(on / open_loop, 3)}, model {np.round(ratio, 3)}')
    assert late <= 1.1 * early, (early, late)
    np.testing.assert_allclose(on / open_loop, ratio, rtol=0, atol=RATIO_TOLERANCE)
    assert line.probe.status['contact'] == 'none'
    _control(line, 1.05 * kc, 0.0)
    # the unstable mode is a slow divergence (real root, about 0.5 1/s at 1.05 K_crit): 7 s
    # grew a 0.7 um start x42 in a CI run, short of twice the 17 um vibration; 10 s: x200
    t, z = line.probe.run_for(10.0)
    drift = _window_means(t, z)
    print(f'1.05 K_crit: window-mean drift {drift[0] * 1e6:.2f} -> {drift[-1] * 1e6:.1f} um '
          'in 10 s')
    assert drift[-1] > 20.0 * max(drift[0], 1e-7), drift
    assert drift[-1] > 2.0 * np.abs(z[:200]).max(), drift  # beyond the vibration level
    _control(line, 0.0, 0.0)
    _restart(line)
    line.assert_alive()


def _window_means(t, z, window: int = 40) -> np.ndarray:
    """max over sensors of |mean displacement| in consecutive windows (samples)."""
    n = len(t) // window
    return np.abs(z[:n * window].reshape(n, window, z.shape[1]).mean(axis=1)).max(axis=1)


def test_flatness_loop_removes_the_crossbow(line):
    kc = _kc(line)
    _plant(line, **{'eccentricity.enabled': False, 'crossbow.enabled': True,
                    'crossbow.depth_m': 1e-3})
    _control(line, 0.0, 0.0)
    _restart(line)
    line.probe.run_for(3.0)
    t, z = line.probe.run_for(0.5)
    bow = np.abs(z.mean(axis=0)).max()
    assert bow > 3e-4  # about 0.58 mm at the outer sensors for a 1 mm bow
    _control(line, 0.8 * kc, K_INT_FLATNESS)
    t, z = line.probe.run_for(CROSSBOW_TIME_S + 1.0)
    t = t - t[0]
    window = 40  # 0.2 s of truth at 200 Hz
    means = _window_means(t, z, window)
    ends = t[window - 1:len(means) * window:window]
    ok = means < 0.05 * bow
    assert ok[-1], f'residual bow {means[-1]:.2e} m of {bow:.2e} m'
    first_ok_for_good = ends[len(ok) - np.argmax(~ok[::-1])] if not ok.all() else ends[0]
    print(f'crossbow {bow * 1e3:.3f} mm: under 5 % from {first_ok_for_good:.1f} s on, '
          f'residual {means[-1] / bow * 100:.2f} %')
    assert first_ok_for_good <= CROSSBOW_TIME_S, first_ok_for_good
    _plant(line, **{'crossbow.enabled': False, 'eccentricity.enabled': True})
    _control(line, 0.0, 0.0)
    line.assert_alive()


def test_garbage_inputs_are_rejected(line):
    from std_msgs.msg import Float64
    probe = line.probe
    _control(line, 0.5 * _kc(line), 0.0)
    probe.record_commands()
    probe.run_for(0.3)
    # a lost laser reading (NaN gap on channel 2): the controller rejects it, force 0
    _plant(line, **{'sensor.fault_channel': 2})
    probe.spin_until(lambda: int(probe.diag.get('strip_ppf_controller: channel 2', {})
                                 .get('bad_samples', 0)) > 0, 10.0,
                     'the controller to count the bad samples')
    probe.commands.clear()
    probe.run_for(0.2)
    ch2 = [e[n.index('actuator_2')] for _, n, e in probe.commands if 'actuator_2' in n]
    assert ch2 and all(f == 0.0 for f in ch2)
    _plant(line, **{'sensor.fault_channel': 0})
    # negative and NaN tension: the plant keeps its tension and counts them
    for i, value in enumerate((-100.0, float('nan'))):
        probe.tension_pub.publish(Float64(data=value))
        probe.spin_until(lambda: probe.status and int(probe.status['rejected_tensions']) > i,
                         10.0, f'the plant to reject the tension {value}')
    assert float(probe.status['tension_n']) == pytest.approx(T600, abs=0.1)
    # out-of-range and structural parameters are refused with a reason
    for node, params in (('/strip_sim', {'eccentricity.amplitude_n': -1.0}),
                         ('/strip_sim', {'sensor.offset_m': [0.0, 0.0]}),
                         ('/strip_sim', {'mode': 'realtime'}),
                         ('/strip_ppf_controller', {'k_ppf': -5.0})):
        res = probe.set_params(node, **{k.replace('.', '__'): v for k, v in params.items()})
        assert not res[0].successful and res[0].reason, (node, params)
    probe.run_for(0.5)
    forces = [f for _, _, efforts in probe.commands for f in efforts]
    assert forces and all(math.isfinite(f) for f in forces)
    probe.record_commands(False)
    _control(line, 0.0, 0.0)
    line.assert_alive()


def test_roll_tone_follows_the_line_speed_and_is_rejected_20_db_below_control_off(line):
    """/strip/line_speed moves the plant's roll tone (f = v / (pi D)) and every channel's
    tone rejector; PPF at 0.8 K_crit with the tone rejection takes the tone at the
    sensors at least 20 dB below control off (issue 15; lockstep, real DDS)."""
    from std_msgs.msg import Float64

    from strip_ros_common import qos, topics
    probe = line.probe
    kc = _kc(line)
    # the plant starts elsewhere (3 Hz): only following the speed brings it to 5 Hz
    _plant(line, **{'eccentricity.enabled': True, 'crossbow.enabled': False,
                    'eccentricity.frequency_hz': 3.0})
    _control(line, 0.0, 0.0)
    speed = probe.node.create_publisher(Float64, topics.LINE_SPEED, qos.latched())
    speed.publish(Float64(data=2.0))  # 2 m/s on the 0.127 m roll: 5 Hz

    def tone_hz():
        return [float(d.get('tone_frequency_hz', 'nan')) for n, d in probe.diag.items()
                if n.startswith('strip_ppf_controller: channel')]
    probe.spin_until(lambda: len(tone_hz()) == 5 and np.allclose(tone_hz(), 5.0), 30.0,
                     'every channel to follow the line speed')
    _restart(line)
    probe.run_for(3.0)
    t, z = probe.run_for(2.0)
    off = sine_amplitude(t, z, 5.0)
    _, open_loop = predicted_ratio(0.0)
    np.testing.assert_allclose(off, open_loop, rtol=0.1)  # the plant's tone is at 5 Hz
    res = probe.set_params('/strip_ppf_controller', k_ppf=0.8 * kc,
                           **{'tone__enabled': True})
    assert all(r.successful for r in res), [r.reason for r in res]
    probe.run_for(10.0)
    t, z = probe.clean_window(2.0)
    on = sine_amplitude(t, z, 5.0)
    db = 20 * np.log10(on / off)
    print(f'5 Hz roll tone, PPF 0.8 K_crit + tone rejection: {np.round(db, 1)} dB against '
          f'control off ({np.round(off * 1e6, 1)} um)')
    assert np.all(db <= -20.0), db
    res = probe.set_params('/strip_ppf_controller', k_ppf=0.0, **{'tone__enabled': False})
    assert all(r.successful for r in res)
    line.assert_alive()
