"""Shared setup of the analyses: the FE model, cached reductions, closed-loop assembly.

The closed loop of eq. (59): reduced strip x = [z; z'] (krylov.reduce at the tension,
q = 16 per input, Rayleigh beta = 0.001), five decentralized PPF filters
p'' + 2 xi_f w_f p' + w_f^2 p = w_f^2 y (eq. 28), integrators u_int' = -K_int y (eq. 52)
and u = K_PPF p + u_int (eq. 53 with positive PPF feedback).  Units SI: y [m], u [N],
K_PPF [N/m], K_int [N/(m s)].
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from ..fem import build_fe_model
from ..krylov import DEFAULT_BETA, DEFAULT_Q, reduce
from ..params import StripParameters, kgf_to_n, validate_tension
from ..summary import paper_data

PAPER_TENSIONS_KGF = (600.0, 800.0, 1300.0)
XI_F = 0.7
"""PPF filter damping ratio used throughout the paper (section 3.1)."""

KINT_UNIT_SCALE = {'si': 1.0, 'mm': 1000.0}
"""Factor from a K_int value to N/(m s): 'si' reads K_int in N/(m s) (y in m),
'mm' in N/(mm s) (y in mm, as a DSP working in mm would)."""


@functools.lru_cache(maxsize=1)
def paper() -> dict:
    """The paper's numbers (strip_model/data/paper-data.json)."""
    return paper_data()


def tension_n(tension_kgf: float) -> float:
    """kgf -> N, validated (ValueError names the bad value)."""
    try:
        value = float(tension_kgf)
    except (TypeError, ValueError):
        raise ValueError(f'tension must be a number in kgf, got {tension_kgf!r}') from None
    if not np.isfinite(value) or value <= 0:
        raise ValueError(f'tension must be a positive number of kgf, got {tension_kgf!r}')
    return validate_tension(kgf_to_n(value))


@functools.lru_cache(maxsize=8)
def model(params: StripParameters = StripParameters()):
    """The FE model (cached by the core as well)."""
    return build_fe_model(params)


@functools.lru_cache(maxsize=16)
def reduced(params: StripParameters, tension_n_: float, q: int = DEFAULT_Q,
            beta: float = DEFAULT_BETA, uniform_disturbance: bool = False):
    """Krylov reduction at one tension [N] (eq. 18); optionally with a 6th input, a
    uniform pressure of 1 N total over the span (distributed disturbance)."""
    fe = model(params)
    extra = None
    if uniform_disturbance:
        area = params.width_m * params.length_m
        extra = {'uniform_pressure': fe.load_vector(lambda x, y: np.full_like(x, 1.0 / area))}
    return reduce(fe, tension_n_, q=q, extra_inputs=extra, rayleigh_beta=beta)


@dataclass(frozen=True)
class ClosedLoop:
    """State-space matrices of the strip with PPF and integral control (eq. 59).

    State [x (plant, n), p (5), p' (5), u_int (5, only when K_int > 0)].  ``a`` is the
    closed-loop matrix, ``b_dist`` maps a disturbance force [N] to the state derivative,
    ``c`` gives the five sensor displacements [m].
    """

    a: np.ndarray
    b_dist: np.ndarray
    c: np.ndarray
    n_plant: int


def plant_matrices(red, tension_n_: float):
    """(A, B, C) of the reduced strip at tension T [N] (eqs. 17, 59) in scaled modal form.

    Each block j of eq. (17) is diagonalized by its own undamped modes (K_r,j phi =
    w^2 M_r,j phi, M-normalized); Rayleigh damping D_r,j = beta K_r,j keeps them
    uncoupled, so this is an exact similarity transform of ``red.state_space``.  The
    state per mode is [w eta, eta'], which keeps the entries of A of order w instead of
    w^2: ``numpy.linalg.eigvals`` of the closed loop then takes ~15 ms instead of ~1 s.
    B has all inputs of ``red`` (actuators first), C gives the 5 displacements [m].
    """
    import scipy.linalg as sla

    omegas, b_rows, c_cols = [], [], []
    for j in range(red.n_inputs):
        w2, phi = sla.eigh(red.stiffness(j, tension_n_), red.masses[j])
        if np.any(w2 <= 0):
            raise ValueError(f'reduced block {j + 1} is not positive definite at '
                             f'T = {tension_n_:g} N')
        w = np.sqrt(w2)
        omegas.append(w)
        b_full = np.zeros((w.size, red.n_inputs))
        b_full[:, j] = phi.T @ red.inputs[j]
        b_rows.append(b_full)
        c_cols.append((red.outputs[j] @ phi) / w[None, :])
    w = np.concatenate(omegas)
    n = w.size
    damp = red.rayleigh_alpha + red.rayleigh_beta * w * w
    a = np.zeros((2 * n, 2 * n))
    a[:n, n:] = np.diag(w)
    a[n:, :n] = -np.diag(w)
    a[n:, n:] = -np.diag(damp)
    b = np.vstack([np.zeros((n, red.n_inputs)), np.vstack(b_rows)])
    c = np.hstack([np.hstack(c_cols), np.zeros((c_cols[0].shape[0], n))])
    return a, b, c


