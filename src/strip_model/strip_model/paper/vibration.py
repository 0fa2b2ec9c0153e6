"""Part 6: vibration magnitude against K_PPF / K_crit under the 5 Hz disturbance (Fig. 14).

Disturbance F_d = sin(2 pi f_d t) [N] (eq. 63), f_d = 5 Hz.  The paper does not say where
it enters; three entries are computed:

* ``all``: 1 N at each of the five actuator points, in phase (the inputs of eq. 19);
* ``actuator_1``: 1 N at actuator 1 (at the edge) only;
* ``uniform``: a uniform pressure over the whole span, 1 N in total (a distributed load,
  an extra Krylov input).

"Magnitude of vibration" is the steady-state displacement amplitude at the sensors, the
largest of the five channels [m].  Continuous closed loop of eq. (59) (PPF only by
default, as section 4.3), frequency response at f_d.  A time simulation (ZOH plant at dt,
discrete PPF of eq. 64 in its DC-matched form, ``control.ChannelController``) checks a few
points; its amplitude is fitted over the last whole periods once the slowest closed-loop
pole has decayed.
"""

from __future__ import annotations

import numpy as np

from ..control import ChannelController, ChannelSettings
from ..params import StripParameters
from ..plant import DiscreteStripPlant
from ..stability import k_crit_equal
from . import context

ENTRIES = ('all', 'actuator_1', 'uniform')
DEFAULT_FILTERS_HZ = (1.0, 5.0, 10.0, 20.0)
DEFAULT_CHECKS = ((5.0, 0.5), (20.0, 0.25), (10.0, 0.75))


def _entry_matrix(b: np.ndarray, n_act: int) -> np.ndarray:
    """Columns of the disturbance input for ENTRIES (b has the 5 actuators, then uniform)."""
    return np.column_stack([b[:, :n_act] @ np.ones(n_act), b[:, 0], b[:, n_act]])


def _entry_force(entry: str, n_act: int) -> np.ndarray:
    """Unit disturbance on the reduced model's inputs (5 actuators + uniform)."""
    u = np.zeros(n_act + 1)
    if entry == 'all':
        u[:n_act] = 1.0
    elif entry == 'actuator_1':
        u[0] = 1.0
    else:
        u[n_act] = 1.0
    return u


def _plant(params, tension_kgf):
    t = context.tension_n(tension_kgf)
    red = context.reduced(params, t, uniform_disturbance=True)
    a, b, c = context.plant_matrices(red, t)
    n_act = params.n_actuators
    kc = k_crit_equal(red.dc_gain(t)[:, :n_act])
    return t, red, a, b, c, kc


def amplitude(a, b, c, k_ppf, omega_f, f_d_hz, k_int_si=0.0, n_act=5) -> np.ndarray:
    """Steady-state sensor amplitudes [m] for a unit sine at f_d [Hz]: (5, len(ENTRIES))."""
    loop = context.closed_loop(a, b, c, k_ppf, omega_f, k_int_si, n_act=n_act,
                               b_dist=_entry_matrix(b, n_act))
    s = 2j * np.pi * f_d_hz
    x = np.linalg.solve(s * np.eye(loop.a.shape[0]) - loop.a, loop.b_dist)
    return np.abs(loop.c @ x)


def io_decay(loop: context.ClosedLoop, rel_floor: float = 1e-8) -> float:
    """Slowest decay rate [1/s] among closed-loop modes that the disturbance reaches and
    the sensors see (relative residue above rel_floor).

    The block form of eq. (17) holds one copy of each strip mode per input block; the
    copies no input combination reaches keep their open-loop eigenvalues (the slowest,
    about 1/s, are first-mode copies) but never show in the response.
    """
    lam, vec = np.linalg.eig(loop.a)
    left = np.linalg.inv(vec)
    residue = (np.abs(loop.c @ vec).max(axis=0) * np.abs(left @ loop.b_dist).max(axis=1)
               / np.abs(lam))
    seen = residue > rel_floor * residue.max()
    return float(-lam.real[seen].max())


