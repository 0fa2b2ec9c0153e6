"""`strip-model`: natural modes, DC gain, stability limit and reduction from the command line.

Tables for people by default, ``--json`` for machines (one object per tension).  Every
geometry, material, mesh and actuator option is named after the StripParameters field.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time

import numpy as np

from .params import (KGF_TO_N, PRESTRESS_MODELS, TENSION_RANGE_N, StripParameters, model_warnings,
                     n_to_kgf, validate_tension)


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, no usage dump
        raise _UsageError(message)


class _UsageError(Exception):
    pass


def _add_model_options(parser: argparse.ArgumentParser) -> None:
    d = StripParameters()
    g = parser.add_argument_group('strip model (StripParameters fields, SI units)')
    for name in ('width_m', 'length_m', 'thickness_m', 'youngs_modulus_pa', 'poisson_ratio',
                 'density_kg_m3'):
        g.add_argument('--' + name.replace('_', '-'), dest=name, type=float,
                       default=getattr(d, name), metavar='X',
                       help=f'(default {getattr(d, name):g})')
    for name in ('mesh_nx', 'mesh_ny'):
        g.add_argument('--' + name.replace('_', '-'), dest=name, type=int,
                       default=getattr(d, name), metavar='N',
                       help=f'elements (default {getattr(d, name)})')
    g.add_argument('--actuator-offsets-m', dest='actuator_offsets_m', type=float, nargs='+',
                   default=list(d.actuator_offsets_m), metavar='X',
                   help='actuator positions from the strip centreline [m] '
                        '(default -0.5 -0.25 0 0.25 0.5)')
    g.add_argument('--actuator-y-m', dest='actuator_y_m', type=float, default=None,
                   metavar='Y', help='height of the actuator row [m] (default mid-height)')
    g.add_argument('--prestress', choices=PRESTRESS_MODELS, default=d.prestress,
                   help='in-plane prestress model (default %(default)s)')


def _add_tension_options(parser: argparse.ArgumentParser, default_kgf=(600.0,)) -> None:
    g = parser.add_mutually_exclusive_group()
    g.add_argument('--tension-kgf', type=float, nargs='+', metavar='T',
                   help=f'line tension(s) in kgf (1 kgf = {KGF_TO_N} N); '
                        f'default {" ".join(f"{t:g}" for t in default_kgf)}')
    g.add_argument('--tension-n', type=float, nargs='+', metavar='T',
                   help='line tension(s) in N')
    parser.set_defaults(default_tension_kgf=list(default_kgf))


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog='strip-model', description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest='command', required=True, parser_class=_Parser)

    def command(name, help_text, tensions=(600.0,)):
        p = sub.add_parser(name, help=help_text, description=help_text)
        _add_tension_options(p, tensions)
        _add_model_options(p)
        p.add_argument('--json', action='store_true', help='print JSON, one object per tension')
        return p

    p = command('modes', 'natural frequencies and (nx, my) mode labels (Table 2)')
    p.add_argument('--n-modes', type=int, default=20, help='modes to compute (default 20)')
    p.add_argument('--all', action='store_true',
                   help='list every mode, not only those the actuator row sees')
    command('dc-gain', 'DC gain matrix g = C K^-1 B in m/N (eq. 48)')
    p = command('kcrit', 'equal-gain PPF stability limit K_crit = 1/lambda_max(g) (eq. 50)')
    p.add_argument('--negative-stiffness-n-per-m', type=float, default=0.0, metavar='K',
                   help='actuator negative stiffness per pair [N/m] (biased magnets)')
    p = command('reduce', 'Krylov reduction (q per input) and its accuracy (section 2.4)')
    p.add_argument('--q', type=int, default=16, help='Krylov vectors per input (default 16)')
    p.add_argument('--beta', type=float, default=1e-3, help='Rayleigh beta [s] (default 1e-3)')
    p.add_argument('--f-max-hz', type=float, default=50.0, help='band checked (default 50)')
    p.add_argument('--n-freq', type=int, default=101,
                   help='frequencies checked in the band (default 101)')
    p.add_argument('--basis-tensions-kgf', type=float, nargs='+', metavar='T',
                   help='build one basis over these tensions (as the simulator does) and '
                        'report its distance from a fresh reduction at each --tension')
    p.add_argument('--dt', type=float, default=1e-3, help='step for --export [s]')
    p.add_argument('--export', metavar='FILE.npz',
                   help='write A, B, C (continuous) and Ad, Bd (exact ZOH at --dt)')
    p = command('summary', 'our numbers beside the paper (Table 2, eq. 62, Table 3)',
                (600.0, 800.0, 1300.0))
    p.add_argument('--markdown', action='store_true',
                   help="the README's tables (600, 800, 1300 kgf; Table 3 also on the "
                        '40x60 and 60x90 meshes)')
    p = command('tune', 'broadband PPF tuning: filter and gain minimising the vibration '
                '(0-50 Hz, flat force PSD at the actuators) under K <= margin K_crit')
    p.add_argument('--margin', type=float, default=0.8,
                   help="K_PPF bound as a fraction of K_crit (default 0.8, the line's)")
    p.add_argument('--k-int', type=float, default=0.0, metavar='K',
                   help='flatness integral gain run beside the PPF [N/(m s)] (default 0: '
                        "PPF alone, as the paper's figures; the line runs 5000)")
    p.add_argument('--negative-stiffness-n-per-m', type=float, default=0.0, metavar='K',
                   help='actuator negative stiffness per pair [N/m] (biased magnets)')
    p.add_argument('--tuning', choices=('broadband', 'paper'), default='broadband',
                   help="broadband optimum, or the paper's 5 Hz / 0.7 at margin K_crit")
    p.add_argument('--dt', type=float, default=1e-3, help='controller scan time [s]')
    p.add_argument('--f-max-hz', type=float, default=50.0, help='band 0..F (default 50)')
    p.add_argument('--compare-unequal', action='store_true',
                   help='also optimise unequal edge/inner/centre gains and report the gain')
    return parser


def _params(args) -> StripParameters:
    fields = {f.name for f in dataclasses.fields(StripParameters)}
    values = {k: v for k, v in vars(args).items() if k in fields}
    values['actuator_offsets_m'] = tuple(values['actuator_offsets_m'])
    return StripParameters(**values)


def _tensions_n(args) -> list[float]:
    if args.tension_n is not None:
        return [validate_tension(t) for t in args.tension_n]
    out = []
    for t in args.tension_kgf or args.default_tension_kgf:
        try:
            out.append(validate_tension(t * KGF_TO_N))
        except ValueError:
            lo, hi = (n_to_kgf(v) for v in TENSION_RANGE_N)
            raise ValueError(f'tension {t!r} kgf is outside the model range '
                             f'({lo:.2g} to {hi:.0f} kgf)') from None
    return out


def _head(tension_n: float) -> dict:
    return {'tension_kgf': n_to_kgf(tension_n), 'tension_n': tension_n}


def _modes(model, args, tension_n):
    from .modal import modal_analysis, visible_modes
    if not 1 <= args.n_modes <= 200:
        raise ValueError(f'--n-modes must be 1..200, got {args.n_modes}')
    modes = modal_analysis(model, tension_n, args.n_modes)
    shown = modes if args.all else visible_modes(modes)
    return {**_head(tension_n), 'modes': [
        {'frequency_hz': m.frequency_hz, 'nx': m.nx, 'my': m.my,
         'visibility': m.visibility} for m in shown]}


def _dc_gain(model, args, tension_n):
    from .stability import dc_gain
    return {**_head(tension_n), 'g': dc_gain(model, tension_n).tolist(), 'units': 'm/N'}


def _kcrit(model, args, tension_n):
    from .stability import NoStableGain, dc_gain, k_crit_equal, k_crit_with_negative_stiffness
    k_neg = float(args.negative_stiffness_n_per_m)
    if not np.isfinite(k_neg) or k_neg < 0:
        raise ValueError(f'--negative-stiffness-n-per-m must be >= 0, got {k_neg}')
    ideal = k_crit_equal(dc_gain(model, tension_n))
    out = {**_head(tension_n), 'negative_stiffness_n_per_m': k_neg, 'k_crit_ideal': ideal,
           'units': 'N/m'}
    try:
        return {**out, 'k_crit': k_crit_with_negative_stiffness(ideal, k_neg)}
    except NoStableGain as exc:  # statically unstable: reported, exit status 1
        return {**out, 'k_crit': None, 'no_stable_gain': str(exc)}


def _reduce(model, args, tension_n):
    from .krylov import full_frequency_response, full_moments, reduce
    from .plant import zoh_discretize
    if not 1 <= args.q <= 200:
        raise ValueError(f'--q must be 1..200, got {args.q}')
    if not np.isfinite(args.beta) or args.beta < 0:
        raise ValueError(f'--beta must be >= 0, got {args.beta}')
    if not np.isfinite(args.f_max_hz) or args.f_max_hz <= 0:
        raise ValueError(f'--f-max-hz must be > 0, got {args.f_max_hz}')
    if args.basis_tensions_kgf:
        basis_t = [validate_tension(t * KGF_TO_N) for t in args.basis_tensions_kgf]
        cache = getattr(args, '_shared', None)
        if cache is None:
            cache = args._shared = reduce(model, basis_t, q=args.q, rayleigh_beta=args.beta)
        reduced = cache
    else:
        reduced = reduce(model, tension_n, q=args.q, rayleigh_beta=args.beta)
    n_mom = min(reduced.block_sizes)
    mr, mf = reduced.moments(tension_n, n_mom), full_moments(model, tension_n, n_mom)
    moment_err = [float(np.abs(mr[k] - mf[k]).max() / np.abs(mf[k]).max())
                  for k in range(n_mom)]
    if not 2 <= args.n_freq <= 5000:
        raise ValueError(f'--n-freq must be 2..5000, got {args.n_freq}')
    freqs = np.linspace(0.0, args.f_max_hz, args.n_freq + 1)[1:]
    h_full = full_frequency_response(model, freqs, tension_n, rayleigh_beta=args.beta)
    h_red = reduced.frequency_response(freqs, tension_n)
    rel = np.abs(h_full - h_red).max(axis=0) / np.abs(h_full).max(axis=0)
    out = {**_head(tension_n), 'q_per_input': list(reduced.block_sizes),
           'order': reduced.order, 'max_moment_rel_error': max(moment_err),
           'dc_gain_rel_error': moment_err[0],
           'compliance_max_rel_error': float(rel.max()),
           'compliance_band_hz': [0.0, args.f_max_hz]}
    if args.basis_tensions_kgf:
        fresh = reduce(model, tension_n, q=args.q, rayleigh_beta=args.beta)
        g_fresh = fresh.frequency_response(freqs, tension_n)
        out['basis_tensions_kgf'] = list(args.basis_tensions_kgf)
        out['vs_fresh_reduction_max_rel_error'] = float(
            (np.abs(h_red - g_fresh).max(axis=0) / np.abs(g_fresh).max(axis=0)).max())
    if args.export:
        a, b, c = reduced.state_space(tension_n)
        ad, bd = zoh_discretize(a, b, args.dt)
        path = args.export if len(_tensions_n(args)) == 1 else \
            args.export.replace('.npz', '') + f'_{tension_n:.0f}N.npz'
        np.savez(path, A=a, B=b, C=c, Ad=ad, Bd=bd, dt=args.dt, tension_n=tension_n)
        out['export'] = path
    return out


def _tune(model, args, tension_n):
    from .stability import dc_gain, k_crit_equal
    from .tuning import BandSettings, BroadbandTuner, flatness, unequal_gain_improvement
    k_neg = float(args.negative_stiffness_n_per_m)
    if not np.isfinite(k_neg) or k_neg < 0:
        raise ValueError(f'--negative-stiffness-n-per-m must be >= 0, got {k_neg}')
    if not np.isfinite(args.margin) or not 0 < args.margin < 1:
        raise ValueError(f'--margin must be in (0, 1), got {args.margin}')
    tuner = getattr(args, '_tuner', None)
    if tuner is None:
        band = BandSettings(f_max_hz=args.f_max_hz, dt_s=args.dt, k_int=args.k_int)
        tensions = _tensions_n(args)
        span = (min(min(tensions), 400 * KGF_TO_N), max(max(tensions), 2000 * KGF_TO_N))
        tuner = args._tuner = BroadbandTuner(model.params, band, span, k_neg)
    g = dc_gain(model, tension_n, extra_stiffness_n_per_m=-k_neg)
    k_crit = k_crit_equal(g)
    result = tuner.tune(tension_n, k_crit, args.margin, method=args.tuning)
    strip = tuner.sampled(tension_n)
    out = {**_head(tension_n), 'filter_frequency_hz': result.filter_frequency_hz,
           'filter_damping': result.filter_damping, 'k_ppf': result.k_ppf,
           'predicted_broadband_db': result.predicted_broadband_db,
           'tuning': result.method, 'k_crit': k_crit, 'k_ratio': result.k_ratio,
           'margin': args.margin, 'k_int': args.k_int, 'negative_stiffness_n_per_m': k_neg,
           'paper_broadband_db': tuner.tune(tension_n, k_crit, args.margin, 'paper',
                                            check_sampled=False).predicted_broadband_db,
           'sampled_spectral_radius': result.sampled_spectral_radius,
           'stable': result.stable, 'first_mode_hz': strip.first_mode_hz,
           'flatness_db': flatness(strip, result), 'evaluations': result.evaluations,
           'compute_s': result.compute_s, 'band_hz': [0.0, args.f_max_hz], 'dt_s': args.dt}
    if args.compare_unequal:
        out['unequal_gains'] = unequal_gain_improvement(strip, g, result)
    return out


def _print_table(command: str, results: list[dict]) -> None:
    for r in results:
        print(f"T = {r['tension_kgf']:.1f} kgf ({r['tension_n']:.1f} N)")
        if command == 'modes':
            print('   #   f [Hz]   (nx,my)  seen')
            for i, m in enumerate(r['modes'], 1):
                print(f"  {i:2d} {m['frequency_hz']:9.4f}  ({m['nx']},{m['my']})  "
                      f"{m['visibility']:.2f}")
        elif command == 'dc-gain':
            print('  g [1e-3 m/N]:')
            for row in np.asarray(r['g']) * 1e3:
                print('   ' + ' '.join(f'{v:8.4f}' for v in row))
        elif command == 'kcrit':
            extra = (f" (with magnet negative stiffness {r['negative_stiffness_n_per_m']:g} N/m)"
                     if r['negative_stiffness_n_per_m'] else '')
            if r['k_crit'] is None:
                print(f"  {r['no_stable_gain']}")
            else:
                print(f"  K_crit = {r['k_crit']:.1f} N/m{extra}")
        elif command == 'reduce':
            print(f"  q per input {r['q_per_input']}, order {r['order']}")
            if 'basis_tensions_kgf' in r:
                print(f"  shared basis over {r['basis_tensions_kgf']} kgf: "
                      f"{r['vs_fresh_reduction_max_rel_error']:.2e} of peak from a fresh "
                      'reduction at this tension')
            print(f"  max moment error {r['max_moment_rel_error']:.2e}, DC error "
                  f"{r['dc_gain_rel_error']:.2e}, compliance error over "
                  f"{r['compliance_band_hz'][1]:g} Hz {r['compliance_max_rel_error']:.2e} "
                  f'of peak')
            if 'export' in r:
                print(f"  exported {r['export']}")
        elif command == 'tune':
            print(f"  {r['tuning']}: filter {r['filter_frequency_hz']:.3f} Hz, damping "
                  f"{r['filter_damping']:.3f}, K_PPF {r['k_ppf']:.1f} N/m "
                  f"({r['k_ratio']:.3f} K_crit, K_crit {r['k_crit']:.1f} N/m)")
            print(f"  broadband 0-{r['band_hz'][1]:g} Hz: {r['predicted_broadband_db']:+.2f} dB "
                  f"against control off (paper's tuning {r['paper_broadband_db']:+.2f} dB); "
                  f"sampled loop spectral radius {r['sampled_spectral_radius']:.6f}")
            worst = max(r['flatness_db'].values())
            print(f'  flatness: at most {worst:+.2f} dB for f x0.9/x1.1, damping -+0.1, '
                  'K x0.9/x1.1')
            if 'unequal_gains' in r:
                u = r['unequal_gains']
                print(f"  unequal gains: {u['improvement_db']:+.3f} dB "
                      f"(K = {', '.join(f'{k:.0f}' for k in u['unequal_k_ppf'])} N/m)")


def main(argv=None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        tensions = _tensions_n(args)
        params = _params(args)
        for text in model_warnings(params):
            print(f'strip-model: warning: {text}', file=sys.stderr)
        if args.command == 'summary':
            from .summary import paper_comparison, print_comparison
            started = time.perf_counter()
            result = paper_comparison(params, tensions)
            result['elapsed_s'] = time.perf_counter() - started
            if args.markdown:
                from .summary import k_crit_on_meshes, readme_markdown
                print(readme_markdown(result, k_crit_on_meshes(params, tensions)))
            elif args.json:
                print(json.dumps(result, indent=1))
            else:
                print_comparison(result)
            return 0
        from .fem import build_fe_model
        model = build_fe_model(params)
        handler = {'modes': _modes, 'dc-gain': _dc_gain, 'kcrit': _kcrit,
                   'reduce': _reduce, 'tune': _tune}[args.command]
        results = [handler(model, args, t) for t in tensions]
    except (_UsageError, ValueError) as exc:
        print(f'strip-model: error: {exc}', file=sys.stderr)
        return 2
    try:
        if args.json:
            print(json.dumps(results, indent=1))
        else:
            _print_table(args.command, results)
    except BrokenPipeError:  # output piped into head & co.
        sys.stderr.close()
    unstable = [r for r in results if r.get('no_stable_gain')]
    for r in unstable:
        print(f"strip-model: at {r['tension_kgf']:.0f} kgf: {r['no_stable_gain']}",
              file=sys.stderr)
    return 1 if unstable else 0


if __name__ == '__main__':
    sys.exit(main())
