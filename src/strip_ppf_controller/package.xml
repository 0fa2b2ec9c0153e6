<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>strip_ppf_controller</name>
  <version>0.1.0</version>
  <description>Decentralized PPF vibration control and integral flatness control of the strip, one channel per actuator pair (Jung et al., ISIJ Int. 53(5), 2013, eqs. 64-66).</description>
  <maintainer email="dev@strip-stabilizer.invalid">Strip stabilizer developers</maintainer>
  <license>Apache-2.0</license>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>strip_model</exec_depend>
  <exec_depend>strip_ros_common</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
