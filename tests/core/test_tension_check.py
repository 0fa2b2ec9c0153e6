"""Tension cross-check: estimator, closed-loop prediction, decision (strip_model.tension_check)."""

import math

import numpy as np
import pytest
from scipy.signal import lfilter
from strip_model.control import ChannelController, ChannelSettings
from strip_model.fem import build_fe_model
from strip_model.params import kgf_to_n
from strip_model.simulation import PlantConfig, StripSimulation
from strip_model.tension_check import (
    ControlSettings,
    ResonanceEstimator,
    ResonancePredictor,
    TensionCheck,
    TensionCheckSettings,
    Verdict,
    apply_verdict,
    remove_lines,
)

T400, T600, T1300, T1500 = (kgf_to_n(v) for v in (400, 600, 1300, 1500))
K600 = 0.8 * 2498.2  # the scheduler's gain at 600 kgf
CONTROLS = ControlSettings(K600, 5.0, 0.7, 5000.0)  # the line's defaults (line.yaml)


def resonance_noise(f0_hz, zeta, seconds, seed=1, fs=1000.0):
    """White noise through a resonance (impulse invariance), 10 um RMS."""
    rng = np.random.default_rng(seed)
    w0 = 2 * np.pi * f0_hz
    r, th = math.exp(-zeta * w0 / fs), w0 * math.sqrt(1 - zeta * zeta) / fs
    x = lfilter([1.0], [1.0, -2 * r * math.cos(th), r * r], rng.standard_normal(int(seconds * fs)))
    return x / x.std() * 10e-6


@pytest.fixture(scope='module')
def predictor():
    return ResonancePredictor(build_fe_model())


@pytest.fixture(scope='module')
def line_600():
    """Closed loop on the simulated plant at 600 kgf (K_PPF 1998.5 N/m, 5 Hz filter,
    K_int 5000, 1 N eccentricity at 5 Hz, 2 um sensor noise): 10 s with the air knife
    (0.5 N RMS, 1-30 Hz) and 6 s without.  Returns {air: w (n, 5) [m]}."""
    sim = StripSimulation(PlantConfig(seed=3))
    out = {}
    for air, seconds in ((True, 10.0), (False, 6.0)):
        sim.reset()
        sim.set_tension(T600)
        sim.update_settings(air_knife_enabled=air)
        chans = [ChannelController(ChannelSettings(k_ppf=K600, k_int=5000.0))
                 for _ in range(5)]
        w = np.zeros((int(seconds * 1000), 5))
        s = sim.current_sample()
        for k in range(w.shape[0]):
            w[k] = 0.015 - s.gaps_m
            sim.set_command(range(1, 6), [c.step(x, 1e-3) for c, x in zip(chans, w[k])])
            s = sim.step()
        out[air] = w[500:]  # without the start transient
    return out


def feed(check_or_estimator, w, t0=0.0, block=100, k_ppf=K600):
    for i in range(0, w.shape[0], block):
        part = w[i:i + block]
        end = t0 + (i + part.shape[0]) * 1e-3
        if isinstance(check_or_estimator, TensionCheck):
            check_or_estimator.add_gaps(part, end, k_ppf)
        else:
            check_or_estimator.add(part, end, k_ppf)
    return t0 + w.shape[0] * 1e-3


def test_estimator_finds_a_resonance_beside_a_stronger_spectral_line():
    x = resonance_noise(8.0, 0.08, 6.0)
    t = np.arange(x.size) * 1e-3
    x = x + 30e-6 * np.sin(2 * np.pi * 5.0 * t)  # the roll eccentricity: 3 x the RMS
    est = ResonanceEstimator(window_s=5.0)
    feed(est, np.column_stack([x] * 5) + 2e-6 * np.random.default_rng(2).standard_normal(
        (x.size, 5)))
    e = est.estimate()
    assert e is not None
    assert e.frequency_hz == pytest.approx(8.0, rel=0.06)
    assert e.lines_hz and abs(e.lines_hz[0] - 5.0) < 0.05
    assert e.prominence > 20


