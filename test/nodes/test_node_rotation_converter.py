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

"""End-to-end tests of the rotation_converter executable, called from a separate rclpy process."""

import math
import re

from geometry_msgs.msg import Quaternion, Transform, Vector3
import numpy as np
from pose_tools_interfaces.srv import ComposeTransforms, ConvertRotation
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, SetParameters
from ros_harness import serving
from scipy.spatial.transform import Rotation

REQ = ConvertRotation.Request
SERVICES = ((ConvertRotation, 'convert_rotation'), (ComposeTransforms, 'compose_transforms'))


@pytest.fixture(scope='module')
def ros(domain_id):
    with serving(domain_id, 'rotation_converter', SERVICES) as node_and_client:
        yield node_and_client


def convert(ros, **fields):
    node, client = ros
    request = REQ()
    for key, value in fields.items():
        setattr(request, key, value)
    return client.call(ConvertRotation, node.name('convert_rotation'), request)


def compose(ros, transforms, invert=(), fixed_frame=False):
    node, client = ros
    request = ComposeTransforms.Request(transforms=list(transforms), invert=list(invert),
                                        fixed_frame=fixed_frame)
    return client.call(ComposeTransforms, node.name('compose_transforms'), request)


def quat_msg(q):
    return Quaternion(x=float(q[0]), y=float(q[1]), z=float(q[2]), w=float(q[3]))


def vec_msg(v):
    return Vector3(x=float(v[0]), y=float(v[1]), z=float(v[2]))


def transform_msg(matrix):
    rotation = Rotation.from_matrix(matrix[:3, :3]).as_quat()
    return Transform(translation=vec_msg(matrix[:3, 3]), rotation=quat_msg(rotation))


def random_transform(rng):
    matrix = np.eye(4)
    matrix[:3, :3] = Rotation.random(random_state=rng.integers(1 << 31)).as_matrix()
    matrix[:3, 3] = rng.uniform(-2, 2, 3)
    return matrix


def assert_valid_after(ros):
    """Check that the node still answers a valid request correctly after a rejected one."""
    response = convert(ros, input_type=REQ.QUATERNION, quaternions=[quat_msg([0, 0, 0, 1])])
    assert response.success, response.message
    np.testing.assert_allclose(response.matrices, np.eye(3).ravel(), atol=1e-15)


