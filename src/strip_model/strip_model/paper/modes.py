"""Part 1: natural frequencies against tension (Table 2) and mode shapes (Fig. 5).

Undamped modes of the FE model, labelled (nx, my) by :mod:`strip_model.modal`.  Table 2
lists only modes the actuator row can see (its labels put five modes' nodal line at
mid-height, where the sensors are), so each row is paired with the nearest *visible* mode.
"""

from __future__ import annotations

from ..modal import modes_and_shapes, pair_with_table, shapes_on_grid, visible_modes
from ..params import StripParameters
from ..summary import TABLE2_MISPRINT
from . import context

FIG5_GRID = (25, 41)  # across x along, for drawing the shapes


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
        modes, shapes = modes_and_shapes(fe, t, n_modes)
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
            grid, (xs, ys) = shapes_on_grid(fe, shapes[:, :n_shapes], *FIG5_GRID)
            out['shapes'] = {'tension_kgf': float(kgf), 'x_m': xs.tolist(), 'y_m': ys.tolist(),
                             'w': grid.tolist(),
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
