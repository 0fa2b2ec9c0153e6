"""Signals of a recorded session for `strip-bag analyze`: displacement, sliding RMS, peak
and mean, flatness error, Welch spectra, tension, gains, K_crit and status events."""

import math
from dataclasses import dataclass, field

import numpy as np
import yaml

from strip_bag.bagreader import BagError, describe_damage
from strip_bag.series import time_map
from strip_ros_common import topics
from strip_ros_common.status_keys import Controller, Plant, Scheduler

N_CHANNELS = 5
GAP_NAMES = [f'gap_{i + 1}' for i in range(N_CHANNELS)]
ACTUATOR_NAMES = [f'actuator_{i + 1}' for i in range(N_CHANNELS)]
ACTUATOR_X_M = np.array([-0.5, -0.25, 0.0, 0.25, 0.5])
NOMINAL_GAP_M = 0.015
KGF = 9.80665


@dataclass
class Analysis:
    t: np.ndarray  # sample times [s]
    w: np.ndarray  # displacement (n, 5) [m]
    source: str
    dt: float
    tw: np.ndarray  # window evaluation times [s]
    rms: np.ndarray  # (m, 5) [m]
    peak: np.ndarray  # (m, 5) [m]
    mean: np.ndarray  # (m, 5) [m]
    flatness: np.ndarray  # (m,) [m]
    force_t: np.ndarray
    force: np.ndarray  # (k, 5) [N]
    tension: list  # [(t_s, N)]
    k_ppf: list  # [(t_s, N/m)]
    k_crit: list  # [(t_s, N/m, label)]
    events: list  # [(t_s, level, source, message)]
    phases: list  # [Phase] (phases.py)
    damage: str = ''
    scenario_phases: bool = False
    scenario_events: list = field(default_factory=list)  # [(t_s, text)]
    scenario_aligned: bool = False  # scenario times are on the stamp axis (lockstep)
    window_s: float = 0.5
    t0_ns: float = 0.0
    scenario_note: str = ''  # why the recorded scenario could not be used
    control_reports: list = field(default_factory=list)  # [(t_s, on)]: controller statuses


