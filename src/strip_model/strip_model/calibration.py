"""Calibrated strip model: what commissioning measured, in a file the scheduler loads.

``strip-bag identify`` (strip_model.identification) fits three physical corrections to
the nominal model so that it reproduces the DC gain measured on the line:

* ``negative_stiffness_n_per_m`` k_j [N/m] per actuator: the total negative stiffness
  at actuator j (the biased magnets' own and whatever the model lacks).  It replaces
  the scheduler's ``magnet_negative_stiffness_n_per_m`` / electromagnet k_neg;
* ``tension_reading_scale`` s and ``tension_reading_offset_n`` o: the tension reading
  is s T_true + o [N], so the strip's tension is T_true = (T_reading - o) / s;
* ``thickness_scale`` r: the strip's bending thickness is r times the coil thickness.

The calibrated DC gain at a tension reading is

    g_cal(T_reading) = with_negative_stiffness(g(T_true; r h), k)      (eqs. 48, 62)

and its limit K_crit = 1 / lambda_max(g_cal) (eq. 50) already includes k_j.  The file
is YAML (docs/commissioning.md); :func:`load_calibration` validates every field and
raises :class:`CalibrationError` naming the one that is wrong.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from .fem import build_fe_model
from .params import StripParameters
from .stability import dc_gain, k_crit_equal, with_negative_stiffness

FORMAT = 'strip-stabilizer-calibration/1'


class CalibrationError(ValueError):
    """A calibration file is missing, unreadable or has a bad field."""


def _finite(name: str, value, low: float = -math.inf, high: float = math.inf) -> float:
    if isinstance(value, bool):
        raise CalibrationError(f'{name} must be a number, got {value!r}')
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise CalibrationError(f'{name} must be a number, got {value!r}') from None
    if not math.isfinite(v) or not low <= v <= high:
        raise CalibrationError(f'{name} must be finite and in [{low:g}, {high:g}], '
                               f'got {value!r}')
    return v


@dataclass(frozen=True)
class ModelCalibration:
    """Corrections of the nominal strip model (module docstring); SI units.

    ``*_sigma`` are one-standard-deviation uncertainties of the fit; ``nominal`` records
    the model the corrections apply to (thickness, width, k_neg assumed at
    commissioning), ``source`` where they come from, ``checks`` the measured and
    calibrated limits per tension (documentation, not used by the scheduler).
    """

    negative_stiffness_n_per_m: tuple
    tension_reading_scale: float = 1.0
    tension_reading_offset_n: float = 0.0
    thickness_scale: float = 1.0
    negative_stiffness_sigma_n_per_m: tuple = ()
    tension_reading_scale_sigma: float = 0.0
    thickness_scale_sigma: float = 0.0
    tension_reading_offset_sigma_n: float = 0.0  # 0: the offset was given, not fitted
    nominal: dict = field(default_factory=dict)
    source: dict = field(default_factory=dict)
    checks: list = field(default_factory=list)

    def __post_init__(self):
        k = tuple(self.negative_stiffness_n_per_m)
        if not 1 <= len(k) <= 20:
            raise CalibrationError('negative_stiffness_n_per_m must list one value per '
                                   f'actuator, got {k!r}')
        object.__setattr__(self, 'negative_stiffness_n_per_m',
                           tuple(_finite(f'negative_stiffness_n_per_m[{i + 1}] [N/m]', v,
                                         -1e5, 1e5) for i, v in enumerate(k)))
        sig = tuple(self.negative_stiffness_sigma_n_per_m)
        if sig and len(sig) != len(k):
            raise CalibrationError('negative_stiffness_sigma_n_per_m must have as many values '
                                   'as negative_stiffness_n_per_m')
        object.__setattr__(self, 'negative_stiffness_sigma_n_per_m',
                           tuple(_finite('negative_stiffness_sigma_n_per_m [N/m]', v, 0.0)
                                 for v in sig))
        _finite('tension_reading_scale', self.tension_reading_scale, 0.5, 2.0)
        _finite('tension_reading_offset_n [N]', self.tension_reading_offset_n, -1e4, 1e4)
        _finite('thickness_scale', self.thickness_scale, 0.5, 2.0)
        _finite('tension_reading_scale_sigma', self.tension_reading_scale_sigma, 0.0)
        _finite('thickness_scale_sigma', self.thickness_scale_sigma, 0.0)
        _finite('tension_reading_offset_sigma_n [N]', self.tension_reading_offset_sigma_n, 0.0)

    @property
    def n_actuators(self) -> int:
        return len(self.negative_stiffness_n_per_m)

    def true_tension(self, reading_n: float) -> float:
        """Strip tension [N] for a tension reading [N]: (reading - offset) / scale."""
        return (float(reading_n) - self.tension_reading_offset_n) / self.tension_reading_scale

    def strip(self, params: StripParameters) -> StripParameters:
        """The strip the line holds for a coil described by ``params`` (thickness scaled)."""
        if self.thickness_scale == 1.0:
            return params
        return params.with_(thickness_m=params.thickness_m * self.thickness_scale)

    def dc_gain(self, params: StripParameters, reading_n: float, factor=None) -> np.ndarray:
        """Calibrated DC gain g_cal [m/N] at a tension reading [N] (module docstring)."""
        if params.n_actuators != self.n_actuators:
            raise CalibrationError(f'the calibration has {self.n_actuators} actuators, the '
                                   f'model {params.n_actuators}')
        model = build_fe_model(self.strip(params))
        g = dc_gain(model, self.true_tension(reading_n), factor=factor)
        return with_negative_stiffness(g, self.negative_stiffness_n_per_m)

    def k_crit(self, params: StripParameters, reading_n: float) -> float:
        """Calibrated equal-gain limit [N/m] at a tension reading [N] (k_j included)."""
        return k_crit_equal(self.dc_gain(params, reading_n))

    # -- file ------------------------------------------------------------------
    def to_dict(self) -> dict:
        out = {'format': FORMAT}
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            out[f.name] = list(v) if isinstance(v, tuple) else v
        return out

    def save(self, path) -> Path:
        path = Path(path)
        text = ('# Strip model calibration from commissioning (docs/commissioning.md).\n'
                '# The gain scheduler loads it with model_calibration_file.\n')
        path.write_text(text + yaml.safe_dump(_plain(self.to_dict()), sort_keys=False))
        return path


def _plain(value):
    """Plain YAML types (numpy scalars and arrays to float and lists)."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_plain(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


