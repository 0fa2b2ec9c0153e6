"""Actuator models: the paper's ideal force source and the biased electromagnet pair (5.1).

Pilot line (section 5.1): each actuator is a pair of electromagnets facing both sides of
the strip, D = 30 mm apart (nominal gap g0 = 15 mm each side), 180 N at 6 A, biased with
0.65 A because a magnet only attracts.  A magnet's force follows the usual law

    F = k_m i^2 / g^2,   k_m = F_max g0^2 / i_max^2 = 1.125e-3 N m^2 / A^2.

The top magnet (on the +z side) sees the gap g0 - z, the bottom one g0 + z.  The current
amplifiers realise a commanded force F_c with the bias kept on both magnets and the
extra current on the side that must pull, computed for the nominal gap (the amplifier
does not know the true gap):

    i_top = sqrt(i_b^2 + max(F_c, 0) / c0),  i_bot = sqrt(i_b^2 + max(-F_c, 0) / c0),
    c0 = k_m / g0^2,  currents limited to i_max,

so the net force at z = 0 equals F_c exactly.  Away from z = 0 the force grows as the
strip nears a magnet: the linearization at F_c = 0 is a negative stiffness

    k_neg = dF/dz = 4 k_m i_b^2 / g0^3        (563 N/m for the pilot line),

and at a static force F it is k_neg + 2 |F| / g0.  With k_neg at every actuator the
true equal-gain PPF limit is K_crit - k_neg exactly (see stability.py, Woodbury).
Amplifier and inductance dynamics are left out, as in the paper (the 100 V PWM
amplifier makes them fast compared with the 1 ms scan).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

ACTUATOR_MODELS = ('ideal', 'electromagnet')

PILOT_BIAS_CURRENT_A = 0.65
PILOT_NOMINAL_GAP_M = 0.015
PILOT_MAX_FORCE_N = 180.0
PILOT_MAX_CURRENT_A = 6.0


def _positive(name: str, value: float) -> float:
    value = float(value)
    if not math.isfinite(value) or value <= 0:
        raise ValueError(f'{name} must be a positive finite number, got {value!r}')
    return value


def magnet_coefficient(max_force_n: float = PILOT_MAX_FORCE_N,
                       max_current_a: float = PILOT_MAX_CURRENT_A,
                       nominal_gap_m: float = PILOT_NOMINAL_GAP_M) -> float:
    """k_m = F_max g0^2 / i_max^2 [N m^2 / A^2] of F = k_m i^2 / g^2 (180 N at 6 A, 15 mm)."""
    f = _positive('max_force_n', max_force_n)
    i = _positive('max_current_a', max_current_a)
    g0 = _positive('nominal_gap_m', nominal_gap_m)
    return f * g0 * g0 / (i * i)


def electromagnet_negative_stiffness(bias_current_a: float = PILOT_BIAS_CURRENT_A,
                                     nominal_gap_m: float = PILOT_NOMINAL_GAP_M,
                                     max_force_n: float = PILOT_MAX_FORCE_N,
                                     max_current_a: float = PILOT_MAX_CURRENT_A,
                                     static_force_n: float = 0.0) -> float:
    """Negative stiffness k_neg = dF/dz [N/m] of a biased magnet pair, at a static force.

    k_neg = 4 k_m i_b^2 / g0^3 + 2 |F| / g0 (module docstring).  Pass it to the stability
    functions as ``extra_stiffness_n_per_m = -k_neg``; K_crit_true = K_crit - k_neg.
    """
    i_b = float(bias_current_a)
    if not math.isfinite(i_b) or i_b < 0:
        raise ValueError(f'bias_current_a must be finite and >= 0, got {bias_current_a!r}')
    if i_b > max_current_a:
        raise ValueError(f'bias_current_a={i_b} A exceeds max_current_a={max_current_a} A')
    f = float(static_force_n)
    if not math.isfinite(f):
        raise ValueError(f'static_force_n must be finite, got {static_force_n!r}')
    k_m = magnet_coefficient(max_force_n, max_current_a, nominal_gap_m)
    g0 = float(nominal_gap_m)
    return 4.0 * k_m * i_b * i_b / g0 ** 3 + 2.0 * abs(f) / g0


@dataclass(frozen=True)
class IdealForceSource:
    """The paper's actuator: applies the commanded force, saturated to +-force_limit_n."""

    force_limit_n: float = PILOT_MAX_FORCE_N

    def __post_init__(self):
        _positive('force_limit_n', self.force_limit_n)

    @property
    def negative_stiffness_n_per_m(self) -> float:
        return 0.0

    def force(self, command_n: np.ndarray, displacement_m: np.ndarray) -> np.ndarray:
        """Applied force [N] for commands [N] (the displacement does not matter)."""
        return np.minimum(np.maximum(command_n, -self.force_limit_n), self.force_limit_n)


