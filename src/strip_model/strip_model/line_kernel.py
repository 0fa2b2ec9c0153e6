"""Compiled inner loop of the in-process line (strip_model.line_simulation), numba.

Why compiled: a sample of the line is a modal plant step (about 800 oscillators, two
substeps), five PPF + integral channels and the sensors; in Python each of these is a
handful of numpy calls of some microseconds, about 100 us a sample, 10x real time.  The
goal of the in-process simulator is 200x (5 us a sample), which only a loop without the
interpreter reaches.  The loop does the arithmetic of StripSimulation.step (modal plant,
actuator model, mismatch stiffness, disturbances, contact latch, sensors) and of
InputSupervisor.answer / ChannelController.step (dc_matched PPF, backward-Euler or
trapezoid integral, gain-transfer offset, conditional integration, saturation, bad
samples answered with zero; both operator modes on) in the same order of operations;
the state lives in the core objects and is read before and written back after each
block, so the two engines can alternate, and tests/core/test_line_simulation.py keeps
them equal sample by sample.
Anything the loop does not cover (the 'zoh' PPF form, a roll-tone rejector, a channel
in a supervision fault, vibration or flatness control switched off by the operator) runs
on the Python engine.
"""

from __future__ import annotations

import math

import numpy as np

try:
    import numba
except ImportError:  # pragma: no cover - numba is pinned in requirements
    numba = None

TWO_PI = 2.0 * math.pi


