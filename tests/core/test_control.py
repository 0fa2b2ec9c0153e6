"""Per-channel PPF + flatness controller (strip_model.control.ChannelController)."""

import numpy as np
import pytest
from strip_model.control import (
    ChannelController,
    ChannelSettings,
    discrete_response,
    displacement_from_gap,
    ppf_continuous_response,
    ppf_discrete,
)

DT = 1e-3


def run(ctrl, signal, dt=DT):
    return np.array([ctrl.step(w, dt) for w in signal])


def test_displacement_sign_convention():
    assert displacement_from_gap(0.012, 0.015) == pytest.approx(0.003)  # towards +z magnet
    np.testing.assert_allclose(displacement_from_gap([0.015, 0.018], 0.015), [0.0, -0.003])


@pytest.mark.parametrize('form', ['dc_matched', 'zoh'])
def test_dc_gain_equals_continuous(form):
    """At rest the force is K_PPF w: the discrete filter's DC gain is 1 (eq. 23)."""
    ctrl = ChannelController(ChannelSettings(k_ppf=2500.0, k_int=0.0, ppf_form=form))
    force = run(ctrl, np.full(4000, 0.002))
    assert force[-1] == pytest.approx(2500.0 * 0.002, rel=1e-9)
    num, den = ppf_discrete(ctrl.settings.omega_f, 0.7, DT, form)
    assert abs(discrete_response(num, den, [0.0], DT)[0]) == pytest.approx(
        abs(ppf_continuous_response(ctrl.settings.omega_f, 0.7, [0.0])[0]), rel=1e-12)


def test_sine_response_matches_the_transfer_function():
    """Steady sine response of the time-domain filter = H(e^{jwT}); near the continuous."""
    f = 7.0
    ctrl = ChannelController(ChannelSettings(k_ppf=1.0, k_int=0.0, force_limit_n=1000.0))
    t = np.arange(6000) * DT
    out = run(ctrl, 1e-3 * np.sin(2 * np.pi * f * t))
    tail = slice(3000, None)
    basis = np.column_stack([np.sin(2 * np.pi * f * t[tail]), np.cos(2 * np.pi * f * t[tail])])
    a, b = np.linalg.lstsq(basis, out[tail], rcond=None)[0]
    measured = (a + 1j * b) / 1e-3
    num, den = ppf_discrete(ctrl.settings.omega_f, 0.7, DT)
    expected = discrete_response(num, den, [f], DT)[0]
    assert abs(measured - expected) < 1e-6
    cont = ppf_continuous_response(ctrl.settings.omega_f, 0.7, [f])[0]
    assert abs(measured) == pytest.approx(abs(cont), rel=0.02)
    assert abs(np.angle(measured / cont)) < 0.01  # rad


def test_missed_samples_keep_dc_gain():
    ctrl = ChannelController(ChannelSettings(k_ppf=1000.0, k_int=0.0))
    run(ctrl, np.full(2000, 0.001), dt=DT)
    out = run(ctrl, np.full(1500, 0.001), dt=2 * DT)
    assert out[-1] == pytest.approx(1.0, rel=1e-9)


def test_integrator_rate_and_sign():
    """u_int = -K_int * integral of (w - w_ref) dt (eq. 51, negative feedback)."""
    ctrl = ChannelController(ChannelSettings(k_ppf=0.0, k_int=10.0, w_ref_m=0.001))
    out = run(ctrl, np.full(1000, 0.003))  # error 2 mm for 1 s
    assert out[-1] == pytest.approx(-10.0 * 0.002 * 1.0, rel=1e-9)
    ctrl = ChannelController(ChannelSettings(k_ppf=0.0, k_int=10.0,
                                             integral_form='trapezoid'))
    out = run(ctrl, np.full(1001, 0.002))
    assert out[-1] == pytest.approx(-10.0 * 0.002 * 1.0005, rel=1e-9)


