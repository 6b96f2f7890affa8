# Test-environment stand-in for ros2/geometry2's tf2_msgs, built only where no tf2_msgs is
# installed (the PyPI wheels lack it). Same package name and the same public message
# definition, so the /tf code path of dh_pose_publisher runs against a real interface package.
cmake_minimum_required(VERSION 3.8)
project(tf2_msgs)

find_package(ament_cmake REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(rosidl_default_generators REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/TFMessage.msg"
  DEPENDENCIES geometry_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
