"""Part 1: natural frequencies against tension (Table 2) and mode shapes (Fig. 5).

Undamped modes of the FE model, labelled (nx, my) as :mod:`strip_model.modal` does.
``modal.modal_analysis`` rebuilds a probe operator per mode (about 0.35 s each); here the
grid operators are built once per geometry and applied to all shapes, which gives the same
labels and visibilities about 15x faster.  Table 2 lists the modes the actuator row sees
(DESIGN.md section 3), so each row is paired with the nearest *visible* mode.
"""

from __future__ import annotations

import functools

import numpy as np

from ..modal import LABEL_GRID, Mode, pair_with_table, solve_modes, visible_modes
from ..params import StripParameters
from ..summary import TABLE2_MISPRINT
from . import context

FIG5_GRID = (25, 41)  # across x along, for drawing the shapes
VISIBILITY_GRID = (25, 41)  # as modal.modal_analysis


@functools.lru_cache(maxsize=4)
def _grid_operators(params: StripParameters):
    fe = context.model(params)
    nx_pts, ny_pts = LABEL_GRID
    xs = np.linspace(0.0, params.width_m, nx_pts)
    ys = np.linspace(0.0, params.length_m, ny_pts)[1:-1]
    gx, gy = np.meshgrid(xs, ys)
    label_op = fe.point_operator(np.array([gx.ravel(), gy.ravel()]))
    vx = np.linspace(0.0, params.width_m, VISIBILITY_GRID[0])
    vy = np.linspace(0.0, params.length_m, VISIBILITY_GRID[1])
    hx, hy = np.meshgrid(vx, vy)
    vis_op = fe.point_operator(np.array([hx.ravel(), hy.ravel()]))
    return label_op, gx.shape, vis_op, (vx, vy)


def _sign_changes(line: np.ndarray, floor: float) -> int:
    signs = np.sign(line[np.abs(line) > floor])
    return int(np.count_nonzero(np.diff(signs)))


def fast_modal_analysis(params: StripParameters, tension_n: float, n_modes: int = 20):
    """Same result as ``modal.modal_analysis`` (list of Mode) plus the shapes on the
    drawing grid: (modes, shapes_grid (n_modes, ny, nx) [m, mass-normalized], (xs, ys))."""
    fe = context.model(params)
    freqs, shapes = solve_modes(fe, tension_n, n_modes)
    label_op, shape2d, vis_op, axes = _grid_operators(params)
    w_all = (label_op @ shapes).T.reshape((n_modes,) + shape2d)
    grid_w = (vis_op @ shapes)
    peak = np.abs(grid_w).max(axis=0)
    at_sensors = fe.outputs @ shapes
    modes = []
    for i, f in enumerate(freqs):
        w = w_all[i]
        floor = 0.05 * np.abs(w).max()
        row = w[np.argmax(np.sum(w * w, axis=1)), :]
        col = w[:, np.argmax(np.sum(w * w, axis=0))]
        seen = float(np.abs(at_sensors[:, i]).max() / peak[i])
        modes.append(Mode(float(f), _sign_changes(row, floor), _sign_changes(col, floor),
                          seen, tuple(float(v) for v in at_sensors[:, i])))
    grid = grid_w.T.reshape(n_modes, VISIBILITY_GRID[1], VISIBILITY_GRID[0])
    return modes, grid, axes


def run(params: StripParameters = StripParameters(), tensions_kgf=context.PAPER_TENSIONS_KGF,
        n_modes: int = 20, n_shapes: int = 6, shapes_kgf: float = 600.0,
        progress: bool = False) -> dict:
    """Table 2 beside our modes at each tension [kgf], and the first n_shapes shapes at
    shapes_kgf (Fig. 5; the first tension when shapes_kgf is not among them)."""
    tensions_kgf = [float(v) for v in tensions_kgf]
    if not tensions_kgf:
        raise ValueError('give at least one tension')
    if not 1 <= n_modes <= 100:
        raise ValueError(f'n_modes must be from 1 to 100, got {n_modes}')
    if shapes_kgf not in tensions_kgf:
        shapes_kgf = tensions_kgf[0]
    if not 1 <= n_shapes <= n_modes:
        raise ValueError(f'n_shapes must be from 1 to n_modes={n_modes}, got {n_shapes}')
    table = context.paper()['table2_natural_frequencies_hz']
    labels = table['labels_as_printed_nx_my']
    fe = context.model(params)
    table1 = context.paper()['table1_fe_model']
    out = {'tensions': [], 'shapes': None,
           'mesh': {'elements': int(fe.basis.mesh.nelements),
                    'nodes': int(fe.basis.mesh.nvertices), 'dofs_total': int(fe.basis.N),
                    'dofs_free': int(fe.n_dof), 'paper_elements': table1['elements'],
                    'paper_nodes': table1['nodes'], 'paper_total_dof': table1['total_dof']}}
    for kgf in context.progress(tensions_kgf, progress, 'modes'):
        t = context.tension_n(kgf)
        modes, grid, (xs, ys) = fast_modal_analysis(params, t, n_modes)
        key = f'{kgf:.0f}_kgf'
        block = {'tension_kgf': float(kgf), 'tension_n': t,
                 'modes': [m.as_dict() for m in modes], 'table2': None}
        if key in table and float(kgf).is_integer():
            rows = []
            pairs = pair_with_table(visible_modes(modes), table[key])
            for i, (f_paper, mode, err) in enumerate(pairs, 1):
                rows.append({'row': i, 'paper_hz': f_paper, 'paper_label': labels[i - 1],
                             'ours_hz': mode.frequency_hz, 'ours_label': [mode.nx, mode.my],
                             'visibility': mode.visibility, 'rel_error': err,
                             'misprint': (key, i) == TABLE2_MISPRINT})
            block['table2'] = rows
            good = [abs(r['rel_error']) for r in rows if not r['misprint']]
            block['max_abs_rel_error'] = max(good)
        out['tensions'].append(block)
        if kgf == shapes_kgf:
            out['shapes'] = {'tension_kgf': float(kgf), 'x_m': xs.tolist(), 'y_m': ys.tolist(),
                             'w': grid[:n_shapes].tolist(),
                             'modes': [m.as_dict() for m in modes[:n_shapes]],
                             'actuator_x_m': list(params.actuator_x_m),
                             'sensor_y_m': params.sensor_y_m}
    return out


def summary(result: dict) -> dict:
    """The numbers without the shape grids (for --json)."""
    return {'mesh': result['mesh'],
            'tensions': [{k: v for k, v in b.items() if k != 'modes'} |
                         {'frequencies_hz': [m['frequency_hz'] for m in b['modes']]}
                         for b in result['tensions']]}
