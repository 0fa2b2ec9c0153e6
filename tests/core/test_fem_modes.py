"""FE model and modal analysis: analytic limits, then Table 2 of the paper."""

import numpy as np
import pytest

from strip_model.fem import build_fe_model
from strip_model.modal import modal_analysis, pair_with_table, solve_modes, visible_modes
from strip_model.params import StripParameters, kgf_to_n
from strip_model.summary import TABLE2_MISPRINT, paper_data

TENSIONS_KGF = (600, 800, 1300)


def test_packaged_paper_data_is_the_tests_copy_and_consistent_with_the_paper(paper):
    """The package ships the tests' transcription; the transcription holds together as
    the paper does (a mistyped digit breaks one of these)."""
    assert paper_data() == paper
    t1 = paper['table1_fe_model']
    # 600 Shell63 elements on a 20 x 30 grid have 21 x 31 = 651 nodes; the two clamped
    # roller rows (2 x 21 nodes) leave 609 nodes of 6 DOF
    assert (t1['elements'], t1['nodes']) == (20 * 30, 21 * 31)
    assert t1['total_dof'] == 6 * (t1['nodes'] - 2 * 21)
    p = StripParameters()
    assert (p.width_m, p.length_m, p.thickness_m) == (t1['width_m'], t1['length_m'],
                                                      t1['thickness_m'])
    assert (p.mesh_nx, p.mesh_ny) == (20, 30)
    # eq. (62): a reciprocal (symmetric) matrix, mirror-symmetric like the actuator row
    g62 = np.asarray(paper['eq62_dc_gain_600_kgf_m_per_n'])
    np.testing.assert_array_equal(g62, g62.T)
    np.testing.assert_array_equal(g62, g62[::-1, ::-1])
    # Table 2 ascending in each column and rising with tension row by row; Table 3 rising
    table2 = paper['table2_natural_frequencies_hz']
    columns = [np.asarray(table2[f'{t}_kgf']) for t in TENSIONS_KGF]
    assert all(np.all(np.diff(c) > 0) for c in columns)
    assert np.all(columns[2] > columns[1]) and np.all(columns[1] >= columns[0])
    calc = paper['table3_kppf_at_instability']['calculation_5_to_20_hz']
    assert calc['600_kgf'] < calc['800_kgf'] < calc['1300_kgf']


def test_tensioned_string_limit():
    """Negligible bending: f1 -> sqrt(T / (rho h W)) / (2 L), converging with the mesh.

    The clamped slope leaves a one-element boundary layer, so the error halves as the
    mesh along the strip doubles.
    """
    t = kgf_to_n(600)
    errors = []
    for ny in (30, 60):
        p = StripParameters(youngs_modulus_pa=2e7, prestress='uniaxial', mesh_ny=ny)
        f1 = solve_modes(build_fe_model(p), t, 1)[0][0]
        string = np.sqrt(t / (p.density_kg_m3 * p.thickness_m * p.width_m)) / (2 * p.length_m)
        errors.append((f1 - string) / string)
    assert 0 < errors[1] < 0.6 * errors[0]
    assert errors[1] < 5e-3


def test_clamped_beam_limit_without_tension():
    """nu = 0 and no tension: the first mode is the clamped-clamped beam's."""
    p = StripParameters(poisson_ratio=0.0)
    model = build_fe_model(p)
    vals = solve_modes(model, 0.0, 1)[0]
    beam = 4.730041 ** 2 / (2 * np.pi * p.length_m ** 2) * np.sqrt(
        p.bending_stiffness_nm / (p.density_kg_m3 * p.thickness_m))
    np.testing.assert_allclose(vals[0], beam, rtol=2e-3)


def test_matrices_symmetric_and_tension_stiffens():
    model = build_fe_model(StripParameters())
    for mat in (model.bending, model.geometric, model.mass):
        assert abs(mat - mat.T).max() <= 1e-9 * abs(mat).max()
    f600 = solve_modes(model, kgf_to_n(600), 5)[0]
    f1300 = solve_modes(model, kgf_to_n(1300), 5)[0]
    assert np.all(f1300 > f600)


@pytest.mark.parametrize('tension_kgf', TENSIONS_KGF)
def test_table2_within_one_percent(paper, tension_kgf):
    """Every Table 2 row (modes seen at the actuator row) within 1 %, but the misprint."""
    key = f'{tension_kgf}_kgf'
    model = build_fe_model(StripParameters())
    modes = visible_modes(modal_analysis(model, kgf_to_n(tension_kgf), 30))
    pairs = pair_with_table(modes, paper['table2_natural_frequencies_hz'][key])
    for row, (f_paper, mode, err) in enumerate(pairs, 1):
        if (key, row) == TABLE2_MISPRINT:
            assert abs(err) > 0.03  # no mode near the misprinted value
            continue
        assert abs(err) < 0.01, f'row {row}: paper {f_paper} Hz, ours {mode.frequency_hz:.4f}'
    # each Table 2 row pairs with a different mode
    assert len({id(m) for _, m, _ in pairs}) == len(pairs)


def test_first_modes_labels():
    """(0,0) fundamental, (1,0) twist, (2,0) bow: nodal lines counted on the shapes."""
    modes = visible_modes(modal_analysis(build_fe_model(StripParameters()), kgf_to_n(600), 6))
    assert [(m.nx, m.my) for m in modes[:3]] == [(0, 0), (1, 0), (2, 0)]


def test_antisymmetric_modes_are_invisible_at_mid_height():
    modes = modal_analysis(build_fe_model(StripParameters()), kgf_to_n(600), 12)
    hidden = [m for m in modes if m.my % 2 == 1]
    # zero but for rounding: (3,1) at 27.12 Hz sits 0.12 Hz from the visible (2,2) and
    # their eigenvectors mix at 2e-6 on some CPUs (AMD EPYC, OpenBLAS); visible modes
    # are 0.7-1.0
    assert hidden and all(m.visibility < 1e-4 for m in hidden), hidden


def test_prestress_choice_matters_for_cross_width_modes(paper):
    """Without the Poisson restraint the bow mode (Table 2 row 3) is far too low."""
    row3 = paper['table2_natural_frequencies_hz']['600_kgf'][2]
    for model_name in ('uniaxial', 'plane_stress'):
        model = build_fe_model(StripParameters(prestress=model_name))
        modes = visible_modes(modal_analysis(model, kgf_to_n(600), 12))
        bow = [m for m in modes if (m.nx, m.my) == (2, 0)][0]
        assert bow.frequency_hz < 0.8 * row3


@pytest.mark.parametrize('bad, match', [
    ({'thickness_m': 0.0}, 'thickness_m'),
    ({'width_m': float('nan')}, 'width_m'),
    ({'poisson_ratio': 0.5}, 'poisson_ratio'),
    ({'mesh_nx': 1}, 'mesh_nx'),
    ({'actuator_offsets_m': (0.0, 0.7)}, 'off the strip'),
    ({'actuator_y_m': 2.5}, 'actuator_y_m'),
    ({'prestress': 'none'}, 'prestress'),
])
def test_bad_parameters_name_the_field(bad, match):
    with pytest.raises(ValueError, match=match):
        StripParameters(**bad)
