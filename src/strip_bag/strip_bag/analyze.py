"""`strip-bag analyze`: vibration, spectra, flatness, gains and faults of a session (no rclpy).

Signals (all on the sample-time axis of the gap stamps, see series.time_map):
* displacement w_i(t) [m] per channel from /strip/displacement_true (the plant's truth),
  else nominal_gap - gap from /strip/gaps;
* vibration = w minus its mean over the sliding window; RMS and peak |.| per window
  [m] (window `window_s`, evaluated every window/10);
* flatness error = largest distance of the window-mean displacements from their best
  straight line across the width (a straight line is flat, paper section 3.4) [m];
* force commands, tension, K_PPF (parameter events / params file / schedule), K_crit
  (plant status / schedule), faults and contact events (status level >= WARN).

Phases: change points of the recorded data: control on/off (force commands above 1 mN
in more than half a window, and K_PPF at least 5 % of K_crit), K_PPF changes (> 1 %),
tension steps (> 2 %), the first contact fault.  Change points closer than 2 s form one
transition (a ramp); the phase's statistics and spectra start after it plus 1 s (one
window if longer, at most 30 % of the phase).  With simulated-time stamps (lockstep) the
scenario's events also start phases and name them; otherwise the scenario only names
them.  Vibration reduction of a controlled phase = 1 - RMS / RMS of the open-loop phase
at the same tension (the latest earlier one, else a later one; none at another tension).
"""

import csv
import math
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from strip_bag.bagreader import BagError, describe_damage, open_bag
from strip_bag.series import load_recording, time_map

N_CHANNELS = 5
GAP_NAMES = [f'gap_{i + 1}' for i in range(N_CHANNELS)]
ACTUATOR_NAMES = [f'actuator_{i + 1}' for i in range(N_CHANNELS)]
ACTUATOR_X_M = np.array([-0.5, -0.25, 0.0, 0.25, 0.5])
NOMINAL_GAP_M = 0.015
KGF = 9.80665
CONTROL_ON_N = 1e-3
TENSION_STEP = 0.02
GAIN_STEP = 0.01
RAMP_GAP_S = 2.0
"""Change points closer than this [s] are one transition (a tension or gain ramp)."""
GAIN_OFF = 0.05
"""K_PPF below this fraction of K_crit counts as control off."""
MAX_PLOT_POINTS = 20_000
"""Raw-sample curves are thinned to about this many points (RMS/peak curves are not)."""


@dataclass
class Phase:
    name: str
    start_s: float
    end_s: float
    control: bool
    tension_n: float = math.nan
    k_ppf: float = math.nan
    fault: bool = False
    rms_m: np.ndarray = field(default_factory=lambda: np.full(N_CHANNELS, np.nan))
    peak_m: np.ndarray = field(default_factory=lambda: np.full(N_CHANNELS, np.nan))
    flatness_m: float = math.nan
    reference: str = ''
    reduction_pct: float = math.nan
    settled_s: float = math.nan  # statistics start here (after the transition) [s]
    errors: int = 0  # ERROR status changes inside the phase

    @property
    def duration_s(self):
        return self.end_s - self.start_s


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
    phases: list
    damage: str = ''
    scenario_phases: bool = False
    scenario_events: list = field(default_factory=list)  # [(t_s, text)]
    scenario_aligned: bool = False  # scenario times are on the stamp axis (lockstep)
    window_s: float = 0.5
    t0_ns: float = 0.0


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
    return tw, rms, peak, mean, dt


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


def _scenario_phases(text):
    """[(name, start_s)] of a scenario's timed phases, or [] if it has none."""
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError:
        return []
    if not isinstance(doc, dict):
        return []
    items = next((doc[k] for k in ('phases', 'steps', 'segments') if isinstance(
        doc.get(k), list)), None)
    if not items:
        return []
    out, clock = [], 0.0
    for i, item in enumerate(items):
        if not isinstance(item, dict):
            return []
        name = str(item.get('name', item.get('label', f'phase {i + 1}')))
        start = next((item[k] for k in ('start_s', 'at_s', 't_s', 'time_s', 'start', 't')
                      if isinstance(item.get(k), (int, float))), None)
        if start is None:
            start = clock
        duration = item.get('duration_s', item.get('duration'))
        out.append((name, float(start)))
        clock = float(start) + (float(duration) if isinstance(duration, (int, float)) else 0)
    return out


