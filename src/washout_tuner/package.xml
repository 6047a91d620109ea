<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>washout_tuner</name>
  <version>0.1.0</version>
  <description>Scenario bags, offline and live evaluation, and genetic tuning of the washout parameters.</description>
  <maintainer email="maintainers@motion-cueing.org">Motion cueing maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>motion_common</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>motion_cueing</exec_depend>
  <exec_depend>hexapod_kinematics</exec_depend>
  <exec_depend>platform_sim</exec_depend>
  <exec_depend>vestibular_monitor</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-deap</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
