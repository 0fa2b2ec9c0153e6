"""Finite element model of the tensioned strip (paper section 2, eqs. 1-9).

Out-of-plane motion w(x, y) of a thin plate with Kirchhoff bending stiffness, the
geometric (stress) stiffness of the in-plane prestress and a consistent mass, on
Bogner-Fox-Schmit (C1 bicubic Hermite) rectangles.  For a tension T [N]:

    M w'' + K(T) w = B u,    y = C w,    K(T) = K_bend + T * K_geo      (eq. 2)

K_geo is the geometric stiffness for 1 N of tension, so the stiffness is affine in T
and the tension-independent matrices are assembled once per geometry.  Both roller
edges (y = 0 and y = length) are clamped, the long edges free.  The inputs are point
forces [N] normal to the strip at the actuators, the outputs the collocated
displacements [m] (C = B^T).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from .params import StripParameters
from .prestress import membrane_resultants_per_newton

INTORDER = 6  # Gauss order: exact for bicubic x bicubic mass terms


@dataclass(frozen=True, eq=False)
class StripFEModel:
    """Assembled, constrained matrices of the strip (free DOFs only).

    Attributes: ``bending`` K_bend [N/m], ``geometric`` K_geo [1/m per N of tension],
    ``mass`` M [kg], ``inputs`` B (n_dof x n_act) mapping actuator forces [N] to nodal
    loads, ``outputs`` C = B^T giving displacements [m] at the sensors.  ``basis`` is
    the scikit-fem basis over all DOFs, ``free`` the indices of the unconstrained ones.
    """

    params: StripParameters
    basis: object
    free: np.ndarray
    bending: sp.csc_matrix
    geometric: sp.csc_matrix
    mass: sp.csc_matrix
    inputs: np.ndarray

    @property
    def outputs(self) -> np.ndarray:
        return self.inputs.T

    @property
    def n_dof(self) -> int:
        return self.free.size

    def stiffness(self, tension_n: float) -> sp.csc_matrix:
        """K(T) = K_bend + T K_geo for the line tension T [N] (eq. 1)."""
        return (self.bending + float(tension_n) * self.geometric).tocsc()

    def point_operator(self, points_xy: np.ndarray) -> np.ndarray:
        """Rows evaluating w at the given points (2 x n) [m]: shape (n, n_dof)."""
        probe = self.basis.probes(np.asarray(points_xy, dtype=float)).tocsr()
        return probe[:, self.free].toarray()

    def load_vector(self, pressure) -> np.ndarray:
        """Consistent nodal load of a distributed pressure p(x, y) [Pa] (callable)."""
        from skfem import LinearForm

        @LinearForm
        def load(v, w):
            return pressure(w.x[0], w.x[1]) * v

        return np.asarray(_assemble(load, self.basis))[self.free]

    def expand(self, w_free: np.ndarray) -> np.ndarray:
        """Full DOF vector (constrained DOFs zero) from free-DOF values."""
        full = np.zeros((self.basis.N,) + np.shape(w_free)[1:])
        full[self.free] = w_free
        return full

    def displacement_at(self, w_free: np.ndarray, points_xy: np.ndarray) -> np.ndarray:
        """Displacement [m] of a free-DOF state at points (2 x n)."""
        return self.point_operator(points_xy) @ w_free

    def factorize(self, tension_n: float, bending_scale: float = 1.0) -> 'BandedCholesky':
        """Cholesky factorization of K(T), an object with ``.solve(rhs)``.

        ``bending_scale`` multiplies K_bend (r^3 for a strip r times as thick: K_bend
        grows with h^3, K_geo is per newton of tension and does not depend on h).
        The DOFs are renumbered once per model by reverse Cuthill-McKee; K_bend and
        K_geo are kept in LAPACK band storage, so a new tension costs one banded
        Cholesky (about 8 ms at 20 x 30 elements, 5x faster than sparse LU).
        """
        return BandedCholesky(self._band, float(tension_n), float(bending_scale))

    @functools.cached_property
    def _band(self) -> '_BandedPair':
        return _BandedPair.of(self.bending, self.geometric)


@dataclass(frozen=True)
class _BandedPair:
    """K_bend and K_geo in upper band storage under one RCM permutation."""

    perm: np.ndarray
    bending: np.ndarray
    geometric: np.ndarray

    @classmethod
    def of(cls, bending: sp.csc_matrix, geometric: sp.csc_matrix) -> '_BandedPair':
        from scipy.sparse.csgraph import reverse_cuthill_mckee
        pattern = (abs(bending) + abs(geometric)).tocsr()
        perm = reverse_cuthill_mckee(pattern, symmetric_mode=True)
        permuted = pattern[perm][:, perm].tocoo()
        width = int(np.max(np.abs(permuted.row - permuted.col)))

        def band(mat):
            upper = sp.triu(mat.tocsr()[perm][:, perm]).tocoo()
            out = np.zeros((width + 1, mat.shape[0]))
            out[width + upper.row - upper.col, upper.col] = upper.data
            return out

        return cls(perm, band(bending), band(geometric))


class BandedCholesky:
    """K(T) = L L^T in band storage; ``solve`` applies K(T)^-1 to vectors or matrices."""

    def __init__(self, pair: _BandedPair, tension_n: float, bending_scale: float = 1.0):
        import scipy.linalg as sla
        self._perm = pair.perm
        self._inverse = np.argsort(pair.perm)
        bending = pair.bending if bending_scale == 1.0 else bending_scale * pair.bending
        try:
            self._factor = sla.cholesky_banded(bending + tension_n * pair.geometric)
        except np.linalg.LinAlgError:
            raise ValueError(f'K(T) is not positive definite at T = {tension_n:g} N: '
                             'the strip buckles under this prestress') from None

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        import scipy.linalg as sla
        rhs = np.asarray(rhs)
        out = sla.cho_solve_banded((self._factor, False), rhs[self._perm])
        return out[self._inverse]


def _assemble(form, basis, **kwargs):
    from skfem import asm
    return asm(form, basis, **kwargs)


@functools.lru_cache(maxsize=16)
def build_fe_model(params: StripParameters = StripParameters()) -> StripFEModel:
    """Assemble the tension-independent matrices for a geometry (cached per params)."""
    from skfem import BilinearForm, ElementQuadBFS, MeshQuad
    from skfem.assembly import Basis
    from skfem.helpers import dd, ddot, grad, trace

    p = params
    mesh = MeshQuad.init_tensor(np.linspace(0.0, p.width_m, p.mesh_nx + 1),
                                np.linspace(0.0, p.length_m, p.mesh_ny + 1))
    basis = Basis(mesh, ElementQuadBFS(), intorder=INTORDER)
    rigidity = p.bending_stiffness_nm
    nu = p.poisson_ratio
    areal_mass = p.density_kg_m3 * p.thickness_m

    @BilinearForm
    def bending(u, v, w):
        """Kirchhoff plate: D[(1-nu) w,ij v,ij + nu lap(w) lap(v)]."""
        return rigidity * ((1 - nu) * ddot(dd(u), dd(v)) + nu * trace(dd(u)) * trace(dd(v)))

    @BilinearForm
    def tension(u, v, w):
        """Geometric stiffness of the membrane forces: grad(v) . N . grad(w)."""
        gu, gv = grad(u), grad(v)
        return (w['nxx'] * gu[0] * gv[0] + w['nyy'] * gu[1] * gv[1]
                + w['nxy'] * (gu[0] * gv[1] + gu[1] * gv[0]))

    @BilinearForm
    def mass(u, v, w):
        return areal_mass * u * v

    quad_points = basis.mapping.F(basis.quadrature[0])
    nxx, nyy, nxy = membrane_resultants_per_newton(p, quad_points, mesh, INTORDER)
    k_bend = _assemble(bending, basis)
    k_geo = _assemble(tension, basis, nxx=nxx, nyy=nyy, nxy=nxy)
    m_full = _assemble(mass, basis)

    def on_roller(x):
        return np.isclose(x[1], 0.0) | np.isclose(x[1], p.length_m)

    clamped = basis.get_dofs(on_roller).all()  # w, w_x, w_y, w_xy all zero
    free = np.setdiff1d(np.arange(basis.N), clamped)
    sensors = np.array([p.actuator_x_m, np.full(p.n_actuators, p.sensor_y_m)])
    probe = basis.probes(sensors).tocsr()[:, free].toarray()

    def restrict(mat):
        return mat.tocsr()[free][:, free].tocsc()

    return StripFEModel(params=p, basis=basis, free=free, bending=restrict(k_bend),
                        geometric=restrict(k_geo), mass=restrict(m_full),
                        inputs=np.ascontiguousarray(probe.T))
