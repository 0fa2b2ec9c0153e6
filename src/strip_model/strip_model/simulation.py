"""ROS-free simulation of the stabilized strip: plant, actuators, sensors, disturbances.

One :class:`StripSimulation` advances the reduced strip model (krylov.reduce with a list
of tensions, one basis for the whole tension range) at the sample period (default 1 ms)
in ``substeps`` exact zero-order-hold steps.  Per sample:

* force commands are held (ZOH) from the latest command per channel; a command older
  than ``command_timeout_s`` (simulated time) counts as zero force and is reported;
* the actuator model ('ideal' force source, or the biased electromagnet pair whose force
  depends on the true gap, see actuator.py) turns commands into forces, saturated;
* the disturbances (eccentricity sinusoid, air-knife noise, crossbow; disturbance.py)
  enter as extra inputs of the reduced model, sampled at the middle of each substep;
* the sensors read gap = nominal gap - displacement + offset + noise, clipped to the
  laser's range 0..2 g0 (the gap to the +z magnet); a fault drill makes one channel
  read NaN (a lost laser reading);
* a strip that comes within ``contact_gap_m`` of a magnet latches a contact fault: the
  strip sticks to the magnet (state frozen) until :meth:`reset`;
* a test force (``test_force_n``, commissioning, docs/commissioning.md) is added to the
  command of each actuator: a change of it moves from the present value to the new one
  along a raised cosine of ``test_force_ramp_s``, so it hardly rings the strip's modes.

The plant's own truth may differ from what the rest of the line believes
(``mismatch_*`` fields of :class:`PlantConfig`): an extra negative stiffness per
actuator (a force ``k z`` towards the magnet the strip nears) and a thickness scale
(the strip simulated is ``thickness_scale`` times ``strip.thickness_m``).  Commissioning
(``strip-bag identify``) measures them; :meth:`StripSimulation.k_crit` gives the limit
they make.

The tension changes the dynamics continuously: the discrete matrices are exact on a
geometric grid of tensions (spacing ``tension_grid_rtol``) and interpolated linearly
between grid points; the state is kept across a change (no jump).  Time is k * dt,
never read from a clock.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import disturbance as dist
from .actuator import ACTUATOR_MODELS, make_actuator
from .fem import build_fe_model
from .krylov import DEFAULT_BETA, ReducedStripModel, reduce
from .params import StripParameters, kgf_to_n, validate_tension
from .plant import PLANT_FORMS
from .plant_schema import PLANT_SCHEMA, TEST_FORCE_LIMIT_N

EXTRA_INPUTS = ('eccentricity', 'air_knife', 'crossbow')


def _default_entry_x():
    return tuple(float(x) for x in np.linspace(0.0, 1.2, 13))


@dataclass(frozen=True)
class PlantConfig:
    """Structural settings of the simulated plant (fixed for a run).  SI units."""

    strip: StripParameters = field(default_factory=StripParameters)
    sample_period_s: float = 1e-3
    substeps: int = 2
    tension_min_n: float = kgf_to_n(400.0)
    tension_max_n: float = kgf_to_n(1500.0)
    krylov_q: int = 16
    expansion_tensions: int = 3
    tension_grid_rtol: float = 0.02
    rayleigh_beta: float = DEFAULT_BETA
    nominal_gap_m: float = 0.015
    contact_gap_m: float = 0.0005
    actuator_model: str = 'ideal'
    force_limit_n: float = 180.0
    bias_current_a: float = 0.65
    max_current_a: float = 6.0
    max_force_n: float = 180.0
    eccentricity_x_m: tuple = field(default_factory=_default_entry_x)
    eccentricity_y_m: float = 0.2
    air_knife_band_m: tuple = (0.05, 0.15)
    crossbow_shape: str = 'parabolic'
    crossbow_reference_tension_n: float = kgf_to_n(600.0)
    roll_diameter_m: float = 0.4 / math.pi
    seed: int = 0
    mismatch_negative_stiffness_n_per_m: tuple = (0.0, 0.0, 0.0, 0.0, 0.0)
    mismatch_thickness_scale: float = 1.0
    plant_form: str = 'dense'
    # 0 here (the paper's zero-delay plant, which the core's frequency-domain checks,
    # tuning and identification compare with); the line's default is 1 (PLANT_SCHEMA:
    # the plant node and strip-line simulate)
    computation_delay_samples: int = 0

    def __post_init__(self):
        def positive(name):
            v = getattr(self, name)
            if not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
                raise ValueError(f'{name} must be a positive finite number, got {v!r}')
        for name in ('sample_period_s', 'tension_min_n', 'tension_max_n', 'tension_grid_rtol',
                     'nominal_gap_m', 'contact_gap_m', 'force_limit_n', 'roll_diameter_m'):
            positive(name)
        if not isinstance(self.substeps, int) or not 1 <= self.substeps <= 100:
            raise ValueError(f'substeps must be an integer 1..100, got {self.substeps!r}')
        if self.tension_min_n >= self.tension_max_n:
            raise ValueError(f'tension_min_n={self.tension_min_n} must be below '
                             f'tension_max_n={self.tension_max_n}')
        if self.contact_gap_m >= self.nominal_gap_m:
            raise ValueError('contact_gap_m must be smaller than nominal_gap_m')
        if self.actuator_model not in ACTUATOR_MODELS:
            raise ValueError(f'actuator_model must be one of {ACTUATOR_MODELS}, '
                             f'got {self.actuator_model!r}')
        if self.computation_delay_samples not in (0, 1) or \
                isinstance(self.computation_delay_samples, bool):
            raise ValueError('computation_delay_samples must be 0 or 1, got '
                             f'{self.computation_delay_samples!r}')
        if self.plant_form not in PLANT_FORMS:
            raise ValueError(f'plant_form must be one of {sorted(PLANT_FORMS)}, '
                             f'got {self.plant_form!r}')
        if self.crossbow_shape not in dist.CROSSBOW_SHAPES:
            raise ValueError(f'crossbow_shape must be one of {dist.CROSSBOW_SHAPES}, '
                             f'got {self.crossbow_shape!r}')
        validate_tension(self.crossbow_reference_tension_n)
        k_mis = tuple(self.mismatch_negative_stiffness_n_per_m)
        if len(k_mis) != self.strip.n_actuators or not all(
                _finite(k) and abs(k) <= 5000.0 for k in k_mis):
            raise ValueError(f'mismatch_negative_stiffness_n_per_m must be '
                             f'{self.strip.n_actuators} finite values within +-5000 N/m, '
                             f'got {k_mis!r}')
        object.__setattr__(self, 'mismatch_negative_stiffness_n_per_m',
                           tuple(float(k) for k in k_mis))
        r = self.mismatch_thickness_scale
        if isinstance(r, bool) or not _finite(r) or not 0.5 <= r <= 2.0:
            raise ValueError(f'mismatch_thickness_scale must be in [0.5, 2], got {r!r}')

    @property
    def true_strip(self) -> StripParameters:
        """The strip simulated: ``strip`` with its thickness times the mismatch scale."""
        if self.mismatch_thickness_scale == 1.0:
            return self.strip
        return self.strip.with_(thickness_m=self.strip.thickness_m
                                * self.mismatch_thickness_scale)

    @property
    def internal_step_s(self) -> float:
        return self.sample_period_s / self.substeps


@dataclass
class RuntimeSettings:
    """Settings that may change while running (each validated by :meth:`validated`)."""

    eccentricity_enabled: bool = True
    eccentricity_amplitude_n: float = 1.0
    eccentricity_frequency_hz: float = 5.0
    eccentricity_phase_rad: float = 0.0
    air_knife_enabled: bool = False
    air_knife_rms_n: float = 0.5
    air_knife_band_hz: tuple = (1.0, 30.0)
    actuator_noise_enabled: bool = False
    actuator_noise_rms_n: float = 0.1
    actuator_noise_band_hz: tuple = (0.2, 50.0)
    crossbow_enabled: bool = False
    crossbow_depth_m: float = 1e-3
    sensor_noise_m: float = 2e-6
    sensor_offset_m: tuple = (0.0, 0.0, 0.0, 0.0, 0.0)
    sensor_fault_channel: int = 0
    command_timeout_s: float = 0.05
    tension_reading_scale: float = 1.0
    tension_reading_offset_n: float = 0.0
    tension_reading_override_n: float = 0.0
    test_force_n: tuple = (0.0, 0.0, 0.0, 0.0, 0.0)
    test_force_ramp_s: float = 0.3

    TEST_FORCE_LIMIT_N = TEST_FORCE_LIMIT_N
    """Largest test force per actuator [N]: commissioning excites, it never holds the strip."""

    def validated(self, **changes) -> 'RuntimeSettings':
        """A copy with ``changes`` applied; ValueError naming the first bad value.

        The rules are the plant node's (:data:`strip_model.plant_schema.PLANT_SCHEMA`,
        parameter ``a.b_c`` for the field ``a_b_c``).
        """
        import dataclasses
        for name, value in changes.items():
            if name not in self.__dataclass_fields__:
                raise ValueError(f'unknown plant setting {name!r}')
            param = PLANT_SCHEMA.by_field(name)
            value = param.validate(value, name)
            if param.name.endswith('.band_hz') and not value[0] < value[1]:
                raise ValueError(f'{name} must be [low, high] with low < high, '
                                 f'got {list(value)!r}')
            changes[name] = value
        return dataclasses.replace(self, **changes)


def _finite(value) -> bool:
    try:
        return math.isfinite(float(value))
    except (TypeError, ValueError):
        return False


@dataclass
class Sample:
    """One published sample: time [s], gaps [m], true z [m] and z' [m/s], forces [N]."""

    time_s: float
    gaps_m: np.ndarray
    displacement_m: np.ndarray
    velocity_m_s: np.ndarray
    force_applied_n: np.ndarray
    timed_out: np.ndarray
    contact: bool


