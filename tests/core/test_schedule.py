"""Gain schedule rules, K_crit cache and the instability guard (strip_model.schedule)."""

import math

import numpy as np
import pytest
from strip_model.control import ChannelController, ChannelSettings
from strip_model.fem import build_fe_model
from strip_model.krylov import reduce
from strip_model.params import StripParameters, kgf_to_n
from strip_model.plant import DiscreteStripPlant
from strip_model.guard import GuardSettings, InstabilityGuard
from strip_model.schedule import GainSchedule, ScheduleSettings, StabilityLimits
from strip_model.stability import k_crit

T600, T800, T1300 = kgf_to_n(600), kgf_to_n(800), kgf_to_n(1300)


@pytest.fixture(scope='module')
def limits():
    return StabilityLimits()


def test_limit_is_the_core_k_crit_rounded_down_and_cached(limits):
    params = StripParameters()
    lim = limits.limit(params, T600)
    assert lim.tension_n <= T600 < lim.tension_n + limits.resolution_n
    assert lim.k_crit == pytest.approx(k_crit(build_fe_model(params), lim.tension_n), rel=1e-12)
    assert lim.k_crit <= k_crit(build_fe_model(params), T600)  # conservative
    assert limits.limit(params, T600 + 0.5 * (lim.tension_n + 10 - T600)) is lim
    np.testing.assert_allclose(lim.g, lim.g.T)
    assert limits.conservative(params, T600 + 1000.0) is lim or \
        limits.conservative(params, T600 + 1000.0).tension_n <= T600 + 1000.0


def test_initial_gain_is_safe_for_the_lowest_tension(limits):
    """Before any tension the gain is 0.8 K_crit at tension_min_n (600 kgf), the FE
    model's limit at the 10 N grid tension below it: safe, and at most 10 N too low."""
    sched = GainSchedule(limits=limits)
    assert math.isnan(sched.tension_n)
    model = build_fe_model(StripParameters())
    t_min = ScheduleSettings().tension_min_n
    assert t_min == T600
    grid = math.floor(t_min / 10.0) * 10.0
    assert sched.k_applied == pytest.approx(0.8 * k_crit(model, grid), rel=1e-9)
    assert 0.8 * k_crit(model, t_min - 10.0) <= sched.k_applied <= 0.8 * k_crit(model, t_min)


def test_fall_at_once_rise_rate_limited(limits):
    sched = GainSchedule(ScheduleSettings(rise_rate_n_per_m_s=500.0), limits=limits)
    assert sched.update_tension(T1300, 0.0) == 'hold'  # must stay high for rise_hold_s
    assert sched.update_tension(T1300, 0.5) == 'hold'
    assert sched.update_tension(T1300, 1.0) == 'rise'
    start = sched.k_applied
    target = sched.k_target
    assert target == pytest.approx(0.8 * 5143.0, rel=2e-3)
    assert sched.k_applied == start  # not yet
    sched.advance(1.0)
    assert sched.k_applied == pytest.approx(start + 500.0)
    for _ in range(100):
        sched.advance(0.1)
    assert sched.k_applied == pytest.approx(target)
    assert sched.update_tension(T800, 12.0) == 'fall'
    assert sched.k_applied == pytest.approx(0.8 * 3267.5, rel=2e-3)  # at once, no advance


def test_tension_noise_does_not_make_the_gain_chatter(limits):
    rng = np.random.default_rng(7)
    sched = GainSchedule(limits=limits)
    history = []
    for k, reading in enumerate(T800 + rng.normal(0.0, 15.0, 3000)):
        sched.update_tension(reading, k * 0.01)
        history.append(sched.advance(0.01))
    history = np.array(history)
    moves = np.diff(history[1000:])
    assert np.count_nonzero(moves > 0) == 0
    assert np.count_nonzero(moves < 0) <= 3
    # it sits at the safe (lower) edge of the noise
    low = limits.limit(StripParameters(), T800 - 4 * 15.0).k_crit
    assert 0.8 * low <= history[-1] <= 0.8 * limits.limit(StripParameters(), T800).k_crit


