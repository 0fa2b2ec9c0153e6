"""`strip-bag identify`: the strip's model from a commissioning recording (no rclpy).

Reads from the bag alone: the gaps (/strip/gaps, displacement = nominal gap - gap), the
controllers' commands (/strip/force_command), the tension readings (/strip/tension),
the plant's test force (its ``test_force.n`` / ``test_force.ramp_s`` parameter changes on
/parameter_events, their start values in the recorder's parameter snapshots), the
parameters of the plant and the gain scheduler (nominal strip, negative stiffness the
scheduler assumes, roll-tone frequency) and the faults on /diagnostics.  The
identification itself is strip_model.identification; docs/commissioning.md.

Writes into the output folder: ``report.md`` with plots, ``identification.json`` and,
only when everything needed was there, ``calibration.yaml`` for the gain scheduler's
``model_calibration_file``.  A recording without the excitation, or with a fault during
it, raises BagError naming what is missing (and leaves no calibration file).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import yaml

from strip_bag.bagreader import BagError, describe_damage, iter_bag, open_bag
from strip_bag.series import Recording, _take_decoded, decode_joint_state, time_map

N_CHANNELS = 5
GAP_NAMES = [f'gap_{i + 1}' for i in range(N_CHANNELS)]
ACTUATOR_NAMES = [f'actuator_{i + 1}' for i in range(N_CHANNELS)]
KGF = 9.80665
TOPICS = ('/strip/gaps', '/strip/force_command', '/strip/force_applied', '/strip/tension',
          '/strip/coil',
          '/parameter_events', '/diagnostics', '/strip/plant_status', '/strip/schedule')
PLANT, SCHEDULER = '/strip_sim', '/gain_scheduler'


class _Joint:
    def __init__(self):
        self.stamps, self.log_times, self.rows = [], [], []


def _load(bag):
    """The streams identify needs (gaps kept even when the truth is recorded)."""
    from mcap_ros2.decoder import DecoderFactory
    rec = Recording()
    joints = {'/strip/gaps': _Joint(), '/strip/force_command': _Joint(),
              '/strip/force_applied': _Joint()}
    contents, factory, decoders = [], DecoderFactory(), {}
    from strip_bag.series import _decode
    for m in iter_bag(bag, topics=set(TOPICS), reports=rec.reports, contents=contents):
        rec.counts[m.topic] += 1
        try:
            if m.type == 'sensor_msgs/msg/JointState':
                stamp, _, names, pos, _vel, eff = decode_joint_state(m.data)
                j = joints.get(m.topic)
                if j is None:
                    continue
                values = pos if m.topic == '/strip/gaps' else eff
                wanted = GAP_NAMES if m.topic == '/strip/gaps' else ACTUATOR_NAMES
                index = {n: i for i, n in enumerate(names)}
                row = [float(values[index[n]]) if n in index and index[n] < len(values)
                       else math.nan for n in wanted]
                j.stamps.append(stamp)
                j.log_times.append(m.log_time)
                j.rows.append(row)
                rec.joints[m.topic].add(m.log_time, stamp, [], [], [], [])
                continue
            msg = _decode(m, contents[-1], factory, decoders)
        except Exception:  # noqa: BLE001 - a message that does not decode is counted
            rec.undecodable[m.topic] += 1
            continue
        _take_decoded(rec, m, msg)
    for c in contents:
        for a in c.attachments:
            rec.attachments.setdefault(a.name, bytes(a.data))
    return rec, joints


def read_statuses(path, topics=('/strip/plant_status', '/strip/schedule')):
    """[(topic, key-values)] of the DiagnosticStatus messages on ``topics``, in order
    (reads only those topics: quick on a long recording)."""
    from mcap_ros2.decoder import DecoderFactory

    from strip_bag.series import _decode
    bag = open_bag(path)
    contents, factory, decoders, out = [], DecoderFactory(), {}, []
    for m in iter_bag(bag, topics=set(topics), contents=contents):
        try:
            msg = _decode(m, contents[-1], factory, decoders)
        except Exception:  # noqa: BLE001 - skipped like the analysis skips it
            continue
        out.append((m.topic, {kv.key: kv.value for kv in msg.values}))
    return out


def _snapshot(rec, node):
    """A node's parameters from the recorder's snapshot (or the final file), flat."""
    name = node.strip('/')
    for key in (f'parameters/{name}.yaml', 'parameters.yaml', 'params.yaml'):
        text = rec.attachments.get(key)
        if not text:
            continue
        try:
            doc = yaml.safe_load(text.decode(errors='replace')) or {}
        except yaml.YAMLError:
            continue
        for k, v in doc.items():
            if str(k).strip('/') == name and isinstance(v, dict):
                return _flat(v.get('ros__parameters', {}))
    return {}


def _flat(tree, prefix=''):
    out = {}
    for k, v in (tree or {}).items():
        key = f'{prefix}{k}'
        if isinstance(v, dict):
            out.update(_flat(v, key + '.'))
        else:
            out[key] = v
    return out


def _node_defaults(node):
    """Declared defaults of a node's parameters (for values the bag does not carry)."""
    if node == PLANT:
        from strip_model.simulation import RuntimeSettings
        from strip_model.params import StripParameters
        s, p = RuntimeSettings(), StripParameters()
        return {'nominal_gap_m': 0.015, 'strip.thickness_m': p.thickness_m,
                'strip.width_m': p.width_m, 'actuator_model': 'ideal',
                'bias_current_a': 0.65, 'eccentricity.enabled': True,
                'eccentricity.frequency_hz': s.eccentricity_frequency_hz,
                'test_force.ramp_s': s.test_force_ramp_s}
    return {'actuator_model': 'ideal', 'magnet_negative_stiffness_n_per_m': 0.0,
            'magnet_bias_current_a': 0.65, 'magnet_nominal_gap_m': 0.015,
            'magnet_static_force_n': 0.0}


