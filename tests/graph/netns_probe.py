"""A probe for another network namespace (run with `ip netns exec NS python netns_probe.py
SECONDS`): prints one JSON line per plant status and per /diagnostics status, and at the
end the nodes and topics it saw.  Its domain and discovery come from the environment."""

import json
import sys
import time

import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus

from strip_ros_common import qos, topics


def _level(status) -> int:
    return status.level[0] if isinstance(status.level, bytes) else int(status.level)


def main() -> int:
    seconds = float(sys.argv[1])
    rclpy.init()
    node = rclpy.create_node('netns_probe')

    def emit(**record):
        print(json.dumps(dict(record, wall=time.time())), flush=True)

    def on_plant(msg):
        values = {kv.key: kv.value for kv in msg.values}
        emit(kind='plant', level=_level(msg), message=msg.message,
             sim_time_s=float(values.get('sim_time_s', 'nan')),
             loops_closed_pct=float(values.get('loops_closed_pct', 'nan')),
             timed_out=values.get('timed_out_channels'), dead=values.get('dead_channels'))

    def on_diag(msg):
        for st in msg.status:
            emit(kind='diag', name=st.name, level=_level(st), message=st.message)

    node.create_subscription(DiagnosticStatus, topics.PLANT_STATUS, on_plant, qos.latched())
    node.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, on_diag, qos.events())
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.05)
    me = node.get_fully_qualified_name()
    nodes = sorted(f'{ns.rstrip("/")}/{n}' for n, ns in node.get_node_names_and_namespaces())
    emit(kind='graph', nodes=[n for n in nodes if n != me],
         topics=sorted(t for t, _ in node.get_topic_names_and_types()))
    node.destroy_node()
    rclpy.shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
