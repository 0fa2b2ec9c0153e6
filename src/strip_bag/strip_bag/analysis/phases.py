"""Phases of a recorded session (change points of the data, named after the scenario) and
their statistics, for `strip-bag analyze` (see strip_bag.analysis for the rules)."""

import math
from dataclasses import dataclass, field

import numpy as np
import yaml
from strip_model.scenario import KGF_TO_N, ScenarioError, parse_scenario

from strip_ros_common.status_keys import Command

from .signals import KGF, N_CHANNELS, Analysis, _step_series

COMMAND_SUFFIX = Command.NAME_SUFFIX

CONTROL_ON_N = 1e-3
REPORT_WINDOW_S = 2.5
"""Controller statuses (1 Hz) within this span before a window judge it when no force
command of the window was recorded."""
TENSION_STEP = 0.02
GAIN_STEP = 0.01
RAMP_GAP_S = 2.0
"""Change points closer than this [s] are one transition (a tension or gain ramp)."""
GAIN_OFF = 0.05
"""K_PPF below this fraction of K_crit counts as control off."""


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
    reduction_db: float = math.nan  # 20 log10(RMS / reference RMS): negative = less
    settled_s: float = math.nan  # statistics start here (after the transition) [s]
    errors: int = 0  # ERROR status changes inside the phase
    recorded: bool = True  # False: no whole window of it was recorded (a gap in the bag)

    @property
    def duration_s(self):
        return self.end_s - self.start_s


def scenario_events(text: str, source: str = 'scenario.yaml'):
    """The events of a recorded scenario (strip_model.scenario format) as [(at_s, text)]
    sorted by time: an event's log text, else what it does.  ScenarioError if the text is
    not a valid scenario (the message says why)."""
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError:
        raise ScenarioError(f'{source}: not valid YAML') from None
    scenario = parse_scenario(data, source)
    logs, actions = {}, {}
    for at, what in scenario.logs:
        logs.setdefault(at, []).append(what)
    for seg in scenario.segments:
        ramp = seg.end_s - seg.start_s
        actions.setdefault(seg.start_s, []).append(
            f'tension {seg.end_n / KGF_TO_N:g} kgf' + (f' over {ramp:g} s' if ramp > 0 else ''))
    for seg in scenario.speed_segments:
        ramp = seg.end_s - seg.start_s
        actions.setdefault(seg.start_s, []).append(
            f'line speed {seg.end_n:g} m/s' + (f' over {ramp:g} s' if ramp > 0 else ''))
    for act in scenario.actions:
        values = ', '.join(f'{k}: {v}' for k, v in act.parameters.items())
        actions.setdefault(act.at_s, []).append(f'set {act.target} {values}')
    for cmd in scenario.commands:
        actions.setdefault(cmd.at_s, []).append(f'command {cmd.target} {cmd.call}')
    return [(at, '; '.join(logs.get(at) or actions[at]))
            for at in sorted(set(logs) | set(actions))]


def align_scenario(events, a: Analysis):
    """Scenario times (simulated s from the start) on the analysis axis.

    Stamps below ~11 days are simulated time from 0 (lockstep): at_s is then an absolute
    stamp; wall-clock stamps (realtime) are taken as starting with the first sample.
    """
    if not events:
        return []
    a.scenario_aligned = a.t0_ns < 1e15
    offset = a.t0_ns * 1e-9 if a.scenario_aligned else 0.0
    return [(t - offset, text) for t, text in events]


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


def detect_phases(a: Analysis, window_s):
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
    # so is vibration control switched off by an operator command (the flatness loop may
    # stay on: its force is not vibration control)
    control &= ~vibration_off(a.events, tw)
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
        ph = Phase('', s, e, on, recorded=bool(sel.any()))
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
    _reductions(phases)
    return phases


def vibration_off(events, t):
    """True at times t [s] while vibration (PPF) control is off by an operator command:
    from a done ``set_vibration_control(false)`` of any controller node until that node's
    done ``set_vibration_control(true)``.  ``events``: (t_s, level, name, message)."""
    state, points = {}, []
    for ts, level, name, message in sorted(events, key=lambda e: e[0]):
        if not name.endswith(COMMAND_SUFFIX) or level != 0:
            continue  # not a command, or a refused one (it changed nothing)
        for call, off in (('set_vibration_control(false)', True),
                          ('set_vibration_control(true)', False)):
            if message.startswith(call):
                state[name] = off
                points.append((ts, float(any(state.values()))))
    if not points:
        return np.zeros(len(t), bool)
    return _step_series([(-math.inf, 0.0)] + points, t) > 0.5


def _settle_s(duration_s, window_s):
    """Start of a phase left out of its statistics (the transient after a switch) [s]:
    1 s or one window, whichever is longer, but at most 30 % of the phase."""
    return min(max(window_s, 1.0), 0.3 * duration_s)


def _phase_name(ph):
    if not ph.recorded:
        return 'not recorded'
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
    on = (c[hi] - c[lo]) / np.maximum(hi - lo, 1) > 0.5
    known = hi > lo
    # Windows without any recorded command are a hole in the recording (a restarted
    # recorder can hear a controller seconds after it hears the plant) or a dead
    # controller.  The controllers' own statuses (1 Hz, reliable) decide where they were
    # recorded; else control is on only in a hole between two stretches of control on
    # with no fault (ERROR) inside.
    faults = np.array(sorted(t for t, level, _, _ in a.events if level >= 2))
    state = on & known
    reports = a.control_reports
    if reports:
        rt = np.array([t for t, _ in reports])
        ron = np.array([float(v) for _, v in reports])
        rc = np.concatenate([[0.0], np.cumsum(ron)])
        rhi = np.searchsorted(rt, tw, side='right')
        rlo = np.searchsorted(rt, tw - REPORT_WINDOW_S, side='right')
        reported = (~known) & (rhi > rlo)
        state[reported] = ((rc[rhi] - rc[rlo]) / np.maximum(rhi - rlo, 1) > 0.5)[reported]
        known = known | reported
        on = np.where(reported, state, on)
    idx = np.flatnonzero(known)
    for i, j in zip(idx[:-1], idx[1:]):
        if j > i + 1 and on[i] and on[j]:
            t0, t1 = tw[i], tw[j]
            if not np.any((faults > t0 - window_s) & (faults <= t1)):
                state[i + 1:j] = True
    return state


def _same_tension(a, b):
    if not (np.isfinite(a) and np.isfinite(b)):
        return np.isnan(a) and np.isnan(b)
    return abs(a - b) <= TENSION_STEP * max(a, b)


def _reductions(phases):
    open_loop = [p for p in phases if not p.control and not p.fault and p.recorded]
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
            if rms > 0:
                ph.reduction_db = 20.0 * math.log10(rms / ref_rms)
