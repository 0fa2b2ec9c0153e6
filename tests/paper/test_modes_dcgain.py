"""Part 1 (Table 2, Fig. 5) and part 3 (eq. 62, Fig. 12, Table 3) against the paper."""

import numpy as np
import pytest
from strip_model.paper import context, dcgain, modes
from strip_model.params import StripParameters

from strip_model import modal


@pytest.fixture(scope='module')
def modes_result(paper_report):
    return paper_report[1]['modes']


@pytest.fixture(scope='module')
def dc_result(paper_report):
    return paper_report[1]['dc-gain']


def test_table2_rows_within_one_percent(modes_result, paper):
    table = paper['table2_natural_frequencies_hz']
    blocks = [b for b in modes_result['tensions'] if b['table2']]
    assert [b['tension_kgf'] for b in blocks] == [600.0, 800.0, 1300.0]
    for block in blocks:
        key = f"{block['tension_kgf']:.0f}_kgf"
        rows = block['table2']
        assert [r['paper_hz'] for r in rows] == table[key]
        for r in rows:
            if r['misprint']:
                # 600 kgf row 9: nothing within 3 %; we report, not hide, the gap.
                assert abs(r['rel_error']) > 0.03
                continue
            assert abs(r['rel_error']) < 0.01, (key, r)
            assert r['visibility'] >= 0.05
    assert sum(r['misprint'] for b in blocks for r in b['table2']) == 1


def test_mesh_matches_table1(modes_result, paper):
    mesh = modes_result['mesh']
    assert mesh['elements'] == paper['table1_fe_model']['elements'] == 600
    assert mesh['nodes'] == paper['table1_fe_model']['nodes'] == 651


def test_first_modes_and_shapes(modes_result):
    first = [b for b in modes_result['tensions'] if b['tension_kgf'] == 600.0][0]['modes']
    assert (first[0]['nx'], first[0]['my']) == (0, 0)
    assert (first[1]['nx'], first[1]['my']) == (1, 0)
    freqs = [m['frequency_hz'] for m in first]
    assert freqs == sorted(freqs)
    shapes = modes_result['shapes']
    assert shapes['tension_kgf'] == 600.0
    w = np.array(shapes['w'])
    assert w.shape == (6, len(shapes['y_m']), len(shapes['x_m']))
    # Frequencies rise with tension (stiffening, section 2.2).
    f1 = [b['modes'][0]['frequency_hz'] for b in modes_result['tensions']]
    assert f1 == sorted(f1)


def test_fig5_shapes_are_the_core_modes_clamped_at_the_rollers(modes_result):
    """Fig. 5 draws the shapes of modal.modal_analysis: same modes, zero at both rollers,
    and the drawn grid interpolates the shape the sensors see."""
    params = StripParameters()
    fe = context.model(params)
    core, vectors = modal.modes_and_shapes(fe, context.tension_n(600.0), 6)
    shapes = modes_result['shapes']
    assert [m['frequency_hz'] for m in shapes['modes']] == pytest.approx(
        [m.frequency_hz for m in core], rel=1e-12)
    assert [(m['nx'], m['my']) for m in shapes['modes']] == [(m.nx, m.my) for m in core]
    w = np.array(shapes['w'])
    peak = np.abs(w).max(axis=(1, 2))
    assert np.abs(w[:, 0, :]).max(axis=1) == pytest.approx(0.0, abs=1e-6 * peak.max())
    assert np.abs(w[:, -1, :]).max(axis=1) == pytest.approx(0.0, abs=1e-6 * peak.max())
    sensors = np.array([m.sensor_shape for m in core]).T
    np.testing.assert_allclose(fe.outputs @ vectors, sensors, rtol=1e-12)


def test_eq62_entries_within_the_readme_s_0_87_percent(dc_result, paper):
    g62 = np.array(paper['eq62_dc_gain_600_kgf_m_per_n'])
    g = np.array(dc_result['g_m_per_n'])
    assert round(100 * np.abs(g / g62 - 1).max(), 2) <= 0.87
    assert round(100 * dc_result['eq62']['max_abs_rel_error'], 2) <= 0.87
    np.testing.assert_allclose(g, g.T, rtol=1e-12)
    # The paper's own g gives its K_crit to the rounding of its 4 digits.
    assert dc_result['eq62']['k_crit_of_paper_g'] == pytest.approx(2491.5, rel=1e-3)


def test_table3_calculated_within_one_percent(dc_result, paper):
    calc = paper['table3_kppf_at_instability']['calculation_5_to_20_hz']
    k_neg = dc_result['magnet_negative_stiffness_n_per_m']
    assert k_neg == pytest.approx(563.33, rel=1e-4)  # 4 k_m i_b^2 / g0^3, pilot line
    for row in dc_result['table3']:
        assert row['ours_n_per_m'] == pytest.approx(calc[f"{row['tension_kgf']:.0f}_kgf"],
                                                    rel=0.01)
        assert row['with_magnet_stiffness_n_per_m'] == pytest.approx(
            row['ours_n_per_m'] - k_neg)


def test_fig12_det_crosses_zero_at_k_crit(dc_result):
    k = np.array(dc_result['fig12']['k_n_per_m'])
    for curve in dc_result['fig12']['curves']:
        det = np.array(curve['det'])
        kc = curve['k_crit_n_per_m']
        assert det[0] == pytest.approx(1.0)
        assert np.all(det[k < kc] > 0)
        first_negative = k[np.argmax(det < 0)]
        assert kc <= first_negative <= kc + (k[1] - k[0]) * 1.01
        assert curve['det_roots_n_per_m'][0] == pytest.approx(kc, rel=1e-9)
    curve = dc_result['k_crit_curve']
    assert np.all(np.diff(curve['k_crit_n_per_m']) > 0)
    assert curve['tension_kgf'][0] == 400.0 and curve['tension_kgf'][-1] == 2000.0


def test_bad_arguments_raise_clear_errors():
    with pytest.raises(ValueError, match='tension'):
        dcgain.run(tension_kgf=-5)
    with pytest.raises(ValueError, match='tension range'):
        dcgain.run(curve_kgf=(2000, 400))
    with pytest.raises(ValueError, match='n_shapes'):
        modes.run(tensions_kgf=(600,), n_modes=6, n_shapes=7)
