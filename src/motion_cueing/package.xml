<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>motion_cueing</name>
  <version>0.1.0</version>
  <description>Classical washout motion cueing (tanh scaling, tilt coordination, translational and angular washout) after Thondel.</description>
  <maintainer email="maintainers@motion-cueing.org">Motion cueing maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>motion_common</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>hexapod_kinematics</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>

  <exec_depend>python3-daqp-pip</exec_depend>
  <exec_depend>python3-osqp-pip</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