def sampled_amplitude(a, b, c, k_ppf, filter_hz, f_d_hz, dt, entry, n_act=5):
    """Steady-state sensor amplitudes [m] of the sampled loop (ZOH strip, discrete
    DC-matched PPF, the disturbance held over each step) at f_d: what the time
    simulation should give exactly."""
    from ..plant import zoh_discretize
    from .discrete import sampled_loop

    ad, bd = zoh_discretize(a, b, dt)
    a_cl, b_cl, c_cl = sampled_loop(ad, bd, c, k_ppf, filter_hz, dt, 'dc_matched', n_act)
    z = np.exp(2j * np.pi * f_d_hz * dt)
    x = np.linalg.solve(z * np.eye(a_cl.shape[0]) - a_cl, b_cl @ _entry_force(entry, n_act))
    return np.abs(c_cl @ x)


def simulate(red, tension_n, k_ppf, filter_hz, f_d_hz, entry, dt, duration_s, fit_s,
             k_int_si=0.0):
    """Time simulation: sensor amplitudes [m] fitted over the last fit_s seconds."""
    n_act = red.n_inputs - 1
    plant = DiscreteStripPlant(red, tension_n, dt)
    settings = ChannelSettings(k_ppf=k_ppf, filter_frequency_hz=filter_hz,
                               filter_damping=context.XI_F, k_int=k_int_si,
                               force_limit_n=1000.0, restart_interval_s=10 * dt)
    channels = [ChannelController(settings) for _ in range(n_act)]
    dist = _entry_force(entry, n_act)
    steps = int(round(duration_s / dt))
    n_fit = int(round(fit_s / dt))
    ys = np.empty((n_fit, n_act))
    y = plant.output()
    u = np.zeros(n_act + 1)
    for k in range(steps):
        t = k * dt
        for i, ch in enumerate(channels):
            u[i] = ch.step(y[i], dt)
        u[n_act] = 0.0
        y = plant.step(u + dist * np.sin(2 * np.pi * f_d_hz * t))
        if k >= steps - n_fit:
            ys[k - (steps - n_fit)] = y
    tt = (np.arange(steps - n_fit, steps) + 1) * dt
    w = 2 * np.pi * f_d_hz
    basis = np.column_stack([np.cos(w * tt), np.sin(w * tt), np.ones_like(tt)])
    coef, *_ = np.linalg.lstsq(basis, ys, rcond=None)
    return np.hypot(coef[0], coef[1])


