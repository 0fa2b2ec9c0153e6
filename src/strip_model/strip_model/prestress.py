"""In-plane prestress of the strip per newton of line tension (paper section 2.2).

The geometric stiffness of the tensioned plate depends on the membrane stress field.
Three models, all linear in the tension T, each returned as the membrane force
resultants N = h * sigma [N/m] for T = 1 N:

``poisson_restrained`` (default)
    Uniform biaxial state sigma_yy = T / (W h), sigma_xx = nu * sigma_yy.  The clamped
    roller edges do not let the strip contract across its width, so the lateral strain
    is zero (eps_xx = 0  =>  sigma_xx = nu sigma_yy).  The paper's prestress analysis
    reports a uniform stress over the whole strip; this is the uniform state with the
    clamps' Poisson restraint, and it reproduces Table 2 within 0.75 % (0.25 % but
    for rows 8-10 at 800 kgf and row 10 at 1300 kgf).
``uniaxial``
    sigma_yy = T / (W h), sigma_xx = 0: a strip free to contract.  Misses the
    cross-width modes of Table 2 by 20-50 % (they depend on the lateral stress).
``plane_stress``
    The plane-stress solution with both roller edges clamped (u_x = 0), the lower
    roller fixed and the upper roller a rigid edge carrying the tension.  The lateral
    stress is about nu*sigma_yy at the rollers but decays within a fraction of the width
    into the span (slightly compressive mid-span), so the cross-width modes come out
    nearly as low as with ``uniaxial``: it misses Table 2 as badly.
"""

from __future__ import annotations

import numpy as np

from .params import StripParameters


def membrane_resultants_per_newton(params: StripParameters, quad_points: np.ndarray,
                                   mesh=None, intorder: int = 6):
    """Membrane forces (N_xx, N_yy, N_xy) [N/m] per 1 N of tension at quadrature points.

    ``quad_points`` has the shape (2, n_elements, n_qp) of the bending basis' global
    quadrature points; ``mesh`` and ``intorder`` are needed by ``plane_stress``.
    """
    shape = quad_points.shape[1:]
    n_yy = np.full(shape, 1.0 / params.width_m)
    if params.prestress == 'uniaxial':
        return np.zeros(shape), n_yy, np.zeros(shape)
    if params.prestress == 'poisson_restrained':
        return params.poisson_ratio * n_yy, n_yy, np.zeros(shape)
    if params.prestress == 'plane_stress':
        return _clamped_plane_stress(params, mesh, intorder)
    raise ValueError(f'unknown prestress model {params.prestress!r}')


def _clamped_plane_stress(params: StripParameters, mesh, intorder: int):
    """Plane-stress field of a strip pulled between two clamped rollers, per 1 N."""
    from skfem import Basis, ElementQuad2, ElementVector, asm, condense, solve
    from skfem.helpers import sym_grad
    from skfem.models.elasticity import lame_parameters, linear_elasticity, linear_stress

    length = params.length_m
    basis = Basis(mesh, ElementVector(ElementQuad2()), intorder=intorder)
    lam, mu = lame_parameters(params.youngs_modulus_pa, params.poisson_ratio)
    lam = 2 * lam * mu / (lam + 2 * mu)  # plane-stress Lame constant
    stiffness = asm(linear_elasticity(lam, mu), basis)  # per unit thickness

    def at(y):
        return lambda x: np.isclose(x[1], y)

    lower = basis.get_dofs(at(0.0)).all()
    upper = basis.get_dofs(at(length)).all()
    upper_y = basis.get_dofs(at(length)).all(['u^2'])
    u = np.zeros(basis.N)
    u[upper_y] = 1e-4 * length  # rigid upper roller displaced along the strip
    u = solve(*condense(stiffness, np.zeros(basis.N), x=u,
                        D=np.concatenate([lower, upper])))
    reaction = float((stiffness @ u)[upper_y].sum())  # [N per m of thickness]
    stress = linear_stress(lam, mu)(sym_grad(basis.interpolate(u / reaction)))
    # Stress per unit thickness for 1 N total: N = h * sigma = stress (thickness cancels).
    return (np.asarray(stress[0, 0]), np.asarray(stress[1, 1]), np.asarray(stress[0, 1]))
