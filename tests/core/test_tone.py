"""Roll-tone rejection (control.ToneRejector): line speed -> tone frequency, the rejector's
rules, >= 20 dB at the sensors at 600 and 1300 kgf, a 5 -> 6 Hz ramp, the guard quiet, and
the sampled closed loop stable at the tunings the scheduler can choose."""

import math

import numpy as np
import pytest

from strip_model.control import (ChannelController, ChannelSettings, ToneRejector,
                                 ToneSettings, roll_tone_frequency_hz)
from strip_model.params import kgf_to_n
from strip_model.guard import InstabilityGuard
from strip_model.simulation import PlantConfig, RuntimeSettings, StripSimulation
from strip_model.tuning import (BandSettings, BroadbandTuner, closed_loop_run, tone_path_settings,
                                tone_stability)

T600, T1300 = kgf_to_n(600.0), kgf_to_n(1300.0)


def test_tone_frequency_from_line_speed():
    assert roll_tone_frequency_hz(2.0, 0.4 / math.pi) == pytest.approx(5.0)
    assert roll_tone_frequency_hz(0.0, 0.5) == 0.0
    for v, d in ((math.nan, 0.5), (-1.0, 0.5), (25.0, 0.5), (2.0, 0.0), ('fast', 0.5)):
        with pytest.raises(ValueError):
            roll_tone_frequency_hz(v, d)


def test_tone_settings_validate_and_interpolate():
    with pytest.raises(ValueError, match='equal lengths'):
        ToneSettings(path_freqs_hz=(1.0, 2.0), path_gain_m_per_n=(1e-4,), path_phase_rad=(0.0,))
    with pytest.raises(ValueError, match='increasing'):
        ToneSettings(path_freqs_hz=(2.0, 1.0), path_gain_m_per_n=(1e-4, 1e-4),
                     path_phase_rad=(0.0, 0.0))
    with pytest.raises(ValueError, match='rate_per_s'):
        ToneSettings(rate_per_s=0.0)
    s = ToneSettings(path_freqs_hz=(4.0, 6.0), path_gain_m_per_n=(1e-4, 4e-4),
                     path_phase_rad=(3.0, 3.5))  # unwrapped across +-pi
    g = s.path(5.0)
    assert abs(g) == pytest.approx(2e-4) and np.angle(g) == pytest.approx(3.25 - 2 * math.pi)
    assert ToneSettings().path(5.0) == pytest.approx(2.5e-4 * np.exp(-0.7j))


def test_rejector_has_no_gain_at_dc_and_fades_without_a_frequency():
    tone = ToneRejector(ToneSettings(rate_per_s=5.0))
    tone.set_frequency(5.0)
    forces = [tone.step(1e-3, 1e-3) for _ in range(20000)]  # a static offset of 1 mm
    assert abs(forces[-1]) < 1e-3 * max(np.abs(forces).max(), 1e-9) + 1e-6
    tone.theta = 10.0 + 0j
    tone.set_frequency(None)
    for _ in range(2000):
        tone.step(0.0, 1e-3)
    assert abs(tone.theta) == pytest.approx(10.0 * math.exp(-10.0), rel=1e-3)
    with pytest.raises(ValueError):
        tone.set_frequency(math.nan)
    assert tone.frequency_hz == 0.0


def test_controller_with_tone_keeps_its_fail_safe_rules():
    ch = ChannelController(ChannelSettings(k_ppf=1000.0), ToneSettings())
    ch.set_tone_frequency(5.0)
    for k in range(100):
        ch.step(1e-4 * math.sin(2 * math.pi * 5 * k * 1e-3), 1e-3)
    before = (ch.force_n, ch.tone.theta)
    with pytest.raises(ValueError):
        ch.step(math.nan, 1e-3)
    assert (ch.force_n, ch.tone.theta) == before
    with pytest.raises(ValueError, match='no tone rejector'):
        ChannelController().set_tone_frequency(5.0)
    ch.reset()
    assert ch.tone.theta == 0 and ch.step(0.0, 1e-3) == 0.0


@pytest.fixture(scope='module')
def sim():
    return StripSimulation(PlantConfig(), T600, RuntimeSettings(sensor_noise_m=0.0))


@pytest.fixture(scope='module')
def tuner(sim):
    return BroadbandTuner(band=BandSettings(k_int=5000.0))


