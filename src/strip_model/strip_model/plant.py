"""Discrete-time plant of the reduced strip for simulation (exact ZOH discretization).

x[k+1] = Ad(T) x[k] + Bd(T) u[k],  y[k] = C x[k],  with u held constant over a step.
The state lives in the reduced coordinates of a basis shared by all tensions (reduce
with a list of tensions), so a tension change swaps the discretization and keeps the
strip's state: no jump.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg as sla

from .krylov import ReducedStripModel
from .params import validate_tension


def zoh_discretize(a: np.ndarray, b: np.ndarray, dt: float):
    """Exact zero-order-hold discretization: (e^{A dt}, int_0^dt e^{A s} ds B)."""
    if not np.isfinite(dt) or dt <= 0:
        raise ValueError(f'step dt must be positive, got {dt!r} s')
    n, m = a.shape[0], b.shape[1]
    aug = np.zeros((n + m, n + m))
    aug[:n, :n] = a * dt
    aug[:n, n:] = b * dt
    e = sla.expm(aug)
    return e[:n, :n], e[:n, n:]


def _positive_finite(value) -> bool:
    try:
        return math.isfinite(float(value)) and float(value) > 0
    except (TypeError, ValueError):
        return False


class DiscreteStripPlant:
    """Reduced strip (eq. 17) stepped block by block with exact ZOH matrices.

    The block-diagonal structure of the per-input reduction is kept: block j has the
    state [z_j; z_j'] (padded to the largest block) and input u_j, so a step is one
    batched matrix-vector product.  (Ad, Bd) are exact at the tensions of a geometric
    grid ``grid_rtol`` apart over ``tension_range_n`` and linearly interpolated between
    them; a grid point's matrices are computed once, when first needed (or all at once
    by :meth:`precompute`), so a tension change costs an interpolation (about 0.1 ms for
    the simulator's order 768), not a new discretization.  Without ``tension_range_n``
    the plant is for the one tension it is built at.  Inputs [N] in
    ``reduced.input_names`` order; outputs are displacements at the sensors [m].
    """

    def __init__(self, reduced: ReducedStripModel, tension_n: float, dt: float,
                 tension_range_n: tuple[float, float] | None = None,
                 grid_rtol: float = 0.02):
        if not _positive_finite(dt):
            raise ValueError(f'step dt must be positive, got {dt!r} s')
        if not _positive_finite(grid_rtol) or grid_rtol > 1:
            raise ValueError(f'grid_rtol must be in (0, 1], got {grid_rtol!r}')
        tension_n = validate_tension(tension_n)
        if tension_range_n is None:
            low = high = tension_n
        else:
            low, high = (validate_tension(t) for t in tension_range_n)
            if low > high:
                raise ValueError(f'tension range [{low:g}, {high:g}] N is empty')
        self.reduced = reduced
        self.dt = float(dt)
        self.n_blocks = reduced.n_inputs
        self.q_max = max(reduced.block_sizes)
        n_grid = 1 if high == low else max(
            2, int(math.ceil(math.log(high / low) / math.log1p(grid_rtol))) + 1)
        self.grid_n = np.geomspace(low, high, n_grid)
        self._cache: dict[int, tuple] = {}
        qm = self.q_max
        n_out = reduced.n_outputs
        c_disp = np.zeros((n_out, self.n_blocks, 2 * qm))
        c_vel = np.zeros((n_out, self.n_blocks, 2 * qm))
        for j, c in enumerate(reduced.outputs):
            c_disp[:, j, :c.shape[1]] = c
            c_vel[:, j, qm:qm + c.shape[1]] = c
        self.c_disp = c_disp.reshape(n_out, -1)  # acts on the flattened block state
        self.c_vel = c_vel.reshape(n_out, -1)
        self._block_state = np.zeros((self.n_blocks, 2 * qm))
        self.tension_n = None
        self.set_tension(tension_n)

    @property
    def n_inputs(self) -> int:
        return self.reduced.n_inputs

    @property
    def n_q(self) -> int:
        return int(sum(self.reduced.block_sizes))

    @property
    def tension_range_n(self) -> tuple[float, float]:
        return float(self.grid_n[0]), float(self.grid_n[-1])

    def _grid_matrices(self, i: int):
        if i not in self._cache:
            t = float(self.grid_n[i])
            qm, nb = self.q_max, self.n_blocks
            ad = np.zeros((nb, 2 * qm, 2 * qm))
            bd = np.zeros((nb, 2 * qm))
            r = self.reduced
            for j in range(nb):
                q = r.block_sizes[j]
                m, k = r.masses[j], r.stiffness(j, t)
                if np.linalg.eigvalsh(k)[0] <= 0:
                    raise ValueError(f'reduced stiffness not positive definite at {t:g} N')
                d = r.rayleigh_alpha * m + r.rayleigh_beta * k
                minv_k, minv_d = np.linalg.solve(m, k), np.linalg.solve(m, d)
                a = np.block([[np.zeros((q, q)), np.eye(q)], [-minv_k, -minv_d]])
                b = np.concatenate([np.zeros(q), np.linalg.solve(m, r.inputs[j])])[:, None]
                a_d, b_d = zoh_discretize(a, b, self.dt)
                idx = np.r_[0:q, qm:qm + q]
                ad[j][np.ix_(idx, idx)] = a_d
                bd[j, idx] = b_d[:, 0]
            self._cache[i] = (ad, bd)
        return self._cache[i]

    def precompute(self) -> None:
        """Compute the matrices of every grid tension now (avoids stalls in a ramp)."""
        for i in range(self.grid_n.size):
            self._grid_matrices(i)

    def set_tension(self, tension_n: float) -> float:
        """Follow tension T [N]; the state is kept (no jump).  ValueError for a tension
        that is not finite and positive or lies outside ``tension_range_n``."""
        t = validate_tension(tension_n)
        if t == self.tension_n:
            return t
        low, high = self.tension_range_n
        if not low * (1 - 1e-12) <= t <= high * (1 + 1e-12):
            raise ValueError(f'tension {t:g} N is outside the modelled range of the plant '
                             f'[{low:g}, {high:g}] N')
        t = min(max(t, low), high)
        if self.grid_n.size == 1:
            self.ad, self.bd = self._grid_matrices(0)
        else:
            i = int(np.clip(np.searchsorted(self.grid_n, t) - 1, 0, self.grid_n.size - 2))
            w = (t - self.grid_n[i]) / (self.grid_n[i + 1] - self.grid_n[i])
            (a0, b0), (a1, b1) = self._grid_matrices(i), self._grid_matrices(i + 1)
            if w <= 1e-12:
                self.ad, self.bd = a0, b0
            elif w >= 1 - 1e-12:
                self.ad, self.bd = a1, b1
            else:
                self.ad, self.bd = (1 - w) * a0 + w * a1, (1 - w) * b0 + w * b1
        self.tension_n = t
        return t

    def step(self, u: np.ndarray) -> np.ndarray:
        """Advance dt with the inputs u [N] held (one per input, exact ZOH); returns the
        new displacements at the sensors [m]."""
        u = np.asarray(u, dtype=float)
        if u.shape != (self.n_inputs,) or not np.isfinite(u).all():
            raise ValueError(f'plant input must be {self.n_inputs} finite forces, got {u!r}')
        self._block_state = (np.matmul(self.ad, self._block_state[:, :, None])[:, :, 0]
                             + self.bd * u[:, None])
        return self.output()

    def output(self) -> np.ndarray:
        """Displacements at the sensors [m], + towards the +z magnet."""
        return self.c_disp @ self._block_state.ravel()

    def velocity(self) -> np.ndarray:
        """Velocities at the sensors [m/s]."""
        return self.c_vel @ self._block_state.ravel()

    @property
    def state(self) -> np.ndarray:
        """Reduced physical state [z; z'] (eq. 17 coordinates, blocks in input order)."""
        qm = self.q_max
        sizes = self.reduced.block_sizes
        z = [self._block_state[j, :q] for j, q in enumerate(sizes)]
        zd = [self._block_state[j, qm:qm + q] for j, q in enumerate(sizes)]
        return np.concatenate(z + zd)

    def freeze(self) -> None:
        """Zero all velocities (the strip held against a magnet)."""
        self._block_state[:, self.q_max:] = 0.0

    def reset(self, state: np.ndarray | None = None) -> None:
        """Zero the state, or set it to [z; z'] (length 2 n_q, as :attr:`state`)."""
        if state is None:
            self._block_state[:] = 0.0
            return
        state = np.asarray(state, dtype=float)
        n_q = self.n_q
        if state.shape != (2 * n_q,) or not np.isfinite(state).all():
            raise ValueError(f'state must be {2 * n_q} finite values')
        qm = self.q_max
        self._block_state[:] = 0.0
        start = 0
        for j, q in enumerate(self.reduced.block_sizes):
            self._block_state[j, :q] = state[start:start + q]
            self._block_state[j, qm:qm + q] = state[n_q + start:n_q + start + q]
            start += q


def _modal_zoh(omega2: np.ndarray, damping: np.ndarray, dt: float) -> np.ndarray:
    """Exact ZOH of the modes eta'' + c eta' + w^2 eta = f, batched: (n, 2, 3) rows
    [[a11, a12, b1], [a21, a22, b2]] of [eta; eta'][k+1] = A [eta; eta'][k] + b f[k].

    Closed form e^{A dt} = ((l1 e2 - l2 e1) I + (e1 - e2) A) / (l1 - l2) with the roots
    l1,2 of s^2 + c s + w^2 and e_i = e^{l_i dt}; b = A^-1 (e^{A dt} - I) [0; 1].  Modes
    within 1e-6 of critical damping (the closed form loses digits) use scipy's expm.
    """
    w2 = np.asarray(omega2, dtype=float)
    c = np.asarray(damping, dtype=float)
    disc = np.sqrt((0.25 * c * c - w2).astype(complex))
    l1, l2 = -0.5 * c + disc, -0.5 * c - disc
    d = l1 - l2
    near = np.abs(d) <= 1e-6 * np.sqrt(w2)
    d = np.where(near, 1.0, d)
    e1, e2 = np.exp(l1 * dt), np.exp(l2 * dt)
    p = ((l1 * e2 - l2 * e1) / d).real
    q = ((e1 - e2) / d).real
    out = np.empty((w2.size, 2, 3))
    out[:, 0, 0] = p
    out[:, 0, 1] = q
    out[:, 1, 0] = -w2 * q
    out[:, 1, 1] = p - c * q
    out[:, 1, 2] = q
    out[:, 0, 2] = (-c * q - (out[:, 1, 1] - 1.0)) / w2
    for i in np.flatnonzero(near):
        aug = np.array([[0.0, dt, 0.0], [-w2[i] * dt, -c[i] * dt, dt], [0.0, 0.0, 0.0]])
        out[i] = sla.expm(aug)[:2, :]
    return out


class ModalStripPlant:
    """The reduced strip of :class:`DiscreteStripPlant` in modal coordinates: O(n) a step.

    Per block j the pencil (K_r,j(T), M_r,j) is diagonalized, K phi = w^2 M phi with
    phi^T M phi = I; Rayleigh damping D = alpha M + beta K(T) is diagonal in the same
    modes (c = alpha + beta w^2), so each block is q uncoupled oscillators, discretized
    exactly (ZOH) at the tension in force: a step is six products per mode instead of
    a dense (2q)^2 product per block.  A tension change re-diagonalizes the blocks at
    the new tension (no grid, no interpolation: exact at every tension) and carries the
    physical state z, z' over unchanged (eta_new = phi_new^T M phi_old eta_old).  Same
    interface as :class:`DiscreteStripPlant`; the state, outputs and velocities are the
    same physical quantities.  The mode arrays (``a11`` ... ``b2``, ``mode_input``,
    ``c_disp_modal``, ``eta``, ``eta_dot``) are what a compiled loop steps
    (strip_model.line_simulation).
    """

    def __init__(self, reduced: ReducedStripModel, tension_n: float, dt: float,
                 tension_range_n: tuple[float, float] | None = None,
                 grid_rtol: float = 0.02, cache_size: int = 64):
        if not _positive_finite(dt):
            raise ValueError(f'step dt must be positive, got {dt!r} s')
        tension_n = validate_tension(tension_n)
        if tension_range_n is None:
            low = high = tension_n
        else:
            low, high = (validate_tension(t) for t in tension_range_n)
            if low > high:
                raise ValueError(f'tension range [{low:g}, {high:g}] N is empty')
        self._range = (low, high)
        self.reduced = reduced
        self.dt = float(dt)
        self.n_blocks = reduced.n_inputs
        sizes = reduced.block_sizes
        self._starts = np.concatenate([[0], np.cumsum(sizes)]).astype(int)
        self.mode_input = np.repeat(np.arange(self.n_blocks), sizes)
        # standard form per block: S(T) = L^-1 K(T) L^-T = S_bend + T S_geo (M = L L^T)
        self._l_inv_t, s_bend, s_geo = [], [], []
        for j in range(self.n_blocks):
            m = reduced.masses[j]
            lower = np.linalg.cholesky(0.5 * (m + m.T))
            l_inv = sla.solve_triangular(lower, np.eye(lower.shape[0]), lower=True)
            self._l_inv_t.append(l_inv.T)
            s_bend.append(l_inv @ reduced.bendings[j] @ l_inv.T)
            s_geo.append(l_inv @ reduced.geometrics[j] @ l_inv.T)
        self._s_bend, self._s_geo = s_bend, s_geo
        self._cache: dict = {}
        self._cache_size = int(cache_size)
        n = int(sum(sizes))
        self.eta = np.zeros(n)
        self.eta_dot = np.zeros(n)
        self.tension_n = None
        self._phi = None
        self.set_tension(tension_n)

    @property
    def n_inputs(self) -> int:
        return self.reduced.n_inputs

    @property
    def n_q(self) -> int:
        return int(sum(self.reduced.block_sizes))

    @property
    def tension_range_n(self) -> tuple[float, float]:
        return self._range

    def _modes(self, t: float):
        hit = self._cache.get(t)
        if hit is not None:
            return hit
        r = self.reduced
        omega2, vs = [], []
        for sb, sg in zip(self._s_bend, self._s_geo):  # LAPACK's divide and conquer
            s = sb + t * sg
            w2, v = sla.eigh(0.5 * (s + s.T), driver='evd', check_finite=False)
            omega2.append(w2)
            vs.append(v)
        if min(w[0] for w in omega2) <= 0:
            raise ValueError(f'reduced stiffness not positive definite at {t:g} N')
        phis = [lt @ v for lt, v in zip(self._l_inv_t, vs)]  # M-orthonormal modes
        w2 = np.concatenate(omega2)
        damping = r.rayleigh_alpha + r.rayleigh_beta * w2
        zoh = _modal_zoh(w2, damping, self.dt)
        b_modal = np.concatenate([phi.T @ r.inputs[j] for j, phi in enumerate(phis)])
        c_modal = np.column_stack([r.outputs[j] @ phi for j, phi in enumerate(phis)])
        hit = (phis, zoh, b_modal, c_modal)
        if len(self._cache) >= self._cache_size:
            self._cache.pop(next(iter(self._cache)))
        self._cache[t] = hit
        return hit

    def precompute(self) -> None:
        """Nothing to precompute: a tension change diagonalizes at that tension."""

    def set_tension(self, tension_n: float) -> float:
        """Follow tension T [N]; the physical state is kept (no jump).  ValueError for a
        tension that is not finite and positive or lies outside ``tension_range_n``."""
        t = validate_tension(tension_n)
        if t == self.tension_n:
            return t
        low, high = self._range
        if not low * (1 - 1e-12) <= t <= high * (1 + 1e-12):
            raise ValueError(f'tension {t:g} N is outside the modelled range of the plant '
                             f'[{low:g}, {high:g}] N')
        t = min(max(t, low), high)
        phis, zoh, b_modal, c_modal = self._modes(t)
        if self._phi is not None and (self.eta.any() or self.eta_dot.any()):
            m = self.reduced.masses
            for j, (old, new) in enumerate(zip(self._phi, phis)):
                sl = slice(self._starts[j], self._starts[j + 1])
                carry = new.T @ m[j] @ old
                self.eta[sl] = carry @ self.eta[sl]
                self.eta_dot[sl] = carry @ self.eta_dot[sl]
        self._phi = phis
        self.a11, self.a12, self.b1 = zoh[:, 0, 0], zoh[:, 0, 1], zoh[:, 0, 2] * b_modal
        self.a21, self.a22, self.b2 = zoh[:, 1, 0], zoh[:, 1, 1], zoh[:, 1, 2] * b_modal
        self.c_disp_modal = c_modal
        self.tension_n = t
        return t

    def step(self, u: np.ndarray) -> np.ndarray:
        """Advance dt with the inputs u [N] held (one per input, exact ZOH); returns the
        new displacements at the sensors [m]."""
        u = np.asarray(u, dtype=float)
        if u.shape != (self.n_inputs,) or not np.isfinite(u).all():
            raise ValueError(f'plant input must be {self.n_inputs} finite forces, got {u!r}')
        f = u[self.mode_input]
        eta, eta_dot = self.eta, self.eta_dot
        self.eta = self.a11 * eta + self.a12 * eta_dot + self.b1 * f
        self.eta_dot = self.a21 * eta + self.a22 * eta_dot + self.b2 * f
        return self.output()

    def output(self) -> np.ndarray:
        """Displacements at the sensors [m], + towards the +z magnet."""
        return self.c_disp_modal @ self.eta

    def velocity(self) -> np.ndarray:
        """Velocities at the sensors [m/s]."""
        return self.c_disp_modal @ self.eta_dot

    @property
    def state(self) -> np.ndarray:
        """Reduced physical state [z; z'] (eq. 17 coordinates, blocks in input order)."""
        z, zd = [], []
        for j, phi in enumerate(self._phi):
            sl = slice(self._starts[j], self._starts[j + 1])
            z.append(phi @ self.eta[sl])
            zd.append(phi @ self.eta_dot[sl])
        return np.concatenate(z + zd)

    def freeze(self) -> None:
        """Zero all velocities (the strip held against a magnet)."""
        self.eta_dot[:] = 0.0

    def reset(self, state: np.ndarray | None = None) -> None:
        """Zero the state, or set it to [z; z'] (length 2 n_q, as :attr:`state`)."""
        if state is None:
            self.eta[:] = 0.0
            self.eta_dot[:] = 0.0
            return
        state = np.asarray(state, dtype=float)
        n_q = self.n_q
        if state.shape != (2 * n_q,) or not np.isfinite(state).all():
            raise ValueError(f'state must be {2 * n_q} finite values')
        m = self.reduced.masses
        for j, phi in enumerate(self._phi):
            sl = slice(self._starts[j], self._starts[j + 1])
            project = phi.T @ m[j]  # phi^-1 = phi^T M
            self.eta[sl] = project @ state[:n_q][sl]
            self.eta_dot[sl] = project @ state[n_q:][sl]


PLANT_FORMS = {'modal': ModalStripPlant, 'dense': DiscreteStripPlant}
"""Representations of the reduced strip: 'modal' (O(n) step, exact at every tension),
'dense' (block matrices on a tension grid, interpolated)."""