def test_saturation_and_conditional_integration():
    ctrl = ChannelController(ChannelSettings(k_ppf=0.0, k_int=5000.0, force_limit_n=180.0))
    out = run(ctrl, np.full(3000, 0.02))  # would integrate to -300 N
    assert np.all(np.abs(out) <= 180.0)
    assert out[-1] == pytest.approx(-180.0, abs=1e-6)
    held = ctrl.integrator_n
    assert held >= -180.0
    run(ctrl, np.full(1000, 0.02))
    assert ctrl.integrator_n == held  # no wind-up while saturated
    # error reverses: the output leaves saturation at once (nothing stored to unwind)
    out = run(ctrl, np.full(10, -0.02))
    assert out[-1] > -180.0


def test_ppf_saturates_without_winding_the_integrator():
    ctrl = ChannelController(ChannelSettings(k_ppf=20000.0, k_int=100.0))
    out = run(ctrl, np.full(3000, -0.01))  # PPF wants -200 N, integrator pushes +
    assert np.all(np.abs(out) <= 180.0)
    assert 0.0 < ctrl.integrator_n <= 180.0


def _vibrating(n, amp=1e-3, f=5.0, bias=0.0005):
    return bias + amp * np.sin(2 * np.pi * f * np.arange(n) * DT)


def test_k_ppf_change_is_bumpless_and_effective_at_once():
    ctrl = ChannelController(ChannelSettings(k_ppf=2000.0, k_int=0.0))
    signal = _vibrating(3000, bias=0.002)
    before = run(ctrl, signal[:2000])
    p = ctrl.filter_output_m
    ctrl.configure(k_ppf=500.0)
    after = run(ctrl, signal[2000:])
    plain_jump = abs(1500.0 * p)
    assert plain_jump > 1.0  # a switch without transfer would step by this much [N]
    step = abs(after[0] - before[-1])
    normal = np.max(np.abs(np.diff(before[-200:])))
    # per sample: the signal's own change plus the transfer offset's decay (dt / tau)
    assert step <= normal + plain_jump * DT / 0.02 + 1e-9
    assert step < 0.1 * plain_jump
    # after a few transfer time constants the new gain acts alone
    reference = ChannelController(ChannelSettings(k_ppf=500.0, k_int=0.0))
    ref = run(reference, signal)
    np.testing.assert_allclose(after[-500:], ref[-500:], atol=1e-6)


def test_filter_change_at_rest_does_not_move_the_output():
    ctrl = ChannelController(ChannelSettings(k_ppf=2000.0, k_int=0.0))
    out0 = run(ctrl, np.full(3000, 0.002))
    ctrl.configure(filter_frequency_hz=20.0, filter_damping=0.3)
    out1 = run(ctrl, np.full(100, 0.002))
    np.testing.assert_allclose(out1, out0[-1], rtol=1e-12)


def test_filter_change_while_vibrating_is_small():
    ctrl = ChannelController(ChannelSettings(k_ppf=2000.0, k_int=0.0))
    signal = _vibrating(2200)
    before = run(ctrl, signal[:2000])
    ctrl.configure(filter_frequency_hz=10.0)
    after = run(ctrl, signal[2000:])
    normal = np.max(np.abs(np.diff(before[-200:])))
    assert abs(after[0] - before[-1]) <= 2.0 * normal


def test_k_int_and_reference_changes_do_not_step():
    ctrl = ChannelController(ChannelSettings(k_ppf=0.0, k_int=10.0))
    out0 = run(ctrl, np.full(1000, 0.002))
    ctrl.configure(k_int=50.0, w_ref_m=0.001)
    out1 = run(ctrl, np.full(2, 0.002))
    assert abs(out1[0] - out0[-1]) <= 50.0 * DT * 0.001 * 1.0001


