"""The plant's inputs checked, applied and counted (no rclpy): the controllers' force
commands, which also answer the lockstep loop, the line's true tension and its speed
(/strip/line_speed: the roll's eccentricity follows it).  What is
refused is counted for the status period (status.LoopCounters) with the reason."""

from __future__ import annotations

import math

from strip_model.plant_supervision import parse_command


class PlantInputs:
    """Inputs of ``sim`` (strip_model.simulation.StripSimulation) answering the samples
    of ``loop`` (plant_supervision.LoopCoordinator); stamps in ns, wall times in s."""

    def __init__(self, sim, loop, actuator_names, sample_period_ns: int, line_speed=None):
        self.sim, self.loop, self.dt_ns = sim, loop, int(sample_period_ns)
        self.speed = line_speed  # plant_supervision.PlantLineSpeed, or None
        self.index = {name: i for i, name in enumerate(actuator_names)}
        self.rejected_tensions = 0
        self.tension_clamped = False
        self.last_problem = ''  # the period's latest refusal, for the status (WARN)

    def command(self, stamp_ns: int, names, efforts, wall: float) -> list[int]:
        """A force command answering sample ``stamp_ns``, taken at ``wall``: unknown names,
        missing efforts, non-finite forces and stamps after the current sample (no sample
        of this plant: another graph?) are refused and counted; the rest held and counted
        as answers.  Returns the channels that were dead and answer again."""
        sim = self.sim
        chans, forces, rejected = parse_command(names, efforts, self.index)
        sim.rejected_commands += rejected
        if not chans:
            return []
        if self.loop.from_future(stamp_ns):
            sim.rejected_commands += len(chans)
            return []
        if sim.set_command(chans, forces, sim.time_s,
                           answers_index=stamp_ns // self.dt_ns) < len(chans):
            self.last_problem = 'non-finite force command rejected'
        finite = [c for c, f in zip(chans, forces) if math.isfinite(f)]
        return self.loop.answer(stamp_ns, finite, wall)

    def tension(self, value_n: float) -> tuple[str, str]:
        """The line's true tension [N]: (refusal, warning), each '' when there is none.
        A non-finite or non-positive value is refused (counted, the tension kept); one
        outside the modelled range is clamped, warned once until it is inside again."""
        if not math.isfinite(value_n) or value_n <= 0:
            self.rejected_tensions += 1
            self.last_problem = f'rejected tension {value_n!r} N (must be finite and > 0)'
            return self.last_problem, ''
        used = self.sim.set_tension(value_n)
        clamped = abs(used - value_n) > 1e-9 * value_n
        warning = ''
        if clamped and not self.tension_clamped:
            warning = (f'tension {value_n:.0f} N is outside the modelled range; '
                       f'using {used:.0f} N')
        self.tension_clamped = clamped
        return '', warning

    def line_speed(self, value_m_s: float) -> tuple[str, float]:
        """The line speed [m/s]: ('', eccentricity f [Hz]) once the roll follows it, or
        (refusal, nan) for a bad reading (the last valid speed kept, WARN)."""
        if self.speed is None:
            return 'this plant has no line speed input', math.nan
        problem, f = self.speed.apply(self.sim, value_m_s)
        if problem:
            self.last_problem = problem
        return problem, f
