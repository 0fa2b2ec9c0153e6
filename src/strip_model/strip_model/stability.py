"""DC gain matrix and PPF stability limit (paper section 3.3, eqs. 47-50).

For decentralized PPF with DC gain K_j per channel the closed loop is stable iff
det(I - g K) > 0 along the path from K = 0 (eq. 49), with g = C K(T)^-1 B (eq. 48).
For equal gains this is K < K_crit = 1 / lambda_max(g) (g is symmetric positive
definite for a collocated plant).  For unequal gains the test is
lambda_max(K^1/2 g K^1/2) < 1, the negative-imaginary small-gain condition at DC.
"""

from __future__ import annotations

import math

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


class NoStableGain(ValueError):
    """No PPF gain stabilizes the strip: it is statically unstable before any gain."""


def k_crit_with_negative_stiffness(k_crit_ideal: float, k_neg: float) -> float:
    """K_crit_true = K_crit - k_neg [N/m] with a negative stiffness k_neg at every actuator.

    An extra stiffness -k_neg at the actuators turns each eigenvalue lambda of g into
    lambda / (1 - k_neg lambda) (Woodbury), so 1/lambda_max moves by exactly -k_neg while
    k_neg < K_crit.  At k_neg >= K_crit, K(T) - k_neg B B^T has a non-positive eigenvalue:
    the strip is statically unstable and no gain helps (NoStableGain, with the reason).
    """
    if not math.isfinite(k_neg) or k_neg < 0:
        raise ValueError(f'negative stiffness must be finite and >= 0 N/m, got {k_neg!r}')
    if k_neg >= k_crit_ideal:
        raise NoStableGain(
            f'no stable gain: the negative stiffness {k_neg:.1f} N/m per actuator is at or '
            f'above K_crit = {k_crit_ideal:.1f} N/m, so the strip is statically unstable '
            'before any PPF gain (K - k B B^T has a non-positive eigenvalue)')
    return k_crit_ideal - k_neg


def k_crit_true(g: np.ndarray, k_neg_n_per_m) -> float:
    """Equal-gain K_crit [N/m] of the strip with a negative stiffness k_j [N/m] at each
    actuator (a magnet model, a per-actuator plant mismatch): 1/lambda_max of
    (g^-1 - diag(k))^-1.

    The strip is statically stable before any gain only while g^-1 - diag(k) (its
    stiffness seen at the actuators, the Schur complement of K - B k B^T) is positive
    definite, i.e. lambda_max(g^1/2 k g^1/2) < 1; otherwise the modified DC gain has a
    non-positive eigenvalue, which :func:`k_crit_equal` would skip and report another
    mode's limit: NoStableGain instead, with the reason.  With the same k at every
    actuator this is exactly :func:`k_crit_with_negative_stiffness`.
    """
    g = 0.5 * (np.asarray(g, dtype=float) + np.asarray(g, dtype=float).T)
    k = np.broadcast_to(np.asarray(k_neg_n_per_m, dtype=float), (g.shape[0],))
    if not np.all(np.isfinite(k)):
        raise ValueError(f'negative stiffness must be finite [N/m], got {k.tolist()}')
    if np.any(k > 0):  # (a negative entry is an extra positive stiffness)
        w, v = np.linalg.eigh(g)
        if w.min() <= 0:
            raise ValueError('g must be positive definite (a compliance)')
        root = (v * np.sqrt(w)) @ v.T  # g^1/2
        static = float(np.linalg.eigvalsh(root @ (k[:, None] * root)).max())
        if static >= 1.0:
            raise NoStableGain(
                f'no stable gain: the negative stiffness {np.round(k, 1).tolist()} N/m at '
                f'the actuators makes the strip statically unstable before any PPF gain '
                f'(lambda_max(g^1/2 k g^1/2) = {static:.4f} >= 1: K - k B B^T has a '
                'non-positive eigenvalue)')
    return k_crit_equal(with_negative_stiffness(g, k))


def k_crit(model: StripFEModel, tension_n: float,
           extra_stiffness_n_per_m: float = 0.0) -> float:
    """K_crit(T) [N/m] for equal gains, from the FE model at tension T [N].

    A negative ``extra_stiffness_n_per_m`` (magnets) goes through
    :func:`k_crit_with_negative_stiffness`: NoStableGain when it reaches K_crit.
    """
    if extra_stiffness_n_per_m < 0:
        return k_crit_with_negative_stiffness(k_crit_equal(dc_gain(model, tension_n)),
                                              -extra_stiffness_n_per_m)
    return k_crit_equal(dc_gain(model, tension_n, extra_stiffness_n_per_m))