def test_bad_settings_rejected_and_nothing_changes():
    ctrl = ChannelController()
    for bad in ({'k_ppf': -1.0}, {'k_ppf': float('nan')}, {'filter_damping': 1.0},
                {'filter_frequency_hz': 0.0}, {'k_int': float('inf')},
                {'ppf_form': 'paper_eq65'}, {'integral_form': 'paper_eq66'},
                {'force_limit_n': -5.0}):
        with pytest.raises(ValueError):
            ctrl.configure(**bad)
    assert ctrl.settings == ChannelSettings()


def test_bad_measurement_never_reaches_the_output():
    ctrl = ChannelController()
    run(ctrl, _vibrating(500))
    state = (ctrl.force_n, ctrl.integrator_n, ctrl.filter_output_m)
    for bad in (float('nan'), float('inf'), -float('inf'), 5.0):
        with pytest.raises(ValueError, match='displacement'):
            ctrl.step(bad, DT)
    for bad_dt in (0.0, -DT, float('nan')):
        with pytest.raises(ValueError, match='interval'):
            ctrl.step(0.001, bad_dt)
    assert (ctrl.force_n, ctrl.integrator_n, ctrl.filter_output_m) == state


def test_output_is_always_finite_and_limited():
    rng = np.random.default_rng(3)
    ctrl = ChannelController(ChannelSettings(k_ppf=50000.0, k_int=1e4, force_limit_n=180.0))
    out = run(ctrl, rng.uniform(-0.9, 0.9, 5000))
    assert np.all(np.isfinite(out)) and np.all(np.abs(out) <= 180.0)


def test_long_interval_restarts_the_filter_and_keeps_the_integrator():
    ctrl = ChannelController(ChannelSettings(k_int=1000.0))
    run(ctrl, np.full(1000, 0.002))
    held = ctrl.integrator_n
    assert held == pytest.approx(-1000.0 * 1.0 * 0.002, rel=0.01)  # 1 s at 2 mm
    assert ctrl.force_n > 1.0  # the PPF part, k_ppf p = 2000 x 0.002 = 4 N, dominates
    force = ctrl.step(0.002, 0.5)  # half a second without samples
    assert ctrl.restarts == 1
    # the filter starts again from zero states; the integrator keeps its force and
    # integrates over the restart interval only (the error in the gap was not seen)
    assert ctrl.integrator_n == pytest.approx(held - 1000.0 * 0.01 * 0.002, rel=1e-9)
    assert abs(ctrl.filter_output_m) < 0.1 * 0.002
    assert force == pytest.approx(ctrl.integrator_n + 2000.0 * ctrl.filter_output_m)
    ctrl.reset()
    assert ctrl.force_n == 0.0 and ctrl.integrator_n == 0.0 and ctrl.filter_output_m == 0.0


def test_closed_loop_on_reduced_strip_stable_below_k_crit_unstable_above():
    """End-to-end sign check: five channels on the ZOH strip at 600 kgf (eq. 50)."""
    from strip_model.fem import build_fe_model
    from strip_model.krylov import reduce
    from strip_model.params import kgf_to_n
    from strip_model.plant import DiscreteStripPlant
    from strip_model.stability import k_crit_equal

    tension = kgf_to_n(600)
    reduced = reduce(build_fe_model(), tension, q=6)
    k_crit = k_crit_equal(reduced.dc_gain(tension))
    peaks = {}
    for fraction in (0.8, 1.1):
        plant = DiscreteStripPlant(reduced, tension, DT)
        chans = [ChannelController(ChannelSettings(k_ppf=fraction * k_crit))
                 for _ in range(5)]
        y = plant.step(np.array([50.0, 0, 0, 0, 0]))
        start = np.abs(y).max()
        for _ in range(2500):
            y = plant.step(np.array([c.step(w, DT) for c, w in zip(chans, y)]))
        peaks[fraction] = np.abs(y).max() / start
    assert peaks[0.8] < 0.01
    assert peaks[1.1] > 5.0
