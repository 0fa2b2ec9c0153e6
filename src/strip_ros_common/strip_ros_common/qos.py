"""QoS profiles of the graph, chosen once here.

Control streams (gaps, force commands, truth) are best-effort keep-last with a small
depth: a late sample is worthless, a retransmission only adds latency.  Their deadline
lets a subscriber learn of a dead publisher from DDS even when no sample arrives.
Schedule, status and line data (tension, coil) are reliable and transient-local, so a
late-joining HMI gets the last value at once.
"""

from rclpy.duration import Duration
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy)


def control_stream(depth: int = 2, deadline_s: float | None = 0.05) -> QoSProfile:
    """Best-effort keep-last profile for the 1 kHz control streams."""
    qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                     reliability=ReliabilityPolicy.BEST_EFFORT,
                     durability=DurabilityPolicy.VOLATILE)
    if deadline_s:
        qos.deadline = Duration(seconds=deadline_s)
    return qos


def latched(depth: int = 1) -> QoSProfile:
    """Reliable transient-local profile for state that a late subscriber needs."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


def events(depth: int = 50) -> QoSProfile:
    """Reliable volatile profile for event streams (diagnostics)."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)