def test_quaternion_batch_gives_every_representation(ros):
    rng = np.random.default_rng(20261212)
    q = Rotation.random(5, random_state=7).as_quat() * rng.uniform(0.5, 2.0, (5, 1))
    reference = Rotation.from_quat(q)
    response = convert(ros, input_type=REQ.QUATERNION, quaternions=[quat_msg(v) for v in q])
    assert response.success, response.message
    np.testing.assert_allclose(np.reshape(response.matrices, (5, 3, 3)), reference.as_matrix(),
                               atol=1e-12)
    out_q = np.array([[m.x, m.y, m.z, m.w] for m in response.quaternions])
    assert np.all(out_q[:, 3] >= 0)
    np.testing.assert_allclose(np.linalg.norm(out_q, axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(Rotation.from_quat(out_q).as_matrix(), reference.as_matrix(),
                               atol=1e-12)
    euler = np.reshape(response.euler_angles, (5, 3))
    np.testing.assert_allclose(Rotation.from_euler('xyz', euler).as_matrix(),
                               reference.as_matrix(), atol=1e-12)
    alternative = np.reshape(response.euler_angles_alternative, (5, 3))
    np.testing.assert_allclose(Rotation.from_euler('xyz', alternative).as_matrix(),
                               reference.as_matrix(), atol=1e-12)
    assert list(response.gimbal_lock) == [False] * 5
    rotvec = np.array([[v.x, v.y, v.z] for v in response.rotation_vectors])
    np.testing.assert_allclose(rotvec, reference.as_rotvec(), atol=1e-12)
    axes = np.array([[v.x, v.y, v.z] for v in response.axes])
    np.testing.assert_allclose(axes * np.array(response.angles)[:, None], rotvec, atol=1e-12)
    assert 'xyz' in response.conventions and 'extrinsic' in response.conventions
    assert '(x, y, z, w)' in response.conventions


def test_euler_degrees_in_both_spellings(ros):
    angles = [30.0, 45.0, -60.0, 10.0, 170.0, 5.0]
    expected = Rotation.from_euler('ZYZ', np.reshape(angles, (2, 3)), degrees=True)
    for sequence in ('ZYZ', 'rzyz'):
        response = convert(ros, input_type=REQ.EULER, euler_angles=angles,
                           euler_sequence=sequence, degrees=True)
        assert response.success, response.message
        np.testing.assert_allclose(np.reshape(response.matrices, (2, 3, 3)),
                                   expected.as_matrix(), atol=1e-12)
        # Proper Euler principal solution: middle angle in [0, 180] degrees, so input comes back.
        np.testing.assert_allclose(response.euler_angles, angles, atol=1e-9)
        assert 'intrinsic' in response.conventions and 'degrees' in response.conventions
        np.testing.assert_allclose(response.angles, np.degrees(expected.magnitude()), atol=1e-9)


def test_empty_sequence_means_ros_rpy(ros):
    roll, pitch, yaw = 0.1, -0.2, 0.3
    response = convert(ros, input_type=REQ.EULER, euler_angles=[roll, pitch, yaw])
    assert response.success, response.message
    expected = (Rotation.from_euler('z', yaw) * Rotation.from_euler('y', pitch)
                * Rotation.from_euler('x', roll))
    np.testing.assert_allclose(np.reshape(response.matrices, (3, 3)), expected.as_matrix(),
                               atol=1e-15)


def test_gimbal_lock_reported(ros):
    response = convert(ros, input_type=REQ.EULER, euler_angles=[0.3, math.pi / 2, 0.2])
    assert response.success, response.message
    assert list(response.gimbal_lock) == [True]
    assert response.euler_angles[2] == 0.0
    np.testing.assert_allclose(response.euler_angles, response.euler_angles_alternative)
    np.testing.assert_allclose(
        Rotation.from_euler('xyz', response.euler_angles).as_matrix(),
        Rotation.from_euler('xyz', [0.3, math.pi / 2, 0.2]).as_matrix(), atol=1e-12)


def test_matrix_180_degrees_and_orthonormalize(ros):
    flip_x = np.diag([1.0, -1.0, -1.0])
    response = convert(ros, input_type=REQ.MATRIX, matrices=flip_x.ravel().tolist())
    assert response.success, response.message
    q = response.quaternions[0]
    np.testing.assert_allclose([abs(q.x), q.y, q.z, q.w], [1, 0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(response.angles, [math.pi], atol=1e-15)
    noisy = Rotation.from_euler('xyz', [0.4, 0.5, 0.6]).as_matrix() + 1e-3
    rejected = convert(ros, input_type=REQ.MATRIX, matrices=noisy.ravel().tolist())
    assert not rejected.success
    assert 'orthonormal' in rejected.message
    fixed = convert(ros, input_type=REQ.MATRIX, matrices=noisy.ravel().tolist(),
                    orthonormalize=True)
    assert fixed.success, fixed.message
    matrix = np.reshape(fixed.matrices, (3, 3))
    np.testing.assert_allclose(matrix.T @ matrix, np.eye(3), atol=1e-12)
    u, _, vt = np.linalg.svd(noisy)
    np.testing.assert_allclose(matrix, u @ vt, atol=1e-12)


def test_axis_angle_and_rotation_vector_inputs(ros):
    response = convert(ros, input_type=REQ.AXIS_ANGLE, axes=[vec_msg([0, 0, 2])],
                       angles=[90.0], degrees=True)
    assert response.success, response.message
    q = response.quaternions[0]
    # 90 degrees about z: (0, 0, sin 45, cos 45).
    np.testing.assert_allclose([q.x, q.y, q.z, q.w], [0, 0, 0.7071067811865476,
                                                      0.7071067811865476], atol=1e-15)
    rotvec = [0.3, -0.4, 1.2]
    response = convert(ros, input_type=REQ.ROTATION_VECTOR, rotation_vectors=[vec_msg(rotvec)],
                       degrees=True)
    assert response.success, response.message
    np.testing.assert_allclose(np.reshape(response.matrices, (3, 3)),
                               Rotation.from_rotvec(rotvec).as_matrix(), atol=1e-15)
    v = response.rotation_vectors[0]
    np.testing.assert_allclose([v.x, v.y, v.z], rotvec, atol=1e-12)


def test_huge_rotation_vector_gives_its_rotation(ros):
    """|v|^2 overflows; the node still answers with the rotation of angle |v| (not NaN)."""
    response = convert(ros, input_type=REQ.ROTATION_VECTOR,
                       rotation_vectors=[vec_msg([1e200, 0, 0])])
    assert response.success, response.message
    half = 0.5e200
    sign = 1.0 if math.cos(half) >= 0.0 else -1.0
    q = response.quaternions[0]
    np.testing.assert_allclose([q.x, q.y, q.z, q.w],
                               [sign * math.sin(half), 0.0, 0.0, sign * math.cos(half)],
                               atol=1e-15)
    assert_valid_after(ros)


def test_empty_batch_succeeds(ros):
    response = convert(ros, input_type=REQ.QUATERNION)
    assert response.success, response.message
    assert len(response.matrices) == 0 and len(response.quaternions) == 0


@pytest.mark.parametrize('fields, needle', [
    ({'input_type': REQ.QUATERNION,
      'quaternions': [quat_msg([0, 0, 0, 1]), quat_msg([0, math.nan, 0, 1])]},
     '^item 1: quaternions is not finite'),
    ({'input_type': REQ.QUATERNION,
      'quaternions': [quat_msg([0, 0, 0, 1]), quat_msg([0, 0, 0, 1]),
                      quat_msg([0, 0, 0, 0])]}, '^item 2: quaternions is zero'),
    ({'input_type': REQ.MATRIX, 'matrices': np.diag([1.0, 1.0, -1.0]).ravel().tolist()},
     '^matrices is a reflection'),
    ({'input_type': REQ.MATRIX, 'matrices': [1.0] * 10}, 'matrices has 10 values'),
    ({'input_type': REQ.EULER, 'euler_angles': [0.1, 0.2, 0.3], 'euler_sequence': 'xxz'},
     "^euler_sequence: unknown Euler sequence 'xxz'.*sxyz"),
    ({'input_type': REQ.EULER, 'euler_angles': [0.1, 0.2]}, 'euler_angles has 2 values'),
    ({'input_type': REQ.EULER, 'euler_angles': [0.1, math.inf, 0.3]},
     '^euler_angles is not finite'),
    ({'input_type': REQ.AXIS_ANGLE, 'axes': [vec_msg([1, 0, 0])], 'angles': []},
     'axes has 1 entries but angles has 0'),
    ({'input_type': REQ.AXIS_ANGLE, 'axes': [vec_msg([0, 0, 0])], 'angles': [1.0]},
     '^axes is zero'),
    ({'input_type': REQ.AXIS_ANGLE, 'axes': [vec_msg([1, 0, 0])], 'angles': [math.inf]},
     '^angles is not finite'),
    ({'input_type': 'euler_angles'}, 'unknown input_type .*rotation_vector'),
])
def test_bad_requests_are_answered_and_node_keeps_serving(ros, fields, needle):
    response = convert(ros, **fields)
    assert not response.success
    assert response.message
    assert re.search(needle, response.message), response.message
    assert len(response.matrices) == 0
    assert_valid_after(ros)


def test_compose_current_and_fixed_frame_order(ros):
    rng = np.random.default_rng(3)
    matrices = [random_transform(rng) for _ in range(3)]
    msgs = [transform_msg(m) for m in matrices]
    current = compose(ros, msgs)
    assert current.success, current.message
    np.testing.assert_allclose(np.reshape(current.matrix, (4, 4)),
                               matrices[0] @ matrices[1] @ matrices[2], atol=1e-12)
    fixed = compose(ros, msgs, fixed_frame=True)
    assert fixed.success, fixed.message
    np.testing.assert_allclose(np.reshape(fixed.matrix, (4, 4)),
                               matrices[2] @ matrices[1] @ matrices[0], atol=1e-12)
    t = fixed.transform
    expected = matrices[2] @ matrices[1] @ matrices[0]
    np.testing.assert_allclose([t.translation.x, t.translation.y, t.translation.z],
                               expected[:3, 3], atol=1e-12)
    inverted = compose(ros, msgs, invert=[False, True, False])
    assert inverted.success, inverted.message
    np.testing.assert_allclose(np.reshape(inverted.matrix, (4, 4)),
                               matrices[0] @ np.linalg.inv(matrices[1]) @ matrices[2],
                               atol=1e-12)


def test_compose_normalizes_and_handles_empty(ros):
    scaled = Transform(translation=vec_msg([1, 2, 3]), rotation=quat_msg([0, 0, 2, 2]))
    response = compose(ros, [scaled])
    assert response.success, response.message
    expected = np.eye(4)
    expected[:3, :3] = Rotation.from_euler('z', 90, degrees=True).as_matrix()
    expected[:3, 3] = [1, 2, 3]
    np.testing.assert_allclose(np.reshape(response.matrix, (4, 4)), expected, atol=1e-15)
    empty = compose(ros, [])
    assert empty.success, empty.message
    np.testing.assert_allclose(np.reshape(empty.matrix, (4, 4)), np.eye(4))


@pytest.mark.parametrize('transforms, invert, needle', [
    ([Transform(), Transform(rotation=quat_msg([0, 0, 0, 0]))], [], 'item 1: .*zero'),
    ([Transform(), Transform()], [True], 'invert has 1 flags for 2 transforms'),
    ([Transform(translation=vec_msg([math.nan, 0, 0]))], [], 'not finite'),
])
def test_bad_compose_requests(ros, transforms, invert, needle):
    response = compose(ros, transforms, invert)
    assert not response.success
    assert re.search(needle, response.message), response.message
    assert compose(ros, [Transform()]).success


def _parameter(name, value):
    return Parameter(name=name, value=ParameterValue(type=ParameterType.PARAMETER_STRING,
                                                     string_value=value))


def test_bad_parameter_rejected_and_good_one_applied(ros):
    node, client = ros
    set_name = node.name('rotation_converter/set_parameters')
    get_name = node.name('rotation_converter/get_parameters')
    client.wait_for_service(SetParameters, set_name)
    result = client.call(SetParameters, set_name,
                         SetParameters.Request(parameters=[_parameter('default_euler_sequence',
                                                                      'xyzz')]))
    assert not result.results[0].successful
    assert 'default_euler_sequence' in result.results[0].reason
    value = client.call(GetParameters, get_name, GetParameters.Request(
        names=['default_euler_sequence'])).values[0].string_value
    assert value == 'xyz'
    result = client.call(SetParameters, set_name,
                         SetParameters.Request(parameters=[_parameter('default_euler_sequence',
                                                                      'ZYX')]))
    assert result.results[0].successful, result.results[0].reason
    response = convert(ros, input_type=REQ.EULER, euler_angles=[0.3, 0.2, 0.1])
    np.testing.assert_allclose(np.reshape(response.matrices, (3, 3)),
                               Rotation.from_euler('ZYX', [0.3, 0.2, 0.1]).as_matrix(),
                               atol=1e-15)
    client.call(SetParameters, set_name, SetParameters.Request(
        parameters=[_parameter('default_euler_sequence', 'xyz')]))
