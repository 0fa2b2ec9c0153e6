"""Live status of a running line: one compact line per second.

    t=  12.0 s  x1.2  T=  800 kgf  K_PPF= 2612 N/m  K_crit=3265 (plant 3268) N/m
    vib=  9.7 um  faults: none                               (one line on the screen)

Sources: /strip/plant_status (simulated time, tension, K_crit ideal and true, vibration
RMS, plant faults), /strip/schedule and the scheduler's status on /diagnostics (its
K_crit), the controller channels' ``k_ppf`` on /diagnostics and every WARN/ERROR.  Key
names come from strip_ros_common.status_keys.  :func:`format_status` is ROS-free.
"""

from __future__ import annotations

import time

from strip_ros_common.status_keys import Controller, Plant, Scheduler, is_scheduler_status

LEVEL_NAMES = {0: 'OK', 1: 'WARN', 2: 'ERROR', 3: 'STALE'}


def level_of(status) -> int:
    """DiagnosticStatus.level as an int (rclpy gives a one-byte bytes object)."""
    lv = status.level
    return lv[0] if isinstance(lv, (bytes, bytearray)) else int(lv)


def _f(values: dict, key: str, default=float('nan')) -> float:
    try:
        return float(values[key])
    except (KeyError, ValueError):
        return default


def format_status(plant: dict | None, k_ppf: list, k_crit_scheduler: float | None,
                  faults: list) -> str:
    """One status line from the plant's key values, controller gains, scheduler's K_crit
    and the active faults (list of 'node: message')."""
    if not plant:
        head = 'waiting for the plant'
    else:
        rf = _f(plant, Plant.REALTIME_FACTOR)
        head = (f't={_f(plant, Plant.SIM_TIME_S):7.1f} s  x{rf:.1f}  '
                f'T={_f(plant, Plant.TENSION_KGF):5.0f} kgf')
    if k_ppf:
        lo, hi = min(k_ppf), max(k_ppf)
        gain = f'K_PPF={lo:5.0f}' if hi - lo < 0.5 else f'K_PPF={lo:.0f}..{hi:.0f}'
    else:
        gain = 'K_PPF=  n/a'
    parts = [head, gain + ' N/m']
    if plant:
        ideal, true = _f(plant, Plant.K_CRIT_IDEAL_N_PER_M), _f(plant, Plant.K_CRIT_TRUE_N_PER_M)
        kc = f'{k_crit_scheduler:.0f}' if k_crit_scheduler is not None else f'{ideal:.0f}'
        parts.append(f'K_crit={kc} (plant {true:.0f}) N/m')
        parts.append(f'vib={_f(plant, Plant.VIBRATION_RMS_M) * 1e6:6.1f} um')
    if len(faults) > 2:
        faults = faults[:2] + [f'+{len(faults) - 2} more']
    parts.append('faults: ' + ('; '.join(faults) if faults else 'none'))
    return '  '.join(parts)


class LineMonitor:
    """Collects the status topics (needs rclpy; created inside the launcher)."""

    def __init__(self, node):
        from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus

        from strip_ros_common import qos, topics
        self.node = node
        self.plant = None
        self.plant_level = 0
        self.plant_message = ''
        self.k_ppf = {}
        self.k_crit_scheduler = None
        self.faults = {}
        self.last_plant_wall = None
        node.create_subscription(DiagnosticStatus, topics.PLANT_STATUS, self._on_plant,
                                 qos.latched())
        node.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, self._on_diag,
                                 qos.events())
        node.create_subscription(DiagnosticStatus, topics.SCHEDULE, self._on_schedule,
                                 qos.latched())
        self.schedule = None

    def _on_schedule(self, msg) -> None:
        self.schedule = {kv.key: kv.value for kv in msg.values}
        try:
            self.k_crit_scheduler = float(self.schedule[Scheduler.K_CRIT])
        except (KeyError, ValueError):
            pass

    def _on_plant(self, msg) -> None:
        self.plant = {kv.key: kv.value for kv in msg.values}
        self.plant_level, self.plant_message = level_of(msg), msg.message
        self.last_plant_wall = time.monotonic()

    def _on_diag(self, msg) -> None:
        for st in msg.status:
            values = {kv.key: kv.value for kv in st.values}
            if is_scheduler_status(st.hardware_id):
                try:
                    self.k_crit_scheduler = float(values[Scheduler.K_CRIT])
                except (KeyError, ValueError):
                    pass
            elif Controller.K_PPF in values:
                try:
                    self.k_ppf[st.name] = float(values[Controller.K_PPF])
                except ValueError:
                    pass
            if st.hardware_id == Plant.HARDWARE_ID:
                continue  # the plant's own status comes from plant_status
            level = level_of(st)
            if level >= 1:
                self.faults[st.name] = (level, st.message)
            else:
                self.faults.pop(st.name, None)

    def active_faults(self) -> list[str]:
        out = []
        if self.plant and self.plant_level >= 1:
            out.append(f'{LEVEL_NAMES.get(self.plant_level, "?")} plant: {self.plant_message}')
        for name, (level, message) in sorted(self.faults.items()):
            out.append(f'{LEVEL_NAMES.get(level, "?")} {name}: {message}')
        return out

    def line(self) -> str:
        return format_status(self.plant, list(self.k_ppf.values()), self.k_crit_scheduler,
                             self.active_faults())
