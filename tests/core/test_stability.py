"""DC gain matrix (eq. 48, 62) and the PPF stability limit (eqs. 49-50, Table 3)."""

import math

import numpy as np
import pytest

from strip_model.fem import build_fe_model
from strip_model.params import StripParameters, kgf_to_n
from strip_model.stability import (dc_gain, det_margin, det_polynomial, is_stable, k_crit,
                                   k_crit_equal, loop_gain)


@pytest.fixture(scope='module')
def model():
    return build_fe_model(StripParameters())


def test_eq62_every_entry_within_the_readme_s_0_87_percent(model, paper):
    g62 = np.asarray(paper['eq62_dc_gain_600_kgf_m_per_n'])
    g = dc_gain(model, kgf_to_n(600))
    err = np.abs(g - g62) / g62
    assert round(100 * err.max(), 2) <= 0.87  # README: "every entry within 0.87 %"
    assert round(100 * err[~np.eye(5, dtype=bool)].max(), 2) <= 0.24  # off-diagonal
    np.testing.assert_allclose(g, g.T, rtol=1e-12)
    assert np.all(np.linalg.eigvalsh(g) > 0)
    np.testing.assert_allclose(g, g[::-1, ::-1], rtol=1e-6)  # symmetric layout


def test_paper_g_gives_paper_kcrit(paper):
    g62 = np.asarray(paper['eq62_dc_gain_600_kgf_m_per_n'])
    calc = paper['table3_kppf_at_instability']['calculation_5_to_20_hz']['600_kgf']
    assert k_crit_equal(g62) == pytest.approx(calc, rel=1e-3)


@pytest.mark.parametrize('tension_kgf', (600, 800, 1300))
def test_table3_calculated_within_one_percent(model, paper, tension_kgf):
    calc = paper['table3_kppf_at_instability']['calculation_5_to_20_hz'][f'{tension_kgf}_kgf']
    assert k_crit(model, kgf_to_n(tension_kgf)) == pytest.approx(calc, rel=0.01)


def test_mesh_refinement_converges_toward_table3(paper):
    calc = paper['table3_kppf_at_instability']['calculation_5_to_20_hz']['600_kgf']
    errors = []
    for nx, ny in ((10, 15), (20, 30), (40, 60)):
        kc = k_crit(build_fe_model(StripParameters(mesh_nx=nx, mesh_ny=ny)), kgf_to_n(600))
        errors.append(abs(kc - calc) / calc)
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < 0.002


def test_kcrit_grows_with_tension(model):
    values = [k_crit(model, kgf_to_n(t)) for t in (400, 600, 1000, 1500, 2000)]
    assert np.all(np.diff(values) > 0)


def test_det_polynomial_and_det_margin_agree(model):
    g = dc_gain(model, kgf_to_n(600))
    alpha = det_polynomial(g)
    kc = k_crit_equal(g)
    for k in (0.0, 500.0, 0.5 * kc, kc, 1.3 * kc):
        poly = 1 - sum(a * k ** (i + 1) for i, a in enumerate(alpha))
        assert poly == pytest.approx(det_margin(g, k), abs=1e-9)
    assert det_margin(g, kc) == pytest.approx(0.0, abs=1e-9)
    assert det_margin(g, 0.99 * kc) > 0 > det_margin(g, 1.01 * kc)


def test_unequal_gains(model):
    g = dc_gain(model, kgf_to_n(600))
    kc = k_crit_equal(g)
    assert loop_gain(g, kc) == pytest.approx(1.0, rel=1e-9)
    assert is_stable(g, 0.99 * kc) and not is_stable(g, 1.01 * kc)
    # Edge channels see the largest compliance: one edge alone may go above K_crit.
    gains = np.array([1.0, 0, 0, 0, 0]) * 1.2 * kc
    assert is_stable(g, gains) == (1.2 * kc * g[0, 0] < 1)
    with pytest.raises(ValueError):
        loop_gain(g, [-1, 0, 0, 0, 0])


def test_negative_stiffness_lowers_kcrit_by_itself(model):
    t = kgf_to_n(600)
    kc = k_crit(model, t)
    assert k_crit(model, t, extra_stiffness_n_per_m=-563.0) == pytest.approx(kc - 563.0,
                                                                             rel=1e-9)


