"""The instability guard on the line's loop (strip_model.simulation plant, one sample of
computation delay, five ChannelControllers with k_int 5000 as the packaged line): quiet
when a 1 mm crossbow appears under the broadband tuning with the roll-tone rejection (a
bounded step response the flatness loop removes), and still as fast as before on a
genuine instability (1.05 K_crit with that tuning; the electromagnet plant whose true
limit is 15 % below the ideal model's, at margin 0.95, as tests/graph/test_schedule_graph.py).
"""

import numpy as np
import pytest

from strip_model.control import ChannelController, ChannelSettings
from strip_model.guard import GuardSettings, InstabilityGuard
from strip_model.params import kgf_to_n
from strip_model.simulation import PlantConfig, RuntimeSettings, StripSimulation
from strip_model.tuning import BandSettings, BroadbandTuner, tone_path_settings

pytestmark = pytest.mark.slow

T600 = kgf_to_n(600.0)
DT = 1e-3
K_INT = 5000.0  # the packaged line's flatness gain (line.yaml)
ERROR_AT_S = 2.0


@pytest.fixture(scope='module')
def ideal():
    return StripSimulation(PlantConfig(computation_delay_samples=1), T600, RuntimeSettings())


@pytest.fixture(scope='module')
def tuner():
    return BroadbandTuner(band=BandSettings(k_int=K_INT))


def _loop(ideal, tuner, method, tone, seconds, events=(), guard=None, actuator='ideal',
          k_int=K_INT, air_knife=False, guard_from_s=0.0):
    """Closed loop from rest at 600 kgf, 2 m/s (5 Hz roll tone).  ``events``: (time [s],
    'crossbow' depth [m] | 'gain' K_PPF / K_crit of the ideal model); ``guard``: fed the
    measured gaps from ``guard_from_s`` on (its window phase), a trip caps K_PPF at the
    trip fraction as the scheduler does.  Returns (gaps (n, 5) [m], the trip, contact)."""
    config = PlantConfig(computation_delay_samples=1, actuator_model=actuator,
                         bias_current_a=0.53 if actuator == 'electromagnet' else 0.65)
    sim = StripSimulation(config, T600, RuntimeSettings(air_knife_enabled=air_knife),
                          reduced=ideal.reduced)
    k_crit = ideal.k_crit(T600)[0]
    tuning = tuner.tune(T600, k_crit, 0.8, method=method, check_sampled=False)
    tones = tone_path_settings(tuner.sampled(T600), tuning) if tone else [None] * 5
    settings = ChannelSettings(k_ppf=tuning.k_ppf, filter_frequency_hz=tuning.filter_frequency_hz,
                               filter_damping=tuning.filter_damping, k_int=k_int)
    chans = [ChannelController(settings, tones[i]) for i in range(5)]
    frequency = sim.set_line_speed(2.0)
    for c in chans:
        if c.tone is not None:
            c.set_tone_frequency(frequency)
    pending = sorted(events)
    n = int(round(seconds / DT))
    gaps = np.empty((n, 5))
    trip = None
    sample = sim.current_sample()
    for k in range(n):
        t = k * DT
        while pending and pending[0][0] <= t + 1e-9:
            _, what, value = pending.pop(0)
            if what == 'crossbow':
                sim.update_settings(crossbow_enabled=True, crossbow_depth_m=value)
            else:
                for c in chans:
                    c.configure(k_ppf=value * k_crit)
        w = sim.config.nominal_gap_m - sample.gaps_m
        gaps[k] = w
        if guard is not None and t >= guard_from_s and trip is None:
            trip = guard.update(w, t)
            if trip is not None:
                for c in chans:
                    c.configure(k_ppf=guard.settings.trip_gain_fraction * c.settings.k_ppf)
        sim.set_command([1, 2, 3, 4, 5], [c.step(float(w[i]), DT) for i, c in enumerate(chans)])
        sample = sim.step()
        if sim.contact is not None:
            return gaps[:k + 1], trip, sim.contact
    return gaps, trip, None


