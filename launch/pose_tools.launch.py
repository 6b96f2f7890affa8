# Copyright 2026 The pose_tools Authors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""
Launch pose_tools: ``ros2 launch pose_tools pose_tools.launch.py robot_model:=ur5e``.

Arguments: ``robot_model`` (``three_link``, ``ur5e``, ``panda``: the parameter file
``share/pose_tools/config/<robot_model>.yaml`` of dh_pose_publisher), ``robot_description_file``
(a URDF file: when given, dh_pose_publisher runs that robot with ``config/urdf.yaml`` and
the file's text as its ``robot_description`` parameter, instead of ``robot_model``),
``end_effector_frame`` (with a URDF file: the chain's tip link, empty for the only leaf),
``camera_params`` (the
camera_projector parameter file, default the bundled ``config/camera.yaml``),
``calibration_file`` (a ``calibrate_hand_eye`` ``output_file``: the camera pose it found,
loaded after ``camera_params``; empty: none), ``namespace``
(of every node, empty for the root), ``single_process`` (``true``: the ``pose_tools_suite``
executable, one process; ``false``: rotation_converter, dh_pose_publisher and camera_projector
as three processes) and ``rviz`` (``true``: also ``rviz2`` with ``share/pose_tools/rviz/
pose_tools.rviz``, its fixed frame the preset's ``base_frame`` or the URDF's root link;
camera_projector itself puts
``world_frame -> camera_frame`` on ``/tf_static``). ``pose_tools.launch.xml`` includes this
file.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, GroupAction, OpaqueFunction
from launch.conditions import IfCondition, UnlessCondition
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node, PushRosNamespace
from pose_tools.core import InputError, parse_urdf
import yaml

ROBOT_MODELS = ('three_link', 'ur5e', 'panda')
SHARE = get_package_share_directory('pose_tools')


def robot_params_file(robot_model):
    """Return the bundled parameter file of a robot model (``config/<robot_model>.yaml``)."""
    return os.path.join(SHARE, 'config', f'{robot_model}.yaml')


def file_parameters(path):
    """Return the ``/**: ros__parameters`` of a parameter file (empty when it has none)."""
    with open(path) as stream:
        content = yaml.safe_load(stream) or {}
    return content.get('/**', {}).get('ros__parameters', {})


def _robot_parameters(context):
    """Return dh_pose_publisher's parameters: the preset's file, or the URDF file's robot."""
    urdf_file = LaunchConfiguration('robot_description_file').perform(context)
    if not urdf_file:
        return [robot_params_file(LaunchConfiguration('robot_model').perform(context))]
    with open(urdf_file) as stream:
        values = {'robot_description': stream.read()}
    tip = LaunchConfiguration('end_effector_frame').perform(context)
    if tip:
        values['end_effector_frame'] = tip
    return [robot_params_file('urdf'), values]


def _fixed_frame(parameters):
    """Return the frame RViz shows the robot in: base_frame, else the URDF's root link."""
    values = {}
    for entry in parameters:
        values.update(file_parameters(entry) if isinstance(entry, str) else entry)
    if values.get('base_frame'):
        return values['base_frame']
    try:
        return parse_urdf(values.get('robot_description', '')).root
    except InputError:   # dh_pose_publisher reports it and exits
        return 'base_link'


def _nodes(context):
    """Return the nodes of the launch, the robot's parameters filled in."""
    robot = _robot_parameters(context)
    camera = [LaunchConfiguration('camera_params')]
    calibration = LaunchConfiguration('calibration_file').perform(context)
    if calibration:
        camera.append(calibration)
    single = IfCondition(LaunchConfiguration('single_process'))
    separate = UnlessCondition(LaunchConfiguration('single_process'))
    nodes = [
        # The suite loads three_link.yaml and camera.yaml itself; these files come after
        # them and win, so robot_model (read-only, it fills the DH table) is the chosen one.
        Node(package='pose_tools', executable='pose_tools_suite', output='screen',
             parameters=[*robot, *camera], condition=single),
        Node(package='pose_tools', executable='rotation_converter', output='screen',
             condition=separate),
        Node(package='pose_tools', executable='dh_pose_publisher', output='screen',
             parameters=robot, condition=separate),
        Node(package='pose_tools', executable='camera_projector', output='screen',
             parameters=camera, condition=separate)]
    if IfCondition(LaunchConfiguration('rviz')).evaluate(context):
        nodes.append(Node(package='rviz2', executable='rviz2', name='rviz2', output='screen',
                          arguments=['-d', os.path.join(SHARE, 'rviz', 'pose_tools.rviz'),
                                     '-f', _fixed_frame(robot)]))
    return nodes


def generate_launch_description():
    """Return the pose_tools launch description."""
    return LaunchDescription([
        DeclareLaunchArgument('robot_model', default_value='three_link', choices=ROBOT_MODELS,
                              description='DH preset of dh_pose_publisher'),
        DeclareLaunchArgument('robot_description_file', default_value='',
                              description='a URDF file: dh_pose_publisher runs this robot '
                                          '(instead of robot_model)'),
        DeclareLaunchArgument('end_effector_frame', default_value='',
                              description='with robot_description_file: the tip link (empty: '
                                          'the only leaf)'),
        DeclareLaunchArgument('camera_params',
                              default_value=os.path.join(SHARE, 'config', 'camera.yaml'),
                              description='parameter file of camera_projector'),
        DeclareLaunchArgument('calibration_file', default_value='',
                              description='a calibrate_hand_eye output_file: camera_projector\'s '
                                          'camera pose (after camera_params)'),
        DeclareLaunchArgument('namespace', default_value='',
                              description='namespace of every node (empty: the root)'),
        DeclareLaunchArgument('single_process', default_value='false',
                              choices=('true', 'false'),
                              description='true: pose_tools_suite; false: three processes'),
        DeclareLaunchArgument('rviz', default_value='false', choices=('true', 'false'),
                              description='also start rviz2 with rviz/pose_tools.rviz'),
        GroupAction([
            PushRosNamespace(LaunchConfiguration('namespace')),
            OpaqueFunction(function=_nodes),
        ]),
    ])
