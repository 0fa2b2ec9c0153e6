"""strip_ros_common.params.declare_schema on a live rclpy node: descriptors, refusals."""

import pytest
import rclpy
from rcl_interfaces.msg import ParameterType
from rclpy.parameter import Parameter
from strip_model import quantities
from strip_model.schema import Param, Rule, Schema

from strip_ros_common.params import declare_schema

pytestmark = pytest.mark.ros

SCHEMA = Schema('demo', (
    Param('gain_n_per_m', 2000.0, 'a gain', unit='N/m', low=0.0, high=5e4),
    Param('limit_n', 180.0, 'a limit', unit='N', low=0.0, high=1000.0, low_open=True),
    Param('mode', 'ideal', 'a choice', choices=('ideal', 'electromagnet')),
    Param('offsets_m', [0.0] * 3, 'offsets', unit='m', low=-0.01, high=0.01, length=3),
    Param('low_m', 0.0, 'low', unit='m', low=0.0, high=1.0),
    Param('high_m', 0.5, 'high', unit='m', low=0.0, high=1.0),
    Param('period_s', 1.0, 'set at start', unit='s', low=0.1, high=10.0, read_only=True),
), rules=(Rule(('low_m', 'high_m'), 'low_m < high_m', quantities.ordered('low_m', 'high_m')),))


def test_declare_schema_descriptors_and_validation_on_set(rclpy_context):
    node = rclpy.create_node('schema_demo', context=rclpy_context,
                             parameter_overrides=[Parameter('limit_n', value=100.0)])
    try:
        params = declare_schema(node, SCHEMA)
        assert params['limit_n'] == 100.0 and params['mode'] == 'ideal'
        d = node.describe_parameter('gain_n_per_m')
        assert d.type == ParameterType.PARAMETER_DOUBLE and '[N/m]' in d.description
        assert (d.floating_point_range[0].from_value, d.floating_point_range[0].to_value) == \
            (0.0, 5e4)
        assert node.describe_parameter('period_s').read_only
        assert 'electromagnet' in node.describe_parameter('mode').additional_constraints
        seen = []
        params.on_change(seen.append)
        for bad, words in ((Parameter('limit_n', value=0.0), '(0, 1000] N'),
                           (Parameter('mode', value='magic'), 'must be one of'),
                           (Parameter('offsets_m', value=[0.0, 0.02, 0.0]), 'offsets_m[1]'),
                           (Parameter('low_m', value=0.9), 'low_m < high_m')):
            result = node.set_parameters([bad])[0]
            assert not result.successful and words in result.reason, result.reason
        assert seen == [] and params['low_m'] == 0.0
        # the rule is checked on the whole set: low 0.9 is fine together with high 0.95
        assert node.set_parameters_atomically([Parameter('low_m', value=0.9),
                                               Parameter('high_m', value=0.95)]).successful
        assert params['low_m'] == 0.9 and params['high_m'] == 0.95
        assert seen == [{'low_m': 0.9, 'high_m': 0.95}]
        assert not node.set_parameters([Parameter('period_s', value=2.0)])[0].successful
    finally:
        node.destroy_node()


def test_declare_schema_refuses_a_bad_start_value(rclpy_context):
    node = rclpy.create_node('schema_demo_bad', context=rclpy_context,
                             parameter_overrides=[Parameter('low_m', value=0.8)])
    try:
        with pytest.raises(ValueError, match='low_m .* must be below high_m'):
            declare_schema(node, SCHEMA)
    finally:
        node.destroy_node()