def _scheduler_k_neg(values) -> float:
    """k_neg [N/m] the gain scheduler assumed (its actuator model and magnet settings)."""
    if values.get('actuator_model') == 'electromagnet':
        from strip_model.actuator import electromagnet_negative_stiffness
        return electromagnet_negative_stiffness(
            bias_current_a=float(values['magnet_bias_current_a']),
            nominal_gap_m=float(values['magnet_nominal_gap_m']),
            static_force_n=float(values.get('magnet_static_force_n', 0.0)))
    return float(values.get('magnet_negative_stiffness_n_per_m', 0.0))


def _series(joint, t0_ns):
    t = (np.asarray(joint.stamps, float) - t0_ns) * 1e-9
    rows = np.asarray(joint.rows, float).reshape(-1, N_CHANNELS)
    order = np.argsort(t, kind='stable')
    t, rows = t[order], rows[order]
    keep = np.concatenate([[True], np.diff(t) > 0]) if t.size else np.zeros(0, bool)
    return t[keep], rows[keep]


def _scenario_changes(text, ramp):
    """[(at_s, force, ramp_s)] of the scenario's plant test-force settings."""
    try:
        doc = yaml.safe_load(text) or {}
    except yaml.YAMLError:
        return []
    start = ((doc.get('parameters') or {}).get('strip_sim') or {})
    ramp = float(_flat(start).get('test_force.ramp_s', ramp))
    out = []
    for ev in doc.get('events') or []:
        sets = (ev or {}).get('set') or {}
        plant = _flat(sets.get('plant') or sets.get(PLANT) or {})
        if 'test_force.ramp_s' in plant:
            ramp = float(plant['test_force.ramp_s'])
        force = plant.get('test_force.n')
        if isinstance(force, list) and len(force) == N_CHANNELS:
            out.append((float(ev['at_s']), tuple(float(v) for v in force), ramp))
    return out


