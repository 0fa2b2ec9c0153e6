"""Actuator carriages that follow the strip width (edge magnets, issue 15).

Real stabilizers move the magnet pairs with the coil width, so the edge pairs stay a
fixed distance inside the strip edges. The rules (SI units, offsets from the strip
centreline, mirror symmetric):

* the centre pair is fixed at 0;
* each edge pair sits ``edge_distance_m`` inside its strip edge: |x_edge| = W/2 - d
  (the paper's 1.2 m strip with d = 0.1 m gives 0.5 m, its layout);
* each inner pair sits midway between the centre and the edge pair: |x_inner| = |x_edge|/2
  (the paper's 0.25 m), so the pitch stays even across the width;
* every carriage has a travel range on its rail: |x_edge| in ``edge_travel_m``, |x_inner|
  in ``inner_travel_m``. A coil whose positions fall outside is refused with the reason,
  and the caller keeps its last safe layout;
* on a coil change the carriages move at ``speed_m_s`` (all at once, each straight to its
  new position): :class:`CarriageMove` gives the positions in time and when they arrive.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .schema import check_number


def _number(name: str, value, low: float, high: float) -> float:
    return check_number(name, value, low, high)


@dataclass(frozen=True)
class CarriageSettings:
    """Placement rule and travel of the five actuator carriages (SI units)."""

    edge_distance_m: float = 0.1
    edge_travel_m: tuple = (0.3, 0.75)
    inner_travel_m: tuple = (0.15, 0.375)
    speed_m_s: float = 0.05

    def __post_init__(self) -> None:
        object.__setattr__(self, 'edge_travel_m', tuple(float(v) for v in self.edge_travel_m))
        object.__setattr__(self, 'inner_travel_m',
                           tuple(float(v) for v in self.inner_travel_m))
        _number('edge_distance_m [m]', self.edge_distance_m, 0.0, 1.0)
        _number('speed_m_s [m/s]', self.speed_m_s, 1e-4, 10.0)
        for name in ('edge_travel_m', 'inner_travel_m'):
            lo, hi = (getattr(self, name) + (math.nan, math.nan))[:2]
            if len(getattr(self, name)) != 2 or not (0 < lo < hi < 5.0):
                raise ValueError(f'{name} must be [low, high] with 0 < low < high < 5 m, '
                                 f'got {getattr(self, name)!r}')

    def offsets(self, width_m: float) -> tuple:
        """The five offsets [m] for a strip of width W [m]; ValueError naming the carriage
        and its travel when a position cannot be reached."""
        width = _number('coil width_m [m]', width_m, 0.0, 10.0)
        edge = width / 2 - self.edge_distance_m
        inner = edge / 2
        lo, hi = self.edge_travel_m
        if not lo - 1e-9 <= edge <= hi + 1e-9:
            raise ValueError(f'coil width {width:g} m refused: the edge magnets would have to '
                             f'sit {edge:+.3f} m from the centreline ({self.edge_distance_m:g} m '
                             f'inside the edge), outside their travel {lo:g}-{hi:g} m')
        lo, hi = self.inner_travel_m
        if not lo - 1e-9 <= inner <= hi + 1e-9:
            raise ValueError(f'coil width {width:g} m refused: the inner magnets would have to '
                             f'sit {inner:+.3f} m from the centreline, outside their travel '
                             f'{lo:g}-{hi:g} m')
        return (-edge, -inner, 0.0, inner, edge)


class CarriageMove:
    """Carriages travelling from ``start`` to ``target`` offsets [m] at ``speed`` [m/s],
    starting at time ``t0_s`` [s] (time comes in as numbers)."""

    def __init__(self, start, target, speed_m_s: float, t0_s: float):
        self.start = tuple(float(v) for v in start)
        self.target = tuple(float(v) for v in target)
        if len(self.start) != len(self.target):
            raise ValueError('start and target must name the same carriages')
        self.speed = _number('speed_m_s [m/s]', speed_m_s, 1e-4, 10.0)
        self.t0 = float(t0_s)
        travel = max((abs(b - a) for a, b in zip(self.start, self.target)), default=0.0)
        self.duration_s = travel / self.speed

    def positions(self, t_s: float) -> tuple:
        """Offsets [m] at time t [s]: each carriage straight to its target at the speed."""
        dt = max(float(t_s) - self.t0, 0.0)
        out = []
        for a, b in zip(self.start, self.target):
            step = min(self.speed * dt, abs(b - a))
            out.append(a + math.copysign(step, b - a))
        return tuple(out)

    def arrived(self, t_s: float) -> bool:
        return float(t_s) >= self.t0 + self.duration_s - 1e-12
