"""The recorder node in-process: named recordings started and stopped by operator command,
through its own services and through the OPC UA bridge's RosSide (StartRecording,
StopRecording)."""

import asyncio
import threading
import time

import pytest

pytestmark = pytest.mark.ros

rclpy = pytest.importorskip('rclpy')


@pytest.fixture
def recorder_line(rclpy_context, tmp_path):
    """A Recorder of /strip/gaps (published at ~200 Hz) and an OPC UA RosSide, spun in a
    thread; yields (recorder, ros_side, bag folder)."""
    from rclpy.executors import MultiThreadedExecutor
    from sensor_msgs.msg import JointState
    from strip_bag.bagwriter import BagWriter, NamedRecordings, QueuedBagWriter
    from strip_bag.record import Recorder
    from strip_opcua.node import PARAMETERS, RosSide

    from strip_ros_common import qos, topics
    from strip_ros_common.params import descriptor
    folder = tmp_path / 'session'
    writer = QueuedBagWriter(BagWriter(folder), named=NamedRecordings(folder / 'named'))
    recorder = Recorder(writer, topics=[topics.GAPS], discovery_period_s=0.1,
                        context=rclpy_context)
    source = rclpy.create_node('gap_source', context=rclpy_context)
    pub = source.create_publisher(JointState, topics.GAPS, qos.control_stream())

    published = []

    def publish():
        msg = JointState(name=[f'gap_{i}' for i in range(1, 6)], position=[0.015] * 5)
        msg.header.stamp = source.get_clock().now().to_msg()
        pub.publish(msg)
        published.append(time.time_ns())

    source.create_timer(0.005, publish)
    side_node = rclpy.create_node('strip_opcua', context=rclpy_context)
    for name, (default, text) in PARAMETERS.items():
        side_node.declare_parameter(name, default, descriptor(name, default, text))
    side = RosSide(side_node)
    executor = MultiThreadedExecutor(num_threads=3, context=rclpy_context)
    for node in (recorder, source, side_node):
        executor.add_node(node)
    running = threading.Event()
    running.set()

    def spin():
        while running.is_set():
            executor.spin_once(timeout_sec=0.05)

    thread = threading.Thread(target=spin, daemon=True)
    thread.start()
    try:
        yield recorder, side, folder, published
    finally:
        running.clear()
        thread.join(5.0)
        executor.shutdown()
        for node in (recorder, source, side_node):
            node.destroy_node()
        writer.close()


def test_named_recording_by_operator_command_and_over_opcua(recorder_line):
    from strip_bag.bagreader import iter_bag, open_bag
    from strip_opcua.server import CommandError
    recorder, side, folder, published = recorder_line
    deadline = time.monotonic() + 30.0
    while recorder.writer.received < 20:  # the recorder hears the gaps
        assert time.monotonic() < deadline, 'no gap samples recorded'
        time.sleep(0.05)

    def call(*args):
        return asyncio.run(side.call(*args))

    with pytest.raises(CommandError) as refused:
        call('StopRecording')
    assert refused.value.code == 'BadInvalidState' and 'no named recording' in str(
        refused.value)
    with pytest.raises(CommandError) as refused:
        call('StartRecording', 'coil 4711')  # a blank: not a plain folder name
    assert 'plain folder name' in str(refused.value)
    t_asked = time.time_ns()
    assert 'started' in call('StartRecording', 'coil_4711')
    t_start = time.time_ns()  # open by now
    with pytest.raises(CommandError, match='is open'):
        call('StartRecording', 'another')
    time.sleep(1.0)
    t_stop = time.time_ns()  # still open until the call
    text = call('StopRecording')
    assert "'coil_4711' stopped" in text, text
    named = folder / 'named' / 'coil_4711'
    stamps = [m.log_time for m in iter_bag(open_bag(named))]
    # what was published while it was open (a loaded machine publishes fewer than the
    # timer's 200 Hz), received within that span; every one best effort in one process
    sent = [t for t in published if t_start <= t <= t_stop]
    assert len(sent) >= 5, len(sent)
    assert len(stamps) >= len(sent) - 2, (len(stamps), len(sent))  # one in flight at most
    # nothing from long before the start (a message still queued in the writer may be)
    assert t_asked - 5 * 10**8 <= stamps[0] and stamps[-1] <= time.time_ns()
    assert (named / 'metadata.yaml').is_file()