def _test_force_changes(rec, plant, to_t, t0_ns):
    """The test-force timeline and how it was timed.

    The plant's parameter events say what it applied; their receive times, mapped onto
    the sample axis, can lag by a second on a loaded machine.  So the scenario's times
    are used for the changes it scheduled (simulated time, lockstep: the plant applies a
    change within a few samples), each checked against an event with the same force;
    without a scenario the events' times are used.
    """
    from strip_model.identification import ForceChange
    ramp = float(plant.get('test_force.ramp_s', 0.3))
    start_force = tuple(float(v) for v in plant.get('test_force.n', [0.0] * N_CHANNELS))
    events = []
    for log, node, name, value in sorted(rec.parameters, key=lambda p: p[0]):
        if node.rstrip('/') != PLANT:
            continue
        if name == 'test_force.ramp_s' and isinstance(value, (int, float)):
            ramp = float(value)
        elif name == 'test_force.n' and isinstance(value, list) and len(value) == N_CHANNELS:
            force = tuple(float(v) for v in value)
            last = events[-1][1] if events else start_force
            if force != last:  # the declaration at start repeats the value
                events.append((max(float(to_t(log)), 0.0), force, ramp))
    text = rec.attachments.get('scenario.yaml', b'').decode(errors='replace')
    planned = _scenario_changes(text, ramp) if text else []
    changes = [ForceChange(0.0, start_force, 0.0)]
    if planned and t0_ns < 1e15:  # lockstep: at_s is simulated time, like the stamps
        offset = t0_ns * 1e-9
        remaining = list(events)
        for at, force, r in planned:
            if force == changes[-1].force_n:
                continue
            match = next((i for i, e in enumerate(remaining) if e[1] == force), None)
            if match is None:
                raise BagError(f'the scenario sets test_force.n = {list(force)} at {at:g} s '
                               'but the plant never reported it (no parameter event): the '
                               'test force did not reach the plant')
            remaining = remaining[match + 1:]
            changes.append(ForceChange(max(at - offset, 0.0), force, r))
        return changes, 'scenario times (checked against the plant parameter events)'
    for t, force, r in events:
        changes.append(ForceChange(t, force, r))
    return changes, 'parameter-event receive times'


def _edges_from_applied(changes, t, extra):
    """Time each change where the applied force (minus the commands) passes half-way from
    the old to the new test force, less half the ramp: when the plant applied it.

    The scheduled times (scenario or parameter events) only bound it: a starved
    scenario node or recorder can be a second late on a loaded machine.  Raises BagError
    when a change never shows in the applied force (it did not reach the actuators).
    """
    from strip_model.identification import ForceChange
    out = [changes[0]]
    for i, c in enumerate(changes[1:], start=1):
        prev = np.asarray(changes[i - 1].force_n)
        new = np.asarray(c.force_n)
        j = int(np.argmax(np.abs(new - prev)))
        step = new[j] - prev[j]
        if abs(step) < 1e-6:
            out.append(c)
            continue
        start = max(c.time_s - 0.05, out[-1].time_s + 0.01)
        end = (changes[i + 1].time_s if i + 1 < len(changes) else t[-1]) + 3.0
        sel = (t >= start) & (t <= end)
        frac = (extra[sel, j] - prev[j]) / step
        hit = np.flatnonzero(frac >= 0.5)
        if not hit.size:
            raise BagError(f'the test force change to {list(c.force_n)} N (scheduled at '
                           f'{c.time_s:.2f} s) never shows in /strip/force_applied: it did '
                           f'not reach actuator {j + 1}')
        t_mid = float(t[sel][hit[0]])
        out.append(ForceChange(max(t_mid - 0.5 * c.ramp_s, 0.0), c.force_n, c.ramp_s))
    return out


