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
Quaternions of any scale through camera_projector: the camera_pose parameter and request.

The node normalizes nothing itself: the core (camera_pose_from_translation_quat, and
matrix_from_quaternion behind the request's pose) rescales tiny and huge quaternions and
rejects zero and non-finite ones, naming camera_pose.
"""

import math
import re

from camera_node import call, camera_projector, CAMERA_YAML, set_parameters
from geometry_msgs.msg import Point, Pose, Quaternion
import numpy as np
from pose_tools_interfaces.srv import BackprojectPixels, GetCameraModel, ProjectPoints
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue

POSITION = [2.0, 0.0, 0.5]
Q_XYZW = [-0.5, -0.5, 0.5, 0.5]  # config/camera.yaml: the optical frame looks along -x
T_WORLD_CAMERA = np.array([[0.0, 0.0, -1.0, 2.0], [1.0, 0.0, 0.0, 0.0],
                           [0.0, -1.0, 0.0, 0.5], [0.0, 0.0, 0.0, 1.0]])
SCALES = [1e-170, 1e200, 1e-323, 1e300, 1.0]  # 0.5e-323: the smallest subnormal
POINTS = [[1.0, 0.0, 0.5], [0.5, 0.3, 0.8], [-0.2, -0.4, 0.1]]


@pytest.fixture(scope='module')
def ros(domain_id, tmp_path_factory):
    # Start up with a tiny quaternion: the parameter is read through the core at start-up too.
    params = tmp_path_factory.mktemp('camera') / 'tiny_quaternion.yaml'
    tiny = ', '.join(repr(q * 1e-170) for q in Q_XYZW)
    params.write_text(re.sub(r'camera_pose: \[.*\]', f'camera_pose: [2.0, 0.0, 0.5, {tiny}]',
                             CAMERA_YAML.read_text()))
    with camera_projector(domain_id, params) as node_and_client:
        yield node_and_client


def set_camera_pose(ros, values):
    result, = set_parameters(ros, Parameter(name='camera_pose', value=ParameterValue(
        type=ParameterType.PARAMETER_DOUBLE_ARRAY, double_array_value=[float(v) for v in values])))
    return result


def world_to_camera(ros):
    response = call(ros, GetCameraModel, 'get_camera_model')
    assert response.success, response.message
    return np.reshape(response.world_to_camera, (4, 4))


def pose_msg(position, q_xyzw):
    x, y, z, w = (float(v) for v in q_xyzw)
    return Pose(position=Point(x=float(position[0]), y=float(position[1]),
                               z=float(position[2])),
                orientation=Quaternion(x=x, y=y, z=z, w=w))


def points_msg(points):
    return [Point(x=float(p[0]), y=float(p[1]), z=float(p[2])) for p in points]


def test_start_up_with_a_tiny_quaternion(ros):
    np.testing.assert_allclose(world_to_camera(ros), np.linalg.inv(T_WORLD_CAMERA), atol=1e-15)


@pytest.mark.parametrize('scale', SCALES)
def test_parameter_quaternion_of_any_scale(ros, scale):
    try:
        result = set_camera_pose(ros, POSITION + [q * scale for q in Q_XYZW])
        assert result.successful, result.reason
        np.testing.assert_allclose(world_to_camera(ros), np.linalg.inv(T_WORLD_CAMERA),
                                   atol=1e-15)
        axis = call(ros, ProjectPoints, 'project_points', points=points_msg([[1.0, 0.0, 0.5]]))
        assert axis.success, axis.message
        np.testing.assert_allclose([axis.u[0], axis.v[0]], [319.5, 239.5], atol=1e-12)
    finally:
        set_camera_pose(ros, POSITION + Q_XYZW)


@pytest.mark.parametrize('values, needle', [
    (POSITION + [0.0, 0.0, 0.0, 0.0], r'^camera_pose: orientation is zero \(\[0, 0, 0, 0\]\)'),
    (POSITION + [0.0, -0.0, 0.0, -0.0], '^camera_pose: orientation is zero'),
    (POSITION + [math.nan, 0.0, 0.0, 1.0], r'^camera_pose: orientation is not finite \(\[nan'),
    (POSITION + [0.0, math.inf, 0.0, 1.0], '^camera_pose: orientation is not finite'),
    ([math.nan, 0.0, 0.5] + Q_XYZW, r'^camera_pose: position is not finite \(\[nan, 0, 0.5\]'),
    (POSITION + Q_XYZW[:3], '^camera_pose: expected 7 values'),
])
def test_parameter_bad_quaternion_rejected(ros, values, needle):
    result = set_camera_pose(ros, values)
    assert not result.successful
    assert re.search(needle, result.reason), result.reason
    np.testing.assert_allclose(world_to_camera(ros), np.linalg.inv(T_WORLD_CAMERA), atol=1e-15)


def test_request_pose_quaternion_of_any_scale(ros):
    reference = call(ros, ProjectPoints, 'project_points', points=points_msg(POINTS),
                     use_camera_pose=True, camera_pose=pose_msg(POSITION, Q_XYZW))
    assert reference.success, reference.message
    for scale in SCALES:
        pose = pose_msg(POSITION, [q * scale for q in Q_XYZW])
        response = call(ros, ProjectPoints, 'project_points', points=points_msg(POINTS),
                        use_camera_pose=True, camera_pose=pose)
        assert response.success, response.message
        np.testing.assert_allclose(response.u, reference.u, rtol=0, atol=1e-12)
        np.testing.assert_allclose(response.v, reference.v, rtol=0, atol=1e-12)
        back = call(ros, BackprojectPixels, 'backproject_pixels', u=response.u, v=response.v,
                    depth=response.depth, output_frame='world', use_camera_pose=True,
                    camera_pose=pose)
        assert back.success, back.message
        np.testing.assert_allclose([[p.x, p.y, p.z] for p in back.points], POINTS, atol=1e-12)


@pytest.mark.parametrize('position, q_xyzw, needle', [
    (POSITION, [0.0, 0.0, 0.0, 0.0], r'^camera_pose: orientation is zero'),
    (POSITION, [math.nan, 0.0, 0.0, 1.0], r'^camera_pose: orientation is not finite'),
    (POSITION, [0.0, 0.0, -math.inf, 1.0], r'^camera_pose: orientation is not finite'),
    ([0.0, math.inf, 0.0], Q_XYZW, r'^camera_pose: position is not finite'),
])
def test_request_bad_quaternion_answered(ros, position, q_xyzw, needle):
    backproject = {'u': [1.0], 'v': [2.0], 'output_frame': 'world'}
    for srv_type, name, fields in (
            (ProjectPoints, 'project_points', {'points': points_msg(POINTS)}),
            (BackprojectPixels, 'backproject_pixels', backproject)):
        response = call(ros, srv_type, name, use_camera_pose=True,
                        camera_pose=pose_msg(position, q_xyzw), **fields)
        assert not response.success
        assert re.search(needle, response.message), response.message