@dataclass(frozen=True)
class ElectromagnetPair:
    """Biased electromagnet pair of section 5.1 (module docstring), one per actuator.

    ``force_limit_n`` additionally saturates the command (the controller's limit);
    the currents are limited to ``max_current_a``.
    """

    bias_current_a: float = PILOT_BIAS_CURRENT_A
    nominal_gap_m: float = PILOT_NOMINAL_GAP_M
    max_force_n: float = PILOT_MAX_FORCE_N
    max_current_a: float = PILOT_MAX_CURRENT_A
    force_limit_n: float = PILOT_MAX_FORCE_N
    min_gap_m: float = 1e-4

    def __post_init__(self):
        _positive('force_limit_n', self.force_limit_n)
        _positive('min_gap_m', self.min_gap_m)
        electromagnet_negative_stiffness(self.bias_current_a, self.nominal_gap_m,
                                         self.max_force_n, self.max_current_a)

    @property
    def coefficient(self) -> float:
        """k_m [N m^2 / A^2]."""
        return magnet_coefficient(self.max_force_n, self.max_current_a, self.nominal_gap_m)

    @property
    def negative_stiffness_n_per_m(self) -> float:
        """k_neg at zero force [N/m]."""
        return electromagnet_negative_stiffness(self.bias_current_a, self.nominal_gap_m,
                                                self.max_force_n, self.max_current_a)

    def currents(self, command_n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(i_top, i_bot) [A] the amplifiers drive for force commands [N]."""
        c0 = self.coefficient / self.nominal_gap_m ** 2
        f = np.clip(np.asarray(command_n, dtype=float), -self.force_limit_n, self.force_limit_n)
        ib2 = self.bias_current_a ** 2
        i_top = np.sqrt(ib2 + np.maximum(f, 0.0) / c0)
        i_bot = np.sqrt(ib2 + np.maximum(-f, 0.0) / c0)
        return np.minimum(i_top, self.max_current_a), np.minimum(i_bot, self.max_current_a)

    def force(self, command_n: np.ndarray, displacement_m: np.ndarray) -> np.ndarray:
        """Net force on the strip [N], + towards the +z magnet, at displacements z [m]."""
        i_top, i_bot = self.currents(command_n)
        z = np.asarray(displacement_m, dtype=float)
        g_top = np.maximum(self.nominal_gap_m - z, self.min_gap_m)
        g_bot = np.maximum(self.nominal_gap_m + z, self.min_gap_m)
        k_m = self.coefficient
        return k_m * (i_top ** 2 / g_top ** 2 - i_bot ** 2 / g_bot ** 2)


def make_actuator(model: str, force_limit_n: float = PILOT_MAX_FORCE_N, **electromagnet):
    """Build the actuator model named ``model`` ('ideal' or 'electromagnet')."""
    if model == 'ideal':
        return IdealForceSource(force_limit_n=force_limit_n)
    if model == 'electromagnet':
        return ElectromagnetPair(force_limit_n=force_limit_n, **electromagnet)
    raise ValueError(f'actuator model must be one of {ACTUATOR_MODELS}, got {model!r}')