def read_commissioning(path):
    """(ExcitationData, context dict) from a commissioning bag; BagError if unusable."""
    from strip_model.identification import ExcitationData
    bag = open_bag(path)
    rec, joints = _load(bag)
    gaps = joints['/strip/gaps']
    if len(gaps.stamps) < 100:
        raise BagError(f'{bag.path}: {len(gaps.stamps)} samples on /strip/gaps: the '
                       'identification needs the recorded gaps of a commissioning run')
    to_t, _ = time_map(rec)
    t0_ns = float(min(gaps.stamps))
    plant = dict(_node_defaults(PLANT), **_snapshot(rec, PLANT))
    sched_found = _snapshot(rec, SCHEDULER)
    sched = dict(_node_defaults(SCHEDULER), **sched_found)
    t, gap = _series(gaps, t0_ns)
    nominal_gap = float(plant.get('nominal_gap_m', 0.015))
    y = nominal_gap - gap
    command = None
    fc = joints['/strip/force_command']
    if fc.stamps:
        tc, cmd = _series(fc, t0_ns)
        command = np.zeros_like(y)
        for j in range(N_CHANNELS):
            ok = np.isfinite(cmd[:, j])
            if ok.any():
                idx = np.clip(np.searchsorted(tc[ok], t, side='right') - 1, 0, ok.sum() - 1)
                command[:, j] = np.where(t >= tc[ok][0], cmd[ok][idx, j], 0.0)
    changes, timing = _test_force_changes(rec, plant, to_t, t0_ns)
    fa = joints['/strip/force_applied']
    if fa.stamps and len(changes) > 1:
        ta, applied = _series(fa, t0_ns)
        held = np.zeros_like(applied) if command is None else np.array(
            [np.interp(ta, t, command[:, j]) for j in range(N_CHANNELS)]).T
        changes = _edges_from_applied(changes, ta, applied - held)
        timing = 'the applied force (/strip/force_applied): ' + timing
    tension = sorted((float(to_t(log)), float(v)) for log, v in
                     rec.scalars.get('/strip/tension', []) if isinstance(v, float))
    if not tension:
        raise BagError(f'{bag.path}: no /strip/tension in the recording: g must be known per '
                       'tension (the scheduler looks it up by the tension reading)')
    coil = rec.scalars.get('/strip/coil', [])
    width = float(sched.get('width_m', plant.get('strip.width_m', 1.2)))
    thickness = float(sched.get('thickness_m', plant.get('strip.thickness_m', 0.8e-3)))
    if coil and isinstance(coil[-1][1], list) and len(coil[-1][1]) >= 2:
        width, thickness = float(coil[-1][1][0]), float(coil[-1][1][1])
    roll_hz = None
    if plant.get('eccentricity.enabled', True):
        roll_hz = float(plant.get('eccentricity.frequency_hz', 5.0))
    # faults that spoil the identification: the plant's errors (a sensor fault, a
    # contact), a guard trip; other nodes' errors (a controller's late input in a loaded
    # lockstep run: its command is recorded either way) are listed as warnings
    faults, warnings = [], []
    span = (changes[1].time_s if len(changes) > 1 else 0.0, float(t[-1]))
    for log, topic, level, name, message, kv in rec.events:
        ts = float(to_t(log))
        if not span[0] <= ts <= span[1]:
            continue
        contact = str(kv.get('contact', '')).lower() not in ('', 'none', 'false', '0')
        tripped = str(kv.get('guard_tripped', '')).lower() == 'true'
        plant_error = level >= 2 and ('strip_sim' in (name or '') or topic ==
                                      '/strip/plant_status')
        if contact or tripped or plant_error:
            faults.append((ts, name or topic, message))
        elif level >= 2:
            warnings.append((ts, name or topic, message))
    data = ExcitationData(t, y, command, changes, tension)
    context = {'bag': str(bag.path), 'files': [f.name for f in bag.files],
               'damage': describe_damage(rec.reports), 'faults': faults,
               'warnings': warnings,
               'nominal_gap_m': nominal_gap, 'width_m': width, 'thickness_m': thickness,
               'k_neg_model_n_per_m': _scheduler_k_neg(sched),
               'scheduler_parameters_found': bool(sched_found), 'roll_hz': roll_hz,
               'plant_actuator_model': plant.get('actuator_model'),
               'counts': dict(rec.counts), 'sample_period_s': float(np.median(np.diff(t))),
               'command_recorded': command is not None, 'timing': timing}
    return data, context


OFFSET_MIN_TENSIONS = 3
"""Tensions a recording needs for the tension-reading offset to be fitted (with fewer it
is held at ``tension_offset_n``, 0 unless given)."""


