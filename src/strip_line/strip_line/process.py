"""A small process manager: start nodes in their own process groups, watch, stop, reap.

Stopping escalates SIGINT -> SIGTERM -> SIGKILL to the child's whole process group
(the ROS wheels re-exec Python once, so a node is a small tree), waiting
``stop_timeout_s`` between steps, and always reaps.
"""

from __future__ import annotations

import os
import signal
import subprocess
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path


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
    _log: object = None
    _reader: threading.Thread | None = None

    @property
    def pid(self) -> int | None:
        return self.proc.pid if self.proc else None

    def start(self) -> None:
        self.log_path.parent.mkdir(parents=True, exist_ok=True)
        self._log = open(self.log_path, 'ab', buffering=0)
        self.proc = subprocess.Popen(self.argv, env=self.env, stdin=subprocess.DEVNULL,
                                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                     start_new_session=True)
        self._reader = threading.Thread(target=self._pump, name=f'log-{self.name}',
                                        daemon=True)
        self._reader.start()
        if self.ready_line is None:
            self.ready.set()

    def _pump(self) -> None:
        for line in iter(self.proc.stdout.readline, b''):
            self._log.write(line)
            if self.ready_line and self.ready_line.encode() in line:
                self.ready.set()
        self.proc.stdout.close()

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
    """Start children, report the first one that exits, stop them all in reverse order."""

    def __init__(self, stop_timeout_s: float = 5.0):
        self.children: list[Child] = []
        self.stop_timeout_s = float(stop_timeout_s)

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
        """Children that have exited and were not expected to."""
        return [c for c in self.children if c.poll() is not None and not c.expected_exit]

    def stop_all(self, last=()) -> dict:
        """SIGINT, then SIGTERM, then SIGKILL every live child; reap all; return codes.

        Children named in `last` are stopped only after the others have exited (the
        recorder: it then drains what it has not yet written while nothing else runs).
        """
        first = [c for c in reversed(self.children) if c.name not in last]
        self._escalate(first)
        self._escalate([c for c in reversed(self.children) if c.name in last])
        return self._reap()

    def _escalate(self, children) -> None:
        live = [c for c in children if c.poll() is None]
        if not live:
            return
        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
            for c in live:
                c.signal_group(sig)
            deadline = time.monotonic() + (self.stop_timeout_s if sig != signal.SIGKILL
                                           else 5.0)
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
