"""strip-analyze: regenerate the paper's analyses from our model, beside the paper.

    strip-analyze report [--out DIR]          whole report: Markdown, PNG figures, CSV
    strip-analyze modes|compliance|dc-gain|root-locus|threshold|vibration|discrete
                  [--json] [--out DIR] [part options]

Each part prints a short text summary (or JSON with --json); --out also writes its
figures and CSV.  Errors in the arguments give one line and exit status 2.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

PROG = 'strip-analyze'


class UsageError(Exception):
    """Bad command-line input: reported on one line, exit status 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise UsageError(message)


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'not a number: {text!r}') from None
    if not value > 0 or value == float('inf'):
        raise argparse.ArgumentTypeError(f'must be a positive finite number, got {text!r}')
    return value


def _nonneg_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'not a number: {text!r}') from None
    if not value >= 0 or value == float('inf'):
        raise argparse.ArgumentTypeError(f'must be a finite number >= 0, got {text!r}')
    return value


def _count(low: int, high: int):
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f'not an integer: {text!r}') from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f'must be from {low} to {high}, got {value}')
        return value
    return parse


def _common(p: argparse.ArgumentParser, out_help: str) -> None:
    p.add_argument('--json', action='store_true', help='print the numbers as JSON')
    p.add_argument('--out', type=Path, help=out_help)
    p.add_argument('--no-progress', action='store_true', help='no progress bars on stderr')


def _tension(p, default=600.0):
    p.add_argument('--tension-kgf', type=_positive_float, default=default,
                   help=f'line tension [kgf] (default {default:g})')


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog=PROG, description=__doc__.split('\n')[0])
    sub = parser.add_subparsers(dest='command', metavar='COMMAND', parser_class=_Parser)
    sub.required = True
    p = sub.add_parser('report', help='run every part and write the Markdown report')
    p.add_argument('--out', type=Path, default=Path('paper-report'),
                   help='output folder (default ./paper-report)')
    p.add_argument('--json', action='store_true', help='print the summary as JSON')
    p.add_argument('--full-json', action='store_true',
                   help='also write results-full.json with every curve (a few MB)')
    p.add_argument('--no-progress', action='store_true', help='no progress bars on stderr')
    out_help = "also write this part's figures and CSV into DIR"

    p = sub.add_parser('modes', help='Table 2 and Fig. 5: natural frequencies, mode shapes')
    _common(p, out_help)
    p.add_argument('--tension-kgf', type=_positive_float, nargs='+',
                   default=[600.0, 800.0, 1300.0], help='tensions [kgf] (default 600 800 1300)')
    p.add_argument('--n-modes', type=_count(6, 100), default=20,
                   help='modes computed per tension (default 20)')

    p = sub.add_parser('compliance', help='Figs. 6, 8: full vs reduced compliance')
    _common(p, out_help)
    _tension(p)
    p.add_argument('--input', type=_count(1, 5), default=1, help='actuator input (1-5)')
    p.add_argument('--f-max', type=_positive_float, default=50.0, help='upper frequency [Hz]')
    p.add_argument('--n-freq', type=_count(10, 20001), default=1001, help='frequency points')

    p = sub.add_parser('dc-gain', help='eq. 62, Fig. 12, Table 3: g, det(I - K g), K_crit(T)')
    _common(p, out_help)
    _tension(p)
    p.add_argument('--curve-kgf', type=_positive_float, nargs=2, default=[400.0, 2000.0],
                   metavar=('LOW', 'HIGH'), help='K_crit curve tension range [kgf]')
    p.add_argument('--curve-points', type=_count(2, 400), default=17,
                   help='curve points (default 17)')

    p = sub.add_parser('root-locus', help='Fig. 13: root locus with PPF + integral control')
    _common(p, out_help)
    _tension(p)
    p.add_argument('--filter-hz', type=_positive_float, default=10.0, help='w_f / 2 pi [Hz]')
    p.add_argument('--kint', type=_nonneg_float, default=10.0, help='K_int (default 10)')
    p.add_argument('--kint-units', choices=('si', 'mm'), default='si',
                   help='K_int in N/(m s) (si, default) or N/(mm s) (mm)')
    p.add_argument('--k-max', type=_positive_float, default=2550.0, help='largest K_PPF [N/m]')
    p.add_argument('--points', type=_count(2, 2000), default=80, help='gains on the locus')

    p = sub.add_parser('threshold', help='Fig. 11: threshold K_PPF against K_int')
    _common(p, out_help)
    _tension(p)
    p.add_argument('--filter-hz', type=_positive_float, default=10.0, help='w_f / 2 pi [Hz]')
    p.add_argument('--kint-max', type=_positive_float, default=77.0,
                   help='largest K_int [N/(m s)] (default 77, as the paper)')
    p.add_argument('--points', type=_count(2, 200), default=8, help='K_int values')

    p = sub.add_parser('vibration', help='Fig. 14: vibration against K_PPF / K_crit')
    _common(p, out_help)
    _tension(p)
    p.add_argument('--filters-hz', type=_positive_float, nargs='+', default=[1.0, 5.0, 10.0,
                                                                             20.0],
                   help='PPF filter frequencies [Hz] (default 1 5 10 20)')
    p.add_argument('--disturbance-hz', type=_positive_float, default=5.0,
                   help='f_d of eq. (63) [Hz]')
    p.add_argument('--kint', type=_nonneg_float, default=0.0, help='K_int [N/(m s)]')
    p.add_argument('--points', type=_count(2, 2000), default=60, help='gain ratios')
    p.add_argument('--entry', choices=('all', 'actuator_1', 'uniform'), default='all',
                   help='disturbance entry of the time-simulation checks')
    p.add_argument('--dt', type=_positive_float, default=1e-3, help='simulation step [s]')
    p.add_argument('--no-sim', action='store_true', help='skip the time-simulation checks')

    p = sub.add_parser('discrete', help='eqs. 64-66: discrete vs continuous controllers')
    _common(p, out_help)
    _tension(p)
    p.add_argument('--dt', type=_positive_float, default=1e-3, help='scan time T [s]')
    p.add_argument('--filters-hz', type=_positive_float, nargs='+', default=[5.0, 20.0],
                   help='PPF filter frequencies [Hz] (default 5 20)')
    p.add_argument('--kint', type=_positive_float, default=10.0, help='K_int [N/(m s)]')

    p = sub.add_parser('beyond', help='beyond the paper: broadband tuning, roll-tone '
                       'rejection, the narrow coil')
    _common(p, out_help)
    p.add_argument('--tension-kgf', type=_positive_float, nargs='+',
                   default=[600.0, 800.0, 1300.0], help='tensions [kgf] (default 600 800 1300)')
    p.add_argument('--kint', type=_nonneg_float, default=5000.0,
                   help="flatness K_int beside the PPF [N/(m s)] (default 5000, the line's)")
    p.add_argument('--tone-seconds', type=_positive_float, default=6.0,
                   help='length of each roll-tone simulation [s] (default 6)')
    return parser