def identify(path, out=None, roll_hz=None, tension_offset_n=None):
    """Identify, write the report (and the calibration when valid); returns the result dict.

    The tension-reading offset is fitted when the recording has g at
    ``OFFSET_MIN_TENSIONS`` tensions or more and no ``tension_offset_n`` [N] is given (a
    known offset, then held); else it is held at ``tension_offset_n`` or 0.

    Raises BagError (no calibration written, a stale one in ``out`` removed) when the
    recording lacks the excitation or holds a fault during it.
    """
    from strip_model.identification import (
        IdentificationError,
        estimate_dc_gain,
        fit_calibration,
        k_crit_with_sigma,
        model_modes,
        quiet_windows,
        ssi_modes,
    )
    from strip_model.params import StripParameters
    from strip_model.stability import k_crit_equal
    bag = open_bag(path)
    out = Path(out) if out else (bag.path / 'identification' if bag.path.is_dir()
                                 else bag.path.with_name(bag.path.stem + '-identification'))
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise BagError(f'cannot write {out}: {exc.strerror or exc}') from None
    stale = out / 'calibration.yaml'
    try:
        data, ctx = read_commissioning(bag.path)
        if ctx['damage']:
            raise BagError(f'{bag.path}: the recording is damaged ({ctx["damage"]}); '
                           'identify a complete copy (strip-bag recover)')
        if ctx['faults']:
            ts, src, msg = ctx['faults'][0]
            raise BagError(f'{bag.path}: a fault during the test: {src} at {ts:.2f} s: '
                           f'{msg} ({len(ctx["faults"])} fault report(s)); a calibration '
                           'needs a fault-free commissioning run')
        if roll_hz is not None:
            ctx['roll_hz'] = roll_hz
        try:
            estimates = estimate_dc_gain(data, roll_hz=ctx['roll_hz'])
        except IdentificationError as exc:
            raise BagError(f'{bag.path}: {exc}') from None
        params = StripParameters(width_m=ctx['width_m'], thickness_m=ctx['thickness_m'])
        fit_offset = tension_offset_n is None and len(estimates) >= OFFSET_MIN_TENSIONS
        fit = fit_calibration(estimates, params, ctx['k_neg_model_n_per_m'],
                              source={'bag': ctx['bag'], 'files': ctx['files']},
                              tension_offset_n=tension_offset_n or 0.0,
                              fit_offset=fit_offset)
    except BagError:
        if stale.exists():
            stale.unlink()
        raise
    cal = fit.calibration
    tensions = []
    for e in estimates:
        km, ks = k_crit_with_sigma(e.g_sym, e.covariance)
        from strip_model.identification import model_dc_gain
        g_nom = model_dc_gain(params, e.tension_reading_n, ctx['k_neg_model_n_per_m'], 1, 1)
        g_cal = cal.dc_gain(params, e.tension_reading_n)
        tensions.append({
            'tension_reading_n': e.tension_reading_n,
            'tension_true_n': cal.true_tension(e.tension_reading_n),
            'g_measured_m_per_n': e.g_sym.tolist(), 'g_sigma_m_per_n': e.sigma_sym.tolist(),
            'g_as_measured_m_per_n': e.g.tolist(),
            'g_nominal_m_per_n': g_nom.tolist(), 'g_calibrated_m_per_n': g_cal.tolist(),
            'k_crit_measured_n_per_m': km, 'k_crit_sigma_n_per_m': ks,
            'k_crit_nominal_n_per_m': k_crit_equal(g_nom),
            'k_crit_calibrated_n_per_m': k_crit_equal(g_cal),
            'plateaus': e.n_windows, 'chi2_per_output': e.chi2.tolist(),
            'nonlinearity_per_actuator': e.nonlinearity.tolist(),
            'reciprocity_sigma': e.reciprocity, 'max_test_force_n': e.max_force_n,
            'max_displacement_m': e.max_displacement_m})
    modes = []
    for w in quiet_windows(data):
        sel = (data.time_s >= w.start_s) & (data.time_s < w.end_s)
        entry = {'tension_reading_n': w.tension_n, 'start_s': w.start_s, 'end_s': w.end_s}
        try:
            found = ssi_modes(data.displacement_m[sel], 1.0 / ctx['sample_period_s'])
            entry['measured'] = [{'frequency_hz': m.frequency_hz, 'damping': m.damping,
                                  'frequency_spread_hz': m.frequency_sigma_hz,
                                  'damping_spread': m.damping_sigma, 'support': m.support,
                                  'harmonic': m.harmonic} for m in found]
        except IdentificationError as exc:
            entry['measured'], entry['note'] = [], str(exc)
        if not any(not m['harmonic'] for m in entry['measured']):
            entry.setdefault('note', 'no strip mode above the noise (the quiet stretch '
                             'needs ambient excitation, e.g. the air knife)')
        entry['nominal'] = [{'frequency_hz': f, 'damping': z} for f, z in
                            model_modes(params, w.tension_n, ctx['k_neg_model_n_per_m'])]
        entry['calibrated'] = [{'frequency_hz': f, 'damping': z} for f, z in model_modes(
            params, cal.true_tension(w.tension_n), cal.negative_stiffness_n_per_m,
            cal.thickness_scale)]
        modes.append(entry)
    sd = np.sqrt(np.diag(fit.covariance))
    result = {
        'bag': ctx['bag'], 'nominal': {'width_m': ctx['width_m'],
                                       'thickness_m': ctx['thickness_m'],
                                       'k_neg_n_per_m': ctx['k_neg_model_n_per_m']},
        'roll_hz': ctx['roll_hz'], 'command_recorded': ctx['command_recorded'],
        'test_force_timing': ctx['timing'],
        'warnings': [{'time_s': ts, 'source': src, 'message': msg}
                     for ts, src, msg in ctx['warnings'][:50]],
        'warning_count': len(ctx['warnings']),
        'tensions': tensions, 'modes': modes,
        'fit': {'names': list(fit.names), 'values': [
                    *cal.negative_stiffness_n_per_m, cal.tension_reading_scale,
                    cal.thickness_scale] + ([cal.tension_reading_offset_n] if fit_offset
                                            else []), 'sigma': sd.tolist(), 'chi2': fit.chi2,
                'tension_reading_offset': (
                    'fitted' if fit_offset else
                    f'held at {cal.tension_reading_offset_n:g} N (' + (
                        'given' if tension_offset_n is not None else
                        f'fitted from {OFFSET_MIN_TENSIONS} tensions or more only') + ')'),
                'residual_rel': fit.residual_rel, 'correlation': fit.correlation.tolist()},
        'calibration_file': str(out / 'calibration.yaml')}
    cal.save(out / 'calibration.yaml')
    (out / 'identification.json').write_text(json.dumps(result, indent=1))
    plots = _plots(result, out)
    _write_report(result, cal, fit, out, plots)
    return result


