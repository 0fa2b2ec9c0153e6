"""Part 2: compliance of the full and the reduced model, input 1 to outputs 1-5 (Figs. 6, 8).

Full model: H(jw) = C (K (1 + j w beta) - w^2 M)^-1 B (eq. 7 with D = beta K).  Because
the damping is stiffness-proportional, the complete set of undamped modes diagonalizes it
exactly, so one dense eigen-decomposition (about 2.5 s) gives H at any number of
frequencies; it equals ``krylov.full_frequency_response`` (a sparse LU per frequency,
about 80 ms each) to round-off, which the tests check.  Reduced model: eq. (20), q = 16
vectors per input.
"""

from __future__ import annotations

import functools

import numpy as np
import scipy.linalg as sla

from ..krylov import DEFAULT_BETA
from ..params import StripParameters
from . import context


@functools.lru_cache(maxsize=2)
def full_modal_basis(params: StripParameters, tension_n: float):
    """All undamped modes of the FE model: (omega^2 [1/s^2], C Phi (n_out x n_dof)).

    Phi is M-orthonormal; with C = B^T the input participations are the same rows.
    """
    fe = context.model(params)
    lower = np.linalg.cholesky(fe.mass.toarray())
    half = sla.solve_triangular(lower, fe.stiffness(tension_n).toarray(), lower=True,
                                check_finite=False)
    sym = sla.solve_triangular(lower, half.T, lower=True, check_finite=False)
    sym = 0.5 * (sym + sym.T)
    lam, psi = sla.eigh(sym, driver='evr', check_finite=False)
    c_phi = sla.solve_triangular(lower, fe.outputs.T, lower=True).T @ psi
    return lam, c_phi


def full_response(params: StripParameters, freqs_hz, tension_n: float,
                  beta: float = DEFAULT_BETA, inputs=None) -> np.ndarray:
    """Full-order H(j 2 pi f) [m/N], shape (n_freq, 5, n_in) (eq. 7), exact modal sum."""
    lam, c_phi = full_modal_basis(params, tension_n)
    cols = c_phi if inputs is None else c_phi[list(inputs)]
    w = 2 * np.pi * np.asarray(freqs_hz, dtype=float)
    out = np.empty((w.size, c_phi.shape[0], cols.shape[0]), dtype=complex)
    for i, wi in enumerate(w):
        modal = 1.0 / (lam * (1 + 1j * wi * beta) - wi * wi)
        out[i] = (c_phi * modal) @ cols.T
    return out


def reduced_column(red, freqs_hz, tension_n: float, j: int) -> np.ndarray:
    """Column j of the reduced G(j 2 pi f) [m/N] (eq. 20): block j alone, (n_freq, 5)."""
    m, k = red.masses[j], red.stiffness(j, tension_n)
    d = red.damping(j, tension_n)
    out = np.empty((len(freqs_hz), red.n_outputs), dtype=complex)
    for i, f in enumerate(freqs_hz):
        s = 2j * np.pi * f
        out[i] = red.outputs[j] @ np.linalg.solve(m * s * s + d * s + k, red.inputs[j])
    return out


def run(params: StripParameters = StripParameters(), tension_kgf: float = 600.0,
        f_max_hz: float = 50.0, n_freq: int = 1001, input_index: int = 0, q: int = 16,
        beta: float = DEFAULT_BETA, progress: bool = False) -> dict:
    """|H_i1| of full and reduced models on 0..f_max [Hz], and their largest deviation."""
    if not np.isfinite(f_max_hz) or not 0 < f_max_hz <= 500:
        raise ValueError(f'f_max must be in (0, 500] Hz, got {f_max_hz!r}')
    if not 10 <= n_freq <= 20001:
        raise ValueError(f'n_freq must be from 10 to 20001, got {n_freq}')
    if not 0 <= input_index < params.n_actuators:
        raise ValueError(f'input must be from 1 to {params.n_actuators}, got {input_index + 1}')
    t = context.tension_n(tension_kgf)
    freqs = np.linspace(0.0, f_max_hz, n_freq)
    full = full_response(params, freqs, t, beta, inputs=[input_index])[:, :, 0]
    red = context.reduced(params, t, q=q, beta=beta)
    h_red = reduced_column(red, freqs, t, input_index)
    db_full = 20 * np.log10(np.abs(full))
    db_red = 20 * np.log10(np.abs(h_red))
    dev = np.abs(db_red - db_full)
    i_f, i_o = np.unravel_index(np.argmax(dev), dev.shape)
    # Deviation away from anti-resonance notches (|H| within 20 dB of the channel's peak).
    near_peak = db_full > (db_full.max(axis=0)[None, :] - 20.0)
    dev_peak = np.where(near_peak, dev, 0.0)
    j_f, j_o = np.unravel_index(np.argmax(dev_peak), dev.shape)
    worst = dev.max(axis=1)
    bad = np.nonzero(worst > 1.0)[0]
    within_1db_hz = float(freqs[bad[0] - 1]) if bad.size and bad[0] > 0 else (
        float(freqs[-1]) if not bad.size else 0.0)
    q_check = []
    for qq in sorted({q // 2, q, int(1.5 * q), 2 * q}):
        if qq < 1:
            continue
        rq = context.reduced(params, t, q=qq, beta=beta)
        hq = reduced_column(rq, freqs, t, input_index)
        dq = np.abs(20 * np.log10(np.abs(hq)) - db_full)
        q_check.append({'q': qq, 'max_deviation_db': float(dq.max()),
                        'max_deviation_below_30_hz_db': float(dq[freqs <= 30.0].max())})
    return {
        'within_1_db_up_to_hz': within_1db_hz,
        'max_deviation_below_30_hz_db': float(dev[freqs <= 30.0].max()),
        'q_sensitivity': q_check,
        'tension_kgf': float(tension_kgf), 'input': input_index + 1, 'q': q, 'beta_s': beta,
        'reduced_order': red.order, 'full_dof': context.model(params).n_dof,
        'freqs_hz': freqs.tolist(),
        'full_db': db_full.T.tolist(), 'reduced_db': db_red.T.tolist(),
        'max_deviation_db': float(dev[i_f, i_o]),
        'max_deviation_at_hz': float(freqs[i_f]), 'max_deviation_output': int(i_o) + 1,
        'max_deviation_near_peaks_db': float(dev_peak[j_f, j_o]),
        'max_deviation_near_peaks_at_hz': float(freqs[j_f]),
        'max_deviation_near_peaks_output': int(j_o) + 1,
        'dc_gain_full_m_per_n': np.abs(full[0]).tolist(),
        'dc_gain_reduced_m_per_n': np.abs(h_red[0]).tolist(),
    }


def summary(result: dict) -> dict:
    return {k: v for k, v in result.items() if k not in ('freqs_hz', 'full_db', 'reduced_db')}
