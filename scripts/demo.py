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
from geometry_msgs.msg import Quaternion, Transform, Vector3
from pose_tools.msg_format import message_to_yaml
from pose_tools_interfaces.srv import ComposeTransforms, ConvertRotation
import rclpy

NAMESPACE = f'/pose_tools_demo_{os.getpid()}'


def start(executable, *ros_args):
    """Start an installed pose_tools executable in the demo namespace."""
    path = os.path.join(get_package_prefix('pose_tools'), 'lib', 'pose_tools', executable)
    return subprocess.Popen([path, '--ros-args', '-r', f'__ns:={NAMESPACE}', *ros_args],
                            start_new_session=True)


def call(node, srv_type, name, request, timeout=20.0):
    """Call a service with a spin_once loop and print it like ``ros2 service call``."""
    client = node.create_client(srv_type, f'{NAMESPACE}/{name}')
    deadline = time.monotonic() + timeout
    while not client.service_is_ready():
        if time.monotonic() > deadline:
            raise SystemExit(f'demo: service {name} did not appear')
        rclpy.spin_once(node, timeout_sec=0.1)
    print(f'$ ros2 service call {NAMESPACE}/{name} {srv_type.__module__.split(".")[0]}/srv/'
          f'{srv_type.__name__} ...')
    print('requester: making request:')
    print(message_to_yaml(request))
    future = client.call_async(request)
    while not future.done():
        if time.monotonic() > deadline:
            raise SystemExit(f'demo: no answer from {name}')
        rclpy.spin_once(node, timeout_sec=0.1)
    print('response:')
    print(message_to_yaml(future.result()))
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


def main():
    processes = [start('rotation_converter')]
    rclpy.init()
    node = rclpy.create_node('pose_tools_demo')
    try:
        rotation_demo(node)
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
