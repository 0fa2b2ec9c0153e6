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

:class:`ChannelController` runs one decentralized channel with these corrected forms
(``dc_matched`` PPF, backward-Euler integral), saturation, anti-windup by conditional
integration and bumpless parameter changes.  Sign convention: displacement
w = nominal_gap - gap [m] and force [N] both positive towards the +z magnet; PPF is
positive feedback (force = +K_PPF p), the flatness loop negative feedback on w - w_ref.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from .controller_schema import (CONTROLLER_SCHEMA, DEFAULT_TONE_PATH_GAIN_M_PER_N,
                                DEFAULT_TONE_PATH_PHASE_RAD)
from .schema import check_number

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


# --- Per-channel controller ------------------------------------------------------------

CONTROLLER_PPF_FORMS = ('dc_matched', 'zoh')
"""Forms a running controller accepts: both have the continuous DC gain exactly."""
CONTROLLER_INTEGRAL_FORMS = ('backward_euler', 'trapezoid')


def displacement_from_gap(gap_m, nominal_gap_m: float):
    """Strip displacement w = nominal_gap - gap [m], positive towards the +z magnet.

    ``gap_m`` is the measured gap to the +z magnet of the pair [m] (scalar or array).
    """
    if np.ndim(gap_m):
        return nominal_gap_m - np.asarray(gap_m, dtype=float)
    return nominal_gap_m - float(gap_m)


@dataclass(frozen=True)
class ChannelSettings:
    """Settings of one PPF + flatness channel (SI units; defaults from the paper).

    The ranges are those of the controller node's parameters
    (:data:`strip_model.controller_schema.CONTROLLER_SCHEMA`).

    ``k_ppf`` [N/m] (eq. 51, default 0.8 K_crit at 600 kgf), ``filter_frequency_hz``
    w_f / 2 pi [Hz] (5 Hz in section 5.2), ``filter_damping`` xi_f, ``k_int`` [N/(m s)]
    (10, section 3.4), ``w_ref_m`` flatness reference [m], ``force_limit_n`` [N]
    (180 N, section 5.1), ``gain_transfer_time_s`` decay time of the offset left by a
    k_ppf change [s], ``restart_interval_s``: a longer interval between samples [s]
    restarts the PPF filter (its state no longer describes the vibration); the
    integrator keeps its force (it balances the static load, which such a gap does not
    change).
    """

    k_ppf: float = 2000.0
    filter_frequency_hz: float = 5.0
    filter_damping: float = 0.7
    k_int: float = 10.0
    w_ref_m: float = 0.0
    force_limit_n: float = 180.0
    gain_transfer_time_s: float = 0.02
    restart_interval_s: float = 0.01
    ppf_form: str = 'dc_matched'
    integral_form: str = 'backward_euler'

    def __post_init__(self) -> None:
        self.validate()

    def with_(self, **changes) -> 'ChannelSettings':
        """Return a validated copy with some fields changed."""
        return dataclasses.replace(self, **changes)

    def validate(self) -> None:
        """Raise ValueError naming the first field out of its range."""
        for name in ('k_ppf', 'filter_frequency_hz', 'filter_damping', 'k_int',
                     'force_limit_n', 'gain_transfer_time_s'):
            CONTROLLER_SCHEMA.check_field(name, getattr(self, name))
        CONTROLLER_SCHEMA.by_field('w_ref_m').validate_item(self.w_ref_m, 'w_ref_m')
        check_number('restart_interval_s', self.restart_interval_s, 0.0, 100.0,
                     low_open=True, unit='s')
        if self.ppf_form not in CONTROLLER_PPF_FORMS:
            raise ValueError(f'ppf_form must be one of {CONTROLLER_PPF_FORMS}, '
                             f'got {self.ppf_form!r}')
        if self.integral_form not in CONTROLLER_INTEGRAL_FORMS:
            raise ValueError(f'integral_form must be one of {CONTROLLER_INTEGRAL_FORMS}, '
                             f'got {self.integral_form!r}')

    @property
    def omega_f(self) -> float:
        """Filter frequency w_f [rad/s]."""
        return 2 * np.pi * self.filter_frequency_hz


