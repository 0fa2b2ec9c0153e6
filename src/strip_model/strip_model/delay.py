"""The one-sample computation delay in the sampled closed loop (ROS-free).

A DSP reads the gaps at t_k and writes the force at t_k+1: the force answering sample k
acts over [t_k+1, t_k+2] (the plant's ``computation_delay_samples`` 1).  Here the
sampled loop of the strip (exact ZOH at the scan time) with the line's channels (the
``dc_matched`` PPF of eq. 64 times K_PPF plus the backward-Euler integral of eq. 66, as
:class:`strip_model.control.ChannelController` computes them) is built with and without
that delay, to compare

* the equal-gain stability limit of the sampled loop (spectral radius 1): the PPF loop
  loses stability by a static divergence (eqs. 49-50), where one sample of delay costs
  no phase, so the limit should stay at K_crit = 1/lambda_max(g);
* the closed-loop amplitude ratios (closed / open loop) of the sensor displacements
  for a force at the eccentricity entry points, at chosen frequencies.

tests/core/test_delay.py checks both on a small model; docs/plant.md ("Computation
delay") gives the figures of the plant's model.
"""

from __future__ import annotations

import numpy as np

from .control import ppf_discrete


def _channel(k_ppf: float, k_int: float, omega_f: float, xi_f: float, dt: float):
    """State space (a, b, c, d) of one channel, w [m] -> force [N]: K_PPF p + integral.

    Filter states [p1, p2, w1] (p[k] = b1 w[k-1] - a1 p[k-1] - a2 p[k-2]), integral
    state I (I[k] = I[k-1] - K_int dt w[k])."""
    num, den = ppf_discrete(omega_f, xi_f, dt, 'dc_matched')
    b1, a1, a2 = num[1], den[1], den[2]
    # x = [p[k-1], p[k-2], w[k-1], I[k-1]]; p[k] = b1 w[k-1] - a1 p[k-1] - a2 p[k-2]
    a = np.array([[-a1, -a2, b1, 0.0],
                  [1.0, 0.0, 0.0, 0.0],
                  [0.0, 0.0, 0.0, 0.0],
                  [0.0, 0.0, 0.0, 1.0]])
    b = np.array([0.0, 0.0, 1.0, -k_int * dt])
    # force u[k] = K p[k] + I[k] = K (-a1 p1 - a2 p2 + b1 w1) + I + (-K_int dt) w[k]
    c = np.array([-k_ppf * a1, -k_ppf * a2, k_ppf * b1, 1.0])
    d = -k_int * dt
    if k_int == 0:  # no integral: its state would be a bare accumulator (eigenvalue 1)
        return a[:3, :3], b[:3], c[:3], 0.0
    return a, b, c, d


def closed_loop(ad, bu, c, k_ppf, k_int, omega_f, xi_f, dt, delay_samples=0):
    """(A, B_state_map) of the sampled loop: plant ZOH (ad, bu: actuator columns; c:
    displacements at the collocated sensors) with one channel per actuator; with
    ``delay_samples`` 1 the force computed at k is applied from k+1 (a held state).
    Returns the closed-loop matrix and the embedding of the plant state."""
    n = ad.shape[0]
    m = bu.shape[1]
    ac, bc, cc, dc = _channel(k_ppf, k_int, omega_f, xi_f, dt)
    nc = ac.shape[0]
    a_c = np.kron(np.eye(m), ac)
    b_c = np.kron(np.eye(m), bc[:, None])
    c_c = np.kron(np.eye(m), cc[None, :])
    d_c = dc * np.eye(m)
    # controller update from y[k] = c x[k]: xc+ = a_c xc + b_c y; u = c_c xc + d_c y
    if delay_samples == 0:
        top = np.hstack([ad + bu @ d_c @ c, bu @ c_c])
        bottom = np.hstack([b_c @ c, a_c])
        a_cl = np.vstack([top, bottom])
    elif delay_samples == 1:  # held force state h: x+ = ad x + bu h; h+ = u[k]
        a_cl = np.zeros((n + m * nc + m, n + m * nc + m))
        a_cl[:n, :n] = ad
        a_cl[:n, n + m * nc:] = bu
        a_cl[n:n + m * nc, :n] = b_c @ c
        a_cl[n:n + m * nc, n:n + m * nc] = a_c
        a_cl[n + m * nc:, :n] = d_c @ c
        a_cl[n + m * nc:, n:n + m * nc] = c_c
    else:
        raise ValueError(f'delay_samples must be 0 or 1, got {delay_samples!r}')
    embed = np.zeros((a_cl.shape[0], n))
    embed[:n, :n] = np.eye(n)
    return a_cl, embed


