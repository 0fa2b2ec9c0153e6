"""Krylov reduction (section 2.4, eqs. 14-18), Fig. 8 accuracy, and the discrete plant."""

import numpy as np
import pytest

from strip_model.fem import build_fe_model
from strip_model.krylov import full_frequency_response, full_moments, krylov_basis, reduce
from strip_model.params import StripParameters, kgf_to_n
from strip_model.plant import DiscreteStripPlant, zoh_discretize
from strip_model.stability import dc_gain

T600 = kgf_to_n(600)


@pytest.fixture(scope='module')
def model():
    return build_fe_model(StripParameters())


@pytest.fixture(scope='module')
def reduced(model):
    return reduce(model, T600, q=16)


def test_basis_orthonormal(model):
    lu = model.factorize(T600)
    v = krylov_basis(lu.solve, model.mass, model.inputs[:, 0], 16)
    assert v.shape == (model.n_dof, 16)
    np.testing.assert_allclose(v.T @ v, np.eye(16), atol=1e-10)


def test_first_q_moments_match(model, reduced):
    """Eq. (15): m_k = m_k,r for k < q, for all 25 transfer functions."""
    mr, mf = reduced.moments(T600, 16), full_moments(model, T600, 16)
    for k in range(16):
        np.testing.assert_allclose(mr[k], mf[k], rtol=1e-7, atol=1e-9 * np.abs(mf[k]).max())


def test_short_basis_matches_fewer_moments(model):
    """q = 2 matches m_0, m_1 but not the higher moments of the cross terms."""
    short = reduce(model, T600, q=2)
    mr, mf = short.moments(T600, 4), full_moments(model, T600, 4)
    np.testing.assert_allclose(mr[:2], mf[:2], rtol=1e-8, atol=1e-12)
    assert np.abs(mr[3] - mf[3]).max() > 1e-3 * np.abs(mf[3]).max()


def test_dc_gain_exact(model, reduced):
    np.testing.assert_allclose(reduced.dc_gain(T600), dc_gain(model, T600), rtol=1e-10)


def test_compliance_matches_full_model_to_50hz(model, reduced):
    """Fig. 8: |H - G| below 0.5 % of the peak compliance of each H_ij over 0-50 Hz."""
    freqs = np.linspace(0.25, 50, 100)
    h = full_frequency_response(model, freqs, T600, rayleigh_beta=1e-3)
    g = reduced.frequency_response(freqs, T600)
    rel = np.abs(h - g).max(axis=0) / np.abs(h).max(axis=0)
    assert rel.max() < 5e-3
    assert reduced.order == 2 * 16 * 5


def test_multi_tension_basis_tracks_fresh_reductions(model):
    """One basis for 400-2000 kgf: within 0.5 % of a fresh reduction at each tension."""
    shared = reduce(model, [kgf_to_n(t) for t in (400, 1000, 2000)], q=16)
    freqs = np.linspace(0.25, 50, 100)
    for t in (kgf_to_n(x) for x in (500, 800, 1300, 1800)):
        fresh = reduce(model, t, q=16)
        g_f = fresh.frequency_response(freqs, t)
        g_s = shared.frequency_response(freqs, t)
        assert (np.abs(g_s - g_f).max(axis=0) / np.abs(g_f).max(axis=0)).max() < 5e-3
        np.testing.assert_allclose(shared.dc_gain(t), dc_gain(model, t), rtol=1e-3)


def test_extra_input_reduced_too(model):
    load = model.load_vector(lambda x, y: np.ones_like(x))
    r = reduce(model, T600, q=8, extra_inputs={'pressure': load})
    assert r.input_names[-1] == 'pressure' and r.n_inputs == 6
    static = model.outputs @ model.factorize(T600).solve(load)
    np.testing.assert_allclose(r.dc_gain(T600)[:, 5], static, rtol=1e-10)


def test_modal_plant_equals_matrix_exponential(reduced):
    dt = 1e-3
    plant = DiscreteStripPlant(reduced, T600, dt)
    a, b, c = reduced.state_space(T600)
    ad, bd = zoh_discretize(a, b, dt)
    x = np.zeros(a.shape[0])
    rng = np.random.default_rng(1)
    for _ in range(500):
        u = rng.normal(size=5)
        x = ad @ x + bd @ u
        y = plant.step(u)
        np.testing.assert_allclose(y, c @ x, rtol=1e-8, atol=1e-12 * np.abs(c @ x).max())


def test_plant_steady_state_is_dc_gain(model, reduced):
    plant = DiscreteStripPlant(reduced, T600, 1e-3)
    for _ in range(15000):
        y = plant.step(np.array([0.0, 0.0, 1.0, 0.0, 0.0]))
    np.testing.assert_allclose(y, dc_gain(model, T600)[:, 2], rtol=1e-4)


def test_tension_change_keeps_state(model):
    shared = reduce(model, [kgf_to_n(t) for t in (400, 1000, 2000)], q=16)
    plant = DiscreteStripPlant(shared, T600, 1e-3, (T600, kgf_to_n(1300)))
    for _ in range(300):
        plant.step(np.full(5, 10.0))
    y, v = plant.output(), plant.velocity()
    plant.set_tension(kgf_to_n(1300))
    np.testing.assert_allclose(plant.output(), y, atol=1e-15)
    np.testing.assert_allclose(plant.velocity(), v, atol=1e-14)
    for _ in range(15000):
        y = plant.step(np.full(5, 10.0))
    np.testing.assert_allclose(y, dc_gain(model, kgf_to_n(1300)).sum(axis=1) * 10, rtol=1e-4)


def test_plant_rejects_non_finite_input(reduced):
    plant = DiscreteStripPlant(reduced, T600, 1e-3)
    with pytest.raises(ValueError):
        plant.step(np.array([np.nan, 0, 0, 0, 0]))
    with pytest.raises(ValueError):
        DiscreteStripPlant(reduced, T600, 0.0)