def test_estimator_blocks_nan_and_time():
    x = np.column_stack([resonance_noise(10.0, 0.05, 6.0, seed=4)] * 5)
    one, many = ResonanceEstimator(), ResonanceEstimator()
    feed(one, x, block=x.shape[0])
    feed(many, x, block=37)  # blocks need not divide the decimation
    assert one.estimate().frequency_hz == pytest.approx(many.estimate().frequency_hz,
                                                        abs=1e-6)
    lossy = x.copy()
    lossy[::7, 2] = np.nan  # a laser losing readings: left out of the mean
    lossy[100:110, :] = np.nan  # every channel lost: held
    est = ResonanceEstimator()
    feed(est, lossy)
    assert est.estimate().frequency_hz == pytest.approx(10.0, rel=0.05)
    assert est.estimate(since_s=2.5) is None  # only 3.5 s after t = 2.5 s: not enough
    # lost samples (best-effort transport): the stamps keep the time axis right
    kept = np.sort(np.random.default_rng(5).choice(x.shape[0], int(0.9 * x.shape[0]),
                                                   replace=False))
    sparse = ResonanceEstimator()
    for i in range(0, kept.size, 100):
        idx = kept[i:i + 100]
        sparse.add(x[idx], (idx + 1) * 1e-3, K600)
    assert sparse.estimate().frequency_hz == pytest.approx(10.0, rel=0.05)
    est.add(x[:100], 1.0, K600)  # time went back: forget everything
    assert est.estimate() is None
    feed(est, x[:1000], t0=1.0)
    feed(est, x[:1000], t0=6.0)  # 4 s lost in a stall: 2 s of data in the last 5 s
    assert est.span_since(-math.inf) == pytest.approx(6.1, abs=0.02)
    assert est.estimate() is None  # fewer than half of the window's bins
    with pytest.raises(ValueError, match='band_hz'):
        ResonanceEstimator(band_hz=(10.0, 60.0))


def test_remove_lines_leaves_a_resonance_alone():
    x = resonance_noise(8.0, 0.05, 5.0, fs=100.0)
    cleaned, lines = remove_lines(x, 100.0, (4.0, 20.0))
    assert lines == []
    np.testing.assert_array_equal(cleaned, x)


def test_prediction_is_the_closed_loop_and_rises_with_tension(predictor):
    open_loop = predictor.fit_hz(T600, ControlSettings(0.0))
    assert open_loop == pytest.approx(7.32, rel=0.02)  # Table 2, row 1: 7.3222 Hz
    f600 = predictor.fit_hz(T600, CONTROLS)
    assert f600 > open_loop + 0.5  # PPF with a 5 Hz filter stiffens the first mode
    curve = predictor.curve([T400, T600, kgf_to_n(800), T1300, T1500], CONTROLS)
    assert np.all(np.diff(curve) > 0)
    assert curve[3] / curve[1] == pytest.approx((1300 / 600) ** 0.4, rel=0.05)
    # the magnets' negative stiffness softens it
    assert predictor.fit_hz(T600, CONTROLS, k_neg=563.0) < f600 - 0.05


def test_prediction_matches_the_simulated_plant(predictor, line_600):
    est = ResonanceEstimator()
    feed(est, line_600[True])
    e = est.estimate()
    predicted = predictor.fit_hz(T600, CONTROLS)
    assert e.frequency_hz == pytest.approx(predicted, rel=TensionCheckSettings().tolerance)
    assert e.prominence >= TensionCheckSettings().min_prominence


def test_check_agrees_with_a_true_reading_and_disagrees_with_a_false_one(predictor,
                                                                         line_600):
    check = TensionCheck(predictor, tension_range_n=(T400, T1500))
    check.note_reading(T600, 0.0)
    assert not check.due(1.0)
    assert check.pending(T600, 1.0, T600).ceiling_n == T600
    end = feed(check, line_600[True])
    assert check.due(end)
    v = check.evaluate(T600, CONTROLS, T600, end)
    assert v.state == 'agree', v.message
    assert v.ceiling_n is None
    assert not check.due(end + 0.5)  # one verdict per period_s
    # the reading jumps to 1300 kgf: the data before the jump no longer counts
    check.note_reading(T1300, end)
    assert not check.due(end + 1.0)
    end2 = feed(check, line_600[True], t0=end)
    v = check.evaluate(T1300, CONTROLS, T600, end2)
    assert v.state == 'disagree', v.message
    assert 'tension' in v.message and 'disagree' in v.message
    assert v.ceiling_n == T600  # held at the tension in use: never a rise
    assert v.tension_range_n[0] <= T600 <= v.tension_range_n[1]
    assert v.tension_shown_n == pytest.approx(T600, rel=0.25)
    assert not check.reportable(v)  # reported once it lasts report_after_s
    v2 = check.evaluate(T1300, CONTROLS, T600, end2 + 2.0)
    assert v2.state == 'disagree' and check.reportable(v2)
    # in use 1300 kgf (the reading was trusted before): the gain falls to the strip's
    v3 = check.evaluate(T1300, CONTROLS, T1300, end2 + 3.0)
    assert v3.ceiling_n == pytest.approx(v3.tension_range_n[1])  # the upper edge it shows
    assert v3.tension_shown_n < v3.ceiling_n < kgf_to_n(900)


