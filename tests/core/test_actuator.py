"""Actuator models: ideal force source, biased electromagnet pair and its negative stiffness."""

import numpy as np
import pytest
from strip_model.actuator import (
    ElectromagnetPair,
    IdealForceSource,
    electromagnet_negative_stiffness,
    magnet_coefficient,
    make_actuator,
)
from strip_model.fem import build_fe_model
from strip_model.params import StripParameters, kgf_to_n

from strip_model import stability


def test_magnet_coefficient_reproduces_180_n_at_6_a():
    k_m = magnet_coefficient()
    assert k_m == pytest.approx(1.125e-3)
    assert k_m * 6.0 ** 2 / 0.015 ** 2 == pytest.approx(180.0)


def test_negative_stiffness_is_the_derivative_of_the_force():
    pair = ElectromagnetPair()
    k_neg = electromagnet_negative_stiffness()
    assert k_neg == pytest.approx(4 * 1.125e-3 * 0.65 ** 2 / 0.015 ** 3)  # 563.3 N/m
    assert pair.negative_stiffness_n_per_m == pytest.approx(k_neg)
    dz = 1e-7
    for f in (0.0, 20.0, -50.0):
        cmd = np.array([f])
        slope = (pair.force(cmd, np.array([dz])) - pair.force(cmd, np.array([-dz])))[0] / (2 * dz)
        assert slope == pytest.approx(electromagnet_negative_stiffness(static_force_n=f),
                                      rel=1e-5)


def test_electromagnet_gives_the_commanded_force_at_the_nominal_gap():
    pair = ElectromagnetPair()
    cmd = np.array([-170.0, -10.0, 0.0, 3.0, 150.0])
    np.testing.assert_allclose(pair.force(cmd, np.zeros(5)), cmd, atol=1e-9)
    i_top, i_bot = pair.currents(np.array([0.0]))
    assert i_top[0] == pytest.approx(0.65) and i_bot[0] == pytest.approx(0.65)
    # current limit: 6 A on one side, the bias on the other
    big = pair.force(np.array([180.0]), np.zeros(1))[0]
    assert big == pytest.approx(5.0 * (36.0 - 0.65 ** 2))


def test_ideal_source_saturates():
    src = IdealForceSource()
    np.testing.assert_allclose(src.force(np.array([-500.0, 10.0, 300.0]), np.zeros(3)),
                               [-180.0, 10.0, 180.0])
    assert src.negative_stiffness_n_per_m == 0.0


def test_k_crit_true_is_k_crit_minus_k_neg():
    model = build_fe_model(StripParameters())
    t = kgf_to_n(600)
    k_neg = electromagnet_negative_stiffness()
    k_ideal = stability.k_crit(model, t)
    k_true = stability.k_crit(model, t, extra_stiffness_n_per_m=-k_neg)
    assert k_true == pytest.approx(k_ideal - k_neg, rel=1e-9)
    assert 0.2 < k_neg / k_ideal < 0.25  # the magnets take a fifth of the margin


@pytest.mark.parametrize('kwargs', [dict(bias_current_a=-1.0), dict(bias_current_a=7.0),
                                    dict(nominal_gap_m=0.0), dict(static_force_n=float('nan'))])
def test_bad_magnet_parameters_are_rejected(kwargs):
    with pytest.raises(ValueError):
        electromagnet_negative_stiffness(**kwargs)


def test_make_actuator_names():
    assert isinstance(make_actuator('ideal'), IdealForceSource)
    assert isinstance(make_actuator('electromagnet'), ElectromagnetPair)
    with pytest.raises(ValueError, match='actuator model'):
        make_actuator('hydraulic')