class ChannelController:
    """One decentralized channel: discrete PPF (eqs. 64-65) + integral flatness (eq. 66).

    Per sample, with w the displacement [m] and dt the interval since the last sample [s]:
    p = H_PPF(z) w (DC gain exactly 1, as the continuous w_f^2/(s^2+2 xi w_f s+w_f^2)),
    u_int -= k_int dt (w - w_ref) (backward Euler, pole at z = 1), force =
    sat(k_ppf p + offset + u_int) [N].  ``offset`` is the bumpless-transfer term of a
    k_ppf change; it decays with ``gain_transfer_time_s``.

    Anti-windup by conditional integration: the integrator holds in a sample where the
    output saturates and the error pushes further into saturation, and it is clamped to
    the force limit.  The filter is discretized for each sample's dt (cached), so a missed
    sample keeps the DC gain and the poles right.  An interval longer than
    ``restart_interval_s`` restarts the PPF filter from zero states and integrates over
    at most ``restart_interval_s``; the integrator keeps the force that holds the strip
    flat (zeroing it would let the crossbow spring back in full after a 10 ms hiccup).
    Zeroing everything is :meth:`reset`, for the node's input timeout and time jumps.

    ``tone``: settings of a roll-tone rejector (:class:`ToneRejector`) whose force is
    added to the PPF force; its frequency follows :meth:`set_tone_frequency`.

    Operator modes (:meth:`set_vibration`, :meth:`set_flatness`), bumpless both ways:
    vibration control off ramps the PPF (and tone) share of the force linearly to zero
    over ``ramp_s`` while the filter keeps running, so switching on ramps it back in
    phase with the strip; flatness control off stops the integrator and ramps its force
    linearly to zero, on integrates again from the force it has.  :meth:`reset` keeps
    the modes (they are the operator's, not the filter's state).
    """

    def __init__(self, settings: ChannelSettings | None = None,
                 tone: 'ToneSettings | None' = None):
        self.settings = settings if settings is not None else ChannelSettings()
        self._coeffs: dict = {}  # interval [ns] -> coefficients
        self._by_dt: dict = {}  # interval [s] as given -> coefficients (fast path)
        self.restarts = 0
        self.tone = ToneRejector(tone) if tone is not None else None
        self.vibration_on = True
        self.flatness_on = True
        self.ppf_weight = 1.0  # share of the PPF (+ tone) force applied, 0..1
        self._ppf_ramp_s = 0.0
        self._release_n_per_s = 0.0  # rate the integrator force goes to 0 when off
        self.reset()

    def reset(self) -> None:
        """Zero the filter, the integrator and the transfer offset (output becomes 0)."""
        self.restart_filter()  # also zeroes the transfer offset
        self.integrator_n = 0.0
        self.force_n = 0.0
        self._u_ppf = 0.0
        self.saturated = False
        self._last_error = 0.0
        if getattr(self, 'tone', None) is not None:
            self.tone.reset()

    def restart_filter(self) -> None:
        """Zero the PPF filter's past inputs and outputs and the k_ppf transfer offset (a
        term of the filter output); the integrator is kept."""
        self._y1 = self._y2 = 0.0  # past inputs w [m]
        self._p1 = self._p2 = 0.0  # past filter outputs [m]
        self.offset_n = 0.0
        if getattr(self, 'tone', None) is not None:
            self.tone.restart_washout()

    def set_vibration(self, on: bool, ramp_s: float = 0.0) -> bool:
        """Vibration (PPF + tone) control on/off; the PPF share of the force moves
        linearly to 1 or 0 within ``ramp_s`` [s] of samples (0: at the next sample).
        Returns whether the mode changed."""
        ramp_s = check_number('mode ramp_s [s]', ramp_s, 0.0, 10.0)
        changed = bool(on) != self.vibration_on
        self.vibration_on = bool(on)
        self._ppf_ramp_s = ramp_s
        return changed

    def set_flatness(self, on: bool, ramp_s: float = 0.0) -> bool:
        """Flatness (integral) control on/off.  Off: the integrator stops and its force
        goes linearly to zero within ``ramp_s`` [s]; on: it integrates again from the
        force it has.  Returns whether the mode changed."""
        ramp_s = check_number('mode ramp_s [s]', ramp_s, 0.0, 10.0)
        changed = bool(on) != self.flatness_on
        self.flatness_on = bool(on)
        if not on:
            self._release_n_per_s = abs(self.integrator_n) / ramp_s if ramp_s > 0 \
                else math.inf
        return changed

    @property
    def ppf_force_n(self) -> float:
        """The PPF (+ tone, + transfer offset) part of the last force [N], after the
        mode weight and before saturation."""
        return self._u_ppf

    def set_tone_frequency(self, frequency_hz) -> float:
        """Tone frequency [Hz] for the rejector (0 / None: unknown); ValueError if bad."""
        if self.tone is None:
            raise ValueError('this channel has no tone rejector')
        return self.tone.set_frequency(frequency_hz)

    @property
    def filter_output_m(self) -> float:
        """Latest PPF filter output p [m]."""
        return self._p1

    def configure(self, **changes) -> ChannelSettings:
        """Change settings between samples without a bump in the output.

        Validates first: on ValueError nothing changes.  A new k_ppf leaves the force
        offset (k_old - k_new) p, decaying with gain_transfer_time_s; a new filter keeps
        the past outputs (position and velocity) of the filter; the integrator holds
        force, so a new k_int or w_ref changes only its rate.  A lower force limit
        clamps the integrator.
        """
        new = self.settings.with_(**changes)
        old = self.settings
        if new.k_ppf != old.k_ppf:
            self.offset_n += (old.k_ppf - new.k_ppf) * self._p1
            if new.gain_transfer_time_s == 0.0:
                self.offset_n = 0.0
        if (new.filter_frequency_hz, new.filter_damping, new.ppf_form) != \
                (old.filter_frequency_hz, old.filter_damping, old.ppf_form):
            self._coeffs.clear()
            self._by_dt.clear()
        limit = new.force_limit_n
        self.integrator_n = float(np.clip(self.integrator_n, -limit, limit))
        self.settings = new
        return new

    def coefficients(self, dt: float):
        """(b0, b1, b2, a1, a2) of p/w = (b0 + b1 z^-1 + b2 z^-2)/(1 + a1 z^-1 + a2 z^-2)."""
        c = self._by_dt.get(dt)
        if c is None:
            key = round(dt * 1e9)  # stamps are integer ns: equal intervals share a key
            c = self._coeffs.get(key)
            if c is not None:
                self._by_dt[dt] = c
        if c is None:
            s = self.settings
            num, den = ppf_discrete(s.omega_f, s.filter_damping, dt, s.ppf_form)
            c = (float(num[0]), float(num[1]), float(num[2]), float(den[1]), float(den[2]))
            if len(self._coeffs) > 64:
                self._coeffs.clear()
                self._by_dt.clear()
            self._coeffs[key] = c
            self._by_dt[dt] = c
        return c

    def step(self, w_m: float, dt: float) -> float:
        """Advance one sample: displacement w [m], interval dt [s] -> force [N].

        Raises ValueError for a non-finite w or a non-positive dt, with the state
        untouched: a bad measurement never reaches the output.
        """
        w = float(w_m)
        dt = float(dt)
        if not math.isfinite(w) or abs(w) > 1.0:
            raise ValueError(f'displacement must be finite and below 1 m, got {w_m!r} m')
        if not math.isfinite(dt) or dt <= 0:
            raise ValueError(f'sample interval must be positive, got {dt!r} s')
        s = self.settings
        dt_int = dt
        if dt > s.restart_interval_s:
            self.restart_filter()
            self.restarts += 1
            self._last_error = w - s.w_ref_m
            dt_int = s.restart_interval_s  # the error in the gap was not seen
        b0, b1, b2, a1, a2 = self.coefficients(dt)
        p = b0 * w + b1 * self._y1 + b2 * self._y2 - a1 * self._p1 - a2 * self._p2
        self._y2, self._y1 = self._y1, w
        self._p2, self._p1 = self._p1, p
        if self.offset_n:
            tau = s.gain_transfer_time_s
            self.offset_n = self.offset_n * math.exp(-dt / tau) if tau > 0 else 0.0
            if abs(self.offset_n) < 1e-9:
                self.offset_n = 0.0
        u_ppf = s.k_ppf * p + self.offset_n
        error = w - s.w_ref_m
        if s.integral_form == 'trapezoid':
            delta = -s.k_int * dt_int * 0.5 * (error + self._last_error)
        else:
            delta = -s.k_int * dt_int * error
        self._last_error = error
        if self.tone is not None:  # roll-tone rejection: its amplitude holds in saturation
            u_ppf += self.tone.step(w, dt, hold=self.saturated or not self.vibration_on)
        target = 1.0 if self.vibration_on else 0.0
        if self.ppf_weight != target:
            move = dt / self._ppf_ramp_s if self._ppf_ramp_s > 0 else 1.0
            self.ppf_weight = min(self.ppf_weight + move, 1.0) if target > self.ppf_weight \
                else max(self.ppf_weight - move, 0.0)
        u_ppf *= self.ppf_weight
        self._u_ppf = u_ppf
        limit = s.force_limit_n
        if not self.flatness_on:  # integrator stopped, its force released
            delta = 0.0
            release = self._release_n_per_s * dt
            self.integrator_n = 0.0 if release >= abs(self.integrator_n) else \
                self.integrator_n - math.copysign(release, self.integrator_n)
        trial = u_ppf + self.integrator_n + delta
        if not (abs(trial) > limit and delta * trial > 0):
            self.integrator_n = min(max(self.integrator_n + delta, -limit), limit)
        total = u_ppf + self.integrator_n
        self.saturated = abs(total) > limit
        force = min(max(total, -limit), limit)
        if not math.isfinite(force):  # unreachable with validated inputs; fail safe anyway
            self.reset()
            force = 0.0
        self.force_n = force
        return force