def test_check_waits_when_the_resonance_is_not_visible(predictor, line_600):
    check = TensionCheck(predictor, tension_range_n=(T400, T1500))
    check.note_reading(T1300, 0.0)
    end = feed(check, line_600[False])  # eccentricity and sensor noise only
    v = check.evaluate(T1300, CONTROLS, T600, end)
    assert v.state == 'unseen', v.message
    assert v.ceiling_n == T600
    off = TensionCheck(predictor, TensionCheckSettings(enabled=False))
    assert not off.due(10.0)
    assert off.evaluate(T1300, CONTROLS, T600, 1.0).state == 'off'


def test_settings_are_validated():
    with pytest.raises(ValueError, match='tolerance'):
        TensionCheckSettings(tolerance=0.0)
    with pytest.raises(ValueError, match='segment_s'):
        TensionCheckSettings(window_s=2.0, segment_s=3.0)
    with pytest.raises(ValueError, match='k_ppf'):
        ControlSettings(math.nan)


def test_verdicts_drive_the_schedule(predictor, line_600):
    """The pieces as the scheduler node runs them: samples one by one, a reading, the
    verdict computed on a snapshot (a worker thread), applied to the GainSchedule."""
    from strip_model.schedule import GainSchedule, ScheduleSettings, StabilityLimits
    sched = GainSchedule(ScheduleSettings(tension_min_n=T400, tension_max_n=T1500),
                         limits=StabilityLimits())
    check = TensionCheck(predictor, tension_range_n=(T400, T1500))
    assert check.note_reading(T600, 0.0)
    sched.hold_rises('check pending')
    sched.update_tension(T600, 0.0)
    w = line_600[True]
    for k in range(w.shape[0]):
        check.add_sample(w[k], (k + 1) * 1e-3, sched.k_applied)
    assert sched.update_time(2.0) == 'hold'  # the hold is over but the check pends
    end = w.shape[0] * 1e-3
    assert check.due(end)
    verdict = check.finish(check.decide(check.snapshot(end), T600, CONTROLS,
                                        sched.limit.tension_n, end))
    assert verdict.state == 'agree', verdict.message
    assert apply_verdict(sched, verdict)[0] == 'hold'
    assert sched.update_time(end) == 'rise'  # 400 -> 600 kgf, now confirmed
    assert not check.note_reading(T600 * 1.01, end)  # within change_fraction: no restart
    # a disagreement while 600 kgf is in use holds it
    sched.update_time(end + 0.1)
    sched.apply_limit(sched.limits.limit(sched.params, T600))
    bad = Verdict('disagree', end, T1300, 'reading and strip disagree', ceiling_n=T600)
    assert apply_verdict(sched, bad) == ('hold', pytest.approx(math.nan, nan_ok=True))
    sched.update_tension(T1300, end + 1.0)
    assert sched.update_time(end + 3.0) == 'hold'
    assert apply_verdict(sched, Verdict('disagree', end, T1300, '', ceiling_n=T400))[0] == \
        'fall'