class VibrationMonitor:
    """Running mean and RMS about the mean over the last ``window`` samples, per channel."""

    def __init__(self, n: int, window: int):
        self.buf = np.zeros((window, n))
        self.window = window
        self.count = 0

    def add(self, values: np.ndarray) -> None:
        self.buf[self.count % self.window] = values
        self.count += 1

    def add_block(self, values: np.ndarray) -> None:
        """Add rows of values in order (as many :meth:`add` calls)."""
        values = np.asarray(values)
        n = len(values)
        if n >= self.window:
            values, self.count = values[-self.window:], self.count + n - self.window
            n = self.window
        idx = (self.count + np.arange(n)) % self.window
        self.buf[idx] = values
        self.count += n

    def _filled(self) -> np.ndarray:
        return self.buf[:min(self.count, self.window)]

    def mean(self) -> np.ndarray:
        return self._filled().mean(axis=0) if self.count else np.zeros(self.buf.shape[1])

    def rms(self) -> np.ndarray:
        """RMS of the vibration (value minus its window mean) per channel."""
        if not self.count:
            return np.zeros(self.buf.shape[1])
        b = self._filled()
        return b.std(axis=0)


class StripSimulation:
    """The strip, its five actuators and sensors and the disturbances (module docstring)."""

    def __init__(self, config: PlantConfig = PlantConfig(), initial_tension_n: float = None,
                 settings: RuntimeSettings | None = None,
                 reduced: ReducedStripModel | None = None):
        """Build the plant; ``reduced`` may pass a model already reduced for the same strip,
        entry points and tension range (another StripSimulation's ``reduced``)."""
        self.config = c = config
        self.settings = settings or RuntimeSettings()
        self.model = build_fe_model(c.true_strip)
        loads = {
            'eccentricity': dist.point_load_vector(self.model, c.eccentricity_x_m,
                                                   c.eccentricity_y_m),
            'air_knife': dist.band_load_vector(self.model, *c.air_knife_band_m),
            'crossbow': dist.crossbow_load_vector(self.model, c.crossbow_shape),
        }
        tensions = np.geomspace(c.tension_min_n, c.tension_max_n, max(c.expansion_tensions, 1))
        if reduced is None:
            reduced = reduce(self.model, list(tensions), q=c.krylov_q, extra_inputs=loads,
                             rayleigh_beta=c.rayleigh_beta)
        elif reduced.input_names[-3:] != EXTRA_INPUTS:
            raise ValueError(f'reduced model inputs {reduced.input_names} lack {EXTRA_INPUTS}')
        self.reduced = reduced
        self.n_act = c.strip.n_actuators
        t0 = c.crossbow_reference_tension_n if initial_tension_n is None else initial_tension_n
        self.plant = PLANT_FORMS[c.plant_form](self.reduced, self._clamped(t0),
                                               c.internal_step_s,
                                               (c.tension_min_n, c.tension_max_n),
                                               c.tension_grid_rtol)
        self.true_tension_n = float(validate_tension(t0))  # the line's, before clamping
        # crossbow load scale per metre of bow depth at the reference tension
        self._crossbow_per_m = 1.0 / dist.crossbow_depth_per_unit(
            self.model, loads['crossbow'], c.crossbow_reference_tension_n)
        self.actuator = make_actuator(c.actuator_model, c.force_limit_n,
                                      **({} if c.actuator_model == 'ideal' else dict(
                                          bias_current_a=c.bias_current_a,
                                          nominal_gap_m=c.nominal_gap_m,
                                          max_force_n=c.max_force_n,
                                          max_current_a=c.max_current_a)))
        self._rng = np.random.default_rng(c.seed)
        self._air_knife = None
        self._air_knife_band = None
        self._actuator_noise = None
        self.step_index = 0
        self._eccentricity_phase_rad = 0.0  # roll phase at the present sample [rad]
        self.line_speed_m_s = None  # [m/s], once set_line_speed was called
        self.command_n = np.zeros(self.n_act)
        self.command_time_s = np.full(self.n_act, -math.inf)
        # computation delay: commands taken during sample k act from the next step on
        self.delay_samples = c.computation_delay_samples
        self._next_n = np.zeros(self.n_act)
        self._next_time_s = np.full(self.n_act, -math.inf)
        self._next_set = np.zeros(self.n_act, dtype=bool)
        self.rejected_commands = 0
        self.saturated_samples = 0
        self.contact = None  # (time_s, channel 1-based, side '+z'/'-z') once latched
        self.last_force_n = np.zeros(self.n_act)
        self.monitor = VibrationMonitor(self.n_act, max(1, int(round(1.0 / c.sample_period_s))))
        self._k_mismatch = np.asarray(c.mismatch_negative_stiffness_n_per_m)
        # test force: moves from _test_from to settings.test_force_n from _test_start_s
        self._test_from = np.zeros(self.n_act)
        self._test_start_s = -math.inf

    # -- time and tension -------------------------------------------------------
    @property
    def time_s(self) -> float:
        return self.step_index * self.config.sample_period_s

    @property
    def tension_n(self) -> float:
        return self.plant.tension_n

    def set_tension(self, tension_n: float) -> float:
        """Follow the line's true tension [N]; ValueError if not finite and positive.
        Returns the tension used (clamped to the modelled range)."""
        used = self.plant.set_tension(self._clamped(tension_n))
        self.true_tension_n = float(tension_n)
        return used

    @property
    def tension_reading_n(self) -> float:
        """What the line's tension meter reports [N]: ``tension_reading_override_n`` when
        it is set (> 0: a faulty reading, the scenario's ``tension_reading_kgf``), else
        ``tension_reading_scale`` x true tension + ``tension_reading_offset_n`` (a load
        cell's calibration error).  The dynamics always use the true tension."""
        s = self.settings
        if s.tension_reading_override_n > 0:
            return float(s.tension_reading_override_n)
        return s.tension_reading_scale * self.true_tension_n + s.tension_reading_offset_n

    def _clamped(self, tension_n: float) -> float:
        c = self.config
        return min(max(validate_tension(tension_n), c.tension_min_n), c.tension_max_n)

    def set_line_speed(self, line_speed_m_s: float) -> float:
        """Follow the line speed v [m/s]: the roll eccentricity turns at f = v / (pi D)
        (``roll_diameter_m``), its phase continuous.  Returns f [Hz]; ValueError (nothing
        changes) for a speed that is not finite or outside 0..20 m/s, or a frequency
        outside the eccentricity's range."""
        from .control import roll_tone_frequency_hz
        f = roll_tone_frequency_hz(line_speed_m_s, self.config.roll_diameter_m)
        self.update_settings(eccentricity_frequency_hz=max(f, 0.01))
        self.line_speed_m_s = float(line_speed_m_s)
        return f

    def update_settings(self, **changes) -> None:
        """Change runtime settings (validated; nothing changes if one is bad)."""
        before = self.test_force(self.time_s)
        self.settings = self.settings.validated(**changes)
        if 'test_force_n' in changes or 'test_force_ramp_s' in changes:
            self._test_from = before
            self._test_start_s = self.time_s
        if 'air_knife_band_hz' in changes:
            self._air_knife = None
        if 'actuator_noise_band_hz' in changes:
            self._actuator_noise = None

    def test_force(self, t_s: float) -> np.ndarray:
        """Test force per actuator [N] at time t [s]: a raised-cosine move to the setting."""
        target = np.asarray(self.settings.test_force_n[:self.n_act], dtype=float)
        ramp = self.settings.test_force_ramp_s
        elapsed = t_s - self._test_start_s
        if ramp <= 0 or elapsed >= ramp:
            return target
        w = 0.5 - 0.5 * math.cos(math.pi * max(elapsed, 0.0) / ramp)
        return self._test_from + w * (target - self._test_from)

    # -- commands ---------------------------------------------------------------
    def set_command(self, channels, forces_n, now_s: float | None = None,
                    answers_index: int | None = None) -> int:
        """Hold forces [N] for channels (1-based) from time now_s [s] (default: now).

        With ``computation_delay_samples`` 1 a command taken during sample k (it answers
        sample k) acts from the step after the next: over [t_k+1, t_k+2], as a DSP that
        reads at t_k and writes at t_k+1; with 0 it acts over [t_k, t_k+1].
        ``answers_index``: the sample k the command answers, when known; with the delay a
        command for a sample already stepped past (a pipelined lockstep plant steps while
        the controllers answer) acts from the next step on.  Non-finite forces and
        unknown channels are rejected (counted, not applied); returns how many channel
        values were accepted.
        """
        now = self.time_s if now_s is None else float(now_s)
        if self.delay_samples and (answers_index is None or answers_index >= self.step_index):
            return self._set(channels, forces_n, now, self._next_n, self._next_time_s,
                             self._next_set)
        return self._set(channels, forces_n, now, self.command_n, self.command_time_s, None)

    def _set(self, channels, forces_n, now, target, times, mark) -> int:
        accepted = 0
        for ch, f in zip(channels, forces_n):
            if not isinstance(ch, (int, np.integer)) or not 1 <= ch <= self.n_act \
                    or not _finite(f):
                self.rejected_commands += 1
                continue
            target[ch - 1] = float(f)
            times[ch - 1] = now
            if mark is not None:
                mark[ch - 1] = True
            accepted += 1
        return accepted

    def _promote_commands(self) -> None:
        """Delay: the commands taken during the sample just stepped act from now on."""
        m = self._next_set
        if m.any():
            self.command_n[m] = self._next_n[m]
            self.command_time_s[m] = self._next_time_s[m]
            m[:] = False

    def timed_out_channels(self) -> np.ndarray:
        """Boolean per channel: no command within the timeout (counts as zero force)."""
        return (self.time_s - self.command_time_s) > self.settings.command_timeout_s + 1e-12

    # -- stepping ---------------------------------------------------------------
    def _air_knife_source(self):
        s = self.settings
        if self._air_knife is None or self._air_knife_band != s.air_knife_band_hz:
            self._air_knife = dist.BandLimitedNoise(1.0 / self.config.internal_step_s,
                                                    *s.air_knife_band_hz,
                                                    seed=self.config.seed + 1)
            self._air_knife_band = s.air_knife_band_hz
        return self._air_knife

    def _actuator_noise_source(self):
        if self._actuator_noise is None:
            self._actuator_noise = dist.BandLimitedNoise(
                1.0 / self.config.internal_step_s, *self.settings.actuator_noise_band_hz,
                seed=self.config.seed + 2)
        return self._actuator_noise

    def step(self) -> Sample:
        """Advance one sample period and return the new sample."""
        c, s = self.config, self.settings
        t0 = self.time_s
        timed_out = self.timed_out_channels()
        command = np.where(timed_out, 0.0, self.command_n)
        if np.any(np.abs(command) > c.force_limit_n):
            self.saturated_samples += 1
        h = c.internal_step_s
        u = np.zeros(self.plant.n_blocks)
        crossbow = s.crossbow_depth_m * self._crossbow_per_m if s.crossbow_enabled else 0.0
        force_sum = np.zeros(self.n_act)
        limit = c.nominal_gap_m - c.contact_gap_m
        z = self.plant.output()
        testing = self._test_start_s > -math.inf or any(s.test_force_n)
        for i in range(c.substeps):
            if self.contact is not None:
                break
            ts = t0 + (i + 0.5) * h
            total = command + self.test_force(ts) if testing else command
            force = self.actuator.force(total, z) + self._k_mismatch * z
            force_sum += force
            u[:self.n_act] = force
            if s.actuator_noise_enabled:  # a disturbance at the actuators, not their force
                u[:self.n_act] += s.actuator_noise_rms_n * self._actuator_noise_source().next()
            u[self.n_act] = (s.eccentricity_amplitude_n * math.sin(
                self._eccentricity_phase_rad + 2 * math.pi * s.eccentricity_frequency_hz
                * (ts - t0) + s.eccentricity_phase_rad) if s.eccentricity_enabled else 0.0)
            u[self.n_act + 1] = (s.air_knife_rms_n * self._air_knife_source().next()
                                 if s.air_knife_enabled else 0.0)
            u[self.n_act + 2] = crossbow
            z = self.plant.step(u)
            if max(z.max(), -z.min()) >= limit:
                ch = int(np.argmax(np.abs(z)))
                self.contact = (t0 + (i + 1) * h, ch + 1, '+z' if z[ch] > 0 else '-z')
                self.plant.freeze()
        self.step_index += 1
        if self.delay_samples:
            self._promote_commands()
        # the roll turns on: its phase stays continuous when the line speed changes
        self._eccentricity_phase_rad = (self._eccentricity_phase_rad + 2 * math.pi
                                        * s.eccentricity_frequency_hz * c.sample_period_s) \
            % (2 * math.pi)
        self.last_force_n = (force_sum / c.substeps if self.contact is None
                             else np.zeros(self.n_act))
        if self.contact is not None:
            z = np.clip(self.plant.output(), -c.nominal_gap_m, c.nominal_gap_m)
        v = self.plant.velocity()
        self.monitor.add(z)
        return Sample(self.time_s, self.measure(z), z, v, self.last_force_n.copy(),
                      timed_out, self.contact is not None)

    def measure(self, z: np.ndarray) -> np.ndarray:
        """Gap readings [m] to the +z magnets for true displacements z [m]."""
        s, g0 = self.settings, self.config.nominal_gap_m
        gaps = g0 - z + np.asarray(s.sensor_offset_m[:self.n_act])
        if s.sensor_noise_m > 0:
            gaps = gaps + s.sensor_noise_m * self._rng.standard_normal(self.n_act)
        gaps = np.minimum(np.maximum(gaps, 0.0), 2 * g0)
        if s.sensor_fault_channel:
            gaps[s.sensor_fault_channel - 1] = np.nan  # lost reading (fault drill)
        return gaps

    def current_sample(self) -> Sample:
        """The present sample without stepping (e.g. the first one, at t = 0)."""
        z = np.clip(self.plant.output(), -self.config.nominal_gap_m, self.config.nominal_gap_m)
        return Sample(self.time_s, self.measure(z), z, self.plant.velocity(),
                      self.last_force_n.copy(), self.timed_out_channels(),
                      self.contact is not None)

    def reset(self) -> None:
        """Clear the contact latch and put the strip at rest, centred."""
        self.plant.reset()
        self.contact = None

    # -- analysis ---------------------------------------------------------------
    @property
    def negative_stiffness_n_per_m(self) -> float:
        """The actuator model's k_neg at zero force [N/m] (without the mismatch)."""
        return self.actuator.negative_stiffness_n_per_m

    @property
    def negative_stiffness_per_actuator(self) -> np.ndarray:
        """Total negative stiffness per actuator [N/m]: actuator model plus mismatch."""
        return self.negative_stiffness_n_per_m + self._k_mismatch

    def true_dc_gain(self, tension_n: float | None = None) -> np.ndarray:
        """DC gain [m/N] from the force commands to the displacements at tension T [N]:
        the simulated strip with every actuator's negative stiffness (g (I - k g)^-1)."""
        from .stability import with_negative_stiffness
        t = self.tension_n if tension_n is None else tension_n
        g = self.reduced.dc_gain(t)[:, :self.n_act]
        return with_negative_stiffness(0.5 * (g + g.T), self.negative_stiffness_per_actuator)

    def stability_limits(self, tension_n: float | None = None) -> tuple[float, float, str]:
        """(K_crit of the ideal model, true K_crit, '') [N/m] at tension T [N], or (K_crit
        ideal, NaN, why no gain is stable) when the negative stiffness makes the strip
        statically unstable before any gain (for a status that must not fail).

        The true limit is that of the simulated strip with every actuator's negative
        stiffness (:func:`strip_model.stability.k_crit_true`); with the same k_neg at
        every actuator it is exactly K_crit - k_neg.
        """
        from .stability import NoStableGain, k_crit_equal, k_crit_true
        t = self.tension_n if tension_n is None else tension_n
        g = self.reduced.dc_gain(t)[:, :self.n_act]
        k_ideal = k_crit_equal(0.5 * (g + g.T))
        try:
            return k_ideal, k_crit_true(g, self.negative_stiffness_per_actuator), ''
        except NoStableGain as exc:
            return k_ideal, math.nan, str(exc)

    def k_crit(self, tension_n: float | None = None) -> tuple[float, float]:
        """(K_crit ideal, true K_crit) [N/m] (:meth:`stability_limits`); NoStableGain
        when no gain is stable."""
        from .stability import NoStableGain
        k_ideal, k_true, reason = self.stability_limits(tension_n)
        if reason:
            raise NoStableGain(reason)
        return k_ideal, k_true
