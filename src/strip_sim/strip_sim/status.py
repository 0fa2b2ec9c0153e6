"""The plant's status as plain values (no rclpy): strip_sim publishes them on
/strip/plant_status and /diagnostics (key names: strip_ros_common.status_keys.Plant,
described in docs/plant.md)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from strip_model.params import n_to_kgf
from strip_model.plant_supervision import late_loops_problem, plant_health

from strip_ros_common.status_keys import Plant as Keys


@dataclass
class LoopCounters:
    """What the node counts beside the simulation, for the status period."""

    realtime_factor: float = 0.0
    rejected_tensions: int = 0
    tension_clamped: bool = False
    overruns: int = 0
    last_problem: str = ''


def plant_status(sim, loop, mode: str, min_loops_closed_pct: float,
                 counters: LoopCounters) -> tuple[int, str, dict]:
    """(level 0-2, message, key values) of the plant: faults, tension, limits, loop
    statistics of the period.  ``sim``: strip_model.simulation.StripSimulation,
    ``loop``: plant_supervision.LoopCoordinator."""
    s, stats = sim.settings, loop.period()
    k_ideal, k_true, unstable = sim.stability_limits()  # true: with every k_neg
    rms, mean = sim.monitor.rms(), sim.monitor.mean()
    timed_out = [int(i) + 1 for i in np.flatnonzero(sim.timed_out_channels())]
    contact = None if sim.contact is None else (
        f'channel {sim.contact[1]} touched the {sim.contact[2]} magnet at '
        f't={sim.contact[0]:.3f} s')
    values = {
        Keys.MODE: mode, Keys.SIM_TIME_S: f'{sim.time_s:.3f}',
        Keys.REALTIME_FACTOR: f'{counters.realtime_factor:.2f}',
        Keys.TENSION_N: f'{sim.tension_n:.1f}',
        Keys.TENSION_KGF: f'{n_to_kgf(sim.tension_n):.1f}',
        Keys.TENSION_READING_N: f'{sim.tension_reading_n:.1f}',
        Keys.ACTUATOR_MODEL: sim.config.actuator_model,
        Keys.NEGATIVE_STIFFNESS_N_PER_M: f'{sim.negative_stiffness_n_per_m:.1f}',
        Keys.K_CRIT_IDEAL_N_PER_M: f'{k_ideal:.1f}',
        Keys.K_CRIT_TRUE_N_PER_M: f'{k_true:.1f}',
        Keys.VIBRATION_RMS_M: f'{rms.max():.3e}',
        Keys.VIBRATION_RMS_PER_CHANNEL_M: ' '.join(f'{v:.3e}' for v in rms),
        Keys.MEAN_DISPLACEMENT_PER_CHANNEL_M: ' '.join(f'{v:.3e}' for v in mean),
        Keys.CONTACT: contact or 'none',
        Keys.TIMED_OUT_CHANNELS: ' '.join(map(str, timed_out)) or 'none',
        Keys.DEAD_CHANNELS: ' '.join(map(str, sorted(loop.dead))) or 'none',
        Keys.REJECTED_COMMANDS: str(sim.rejected_commands),
        Keys.REJECTED_TENSIONS: str(counters.rejected_tensions),
        Keys.TENSION_CLAMPED: str(counters.tension_clamped).lower(),
        Keys.ECCENTRICITY: (f'on {s.eccentricity_amplitude_n:g} N '
                            f'{s.eccentricity_frequency_hz:g} Hz'
                            if s.eccentricity_enabled else 'off'),
        Keys.AIR_KNIFE: f'on {s.air_knife_rms_n:g} N rms' if s.air_knife_enabled else 'off',
        Keys.CROSSBOW: (f'on {s.crossbow_depth_m * 1e3:g} mm' if s.crossbow_enabled
                        else 'off'),
        Keys.SAMPLES_IN_PERIOD: str(stats.samples),
        Keys.LOOPS_CLOSED_PCT: f'{stats.closed_pct:.2f}' if stats.samples else 'nan',
        Keys.LATENCY_P50_US: f'{stats.latency_p50_us:.0f}',
        Keys.LATENCY_P99_US: f'{stats.latency_p99_us:.0f}',
        Keys.LATENCY_MAX_US: f'{stats.latency_max_us:.0f}',
        Keys.OVERRUNS: str(counters.overruns),
    }
    late = late_loops_problem(mode, stats, bool(loop.seen), min_loops_closed_pct)
    level, message = plant_health(contact, loop.dead, timed_out, sim.step_index > 0,
                                  counters.last_problem, late, unstable)
    return level, message, values


class StatusPeriod:
    """The status period: the realtime factor over it (simulated s per wall s) and
    whether the status changed since it was last logged."""

    def __init__(self, wall_s: float, sim_s: float = 0.0):
        self.wall_s, self.sim_s = wall_s, sim_s
        self.realtime_factor = 0.0
        self._reported = None

    def measure(self, wall_s: float, sim_s: float) -> float:
        """The realtime factor since the last measurement (the last one kept when no wall
        time passed); a new period starts."""
        span = wall_s - self.wall_s
        if span > 0:
            self.realtime_factor = (sim_s - self.sim_s) / span
        self.wall_s, self.sim_s = wall_s, sim_s
        return self.realtime_factor

    def changed(self, level: int, message: str) -> bool:
        """True when (level, message) differs from the last one seen (log it once)."""
        key = (level, message)
        if key == self._reported:
            return False
        self._reported = key
        return True