# --- Roll-tone rejection ----------------------------------------------------------------

def roll_tone_frequency_hz(line_speed_m_s: float, roll_diameter_m: float) -> float:
    """Eccentricity frequency of a roll turning with the strip: f = v / (pi D) [Hz]."""
    v = check_number('line speed [m/s]', line_speed_m_s, 0.0, 20.0)
    d = check_number('roll diameter [m]', roll_diameter_m, 0.0, 5.0, low_open=True)
    return v / (math.pi * d)


@dataclass(frozen=True)
class ToneSettings:
    """Settings of a channel's roll-tone rejector (SI units).

    Method: adaptive feedforward cancellation with the phase reference from the line
    speed (Bodson, Sacks and Khosla 1994).  The reference phase psi = integral 2 pi f dt
    follows the tone frequency f = v / (pi D); the channel's own displacement, DC-blocked
    by a first-order washout (``washout_hz``), is demodulated, x e^{-j psi}, and drives
    the complex amplitude Theta of the tone force u = Re(Theta e^{j psi}) by a gradient
    step that uses the secondary path G(f) (force of this channel to its washed-out
    displacement, the PPF loops closed): Theta -= (2 rate dt / |G|) e^{-j arg G} x e^{-j psi}.
    The tone amplitude error then decays at ``rate_per_s`` [1/s] whatever |G|, and
    converges while the true path's phase is within 90 deg of the table's.

    ``path_freqs_hz``, ``path_gain_m_per_n``, ``path_phase_rad``: G on a frequency grid
    (from the reduced model, :func:`strip_model.tuning.tone_secondary_path`; linear
    interpolation, unwrapped phase); empty: the constant ``default_gain_m_per_n`` /
    ``default_phase_rad`` (the path below the first mode at 600-1500 kgf).
    ``force_limit_n`` bounds |Theta| [N].  ``enabled`` False: no tone force.
    """

    enabled: bool = True
    rate_per_s: float = 0.5
    washout_hz: float = 0.5
    force_limit_n: float = 60.0
    default_gain_m_per_n: float = DEFAULT_TONE_PATH_GAIN_M_PER_N
    default_phase_rad: float = DEFAULT_TONE_PATH_PHASE_RAD
    path_freqs_hz: tuple = ()
    path_gain_m_per_n: tuple = ()
    path_phase_rad: tuple = ()

    def __post_init__(self) -> None:
        for name in ('path_freqs_hz', 'path_gain_m_per_n', 'path_phase_rad'):
            object.__setattr__(self, name, tuple(float(v) for v in getattr(self, name)))
        self.validate()

    def with_(self, **changes) -> 'ToneSettings':
        return dataclasses.replace(self, **changes)

    def validate(self) -> None:
        if not isinstance(self.enabled, bool):
            raise ValueError(f'tone enabled must be true or false, got {self.enabled!r}')
        CONTROLLER_SCHEMA.check('tone.rate_per_s', self.rate_per_s, 'tone rate_per_s')
        CONTROLLER_SCHEMA.check('tone.washout_hz', self.washout_hz, 'tone washout_hz')
        CONTROLLER_SCHEMA.check('tone.force_limit_n', self.force_limit_n,
                                'tone force_limit_n')
        check_number('tone default_gain_m_per_n [m/N]', self.default_gain_m_per_n, 0.0, 1.0,
                   low_open=True)
        check_number('tone default_phase_rad', self.default_phase_rad, -math.pi, math.pi)
        f, g, p = self.path_freqs_hz, self.path_gain_m_per_n, self.path_phase_rad
        if not len(f) == len(g) == len(p):
            raise ValueError('tone path tables must have equal lengths, got '
                             f'{len(f)}, {len(g)}, {len(p)}')
        if f and (len(f) < 2 or not all(np.isfinite(f)) or np.any(np.diff(f) <= 0)
                  or f[0] <= 0):
            raise ValueError('tone path_freqs_hz must be at least two increasing positive '
                             'frequencies')
        if g and not all(np.isfinite(v) and v > 0 for v in g):
            raise ValueError('tone path_gain_m_per_n must be positive and finite')
        if p and not all(np.isfinite(p)):
            raise ValueError('tone path_phase_rad must be finite')

    def path(self, frequency_hz: float) -> complex:
        """Secondary path G(f) [m/N] from the table (or the default)."""
        if not self.path_freqs_hz:
            return self.default_gain_m_per_n * complex(math.cos(self.default_phase_rad),
                                                       math.sin(self.default_phase_rad))
        f = float(frequency_hz)
        gain = float(np.exp(np.interp(f, self.path_freqs_hz, np.log(self.path_gain_m_per_n))))
        phase = float(np.interp(f, self.path_freqs_hz, np.unwrap(self.path_phase_rad)))
        return gain * complex(math.cos(phase), math.sin(phase))


