"""ROS domain ids reserved per test, so that parallel runs on one machine never meet.

A random ``ROS_DOMAIN_ID`` alone is not enough when several test runs (two clones, a
benchmark beside CI) share a host: with localhost discovery every process on the host
with the same id joins the same graph.  :func:`reserve_domain` takes an exclusive
``flock`` on a file per id in the system's temporary folder and holds it until
:meth:`Reservation.release` (or the process ends: the kernel drops the lock), trying
the ids in random order.  Fast DDS maps ids 0..232 to UDP ports; 0 is the default and
stays free for users.
"""

from __future__ import annotations

import fcntl
import os
import random
import tempfile
from pathlib import Path

DOMAIN_IDS = range(1, 233)
LOCK_DIR = Path(tempfile.gettempdir()) / 'strip-stabilizer-ros-domains'


class Reservation:
    """One reserved domain id; the lock is held while this object is alive."""

    def __init__(self, domain_id: int, fd: int):
        self.domain_id = domain_id
        self._fd = fd

    def release(self) -> None:
        if self._fd is not None:
            os.close(self._fd)  # closing the descriptor drops the flock
            self._fd = None


def reserve_domain() -> Reservation:
    """Reserve a domain id no other process on this host holds (RuntimeError if none)."""
    LOCK_DIR.mkdir(parents=True, exist_ok=True)
    ids = list(DOMAIN_IDS)
    random.SystemRandom().shuffle(ids)
    for domain_id in ids:
        fd = os.open(LOCK_DIR / f'{domain_id}.lock', os.O_RDWR | os.O_CREAT, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(fd)
            continue
        return Reservation(domain_id, fd)
    raise RuntimeError(f'every ROS domain id {DOMAIN_IDS.start}..{DOMAIN_IDS.stop - 1} is '
                       f'reserved by another process on this host (locks in {LOCK_DIR})')
