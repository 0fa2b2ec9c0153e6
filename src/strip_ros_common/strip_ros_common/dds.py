"""The DDS settings of the line (docs/deploy.md, Security posture): unless the
environment sets them, domain 42 (not ROS's default 0, which every other ROS installation
joins) and automatic discovery on this host only (LOCALHOST).  `strip-line run` gives
them to every process of the line; the project's tools that join a line (`strip-line
param|echo|monitor`, `strip-bag record|play|live`) take the same defaults, so that with
nothing set they find the line.  Plain Python (no rclpy): set before rclpy.init.
"""

from __future__ import annotations

import os

DEFAULT_DOMAIN_ID = 42
DEFAULT_DISCOVERY_RANGE = 'LOCALHOST'


def line_environment(environ, domain_id: int = DEFAULT_DOMAIN_ID,
                     discovery_range: str = DEFAULT_DISCOVERY_RANGE,
                     static_peers=()) -> dict:
    """The variables missing from `environ`: ROS_DOMAIN_ID, ROS_AUTOMATIC_DISCOVERY_RANGE
    and (if peers are given) ROS_STATIC_PEERS; a variable that is set always wins."""
    env = {}
    if 'ROS_DOMAIN_ID' not in environ:
        env['ROS_DOMAIN_ID'] = str(domain_id)
    if 'ROS_AUTOMATIC_DISCOVERY_RANGE' not in environ:
        env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = discovery_range.upper()
    if 'ROS_STATIC_PEERS' not in environ and static_peers:
        env['ROS_STATIC_PEERS'] = ';'.join(static_peers)
    return env


def join_the_line(environ=None, **line) -> dict:
    """Puts the line's defaults into `environ` (os.environ) where it has none; returns
    what it set."""
    environ = os.environ if environ is None else environ
    env = line_environment(environ, **line)
    environ.update(env)
    return env