class ToneRejector:
    """One channel's roll-tone rejector (see :class:`ToneSettings` for the method).

    ``step(w, dt)`` -> tone force [N] for displacement w [m] after an interval dt [s];
    ``set_frequency(f)`` follows the line speed (the reference phase stays continuous;
    f = 0 or None: no tone known, the force decays at the adaptation rate).  The
    washout gives the rejector no gain at DC, so the DC stability condition of the PPF
    loop (eqs. 49-50) is not moved.  ``hold`` (saturated output) freezes the adaptation.
    """

    MAX_FREQUENCY_HZ = 100.0

    def __init__(self, settings: ToneSettings | None = None):
        self.settings = settings if settings is not None else ToneSettings()
        self.frequency_hz = 0.0
        self._gain = None
        self.reset()

    def reset(self) -> None:
        """Zero the tone amplitude, the washout and the reference phase."""
        self.theta = 0j
        self.phase_rad = 0.0
        self._x = 0.0
        self._w_last = None
        self.force_n = 0.0

    def restart_washout(self) -> None:
        """Forget the washout's last input (after a gap in the samples); Theta is kept."""
        self._w_last = None
        self._x = 0.0

    def configure(self, settings: ToneSettings) -> None:
        settings.validate()
        self.settings = settings
        self._update_path()

    def set_frequency(self, frequency_hz) -> float:
        """Follow the tone frequency [Hz] (0 or None: unknown).  ValueError if invalid."""
        f = 0.0 if frequency_hz is None else check_number(
            'tone frequency [Hz]', frequency_hz, 0.0, self.MAX_FREQUENCY_HZ)
        self.frequency_hz = f
        self._update_path()
        return f

    def _update_path(self) -> None:
        if self.frequency_hz > 0:
            g = self.settings.path(self.frequency_hz)
            self._gain = (1.0 / abs(g)) * (g.conjugate() / abs(g))  # e^{-j arg G} / |G|
        else:
            self._gain = None

    def step(self, w_m: float, dt: float, hold: bool = False) -> float:
        s = self.settings
        if self._w_last is None:
            self._w_last = w_m
        a = 1.0 / (1.0 + 2 * math.pi * s.washout_hz * dt)  # backward-Euler washout
        self._x = a * (self._x + w_m - self._w_last)
        self._w_last = w_m
        if not s.enabled:
            self.theta = 0j
            self.force_n = 0.0
            return 0.0
        rate = s.rate_per_s
        if self._gain is None:  # no tone frequency: let the force fade out
            self.theta *= math.exp(-rate * dt)
        else:
            self.phase_rad = (self.phase_rad + 2 * math.pi * self.frequency_hz * dt) \
                % (2 * math.pi)
            rot = complex(math.cos(self.phase_rad), math.sin(self.phase_rad))
            if not hold:
                self.theta -= 2 * rate * dt * self._gain * self._x * rot.conjugate()
            size = abs(self.theta)
            if size > s.force_limit_n:
                self.theta *= s.force_limit_n / size
            self.force_n = (self.theta * rot).real
            return self.force_n
        self.force_n = (self.theta * complex(math.cos(self.phase_rad),
                                             math.sin(self.phase_rad))).real
        return self.force_n


