"""Modal analysis of the tensioned strip (paper section 2.2, Table 2, Fig. 5).

Undamped eigenproblem K(T) phi = omega^2 M phi.  Each mode is labelled (nx, my) by its
nodal lines: nx = number of nodal lines running along the strip (sign changes across
the width), my = number running across the width (sign changes along the strip).
``visibility`` is how strongly the actuator row sees the mode; Table 2 lists only
modes that the mid-height row can see.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import scipy.sparse.linalg as spla

from .fem import StripFEModel

LABEL_GRID = (49, 81)  # sample points across the width and along the strip


@dataclass(frozen=True)
class Mode:
    """One natural mode: frequency [Hz], nodal-line label, visibility at the sensors."""

    frequency_hz: float
    nx: int
    my: int
    visibility: float
    sensor_shape: tuple[float, ...]

    def as_dict(self) -> dict:
        return {'frequency_hz': self.frequency_hz, 'nx': self.nx, 'my': self.my,
                'visibility': self.visibility, 'sensor_shape': list(self.sensor_shape)}


class BucklingError(ValueError):
    """The prestressed strip has a negative stiffness eigenvalue (wrinkling)."""


def solve_modes(model: StripFEModel, tension_n: float, n_modes: int = 20):
    """Lowest n_modes eigenpairs: (frequencies [Hz], mass-normalized shapes [free DOFs]).

    Raises BucklingError when K(T) is not positive definite.
    """
    k = model.stiffness(tension_n)
    try:
        lu = model.factorize(tension_n)
    except ValueError as exc:
        raise BucklingError(str(exc)) from None
    inverse = spla.LinearOperator(k.shape, matvec=lu.solve, dtype=float)
    vals, vecs = spla.eigsh(k, k=n_modes, M=model.mass, sigma=0.0, which='LM',
                            OPinv=inverse)
    order = np.argsort(vals)
    vals, vecs = vals[order], vecs[:, order]
    if vals[0] <= 0:
        raise BucklingError(f'K(T) has {int(np.sum(vals <= 0))} non-positive eigenvalue(s) '
                            f'at T = {tension_n:g} N: the prestress field buckles the strip')
    return np.sqrt(vals) / (2 * np.pi), vecs


def _sign_changes(line: np.ndarray, floor: float) -> int:
    signs = np.sign(line[np.abs(line) > floor])
    return int(np.count_nonzero(np.diff(signs)))


@functools.lru_cache(maxsize=8)
def _grid_operator(model: StripFEModel, n_x: int, n_y: int):
    """Operator sampling w on an n_x x n_y grid (roller rows excluded): (ops, shape)."""
    p = model.params
    xs = np.linspace(0.0, p.width_m, n_x)
    ys = np.linspace(0.0, p.length_m, n_y + 2)[1:-1]
    gx, gy = np.meshgrid(xs, ys)
    return model.point_operator(np.array([gx.ravel(), gy.ravel()])), gx.shape


def label_from_grid(w: np.ndarray) -> tuple[int, int]:
    """(nx, my) nodal-line counts of a mode sampled on a grid (rows along the strip)."""
    floor = 0.05 * np.abs(w).max()
    row = w[np.argmax(np.sum(w * w, axis=1)), :]     # across the width
    col = w[:, np.argmax(np.sum(w * w, axis=0))]     # along the strip
    return _sign_changes(row, floor), _sign_changes(col, floor)


def label_mode(model: StripFEModel, shape: np.ndarray) -> tuple[int, int]:
    """(nx, my) nodal-line counts of one mode shape (free-DOF vector)."""
    op, grid = _grid_operator(model, *LABEL_GRID)
    return label_from_grid((op @ shape).reshape(grid))


def modal_analysis(model: StripFEModel, tension_n: float, n_modes: int = 20) -> list[Mode]:
    """Modes of the strip at tension T [N], lowest first, labelled (Table 2, Fig. 5)."""
    return modes_and_shapes(model, tension_n, n_modes)[0]


def modes_and_shapes(model: StripFEModel, tension_n: float, n_modes: int = 20):
    """(list of Mode as :func:`modal_analysis`, mass-normalized shapes [free DOFs] as
    columns), for callers that also draw the shapes (:func:`shapes_on_grid`)."""
    freqs, shapes = solve_modes(model, tension_n, n_modes)
    at_sensors = model.outputs @ shapes  # (n_act, n_modes)
    op, grid = _grid_operator(model, *LABEL_GRID)
    sampled = op @ shapes
    modes = []
    for i, f in enumerate(freqs):
        w = sampled[:, i].reshape(grid)
        nx, my = label_from_grid(w)
        seen = float(np.abs(at_sensors[:, i]).max() / np.abs(w).max())
        modes.append(Mode(float(f), nx, my, seen, tuple(float(v) for v in at_sensors[:, i])))
    return modes, shapes


def shapes_on_grid(model: StripFEModel, shapes: np.ndarray, n_x: int, n_y: int):
    """Mode shapes (free-DOF columns) sampled on an n_x x n_y grid over the whole span,
    roller rows included: (w (n_modes, n_y, n_x) [m], (xs, ys) [m])."""
    p = model.params
    xs = np.linspace(0.0, p.width_m, n_x)
    ys = np.linspace(0.0, p.length_m, n_y)
    gx, gy = np.meshgrid(xs, ys)
    w = model.point_operator(np.array([gx.ravel(), gy.ravel()])) @ shapes
    return w.T.reshape(shapes.shape[1], n_y, n_x), (xs, ys)


def visible_modes(modes: list[Mode], threshold: float = 0.05) -> list[Mode]:
    """Modes whose largest sensor amplitude exceeds threshold x their peak amplitude."""
    return [m for m in modes if m.visibility >= threshold]


def pair_with_table(modes: list[Mode], table_hz) -> list[tuple[float, Mode, float]]:
    """Pair each tabulated frequency with the nearest mode: (paper, mode, rel. error)."""
    pairs = []
    for f_paper in table_hz:
        best = min(modes, key=lambda m: abs(m.frequency_hz - f_paper))
        pairs.append((float(f_paper), best, (best.frequency_hz - f_paper) / f_paper))
    return pairs