def _scenario_events(text):
    """[(at_s, text)] of a strip-line scenario's `events:` list (simulated seconds)."""
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError:
        return []
    items = doc.get('events') if isinstance(doc, dict) else None
    if not isinstance(items, list):
        return []
    out = []
    for item in items:
        if not isinstance(item, dict) or not isinstance(item.get('at_s'), (int, float)):
            continue
        what = item.get('log')
        if not what:
            parts = []
            if 'tension_kgf' in item:
                parts.append(f"tension {item['tension_kgf']} kgf")
            if 'tension_n' in item:
                parts.append(f"tension {item['tension_n']} N")
            if isinstance(item.get('set'), dict):
                parts.append('set ' + ', '.join(f'{k}: {v}' for k, v in item['set'].items()))
            what = '; '.join(parts) or 'event'
        out.append((float(item['at_s']), str(what)))
    return sorted(out)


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


def _change_points(tw, series, rel):
    """Times where a step series moves by more than rel from its value at the last point."""
    points, ref = [], None
    for t, v in zip(tw, series):
        if not np.isfinite(v):
            continue
        if ref is None:
            ref = v
        elif abs(v - ref) > rel * max(abs(ref), 1e-12):
            points.append(t)
            ref = v
    return points


def detect_phases(a: Analysis, window_s, scenario=None):
    """Phases of the session (see the module docstring), with their statistics."""
    tw = a.tw
    t_end = float(a.t[-1])
    t_start = float(a.t[0])
    control = _control_state(a, tw, window_s)
    tension = _step_series(a.tension, tw)
    gain = _step_series(a.k_ppf, tw)
    kcrit = _step_series([(t, v) for t, v, label in a.k_crit if 'true' in label]
                         or [(t, v) for t, v, _ in a.k_crit], tw)
    # a gain far below the limit is control switched off (the scheduler's way: margin 0.01)
    with np.errstate(invalid='ignore'):
        control &= ~(np.isfinite(gain) & np.isfinite(kcrit) & (gain < GAIN_OFF * kcrit))
    faults = sorted(t for t, level, _, msg in a.events if level >= 2 and 'contact' in msg.lower())
    points = set()
    # the control state is judged over the window ending at tw: it switched half a
    # window earlier
    points.update(tw[1:][np.diff(control.astype(int)) != 0] - 0.5 * window_s)
    points.update(_change_points([p[0] for p in a.tension], [p[1] for p in a.tension],
                                 TENSION_STEP))
    points.update(_change_points([p[0] for p in a.k_ppf], [p[1] for p in a.k_ppf],
                                 GAIN_STEP))
    points.update(f for f in faults[:1])
    # change points closer than RAMP_GAP_S form one transition (a ramp of tension or gain)
    gap = max(RAMP_GAP_S, 2 * window_s)
    clusters = []
    for b in sorted(float(b) for b in points if t_start + 2 * window_s < b < t_end):
        if clusters and b - clusters[-1][1] < gap:
            clusters[-1][1] = b
        else:
            clusters.append([b, b])
    starts = [[t_start, t_start]] + clusters
    if a.scenario_aligned:
        # scenario events are phase starts; a data transition beginning just before or
        # after one is that event's transition
        hard = sorted(t for t, _ in a.scenario_events if t_start + 2 * window_s < t < t_end)
        for c0, c1 in clusters:
            owner = [h for h in hard if h - 0.5 * gap <= c0 <= h + gap]
            if not owner:
                hard.append(c0)
        starts = [[t_start, t_start]] + [[h, h] for h in sorted(set(hard))]
        for c0, c1 in clusters:
            for st in starts:
                if st[0] - 0.5 * gap <= c0 <= st[0] + gap:
                    st[1] = max(st[1], c1)
    starts = [x for i, x in enumerate(starts)
              if i + 1 == len(starts) or starts[i + 1][0] - x[0] >= 2 * window_s]
    phases = []
    for i, (s, settled) in enumerate(starts):
        e = starts[i + 1][0] if i + 1 < len(starts) else t_end
        settled = max(settled, s)
        settled = min(settled, e) + _settle_s(e - min(settled, e), window_s)
        # windows wholly inside the settled part of the phase
        sel = (tw - window_s >= settled - window_s) & (tw < e)
        if not sel.any():
            sel = (tw >= s) & (tw < e)
        on = bool(np.mean(control[sel]) > 0.5) if sel.any() else False
        ph = Phase('', s, e, on)
        ph.settled_s = settled
        ph.tension_n = float(np.nanmedian(tension[sel])) if sel.any() and np.isfinite(
            tension[sel]).any() else math.nan
        ph.k_ppf = float(np.nanmedian(gain[sel])) if sel.any() and np.isfinite(
            gain[sel]).any() else math.nan
        ph.errors = sum(1 for t, level, _, _ in a.events if level >= 2 and s <= t < e)
        ph.fault = any(s <= f < e for f in faults) or (faults and faults[0] < s)
        if sel.any():
            ph.rms_m = np.sqrt(np.nanmean(a.rms[sel] ** 2, axis=0))
            ph.peak_m = np.nanmax(a.peak[sel], axis=0)
            ph.flatness_m = float(np.nanmean(a.flatness[sel]))
        ph.name = _phase_name(ph)
        phases.append(ph)
    if a.scenario_events:
        a.scenario_phases = True
        for p in phases:
            limit = p.start_s + 1e-6 if a.scenario_aligned else p.settled_s
            before = [text for t, text in a.scenario_events if t <= limit]
            if before:
                p.name = f'{before[-1]} ({p.name})'
    elif scenario:
        a.scenario_phases = True
        _label_from_scenario(phases, scenario)
    _reductions(phases)
    return phases