def test_plant_eccentricity_follows_line_speed_with_a_continuous_phase(sim):
    sim.reset()
    assert sim.set_line_speed(2.0) == pytest.approx(5.0)
    start = sim._eccentricity_phase_rad
    for _ in range(300):
        sim.step()
    sim.set_line_speed(2.4)
    assert sim.settings.eccentricity_frequency_hz == pytest.approx(6.0)
    for _ in range(200):
        sim.step()
    expected = (start + 2 * math.pi * (5.0 * 0.3 + 6.0 * 0.2)) % (2 * math.pi)
    assert sim._eccentricity_phase_rad == pytest.approx(expected, abs=1e-9)
    with pytest.raises(ValueError):
        sim.set_line_speed(-1.0)
    assert sim.settings.eccentricity_frequency_hz == pytest.approx(6.0)


def _run(sim, tension_n, tuning, tones, seconds, ramp=None, guard=None):
    """Displacements (n, 5) of the plant stepped with five controllers (None: control off);
    ``ramp`` = (t0, t1, v0, v1) line speed ramp [s, m/s]; the guard must stay quiet."""
    def quiet(t, w):
        assert guard.update(w, t) is None, guard.trip
    return closed_loop_run(sim, tension_n, tuning, tones, seconds, speed_ramp=ramp,
                           on_sample=None if guard is None else quiet)


def _rms(y):
    return np.sqrt(np.mean((y - y.mean(axis=0)) ** 2, axis=0))


@pytest.mark.slow
@pytest.mark.parametrize('tension_n', [T600, T1300])
def test_tone_at_least_20_db_below_control_off(sim, tuner, tension_n):
    k_crit = sim.k_crit(tension_n)[0]
    best = tuner.tune(tension_n, k_crit, 0.8, check_sampled=False)
    tones = tone_path_settings(tuner.sampled(tension_n), best)
    off = _run(sim, tension_n, None, None, 8.0)
    guard = InstabilityGuard()
    on = _run(sim, tension_n, best, tones, 8.0, guard=guard)
    window = slice(6000, 8000)
    db = 20 * np.log10(_rms(on[window]) / _rms(off[window]))
    print('tone reduction [dB] per sensor', np.round(db, 1))
    assert np.all(db <= -20.0)


@pytest.mark.slow
def test_tone_tracks_a_speed_ramp(sim, tuner):
    """The tone slides 5 -> 6 Hz in 2 s (2.0 -> 2.4 m/s); every 0.5 s window during and
    after the ramp stays 20 dB below control off over the same ramp."""
    k_crit = sim.k_crit(T600)[0]
    best = tuner.tune(T600, k_crit, 0.8, check_sampled=False)
    tones = tone_path_settings(tuner.sampled(T600), best)
    ramp = (6.0, 8.0, 2.0, 2.4)
    off = _run(sim, T600, None, None, 9.0, ramp=ramp)
    on = _run(sim, T600, best, tones, 9.0, ramp=ramp, guard=InstabilityGuard())
    for start in np.arange(6.0, 9.0, 0.5):
        w = slice(int(start * 1000), int((start + 0.5) * 1000))
        db = 20 * np.log10(_rms(on[w]) / _rms(off[w]))
        assert np.all(db <= -20.0), (start, db)


@pytest.mark.slow
def test_sampled_loop_stable_at_the_tunings_the_scheduler_can_choose(sim, tuner):
    """Tone rejectors on all five channels (path tables of the tuning), both tunings, half
    and full gain (a rise ramp, a guard cap), tones 2-7.5 Hz (0.8-3 m/s): every sampled
    closed loop stable.  bench/bench_tuning.py --tone-sweep covers 400-1500 kgf."""
    for tension_n in (kgf_to_n(400.0), T1300):
        k_crit = sim.k_crit(tension_n)[0]
        for case in tone_stability(tuner, tension_n, k_crit, 0.8, tone_path_settings,
                                   tone_hz=(2.0, 5.0, 7.5)):
            assert case['spectral_radius'] < 1.0, case


def test_line_speed_input_validated_like_tension():
    from strip_model.control import LineSpeedInput
    speed = LineSpeedInput(max_m_s=3.0)
    assert speed.frequency_hz == 0.0
    assert speed.update(2.0) == pytest.approx(5.0)
    for bad in (math.nan, math.inf, -0.1, 3.5, 'fast', None):
        with pytest.raises(ValueError, match='keeping 2 m/s'):
            speed.update(bad)
    assert speed.speed_m_s == 2.0 and speed.rejected == 6
    with pytest.raises(ValueError):
        LineSpeedInput(roll_diameter_m=0.0)