def test_runner_holds_a_false_reading_and_raises_on_a_true_one(predictor, line_600):
    """CrossCheckRunner as the scheduler node drives it (a synchronous worker here): rises
    wait for the model, the controllers' settings and an agreeing verdict; a false
    reading (1300 kgf while the strip shows 600 kgf) never raises the gain and is reported
    once it lasts; switched off, the reading's rules alone apply."""
    from concurrent.futures import Future

    from strip_model.schedule import GainSchedule, ScheduleSettings, StabilityLimits
    from strip_model.tension_check import CrossCheckRunner, TensionSupervisor
    from strip_ros_common.status_keys import Scheduler, keys_of

    def submit(fn, *args):
        done = Future()
        done.set_result(predictor if fn is TensionSupervisor.build_predictor else fn(*args))
        return done

    sched = GainSchedule(ScheduleSettings(tension_min_n=T400, tension_max_n=T1500),
                         limits=StabilityLimits())
    k400 = sched.k_applied
    runner = CrossCheckRunner(TensionCheckSettings(), (T400, T1500), 0.0, submit,
                              sched.params, sched)
    assert sched.observe(T600, 0.0)[0] == 'hold' and runner.on_reading(T600, 0.0, sched)
    assert runner.poll(0.0, sched).kind == 'hold'
    assert runner.status()['tension_check'] == 'pending'
    assert 'filter settings' in runner.status()['tension_check_message']
    runner.set_controls([5.0, 0.7, 5000.0], sched.k_applied, 0.0)
    w = line_600[True]

    def run(t0, seconds_of_data):
        """Samples one by one, a poll every 20 ms (the node's timer), rises by time."""
        steps = []
        for k in range(int(seconds_of_data * 1000)):
            t = t0 + (k + 1) * 1e-3
            runner.on_gap(w[k % w.shape[0]], t, sched.k_applied)
            if k % 20 == 19:
                steps.append(runner.poll(t, sched))
                kind, tension = sched.tick(t)
                if kind == 'rise':
                    sched.apply_limit(sched.limits.limit(sched.params, tension))
                sched.advance(0.02)
        return t0 + seconds_of_data, steps

    t, _ = run(0.0, 2.0)
    assert sched.k_applied == pytest.approx(k400)  # the hold is over, the check pends
    t, _ = run(t, 5.0)  # 4 s of data after the reading, a verdict, the ramp (1.3 s)
    assert runner.status()['tension_check'] == 'agree', runner.status()
    k600 = 0.8 * sched.limits.limit(sched.params, T600).k_crit
    assert sched.k_applied == pytest.approx(k600, rel=1e-6)  # the rise, once confirmed
    # the meter says 1300 kgf; the strip stays at 600 kgf
    assert sched.observe(T1300, t)[0] == 'hold' and runner.on_reading(T1300, t, sched)
    t, steps = run(t, 7.0)
    assert sched.k_applied <= k600 * (1 + 1e-9)
    assert runner.status()['tension_check'] == 'disagree'
    assert 'tension' in runner.problem and 'disagree' in runner.problem
    assert any(s == 'warn' for step in steps for s, _ in step.logs)
    assert 'disagree' in sched.event
    assert set(runner.status()) <= set(keys_of(Scheduler))
    # off: the paper's scheme, the reading alone raises the gain
    runner.set_settings(TensionCheckSettings(enabled=False), 0.0, sched)
    assert runner.problem == '' and sched.ceiling_n is None
    run(t, 3.0)
    assert sched.k_applied > 1.5 * k600