@pytest.mark.parametrize('bad', [math.nan, math.inf, -100.0, 0.0, 1e9, 'abc', None])
def test_invalid_tension_rejected_last_gain_stays(limits, bad):
    sched = GainSchedule(ScheduleSettings(rise_hold_s=0.0), limits=limits)
    sched.update_tension(T1300, 0.0)
    sched.advance(100.0)
    before = sched.k_applied
    assert sched.observe(bad, 1.0) == ('reject', pytest.approx(math.nan, nan_ok=True))
    assert sched.update_tension(bad, 1.0) == 'reject'
    if isinstance(bad, float) and math.isfinite(bad) and bad < T600:
        # a finite reading below the range never raises the gain; it falls to the minimum's
        assert sched.k_applied == pytest.approx(0.8 * limits.limit(StripParameters(),
                                                                   T600).k_crit)
    else:
        assert sched.k_applied == before
    assert sched.rejected == 1
    assert 'N/m' in sched.reject(bad)
    with pytest.raises(ValueError, match='rejected|not a number'):
        sched.validate_tension(bad)


def test_negative_stiffness_lowers_the_limit(limits):
    sched = GainSchedule(ScheduleSettings(magnet_negative_stiffness_n_per_m=300.0),
                         limits=limits)
    k_c = limits.limit(StripParameters(), T600).k_crit
    assert sched.k_crit_true == pytest.approx(k_c - 300.0)
    assert sched.k_applied == pytest.approx(0.8 * (k_c - 300.0))
    sched.set_settings(sched.settings.with_(magnet_negative_stiffness_n_per_m=5000.0))
    assert sched.k_applied == 0.0 and sched.k_target == 0.0


def test_coil_change_reschedules(limits):
    sched = GainSchedule(ScheduleSettings(rise_hold_s=0.0), limits=limits)
    sched.update_tension(T800, 0.0)
    sched.advance(100.0)
    before = sched.k_applied
    # a thinner, narrower coil lowers the limit at 800 kgf (3265 -> 3031 N/m): at once
    thin = sched.coil_params(1.1, 0.6e-3)
    sched.set_params(thin)
    expected = 0.8 * k_crit(build_fe_model(thin), sched.limit.tension_n)
    assert expected < 0.95 * before
    assert sched.k_target == pytest.approx(expected, rel=1e-9)
    assert sched.k_applied == pytest.approx(expected, rel=1e-9)
    # a thicker one raises it (3484 N/m): the gain waits for the rate-limited rise
    low = sched.k_applied
    thick = sched.coil_params(1.1, 1.2e-3)
    sched.set_params(thick)
    raised = 0.8 * k_crit(build_fe_model(thick), sched.limit.tension_n)
    assert raised > 1.1 * low
    assert sched.k_target == pytest.approx(raised, rel=1e-9)
    assert sched.k_applied == pytest.approx(low, rel=1e-9)
    sched.advance(100.0)
    assert sched.k_applied == pytest.approx(raised, rel=1e-9)
    for bad in ((math.nan, 0.8e-3), (1.2, -1.0), (0.9, 0.8e-3)):  # 0.9 m: magnets off strip
        with pytest.raises(ValueError):
            sched.coil_params(*bad)


def test_guard_cap_and_release(limits):
    sched = GainSchedule(ScheduleSettings(rise_hold_s=0.0), limits=limits)
    sched.update_tension(T800, 0.0)
    sched.advance(100.0)
    full = sched.k_applied
    assert sched.set_cap(0.25 * full) == pytest.approx(0.25 * full)
    sched.advance(10.0)
    assert sched.k_applied == pytest.approx(0.25 * full)
    sched.set_cap(None)
    sched.advance(0.1)
    assert sched.k_applied == pytest.approx(0.25 * full + 50.0)


def test_fall_at_once_uses_a_conservative_cached_limit(limits):
    sched = GainSchedule(ScheduleSettings(rise_hold_s=0.0), limits=limits)
    sched.update_tension(T1300, 0.0)
    sched.advance(100.0)
    assert sched.observe(T800 + 3.0, 1.0)[0] == 'fall'
    sched.fall_at_once(T800 + 3.0)  # nothing cached between 600 and 800 kgf: uses 600
    assert sched.k_applied <= 0.8 * k_crit(build_fe_model(StripParameters()), T800)
    assert sched.limit.tension_n <= T800 + 3.0


# --- instability guard -------------------------------------------------------------------

DT = 1e-3


@pytest.fixture(scope='module')
def reduced():
    return reduce(build_fe_model(), [T600, T800], q=6)