def _label_from_scenario(phases, scenario):
    """Prefixes each detected phase with the scenario phase that covers most of it.

    The scenario's times (cumulative durations from the first sample) only label the
    phases: the boundaries stay those seen in the data, since a scenario's clock may be
    offset or scaled (lockstep runs slower or faster than real time).
    """
    order = sorted(scenario, key=lambda x: x[1])
    if len(order) == len(phases):
        pairs = zip(phases, [name for name, _ in order])
    else:
        starts = [s for _, s in order]
        pairs = [(p, order[max(0, np.searchsorted(starts, 0.5 * (p.start_s + p.end_s),
                                                   side='right') - 1)][0]) for p in phases]
    for p, name in pairs:
        p.name = f'{name} ({p.name})'


def _settle_s(duration_s, window_s):
    """Start of a phase left out of its statistics (the transient after a switch) [s]:
    1 s or one window, whichever is longer, but at most 30 % of the phase."""
    return min(max(window_s, 1.0), 0.3 * duration_s)


def _phase_name(ph):
    parts = ['PPF' + (f' K={ph.k_ppf:.0f} N/m' if np.isfinite(ph.k_ppf) else '')
             if ph.control else 'open loop']
    if np.isfinite(ph.tension_n):
        parts.append(f'T={ph.tension_n / KGF:.0f} kgf')
    if ph.fault:
        parts.append('after contact fault')
    return ', '.join(parts)


def _control_state(a, tw, window_s):
    if len(a.force_t) == 0:
        return np.zeros(len(tw), bool)
    mag = np.nanmax(np.abs(np.nan_to_num(a.force)), axis=1)
    active = (mag > CONTROL_ON_N).astype(float)
    # fraction of active commands in the window ending at each tw
    c = np.concatenate([[0.0], np.cumsum(active)])
    hi = np.searchsorted(a.force_t, tw, side='right')
    lo = np.searchsorted(a.force_t, tw - window_s, side='right')
    frac = np.where(hi > lo, (c[hi] - c[lo]) / np.maximum(hi - lo, 1), 0.0)
    return frac > 0.5


def _same_tension(a, b):
    if not (np.isfinite(a) and np.isfinite(b)):
        return np.isnan(a) and np.isnan(b)
    return abs(a - b) <= TENSION_STEP * max(a, b)


