"""Discrete-time plant of the reduced strip for simulation (exact ZOH discretization).

x[k+1] = Ad(T) x[k] + Bd(T) u[k],  y[k] = C x[k],  with u held constant over a step.
The state lives in the reduced coordinates of a basis shared by all tensions (reduce
with a list of tensions), so a tension change swaps the discretization and keeps the
strip's state: no jump.  The discretization is redone when the tension moves by more
than ``tension_rtol`` (relative).
"""

from __future__ import annotations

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


class DiscreteStripPlant:
    """Steps the reduced strip at a fixed dt [s]; inputs in the model's input order [N].

    Each block of the reduced model (eq. 17) is diagonalized at the current tension,
    K_r,j(T) phi = w^2 M_r,j phi, and every mode is discretized exactly (ZOH) with its
    Rayleigh damping alpha + beta w^2.  A tension change costs one small symmetric
    eigenproblem per block; the physical reduced coordinates z, z' carry over, so the
    strip's displacement and velocity are continuous across the change.
    """

    def __init__(self, reduced: ReducedStripModel, tension_n: float, dt: float,
                 tension_rtol: float = 1e-3):
        if not np.isfinite(dt) or dt <= 0:
            raise ValueError(f'step dt must be positive, got {dt!r} s')
        self.reduced = reduced
        self.dt = float(dt)
        self.tension_rtol = float(tension_rtol)
        sizes = reduced.block_sizes
        self._slices = []
        start = 0
        for q in sizes:
            self._slices.append(slice(start, start + q))
            start += q
        self.n_q = start
        self._input_of_mode = np.concatenate(
            [np.full(q, j) for j, q in enumerate(sizes)])
        self._eta = np.zeros(self.n_q)
        self._eta_dot = np.zeros(self.n_q)
        self.tension_n = None
        self._grid_tension = None
        self.set_tension(tension_n)

    @property
    def n_inputs(self) -> int:
        return self.reduced.n_inputs

    def _discretize(self, tension_n: float) -> None:
        r = self.reduced
        phis, omegas2, gains, outputs = [], [], [], []
        for j in range(r.n_inputs):
            w2, phi = sla.eigh(r.stiffness(j, tension_n), r.masses[j])
            if w2[0] <= 0:
                raise ValueError(f'reduced stiffness not positive definite at {tension_n:g} N')
            phis.append(phi)
            omegas2.append(w2)
            gains.append(phi.T @ r.inputs[j])
            outputs.append(r.outputs[j] @ phi)
        w2 = np.concatenate(omegas2)
        damping = r.rayleigh_alpha + r.rayleigh_beta * w2
        n = w2.size
        aug = np.zeros((n, 3, 3))
        aug[:, 0, 1] = 1.0
        aug[:, 1, 0] = -w2
        aug[:, 1, 1] = -damping
        aug[:, 1, 2] = 1.0
        e = sla.expm(aug * self.dt)
        self._phis = phis
        self._a = e[:, :2, :2]
        self._b = e[:, :2, 2] * np.concatenate(gains)[:, None]
        self._c = np.hstack(outputs)

    def _physical(self):
        z = np.concatenate([phi @ self._eta[sl] for phi, sl in zip(self._phis, self._slices)])
        zd = np.concatenate([phi @ self._eta_dot[sl]
                             for phi, sl in zip(self._phis, self._slices)])
        return z, zd

    def _set_physical(self, z: np.ndarray, z_dot: np.ndarray) -> None:
        r = self.reduced
        for j, (phi, sl) in enumerate(zip(self._phis, self._slices)):
            proj = phi.T @ r.masses[j]  # phi^-1 for M-orthonormal modes
            self._eta[sl] = proj @ z[sl]
            self._eta_dot[sl] = proj @ z_dot[sl]

    def set_tension(self, tension_n: float) -> None:
        """Follow a new line tension [N]; displacement and velocity are kept (no jump)."""
        tension_n = validate_tension(tension_n)
        self.tension_n = tension_n
        if (self._grid_tension is not None
                and abs(tension_n - self._grid_tension) <= self.tension_rtol * self._grid_tension):
            return
        state = self._physical() if self._grid_tension is not None else None
        self._discretize(tension_n)
        self._grid_tension = tension_n
        if state is not None:
            self._set_physical(*state)

    @property
    def state(self) -> np.ndarray:
        """Reduced physical state [z; z'] (eq. 17 coordinates)."""
        return np.concatenate(self._physical())

    def reset(self, state: np.ndarray | None = None) -> None:
        """Zero the state, or set it to [z; z'] (length 2 n_q)."""
        if state is None:
            self._eta[:] = 0.0
            self._eta_dot[:] = 0.0
            return
        state = np.asarray(state, dtype=float)
        if state.shape != (2 * self.n_q,) or not np.all(np.isfinite(state)):
            raise ValueError(f'state must be {2 * self.n_q} finite values')
        self._set_physical(state[:self.n_q], state[self.n_q:])

    def output(self) -> np.ndarray:
        """Displacements at the outputs [m] (positive towards the +z magnet)."""
        return self._c @ self._eta

    def velocity(self) -> np.ndarray:
        """Velocities at the outputs [m/s]."""
        return self._c @ self._eta_dot

    def step(self, u: np.ndarray) -> np.ndarray:
        """Advance one dt with inputs u held (exact ZOH); returns the new outputs [m]."""
        u = np.asarray(u, dtype=float)
        if u.shape != (self.n_inputs,) or not np.all(np.isfinite(u)):
            raise ValueError(f'plant input must be {self.n_inputs} finite forces, got {u!r}')
        drive = u[self._input_of_mode]
        a, b = self._a, self._b
        eta = a[:, 0, 0] * self._eta + a[:, 0, 1] * self._eta_dot + b[:, 0] * drive
        self._eta_dot = a[:, 1, 0] * self._eta + a[:, 1, 1] * self._eta_dot + b[:, 1] * drive
        self._eta = eta
        return self.output()