def _options(args) -> dict:
    """Keyword arguments of the part's run() from the parsed arguments."""
    import numpy as np
    c = args.command
    if c == 'modes':
        return {'tensions_kgf': tuple(args.tension_kgf), 'n_modes': args.n_modes}
    if c == 'compliance':
        return {'tension_kgf': args.tension_kgf, 'input_index': args.input - 1,
                'f_max_hz': args.f_max, 'n_freq': args.n_freq}
    if c == 'dc-gain':
        return {'tension_kgf': args.tension_kgf, 'curve_kgf': tuple(args.curve_kgf),
                'n_curve': args.curve_points}
    if c == 'root-locus':
        return {'tension_kgf': args.tension_kgf, 'filter_hz': args.filter_hz,
                'k_int': args.kint, 'kint_units': args.kint_units, 'k_max': args.k_max,
                'n_k': args.points}
    if c == 'threshold':
        return {'tension_kgf': args.tension_kgf, 'filter_hz': args.filter_hz,
                'kint_values': tuple(np.linspace(0.0, args.kint_max, args.points))}
    if c == 'vibration':
        opts = {'tension_kgf': args.tension_kgf, 'filters_hz': tuple(args.filters_hz),
                'f_d_hz': args.disturbance_hz, 'k_int': args.kint, 'n_ratio': args.points,
                'check_entry': args.entry, 'dt': args.dt}
        if args.no_sim:
            opts['checks'] = ()
        return opts
    if c == 'discrete':
        return {'tension_kgf': args.tension_kgf, 'dt': args.dt,
                'filters_hz': tuple(args.filters_hz), 'k_int': args.kint}
    if c == 'beyond':
        if args.tone_seconds < 3.0:
            raise ValueError(f'--tone-seconds must be at least 3, got {args.tone_seconds}')
        return {'tensions_kgf': tuple(args.tension_kgf), 'k_int': args.kint,
                'tone_seconds': args.tone_seconds}
    return {}


REPORT_OPTIONS = {'modes': {'tensions_kgf': (400.0, 600.0, 800.0, 1300.0, 2000.0)}}


