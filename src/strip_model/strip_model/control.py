"""Discrete PPF and integral (flatness) controllers (paper section 5.1, eqs. 64-66).

Continuous forms (eqs. 23, 51): H_PPF(s) = w_f^2 / (s^2 + 2 xi_f w_f s + w_f^2) (DC gain 1,
force u = K_PPF p), C(s) = -K_int / s.

Discrete PPF, eq. (64): H(z) = b1 z^-1 / (1 + P z^-1 + Q z^-2) with the poles of eq. (65),
P = -2 e^{-xi w T} cos(w_d T), Q = e^{-2 xi w T}, w_d = w_f sqrt(1 - xi^2): these are the
exact (impulse-invariant / ZOH) images of the continuous poles.  The printed numerator
K_PPF,D = K_PPF w_f Q sin(w_d T) / sqrt(1 - xi^2) is not dimensionless and does not give
the continuous DC gain: impulse invariance gives b1 = T w_f sqrt(Q) sin(w_d T)/sqrt(1-xi^2)
(a factor T and sqrt(Q), not Q), and that is only approximately DC-exact.  We use
b1 = 1 + P + Q, which makes H(1) = 1 exactly, as the continuous filter.  At T = 1 ms,
w_f = 2 pi 5 rad/s the printed formula gives a DC gain of about 978 instead of 1.

Discrete integral, eq. (66) printed as -K_int T / (1 + z^-1): its pole is at z = -1 (an
oscillator at the Nyquist frequency), not at z = 1.  The integrator is
-K_int T / (1 - z^-1) (backward Euler); trapezoidal is also offered.
"""

from __future__ import annotations

import numpy as np

PPF_FORMS = ('dc_matched', 'zoh', 'impulse_invariant', 'paper_eq65')
INTEGRAL_FORMS = ('backward_euler', 'trapezoid', 'paper_eq66')


def _check(omega_f: float, xi_f: float, dt: float) -> None:
    if not np.isfinite(omega_f) or omega_f <= 0:
        raise ValueError(f'filter frequency omega_f must be positive [rad/s], got {omega_f!r}')
    if not np.isfinite(xi_f) or not 0 < xi_f < 1:
        raise ValueError(f'filter damping xi_f must be in (0, 1), got {xi_f!r}')
    if not np.isfinite(dt) or dt <= 0:
        raise ValueError(f'scan time dt must be positive [s], got {dt!r}')


def ppf_poles(omega_f: float, xi_f: float, dt: float) -> tuple[float, float]:
    """(P, Q) of eq. (65): denominator 1 + P z^-1 + Q z^-2 of the discrete PPF filter."""
    _check(omega_f, xi_f, dt)
    wd = omega_f * np.sqrt(1 - xi_f ** 2)
    decay = np.exp(-xi_f * omega_f * dt)
    return float(-2 * decay * np.cos(wd * dt)), float(decay * decay)


def ppf_discrete(omega_f: float, xi_f: float, dt: float, form: str = 'dc_matched'):
    """Discrete PPF filter p/y as (num, den) in powers of z^-1 (eqs. 64-65), unit gain.

    Multiply the output by K_PPF for the force.  ``form``: ``dc_matched`` (the
    controller's, H(1) = 1), ``zoh`` (exact ZOH, two numerator terms),
    ``impulse_invariant``, ``paper_eq65`` (the printed numerator, for comparison).
    """
    p, q = ppf_poles(omega_f, xi_f, dt)
    den = np.array([1.0, p, q])
    root = np.sqrt(1 - xi_f ** 2)
    wd = omega_f * root
    if form == 'dc_matched':
        return np.array([0.0, 1.0 + p + q, 0.0]), den
    if form == 'impulse_invariant':
        return np.array([0.0, dt * omega_f * np.sqrt(q) * np.sin(wd * dt) / root, 0.0]), den
    if form == 'paper_eq65':
        return np.array([0.0, omega_f * q * np.sin(wd * dt) / root, 0.0]), den
    if form == 'zoh':
        from scipy.signal import cont2discrete
        num_d, den_d, _ = cont2discrete(([omega_f ** 2], [1.0, 2 * xi_f * omega_f,
                                                          omega_f ** 2]), dt, method='zoh')
        num_d = np.ravel(num_d)
        return np.pad(num_d, (0, 3 - num_d.size))[-3:] / den_d[0], np.asarray(den_d) / den_d[0]
    raise ValueError(f'unknown PPF form {form!r}; choose one of {PPF_FORMS}')


def integral_discrete(k_int: float, dt: float, form: str = 'backward_euler'):
    """Discrete integral controller u_int/y as (num, den) in z^-1 (eq. 66), sign included."""
    if not np.isfinite(k_int) or k_int < 0:
        raise ValueError(f'k_int must be finite and nonnegative, got {k_int!r}')
    if not np.isfinite(dt) or dt <= 0:
        raise ValueError(f'scan time dt must be positive [s], got {dt!r}')
    if form == 'backward_euler':
        return np.array([-k_int * dt, 0.0]), np.array([1.0, -1.0])
    if form == 'trapezoid':
        return np.array([-k_int * dt / 2, -k_int * dt / 2]), np.array([1.0, -1.0])
    if form == 'paper_eq66':
        return np.array([-k_int * dt, 0.0]), np.array([1.0, 1.0])
    raise ValueError(f'unknown integral form {form!r}; choose one of {INTEGRAL_FORMS}')


def discrete_response(num, den, freqs_hz, dt: float) -> np.ndarray:
    """Frequency response of num(z^-1)/den(z^-1) at z = exp(j 2 pi f dt)."""
    zinv = np.exp(-2j * np.pi * np.asarray(freqs_hz, dtype=float) * dt)
    return np.polyval(np.asarray(num)[::-1], zinv) / np.polyval(np.asarray(den)[::-1], zinv)


def ppf_continuous_response(omega_f: float, xi_f: float, freqs_hz) -> np.ndarray:
    """Continuous PPF filter response w_f^2 / (s^2 + 2 xi w_f s + w_f^2) (eq. 23)."""
    s = 2j * np.pi * np.asarray(freqs_hz, dtype=float)
    return omega_f ** 2 / (s * s + 2 * xi_f * omega_f * s + omega_f ** 2)