@dataclass
class LineSpeedInput:
    """Line speed readings [m/s] validated like the tension: finite and within
    [``min_m_s``, ``max_m_s``], else rejected with the reason and the last valid value
    kept.  ``frequency_hz`` is the roll tone of the last valid speed, f = v / (pi D), or 0
    before the first (no tone known).  Used by the plant and by the controllers."""

    roll_diameter_m: float = 0.4 / math.pi
    min_m_s: float = 0.0
    max_m_s: float = 5.0
    speed_m_s: float | None = None
    rejected: int = 0

    def __post_init__(self) -> None:
        check_number('roll diameter [m]', self.roll_diameter_m, 0.0, 5.0, low_open=True)
        check_number('line speed max_m_s [m/s]', self.max_m_s, 0.0, 20.0, low_open=True)
        check_number('line speed min_m_s [m/s]', self.min_m_s, 0.0, self.max_m_s)

    @property
    def frequency_hz(self) -> float:
        if self.speed_m_s is None:
            return 0.0
        return roll_tone_frequency_hz(self.speed_m_s, self.roll_diameter_m)

    def update(self, speed_m_s) -> float:
        """Take a reading [m/s]; returns the tone frequency [Hz].  ValueError (counted,
        the last valid speed kept) names the value and the range."""
        try:
            value = check_number('line speed [m/s]', speed_m_s, self.min_m_s, self.max_m_s)
        except ValueError as exc:
            self.rejected += 1
            kept = ('no speed yet' if self.speed_m_s is None
                    else f'keeping {self.speed_m_s:g} m/s')
            raise ValueError(f'{exc}; {kept}') from None
        self.speed_m_s = value
        return self.frequency_hz
