"""`strip-bag analyze BAG`: the analysis of a session (strip_bag.analysis) into a folder of
plots, CSV and report.md, and a summary table on stdout (no rclpy)."""

import sys
from pathlib import Path

from strip_model.scenario import ScenarioError

from strip_bag.analysis.phases import align_scenario, detect_phases, scenario_events
from strip_bag.analysis.plots import write_plots
from strip_bag.analysis.report import summary_table, write_csv, write_report
from strip_bag.analysis.signals import build_analysis, flatness_error, welch_psd  # noqa: F401
from strip_bag.bagreader import BagError, open_bag
from strip_bag.series import load_recording


def analyze(path, out=None, window_s=0.5, progress=True) -> str:
    """Runs the analysis, writes plots, CSV and report.md into `out`; returns the summary."""
    bag = open_bag(path)
    if window_s <= 0:
        raise BagError('--window must be > 0')
    out = Path(out) if out else (bag.path / 'analysis' if bag.path.is_dir()
                                 else bag.path.with_suffix('').with_name(
                                     bag.path.stem + '-analysis'))
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise BagError(f'cannot write {out}: {exc.strerror or exc}') from None
    bar = _progress(bag, progress)
    try:
        rec = load_recording(bag, bar)
    finally:
        if bar is not None:
            bar.close()
    a = build_analysis(rec, window_s)
    scenario_text = rec.attachments.get('scenario.yaml', b'').decode(errors='replace')
    if scenario_text:
        try:
            a.scenario_events = align_scenario(scenario_events(scenario_text), a)
        except ScenarioError as exc:
            a.scenario_note = f'the recorded scenario is not used: {exc}'
    a.phases = detect_phases(a, window_s)
    write_csv(a, out)
    plots = write_plots(a, out)
    summary = summary_table(a)
    write_report(a, bag, rec, out, plots, summary, window_s)
    text = summary + f'\nwrote {out}/report.md, timeseries.csv, phases.csv, events.csv, ' \
        f'{len(plots)} plots'
    if a.scenario_note:
        text = a.scenario_note + '\n' + text
    if a.damage:
        text = a.damage + '\n' + text
    return text


def _progress(bag, enabled):
    if not enabled:
        return None
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    from strip_bag.bagreader import read_summary
    total = 0
    for f in bag.files:
        s = read_summary(f)
        total = total + s.statistics.message_count if s is not None and total is not None \
            else None
    return tqdm(total=total, unit='msg', desc='reading', file=sys.stderr, leave=False,
                mininterval=0.5)
