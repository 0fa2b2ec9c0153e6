"""DC gain matrix and PPF stability limit (paper section 3.3, eqs. 47-50).

For decentralized PPF with DC gain K_j per channel the closed loop is stable iff
det(I - g K) > 0 along the path from K = 0 (eq. 49), with g = C K(T)^-1 B (eq. 48).
For equal gains this is K < K_crit = 1 / lambda_max(g) (g is symmetric positive
definite for a collocated plant).  For unequal gains the test is
lambda_max(K^1/2 g K^1/2) < 1, the negative-imaginary small-gain condition at DC.
"""

from __future__ import annotations

import numpy as np

from .fem import StripFEModel
from .params import validate_tension


def dc_gain(model: StripFEModel, tension_n: float, extra_stiffness_n_per_m: float = 0.0,
            factor=None) -> np.ndarray:
    """DC compliance matrix g(T) = C K(T)^-1 B [m/N], shape (n_act, n_act) (eq. 48).

    ``extra_stiffness_n_per_m`` adds a stiffness at every actuator point (negative for
    the biased electromagnets' negative stiffness).  ``factor`` may pass a ready LU.
    """
    tension_n = validate_tension(tension_n)
    lu = factor if factor is not None else model.factorize(tension_n)
    g = model.outputs @ lu.solve(model.inputs)
    g = 0.5 * (g + g.T)
    if extra_stiffness_n_per_m:
        # Woodbury: C (K + k B C)^-1 B = g (I + k g)^-1
        n = g.shape[0]
        g = np.linalg.solve(np.eye(n) + extra_stiffness_n_per_m * g.T, g.T).T
        g = 0.5 * (g + g.T)
    return g


def with_negative_stiffness(g: np.ndarray, k_neg_n_per_m) -> np.ndarray:
    """DC gain [m/N] with a negative stiffness k_j [N/m] at each actuator: (g^-1 - k)^-1.

    Computed as (I - g diag(k))^-1 g (Woodbury, no inverse of g); a scalar k applies to
    every actuator.  Symmetric for a symmetric g.
    """
    g = np.asarray(g, dtype=float)
    k = np.broadcast_to(np.asarray(k_neg_n_per_m, dtype=float), (g.shape[0],))
    if not np.all(np.isfinite(k)):
        raise ValueError(f'negative stiffness must be finite, got {k.tolist()}')
    out = np.linalg.solve(np.eye(g.shape[0]) - g * k[None, :], g)
    return 0.5 * (out + out.T)


def k_crit_equal(g: np.ndarray) -> float:
    """Equal-gain stability limit K_crit = 1/lambda_max(g) [N/m] (eqs. 49-50).

    The smallest positive K with det(I - K g) = 0.  Raises ValueError when g has no
    positive eigenvalue (no finite limit).
    """
    g = np.asarray(g, dtype=float)
    if g.ndim != 2 or g.shape[0] != g.shape[1] or not np.all(np.isfinite(g)):
        raise ValueError('g must be a finite square matrix')
    eig = np.linalg.eigvals(g)
    real_pos = eig.real[(np.abs(eig.imag) <= 1e-12 * np.abs(eig).max()) & (eig.real > 0)]
    if real_pos.size == 0:
        raise ValueError('g has no positive real eigenvalue: no finite gain limit')
    return float(1.0 / real_pos.max())


def det_polynomial(g: np.ndarray) -> np.ndarray:
    """Coefficients alpha_1..alpha_n of det(I - K g) = 1 - sum_k alpha_k K^k (eq. 50)."""
    # det(I - K g) = prod(1 - K lambda_i); np.poly gives prod(x - lambda_i) coefficients.
    c = np.poly(np.asarray(g, dtype=float))  # x^n + c1 x^(n-1) + ... + cn
    n = len(c) - 1
    # prod(1 - K l) = K^n prod(1/K - l) = sum_k c_k K^k ; alpha_k = -c_k
    return np.real(-c[1:n + 1])


def det_margin(g: np.ndarray, gains) -> float:
    """det(I - g K) for a gain vector K [N/m] (eq. 49)."""
    g = np.asarray(g, dtype=float)
    k = np.broadcast_to(np.asarray(gains, dtype=float), (g.shape[0],))
    return float(np.linalg.det(np.eye(g.shape[0]) - g * k[None, :]))


def loop_gain(g: np.ndarray, gains) -> float:
    """lambda_max(K^1/2 g K^1/2) for nonnegative gains; the loop is stable iff < 1."""
    g = np.asarray(g, dtype=float)
    k = np.broadcast_to(np.asarray(gains, dtype=float), (g.shape[0],))
    if np.any(k < 0) or not np.all(np.isfinite(k)):
        raise ValueError(f'gains must be finite and nonnegative, got {k.tolist()}')
    s = np.sqrt(k)
    return float(np.linalg.eigvalsh(0.5 * (g + g.T) * np.outer(s, s)).max())


def is_stable(g: np.ndarray, gains) -> bool:
    """True when decentralized PPF with these DC gains [N/m] is stable (eq. 49)."""
    return loop_gain(g, gains) < 1.0


def k_crit(model: StripFEModel, tension_n: float,
           extra_stiffness_n_per_m: float = 0.0) -> float:
    """K_crit(T) [N/m] for equal gains, from the FE model at tension T [N]."""
    return k_crit_equal(dc_gain(model, tension_n, extra_stiffness_n_per_m))