def sliding_stats(t, w, window_s):
    """RMS and peak of w minus its window mean, window mean, at window ends (every w/10)."""
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 1.0
    n = max(2, int(round(window_s / dt)))
    if len(t) < n:
        n = len(t)
    step = max(1, n // 10)
    from numpy.lib.stride_tricks import sliding_window_view
    rows = []
    for j in range(w.shape[1]):
        x = w[:, j]
        win = sliding_window_view(x, n)[::step]
        mean = np.nanmean(win, axis=1) if np.isnan(win).any() else win.mean(axis=1)
        dev = win - mean[:, None]
        rows.append((np.sqrt(np.nanmean(dev ** 2, axis=1)), np.nanmax(np.abs(dev), axis=1),
                     mean))
    tw = t[n - 1::step][:len(rows[0][0])]
    rms = np.column_stack([r[0] for r in rows])
    peak = np.column_stack([r[1] for r in rows])
    mean = np.column_stack([r[2] for r in rows])
    # a window across a hole in the recording (a restarted recorder's gap) would mix two
    # stretches of time: such windows are left out
    span = t[n - 1::step][:len(tw)] - t[:len(t) - n + 1:step][:len(tw)]
    whole = span <= window_s + 1.0  # a restart leaves >= 1 s; lost DDS samples do not
    return tw[whole], rms[whole], peak[whole], mean[whole], dt


def flatness_error(mean):
    """Largest distance of window means from their straight-line fit across the width."""
    A = np.column_stack([np.ones(N_CHANNELS), ACTUATOR_X_M])
    good = np.all(np.isfinite(mean), axis=1)
    out = np.full(len(mean), np.nan)
    if good.any():
        coef, *_ = np.linalg.lstsq(A, mean[good].T, rcond=None)
        out[good] = np.max(np.abs(mean[good] - (A @ coef).T), axis=1)
    return out


def _params_value(params_text, key):
    """A parameter from a ROS parameter file (any node): float or None."""
    try:
        doc = yaml.safe_load(params_text)
    except yaml.YAMLError:
        return None
    found = []

    def walk(node):
        if isinstance(node, dict):
            for k, v in node.items():
                if k == key and isinstance(v, (int, float)):
                    found.append(float(v))
                else:
                    walk(v)
        elif isinstance(node, list):
            for v in node:
                walk(v)
    walk(doc)
    return found[0] if found else None


def _step_series(points, t):
    """Value of a piecewise-constant series [(t, v)] at times t (nan before the first)."""
    if not points:
        return np.full(len(t), np.nan)
    pt = np.array([p[0] for p in points])
    pv = np.array([p[1] for p in points], float)
    order = np.argsort(pt, kind='stable')
    pt, pv = pt[order], pv[order]
    idx = np.searchsorted(pt, t, side='right') - 1
    out = np.where(idx >= 0, pv[np.clip(idx, 0, None)], np.nan)
    # before the first value the first one holds (a latched value recorded late)
    first = np.isnan(out) & (t < pt[0])
    out[first] = pv[0]
    return out


def build_analysis(rec, window_s=0.5) -> Analysis:
    to_t, t0 = time_map(rec)
    params_text = rec.attachments.get('params.yaml', b'').decode(errors='replace')
    truth, gaps = topics.DISPLACEMENT_TRUE, topics.GAPS
    if truth in rec.joints and rec.joints[truth].stamps:
        series = rec.joints[truth]
        w = series.matrix('position', GAP_NAMES)
        source = f'{truth} (plant truth)'
    elif gaps in rec.joints and rec.joints[gaps].stamps:
        series = rec.joints[gaps]
        nominal = _params_value(params_text, 'nominal_gap_m') or NOMINAL_GAP_M
        w = nominal - series.matrix('position', GAP_NAMES)
        source = f'{gaps} (displacement = {nominal * 1e3:g} mm - gap)'
    else:
        raise BagError('the bag has neither /strip/displacement_true nor /strip/gaps: '
                       'nothing to analyse')
    t = (np.asarray(series.stamps, float) - t0) * 1e-9
    order = np.argsort(t, kind='stable')
    t, w = t[order], w[order]
    keep = np.concatenate([[True], np.diff(t) > 0])
    t, w = t[keep], w[keep]
    if len(t) < 4:
        raise BagError(f'only {len(t)} displacement samples: too short to analyse')
    tw, rms, peak, mean, dt = sliding_stats(t, w, window_s)
    force_t, force = np.zeros(0), np.zeros((0, N_CHANNELS))
    fc = rec.joints.get(topics.FORCE_COMMAND)
    if fc is not None and fc.stamps:
        force_t = (np.asarray(fc.stamps, float) - t0) * 1e-9
        force = fc.matrix('effort', ACTUATOR_NAMES)
        o = np.argsort(force_t, kind='stable')
        force_t, force = force_t[o], force[o]
    tension = [(float(to_t(log)), v) for log, v in rec.scalars.get(topics.TENSION, [])]
    events, commands, k_crit, k_ppf, reports = [], [], [], [], []
    for log, topic, level, name, message, kv in rec.events:
        ts = float(to_t(log))
        if topic == topics.OPERATOR_COMMANDS:  # every command, done or refused
            commands.append((ts, level, name or topic, message))
            continue
        if level >= 1:
            events.append((ts, level, name or topic, message))
        on = _vibration_control_reported(level, name, kv)
        if on is not None:
            reports.append((ts, on))
        for key, label in ((Plant.K_CRIT_TRUE_N_PER_M, 'K_crit true (plant)'),
                           (Plant.K_CRIT_IDEAL_N_PER_M, 'K_crit ideal (plant)'),
                           (Scheduler.K_CRIT_TRUE, 'K_crit true (schedule)'),
                           (Scheduler.K_CRIT, 'K_crit (schedule)')):
            v = _float(kv.get(key))
            if v is not None:
                k_crit.append((ts, v, label))
        v = _float(kv.get(Scheduler.K_APPLIED))
        if v is not None and 'sched' in (name + topic).lower():
            k_ppf.append((ts, v))
    if not tension:
        tension = [(float(to_t(log)), _float(kv.get(Plant.TENSION_N)))
                   for log, _, _, _, _, kv in rec.events if _float(kv.get(Plant.TENSION_N))]
    initial = _params_value(params_text, 'k_ppf')
    param_gains = [(float(to_t(log)), float(v)) for log, node, pname, v in rec.parameters
                   if pname == 'k_ppf' and isinstance(v, (int, float))]
    if param_gains or not k_ppf:
        k_ppf = ([(float(t[0]), initial)] if initial is not None else []) + param_gains
    a = Analysis(t, w, source, dt, tw, rms, peak, mean, flatness_error(mean), force_t, force,
                 sorted(tension), sorted(k_ppf), sorted(k_crit, key=lambda x: x[0]),
                 sorted(_transitions(events) + commands, key=lambda e: e[0]), [])
    a.control_reports = sorted(reports)
    a.damage = describe_damage(rec.reports)
    a.window_s = window_s
    a.t0_ns = t0
    return a


def _vibration_control_reported(level, name: str, kv: dict):
    """From a controller channel's status (1 Hz and on change, on /diagnostics): True when
    the channel applies vibration control (not faulted, vibration on, K_PPF > 0), False
    when not; None for any other status."""
    if ': channel ' not in name or Controller.K_PPF not in kv:
        return None
    k_ppf = _float(kv.get(Controller.K_PPF))
    return bool(level < 2 and k_ppf is not None and k_ppf > 0.0
                and kv.get(Controller.VIBRATION_CONTROL, 'true').lower() != 'false'
                and kv.get(Controller.FAULT_LATCHED, 'false').lower() != 'true')


def _float(v):
    try:
        f = float(v)
    except (TypeError, ValueError):
        return None
    return f if math.isfinite(f) else None


def _transitions(events):
    """Only changes of (source, level, message), so a 1 Hz status is not listed 1000 times."""
    last, out = {}, []
    for ts, level, source, message in sorted(events, key=lambda e: e[0]):
        key = (level, message)
        if last.get(source) != key:
            out.append((ts, level, source, message))
            last[source] = key
    return out


def welch_psd(w, dt, nperseg=4096):
    """One-sided PSD [m^2/Hz] of each column of w sampled every dt [s]: scipy.signal.welch
    with its defaults (Hann, 50 % overlap, mean removed), rows with a NaN dropped.
    (frequencies [Hz], PSD) or (None, None) for fewer than 16 rows."""
    from scipy.signal import welch  # imported when a spectrum is drawn (about 1 s of CPU)
    x = w[np.all(np.isfinite(w), axis=1)]
    if len(x) < 16:
        return None, None
    return welch(x, fs=1.0 / dt, nperseg=min(nperseg, len(x)), axis=0)