def _kernel(n, k0, dt, dt_ns, substeps, h,
            eta, eta_dot, a11, a12, a21, a22, b1, b2, mode_input, c_modal,
            z_cur, v_cur, gaps_cur, applied_cur,
            ch_idx, gap_lo, gap_hi, nominal_gap,
            cstate, cset, last_good_ns, first_dt,
            delay, pending, has_pending,
            timed_out, force_limit, electromagnet, em_c0, em_ib2, em_imax, em_km, em_g0,
            em_min_gap, k_mis,
            ecc_on, ecc_amp, ecc_f, ecc_phase_off, phase, air, air_rms, air_on, crossbow,
            test_force, testing, contact_limit, contact,
            noise, noise_m, offsets, fault_channel,
            out_gaps, out_z, out_v, out_applied, out_cmd, counters):
    """Advance n samples (see the module docstring).  Returns the roll phase."""
    n_out = c_modal.shape[0]
    nm = eta.size
    nc = ch_idx.size
    u = np.zeros(8)
    command = np.zeros(n_out)
    force = np.zeros(n_out)
    force_sum = np.zeros(n_out)
    z = np.zeros(n_out)
    for i in range(n):
        stamp = (k0 + i) * dt_ns
        for j in range(n_out):
            out_gaps[i, j] = gaps_cur[j]
            out_z[i, j] = z_cur[j]
            out_v[i, j] = v_cur[j]
            out_applied[i, j] = applied_cur[j]
        # --- the controllers answer sample k0 + i ------------------------------------
        for c in range(nc):
            gap = gaps_cur[ch_idx[c]]
            counters[c, 0] += 1
            if not (math.isfinite(gap) and gap_lo <= gap <= gap_hi):
                counters[c, 1] += 1
                counters[c, 4] += 1  # rejected readings since the last good one
                counters[c, 5] = 0  # the last sample was not good
                out_cmd[i, ch_idx[c]] = 0.0
                continue
            counters[c, 5] = 1
            if last_good_ns[c] < 0:
                step_dt = first_dt
            else:
                step_dt = (stamp - last_good_ns[c]) * 1e-9
            w = nominal_gap - gap
            # cstate: y1 y2 p1 p2 offset integrator last_error saturated force restarts
            # cset: k_ppf k_int w_ref limit tau trapezoid omega xi restart_interval
            dt_int = step_dt
            if step_dt > cset[c, 8]:
                cstate[c, 0] = 0.0
                cstate[c, 1] = 0.0
                cstate[c, 2] = 0.0
                cstate[c, 3] = 0.0
                cstate[c, 4] = 0.0
                cstate[c, 9] += 1.0
                cstate[c, 6] = w - cset[c, 2]
                dt_int = cset[c, 8]
            om = cset[c, 6]
            xi = cset[c, 7]
            wd = om * math.sqrt(1 - xi ** 2)
            decay = math.exp(-xi * om * step_dt)
            pp = -2 * decay * math.cos(wd * step_dt)
            qq = decay * decay
            bb1 = 1.0 + pp + qq
            p = 0.0 * w + bb1 * cstate[c, 0] + 0.0 * cstate[c, 1] - pp * cstate[c, 2] \
                - qq * cstate[c, 3]
            cstate[c, 1] = cstate[c, 0]
            cstate[c, 0] = w
            cstate[c, 3] = cstate[c, 2]
            cstate[c, 2] = p
            if cstate[c, 4] != 0.0:
                tau = cset[c, 4]
                cstate[c, 4] = cstate[c, 4] * math.exp(-step_dt / tau) if tau > 0 else 0.0
                if abs(cstate[c, 4]) < 1e-9:
                    cstate[c, 4] = 0.0
            u_ppf = cset[c, 0] * p + cstate[c, 4]
            cstate[c, 10] = u_ppf
            error = w - cset[c, 2]
            if cset[c, 5] > 0:
                delta = -cset[c, 1] * dt_int * 0.5 * (error + cstate[c, 6])
            else:
                delta = -cset[c, 1] * dt_int * error
            cstate[c, 6] = error
            limit = cset[c, 3]
            trial = u_ppf + cstate[c, 5] + delta
            if not (abs(trial) > limit and delta * trial > 0):
                cstate[c, 5] = min(max(cstate[c, 5] + delta, -limit), limit)
            total = u_ppf + cstate[c, 5]
            sat = abs(total) > limit
            cstate[c, 7] = 1.0 if sat else 0.0
            if sat:
                counters[c, 2] += 1
            f = min(max(total, -limit), limit)
            if not math.isfinite(f):
                for q in range(9):
                    cstate[c, q] = 0.0
                cstate[c, 10] = 0.0
                f = 0.0
            cstate[c, 8] = f
            last_good_ns[c] = stamp
            counters[c, 4] = 0
            out_cmd[i, ch_idx[c]] = f
        # --- the plant applies the answer (or the previous one) and steps -------------
        if delay:
            if has_pending[0]:
                for j in range(n_out):
                    command[j] = pending[j]
            for j in range(n_out):
                pending[j] = out_cmd[i, j]
            has_pending[0] = True
        else:
            for j in range(n_out):
                command[j] = out_cmd[i, j]
        over = False
        for j in range(n_out):
            if timed_out[j]:
                command[j] = 0.0
            if abs(command[j]) > force_limit:
                over = True
        if over:
            counters[0, 3] += 1
        t0 = (k0 + i) * dt
        for j in range(n_out):
            z[j] = z_cur[j]
            force_sum[j] = 0.0
        for s in range(substeps):
            if contact[0] > 0:
                break
            ts = t0 + (s + 0.5) * h
            for j in range(n_out):
                total = command[j]
                if testing:
                    total = total + test_force[i * substeps + s, j]
                if electromagnet:
                    fc = min(max(total, -force_limit), force_limit)
                    it = math.sqrt(em_ib2 + max(fc, 0.0) / em_c0)
                    ib = math.sqrt(em_ib2 + max(-fc, 0.0) / em_c0)
                    it = min(it, em_imax)
                    ib = min(ib, em_imax)
                    gt = max(em_g0 - z[j], em_min_gap)
                    gb = max(em_g0 + z[j], em_min_gap)
                    fa = em_km * (it ** 2 / gt ** 2 - ib ** 2 / gb ** 2)
                else:
                    fa = min(max(total, -force_limit), force_limit)
                force[j] = fa + k_mis[j] * z[j]
                force_sum[j] += force[j]
                u[j] = force[j]
            u[5] = ecc_amp * math.sin(phase + TWO_PI * ecc_f * (ts - t0) + ecc_phase_off) \
                if ecc_on else 0.0
            u[6] = air_rms * air[i * substeps + s] if air_on else 0.0
            u[7] = crossbow
            for m in range(nm):
                fm = u[mode_input[m]]
                e = eta[m]
                ed = eta_dot[m]
                eta[m] = a11[m] * e + a12[m] * ed + b1[m] * fm
                eta_dot[m] = a21[m] * e + a22[m] * ed + b2[m] * fm
            big = 0.0
            for j in range(n_out):
                acc = 0.0
                for m in range(nm):
                    acc += c_modal[j, m] * eta[m]
                z[j] = acc
                if abs(acc) > big:
                    big = abs(acc)
            if big >= contact_limit:
                ch = 0
                for j in range(n_out):
                    if abs(z[j]) > abs(z[ch]):
                        ch = j
                contact[0] = 1.0
                contact[1] = t0 + (s + 1) * h
                contact[2] = ch + 1
                contact[3] = 1.0 if z[ch] > 0 else -1.0
                for m in range(nm):
                    eta_dot[m] = 0.0
        phase = (phase + TWO_PI * ecc_f * dt) % TWO_PI
        for j in range(n_out):
            applied_cur[j] = force_sum[j] / substeps if contact[0] == 0 else 0.0
        if contact[0] > 0:
            for j in range(n_out):
                acc = 0.0
                for m in range(nm):
                    acc += c_modal[j, m] * eta[m]
                z[j] = min(max(acc, -nominal_gap), nominal_gap)
        for j in range(n_out):
            acc = 0.0
            for m in range(nm):
                acc += c_modal[j, m] * eta_dot[m]
            v_cur[j] = acc
            z_cur[j] = z[j]
            g = nominal_gap - z[j] + offsets[j]
            if noise_m > 0:
                g = g + noise_m * noise[i, j]
            g = min(max(g, 0.0), 2 * nominal_gap)
            if fault_channel == j + 1:
                g = math.nan
            gaps_cur[j] = g
    return phase


