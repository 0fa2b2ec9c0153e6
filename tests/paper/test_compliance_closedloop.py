"""Parts 2, 4 and 5: compliance full vs reduced, root locus crossing, threshold vs K_int."""

import numpy as np
import pytest
from strip_model.paper import closedloop, compliance, context
from strip_model.params import StripParameters

from strip_model import krylov

PARAMS = StripParameters()
# Tolerance for the values the paper quotes from its figures (Figs. 11, 13): 1 % on
# gains (as Table 3), 10 % on the Fig. 11 slope, whose printed value (-0.006944) and
# end points (2491.5 -> 2491.0 over K_int 0..77, i.e. -0.006494) disagree by 7 %.
FIG_GAIN_RTOL = 0.01
FIG11_SLOPE_RTOL = 0.10


def test_full_response_equals_sparse_solve():
    t = context.tension_n(600.0)
    freqs = [0.0, 7.3, 23.0, 48.0]
    ours = compliance.full_response(PARAMS, freqs, t)
    ref = krylov.full_frequency_response(context.model(PARAMS), freqs, t)
    np.testing.assert_allclose(ours, ref, rtol=1e-7, atol=1e-9 * np.abs(ref).max())


def test_reduced_column_equals_transfer():
    t = context.tension_n(600.0)
    red = context.reduced(PARAMS, t)
    freqs = [0.0, 9.8, 41.0]
    col = compliance.reduced_column(red, freqs, t, 2)
    ref = np.array([red.transfer(2j * np.pi * f, t)[:, 2] for f in freqs])
    np.testing.assert_allclose(col, ref, rtol=1e-12)


def test_reduced_matches_full_in_the_control_band(paper_report):
    res = paper_report[1]['compliance']
    # Section 2.5: q = 16 per input, order 2q = 32 per transfer function.
    red = context.reduced(PARAMS, context.tension_n(600.0))
    assert red.block_sizes == (16,) * 5 and res['reduced_order'] == 5 * 32
    assert res['max_deviation_below_30_hz_db'] < 0.5
    assert res['within_1_db_up_to_hz'] > 30.0
    np.testing.assert_allclose(res['dc_gain_reduced_m_per_n'], res['dc_gain_full_m_per_n'],
                               rtol=1e-9)
    # More Krylov vectors per input: closer over the whole band.
    by_q = {c['q']: c['max_deviation_db'] for c in res['q_sensitivity']}
    assert by_q[32] < by_q[16]


def test_modal_plant_is_a_similarity_transform():
    t = context.tension_n(800.0)
    red = context.reduced(PARAMS, t)
    a, b, c = context.plant_matrices(red, t)
    for s in (0.0, 2j * np.pi * 5.0, 2j * np.pi * 31.0):
        g = c @ np.linalg.solve(s * np.eye(a.shape[0]) - a, b)
        np.testing.assert_allclose(g, red.transfer(s, t), rtol=1e-8,
                                   atol=1e-12 * np.abs(g).max())


@pytest.fixture(scope='module')
def locus(paper_report):
    return paper_report[1]['root-locus']


def test_root_locus_crossing_matches_paper(locus):
    assert locus['k_cross_n_per_m'] == pytest.approx(2491.5, rel=FIG_GAIN_RTOL)
    # The crossing is the DC limit, moved only slightly by the slow integrator.
    assert locus['k_cross_n_per_m'] == pytest.approx(locus['k_crit_dc_n_per_m'], rel=1e-4)
    assert locus['filter_check_spread_rel'] < 1e-3
    re, im = locus['crossing_root']
    assert abs(re) < 1e-5 and 0 < im < 2.0
    # Flipped signs: negative feedback through the filter destabilizes the first mode
    # early; positive integral feedback grows at +K_int lambda_max(g).
    signs = locus['sign_check']
    assert 0 < signs['negative_ppf']['k_cross_n_per_m'] < 0.2 * locus['k_crit_dc_n_per_m']
    assert signs['negative_ppf']['crossing_hz'] == pytest.approx(7.3, abs=1.0)
    assert signs['positive_integral_growth_per_s'] == pytest.approx(
        10.0 / locus['k_crit_dc_n_per_m'], rel=1e-3)


def test_root_locus_starts_at_open_loop_poles(locus):
    first = np.array(locus['locus'][0])
    wf = 2 * np.pi * 10.0
    pole = -0.7 * wf + 1j * wf * np.sqrt(1 - 0.49)
    z = first[:, 0] + 1j * first[:, 1]
    assert np.min(np.abs(z - pole)) < 1e-6 * wf
    assert np.all(z.real < 0)
    # Integrator roots start at -K_int lambda_i(g) (the slow loop through G(0) = g).
    t = context.tension_n(600.0)
    g = context.reduced(PARAMS, t).dc_gain(t)
    slow = np.sort(z[np.abs(z) < 0.05].real)
    np.testing.assert_allclose(slow, np.sort(-10.0 * np.linalg.eigvalsh(g)), rtol=1e-4)


def test_threshold_slope_and_units(paper_report):
    res = paper_report[1]['threshold']
    assert res['kint'][0] == 0.0 and res['kint'][-1] == 77.0
    p = res['paper']
    assert res['slope_si'] == pytest.approx(p['slope'], rel=FIG11_SLOPE_RTOL)
    assert res['slope_si'] == pytest.approx(p['slope_implied_by_endpoints'], rel=0.03)
    th = res['readings']['si']['thresholds_n_per_m']
    assert th[0] == pytest.approx(p['k_at_0'], rel=FIG_GAIN_RTOL)
    assert th[-1] == pytest.approx(p['k_at_77'], rel=FIG_GAIN_RTOL)
    assert res['readings']['si']['fit']['max_residual'] < 1e-3
    # Read in N/(mm s) the integrator alone destabilizes the strip: not the paper's unit.
    mm = res['readings']['mm']['thresholds_n_per_m']
    assert mm[0] is not None and all(v is None for v in mm[1:])
    limit = res['integral_only_limit_si']
    assert 77.0 * 10 < limit < 10.0 * 1000  # SI K_int = 77 is far inside; 10 N/(mm s) is out


def test_closed_loop_errors():
    with pytest.raises(ValueError, match='kint units'):
        closedloop.run_root_locus(kint_units='furlong')
    with pytest.raises(ValueError, match='K_int'):
        closedloop.run_threshold(kint_values=(0.0, -1.0))