def simulate(reduced, gain_of_t, tension_of_t=lambda t: T600, seconds=3.5, seed=1,
             disturbance_n=2.0, noise_n=0.5, filter_hz=5.0, onset_s=0.5):
    """Five channels + guard on the ZOH strip; 5 Hz eccentricity and air-knife noise.

    Disturbance: a 5 Hz force of ``disturbance_n`` at every actuator from ``onset_s`` plus
    white force noise ``noise_n`` [N] per channel; sensor noise 20 um.  Returns the guard
    and the largest |w| up to the trip [m].
    """
    rng = np.random.default_rng(seed)
    plant = DiscreteStripPlant(reduced, tension_of_t(0.0), DT, (T600, T800))
    chans = [ChannelController(ChannelSettings(k_ppf=gain_of_t(0.0),
                                               filter_frequency_hz=filter_hz))
             for _ in range(5)]
    guard = InstabilityGuard()
    y = plant.output()
    peak = 0.0
    for k in range(int(seconds / DT)):
        t = k * DT
        if k % 10 == 0:
            plant.set_tension(tension_of_t(t))
            gain = gain_of_t(t) * (GuardSettings().trip_gain_fraction if guard.tripped else 1)
            for c in chans:
                if c.settings.k_ppf != gain:
                    c.configure(k_ppf=gain)
        measured = y + rng.normal(0.0, 20e-6, 5)
        guard.update(measured, t)
        if not guard.tripped:
            peak = max(peak, float(np.abs(y).max()))
        u = np.array([c.step(w, DT) for c, w in zip(chans, measured)])
        d = disturbance_n * math.sin(2 * math.pi * 5.0 * t) * (t > onset_s)
        y = plant.step(u + d + rng.normal(0.0, noise_n, 5))
    return guard, peak, float(np.abs(y).max())


def k_crit_reduced(reduced, tension):
    return 1.0 / np.linalg.eigvalsh(reduced.dc_gain(tension)).max()


@pytest.mark.parametrize('case', ['steady', 'strong_disturbance', 'slow_filter',
                                  'tension_steps'])
def test_guard_does_not_trip_on_normal_operation(reduced, limits, case):
    k600 = k_crit_reduced(reduced, T600)
    kwargs = {}

    def gain(t):
        return 0.8 * k600

    def tension(t):
        return T600

    if case == 'strong_disturbance':
        kwargs = dict(disturbance_n=5.0, noise_n=2.0)
    elif case == 'slow_filter':
        kwargs = dict(filter_hz=1.0)
    elif case == 'tension_steps':
        sched = GainSchedule(ScheduleSettings(rise_hold_s=0.2), limits=limits)
        clock = {'t': 0.0}

        def tension(t):
            return T800 if 1.0 <= t < 2.5 else T600

        def gain(t):
            sched.update_tension(tension(t), t)
            sched.advance(max(t - clock['t'], 0.0))
            clock['t'] = t
            return sched.k_applied
    guard, peak, _ = simulate(reduced, gain, tension, **kwargs)
    assert not guard.tripped, guard.trip
    assert peak > 1e-3  # the disturbance is there: about a millimetre of vibration


@pytest.mark.parametrize('ratio, seed', [(1.1, 1), (1.1, 2), (1.3, 1), (2.0, 1)])
def test_guard_trips_on_instability_before_the_magnet(reduced, ratio, seed):
    """Gain wrong by `ratio` (e.g. tension meter reading high) from t = 1.5 s."""
    k600 = k_crit_reduced(reduced, T600)
    guard, peak, final = simulate(reduced, lambda t: (ratio if t > 1.5 else 0.8) * k600,
                                  seconds=3.6, seed=seed)
    assert guard.tripped
    assert guard.trip.time_s > 1.5
    assert peak < 6.5e-3  # 15 mm to the magnet
    if ratio <= 1.1:
        assert peak < 3e-3  # caught by the drift test, not only the excursion limit
        assert 'drifting' in guard.trip.reason
    assert final < peak + 1e-3  # after the cut the loop is stable again
    assert 'channel' in guard.trip.reason