def spectral_radius(a: np.ndarray) -> float:
    return float(np.abs(np.linalg.eigvals(a)).max())


def sampled_k_crit(ad, bu, c, omega_f, xi_f, dt, delay_samples=0, k_int=0.0,
                   k_guess=2500.0, rtol=1e-6) -> float:
    """Largest equal K_PPF [N/m] with the sampled loop stable (spectral radius < 1)."""
    def unstable(k):
        a_cl, _ = closed_loop(ad, bu, c, k, k_int, omega_f, xi_f, dt, delay_samples)
        return spectral_radius(a_cl) >= 1.0
    if unstable(0.0):
        raise ValueError('the sampled loop is unstable without PPF gain')
    lo, hi = 0.0, 1.25 * k_guess
    while not unstable(hi):
        lo, hi = hi, 2 * hi
        if hi > 1e8:
            raise ValueError('no stability limit found below 1e8 N/m')
    if lo == 0.0 and not unstable(0.75 * k_guess):
        lo = 0.75 * k_guess
    while hi - lo > rtol * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if unstable(mid) else (mid, hi)
    return lo


def amplitude_ratios(ad, bu, be, c, k_ppf, k_int, omega_f, xi_f, dt, freqs_hz,
                     delay_samples=0) -> np.ndarray:
    """|closed loop| / |open loop| of the sensor displacements for the disturbance input
    ``be`` (n,) at each frequency [Hz]: (n_freqs, n_sensors)."""
    a_cl, embed = closed_loop(ad, bu, c, k_ppf, k_int, omega_f, xi_f, dt, delay_samples)
    c_cl = c @ embed.T
    b_cl = embed @ be
    out = []
    for f in np.atleast_1d(freqs_hz):
        z = np.exp(2j * np.pi * f * dt)
        y_cl = c_cl @ np.linalg.solve(z * np.eye(a_cl.shape[0]) - a_cl, b_cl)
        y_ol = c @ np.linalg.solve(z * np.eye(ad.shape[0]) - ad, be)
        out.append(np.abs(y_cl) / np.abs(y_ol))
    return np.array(out)


def delay_comparison(reduced, tension_n: float, dt: float, filter_hz: float = 5.0,
                     xi_f: float = 0.7, margin: float = 0.8, k_int: float = 5000.0,
                     freqs_hz=(5.0, 7.0, 10.0, 20.0), disturbance_input: int = 5) -> dict:
    """K_crit of the sampled loop with 0 and 1 sample of delay, and the closed-loop
    amplitude ratios at ``margin`` x K_crit (and ``k_int``) at each frequency, for the
    reduced model's block ``disturbance_input`` as the disturbance (the eccentricity)."""
    from .plant import DiscreteStripPlant
    from .stability import k_crit_equal
    plant = DiscreteStripPlant(reduced, tension_n, dt)
    nb, s2 = plant.bd.shape
    ad = np.zeros((nb * s2, nb * s2))
    for j in range(nb):
        ad[j * s2:(j + 1) * s2, j * s2:(j + 1) * s2] = plant.ad[j]
    bd = np.zeros((nb * s2, nb))
    for j in range(nb):
        bd[j * s2:(j + 1) * s2, j] = plant.bd[j]
    n_act = reduced.n_outputs
    bu, be, c = bd[:, :n_act], bd[:, disturbance_input], plant.c_disp
    omega_f = 2 * np.pi * filter_hz
    g = reduced.dc_gain(tension_n)[:, :n_act]
    k_dc = k_crit_equal(0.5 * (g + g.T))
    out = {'tension_n': tension_n, 'k_crit_dc_n_per_m': k_dc}
    for delay in (0, 1):
        k = sampled_k_crit(ad, bu, c, omega_f, xi_f, dt, delay, 0.0, k_dc)
        ratios = amplitude_ratios(ad, bu, be, c, margin * k_dc, k_int, omega_f, xi_f, dt,
                                  freqs_hz, delay)
        out[f'delay_{delay}'] = {'k_crit_sampled_n_per_m': k,
                                 'amplitude_ratio_max_sensor': dict(zip(
                                     [float(f) for f in freqs_hz],
                                     [float(r.max()) for r in ratios]))}
    r0 = out['delay_0']['amplitude_ratio_max_sensor']
    r1 = out['delay_1']['amplitude_ratio_max_sensor']
    out['amplitude_ratio_change_pct'] = {f: 100.0 * (r1[f] - r0[f]) / r0[f] for f in r0}
    out['k_crit_change_pct'] = 100.0 * (out['delay_1']['k_crit_sampled_n_per_m']
                                        - out['delay_0']['k_crit_sampled_n_per_m']) / \
        out['delay_0']['k_crit_sampled_n_per_m']
    return out