def closed_loop(a, b, c, k_ppf: float, omega_f: float, k_int_si: float = 0.0,
                xi_f: float = XI_F, n_act: int = 5, b_dist=None, ppf_sign: float = 1.0,
                integral_sign: float = -1.0) -> ClosedLoop:
    """Assemble eq. (59): equal K_PPF [N/m], w_f [rad/s], K_int [N/(m s)] on 5 channels.

    u = ppf_sign K_PPF p + u_int, u_int' = integral_sign K_int y (the paper: +1, -1).
    ``b`` must have the actuators as its first n_act columns.  With K_int = 0 the
    integrator states are left out (they would only add five eigenvalues at 0).
    """
    n = a.shape[0]
    bu = b[:, :n_act]
    with_int = k_int_si > 0
    size = n + 2 * n_act + (n_act if with_int else 0)
    acl = np.zeros((size, size))
    ip, iv, ii = n, n + n_act, n + 2 * n_act
    eye = np.eye(n_act)
    acl[:n, :n] = a
    acl[:n, ip:iv] = bu * (ppf_sign * k_ppf)
    acl[ip:iv, iv:ii] = eye
    acl[iv:ii, :n] = omega_f ** 2 * c
    acl[iv:ii, ip:iv] = -omega_f ** 2 * eye
    acl[iv:ii, iv:ii] = -2 * xi_f * omega_f * eye
    if with_int:
        acl[:n, ii:] = bu
        acl[ii:, :n] = integral_sign * k_int_si * c
    bd = np.zeros((size, 0 if b_dist is None else b_dist.shape[1]))
    if b_dist is not None:
        bd[:n] = b_dist
    cc = np.zeros((c.shape[0], size))
    cc[:, :n] = c
    return ClosedLoop(acl, bd, cc, n)


def max_real_eig(acl: np.ndarray) -> float:
    """Largest real part of the closed-loop eigenvalues [1/s] (eq. 61)."""
    return float(np.linalg.eigvals(acl).real.max())


def crossing_gain(a, b, c, omega_f: float, k_int_si: float, k_guess: float,
                  xi_f: float = XI_F, xtol: float = 1e-6, scan: int = 4,
                  ppf_sign: float = 1.0) -> float:
    """K_PPF [N/m] where the first closed-loop root crosses into the right half plane.

    Checks stability at ``scan`` gains up to 0.98 k_guess, brackets the crossing in
    [0.98, 1.02] k_guess (else scans up to 3 k_guess for the first unstable gain), then
    solves max Re eig(A_cl(K)) = 0 by Brent's method to ``xtol`` [N/m].  Raises
    ValueError when the loop is unstable at K = 0 or stays stable up to 3 k_guess.
    """
    from scipy.optimize import brentq

    def margin(k):
        return max_real_eig(closed_loop(a, b, c, k, omega_f, k_int_si, xi_f,
                                        ppf_sign=ppf_sign).a)

    lo, hi = 0.98 * k_guess, 1.02 * k_guess
    for k in np.linspace(0.0, lo, scan):
        if margin(k) >= 0.0:
            if k == 0.0:
                raise ValueError('closed loop already unstable at K_PPF = 0: the integral '
                                 f'loop alone is unstable at K_int = {k_int_si:g} N/(m s); '
                                 'lower K_int')
            lo, hi = 0.0, k
            break
    else:
        if margin(hi) < 0.0:
            grid = np.linspace(hi, 3 * k_guess, 25)
            for k in grid[1:]:
                if margin(k) >= 0.0:
                    hi = k
                    break
                lo = k
            else:
                raise ValueError(f'closed loop still stable at K_PPF = {3 * k_guess:g} N/m')
    if lo == 0.0:  # the instability came early: find the first unstable scan gain
        grid = np.linspace(0.0, hi, 25)
        for k in grid[1:]:
            if margin(k) >= 0.0:
                hi = k
                break
            lo = k
    return float(brentq(margin, lo, hi, xtol=xtol, rtol=1e-14))


def progress(iterable, enabled: bool, desc: str, total=None):
    """tqdm progress bar on stderr for long sweeps (off when not enabled)."""
    if not enabled:
        return iterable
    from tqdm import tqdm
    return tqdm(iterable, desc=desc, total=total, leave=False, dynamic_ncols=True)


def set_blas_threads(n: int):
    """Limit the BLAS libraries loaded by numpy and scipy to ``n`` threads (threadpoolctl).

    The analyses solve many small (~175 x 175) eigenproblems; a multi-threaded OpenBLAS
    spin-waits for busy cores, which on a loaded 2-core machine made the root locus take
    69 s instead of 5 s single-threaded (measured).  Returns the limiter; pass it to
    :func:`restore_blas_threads` to go back to the previous counts.
    """
    from threadpoolctl import threadpool_limits
    return threadpool_limits(limits=int(n), user_api='blas')


def restore_blas_threads(previous) -> None:
    """Undo :func:`set_blas_threads`."""
    previous.restore_original_limits()
