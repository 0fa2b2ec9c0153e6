"""Diagnostics aggregation, NAMUR NE 107 health and the alarm table (ROS-free).

Follows diagnostic_aggregator's conventions (that package has no wheel): every status
of /diagnostics is filed under a path by the first group whose prefix its name starts
with (``/strip_line/controllers/strip_ppf_controller: channel 1``); each group gets a
status of its own whose level is the highest of its items; an item not reported for
``stale_after_s`` turns STALE (level 3); a group with some (not all) items stale is
ERROR, one with all items stale is STALE; the top-level state follows the same rule over
all items.  A change of any item or group to ERROR asks for publication at once.

Health (NAMUR NE 107, DI companion DeviceHealthEnumeration) is derived from a status:

=====================  ======  ==================================================
health                 value   when
=====================  ======  ==================================================
NORMAL                 0       level OK
FAILURE                1       level ERROR or STALE (fault, or no report: lost link)
CHECK_FUNCTION         2       WARN while not (yet) controlling: waiting for data,
                               switched off by the operator
OFF_SPEC               3       WARN because the process runs outside its range:
                               output saturated, tension or gap out of range
MAINTENANCE_REQUIRED   4       any other WARN (rejected samples, late loops, ...)
=====================  ======  ==================================================

Alarms (ISA-18.2 states): a source at WARN or ERROR raises an alarm that stays listed
until it is both inactive (the source is OK again) and acknowledged; a rise from WARN to
ERROR makes an acknowledged alarm unacknowledged again.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

OK, WARN, ERROR, STALE = 0, 1, 2, 3
LEVEL_NAMES = {OK: 'OK', WARN: 'Warning', ERROR: 'Error', STALE: 'Stale'}

NORMAL, FAILURE, CHECK_FUNCTION, OFF_SPEC, MAINTENANCE_REQUIRED = 0, 1, 2, 3, 4
HEALTH_NAMES = {NORMAL: 'NORMAL', FAILURE: 'FAILURE', CHECK_FUNCTION: 'CHECK_FUNCTION',
                OFF_SPEC: 'OFF_SPEC', MAINTENANCE_REQUIRED: 'MAINTENANCE_REQUIRED'}

_CHECK_WORDS = ('waiting', 'switched off', 'control off', 'no gap sample received yet',
                'starting')
_OFF_SPEC_WORDS = ('saturat', 'out of range', 'outside', 'above', 'below', 'rejected tension')

DEFAULT_GROUPS = (
    ('/strip_line/controllers', 'strip_ppf_controller'),
    ('/strip_line/plant', 'strip_sim'),
    ('/strip_line/scheduler', 'gain_scheduler'),
    ('/strip_line/recorder', 'strip_bag'),
    ('/strip_line/status', 'strip_status'),
    ('/strip_line/opcua', 'strip_opcua'),
)
OTHER_GROUP = '/strip_line/other'


def health(level: int, message: str = '') -> int:
    """NE 107 health of one status (see the module docstring)."""
    if level == OK:
        return NORMAL
    if level in (ERROR, STALE):
        return FAILURE
    text = message.lower()
    if any(w in text for w in _CHECK_WORDS):
        return CHECK_FUNCTION
    if any(w in text for w in _OFF_SPEC_WORDS):
        return OFF_SPEC
    return MAINTENANCE_REQUIRED


def combine(levels) -> int:
    """Group level: the highest; some items stale -> ERROR, all stale -> STALE."""
    levels = list(levels)
    if not levels:
        return STALE
    if all(lv == STALE for lv in levels):
        return STALE
    if any(lv == STALE for lv in levels):
        return ERROR
    return max(levels)


@dataclass
class Item:
    """One reported status as the aggregator keeps it."""

    name: str
    path: str
    level: int
    message: str
    hardware_id: str
    values: dict
    reported_s: float
    stale: bool = False

    @property
    def effective_level(self) -> int:
        return STALE if self.stale else self.level

    @property
    def effective_message(self) -> str:
        return f'stale: no report ({self.message})' if self.stale else self.message


@dataclass(frozen=True)
class GroupStatus:
    path: str
    level: int
    message: str
    items: tuple  # item paths


class Aggregator:
    """Files statuses under paths, judges staleness, summarises groups and the top level."""

    def __init__(self, groups=DEFAULT_GROUPS, stale_after_s: float = 5.0,
                 other_group: str = OTHER_GROUP):
        if not (math.isfinite(stale_after_s) and stale_after_s > 0):
            raise ValueError(f'stale_after_s must be positive, got {stale_after_s!r}')
        self.groups = tuple(groups)
        self.other_group = other_group
        self.stale_after_s = float(stale_after_s)
        self.items: dict[str, Item] = {}
        self._levels: dict[str, int] = {}

    def path_of(self, name: str) -> str:
        for group, prefix in self.groups:
            if name.startswith(prefix):
                return f'{group}/{name}'
        return f'{self.other_group}/{name}'

    def update(self, name: str, level: int, message: str, hardware_id: str, values: dict,
               now_s: float) -> None:
        """One status of /diagnostics received at now_s [s]."""
        self.items[name] = Item(name=name, path=self.path_of(name), level=int(level),
                                message=message, hardware_id=hardware_id,
                                values=dict(values), reported_s=now_s)

    def refresh(self, now_s: float) -> bool:
        """Judge staleness at now_s; True when an item, a group or the top level changed
        to ERROR since the last call (publish at once)."""
        for item in self.items.values():
            item.stale = now_s - item.reported_s > self.stale_after_s
        levels = {item.path: item.effective_level for item in self.items.values()}
        levels.update({g.path: g.level for g in self.group_statuses()})
        levels['/'] = self.toplevel_level()
        became_error = any(lv == ERROR and self._levels.get(path) != ERROR
                           for path, lv in levels.items())
        self._levels = levels
        return became_error

    def group_statuses(self) -> list[GroupStatus]:
        by_group: dict[str, list[Item]] = {}
        for item in self.items.values():
            by_group.setdefault(item.path.rsplit('/', 1)[0], []).append(item)
        out = []
        for path in sorted(by_group):
            items = sorted(by_group[path], key=lambda i: i.path)
            level = combine(i.effective_level for i in items)
            worst = [i for i in items if i.effective_level == max(
                i.effective_level for i in items)]
            message = LEVEL_NAMES[level] if level == OK else \
                f'{LEVEL_NAMES[level]}: ' + '; '.join(
                    f'{i.name}: {i.effective_message}' for i in worst)
            out.append(GroupStatus(path, level, message, tuple(i.path for i in items)))
        return out

    def toplevel_level(self) -> int:
        return combine(i.effective_level for i in self.items.values())

    def health_of(self, name: str) -> int:
        item = self.items.get(name)
        if item is None:
            return FAILURE
        return health(item.effective_level, item.effective_message)


@dataclass
class Alarm:
    """One alarm (ISA-18.2): source status name, severity = diagnostic level."""

    source: str
    severity: int
    message: str
    active: bool
    acknowledged: bool
    raised_s: float
    changed_s: float

    @property
    def state(self) -> str:
        if self.active:
            return 'active, acknowledged' if self.acknowledged else 'active, unacknowledged'
        return 'cleared, unacknowledged'


@dataclass
class AlarmTable:
    """Alarms raised from the aggregated statuses; acknowledged by the operator."""

    alarms: dict = field(default_factory=dict)

    def update(self, source: str, level: int, message: str, now_s: float) -> None:
        """The source's level and message at now_s (WARN, ERROR or STALE raise)."""
        alarm = self.alarms.get(source)
        if level >= WARN:
            if alarm is None:
                self.alarms[source] = Alarm(source, level, message, True, False, now_s, now_s)
                return
            if level > alarm.severity or not alarm.active:
                alarm.acknowledged = False
                alarm.raised_s = now_s if not alarm.active else alarm.raised_s
            if level != alarm.severity or message != alarm.message or not alarm.active:
                alarm.changed_s = now_s
            alarm.active, alarm.severity, alarm.message = True, level, message
        elif alarm is not None and alarm.active:
            alarm.active = False
            alarm.changed_s = now_s
            if alarm.acknowledged:
                del self.alarms[source]

    def acknowledge(self, now_s: float) -> int:
        """Acknowledge every unacknowledged alarm; the number acknowledged."""
        count = 0
        for source in list(self.alarms):
            alarm = self.alarms[source]
            if alarm.acknowledged:
                continue
            count += 1
            alarm.acknowledged = True
            alarm.changed_s = now_s
            if not alarm.active:
                del self.alarms[source]
        return count

    def listed(self) -> list[Alarm]:
        return sorted(self.alarms.values(), key=lambda a: (-a.severity, a.raised_s, a.source))