def test_controller_parameters_give_each_channel_its_path_and_follow_the_speed():
    """channel_supervision.tone_settings / LineSpeedFollower: the node's tone.* values
    (the default table is the constant default path), each channel's slice of the
    scheduler's tables, speeds refused with the reason and reported as WARN."""
    from strip_model.channel_supervision import (LineSpeedFollower, SupervisedChannel,
                                                 tone_settings)
    from strip_model.controller_schema import CONTROLLER_SCHEMA
    from strip_model.health import OK, WARN
    values = CONTROLLER_SCHEMA.defaults()
    default = tone_settings(values, 3)
    for f in (0.5, 5.0, 40.0):
        assert default.path(f) == pytest.approx(ToneSettings().path(f))
    values.update({'tone.path_freqs_hz': [4.0, 6.0],
                   'tone.path_gain_m_per_n': [1e-4 * n for n in range(1, 6) for _ in '12'],
                   'tone.path_phase_rad': [-0.1 * n for n in range(1, 6) for _ in '12']})
    CONTROLLER_SCHEMA.validate(values)
    assert tone_settings(values, 4).path(5.0) == pytest.approx(4e-4 * np.exp(-0.4j))
    with pytest.raises(ValueError, match='5 x len'):
        CONTROLLER_SCHEMA.validate(dict(values, **{'tone.path_freqs_hz': [4.0, 5.0, 6.0]}))
    chans = [SupervisedChannel(n, ChannelController(ChannelSettings(), tone_settings(values, n)),
                               last_good_wall=0.0) for n in (1, 2)]
    follow = LineSpeedFollower(values)
    assert follow.update(2.0, chans) == '' and follow.frequency_hz == pytest.approx(5.0)
    assert all(c.controller.tone.frequency_hz == pytest.approx(5.0) for c in chans)
    for bad in (math.nan, -0.1, 5.1, 'fast'):
        assert 'keeping 2 m/s' in follow.update(bad, chans)
        assert chans[0].controller.tone.frequency_hz == pytest.approx(5.0)
    assert follow.adjust(chans[0], OK, 'controlling')[0] == WARN
    assert follow.update(2.4, chans) == '' and follow.adjust(chans[0], OK, 'x') == (OK, 'x')
    follow.configure(dict(values, line_speed_max_m_s=2.0, **{'tone.rate_per_s': 2.0}), chans,
                     {'line_speed_max_m_s': 2.0, 'tone.rate_per_s': 2.0})
    assert chans[1].controller.tone.frequency_hz == 0.0  # 2.4 m/s no longer valid
    assert chans[1].controller.tone.settings.rate_per_s == 2.0


def test_actuator_noise_is_the_same_band_limited_force_at_every_actuator(sim):
    """actuator_noise.*: a broadband random force at the five actuators (the disturbance
    of the broadband tuning): the same at each, its RMS as set, off by default, and
    not counted as the actuators' applied force."""
    assert not sim.settings.actuator_noise_enabled
    sim.reset()
    sim.set_tension(T600)
    sim.command_n[:] = 0.0
    sim.update_settings(actuator_noise_enabled=True, actuator_noise_rms_n=2.0,
                        eccentricity_enabled=False)
    try:
        z = np.array([sim.step().displacement_m for _ in range(3000)])
    finally:
        sim.update_settings(actuator_noise_enabled=False, eccentricity_enabled=True)
    assert np.all(sim.last_force_n == 0.0)
    assert np.std(z[1000:], axis=0).min() > 1e-6  # it moves the strip
    # one force at all five: the mirror-symmetric strip answers alike at both edges
    np.testing.assert_allclose(z[:, 0], z[:, 4], rtol=0, atol=1e-3 * np.abs(z).max())
    src = sim._actuator_noise_source()
    draws = np.array([src.next() for _ in range(200000)])
    assert np.std(draws) == pytest.approx(1.0, rel=0.05)
    with pytest.raises(ValueError, match='low < high'):
        sim.update_settings(actuator_noise_band_hz=(30.0, 10.0))


def test_plant_line_speed_input_follows_valid_speeds_only(sim):
    """plant_supervision.PlantLineSpeed: the plant's eccentricity follows /strip/line_speed
    (f = v / (pi D)); NaN, negative or too fast readings are refused and change nothing."""
    from strip_model.plant_schema import PLANT_SCHEMA
    from strip_model.plant_supervision import PlantLineSpeed
    values = PLANT_SCHEMA.defaults()
    assert values['roll_diameter_m'] == pytest.approx(sim.config.roll_diameter_m)
    speed = PlantLineSpeed(values)
    assert speed.apply(sim, 2.4) == ('', pytest.approx(6.0))
    for bad in (math.nan, -1.0, 5.5):
        problem, f = speed.apply(sim, bad)
        assert 'line speed rejected' in problem and 'keeping 2.4 m/s' in problem
        assert sim.settings.eccentricity_frequency_hz == pytest.approx(6.0)
    assert speed.apply(sim, 2.0)[1] == pytest.approx(5.0)
