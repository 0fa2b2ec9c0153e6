"""Second-order Krylov (moment-matching) reduction of the strip (paper section 2.4).

For each input j an orthonormal basis V_j of K_q(K^-1 M, K^-1 b_j) (eq. 14) is built by
the Arnoldi process with modified Gram-Schmidt and one re-orthogonalization.  The
Galerkin projection (eq. 18)

    M_r,j = V_j^T M V_j,  K_r,j = V_j^T K V_j,  b_r,j = V_j^T b_j,  C_r,j = C V_j,
    D_r,j = alpha M_r,j + beta K_r,j

matches the first q moments m_k = C (-K^-1 M)^k K^-1 b_j of every transfer function
H_ij (eqs. 12, 15); the collocated ones match 2q.  The reduced stiffness is kept as
V^T K_bend V + T V^T K_geo V, so the reduced model follows the tension without a new
projection; a basis built at several tensions keeps it accurate across a range.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from .fem import StripFEModel
from .params import validate_tension

DEFAULT_Q = 16
DEFAULT_BETA = 1e-3  # Rayleigh stiffness-proportional damping [s] (section 2.5)


def krylov_basis(solve, mass, rhs: np.ndarray, q: int) -> np.ndarray:
    """Orthonormal basis of K_q(K^-1 M, K^-1 r) by Arnoldi, shape (n, <= q) (eq. 14).

    ``solve`` applies K^-1 to a vector.  Stops early (deflation) when a new direction
    is numerically dependent on the previous ones.
    """
    if q < 1:
        raise ValueError(f'q must be at least 1, got {q}')
    v = np.asarray(solve(np.asarray(rhs, dtype=float)), dtype=float)
    norm0 = np.linalg.norm(v)
    if not np.isfinite(norm0) or norm0 == 0:
        raise ValueError('starting vector K^-1 r is zero or not finite')
    basis = [v / norm0]
    for _ in range(q - 1):
        w = solve(mass @ basis[-1])
        scale = np.linalg.norm(w)
        for _pass in range(2):  # modified Gram-Schmidt, repeated once for stability
            for u in basis:
                w = w - (u @ w) * u
        norm = np.linalg.norm(w)
        if norm <= 1e-10 * scale:
            break
        basis.append(w / norm)
    return np.column_stack(basis)


def merge_bases(bases, q_max: int | None = None, rel_tol: float = 1e-10) -> np.ndarray:
    """Orthonormal basis of the union of several bases (SVD, dropping dependent parts)."""
    stacked = np.column_stack(bases)
    u, s, _ = np.linalg.svd(stacked, full_matrices=False)
    keep = int(np.sum(s > rel_tol * s[0]))
    if q_max is not None:
        keep = min(keep, q_max)
    return u[:, :keep]


@dataclass(frozen=True, eq=False)
class ReducedStripModel:
    """Reduced strip model with one block of q generalized coordinates per input (eq. 17).

    Per block j: ``masses[j]`` M_r,j, ``bendings[j]`` and ``geometrics[j]`` with
    K_r,j(T) = bendings[j] + T geometrics[j], ``inputs[j]`` b_r,j, ``outputs[j]``
    C V_j.  ``bases[j]`` is V_j for reconstruction.  Units as in the FE model.
    """

    bases: tuple
    masses: tuple
    bendings: tuple
    geometrics: tuple
    inputs: tuple
    outputs: tuple
    input_names: tuple
    expansion_tensions_n: tuple
    rayleigh_alpha: float = 0.0
    rayleigh_beta: float = DEFAULT_BETA

    @property
    def n_inputs(self) -> int:
        return len(self.bases)

    @property
    def n_outputs(self) -> int:
        return self.outputs[0].shape[0]

    @property
    def block_sizes(self) -> tuple:
        return tuple(v.shape[1] for v in self.bases)

    @property
    def order(self) -> int:
        """Number of first-order states, n = 2 * sum(q_j)."""
        return 2 * sum(self.block_sizes)

    def stiffness(self, j: int, tension_n: float) -> np.ndarray:
        """K_r,j(T) = V_j^T (K_bend + T K_geo) V_j."""
        return self.bendings[j] + float(tension_n) * self.geometrics[j]

    def damping(self, j: int, tension_n: float) -> np.ndarray:
        """Rayleigh damping D_r,j = alpha M_r,j + beta K_r,j(T) (eq. 18)."""
        stiffness = self.stiffness(j, tension_n)
        return self.rayleigh_alpha * self.masses[j] + self.rayleigh_beta * stiffness

    def transfer(self, s: complex, tension_n: float, damped: bool = True) -> np.ndarray:
        """G(s) [m/N], shape (n_outputs, n_inputs) (eqs. 19-20)."""
        g = np.zeros((self.n_outputs, self.n_inputs), dtype=complex)
        for j in range(self.n_inputs):
            dyn = self.masses[j] * s * s + self.stiffness(j, tension_n)
            if damped:
                dyn = dyn + self.damping(j, tension_n) * s
            g[:, j] = self.outputs[j] @ np.linalg.solve(dyn, self.inputs[j])
        return g

    def frequency_response(self, freqs_hz, tension_n: float, damped: bool = True) -> np.ndarray:
        """G(j 2 pi f) for each frequency: shape (n_freq, n_outputs, n_inputs)."""
        return np.array([self.transfer(2j * np.pi * f, tension_n, damped) for f in freqs_hz])

    def dc_gain(self, tension_n: float) -> np.ndarray:
        """Reduced DC gain G(0) [m/N] (equals the full g: moment 0 is matched)."""
        return np.real(self.transfer(0.0, tension_n, damped=False))

    def moments(self, tension_n: float, n: int) -> np.ndarray:
        """Moments m_k,r = C_r (-K_r^-1 M_r)^k K_r^-1 b_r, k < n: (n, n_out, n_in) (eq. 15)."""
        out = np.zeros((n, self.n_outputs, self.n_inputs))
        for j in range(self.n_inputs):
            k = self.stiffness(j, tension_n)
            x = np.linalg.solve(k, self.inputs[j])
            for i in range(n):
                out[i, :, j] = self.outputs[j] @ x
                x = -np.linalg.solve(k, self.masses[j] @ x)
        return out

    def second_order(self, tension_n: float):
        """Block-diagonal second-order form (M, D, K, B, C) of all blocks at tension T."""
        m = sla.block_diag(*self.masses)
        k = sla.block_diag(*[self.stiffness(j, tension_n) for j in range(self.n_inputs)])
        d = self.rayleigh_alpha * m + self.rayleigh_beta * k
        b = sla.block_diag(*[b[:, None] for b in self.inputs])
        c = np.hstack(self.outputs)
        return m, d, k, b, c

    def state_space(self, tension_n: float):
        """Continuous state space x' = A x + B u, y = C x with x = [z; z'] (eqs. 17, 59)."""
        m, d, k, b, c = self.second_order(tension_n)
        n = m.shape[0]
        minv_k = np.linalg.solve(m, k)
        minv_d = np.linalg.solve(m, d)
        a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv_k, -minv_d]])
        bb = np.vstack([np.zeros_like(b), np.linalg.solve(m, b)])
        cc = np.hstack([c, np.zeros_like(c)])
        return a, bb, cc

    def reconstruct(self, z: np.ndarray) -> np.ndarray:
        """Full free-DOF displacement x = sum_j V_j z_j from stacked coordinates z."""
        out, start = 0.0, 0
        for v in self.bases:
            out = out + v @ z[start:start + v.shape[1]]
            start += v.shape[1]
        return out


def reduce(model: StripFEModel, tension_n=None, q: int = DEFAULT_Q,
           extra_inputs: dict | None = None, rayleigh_alpha: float = 0.0,
           rayleigh_beta: float = DEFAULT_BETA, q_max: int | None = None) -> ReducedStripModel:
    """Krylov-reduce the FE model (eqs. 14-18), q vectors per input and expansion tension.

    ``tension_n`` is one tension [N] (the paper's reduction) or a sequence: then each
    input's basis is the union of its Krylov bases at those tensions (at most q_max
    vectors), valid across that tension range.  ``extra_inputs`` maps names to extra
    full-order load vectors (disturbance entry points), reduced like the actuators.
    """
    tensions = (np.atleast_1d(np.asarray(tension_n if tension_n is not None else 600 * 9.80665,
                                         dtype=float)))
    tensions = tuple(validate_tension(t) for t in tensions)
    columns = [model.inputs[:, j] for j in range(model.inputs.shape[1])]
    names = [f'actuator_{j + 1}' for j in range(len(columns))]
    for name, vec in (extra_inputs or {}).items():
        vec = np.asarray(vec, dtype=float)
        if vec.shape != (model.n_dof,) or not np.all(np.isfinite(vec)):
            raise ValueError(f'extra input {name!r} must be a finite vector of {model.n_dof}')
        columns.append(vec)
        names.append(name)
    factors = [model.factorize(t) for t in tensions]
    bases = []
    for col in columns:
        parts = [krylov_basis(lu.solve, model.mass, col, q) for lu in factors]
        bases.append(parts[0] if len(parts) == 1 else merge_bases(parts, q_max))
    c = model.outputs

    def project(mat, v):
        return v.T @ (mat @ v)

    return ReducedStripModel(
        bases=tuple(bases),
        masses=tuple(project(model.mass, v) for v in bases),
        bendings=tuple(project(model.bending, v) for v in bases),
        geometrics=tuple(project(model.geometric, v) for v in bases),
        inputs=tuple(v.T @ col for v, col in zip(bases, columns)),
        outputs=tuple(c @ v for v in bases),
        input_names=tuple(names),
        expansion_tensions_n=tensions,
        rayleigh_alpha=float(rayleigh_alpha),
        rayleigh_beta=float(rayleigh_beta),
    )


def full_moments(model: StripFEModel, tension_n: float, n: int) -> np.ndarray:
    """Moments of the full model m_k = C (-K^-1 M)^k K^-1 B, k < n: (n, n_act, n_act)."""
    lu = model.factorize(tension_n)
    x = lu.solve(model.inputs)
    out = np.zeros((n, model.inputs.shape[1], model.inputs.shape[1]))
    for i in range(n):
        out[i] = model.outputs @ x
        x = -lu.solve(model.mass @ x)
    return out


def full_frequency_response(model: StripFEModel, freqs_hz, tension_n: float,
                            rayleigh_beta: float = DEFAULT_BETA,
                            rayleigh_alpha: float = 0.0) -> np.ndarray:
    """Full-model compliance H(j 2 pi f) = C (-w^2 M + j w D + K)^-1 B (eq. 7)."""
    import scipy.sparse.linalg as spla
    k = model.stiffness(tension_n)
    out = []
    for f in freqs_hz:
        w = 2 * np.pi * f
        dyn = (k * (1 + 1j * w * rayleigh_beta) + model.mass * (-w * w + 1j * w * rayleigh_alpha))
        x = spla.splu(dyn.tocsc()).solve(model.inputs.astype(complex))
        out.append(model.outputs @ x)
    return np.array(out)
