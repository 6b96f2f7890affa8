<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>pose_tools</name>
  <version>0.1.0</version>
  <description>Pose mathematics for ROS 2: rotation conversions, homogeneous transforms, Denavit-Hartenberg forward kinematics and pinhole-camera projection, as a pure numpy core and rclpy nodes.</description>
  <maintainer email="pose-tools@example.org">pose_tools maintainers</maintainer>
  <license>Apache-2.0</license>

  <!-- numpy 1.26.4 (Ubuntu 24.04's) to 2.x: both run test/core (make test-core-ubuntu). No
       version_lt: Debian's python3-numpy carries the epoch 1 (1:1.26.4), above any "3". -->
  <exec_depend version_gte="1.26.4">python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rosidl_parser</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>pose_tools_interfaces</exec_depend>
  <!-- launch/: ros2 launch, the Python and XML launch files, and what rviz:=true starts. -->
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>launch_xml</exec_depend>
  <exec_depend>ros2launch</exec_depend>
  <exec_depend>rviz2</exec_depend>
  <exec_depend>rviz_default_plugins</exec_depend>

  <test_depend>ament_copyright</test_depend>
  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <test_depend>python3-matplotlib</test_depend>
  <test_depend>python3-pil</test_depend>
  <test_depend>python3-opencv</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-scipy</test_depend>
  <test_depend>std_srvs</test_depend>
  <!-- pinocchio: the reference URDF kinematics of test/core/test_urdf*.py (pip: pin). -->
  <test_depend>pinocchio</test_depend>
  <!-- Without a rosdep key, from pip (README: Launch and RViz): roboticstoolbox-python and
       spatialmath-python, the bench's reference libraries, which make test's smoke run uses. -->

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
