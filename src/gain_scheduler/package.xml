<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>gain_scheduler</name>
  <version>0.1.0</version>
  <description>Online PPF gain limit K_PPF = margin (K_crit(T) - k_neg) from the strip model, with an instability guard on the gap signals (Jung et al., ISIJ Int. 53(5), 2013, eqs. 48-50).</description>
  <maintainer email="dev@strip-stabilizer.invalid">Strip stabilizer developers</maintainer>
  <license>Apache-2.0</license>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>strip_model</exec_depend>
  <exec_depend>strip_ros_common</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
