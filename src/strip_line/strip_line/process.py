"""A small process manager: start nodes in their own process groups, watch, stop, reap.

Stopping escalates SIGINT -> SIGTERM -> SIGKILL to the child's whole process group
(the ROS wheels re-exec Python once, so a node is a small tree), waiting
``stop_timeout_s`` between steps, and always reaps.

Every child has a class.  A *critical* one (plant, controllers, scheduler, scenario) is
on the control path: its exit is reported to the caller, which handles it fail-safe.  A
*non-critical* one (recorder, bridges, monitors) is supervised here: when it dies it is
restarted after a back-off (:class:`RestartPolicy`) and each loss and restart is kept as
a :class:`SupervisionEvent` for the caller to report; the control path never waits on it.
"""

from __future__ import annotations

import os
import signal
import subprocess
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

CRITICAL, NON_CRITICAL = 'critical', 'non_critical'
PROCESS_CLASSES = (CRITICAL, NON_CRITICAL)
EXIT_CONFIGURATION = 2
"""The project's exit code for bad usage or configuration (a port already taken, a bad
certificate): a restart would fail the same way, so such a process is not restarted."""


@dataclass(frozen=True)
class RestartPolicy:
    """Exponential back-off of the restarts of a non-critical process.

    The n-th restart in a row waits ``initial_s * factor**(n-1)`` [s], at most ``max_s``;
    a process that ran ``stable_s`` [s] since its last start counts as healthy again (the
    next loss waits ``initial_s``).
    """

    initial_s: float = 0.5
    factor: float = 2.0
    max_s: float = 30.0
    stable_s: float = 60.0

    def delay_s(self, failures_in_row: int) -> float:
        return min(self.max_s, self.initial_s * self.factor ** max(0, failures_in_row - 1))


@dataclass
class SupervisionEvent:
    """A loss or restart of a non-critical child (wall time, monotonic seconds)."""

    time_s: float
    name: str
    kind: str  # 'lost' | 'restarted' | 'restart_failed'
    text: str


@dataclass
class Child:
    """One managed process: its node name, command line and log file."""

    name: str
    argv: list
    log_path: Path
    env: dict | None = None
    ready_line: str | None = None  # wait for this text on stdout before going on
    proc: subprocess.Popen | None = None
    ready: threading.Event = field(default_factory=threading.Event)
    expected_exit: bool = False
    process_class: str = CRITICAL
    restart_argv: object = None  # a restart's command line, or child -> it (None: argv)
    restarts: int = 0
    started_s: float | None = None  # monotonic time of the last start
    lost_s: float | None = None  # monotonic time the current loss was noticed
    restart_due_s: float | None = None
    failures_in_row: int = 0
    last_exit: int | None = None
    given_up: bool = False  # exited with EXIT_CONFIGURATION: not restarted
    _log: object = None
    _reader: threading.Thread | None = None

    @property
    def pid(self) -> int | None:
        return self.proc.pid if self.proc else None

    @property
    def critical(self) -> bool:
        return self.process_class == CRITICAL

    def start(self, argv=None) -> None:
        self.log_path.parent.mkdir(parents=True, exist_ok=True)
        if self._log is None:
            self._log = open(self.log_path, 'ab', buffering=0)
        self.ready.clear()
        self.started_s = time.monotonic()
        self.proc = subprocess.Popen(argv or self.argv, env=self.env, stdin=subprocess.DEVNULL,
                                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                     start_new_session=True)
        self._reader = threading.Thread(target=self._pump, name=f'log-{self.name}',
                                        daemon=True)
        self._reader.start()
        if self.ready_line is None:
            self.ready.set()

    def _pump(self) -> None:
        proc, log = self.proc, self._log
        for line in iter(proc.stdout.readline, b''):
            log.write(line)
            if self.ready_line and self.ready_line.encode() in line:
                self.ready.set()
        proc.stdout.close()

    def poll(self) -> int | None:
        return None if self.proc is None else self.proc.poll()

    def signal_group(self, sig) -> None:
        if self.proc is None or self.proc.poll() is not None:
            return
        try:
            os.killpg(self.proc.pid, sig)
        except ProcessLookupError:
            pass

    def tail(self, n: int = 5) -> list[str]:
        """Last lines of the log (for error reports)."""
        try:
            lines = self.log_path.read_bytes().decode(errors='replace').splitlines()
        except OSError:
            return []
        return lines[-n:]

    def close(self) -> None:
        if self._reader is not None:
            self._reader.join(timeout=2.0)
        if self._log is not None:
            self._log.close()
            self._log = None