def summary(result) -> str:
    lines = ['tension reading | K_crit measured | nominal model | calibrated | plateaus',
             '---|---|---|---|---']
    for t in result['tensions']:
        lines.append(f'{t["tension_reading_n"] / KGF:.0f} kgf | '
                     f'{t["k_crit_measured_n_per_m"]:.1f} +- {t["k_crit_sigma_n_per_m"]:.1f} '
                     f'N/m | {t["k_crit_nominal_n_per_m"]:.1f} N/m | '
                     f'{t["k_crit_calibrated_n_per_m"]:.1f} N/m | {t["plateaus"]}')
    f = result['fit']
    lines.append('fit: ' + ', '.join(f'{n} = {v:.4g} +- {s:.2g}' for n, v, s in
                                      zip(f['names'], f['values'], f['sigma'])))
    lines.append(f'wrote {result["calibration_file"]} and report.md')
    return '\n'.join(lines)


def _plots(result, out):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    plots = []
    tensions = result['tensions']
    n = len(tensions)
    fig, axes = plt.subplots(1, n, figsize=(5.5 * n, 4.2), squeeze=False)
    for ax, t in zip(axes[0], tensions):
        g = np.array(t['g_measured_m_per_n']) * 1e3
        s = np.array(t['g_sigma_m_per_n']) * 1e3
        gn = np.array(t['g_nominal_m_per_n']) * 1e3
        gc = np.array(t['g_calibrated_m_per_n']) * 1e3
        x = np.arange(1, N_CHANNELS + 1)
        for j in range(N_CHANNELS):
            color = plt.cm.viridis(j / N_CHANNELS)
            ax.errorbar(x + 0.04 * (j - 2), g[:, j], yerr=3 * s[:, j], fmt='o', ms=4,
                        color=color, label=f'actuator {j + 1} measured (3 sigma)')
            ax.plot(x, gn[:, j], ':', color=color)
            ax.plot(x, gc[:, j], '-', color=color, lw=0.8)
        ax.set_title(f'{t["tension_reading_n"] / KGF:.0f} kgf reading: g measured (dots), '
                     'nominal (dotted), calibrated (line)', fontsize=8)
        ax.set_xlabel('sensor')
        ax.set_ylabel('g [mm/N]')
        ax.set_xticks(x)
    axes[0][0].legend(fontsize=6)
    plots.append(_save(fig, out / 'g_measured_vs_model.png'))

    fig, ax = plt.subplots(figsize=(7, 4.2))
    tr = [t['tension_reading_n'] / KGF for t in tensions]
    ax.errorbar(tr, [t['k_crit_measured_n_per_m'] for t in tensions],
                yerr=[3 * t['k_crit_sigma_n_per_m'] for t in tensions], fmt='o', color='k',
                label='measured (3 sigma)')
    ax.plot(tr, [t['k_crit_nominal_n_per_m'] for t in tensions], 's:', label='nominal model')
    ax.plot(tr, [t['k_crit_calibrated_n_per_m'] for t in tensions], 'd-',
            label='calibrated model')
    ax.set_xlabel('tension reading [kgf]')
    ax.set_ylabel('K_crit [N/m]')
    ax.legend()
    ax.set_title('Stability limit K_crit = 1/lambda_max(g)')
    plots.append(_save(fig, out / 'k_crit.png'))

    fig, ax = plt.subplots(figsize=(7, 4.2))
    for m in result['modes']:
        tk = m['tension_reading_n'] / KGF
        meas = [x['frequency_hz'] for x in m['measured'] if not x['harmonic']]
        ax.plot([tk] * len(meas), meas, 'ko', label=None)
        ax.plot([tk] * len(m['nominal']), [x['frequency_hz'] for x in m['nominal']], 'b_',
                ms=14)
        ax.plot([tk] * len(m['calibrated']), [x['frequency_hz'] for x in m['calibrated']],
                'r_', ms=10)
    ax.plot([], [], 'ko', label='measured (SSI, quiet stretch)')
    ax.plot([], [], 'b_', ms=14, label='nominal model')
    ax.plot([], [], 'r_', ms=10, label='calibrated model')
    ax.set_xlabel('tension reading [kgf]')
    ax.set_ylabel('frequency [Hz]')
    ax.set_ylim(0, 45)
    ax.legend(fontsize=8)
    ax.set_title('Natural frequencies seen at the sensors')
    plots.append(_save(fig, out / 'frequencies.png'))

    f = result['fit']
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    k = np.array(f['values'][:N_CHANNELS])
    ks = np.array(f['sigma'][:N_CHANNELS])
    axes[0].bar(np.arange(1, N_CHANNELS + 1), k, yerr=3 * ks, color='tab:orange')
    axes[0].axhline(result['nominal']['k_neg_n_per_m'], color='k', ls=':',
                    label='nominal k_neg')
    axes[0].set_xlabel('actuator')
    axes[0].set_ylabel('negative stiffness [N/m]')
    axes[0].legend(fontsize=8)
    vals = np.array(f['values'][N_CHANNELS:N_CHANNELS + 2])
    sig = np.array(f['sigma'][N_CHANNELS:N_CHANNELS + 2])
    axes[1].errorbar([0, 1], vals, yerr=3 * sig, fmt='o')
    axes[1].axhline(1.0, color='k', ls=':')
    axes[1].set_xticks([0, 1])
    axes[1].set_xticklabels(['tension reading scale', 'thickness scale'])
    axes[1].set_xlim(-0.5, 1.5)
    fig.suptitle('Fitted parameters (3 sigma bars)')
    plots.append(_save(fig, out / 'parameters.png'))
    return plots


