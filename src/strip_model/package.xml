<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>strip_model</name>
  <version>0.1.0</version>
  <description>ROS-free core of the strip stabilizer: finite element model of the tensioned strip, Krylov reduction, DC gains and PPF stability limit, discrete controllers (Jung et al., ISIJ Int. 53(5), 2013).</description>
  <maintainer email="dev@strip-stabilizer.invalid">Strip stabilizer developers</maintainer>
  <license>Apache-2.0</license>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
