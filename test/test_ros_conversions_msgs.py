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
The messages ``pose_tools.ros_conversions`` builds, against those of the public message API.

Messages built by the adapters must equal those the constructors and setters build and
serialize to the same bytes; the one shortcut, bytes in ``bool[]`` fields, must decode to the
message the public API's list builds, serialized to as many bytes (the same but for alignment
padding, which Fast CDR leaves uninitialized), and a message that checks its fields gets the
list.
"""

from geometry_msgs.msg import Point, Pose, Quaternion, Transform, Vector3
from hypothesis import given, settings, strategies as st
import numpy as np
from pose_tools import core, ros_conversions
from pose_tools_interfaces.srv import BackprojectPixels, ConvertRotation, ProjectPoints
import pytest
from rclpy.serialization import deserialize_message, serialize_message

FLOATS = st.floats(allow_nan=True, allow_infinity=True, width=64)


def reference(msg_type, values):
    """Build a message the public way: keyword arguments of the constructor."""
    return msg_type(**dict(zip('xyzw', values)))


def decodes_to(built, expected):
    """Assert that ``built`` serializes to as many bytes as ``expected`` and decodes to it."""
    data = serialize_message(built)
    assert len(data) == len(serialize_message(expected))
    assert deserialize_message(data, type(expected)) == expected


def same(built, expected):
    """Assert that two messages serialize to the same bytes and (without NaN) are equal."""
    assert type(built) is type(expected)
    assert serialize_message(built) == serialize_message(expected)
    decoded = deserialize_message(serialize_message(built), type(expected))
    assert serialize_message(decoded) == serialize_message(expected)


@given(st.lists(st.tuples(FLOATS, FLOATS, FLOATS, FLOATS), max_size=6))
def test_batch_builders_give_the_constructor_s_messages(rows):
    q = np.array(rows, dtype=np.float64).reshape(-1, 4)
    for built, expected in zip(ros_conversions.msgs_from_quaternions(q),
                               [reference(Quaternion, r) for r in q.tolist()]):
        same(built, expected)
    for builder, msg_type in ((ros_conversions.vector3_msgs_from_array, Vector3),
                              (ros_conversions.point_msgs_from_array, Point)):
        built = builder(q[:, :3])
        assert len(built) == len(q)
        for one, expected in zip(built, [reference(msg_type, r) for r in q[:, :3].tolist()]):
            same(one, expected)


def test_matrix_builders_give_the_constructor_s_messages():
    rng = np.random.default_rng(4)
    q, t = rng.normal(size=(5, 4)), rng.normal(size=(5, 3))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    T = np.tile(np.eye(4), (5, 1, 1))
    T[:, :3, :3], T[:, :3, 3] = core.matrix_from_quaternion(q), t
    canonical = core.quaternion_from_matrix(T[:, :3, :3]).tolist()
    assert ros_conversions.transform_msgs_from_matrices(T) == [
        Transform(translation=reference(Vector3, b), rotation=reference(Quaternion, a))
        for a, b in zip(canonical, t.tolist())]
    assert ros_conversions.pose_msgs_from_matrices(T) == [
        Pose(position=reference(Point, b), orientation=reference(Quaternion, a))
        for a, b in zip(canonical, t.tolist())]
    np.testing.assert_array_equal(ros_conversions.quaternions_from_msgs(
        ros_conversions.msgs_from_quaternions(q)), q)
    assert ros_conversions.quaternions_from_msgs([]).shape == (0, 4)
    rotations, translations = ros_conversions.rotations_translations_from_transform_msgs(
        ros_conversions.transform_msgs_from_matrices(T))
    np.testing.assert_array_equal(rotations, canonical)
    np.testing.assert_array_equal(translations, t)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.booleans(), max_size=40), st.sampled_from([
    (ConvertRotation.Response, 'gimbal_lock'), (ProjectPoints.Response, 'in_front'),
    (ProjectPoints.Response, 'in_image'), (BackprojectPixels.Response, 'converged')]))
def test_bool_bytes_are_the_public_list_s_message(flags, where):
    response_type, name = where
    for values in (flags, np.array(flags, dtype=bool)):
        built = response_type()
        ros_conversions.set_bool_sequence(built, name, values)
        decodes_to(built, response_type(**{name: list(flags)}))


def test_a_message_that_checks_its_fields_gets_the_list():
    response = ConvertRotation.Response(check_fields=True)
    ros_conversions.set_bool_sequence(response, 'gimbal_lock', np.array([1, 0, 1], dtype=bool))
    assert response.gimbal_lock == [True, False, True]


@pytest.mark.parametrize('count', [0, 1, 7])
def test_fills_write_the_public_fields(count):
    rng = np.random.default_rng(count)
    uv, depth = rng.normal(size=(count, 2)), rng.normal(size=count)
    front, image = depth > 0, rng.normal(size=count) > 0
    response = ProjectPoints.Response()
    ros_conversions.fill_projection(response, uv, depth, front, image)
    expected = ProjectPoints.Response(u=uv[:, 0].tolist(), v=uv[:, 1].tolist(),
                                      depth=depth.tolist(), in_front=front.tolist(),
                                      in_image=image.tolist())
    decodes_to(response, expected)
    points = rng.normal(size=(count, 3))
    response = BackprojectPixels.Response()
    ros_conversions.fill_backprojection(response, points, front)
    expected = BackprojectPixels.Response(points=[reference(Point, p) for p in points.tolist()],
                                          converged=front.tolist())
    decodes_to(response, expected)
    q = rng.normal(size=(count, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    result = core.representations_from_quaternion(q, 'xyz')
    response = ConvertRotation.Response()
    ros_conversions.fill_representations(response, result)
    expected = ConvertRotation.Response(
        matrices=np.ravel(result.matrices).tolist(),
        quaternions=[reference(Quaternion, r)
                     for r in np.reshape(result.q_xyzw, (-1, 4)).tolist()],
        euler_angles=np.ravel(result.euler_angles).tolist(),
        euler_angles_alternative=np.ravel(result.euler_alternative).tolist(),
        gimbal_lock=np.ravel(result.gimbal_lock).tolist(),
        axes=[reference(Vector3, r) for r in np.reshape(result.axes, (-1, 3)).tolist()],
        angles=np.ravel(result.angles).tolist(),
        rotation_vectors=[reference(Vector3, r)
                          for r in np.reshape(result.rotation_vectors, (-1, 3)).tolist()])
    decodes_to(response, expected)