def calibration_from_dict(data, source: str = '<calibration>') -> ModelCalibration:
    """Validate a mapping read from a calibration file (CalibrationError if bad)."""
    if not isinstance(data, dict):
        raise CalibrationError(f'{source}: a calibration file must be a mapping')
    if data.get('format') != FORMAT:
        raise CalibrationError(f'{source}: format must be {FORMAT!r}, got '
                               f'{data.get("format")!r}')
    names = {f.name for f in dataclasses.fields(ModelCalibration)}
    unknown = set(data) - names - {'format'}
    if unknown:
        raise CalibrationError(f'{source}: unknown key(s) {sorted(unknown)}')
    if 'negative_stiffness_n_per_m' not in data:
        raise CalibrationError(f'{source}: negative_stiffness_n_per_m is required')
    kwargs = {k: v for k, v in data.items() if k in names}
    for key in ('nominal', 'source'):
        if not isinstance(kwargs.get(key, {}), dict):
            raise CalibrationError(f'{source}: {key} must be a mapping')
    if not isinstance(kwargs.get('checks', []), list):
        raise CalibrationError(f'{source}: checks must be a list')
    if not isinstance(kwargs['negative_stiffness_n_per_m'], (list, tuple)):
        raise CalibrationError(f'{source}: negative_stiffness_n_per_m must be a list')
    try:
        return ModelCalibration(**kwargs)
    except CalibrationError as exc:
        raise CalibrationError(f'{source}: {exc}') from None


def load_calibration(path) -> ModelCalibration:
    """Read and validate a calibration file (CalibrationError with a one-line reason)."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise CalibrationError(f'cannot read calibration file {path}: '
                               f'{exc.strerror or exc}') from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError:
        raise CalibrationError(f'{path}: not valid YAML') from None
    return calibration_from_dict(data, str(path))
