"""Disturbances of the strip: roller eccentricity, air-knife noise, crossbow (docs/plant.md).

The paper gives only eq. (63), F_d(t) = sin(2 pi f_d t) with f_d = 5 Hz and 1 N, and not
where it enters.  Our choices, all configurable:

* Roller eccentricity: a sinusoidal force A sin(2 pi f t + phi) shared equally by a set
  of entry points (default: 13 points across the full width at 0.2 m above the lower
  (sink-side) roller, i.e. a line load close to the roller whose eccentricity drives it).
* Air knife: a band-limited Gaussian force (Butterworth band-pass, default 1-30 Hz, RMS
  0.5 N) spread as a uniform pressure over a band across the width (default
  y = 0.05-0.15 m, just above the bath), seeded for reproducibility.
* Crossbow: a residual transverse curvature.  The strip leaves the sink roller with a
  stress-free shape w0(x) (independent of y); the rollers clamp it flat and the tension
  resists it.  With the plate energy 1/2 (w - w0)^T K_bend (w - w0) + T/2 w^T K_geo w
  the equilibrium is K(T) w = K_bend w0: the crossbow is the equivalent static load
  f = K_bend w0 (only curvature loads it; a rigid offset gives no load), reduced as an
  extra input of the Krylov model.  Shapes: 'parabolic' (C-bow, w0 = (x - W/2)^2 / 2)
  and 'w_shape' (w0 = cos(2 pi (x - W/2) / W)).  Under tension the interior is mostly
  pulled flat and the free edges curl within sqrt(D / N) (about 5 cm); the bow the
  stabilizer sees is its size: the depth of the static response at the sensor row,
  centre minus the mean of the outermost sensor positions, at a reference tension.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.signal as sig

from .fem import StripFEModel

CROSSBOW_SHAPES = ('parabolic', 'w_shape')


def sinusoid(t_s: float, amplitude_n: float, frequency_hz: float, phase_rad: float = 0.0):
    """Eq. (63): F_d(t) = A sin(2 pi f t + phi) [N]."""
    return amplitude_n * math.sin(2.0 * math.pi * frequency_hz * t_s + phase_rad)


def point_load_vector(model: StripFEModel, x_m, y_m) -> np.ndarray:
    """Full-order load of 1 N total shared equally by points (x_m[i], y_m) [m]."""
    x = np.atleast_1d(np.asarray(x_m, dtype=float))
    p = model.params
    if x.size == 0 or not np.all(np.isfinite(x)) or np.any((x < 0) | (x > p.width_m)):
        raise ValueError(f'entry points x must lie on the strip, 0..{p.width_m} m, got {x}')
    if not np.isfinite(y_m) or not 0 < y_m < p.length_m:
        raise ValueError(f'entry height y must lie inside the span, 0..{p.length_m} m, '
                         f'got {y_m!r}')
    op = model.point_operator(np.vstack([x, np.full(x.size, float(y_m))]))
    return op.sum(axis=0) / x.size


def band_load_vector(model: StripFEModel, y_low_m: float, y_high_m: float) -> np.ndarray:
    """Full-order load of 1 N total as a uniform pressure over y_low..y_high, full width."""
    p = model.params
    if not (0 <= y_low_m < y_high_m <= p.length_m):
        raise ValueError(f'air-knife band must satisfy 0 <= y_low < y_high <= {p.length_m} m,'
                         f' got {y_low_m!r}..{y_high_m!r}')
    area = p.width_m * (y_high_m - y_low_m)

    def pressure(x, y):
        return np.where((y >= y_low_m) & (y <= y_high_m), 1.0 / area, 0.0)

    vec = model.load_vector(pressure)
    total = _total_force(model, vec)
    return vec / total  # quadrature of the step edge: normalize to exactly 1 N


def _total_force(model: StripFEModel, vec: np.ndarray) -> float:
    """Net force of a load vector: its work on a uniform unit translation."""
    ones = model.basis.project(lambda x: 1.0 + 0.0 * x[0])
    return float(vec @ ones[model.free])


def natural_shape(shape: str, width_m: float):
    """Stress-free crossbow shape w0(x) (unit scale) as a callable on coordinates."""
    if shape == 'parabolic':
        return lambda x: 0.5 * (x[0] - width_m / 2) ** 2
    if shape == 'w_shape':
        return lambda x: np.cos(2 * np.pi * (x[0] - width_m / 2) / width_m)
    raise ValueError(f'crossbow shape must be one of {CROSSBOW_SHAPES}, got {shape!r}')


def crossbow_load_vector(model: StripFEModel, shape: str = 'parabolic') -> np.ndarray:
    """Equivalent load f = (K_bend w0)_free of a unit stress-free crossbow shape."""
    from skfem import BilinearForm, asm
    from skfem.helpers import dd, ddot, trace

    p = model.params
    rigidity, nu = p.bending_stiffness_nm, p.poisson_ratio

    @BilinearForm
    def bending(u, v, w):  # the same Kirchhoff form as fem.py, over all DOFs
        return rigidity * ((1 - nu) * ddot(dd(u), dd(v)) + nu * trace(dd(u)) * trace(dd(v)))

    w0 = model.basis.project(natural_shape(shape, p.width_m))
    k_full = asm(bending, model.basis)
    return np.asarray(k_full @ w0)[model.free]


def row_points(model: StripFEModel, n: int = 41) -> np.ndarray:
    """Points (2 x n) at the sensor row from the first to the last sensor [m]."""
    p = model.params
    x = p.actuator_x_m
    return np.vstack([np.linspace(min(x), max(x), n), np.full(n, p.sensor_y_m)])


def crossbow_depth_per_unit(model: StripFEModel, load: np.ndarray, tension_n: float) -> float:
    """Signed depth [m] of the static response to ``load`` at the sensor row, tension T.

    Depth = value midway between the outermost sensors minus the mean of the values at
    them (peak-to-valley for a C-bow); its sign tells the direction of the bow.
    """
    w = model.factorize(tension_n).solve(load)
    row = model.point_operator(row_points(model)) @ w
    return float(row[len(row) // 2] - 0.5 * (row[0] + row[-1]))


class BandLimitedNoise:
    """Gaussian noise through a Butterworth band-pass, unit RMS, generated in blocks.

    ``next()`` returns one sample per call at the rate ``sample_rate_hz``; the output is
    scaled so that its stationary RMS is 1 (times ``rms`` at use).
    """

    def __init__(self, sample_rate_hz: float, low_hz: float, high_hz: float, order: int = 2,
                 seed: int = 0, block: int = 4096):
        nyq = 0.5 * sample_rate_hz
        if not (0 < low_hz < high_hz < nyq):
            raise ValueError(f'noise band must satisfy 0 < low < high < {nyq:g} Hz, '
                             f'got {low_hz!r}..{high_hz!r}')
        self.sos = sig.butter(order, [low_hz, high_hz], btype='bandpass', fs=sample_rate_hz,
                              output='sos')
        impulse = sig.sosfilt(self.sos, np.r_[1.0, np.zeros(int(20 * sample_rate_hz / low_hz))])
        self.gain = 1.0 / math.sqrt(float(np.sum(impulse ** 2)))
        self.rng = np.random.default_rng(seed)
        self.zi = sig.sosfilt_zi(self.sos) * 0.0
        self.block = block
        self._buf = np.empty(0)
        self._i = 0

    def take(self, n: int) -> np.ndarray:
        """The next n samples at once (the same values as n calls of :meth:`next`)."""
        out = np.empty(int(n))
        done = 0
        while done < n:
            if self._i >= self._buf.size:
                self._refill()
            m = min(n - done, self._buf.size - self._i)
            out[done:done + m] = self._buf[self._i:self._i + m]
            self._i += m
            done += m
        return out

    def _refill(self) -> None:
        white = self.rng.standard_normal(self.block)
        self._buf, self.zi = sig.sosfilt(self.sos, white, zi=self.zi)
        self._buf *= self.gain
        self._i = 0

    def next(self) -> float:
        if self._i >= self._buf.size:
            white = self.rng.standard_normal(self.block)
            self._buf, self.zi = sig.sosfilt(self.sos, white, zi=self.zi)
            self._buf *= self.gain
            self._i = 0
        value = self._buf[self._i]
        self._i += 1
        return float(value)