def _reductions(phases):
    open_loop = [p for p in phases if not p.control and not p.fault]
    for i, ph in enumerate(phases):
        if not ph.control:
            continue
        earlier = [p for p in open_loop if p.start_s < ph.start_s
                   and _same_tension(p.tension_n, ph.tension_n)]
        same = [p for p in open_loop if _same_tension(p.tension_n, ph.tension_n)]
        ref = earlier[-1] if earlier else same[0] if same else None
        if ref is None:
            continue  # the strip at another tension is another plant: no comparison
        ph.reference = ref.name
        ref_rms = float(np.sqrt(np.nanmean(ref.rms_m ** 2)))
        rms = float(np.sqrt(np.nanmean(ph.rms_m ** 2)))
        if ref_rms > 0:
            ph.reduction_pct = 100.0 * (1.0 - rms / ref_rms)


def build_analysis(rec, window_s=0.5) -> Analysis:
    to_t, t0 = time_map(rec)
    params_text = rec.attachments.get('params.yaml', b'').decode(errors='replace')
    if '/strip/displacement_true' in rec.joints and rec.joints['/strip/displacement_true'].stamps:
        series = rec.joints['/strip/displacement_true']
        w = series.matrix('position', GAP_NAMES)
        source = '/strip/displacement_true (plant truth)'
    elif '/strip/gaps' in rec.joints and rec.joints['/strip/gaps'].stamps:
        series = rec.joints['/strip/gaps']
        nominal = _params_value(params_text, 'nominal_gap_m') or NOMINAL_GAP_M
        w = nominal - series.matrix('position', GAP_NAMES)
        source = f'/strip/gaps (displacement = {nominal * 1e3:g} mm - gap)'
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
    fc = rec.joints.get('/strip/force_command')
    if fc is not None and fc.stamps:
        force_t = (np.asarray(fc.stamps, float) - t0) * 1e-9
        force = fc.matrix('effort', ACTUATOR_NAMES)
        o = np.argsort(force_t, kind='stable')
        force_t, force = force_t[o], force[o]
    tension = [(float(to_t(log)), v) for log, v in rec.scalars.get('/strip/tension', [])]
    events, k_crit, k_ppf = [], [], []
    for log, topic, level, name, message, kv in rec.events:
        ts = float(to_t(log))
        if level >= 1:
            events.append((ts, level, name or topic, message))
        for key, label in (('k_crit_true_n_per_m', 'K_crit true (plant)'),
                           ('k_crit_ideal_n_per_m', 'K_crit ideal (plant)'),
                           ('k_crit_true', 'K_crit true (schedule)'),
                           ('k_crit', 'K_crit (schedule)')):
            v = _float(kv.get(key))
            if v is not None:
                k_crit.append((ts, v, label))
        v = _float(kv.get('k_applied'))
        if v is not None and 'sched' in (name + topic).lower():
            k_ppf.append((ts, v))
        if not tension:
            pass
    if not tension:
        tension = [(float(to_t(log)), _float(kv.get('tension_n')))
                   for log, _, _, _, _, kv in rec.events if _float(kv.get('tension_n'))]
    initial = _params_value(params_text, 'k_ppf')
    param_gains = [(float(to_t(log)), float(v)) for log, node, pname, v in rec.parameters
                   if pname == 'k_ppf' and isinstance(v, (int, float))]
    if param_gains or not k_ppf:
        k_ppf = ([(float(t[0]), initial)] if initial is not None else []) + param_gains
    a = Analysis(t, w, source, dt, tw, rms, peak, mean, flatness_error(mean), force_t, force,
                 sorted(tension), sorted(k_ppf), sorted(k_crit, key=lambda x: x[0]),
                 _transitions(events), [])
    a.damage = describe_damage(rec.reports)
    a.window_s = window_s
    a.t0_ns = t0
    return a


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
    """One-sided PSD [m^2/Hz] of each column (Welch: Hann, 50 % overlap, mean removed).

    The same estimate as scipy.signal.welch's defaults, in numpy (importing scipy.signal
    alone takes seconds on a loaded machine).
    """
    x = w[np.all(np.isfinite(w), axis=1)]
    if len(x) < 16:
        return None, None
    n = min(nperseg, len(x))
    step = n - n // 2
    window = 0.5 - 0.5 * np.cos(2 * np.pi * np.arange(n) / n)  # periodic Hann
    scale = 1.0 / ((1.0 / dt) * np.sum(window ** 2))
    starts = range(0, len(x) - n + 1, step)
    acc = np.zeros((n // 2 + 1, x.shape[1]))
    for s in starts:
        seg = x[s:s + n] - x[s:s + n].mean(axis=0)
        acc += np.abs(np.fft.rfft(seg * window[:, None], axis=0)) ** 2
    p = acc * scale / len(starts)
    p[1:-1 if n % 2 == 0 else None] *= 2
    return np.fft.rfftfreq(n, dt), p


def analyze(path, out=None, window_s=0.5, progress=True) -> str:
    """Runs the analysis, writes plots, CSV and report.md into `out`; returns the summary."""
    bag = open_bag(path)
    if window_s <= 0:
        raise BagError('--window must be > 0')
    out = Path(out) if out else (bag.path / 'analysis' if bag.path.is_dir()
                                 else bag.path.with_suffix('').with_name(
                                     bag.path.stem + '-analysis'))
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise BagError(f'cannot write {out}: {exc.strerror or exc}') from None
    bar = _progress(bag, progress)
    try:
        rec = load_recording(bag, bar)
    finally:
        if bar is not None:
            bar.close()
    a = build_analysis(rec, window_s)
    scenario_text = rec.attachments.get('scenario.yaml', b'').decode(errors='replace')
    scenario = _scenario_phases(scenario_text) if scenario_text else []
    a.scenario_events = _align_scenario(_scenario_events(scenario_text), a)
    a.phases = detect_phases(a, window_s, scenario)
    _write_csv(a, out)
    plots = _plots(a, out)
    summary = summary_table(a)
    _write_report(a, bag, rec, out, plots, summary, window_s)
    text = summary + f'\nwrote {out}/report.md, timeseries.csv, phases.csv, events.csv, ' \
        f'{len(plots)} plots'
    if a.damage:
        text = a.damage + '\n' + text
    return text


def _align_scenario(events, a):
    """Scenario times (simulated s from the start) on the analysis axis.

    Stamps below ~11 days are simulated time from 0 (lockstep): at_s is then an absolute
    stamp; wall-clock stamps (realtime) are taken as starting with the first sample.
    """
    if not events:
        return []
    a.scenario_aligned = a.t0_ns < 1e15
    offset = a.t0_ns * 1e-9 if a.scenario_aligned else 0.0
    return [(t - offset, text) for t, text in events]


def _progress(bag, enabled):
    if not enabled:
        return None
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    from strip_bag.bagreader import read_summary
    total = 0
    for f in bag.files:
        s = read_summary(f)
        total = total + s.statistics.message_count if s is not None and total is not None \
            else None
    return tqdm(total=total, unit='msg', desc='reading', file=sys.stderr, leave=False,
                mininterval=0.5)


def summary_table(a: Analysis) -> str:
    """The per-phase summary as a Markdown table."""
    lines = ['| # | phase | start [s] | duration [s] | tension [kgf] | K_PPF [N/m] | '
             'vibration RMS [mm] (max ch.) | peak [mm] | flatness error [mm] | '
             'reduction vs reference | errors |',
             '|---|---|---|---|---|---|---|---|---|---|---|']
    for i, p in enumerate(a.phases, 1):
        red = (f'{p.reduction_pct:.1f} % (vs {p.reference})' if np.isfinite(p.reduction_pct)
               else '-')
        lines.append(
            f'| {i} | {p.name} | {p.start_s:.2f} | {p.duration_s:.2f} | '
            f'{_fmt(p.tension_n / KGF, 0)} | {_fmt(p.k_ppf, 0)} | '
            f'{_fmt(np.nanmax(p.rms_m) * 1e3, 3)} | {_fmt(np.nanmax(p.peak_m) * 1e3, 3)} | '
            f'{_fmt(p.flatness_m * 1e3, 3)} | {red} | {p.errors or "-"} |')
    return '\n'.join(lines)


def _fmt(v, digits):
    return f'{v:.{digits}f}' if v is not None and np.isfinite(v) else '-'


def _write_csv(a, out):
    force_at = np.full((len(a.tw), N_CHANNELS), np.nan)
    if len(a.force_t):
        idx = np.clip(np.searchsorted(a.force_t, a.tw, side='right') - 1, 0, None)
        force_at = a.force[idx]
    w_at = a.w[np.clip(np.searchsorted(a.t, a.tw, side='right') - 1, 0, None)]
    tension = _step_series(a.tension, a.tw)
    gain = _step_series(a.k_ppf, a.tw)
    kc = _step_series([(t, v) for t, v, label in a.k_crit if label.startswith('K_crit true')]
                      or [(t, v) for t, v, _ in a.k_crit], a.tw)
    header = (['time_s'] + [f'displacement_{i}_m' for i in range(1, 6)]
              + [f'vibration_rms_{i}_m' for i in range(1, 6)]
              + [f'vibration_peak_{i}_m' for i in range(1, 6)]
              + [f'mean_displacement_{i}_m' for i in range(1, 6)]
              + ['flatness_error_m'] + [f'force_command_{i}_n' for i in range(1, 6)]
              + ['tension_n', 'k_ppf_n_per_m', 'k_crit_n_per_m', 'phase'])
    phase_idx = np.searchsorted([p.start_s for p in a.phases], a.tw, side='right') - 1
    with open(out / 'timeseries.csv', 'w', newline='') as f:
        writer = csv.writer(f)
        writer.writerow(header)
        for k in range(len(a.tw)):
            row = ([f'{a.tw[k]:.4f}'] + [f'{v:.6e}' for v in w_at[k]]
                   + [f'{v:.6e}' for v in a.rms[k]] + [f'{v:.6e}' for v in a.peak[k]]
                   + [f'{v:.6e}' for v in a.mean[k]] + [f'{a.flatness[k]:.6e}']
                   + [f'{v:.4f}' for v in force_at[k]]
                   + [f'{tension[k]:.2f}', f'{gain[k]:.2f}', f'{kc[k]:.2f}',
                      a.phases[max(phase_idx[k], 0)].name if a.phases else ''])
            writer.writerow(row)
    with open(out / 'phases.csv', 'w', newline='') as f:
        writer = csv.writer(f)
        writer.writerow(['phase', 'start_s', 'end_s', 'control', 'tension_n', 'k_ppf_n_per_m',
                         'contact_fault'] + [f'rms_{i}_m' for i in range(1, 6)]
                        + [f'peak_{i}_m' for i in range(1, 6)]
                        + ['flatness_error_m', 'reference', 'reduction_pct'])
        for p in a.phases:
            writer.writerow([p.name, f'{p.start_s:.4f}', f'{p.end_s:.4f}', int(p.control),
                             f'{p.tension_n:.2f}', f'{p.k_ppf:.2f}', int(bool(p.fault))]
                            + [f'{v:.6e}' for v in p.rms_m] + [f'{v:.6e}' for v in p.peak_m]
                            + [f'{p.flatness_m:.6e}', p.reference, f'{p.reduction_pct:.2f}'])
    with open(out / 'events.csv', 'w', newline='') as f:
        writer = csv.writer(f)
        writer.writerow(['time_s', 'level', 'source', 'message'])
        for ts, level, source, message in a.events:
            writer.writerow([f'{ts:.4f}', {1: 'WARN', 2: 'ERROR', 3: 'STALE'}.get(level, level),
                             source, message])


def _shade(ax, a):
    ax.set_xlim(float(a.t[0]), float(a.t[-1]))
    for t, _ in a.scenario_events:
        ax.axvline(t, color='tab:blue', lw=0.6, ls='--', alpha=0.5)
    for i, p in enumerate(a.phases):
        if p.control:
            ax.axvspan(p.start_s, p.end_s, color='tab:green', alpha=0.08, lw=0)
        if i:
            ax.axvline(p.start_s, color='0.5', lw=0.6, ls=':')
    for ts, level, _, msg in a.events:
        if level >= 2:
            ax.axvline(ts, color='tab:red', lw=0.8, alpha=0.6)


def _plots(a, out):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    plots = []
    colors = plt.cm.viridis(np.linspace(0, 0.9, N_CHANNELS))

    fig, axes = plt.subplots(3, 1, figsize=(11, 8), sharex=True)
    stride = max(1, len(a.t) // MAX_PLOT_POINTS)
    for j in range(N_CHANNELS):
        axes[0].plot(a.t[::stride], a.w[::stride, j] * 1e3, lw=0.5, color=colors[j],
                     label=f'ch {j + 1}')
        axes[1].plot(a.tw, a.rms[:, j] * 1e3, lw=1.0, color=colors[j])
        axes[2].plot(a.tw, a.peak[:, j] * 1e3, lw=1.0, color=colors[j])
    axes[0].set_ylabel('displacement [mm]')
    axes[1].set_ylabel('vibration RMS [mm]')
    axes[2].set_ylabel('vibration peak [mm]')
    axes[2].set_xlabel('time [s]')
    axes[0].legend(ncol=5, fontsize=8, loc='upper right')
    axes[0].set_title(f'Vibration per channel ({a.source}); green = control on, '
                      'red = fault, blue dashes = scenario events')
    for ax in axes:
        _shade(ax, a)
        ax.grid(alpha=0.3)
    plots.append(_save(fig, out / 'vibration.png'))

    fig, axes = plt.subplots(1, N_CHANNELS, figsize=(14, 3.6), sharey=True)
    open_p = [p for p in a.phases if not p.control]
    ctrl_p = [p for p in a.phases if p.control]
    sets = []
    if open_p:
        sets.append(('before control: ' + max(open_p, key=lambda p: p.duration_s).name,
                     max(open_p, key=lambda p: p.duration_s), 'tab:red'))
    if ctrl_p:
        sets.append(('with control: ' + max(ctrl_p, key=lambda p: p.duration_s).name,
                     max(ctrl_p, key=lambda p: p.duration_s), 'tab:blue'))
    f_max = min(50.0, 0.5 / a.dt)
    shown = []
    for label, p, color in sets:
        sel = (a.t >= p.settled_s) & (a.t <= p.end_s)
        f, psd = welch_psd(a.w[sel], a.dt)
        if f is None:
            continue
        band = (f > 0) & (f <= f_max)
        shown.append(psd[band])
        for j in range(N_CHANNELS):
            axes[j].semilogy(f[band], psd[band, j], color=color, lw=0.9,
                             label=label if j == 0 else None)
    if shown:
        top = max(float(np.nanmax(x)) for x in shown)
        low = min(float(np.nanpercentile(x, 1)) for x in shown)
        axes[0].set_ylim(max(low, top * 1e-8) * 0.5, top * 2)
    for j, ax in enumerate(axes):
        ax.set_xlim(0, f_max)
        ax.set_title(f'channel {j + 1}')
        ax.set_xlabel('frequency [Hz]')
        ax.grid(alpha=0.3, which='both')
    axes[0].set_ylabel('PSD of displacement [m²/Hz]')
    if sets:
        fig.legend(loc='lower center', ncol=2, fontsize=8)
    fig.suptitle('Spectrum (Welch) before and with control')
    fig.subplots_adjust(left=0.06, right=0.99, top=0.84, bottom=0.25, wspace=0.08)
    plots.append(_save(fig, out / 'spectrum.png', tight=False))

    fig, axes = plt.subplots(2, 1, figsize=(11, 5.5), sharex=True)
    for j in range(N_CHANNELS):
        axes[0].plot(a.tw, a.mean[:, j] * 1e3, color=colors[j], lw=1.0, label=f'ch {j + 1}')
    axes[0].set_ylabel('window-mean displacement [mm]')
    axes[0].legend(ncol=5, fontsize=8)
    axes[1].plot(a.tw, a.flatness * 1e3, color='k', lw=1.0)
    axes[1].set_ylabel('flatness error [mm]')
    axes[1].set_xlabel('time [s]')
    axes[0].set_title('Flatness: distance of the mean shape from a straight line (crossbow)')
    for ax in axes:
        _shade(ax, a)
        ax.grid(alpha=0.3)
    plots.append(_save(fig, out / 'flatness.png'))

    fig, axes = plt.subplots(3, 1, figsize=(11, 7), sharex=True)
    if a.tension:
        tt = np.array([x[0] for x in a.tension] + [a.t[-1]])
        tv = np.array([x[1] for x in a.tension] + [a.tension[-1][1]]) / KGF
        axes[0].step(tt, tv, where='post', color='tab:purple')
    axes[0].set_ylabel('tension [kgf]')
    if a.k_ppf:
        kt = np.array([x[0] for x in a.k_ppf] + [a.t[-1]])
        kv = np.array([x[1] for x in a.k_ppf] + [a.k_ppf[-1][1]])
        axes[1].step(kt, kv, where='post', color='tab:blue', label='K_PPF')
    for label in sorted({x[2] for x in a.k_crit}):
        pts = [(t, v) for t, v, lab in a.k_crit if lab == label]
        axes[1].plot([p[0] for p in pts], [p[1] for p in pts], '.-', ms=3, lw=0.8,
                     label=label)
    axes[1].set_ylabel('gain [N/m]')
    if a.k_ppf or a.k_crit:
        axes[1].legend(fontsize=8)
    if len(a.force_t):
        stride = max(1, len(a.force_t) // MAX_PLOT_POINTS)
        for j in range(N_CHANNELS):
            axes[2].plot(a.force_t[::stride], a.force[::stride, j], lw=0.5, color=colors[j])
    axes[2].set_ylabel('force command [N]')
    axes[2].set_xlabel('time [s]')
    axes[0].set_title('Tension, gains and forces; red lines = faults / contact')
    for ax in axes:
        _shade(ax, a)
        ax.grid(alpha=0.3)
    plots.append(_save(fig, out / 'gains.png'))
    return plots


def _save(fig, path, tight=True):
    import matplotlib.pyplot as plt
    if tight:  # fixed margins: tight_layout costs seconds on long series
        fig.subplots_adjust(left=0.08, right=0.98, top=0.94, bottom=0.08, hspace=0.15)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def _write_report(a, bag, rec, out, plots, summary, window_s):
    lines = [f'# Session analysis: {bag.path.name}', '',
             f'- bag: `{bag.path}` ({", ".join(f.name for f in bag.files)})',
             f'- displacement from {a.source}, {len(a.t)} samples, '
             f'dt = {a.dt * 1e3:.3f} ms, {a.t[-1] - a.t[0]:.2f} s',
             f'- sliding window {window_s:g} s; phases from change points of the data '
             '(control on/off, K_PPF, tension, contact faults)'
             + (', named after the scenario' if a.scenario_phases else ''),
             '- messages: ' + ', '.join(f'{t} {n}' for t, n in sorted(rec.counts.items()))]
    if rec.undecodable:
        lines.append('- not decoded: ' + ', '.join(f'{t} {n}' for t, n in
                                                    rec.undecodable.items()))
    if a.damage:
        lines += ['', '**Damaged recording:** ' + a.damage.replace('\n', ' ')]
    lines += ['', '## Summary per phase', '', summary, '',
              'Vibration RMS: displacement minus its window mean, RMS over the settled part '
              'of the phase (its first second, at most 30 %, skipped), largest channel. '
              'Reduction: 1 - RMS/RMS of the open-loop reference phase at the same tension '
              '(mean square over channels). Errors: ERROR status changes in the phase '
              '(see the events below).', '',
              '## Plots', '']
    for p in plots:
        lines += [f'![{p.stem}]({p.name})', '']
    if a.scenario_events:
        lines += ['## Scenario events', '', '| time [s] | event |', '|---|---|']
        lines += [f'| {t:.3f} | {text} |' for t, text in a.scenario_events]
        lines.append('')
    lines += ['## Faults and events (changes of status only)', '']
    if a.events:
        lines += ['| time [s] | level | source | message |', '|---|---|---|---|']
        lines += [f'| {ts:.3f} | {({1: "WARN", 2: "ERROR", 3: "STALE"}).get(lv, lv)} | {src} '
                  f'| {msg} |' for ts, lv, src, msg in a.events[:200]]
        if len(a.events) > 200:
            lines.append(f'\n({len(a.events) - 200} more in events.csv)')
    else:
        lines.append('none recorded')
    lines += ['', 'Files: `timeseries.csv` (every window step), `phases.csv`, `events.csv`.']
    (out / 'report.md').write_text('\n'.join(lines) + '\n')