def test_rise_overtaken_by_a_fall_is_ignored(limits):
    sched = GainSchedule(ScheduleSettings(rise_hold_s=0.0), limits=limits)
    sched.update_tension(T800, 0.0)
    kind, tension = sched.observe(T1300, 1.0)
    assert kind == 'rise'
    rise_limit = limits.limit(sched.params, tension)  # a worker computes it ...
    t700 = kgf_to_n(700)
    assert sched.observe(t700, 1.1)[0] == 'fall'  # ... while the tension falls
    sched.fall_at_once(t700)
    sched.apply_limit(rise_limit)  # the late result must not raise the target
    assert sched.k_target <= 0.8 * k_crit(build_fe_model(StripParameters()), t700)
    sched.apply_limit(limits.limit(sched.params, t700))
    assert sched.limit.tension_n == limits.grid(t700)


def test_guard_excursion_latches_and_resets():
    guard = InstabilityGuard(GuardSettings(excursion_limit_m=5e-3))
    assert guard.update([0.0, 0.001, np.nan, 0.0, 0.0], 0.0) is None
    trip = guard.update([0.0, 0.0, -0.0051, 0.0, 0.0], 0.001)
    assert trip is not None and trip.channel == 3 and '-5.10 mm' in trip.reason
    assert guard.update([0.0] * 5, 0.002) is None and guard.tripped  # latched
    guard.reset()
    assert not guard.tripped


def test_guard_drift_detector_on_synthetic_signals():
    t = np.arange(0, 4.0, DT)
    vibration = 1e-3 * np.sin(2 * np.pi * 8 * t)
    drift = 1e-4 * np.exp(1.5 * t)
    guard = InstabilityGuard()
    trips = [guard.update([d + v, 0, 0, 0, 0], tk) for tk, d, v in zip(t, drift, vibration)]
    first = next(k for k, tr in enumerate(trips) if tr is not None)
    assert 'low-frequency displacement grew' in trips[first].reason
    assert '(now +' in trips[first].reason
    assert drift[first] < 1.5e-3
    # a crossbow appearing as a ramp, a step and growing vibration without drift do not trip
    for signal in (np.clip(t - 1.0, 0, 2.0) * 1.5e-3 + vibration,
                   np.where(t > 1.0, 2e-3, 0.0) * (1 - np.exp(-(t - 1.0).clip(0) / 0.3)),
                   vibration * np.exp(0.5 * t).clip(max=4.0)):
        guard = InstabilityGuard()
        assert all(guard.update([x, 0, 0, 0, 0], tk) is None for tk, x in zip(t, signal))


def test_guard_ignores_a_step_arriving_from_the_noise_level():
    """A crossbow appearing under the tone rejection (tests/core/test_guard_transients.py):
    the low-passed gaps are at the noise level (window peaks under 1 um, here rising x1.25
    per window as two noise windows in a row may) when a step response to 0.7 mm arrives
    and the flatness loop removes it (1.4 s).  The windows grow x1.25, x1.25, x300, x1.6:
    each >= 1.1 and the last above the first, which the old rules took for an exponential
    (a trip at 15 of the 20 window phases); its growth fell off after the step.  An
    exponential emerging from the same noise still trips."""
    t = np.arange(0, 5.0, DT)
    noise = 0.6e-6 * 1.25 ** (t / 0.2)
    after = (t - 2.0).clip(0)
    step = np.where(t >= 2.0, 0.8e-3 * (1 - np.exp(-after / 0.12)) * np.exp(-after / 1.4), 0.0)
    emerging = noise + np.where(t >= 2.0, 2e-6 * np.exp(3.0 * after), 0.0)
    assert step.max() > GuardSettings().floor_m
    for offset in range(0, 200, 10):
        guard = InstabilityGuard()
        assert all(guard.update([x, 0, 0, 0, 0], tk) is None
                   for tk, x in zip(t[offset:], (noise + step)[offset:])), (offset, guard.trip)
        guard = InstabilityGuard()
        trip = guard.update_block(np.c_[emerging, np.zeros((t.size, 4))][offset:], t[offset:])
        assert trip is not None and 'low-frequency displacement grew' in trip.reason, offset
        assert emerging[int(round(trip.time_s / DT))] < 1.6e-3  # 0.8-1.5 mm, old and new


def test_guard_restarts_windows_when_time_jumps_back():
    guard = InstabilityGuard()
    for k in range(2000):
        guard.update([1e-3 * 1.001 ** k] + [0.0] * 4, k * DT)
    assert len(guard._peaks) > 0
    guard.update([0.0] * 5, 0.0)
    assert len(guard._peaks) == 0