def _low_passed_peak(gaps, smoothing_s=GuardSettings().smoothing_s):
    """Largest |w| after the guard's two-stage low-pass [m] (the size it judges)."""
    from scipy.signal import lfilter
    a = 1.0 - np.exp(-DT / smoothing_s)
    once = lfilter([a], [1.0, a - 1.0], gaps, axis=0)
    return float(np.abs(lfilter([a], [1.0, a - 1.0], once, axis=0)).max())


@pytest.fixture(scope='module')
def crossbow_run(ideal, tuner):
    """Broadband + tone rejection + air knife; the 1 mm crossbow appears at 2 s."""
    gaps, trip, contact = _loop(ideal, tuner, 'broadband', True, 4.0, air_knife=True,
                                events=[(ERROR_AT_S, 'crossbow', 1e-3)])
    assert trip is None and contact is None
    return gaps


def test_crossbow_step_under_broadband_and_tone_rejection_does_not_trip(crossbow_run):
    """Before the step the low-passed gaps sit at the noise level (window peaks about
    1 um: the tone is rejected); the step takes them past the 0.5 mm floor in one or two
    windows, and two noise windows rising by chance before it made the old growth test
    see x850 in 0.8 s to 0.53 mm (it tripped at 10 of these 20 window phases, 0.34-0.43 s
    after the step, as the line did at 8.5 s of the default scenario)."""
    t = np.arange(len(crossbow_run)) * DT
    assert _low_passed_peak(crossbow_run) > GuardSettings().floor_m  # the floor is passed
    for offset in range(0, 200, 10):  # every window phase against the step
        guard = InstabilityGuard()
        assert guard.update_block(crossbow_run[offset:], t[offset:]) is None, \
            (offset, guard.trip)


@pytest.mark.parametrize('phase_s, latest_s', [(0.0, 3.7), (0.05, 4.3), (0.1, 4.3), (0.15, 3.8)])
def test_divergence_at_1_05_k_crit_under_broadband_trips_as_before(ideal, tuner, phase_s,
                                                                  latest_s):
    """The broadband loop with the flatness gain 5000 loses stability as a growing
    1.4 Hz oscillation (sampled loop: +1.5 1/s at 1.05 K_crit); the guard trips (before:
    3.61 / 4.24 / 4.24 / 3.76 s after the error at these window phases, by growth or by
    the 6 mm excursion), the cut gain holds the strip off the magnets and it settles."""
    guard = InstabilityGuard()
    gaps, trip, contact = _loop(ideal, tuner, 'broadband', True, ERROR_AT_S + latest_s + 1.5,
                                events=[(ERROR_AT_S, 'gain', 1.05)], guard=guard,
                                guard_from_s=phase_s)
    assert trip is not None and contact is None
    print(f'phase {phase_s} s: trip {trip.time_s - ERROR_AT_S:.3f} s after the error: '
          f'{trip.reason}')
    assert ERROR_AT_S < trip.time_s <= ERROR_AT_S + latest_s
    assert np.abs(gaps[-500:]).max() < 1e-3  # settled after the cut


@pytest.mark.parametrize('phase_s', [0.0, 0.05, 0.1, 0.15])
def test_magnet_plant_at_margin_0_95_trips_before_contact_as_before(ideal, tuner, phase_s):
    """The electromagnet pair at 0.53 A (k_neg 374 N/m: true limit 2125 N/m), the paper's
    tuning without flatness loop, the gain raised to 0.95 x the ideal model's 2500 N/m at
    2 s; the 4 mm excursion limit of the graph test.  Before: trips 2.91-3.06 s after."""
    guard = InstabilityGuard(GuardSettings(excursion_limit_m=4e-3))
    gaps, trip, contact = _loop(ideal, tuner, 'paper', False, 6.5, actuator='electromagnet',
                                k_int=0.0, events=[(ERROR_AT_S, 'gain', 0.95)], guard=guard,
                                guard_from_s=phase_s)
    assert trip is not None and contact is None
    print(f'phase {phase_s} s: trip {trip.time_s - ERROR_AT_S:.3f} s after the error: '
          f'{trip.reason}')
    assert ERROR_AT_S < trip.time_s <= ERROR_AT_S + 3.1
    assert np.abs(gaps[-500:]).max() < 1e-3