def run(params: StripParameters = StripParameters(), tension_kgf: float = 600.0,
        filters_hz=DEFAULT_FILTERS_HZ, f_d_hz: float = 5.0, n_ratio: int = 60,
        ratio_max: float = 0.995, k_int: float = 0.0, checks=DEFAULT_CHECKS,
        check_entry: str = 'all', dt: float = 1e-3, progress: bool = False) -> dict:
    """Fig. 14: max sensor amplitude against K_PPF/K_crit for each filter and entry."""
    for f in (*filters_hz, f_d_hz):
        if not np.isfinite(f) or f <= 0:
            raise ValueError(f'frequencies must be positive [Hz], got {f!r}')
    if not 0 < ratio_max < 1 or n_ratio < 2:
        raise ValueError('need 0 < ratio_max < 1 and n_ratio >= 2')
    if check_entry not in ENTRIES:
        raise ValueError(f'entry must be one of {ENTRIES}, got {check_entry!r}')
    if not np.isfinite(k_int) or k_int < 0:
        raise ValueError(f'K_int must be nonnegative, got {k_int!r}')
    if not np.isfinite(dt) or not 1e-5 <= dt <= 0.01:
        raise ValueError(f'dt must be in [1e-5, 0.01] s, got {dt!r}')
    t, red, a, b, c, kc = _plant(params, tension_kgf)
    n_act = params.n_actuators
    ratios = np.linspace(0.0, ratio_max, n_ratio)
    open_loop = amplitude(a, b, c, 0.0, 2 * np.pi * filters_hz[0], f_d_hz, 0.0, n_act)
    curves = []
    work = [(f, r) for f in filters_hz for r in ratios]
    amp = {}
    for f, r in context.progress(work, progress, 'vibration sweep'):
        amp[(f, r)] = amplitude(a, b, c, r * kc, 2 * np.pi * f, f_d_hz, k_int, n_act)
    for f in filters_hz:
        stack = np.array([amp[(f, r)] for r in ratios])  # (n_ratio, 5, entries)
        peak = stack.max(axis=1)
        stable = [context.max_real_eig(context.closed_loop(
            a, b, c, r * kc, 2 * np.pi * f, k_int, n_act=n_act).a) < 0
            for r in ratios[::max(1, n_ratio // 6)]]
        curve = {'filter_hz': float(f), 'stable_at_checked_points': bool(all(stable))}
        for e, name in enumerate(ENTRIES):
            curve[name] = {'max_amplitude_m': peak[:, e].tolist(),
                           'relative_to_open_loop': (peak[:, e] / open_loop[:, e].max()).tolist(),
                           'min_ratio': float(ratios[np.argmin(peak[:, e])]),
                           'min_relative': float(peak[:, e].min() / open_loop[:, e].max())}
        curves.append(curve)
    sims = []
    for f, r in context.progress(list(checks), progress, 'time simulations'):
        if not 0 <= r < 1:
            raise ValueError(f'check ratio must be in [0, 1), got {r!r}')
        loop = context.closed_loop(a, b, c, r * kc, 2 * np.pi * f, k_int, n_act=n_act,
                                   b_dist=_entry_matrix(b, n_act))
        decay = io_decay(loop)
        fit_s = 2.0
        duration = float(min(max(8.0 / decay, 4.0), 40.0)) + fit_s
        sim = simulate(red, t, r * kc, f, f_d_hz, check_entry, dt, duration, fit_s, k_int)
        freq = amplitude(a, b, c, r * kc, 2 * np.pi * f, f_d_hz, k_int, n_act)[
            :, ENTRIES.index(check_entry)]
        # The sampled-loop model here has no integrator: only for K_int = 0.
        sampled = (sampled_amplitude(a, b, c, r * kc, f, f_d_hz, dt, check_entry, n_act)
                   if k_int == 0 else None)
        sims.append({'filter_hz': float(f), 'ratio': float(r), 'entry': check_entry,
                     'duration_s': duration, 'slowest_decay_per_s': decay,
                     'simulated_max_m': float(sim.max()),
                     'frequency_response_max_m': float(freq.max()),
                     'rel_difference': float((sim.max() - freq.max()) / freq.max()),
                     'sampled_loop_max_m': None if sampled is None else float(sampled.max()),
                     'rel_difference_to_sampled': (None if sampled is None else float(
                         (sim.max() - sampled.max()) / sampled.max())),
                     'simulated_m': sim.tolist(), 'frequency_response_m': freq.tolist()})
    return {'tension_kgf': float(tension_kgf), 'f_d_hz': f_d_hz, 'k_int': k_int,
            'k_crit_n_per_m': kc, 'entries': list(ENTRIES), 'dt_s': dt,
            'ratios': ratios.tolist(),
            'open_loop_max_m': {name: float(open_loop[:, e].max())
                                for e, name in enumerate(ENTRIES)},
            'curves': curves, 'time_checks': sims,
            'max_abs_rel_difference': max((abs(s['rel_difference']) for s in sims),
                                          default=None)}


def summary(result: dict) -> dict:
    s = {k: v for k, v in result.items() if k not in ('curves', 'ratios')}
    s['curves'] = [{'filter_hz': c['filter_hz'],
                    'stable_at_checked_points': c['stable_at_checked_points'],
                    **{e: {'min_ratio': c[e]['min_ratio'], 'min_relative': c[e]['min_relative']}
                       for e in ENTRIES}} for c in result['curves']]
    return s
