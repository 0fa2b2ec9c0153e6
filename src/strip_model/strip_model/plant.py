"""Discrete-time plant of the reduced strip for simulation (exact ZOH discretization).

x[k+1] = Ad(T) x[k] + Bd(T) u[k],  y[k] = C x[k],  with u held constant over a step.
The state x = [z; z'] is in the reduced coordinates of a basis shared by all tensions,
so a tension change swaps (Ad, Bd) and keeps the strip's state: no jump.  Matrices are
recomputed when the tension moves by more than ``tension_rtol`` (relative) and cached
on that grid, so a ramp costs one matrix exponential per grid cell.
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
    """Steps the reduced strip at a fixed dt [s]; inputs in the model's input order [N]."""

    def __init__(self, reduced: ReducedStripModel, tension_n: float, dt: float,
                 tension_rtol: float = 2e-3, cache_size: int = 256):
        self.reduced = reduced
        self.dt = float(dt)
        self.tension_rtol = float(tension_rtol)
        self._cache: dict[int, tuple] = {}
        self._cache_size = cache_size
        _, _, _, _, self.c_disp = reduced.second_order(validate_tension(tension_n))
        self.n_q = self.c_disp.shape[1]
        self.state = np.zeros(2 * self.n_q)
        self.tension_n = None
        self.set_tension(tension_n)

    @property
    def n_inputs(self) -> int:
        return self.reduced.n_inputs

    def _key(self, tension_n: float) -> int:
        return int(round(np.log(tension_n) / np.log1p(self.tension_rtol)))

    def set_tension(self, tension_n: float) -> None:
        """Follow a new line tension [N]; the state is kept (eq. 17 with K_r(T))."""
        tension_n = validate_tension(tension_n)
        key = self._key(tension_n)
        if key not in self._cache:
            grid_t = np.exp(key * np.log1p(self.tension_rtol))
            a, b, _ = self.reduced.state_space(grid_t)
            if len(self._cache) >= self._cache_size:
                self._cache.pop(next(iter(self._cache)))
            self._cache[key] = zoh_discretize(a, b, self.dt)
        self.ad, self.bd = self._cache[key]
        self.tension_n = tension_n

    def reset(self, state: np.ndarray | None = None) -> None:
        self.state = np.zeros(2 * self.n_q) if state is None else np.array(state, dtype=float)

    def output(self) -> np.ndarray:
        """Displacements at the outputs [m] (positive towards the +z magnet)."""
        return self.c_disp @ self.state[:self.n_q]

    def velocity(self) -> np.ndarray:
        return self.c_disp @ self.state[self.n_q:]

    def step(self, u: np.ndarray) -> np.ndarray:
        """Advance one dt with inputs u held (ZOH); returns the new outputs [m]."""
        u = np.asarray(u, dtype=float)
        if u.shape != (self.n_inputs,) or not np.all(np.isfinite(u)):
            raise ValueError(f'plant input must be {self.n_inputs} finite forces, got {u!r}')
        self.state = self.ad @ self.state + self.bd @ u
        return self.output()
