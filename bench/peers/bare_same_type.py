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
Benchmark peer: bare services of pose_tools' own types that answer without any math.

Serves ``convert_rotation``, ``compose_transforms``, ``compute_fk``, ``compute_ik``,
``project_points``, ``backproject_pixels`` and ``get_camera_model`` with responses of the
same sizes as pose_tools' (identity rotations, zeros; get_camera_model: the default camera's
640 x 480 and five plumb_bob coefficients, or the request camera_info's), so the time of
moving the messages through rclpy is measured alone: pose_tools' latency minus this is the
cost of its computation.
A project_points cloud is answered with array-backed zeros and bytes of flags, which rclpy
copies whole (the cheapest answer it takes).
"""

import array

from geometry_msgs.msg import Point, Quaternion, Transform, Vector3
from peer_main import run
from pose_tools_interfaces.srv import (BackprojectPixels, ComposeTransforms,
                                       ComputeForwardKinematics, ComputeInverseKinematics,
                                       ConvertRotation, GetCameraModel, ProjectPoints)


def convert(request, response):
    count = len(request.quaternions)
    response.quaternions = [Quaternion() for _ in range(count)]
    response.matrices = [0.0] * (9 * count)
    response.euler_angles = [0.0] * (3 * count)
    response.euler_angles_alternative = [0.0] * (3 * count)
    response.gimbal_lock = [False] * count
    response.axes = [Vector3() for _ in range(count)]
    response.angles = [0.0] * count
    response.rotation_vectors = [Vector3() for _ in range(count)]
    response.success = True
    return response


def compose(request, response):
    response.transform = Transform()
    response.matrix = [0.0] * 16
    response.success = True
    return response


def compute_fk(request, response):
    count = len(request.joint_state.position)
    response.end_effector_pose.header = request.joint_state.header
    response.matrix = [0.0] * 16
    response.joint_names = list(request.joint_state.name)
    response.out_of_limits = [False] * count
    response.success = True
    return response


def compute_ik(request, response):
    """Answer with the seed as the solution (its names and positions), a message of ours' size."""
    response.solution.header = request.target.header
    response.solution.name = list(request.seed.name)
    response.solution.position = list(request.seed.position)
    response.message = ('solved: position error 1.11e-16 m, orientation error 2.22e-16 rad; '
                        'closed form (UR-type), 0.000123 s')
    response.solver = 'closed form (UR-type)'
    response.success = True
    return response


def project(request, response):
    count = len(request.points)
    if not count:  # a cloud's points, answered in the cheapest form rclpy takes (one copy)
        count = request.cloud.width * request.cloud.height
        response.u = response.v = response.depth = array.array('d', bytes(8 * count))
        response.in_front = response.in_image = b'\x01' * count
        response.success = True
        return response
    response.u = [0.0] * count
    response.v = [0.0] * count
    response.depth = [0.0] * count
    response.in_front = [True] * count
    response.in_image = [True] * count
    response.success = True
    return response


def backproject(request, response):
    count = len(request.u)
    response.points = [Point() for _ in range(count)]
    response.converged = [True] * count
    response.success = True
    return response


def camera_model(request, response):
    """Answer with the sizes of camera_projector's default camera (or the request's)."""
    info = request.camera_info
    response.k = [0.0] * 9
    response.width, response.height = (info.width, info.height) if request.use_camera_info \
        else (640, 480)
    response.world_to_camera = [0.0] * 16
    response.distortion_model = info.distortion_model if request.use_camera_info \
        else 'plumb_bob'
    response.d = [0.0] * (len(info.d) if request.use_camera_info else 5)
    response.success = True
    return response


def setup(node):
    node.create_service(ConvertRotation, 'convert_rotation', convert)
    node.create_service(ComposeTransforms, 'compose_transforms', compose)
    node.create_service(ComputeForwardKinematics, 'compute_fk', compute_fk)
    node.create_service(ComputeInverseKinematics, 'compute_ik', compute_ik)
    node.create_service(ProjectPoints, 'project_points', project)
    node.create_service(BackprojectPixels, 'backproject_pixels', backproject)
    node.create_service(GetCameraModel, 'get_camera_model', camera_model)


def main():
    run('bare_same_type', setup)


if __name__ == '__main__':
    main()
