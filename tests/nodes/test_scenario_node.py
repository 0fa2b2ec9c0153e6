"""strip_scenario in-process: command events call the controllers' services in order,
and a command nobody answers is counted as rejected (exit code 3 with fail_on_rejected)."""

import time

import pytest
import rclpy
from rclpy.experimental import EventsExecutor
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock

from strip_ros_common import topics

pytestmark = pytest.mark.ros

SCENARIO = """name: commands
duration_s: 1.0
events:
  - {at_s: 0.2, command: {controllers: {set_vibration_control: false,
                                        set_flatness_control: false}}, log: 'control off'}
  - {at_s: 0.4, command: {controllers: [reset_faults], /nobody: [reset_guard]}}
  - {at_s: 0.6, command: {controllers: {set_flatness_control: true}}}
"""


def test_command_events_call_the_services_in_order(rclpy_context, tmp_path):
    from strip_line.scenario_node import ScenarioNode
    from strip_ppf_controller.node import PpfControllerNode
    path = tmp_path / 'commands.yaml'
    path.write_text(SCENARIO)
    controller = PpfControllerNode(context=rclpy_context)
    scenario = ScenarioNode(context=rclpy_context, parameter_overrides=[
        Parameter('scenario_file', value=str(path)), Parameter('use_sim_time', value=True),
        Parameter('targets.controllers', value=['/strip_ppf_controller']),
        Parameter('targets.scheduler', value=''), Parameter('service_timeout_s', value=1.0),
        Parameter('publish_tension', value=False)])
    probe = rclpy.create_node('clock_probe', context=rclpy_context)
    clock = probe.create_publisher(Clock, topics.CLOCK, 10)
    ex = EventsExecutor(context=rclpy_context)
    for node in (controller, scenario, probe):
        ex.add_node(node)
    try:
        deadline = time.monotonic() + 30.0
        t = 0.0
        while not scenario.done and time.monotonic() < deadline:
            t = min(t + 0.01, 1.2)
            msg = Clock()
            msg.clock = rclpy.time.Time(seconds=t).to_msg()
            clock.publish(msg)
            for _ in range(5):
                ex.spin_once(timeout_sec=0.005)
            scenario.tick()
        assert scenario.done, 'the scenario did not finish'
        c = controller.channels[0].controller
        assert not c.vibration_on and c.flatness_on  # off, off, then flatness on again
        assert scenario.rejected == 1  # /nobody offers no reset_guard
        assert scenario.commands.rejected == 1 and not scenario.commands
    finally:
        ex.shutdown()
        for node in (controller, scenario, probe):
            node.destroy_node()


def test_scenario_parameters_come_from_the_schema(rclpy_context, tmp_path):
    from strip_line.scenario_node import ScenarioNode
    path = tmp_path / 's.yaml'
    path.write_text('duration_s: 1.0\n')
    from rclpy.exceptions import ParameterException
    # the descriptor's range refuses it at declaration (main: one line, exit status 2)
    with pytest.raises(ParameterException, match='tension_period_s'):
        ScenarioNode(context=rclpy_context, parameter_overrides=[
            Parameter('scenario_file', value=str(path)),
            Parameter('tension_period_s', value=0.0)])
    node = ScenarioNode(context=rclpy_context, parameter_overrides=[
        Parameter('scenario_file', value=str(path))])
    try:
        d = node.describe_parameter('service_timeout_s')
        assert d.read_only and '[s]' in d.description
        assert d.floating_point_range[0].from_value == 0.1
    finally:
        node.destroy_node()
