"""Part 6 (Fig. 14) and part 7 (eqs. 64-66)."""

import numpy as np
import pytest
from strip_model.control import discrete_response, integral_discrete, ppf_discrete
from strip_model.paper import discrete, vibration


@pytest.fixture(scope='module')
def vib(paper_report):
    return paper_report[1]['vibration']


def test_time_simulation_agrees_with_frequency_response(vib):
    assert len(vib['time_checks']) >= 3
    for check in vib['time_checks']:
        assert abs(check['rel_difference']) < 0.03
        # The simulation is the sampled loop: its own frequency response, to round-off.
        assert abs(check['rel_difference_to_sampled']) < 1e-6
        np.testing.assert_allclose(check['simulated_m'], check['frequency_response_m'],
                                   rtol=0.03)


def test_small_time_simulation_direct():
    res = vibration.run(filters_hz=(5.0,), n_ratio=3, checks=((5.0, 0.3),),
                        check_entry='actuator_1')
    (check,) = res['time_checks']
    assert check['entry'] == 'actuator_1'
    assert abs(check['rel_difference_to_sampled']) < 1e-6


def test_fig14_ordering(vib):
    curves = {c['filter_hz']: c for c in vib['curves']}
    for c in curves.values():
        assert c['stable_at_checked_points']
        assert c['all']['relative_to_open_loop'][0] == pytest.approx(1.0)
    five = np.array(curves[5.0]['all']['relative_to_open_loop'])
    assert np.all(np.diff(five) < 0)  # matched filter: steady reduction
    assert five[-1] < 0.75
    one = np.array(curves[1.0]['all']['relative_to_open_loop'])
    assert five[-1] < one[-1] < 1.0  # 1 Hz helps little
    twenty = np.array(curves[20.0]['all']['relative_to_open_loop'])
    assert twenty.max() > 1.5  # temporary increase, Fig. 14(d)
    # The entry changes the size, not the open-loop scale's sign or finiteness.
    assert all(v > 0 for v in vib['open_loop_max_m'].values())


def test_eq65_printed_gain_and_sampled_limits(paper_report):
    res = paper_report[1]['discrete']
    assert res['ppf'][0]['filter_hz'] == 5.0 and res['dt_s'] == 1e-3
    find = res['ppf'][0]['eq65_finding']
    assert find['printed_dc_gain'] == pytest.approx(978.17, rel=1e-3)
    forms = {f['form']: f for f in res['ppf'][0]['forms']}
    assert forms['dc_matched']['dc_gain'] == pytest.approx(1.0, rel=1e-12)
    assert forms['zoh']['dc_gain'] == pytest.approx(1.0, rel=1e-9)
    limits = {f['form']: f for f in res['sampled_loop']['forms']}
    assert abs(limits['dc_matched']['rel_to_continuous']) < 1e-4
    assert limits['paper_eq65']['k_crit_n_per_m'] == pytest.approx(
        res['sampled_loop']['continuous_k_crit_n_per_m'] / find['printed_dc_gain'], rel=0.01)
    integ = {f['form']: f for f in res['integral']['forms']}
    assert integ['paper_eq66']['poles_z'] == [[-1.0, 0.0]]
    assert integ['paper_eq66']['dc_gain'] == pytest.approx(-10.0 * 1e-3 / 2)
    assert integ['backward_euler']['dc_gain'] is None
    assert integ['backward_euler']['gain_at_1e-2_hz'] == pytest.approx(
        integ['backward_euler']['continuous_gain_at_1e-2_hz'], rel=1e-3)


def test_scipy_freqz_responses_equal_core():
    """paper/discrete's responses (scipy.signal.freqz) equal control.discrete_response."""
    freqs = np.array([0.5, 5.0, 120.0])
    wf, dt = 2 * np.pi * 10.0, 1e-3
    for form in ('dc_matched', 'zoh', 'paper_eq65'):
        tf = discrete.ppf_transfer(form, wf, dt)
        np.testing.assert_allclose(tf.response(freqs),
                                   discrete_response(*ppf_discrete(wf, 0.7, dt, form), freqs,
                                                     dt), rtol=1e-10)
    num, den = integral_discrete(10.0, dt, 'trapezoid')
    np.testing.assert_allclose(discrete.DiscreteTF(num, den, dt).response(freqs),
                               discrete_response(num, den, freqs, dt), rtol=1e-10)
    h = discrete.continuous_ppf_response(wf, np.array([0.0, 10.0]))
    np.testing.assert_allclose(h, [1.0, 1.0 / (2j * 0.7)], rtol=1e-12)  # DC 1, -j/(2 xi) at wf


def test_bad_inputs():
    with pytest.raises(ValueError, match='scan time'):
        discrete.run(dt=0.5)
    with pytest.raises(ValueError, match='entry'):
        vibration.run(check_entry='roller')
    with pytest.raises(ValueError, match='ratio_max'):
        vibration.run(ratio_max=1.2)