def test_a_commissioned_line_is_checked_with_its_calibrated_model(predictor, line_600):
    """The strip at 600 kgf, its meter reading 1.5 x (900 kgf): the nominal model sees a
    false reading; with the commissioning calibration (scale 1.5: the meter is known to
    read high) the reading is the strip's tension, and the check agrees.  The runner
    rebuilds its model when the schedule's calibration changes."""
    from strip_model.calibration import ModelCalibration
    from strip_model.tension_check import CalibratedPredictor
    cal = ModelCalibration(negative_stiffness_n_per_m=(0.0,) * 5, tension_reading_scale=1.5)
    calibrated = CalibratedPredictor(predictor, cal)
    reading = 1.5 * T600
    assert calibrated.fit_hz(reading, CONTROLS) == pytest.approx(predictor.fit_hz(T600, CONTROLS),
                                                                 rel=1e-6)
    # per-actuator k_neg (the calibration's) moves the resonance down, as a uniform one
    k_j = (300.0, 200.0, 250.0, 200.0, 300.0)
    assert predictor.fit_hz(T600, CONTROLS, k_j) < predictor.fit_hz(T600, CONTROLS)
    assert predictor.fit_hz(T600, CONTROLS, [250.0] * 5) == pytest.approx(
        predictor.fit_hz(T600, CONTROLS, 250.0), rel=1e-9)
    states = {}
    for name, pred in (('nominal', predictor), ('calibrated', calibrated)):
        check = TensionCheck(pred, tension_range_n=(T400, T1500))
        check.note_reading(reading, 0.0)
        end = feed(check, line_600[True])
        states[name] = check.evaluate(reading, CONTROLS, reading, end).state
    assert states == {'nominal': 'disagree', 'calibrated': 'agree'}
    # the runner follows the schedule's calibration
    from concurrent.futures import Future

    from strip_model.schedule import GainSchedule, ScheduleSettings, StabilityLimits
    from strip_model.tension_check import CrossCheckRunner, TensionSupervisor

    def submit(fn, *args):
        done = Future()
        if fn is TensionSupervisor.build_predictor:
            params, calibration = args
            done.set_result(predictor if calibration is None else
                            CalibratedPredictor(predictor, calibration))
        else:
            done.set_result(fn(*args))
        return done

    sched = GainSchedule(ScheduleSettings(tension_min_n=T400, tension_max_n=T1500),
                         limits=StabilityLimits())
    runner = CrossCheckRunner(TensionCheckSettings(), (T400, T1500), 0.0, submit,
                              sched.params, sched)
    runner.poll(0.0, sched)
    assert runner.supervisor.check.predictor is predictor
    sched.set_calibration(cal)
    runner.poll(0.1, sched)
    assert isinstance(runner.supervisor.check.predictor, CalibratedPredictor)
    sched.set_calibration(None)
    runner.poll(0.2, sched)
    assert runner.supervisor.check.predictor is predictor


def test_a_disagreement_stands_until_the_strip_agrees_or_the_reading_changes():
    """An 'unseen' verdict in the middle of a disagreement (the air knife calmer for a
    window) neither ends it nor restarts its duration: the WARN and the bound stay until
    an agreeing verdict or a new reading.  (Seen in the graph: disagree, disagree,
    unseen, disagree - the report came and went.)"""
    from strip_model.schedule import GainSchedule, ScheduleSettings, StabilityLimits
    from strip_model.tension_check import TensionSupervisor
    sched = GainSchedule(ScheduleSettings(tension_min_n=T400, tension_max_n=T1500),
                         limits=StabilityLimits())
    sup = TensionSupervisor(TensionCheckSettings(report_after_s=1.5),
                            tension_range_n=(T400, T1500))
    sched.observe(T1300, 0.0)
    assert sup.on_reading(T1300, 0.0, sched)

    def bad(t):
        return Verdict('disagree', t, T1300, 'tension reading and strip disagree',
                       ceiling_n=T400)

    def unseen(t):
        return Verdict('unseen', t, T1300, 'not visible', ceiling_n=T400)

    assert sup.on_result(bad(4.0), sched)[0] == 'hold'
    assert sup.problem(sched) == ''  # one verdict: held, not yet reported
    sup.on_result(unseen(5.0), sched)
    assert sup.status()['tension_check'] == 'disagree' and sup.problem(sched) == ''
    sup.on_result(bad(6.0), sched)  # 2 s since the first disagreeing verdict
    assert 'disagree' in sup.problem(sched) and sup.reported
    sup.on_result(unseen(7.0), sched)
    assert 'disagree' in sup.problem(sched)
    assert sup.status()['tension_check'] == 'disagree'
    assert sched.ceiling_n == pytest.approx(T400)
    sup.on_result(Verdict('agree', 8.0, T1300, 'agrees'), sched)
    assert sup.problem(sched) == '' and sup.status()['tension_check'] == 'agree'
    assert sched.ceiling_n is None
    # a new reading ends a disagreement: the next verdict judges the new claim
    sup.on_result(bad(9.0), sched)
    sup.on_result(bad(11.0), sched)
    assert 'disagree' in sup.problem(sched)
    sched.observe(T600, 11.5)
    assert sup.on_reading(T600, 11.5, sched)
    sup.on_result(Verdict('unseen', 16.0, T600, 'not visible', ceiling_n=T600), sched)
    assert sup.status()['tension_check'] == 'unseen'
    assert 'disagree' not in sup.problem(sched)
