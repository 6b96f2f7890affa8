<?xml version="1.0"?>
<!--
  Copyright 2026 The pose_tools Authors

  Licensed under the Apache License, Version 2.0 (the "License");
  you may not use this file except in compliance with the License.
  You may obtain a copy of the License at

      http://www.apache.org/licenses/LICENSE-2.0

  Unless required by applicable law or agreed to in writing, software
  distributed under the License is distributed on an "AS IS" BASIS,
  WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
  See the License for the specific language governing permissions and
  limitations under the License.

  ros2 launch pose_tools pose_tools.launch.xml robot_model:=ur5e
  The same arguments and defaults as pose_tools.launch.py, which it includes (the nodes are
  described once, there).
-->
<launch>
  <arg name="robot_model" default="three_link" description="DH preset of dh_pose_publisher: three_link, ur5e or panda"/>
  <arg name="robot_description_file" default="" description="a URDF file: dh_pose_publisher runs this robot (instead of robot_model)"/>
  <arg name="end_effector_frame" default="" description="with robot_description_file: the tip link (empty: the only leaf)"/>
  <arg name="camera_params" default="$(find-pkg-share pose_tools)/config/camera.yaml" description="parameter file of camera_projector"/>
  <arg name="calibration_file" default="" description="a calibrate_hand_eye output_file: camera_projector's camera pose (after camera_params)"/>
  <arg name="namespace" default="" description="namespace of every node (empty: the root)"/>
  <arg name="single_process" default="false" description="true: pose_tools_suite; false: three processes"/>
  <arg name="rviz" default="false" description="also start rviz2 with rviz/pose_tools.rviz"/>
  <include file="$(find-pkg-share pose_tools)/launch/pose_tools.launch.py">
    <arg name="robot_model" value="$(var robot_model)"/>
    <arg name="robot_description_file" value="$(var robot_description_file)"/>
    <arg name="end_effector_frame" value="$(var end_effector_frame)"/>
    <arg name="camera_params" value="$(var camera_params)"/>
    <arg name="calibration_file" value="$(var calibration_file)"/>
    <arg name="namespace" value="$(var namespace)"/>
    <arg name="single_process" value="$(var single_process)"/>
    <arg name="rviz" value="$(var rviz)"/>
  </include>
</launch>