def test_guard_settings_validated():
    for bad in (dict(window_s=0.0), dict(growth_windows=1), dict(trip_gain_fraction=2.0),
                dict(excursion_limit_m=math.nan)):
        with pytest.raises(ValueError):
            GuardSettings(**bad)


# --- the hold runs on time ---------------------------------------------------------------

def test_a_tension_published_once_completes_its_rise(limits):
    """One reading, as a PLC or an OPC UA write publishes it (on change only): the hold
    runs on the clock, so the rise comes when the hold has elapsed, and the gain ramps."""
    sched = GainSchedule(ScheduleSettings(), limits=limits)
    k0 = sched.k_applied
    assert sched.observe(T1300, 10.0) == ('hold', T1300)
    for t in np.arange(10.02, 10.99, 0.02):  # the node's 50 Hz timer, no new reading
        assert sched.update_time(t) == 'hold'
        sched.advance(0.02)
    assert sched.k_applied == k0
    assert sched.update_time(11.0) == 'rise'  # rise_hold_s = 1 s after the reading
    assert sched.limit.tension_n == pytest.approx(T1300, abs=10.0)
    assert sched.update_time(11.02) == 'hold'  # once per new tension
    for _ in range(500):
        sched.advance(0.01)
    assert sched.k_applied == pytest.approx(0.8 * sched.limit.k_crit, rel=1e-9)
    assert sched.k_applied > 2 * k0


def test_the_time_driven_hold_keeps_the_rules(limits):
    s = ScheduleSettings(rise_hold_s=1.0, rise_deadband_n=50.0)
    sched = GainSchedule(s, limits=limits)
    sched.update_tension(T800, 0.0)
    sched.update_time(1.0)
    used = sched.limit.tension_n
    assert used == pytest.approx(T800, abs=10.0)
    # within the deadband: never a rise, however long it is held
    sched.update_tension(used + 40.0, 2.0)
    assert all(sched.update_time(t) == 'hold' for t in np.arange(2.0, 10.0, 0.5))
    # a dip into the deadband during the hold restarts it
    assert sched.observe(T1300, 10.0)[0] == 'hold'
    assert sched.observe(used + 10.0, 10.5)[0] == 'hold'
    assert sched.observe(T1300 - 500.0, 10.6)[0] == 'hold'
    assert sched.observe(T1300, 10.8)[0] == 'hold'
    assert sched.tick(11.55) == ('hold', T1300)  # the dip was in force until 10.6
    # the rise goes to the lowest reading in force during the hold
    assert sched.tick(11.6) == ('rise', T1300 - 500.0)
    # falls act at once on the reading, whatever the hold
    assert sched.observe(T600, 11.6)[0] == 'fall'
    # time going backwards restarts the hold
    sched.update_tension(T800, 20.0)
    assert sched.tick(5.0)[0] == 'hold'
    assert sched.tick(5.9)[0] == 'hold'


def test_a_ceiling_bounds_the_rise_and_lowers_the_gain_below_it(limits):
    sched = GainSchedule(ScheduleSettings(rise_hold_s=0.5), limits=limits)
    sched.update_tension(T800, 0.0)
    sched.update_time(0.5)
    at_800 = sched.limit.tension_n
    sched.hold_rises('check pending')
    sched.update_tension(T1300, 1.0)
    assert all(sched.update_time(t) == 'hold' for t in np.arange(1.0, 3.0, 0.1))
    assert sched.limit.tension_n == at_800
    assert sched.set_ceiling(None) == ('hold', pytest.approx(math.nan, nan_ok=True))
    assert sched.update_time(3.0) == 'rise'  # the hold was already covered
    assert sched.limit.tension_n == pytest.approx(T1300, abs=10.0)
    kind, tension = sched.set_ceiling(T600, 'the strip shows 600 kgf')
    assert (kind, tension) == ('fall', T600)
    sched.apply_limit(limits.limit(sched.params, tension))
    assert sched.k_applied <= 0.8 * k_crit(build_fe_model(StripParameters()), T600)
    assert sched.update_time(10.0) == 'hold'  # the reading still says 1300: no rise
    with pytest.raises(ValueError, match='ceiling'):
        sched.set_ceiling(math.nan)
