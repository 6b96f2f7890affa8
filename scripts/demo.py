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
``make demo``: start the pose_tools nodes and show what they answer.

Starts each executable from the installed package (as ``ros2 run`` does), calls its services from
this separate rclpy process and prints requests and answers the way ``ros2 service call`` and
``ros2 topic echo`` show them. Run through scripts/ros_env.sh (DDS on loopback only).
"""

import math
import os
import signal
import subprocess
import sys
import time

from ament_index_python.packages import get_package_prefix
from geometry_msgs.msg import Point, PoseStamped, Quaternion, Transform, Vector3
from pose_tools.msg_format import message_to_yaml
from pose_tools_interfaces.srv import (ComposeTransforms, ComputeForwardKinematics,
                                       ConvertRotation, GetCameraModel, ProjectPoints)
import rclpy
from sensor_msgs.msg import JointState

NAMESPACE = f'/pose_tools_demo_{os.getpid()}'


def start(executable, *ros_args):
    """Start an installed pose_tools executable in the demo namespace."""
    path = os.path.join(get_package_prefix('pose_tools'), 'lib', 'pose_tools', executable)
    return subprocess.Popen([path, '--ros-args', '-r', f'__ns:={NAMESPACE}', *ros_args],
                            start_new_session=True)


def call(node, srv_type, name, request, timeout=20.0, quiet=False):
    """Call a service with a spin_once loop and print it like ``ros2 service call``."""
    client = node.create_client(srv_type, f'{NAMESPACE}/{name}')
    deadline = time.monotonic() + timeout
    while not client.service_is_ready():
        if time.monotonic() > deadline:
            raise SystemExit(f'demo: service {name} did not appear')
        rclpy.spin_once(node, timeout_sec=0.1)
    if not quiet:
        print(f'$ ros2 service call {NAMESPACE}/{name} {srv_type.__module__.split(".")[0]}/srv/'
              f'{srv_type.__name__} ...')
        print('requester: making request:')
        print(message_to_yaml(request))
    future = client.call_async(request)
    while not future.done():
        if time.monotonic() > deadline:
            raise SystemExit(f'demo: no answer from {name}')
        rclpy.spin_once(node, timeout_sec=0.1)
    if not quiet:
        print('response:')
        print(message_to_yaml(future.result()))
    node.destroy_client(client)
    return future.result()


def rotation_demo(node):
    """Convert ROS roll-pitch-yaw to everything else, then compose two transforms."""
    call(node, ConvertRotation, 'convert_rotation', ConvertRotation.Request(
        input_type=ConvertRotation.Request.EULER, euler_sequence='xyz', degrees=True,
        euler_angles=[10.0, 20.0, 30.0, 0.0, 90.0, 45.0]))
    call(node, ConvertRotation, 'convert_rotation', ConvertRotation.Request(
        input_type=ConvertRotation.Request.QUATERNION,
        quaternions=[Quaternion(x=1.0, y=0.0, z=0.0, w=0.0)], euler_sequence='ZYZ'))
    half = math.sqrt(0.5)
    call(node, ComposeTransforms, 'compose_transforms', ComposeTransforms.Request(transforms=[
        Transform(translation=Vector3(x=1.0), rotation=Quaternion(z=half, w=half)),
        Transform(translation=Vector3(x=0.5))], invert=[False, False], fixed_frame=False))


def arm_demo(node):
    """Sweep the three-link arm, echo its end-effector pose and project it into the camera."""
    poses = []
    node.create_subscription(PoseStamped, f'{NAMESPACE}/end_effector_pose', poses.append, 100)
    publisher = node.create_publisher(JointState, f'{NAMESPACE}/joint_states', 100)
    deadline = time.monotonic() + 20.0
    while publisher.get_subscription_count() == 0 or \
            node.count_publishers(f'{NAMESPACE}/end_effector_pose') == 0:
        if time.monotonic() > deadline:
            raise SystemExit('demo: dh_pose_publisher did not appear')
        rclpy.spin_once(node, timeout_sec=0.1)
    rclpy.spin_once(node, timeout_sec=0.5)
    sweep = [(0.25 * k, 0.3 + 0.1 * k, 0.0 - 0.4 * k) for k in range(5)]
    for step, q in enumerate(sweep):
        msg = JointState(name=['joint1', 'joint2', 'joint3'], position=list(q))
        msg.header.stamp = node.get_clock().now().to_msg()
        publisher.publish(msg)
        end = time.monotonic() + 2.0
        while len(poses) <= step and time.monotonic() < end:
            rclpy.spin_once(node, timeout_sec=0.05)
    print(f'$ ros2 topic echo {NAMESPACE}/end_effector_pose')
    for pose in poses:
        print(message_to_yaml(pose) + '---')
    print(f'Projecting each end-effector position into the camera ({NAMESPACE}/project_points):')
    print(f'{"joint1":>8} {"joint2":>8} {"joint3":>8} | {"x":>7} {"y":>7} {"z":>7} | '
          f'{"u [px]":>8} {"v [px]":>8}  in_image')
    for q, pose in zip(sweep, poses):
        p = pose.pose.position
        answer = call(node, ProjectPoints, 'project_points', ProjectPoints.Request(
            points=[Point(x=p.x, y=p.y, z=p.z)], points_frame='world'), quiet=True)
        print(f'{q[0]:8.3f} {q[1]:8.3f} {q[2]:8.3f} | {p.x:7.3f} {p.y:7.3f} {p.z:7.3f} | '
              f'{answer.u[0]:8.2f} {answer.v[0]:8.2f}  {answer.in_image[0]}')
    print()
    request = ComputeForwardKinematics.Request(include_link_poses=False, include_jacobian=True)
    request.joint_state.name = ['joint3', 'joint1', 'joint2']
    request.joint_state.position = [-0.5, 0.2, 0.4]
    call(node, ComputeForwardKinematics, 'compute_fk', request)
    call(node, GetCameraModel, 'get_camera_model',
         GetCameraModel.Request(pixel_pitch_x=0.0014, pixel_pitch_y=0.0014))


def main():
    processes = [start('pose_tools_suite')]
    rclpy.init()
    node = rclpy.create_node('pose_tools_demo')
    try:
        rotation_demo(node)
        arm_demo(node)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        codes = []
        for process in processes:
            process.send_signal(signal.SIGINT)
            codes.append(process.wait(timeout=10))
    return 0 if all(code == 0 for code in codes) else 1


if __name__ == '__main__':
    sys.exit(main())