def _print_text(name: str, s: dict) -> None:
    """A few lines of the key numbers of one part."""
    if name == 'modes':
        for b in s['tensions']:
            print(f"{b['tension_kgf']:.0f} kgf: " +
                  ', '.join(f'{f:.3f}' for f in b['frequencies_hz'][:10]) + ' Hz')
            for r in b['table2'] or []:
                mark = '  misprint' if r['misprint'] else ''
                print(f"  row {r['row']:2d}: paper {r['paper_hz']:8.4f}  ours "
                      f"{r['ours_hz']:8.4f} ({r['ours_label'][0]},{r['ours_label'][1]})  "
                      f"{100 * r['rel_error']:+.3f} %{mark}")
    elif name == 'compliance':
        print(f"largest deviation reduced vs full: {s['max_deviation_db']:.3f} dB at "
              f"{s['max_deviation_at_hz']:.2f} Hz (output {s['max_deviation_output']}); "
              f"within 20 dB of the peaks: {s['max_deviation_near_peaks_db']:.2e} dB")
    elif name == 'dc-gain':
        print(f"K_crit at {s['tension_kgf']:g} kgf: {s['k_crit_n_per_m']:.1f} N/m")
        if 'eq62' in s:
            print(f"eq. 62: largest entry error {100 * s['eq62']['max_abs_rel_error']:.2f} %")
        for r in s['table3']:
            print(f"Table 3 {r['tension_kgf']:.0f} kgf: ours {r['ours_n_per_m']:.1f}, paper "
                  f"{r['paper_calculated']} ({100 * r['rel_error']:+.2f} %)")
    elif name == 'root-locus':
        print(f"crossing at K_PPF = {s['k_cross_n_per_m']:.3f} N/m (paper "
              f"{s['paper_k_cross_n_per_m']}, DC K_crit {s['k_crit_dc_n_per_m']:.3f})")
        for c in s['filter_check']:
            print(f"  w_f {c['filter_hz']:g} Hz: {c['k_cross_n_per_m']:.3f} N/m")
    elif name == 'threshold':
        print(f"slope dK_PPF/dK_int = {s['slope_si']:.6f} (paper {s['paper']['slope']}, "
              f"end points {s['paper']['slope_implied_by_endpoints']:.6f})")
        print(f"integral loop alone unstable above K_int = {s['integral_only_limit_si']:.0f} "
              "N/(m s): the paper's K_int = 10 cannot be in N/(mm s)")
    elif name == 'vibration':
        for c in s['curves']:
            print(f"w_f {c['filter_hz']:g} Hz: best {c['all']['min_relative']:.3f} x open "
                  f"loop at K/K_crit = {c['all']['min_ratio']:.3f}")
        for t in s['time_checks']:
            print(f"  sim w_f {t['filter_hz']:g} Hz, K/K_crit {t['ratio']:g}: "
                  f"{100 * t['rel_difference']:+.2f} % vs frequency response")
    elif name == 'discrete':
        for b in s['ppf']:
            print(f"w_f {b['filter_hz']:g} Hz: printed eq. 65 DC gain "
                  f"{b['eq65_finding']['printed_dc_gain']:.1f}")
        for f in s.get('sampled_loop', {}).get('forms', []):
            print(f"  sampled-loop limit {f['form']}: {f['k_crit_n_per_m']:.4f} N/m")
    elif name == 'beyond':
        for r in s['tuning']:
            print(f"{r['tension_kgf']:.0f} kgf: broadband {r['filter_frequency_hz']:.2f} Hz / "
                  f"{r['filter_damping']:.2f} / {r['k_ratio']:.2f} K_crit "
                  f"{r['broadband_db']:+.2f} dB (paper {r['paper_db']:+.2f} dB)")
        for r in s['tone']:
            print(f"{r['tension_kgf']:.0f} kgf roll tone with rejection: "
                  f"{max(r['broadband_tone_db']):+.1f} dB at the worst sensor")


def main(argv=None) -> int:
    try:
        args = build_parser().parse_args(argv)
    except UsageError as exc:
        print(f'{PROG}: error: {exc}', file=sys.stderr)
        return 2
    from ..params import StripParameters
    from . import context, report
    from .report import _json_default

    context.set_blas_threads(1)
    progress = not args.no_progress and sys.stderr.isatty()
    params = StripParameters()
    try:
        if args.out is not None:  # fail on an unwritable folder before computing
            args.out.mkdir(parents=True, exist_ok=True)
        if args.command == 'report':
            start = time.monotonic()
            summaries = report.run_all(
                params, args.out, progress=progress, options=REPORT_OPTIONS,
                log=None if args.json else (lambda m: print(m, file=sys.stderr)),
                full_json=args.full_json)
            if args.json:
                print(json.dumps(summaries, indent=1, default=_json_default))
            else:
                print(f'wrote {args.out / "report.md"} in {time.monotonic() - start:.1f} s')
            return 0
        part = report.PARTS[args.command]
        result = part.run(params=params, progress=progress, **_options(args))
        if args.out is not None:
            report.write_part(part, result, args.out)
        s = part.summary(result)
        if args.json:
            print(json.dumps(s, indent=1, default=_json_default))
        else:
            _print_text(args.command, s)
        return 0
    except ValueError as exc:
        print(f'{PROG}: error: {exc}', file=sys.stderr)
        return 2
    except OSError as exc:
        print(f'{PROG}: error: cannot write output: {exc}', file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f'{PROG}: interrupted', file=sys.stderr)
        return 130


if __name__ == '__main__':
    sys.exit(main())