if numba is not None:
    kernel = numba.njit(cache=True, fastmath=False)(_kernel)
else:  # pragma: no cover
    kernel = _kernel


class CompiledEngine:
    """Steps blocks of samples of a LineSimulation with :func:`kernel` (module doc)."""

    def __init__(self, line):
        self.line = line
        sim = line.sim
        self.n_out = sim.n_act
        c = sim.config
        self.nominal_gap = c.nominal_gap_m
        self.contact_limit = c.nominal_gap_m - c.contact_gap_m
        self.ch_idx = np.array([ch - 1 for ch in line.channels], dtype=np.int64)
        nc = self.ch_idx.size
        self.cstate = np.zeros((nc, 11))
        self.cset = np.zeros((nc, 9))
        self.last_good_ns = np.full(nc, -1, dtype=np.int64)
        self.counters = np.zeros((max(nc, 1), 6), dtype=np.int64)
        self.contact = np.zeros(4)
        self.pending = np.zeros(self.n_out)
        self.has_pending = np.zeros(1, dtype=np.bool_)
        self.z_cur = self.v_cur = self.gaps_cur = self.applied_cur = None
        act = sim.actuator
        self.electromagnet = c.actuator_model == 'electromagnet'
        if self.electromagnet:
            self.em = (act.coefficient / act.nominal_gap_m ** 2, act.bias_current_a ** 2,
                       act.max_current_a, act.coefficient, act.nominal_gap_m, act.min_gap_m)
        else:
            self.em = (1.0, 0.0, 1.0, 0.0, 1.0, 1.0)
        self._compile_s = 0.0

    def plant_changed(self) -> None:
        """The plant's matrices changed (a tension): read at the next block."""

    def controllers_changed(self) -> None:
        """Settings of the controllers changed: read at the next block."""

    def supported(self) -> str:
        """'' when the loop covers the line's present state, else why not."""
        for ch in self.line.supervised:
            ctrl = ch.controller
            if ctrl.settings.ppf_form != 'dc_matched':
                return f'PPF form {ctrl.settings.ppf_form}'
            if ctrl.tone is not None and (ctrl.tone.settings.enabled or ctrl.tone.frequency_hz):
                return 'roll-tone rejector'
            if ch.faulted:
                return 'channel in a supervision fault'
            if not (getattr(ctrl, 'vibration_on', True) and getattr(ctrl, 'flatness_on', True)
                    and getattr(ctrl, 'ppf_weight', 1.0) == 1.0):
                return 'an operator mode (vibration or flatness control off or ramping)'
        return ''

    def _pull(self) -> None:
        line = self.line
        sup = line.supervisor
        for c, ch in enumerate(line.supervised):
            ctrl = ch.controller
            s = ctrl.settings
            self.cstate[c] = (ctrl._y1, ctrl._y2, ctrl._p1, ctrl._p2, ctrl.offset_n,
                              ctrl.integrator_n, ctrl._last_error, float(ctrl.saturated),
                              ctrl.force_n, ctrl.restarts, getattr(ctrl, '_u_ppf', 0.0))
            self.cset[c] = (s.k_ppf, s.k_int, s.w_ref_m, s.force_limit_n,
                            s.gain_transfer_time_s, float(s.integral_form == 'trapezoid'),
                            s.omega_f, s.filter_damping, s.restart_interval_s)
            self.last_good_ns[c] = -1 if ch.last_good_stamp_ns is None else \
                ch.last_good_stamp_ns
            self.counters[c, :3] = (ch.counts['samples'], ch.counts['bad_samples'],
                                    ch.counts['saturated_samples'])
            self.counters[c, 4] = getattr(ch, 'bad_since_good', 0)
            self.counters[c, 5] = int(getattr(ch, 'last_sample_good', False))
        self.first_dt = sup.rules.sample_period_s
        r = sup.rules
        self.gap_lo, self.gap_hi, self.rule_gap = r.gap_valid_min_m, r.gap_valid_max_m, \
            r.nominal_gap_m

    def _push(self, n: int, k: int, stamps_last: int) -> None:
        line = self.line
        sup = line.supervisor
        for c, ch in enumerate(line.supervised):
            ctrl = ch.controller
            (ctrl._y1, ctrl._y2, ctrl._p1, ctrl._p2, ctrl.offset_n, ctrl.integrator_n,
             ctrl._last_error, sat, ctrl.force_n, restarts, ctrl._u_ppf) = \
                (float(x) for x in self.cstate[c])
            ctrl.saturated = bool(sat)
            ctrl.restarts = int(restarts)
            ch.last_good_stamp_ns = None if self.last_good_ns[c] < 0 else \
                int(self.last_good_ns[c])
            if ch.last_good_stamp_ns is not None:
                ch.ever_good = True
                ch.last_good_wall = ch.last_good_stamp_ns * 1e-9
            ch.counts['samples'], ch.counts['bad_samples'], ch.counts['saturated_samples'] = \
                (int(x) for x in self.counters[c, :3])
            if hasattr(ch, 'bad_since_good'):
                ch.bad_since_good = int(self.counters[c, 4])
                ch.last_sample_good = bool(self.counters[c, 5])
        sup.last_stamp_ns = stamps_last

    def run(self, k: int, n: int):
        """Samples k .. k+n-1: (gaps, z, v, applied, commands), each (n, 5)."""
        line = self.line
        why = self.supported()
        if why:
            return line._run_python(k, n)
        sim = line.sim
        if line._first:
            line._sample = sim.current_sample()
            line._first = False
        if True:  # the present sample, whichever engine made it
            smp = line._sample
            self.z_cur, self.v_cur = smp.displacement_m.copy(), smp.velocity_m_s.copy()
            self.gaps_cur, self.applied_cur = smp.gaps_m.copy(), smp.force_applied_n.copy()
        self._pull()
        c, s, plant = sim.config, sim.settings, sim.plant
        subs = c.substeps
        noise = sim._rng.standard_normal((n, self.n_out)) if s.sensor_noise_m > 0 else \
            np.zeros((1, 1))
        air = sim._air_knife_source().take(n * subs) if s.air_knife_enabled else np.zeros(1)
        testing = sim._test_start_s > -math.inf or any(s.test_force_n)
        if testing:
            ts = (k + np.arange(n)[:, None]) * c.sample_period_s + \
                (np.arange(subs)[None, :] + 0.5) * c.internal_step_s
            test = np.array([sim.test_force(t) for t in ts.ravel()])
        else:
            test = np.zeros((1, self.n_out))
        crossbow = s.crossbow_depth_m * sim._crossbow_per_m if s.crossbow_enabled else 0.0
        timed_out = sim.timed_out_channels()
        timed_out[self.ch_idx] = False  # the channels answer every sample
        # the command in force for the next step (delay: it answered the previous sample)
        self.pending[:] = sim.command_n
        self.has_pending[0] = True
        if sim.contact is not None:
            self.contact[:] = (1.0, sim.contact[0], sim.contact[1],
                               1.0 if sim.contact[2] == '+z' else -1.0)
        out = [np.empty((n, self.n_out)) for _ in range(5)]
        out[4][:] = 0.0
        em = self.em
        phase = kernel(n, k, c.sample_period_s, line.dt_ns, subs, c.internal_step_s,
                       plant.eta, plant.eta_dot, plant.a11, plant.a12, plant.a21, plant.a22,
                       plant.b1, plant.b2, plant.mode_input, plant.c_disp_modal,
                       self.z_cur, self.v_cur, self.gaps_cur, self.applied_cur,
                       self.ch_idx, self.gap_lo, self.gap_hi, self.rule_gap,
                       self.cstate, self.cset, self.last_good_ns, self.first_dt,
                       line.delay > 0, self.pending, self.has_pending,
                       timed_out, c.force_limit_n, self.electromagnet, em[0], em[1], em[2],
                       em[3], em[4], em[5], sim._k_mismatch,
                       s.eccentricity_enabled, s.eccentricity_amplitude_n,
                       s.eccentricity_frequency_hz, s.eccentricity_phase_rad,
                       sim._eccentricity_phase_rad, air, s.air_knife_rms_n,
                       s.air_knife_enabled, crossbow, test, testing, self.contact_limit,
                       self.contact, noise, s.sensor_noise_m,
                       np.asarray(s.sensor_offset_m[:self.n_out], dtype=float),
                       s.sensor_fault_channel, *out, self.counters)
        sim._eccentricity_phase_rad = phase
        sim.step_index += n
        sim.command_time_s[self.ch_idx] = sim.time_s - c.sample_period_s
        sim.command_n[self.ch_idx] = out[4][-1, self.ch_idx]
        sim.saturated_samples += int(self.counters[0, 3])
        self.counters[0, 3] = 0
        sim.last_force_n = self.applied_cur.copy()
        if self.contact[0] > 0 and sim.contact is None:
            sim.contact = (float(self.contact[1]), int(self.contact[2]),
                           '+z' if self.contact[3] > 0 else '-z')
        sim.monitor.add_block(out[1][1:] if n > 1 else out[1][:0])
        sim.monitor.add(self.z_cur)
        self._push(n, k, (k + n - 1) * line.dt_ns)
        line.supervisor.last_answer = list(out[4][-1, self.ch_idx])
        line._sample = _Sample(self.gaps_cur.copy(), self.z_cur.copy(), self.v_cur.copy(),
                               self.applied_cur.copy())
        return out


class _Sample:
    """The plant's present sample as the Python engine keeps it."""

    def __init__(self, gaps, z, v, applied):
        self.gaps_m, self.displacement_m, self.velocity_m_s, self.force_applied_n = \
            gaps, z, v, applied