def _save(fig, path):
    import matplotlib.pyplot as plt
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def _write_report(result, cal, fit, out, plots):
    nom = result['nominal']
    lines = [f'# Commissioning identification: {Path(result["bag"]).name}', '',
             f'- bag: `{result["bag"]}`',
             f'- nominal model: width {nom["width_m"]:g} m, thickness '
             f'{nom["thickness_m"] * 1e3:g} mm, k_neg {nom["k_neg_n_per_m"]:.1f} N/m per '
             'actuator (what the scheduler assumed)',
             f'- roll tone fitted out at {result["roll_hz"]} Hz; controller commands '
             + ('included in the force' if result['command_recorded'] else 'not recorded '
                '(control off assumed)'),
             f'- test-force changes timed by {result["test_force_timing"]}',
             f'- calibration: `{result["calibration_file"]}` (gain_scheduler parameter '
             '`model_calibration_file`)', '',
             '## Stability limit', '', '| tension reading | true tension (fit) | K_crit '
             'measured | nominal model | calibrated model | plateaus |',
             '|---|---|---|---|---|---|']
    for t in result['tensions']:
        lines.append(
            f'| {t["tension_reading_n"]:.0f} N ({t["tension_reading_n"] / KGF:.0f} kgf) | '
            f'{t["tension_true_n"]:.0f} N | {t["k_crit_measured_n_per_m"]:.1f} +- '
            f'{t["k_crit_sigma_n_per_m"]:.1f} N/m | {t["k_crit_nominal_n_per_m"]:.1f} N/m '
            f'({100 * (t["k_crit_nominal_n_per_m"] / t["k_crit_measured_n_per_m"] - 1):+.1f}'
            f' %) | {t["k_crit_calibrated_n_per_m"]:.1f} N/m '
            f'({100 * (t["k_crit_calibrated_n_per_m"] / t["k_crit_measured_n_per_m"] - 1):+.2f}'
            f' %) | {t["plateaus"]} |')
    lines += ['', 'Uncertainties are one standard deviation (plateau scatter, noise and roll '
              'tone residue, with the correlation between sensors).', '',
              '## Measured DC gain g [mm/N]', '']
    for t in result['tensions']:
        g = np.array(t['g_measured_m_per_n']) * 1e3
        s = np.array(t['g_sigma_m_per_n']) * 1e3
        lines += [f'At {t["tension_reading_n"] / KGF:.0f} kgf (reading); max test force '
                  f'{t["max_test_force_n"]:g} N, largest displacement '
                  f'{t["max_displacement_m"] * 1e3:.2f} mm, gain change at the largest '
                  'force ' + ', '.join(f'{100 * v:+.1f} %' for v in
                                       t['nonlinearity_per_actuator']), '',
                  '| sensor \\ actuator | ' + ' | '.join(str(j + 1) for j in range(5)) + ' |',
                  '|---' * 6 + '|']
        for i in range(N_CHANNELS):
            lines.append(f'| {i + 1} | ' + ' | '.join(f'{g[i, j]:.5f} +- {s[i, j]:.5f}'
                                                      for j in range(N_CHANNELS)) + ' |')
        lines.append('')
    f = result['fit']
    lines += ['## Fitted parameters', '', '| parameter | value | sigma |', '|---|---|---|']
    for name, v, s in zip(f['names'], f['values'], f['sigma']):
        unit = ' N/m' if name.startswith('k_') else ' N' if name.endswith('_n') else ''
        lines.append(f'| {name} | {v:.5g}{unit} | {s:.2g}{unit} |')
    lines += ['', f'Tension-reading offset: {f["tension_reading_offset"]}. Reduced chi-square '
              f'{f["chi2"]:.2f}; largest residual of g '
              f'{100 * f["residual_rel"]:.2f} % of its largest entry.', '',
              '## Natural frequencies (quiet stretches)', '']
    for m in result['modes']:
        meas = ', '.join(f'{x["frequency_hz"]:.2f} Hz (zeta {x["damping"]:.3f})'
                         + (' roll/forced tone' if x['harmonic'] else '')
                         for x in m['measured']) or 'none'
        lines += [f'- {m["tension_reading_n"] / KGF:.0f} kgf, {m["start_s"]:.1f}-'
                  f'{m["end_s"]:.1f} s: measured {meas}' + (f' ({m["note"]})'
                                                            if m.get('note') else ''),
                  '  - nominal model: ' + ', '.join(f'{x["frequency_hz"]:.2f}' for x in
                                                    m['nominal'][:6]) + ' Hz',
                  '  - calibrated model: ' + ', '.join(f'{x["frequency_hz"]:.2f}' for x in
                                                       m['calibrated'][:6]) + ' Hz']
    if result['warning_count']:
        first = result['warnings'][0]
        lines += ['', f'{result["warning_count"]} ERROR report(s) of other nodes during the '
                  f'test (not faults of the plant; the first: {first["source"]} at '
                  f'{first["time_s"]:.2f} s: {first["message"]}).']
    lines += ['', '## Plots', '']
    lines += [f'![{p.stem}]({p.name})' for p in plots]
    (out / 'report.md').write_text('\n'.join(lines) + '\n')