class ProcessManager:
    """Start children, report the critical ones that exit, restart the non-critical ones,
    stop them all in reverse order.

    Args:
        stop_timeout_s: wait between SIGINT, SIGTERM and SIGKILL when stopping [s].
        restart_policy: back-off of non-critical restarts; None: they are not restarted
            (reported by :meth:`exited` like a critical child).
    """

    def __init__(self, stop_timeout_s: float = 5.0, restart_policy: RestartPolicy | None = None):
        self.children: list[Child] = []
        self.stop_timeout_s = float(stop_timeout_s)
        self.restart_policy = restart_policy
        self.events: list[SupervisionEvent] = []

    def start(self, child: Child, ready_timeout_s: float | None = None) -> None:
        self.children.append(child)
        child.start()
        if ready_timeout_s is not None and child.ready_line is not None:
            deadline = time.monotonic() + ready_timeout_s
            while not child.ready.wait(0.05):
                if child.poll() is not None:
                    raise RuntimeError(f'{child.name} exited with code {child.poll()} while '
                                       'starting')
                if time.monotonic() > deadline:
                    raise RuntimeError(f'{child.name} did not report ready within '
                                       f'{ready_timeout_s:g} s')

    def exited(self) -> list[Child]:
        """Children that have exited and were not expected to (without the supervised
        non-critical ones, which :meth:`supervise` restarts)."""
        return [c for c in self.children if c.poll() is not None and not c.expected_exit
                and not self._supervised(c)]

    def _supervised(self, child: Child) -> bool:
        return not child.critical and self.restart_policy is not None

    def supervise(self, now: float | None = None) -> list[SupervisionEvent]:
        """Notices lost non-critical children and restarts those whose back-off has run
        out; returns the new events (also appended to ``events``).  Never blocks."""
        now = time.monotonic() if now is None else now
        new = []
        policy = self.restart_policy
        for c in self.children:
            if not self._supervised(c) or c.expected_exit or c.proc is None or c.given_up:
                continue
            code = c.poll()
            if code == EXIT_CONFIGURATION and c.lost_s is None:
                c.given_up, c.last_exit = True, code
                new.append(SupervisionEvent(now, c.name, 'given_up', (
                    f'{c.name} (pid {c.pid}) exited with code {code} (bad usage or '
                    'configuration, e.g. its port is taken) after '
                    f'{now - (c.started_s or now):.1f} s: not restarted, a restart would '
                    'fail the same way; the line goes on without it')))
            elif code is not None and c.lost_s is None:
                ran_s = now - (c.started_s or now)
                c.failures_in_row = 1 if ran_s >= policy.stable_s else c.failures_in_row + 1
                c.last_exit, c.lost_s = code, now
                c.restart_due_s = now + policy.delay_s(c.failures_in_row)
                try:  # what is left of its process group (a re-exec'd interpreter)
                    os.killpg(c.proc.pid, signal.SIGKILL)
                except (ProcessLookupError, PermissionError):
                    pass
                new.append(SupervisionEvent(now, c.name, 'lost', (
                    f'{c.name} (pid {c.pid}) exited with code {code} after {ran_s:.1f} s; '
                    f'restart {c.restarts + 1} in {c.restart_due_s - now:.1f} s')))
            elif c.lost_s is not None and now >= c.restart_due_s:
                if c._reader is not None:
                    c._reader.join(timeout=1.0)
                argv = c.restart_argv(c) if callable(c.restart_argv) else c.restart_argv
                try:
                    c.start(argv)
                except OSError as exc:
                    c.failures_in_row += 1
                    c.restart_due_s = now + policy.delay_s(c.failures_in_row)
                    new.append(SupervisionEvent(now, c.name, 'restart_failed',
                                                f'{c.name} could not be restarted: {exc}'))
                    continue
                c.restarts += 1
                down_s = now - c.lost_s
                c.lost_s = c.restart_due_s = None
                new.append(SupervisionEvent(now, c.name, 'restarted', (
                    f'{c.name} restarted (pid {c.pid}, restart {c.restarts}) after '
                    f'{down_s:.1f} s down')))
        self.events.extend(new)
        return new

    def down(self) -> list[Child]:
        """Supervised children lost and waiting for their restart."""
        return [c for c in self.children if c.lost_s is not None]

    def stop_all(self, last=(), last_timeout_s: float | None = None) -> dict:
        """SIGINT, then SIGTERM, then SIGKILL every live child; reap all; return codes.

        Children named in `last` are stopped only after the others have exited (the
        recorder: it then drains what it has not yet written while nothing else runs),
        waiting `last_timeout_s` [s] (default ``stop_timeout_s``) between the signals.
        """
        first = [c for c in reversed(self.children) if c.name not in last]
        self._escalate(first, self.stop_timeout_s)
        self._escalate([c for c in reversed(self.children) if c.name in last],
                       self.stop_timeout_s if last_timeout_s is None else last_timeout_s)
        return self._reap()

    def _escalate(self, children, timeout_s: float) -> None:
        live = [c for c in children if c.poll() is None]
        if not live:
            return
        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
            for c in live:
                c.signal_group(sig)
            deadline = time.monotonic() + (timeout_s if sig != signal.SIGKILL else 5.0)
            while time.monotonic() < deadline and any(c.poll() is None for c in live):
                time.sleep(0.02)
            live = [c for c in live if c.poll() is None]
            if not live:
                break

    def _reap(self) -> dict:
        codes = {}
        for c in self.children:
            if c.proc is not None:
                try:
                    c.proc.wait(timeout=5.0)
                except subprocess.TimeoutExpired:
                    pass
                # stray grandchildren of the group
                try:
                    os.killpg(c.proc.pid, signal.SIGKILL)
                except (ProcessLookupError, PermissionError):
                    pass
                codes[c.name] = c.proc.returncode
            c.close()
        return codes