@pytest.mark.parametrize('tension', (float('nan'), -5.0, 0.0, 1e9))
def test_bad_tension_rejected(model, tension):
    with pytest.raises(ValueError, match='tension'):
        dc_gain(model, tension)


def test_negative_stiffness_limit_and_no_stable_gain():
    from strip_model.fem import build_fe_model
    from strip_model.params import StripParameters
    from strip_model.stability import NoStableGain, k_crit_with_negative_stiffness
    model = build_fe_model(StripParameters())
    t = 600 * 9.80665
    ideal = k_crit(model, t)
    # the Woodbury identity: the limit with the magnets is K_crit - k exactly, checked
    # against the eigenvalues of the modified compliance
    g = dc_gain(model, t, extra_stiffness_n_per_m=-500.0)
    assert k_crit(model, t, -500.0) == pytest.approx(1 / np.linalg.eigvalsh(g).max(),
                                                      rel=1e-9)
    assert k_crit(model, t, -500.0) == pytest.approx(ideal - 500.0, rel=1e-9)
    for k in (ideal, ideal + 1.0, 5000.0):
        with pytest.raises(NoStableGain, match='statically unstable'):
            k_crit(model, t, -k)
        # the modified compliance then has a negative eigenvalue: the strip buckles
        if k > ideal:
            assert np.linalg.eigvalsh(dc_gain(model, t, extra_stiffness_n_per_m=-k)).min() < 0
    with pytest.raises(ValueError):
        k_crit_with_negative_stiffness(ideal, -1.0)


def test_per_actuator_negative_stiffness_limit_and_static_instability():
    """k_crit_true with a different k at each actuator (a plant mismatch): the limit is
    that of the FE strip with those springs at the actuators, and at a stiffness that
    buckles the strip there is no stable gain (k_crit_equal would skip the negative
    eigenvalue of the modified g and report another mode's limit)."""
    from strip_model.fem import build_fe_model
    from strip_model.params import StripParameters
    from strip_model.stability import NoStableGain, k_crit_equal, k_crit_true
    model = build_fe_model(StripParameters())
    t = 600 * 9.80665
    g = dc_gain(model, t)
    k = np.array([0.0, 300.0, 0.0, 900.0, 0.0])
    # independent: the FE stiffness with -k_j at each actuator's DOF, its DC gain
    import scipy.sparse as sp
    from scipy.sparse.linalg import splu
    b = np.asarray(model.inputs)
    stiff = (model.stiffness(t) - sp.csc_matrix(b @ np.diag(k) @ b.T)).tocsc()
    g_fe = b.T @ splu(stiff).solve(b)
    expected = 1.0 / np.linalg.eigvalsh(0.5 * (g_fe + g_fe.T)).max()
    assert k_crit_true(g, k) == pytest.approx(expected, rel=1e-8)
    assert k_crit_true(g, 400.0) == pytest.approx(k_crit_equal(g) - 400.0, rel=1e-9)
    assert k_crit_true(g, np.zeros(5)) == pytest.approx(k_crit_equal(g), rel=1e-12)
    # one actuator's spring alone can buckle the strip: larger than its own 1 / g_jj
    buckle = np.array([0.0, 0.0, 1.01 / g[2, 2], 0.0, 0.0])
    with pytest.raises(NoStableGain, match='statically unstable'):
        k_crit_true(g, buckle)
    from strip_model.stability import with_negative_stiffness
    modified = with_negative_stiffness(g, buckle)
    assert np.linalg.eigvalsh(modified).min() < 0  # the eigenvalue k_crit_equal skipped
    k_crit_equal(modified)  # ... and it returns a (meaningless) positive limit
    # a negative entry is an extra positive stiffness: the limit rises
    assert k_crit_true(g, [0.0, -300.0, 0.0, 0.0, 0.0]) > k_crit_equal(g)
    with pytest.raises(ValueError, match='finite'):
        k_crit_true(g, [0.0, math.nan, 0.0, 0.0, 0.0])
