"""Parameters of the strip model, in SI units, with the paper's values as defaults.

Table 1 of Jung et al. (2013) gives the geometry and material; section 5.1 the actuator
row.  Every value is validated by :meth:`StripParameters.validate`, which raises
``ValueError`` naming the bad field and value.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

KGF_TO_N = 9.80665
"""One kilogram-force in newtons (the paper's tensions are in kgf)."""

PRESTRESS_MODELS = ('poisson_restrained', 'uniaxial', 'plane_stress')
"""In-plane prestress models (see :mod:`strip_model.prestress`)."""

TENSION_RANGE_N = (1.0, 2.0e5)
"""Tensions the model accepts [N] (0.1 to 20394 kgf); every tension check uses it."""

LINE_WIDTH_RANGE_M = (0.6, 2.0)
"""Coil widths the line takes [m].  With the magnets fixed at +-0.5 m from the centreline
(the paper's layout) a coil must also cover them, at least FIXED_LAYOUT_MIN_WIDTH_M; with
carriages (strip_model.carriages) their travel decides."""

FIXED_LAYOUT_MIN_WIDTH_M = 1.05
"""Narrowest strip for the fixed magnet layout [m]: the outer pairs 2.5 cm inside the edge."""

LINE_THICKNESS_RANGE_M = (1e-4, 5e-3)
"""Coil thicknesses the line takes [m] (0.1 to 5 mm; a galvanizing line runs 0.2-3 mm)."""


def kgf_to_n(value_kgf: float) -> float:
    """Convert kilogram-force to newtons."""
    return float(value_kgf) * KGF_TO_N


def n_to_kgf(value_n: float) -> float:
    """Convert newtons to kilogram-force."""
    return float(value_n) / KGF_TO_N


@dataclass(frozen=True)
class StripParameters:
    """Geometry, material, mesh and actuator layout of the strip span (Table 1).

    Coordinates: x across the width (0 at the drive-side edge), y along the strip from
    the lower roller (y = 0) to the upper roller (y = length_m); both roller edges are
    clamped, the long edges are free.  Actuator/sensor pairs sit at ``actuator_y_m``
    (mid-height when None) and at ``actuator_offsets_m`` from the strip centreline: the
    magnets are fixed in the machine, so a narrower coil keeps their positions.
    """

    width_m: float = 1.2
    length_m: float = 2.0
    thickness_m: float = 0.8e-3
    youngs_modulus_pa: float = 200e9
    poisson_ratio: float = 0.3
    density_kg_m3: float = 7850.0
    mesh_nx: int = 20
    mesh_ny: int = 30
    actuator_offsets_m: tuple[float, ...] = (-0.5, -0.25, 0.0, 0.25, 0.5)
    actuator_y_m: float | None = None
    prestress: str = 'poisson_restrained'

    def __post_init__(self) -> None:
        object.__setattr__(self, 'actuator_offsets_m',
                           tuple(float(v) for v in self.actuator_offsets_m))
        self.validate()

    def with_(self, **changes) -> 'StripParameters':
        """Return a copy with some fields changed (validated)."""
        return dataclasses.replace(self, **changes)

    @property
    def sensor_y_m(self) -> float:
        """Height of the actuator/sensor row above the lower roller [m]."""
        return self.length_m / 2 if self.actuator_y_m is None else float(self.actuator_y_m)

    @property
    def actuator_x_m(self) -> tuple[float, ...]:
        """Actuator positions across the width, measured from the edge x = 0 [m]."""
        return tuple(self.width_m / 2 + off for off in self.actuator_offsets_m)

    @property
    def bending_stiffness_nm(self) -> float:
        """Plate flexural rigidity D = E h^3 / (12 (1 - nu^2)) [N m]."""
        nu = self.poisson_ratio
        return self.youngs_modulus_pa * self.thickness_m ** 3 / (12 * (1 - nu * nu))

    @property
    def n_actuators(self) -> int:
        return len(self.actuator_offsets_m)

    def validate(self) -> None:
        """Raise ValueError naming the first field that is out of its physical range."""
        positive = ('width_m', 'length_m', 'thickness_m', 'youngs_modulus_pa',
                    'density_kg_m3')
        for name in positive:
            value = getattr(self, name)
            if not _finite(value) or value <= 0:
                raise ValueError(f'{name} must be a positive finite number, got {value!r}')
        if self.thickness_m >= 0.05 * min(self.width_m, self.length_m):
            raise ValueError(f'thickness_m={self.thickness_m!r} is too large for a thin plate')
        nu = self.poisson_ratio
        if not _finite(nu) or not 0.0 <= nu < 0.5:
            raise ValueError(f'poisson_ratio must be in [0, 0.5), got {nu!r}')
        for name in ('mesh_nx', 'mesh_ny'):
            value = getattr(self, name)
            if not isinstance(value, int) or isinstance(value, bool) or not 2 <= value <= 400:
                raise ValueError(f'{name} must be an integer from 2 to 400, got {value!r}')
        dx, dy = self.width_m / self.mesh_nx, self.length_m / self.mesh_ny
        aspect = max(dx / dy, dy / dx)
        if aspect > MAX_ELEMENT_ASPECT:
            raise ValueError(f'elements of {dx:.3g} m x {dy:.3g} m (width_m {self.width_m:g} / '
                             f'mesh_nx {self.mesh_nx}, length_m {self.length_m:g} / mesh_ny '
                             f'{self.mesh_ny}) are {aspect:.0f}:1; at most '
                             f'{MAX_ELEMENT_ASPECT:g}:1 describes plate bending: change the '
                             'mesh or the geometry')
        if self.prestress not in PRESTRESS_MODELS:
            raise ValueError(f'prestress must be one of {PRESTRESS_MODELS}, '
                             f'got {self.prestress!r}')
        if len(self.actuator_offsets_m) < 1:
            raise ValueError('actuator_offsets_m must name at least one actuator')
        half = self.width_m / 2
        for off in self.actuator_offsets_m:
            if not _finite(off) or abs(off) >= half:
                raise ValueError(f'actuator offset {off!r} m is off the strip '
                                 f'(|offset| must be < width_m/2 = {half:g} m)')
        if len(set(self.actuator_offsets_m)) != len(self.actuator_offsets_m):
            raise ValueError(f'actuator_offsets_m has duplicates: {self.actuator_offsets_m}')
        y = self.sensor_y_m
        if not _finite(y) or not 0 < y < self.length_m:
            raise ValueError(f'actuator_y_m={self.actuator_y_m!r} is off the span '
                             f'(0 < y < length_m = {self.length_m:g} m)')


COARSE_MESH = (12, 18)
"""Below this many elements across (mesh_nx) or along (mesh_ny) K_crit comes out high:
+0.8 % at 12 x 18, +1.3 % at 10 x 15, +3.3 % at 2 x 30, +15 % at 2 x 2 (600 kgf, against
40 x 60; +2.1 %, +3.0 %, +7.5 %, +23 % at 2000 kgf); the default 20 x 30 is +0.2 %."""

MAX_ELEMENT_ASPECT = 10.0
"""Largest ratio of an element's sides: beyond it the plate elements misrepresent bending."""


def model_warnings(p: StripParameters) -> list[str]:
    """What makes a valid model questionable for this line: a width outside the coils the
    line takes, a mesh too coarse for K_crit (it comes out high, on the unsafe side)."""
    out = []
    lo, hi = LINE_WIDTH_RANGE_M
    if not lo <= p.width_m <= hi:
        out.append(f'width_m = {p.width_m:g} m is outside the coil widths of the line '
                   f'({lo:g}-{hi:g} m)')
    lo, hi = LINE_THICKNESS_RANGE_M
    if not lo <= p.thickness_m <= hi:
        out.append(f'thickness_m = {p.thickness_m:g} m is outside the coil thicknesses of '
                   f'the line ({lo:g}-{hi:g} m)')
    nx, ny = COARSE_MESH
    if p.mesh_nx < nx or p.mesh_ny < ny:
        out.append(f'mesh {p.mesh_nx} x {p.mesh_ny} elements is coarser than {nx} x {ny}: '
                   'K_crit and the frequencies come out high (K_crit +0.8 % at 12 x 18, '
                   '+3 % at 2 x 30, +15 % at 2 x 2 against 40 x 60 at 600 kgf)')
    return out


def validate_tension(tension_n: float, low_n: float = TENSION_RANGE_N[0],
                     high_n: float = TENSION_RANGE_N[1]) -> float:
    """Return tension_n as float, or raise ValueError if it is not finite and in range [N]."""
    try:
        value = float(tension_n)
    except (TypeError, ValueError):
        raise ValueError(f'tension must be a number in N, got {tension_n!r}') from None
    if not _finite(value) or not low_n <= value <= high_n:
        raise ValueError(f'tension {tension_n!r} N is outside [{low_n:g}, {high_n:g}] N '
                         f'({n_to_kgf(low_n):.4g} to {n_to_kgf(high_n):.5g} kgf)')
    return value


def _finite(value) -> bool:
    try:
        return math.isfinite(float(value))
    except (TypeError, ValueError):
        return False
