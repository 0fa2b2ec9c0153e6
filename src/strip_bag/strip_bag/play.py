"""`strip-bag play`: republishes a recording with its original timing (scaled by the rate).

Messages are sent as the recorded CDR bytes, in receive-time order, each at
start + (log_time - first_log_time) / rate of the monotonic clock; a late message is sent
at once (no skipping), so a stall delays but never drops.  The publishers take the QoS the
recorded publishers offered (reliability and durability; keep-last depth at least 100).
With --clock, /clock carries the recorded time at --clock-rate Hz, for use_sim_time nodes.
"""

import heapq
import sys
import time

import rclpy
import yaml
from rclpy.executors import ExternalShutdownException
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from strip_bag.bagreader import Bag, BagError, describe_damage, iter_bag
from strip_bag.record import message_class

SKIP_BY_DEFAULT = ('/parameter_events', '/rosout')
"""Not republished unless asked for with --topics: they describe the recorded session's
nodes and would confuse the live ones."""


def publisher_qos(profiles: list) -> QoSProfile:
    """The replay QoS from the recorded offered profiles (rosbag2 v9 dicts)."""
    reliable = bool(profiles) and all(p.get('reliability') == 'reliable' for p in profiles)
    latched = bool(profiles) and all(p.get('durability') == 'transient_local'
                                     for p in profiles)
    depth = max([int(p.get('depth', 0) or 0) for p in profiles] + [100])
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=depth,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)


def _load(bag: Bag, topics):
    """Messages of the bag sorted by log time, and the channel info of each topic."""
    reports, contents = [], []
    messages = [m for m in iter_bag(bag, topics, reports, contents)]
    damage = describe_damage(reports)
    if damage:
        print(f'strip-bag: warning: {damage}', file=sys.stderr)
    qos = {}
    for c in contents:
        for channel in c.channels.values():
            try:
                profiles = yaml.safe_load(channel.metadata.get('offered_qos_profiles', '')
                                          or '[]') or []
            except yaml.YAMLError:
                profiles = []
            qos.setdefault(channel.topic, profiles if isinstance(profiles, list) else [])
    order = sorted(range(len(messages)), key=lambda i: messages[i].log_time)
    return [messages[i] for i in order], qos


def play(bag: Bag, rate=1.0, topics=None, loop=False, clock=False, clock_rate_hz=100.0,
         start_delay_s=0.5) -> int:
    """Plays the bag until its end (or forever with loop); returns the exit code."""
    if rate <= 0:
        raise BagError('--rate must be > 0')
    messages, qos = _load(bag, set(topics) if topics else None)
    if topics is None:
        messages = [m for m in messages if m.topic not in SKIP_BY_DEFAULT]
    if clock:
        messages = [m for m in messages if m.topic != '/clock']
    if not messages:
        raise BagError(f'{bag.path}: no message to play'
                       + (f' on {", ".join(topics)}' if topics else ''))
    rclpy.init()
    node = rclpy.create_node('strip_bag_player')
    try:
        publishers = {}
        for m in messages:
            if (m.topic, m.type) not in publishers:
                try:
                    cls = message_class(m.type)
                except (ImportError, AttributeError, ValueError, LookupError):
                    node.get_logger().warning(f'cannot play {m.topic}: unknown type {m.type}')
                    publishers[(m.topic, m.type)] = None
                    continue
                publishers[(m.topic, m.type)] = node.create_publisher(
                    cls, m.topic, publisher_qos(qos.get(m.topic, [])))
        clock_pub = None
        if clock:
            from rosgraph_msgs.msg import Clock
            clock_pub = node.create_publisher(Clock, '/clock', 10)
        deadline = time.monotonic() + start_delay_s
        while time.monotonic() < deadline:
            time.sleep(0.01)
        node.get_logger().info(f'playing {len(messages)} messages at rate {rate}')
        while True:
            _play_once(messages, publishers, rate, clock_pub, clock_rate_hz)
            if not loop:
                break
        # let reliable samples reach their subscribers before the publishers go away
        deadline = time.monotonic() + 0.3
        while time.monotonic() < deadline:
            time.sleep(0.01)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


def _play_once(messages, publishers, rate, clock_pub, clock_rate_hz):
    t_first = messages[0].log_time
    start = time.monotonic()
    clock_period_ns = int(1e9 / clock_rate_hz) if clock_pub is not None else 0
    # /clock ticks merged with the messages into one time line of recorded ns
    ticks = []
    if clock_pub is not None:
        ticks = list(range(t_first, messages[-1].log_time + clock_period_ns, clock_period_ns))
        heapq.heapify(ticks)
    i = 0
    while i < len(messages) or ticks:
        next_msg = messages[i].log_time if i < len(messages) else None
        is_tick = ticks and (next_msg is None or ticks[0] <= next_msg)
        t_rec = ticks[0] if is_tick else next_msg
        due = start + (t_rec - t_first) * 1e-9 / rate
        delay = due - time.monotonic()
        if delay > 0:
            time.sleep(delay)
        if is_tick:
            t = heapq.heappop(ticks)
            msg = clock_pub.msg_type()
            msg.clock.sec, msg.clock.nanosec = divmod(t, 10**9)
            clock_pub.publish(msg)
            continue
        m = messages[i]
        i += 1
        pub = publishers.get((m.topic, m.type))
        if pub is not None:
            pub.publish(m.data)
