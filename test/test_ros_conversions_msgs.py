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
The messages of floats that ``pose_tools.ros_conversions`` builds slot by slot.

They must be the messages the constructor and setters build: equal, serialized to the same
bytes, printed the same, copyable and settable; and the setter path (taken when
ROS_PYTHON_CHECK_FIELDS=1) must give the same.
"""

import copy
import importlib

from geometry_msgs.msg import Point, Pose, Quaternion, Transform, Vector3
from hypothesis import given, strategies as st
import numpy as np
from pose_tools import ros_conversions
from pose_tools_interfaces.srv import ConvertRotation
import pytest
from rclpy.serialization import deserialize_message, serialize_message

FLOATS = st.floats(allow_nan=True, allow_infinity=True, width=64)


def reference(msg_type, values):
    """Build a message the public way: keyword arguments of the constructor."""
    return msg_type(**dict(zip('xyzw', values)))


@pytest.fixture(params=['slots', 'setters'])
def conversions(request, monkeypatch):
    """ros_conversions as imported (slots) and as ROS_PYTHON_CHECK_FIELDS=1 imports it."""
    if request.param == 'setters':
        monkeypatch.setenv('ROS_PYTHON_CHECK_FIELDS', '1')
    module = importlib.reload(ros_conversions)
    assert module.WRITE_SLOTS == (request.param == 'slots')
    yield module
    monkeypatch.delenv('ROS_PYTHON_CHECK_FIELDS', raising=False)
    importlib.reload(ros_conversions)


def test_slots_are_written_in_this_ros():
    assert importlib.reload(ros_conversions).WRITE_SLOTS  # else the fast path is never tested


@given(values=st.tuples(FLOATS, FLOATS, FLOATS, FLOATS))
def test_built_messages_equal_the_constructor_s(values):
    for msg_type, built in ((Point, ros_conversions.xyz_msg(Point, *values[:3])),
                            (Vector3, ros_conversions.xyz_msg(Vector3, *values[:3])),
                            (Quaternion, ros_conversions.quaternion_msg(*values))):
        expected = reference(msg_type, values[:3] if msg_type is not Quaternion else values)
        assert type(built) is msg_type
        assert serialize_message(built) == serialize_message(expected)
        assert repr(built) == repr(expected)
        if not np.isnan(values).any():
            assert built == expected and copy.deepcopy(built) == expected


def test_built_messages_behave_as_messages(conversions):
    q = conversions.quaternion_msg(0.1, 0.2, 0.3, 0.9)
    assert (q.x, q.y, q.z, q.w) == (0.1, 0.2, 0.3, 0.9)
    q.x = 0.5  # the setter works on a built message
    assert q.x == 0.5 and q != Quaternion(x=0.1, y=0.2, z=0.3, w=0.9)
    back = deserialize_message(serialize_message(q), Quaternion)
    assert back == q
    p = conversions.xyz_msg(Point, 1.0, 2.0, 3.0)
    assert Pose(position=p).position == Point(x=1.0, y=2.0, z=3.0)


def test_batch_builders_give_the_same_messages_either_way(conversions):
    rng = np.random.default_rng(4)
    q, t = rng.normal(size=(5, 4)), rng.normal(size=(5, 3))
    assert conversions.msgs_from_quaternions(q) == [reference(Quaternion, r) for r in q.tolist()]
    assert conversions.vector3_msgs_from_array(t) == [reference(Vector3, r) for r in t.tolist()]
    # Flat lists of floats (the core's as_lists) and nested lists give the same messages.
    for values in (q.ravel().tolist(), q.tolist()):
        assert conversions.msgs_from_quaternions(values) == conversions.msgs_from_quaternions(q)
    for values in (t.ravel().tolist(), t.tolist()):
        assert conversions.vector3_msgs_from_array(values) == \
            conversions.vector3_msgs_from_array(t)
    assert conversions.point_msgs_from_array(t) == [reference(Point, r) for r in t.tolist()]
    assert conversions.point_msgs_from_floats(t.tolist()) == [reference(Point, r)
                                                              for r in t.tolist()]
    T = np.tile(np.eye(4), (2, 1, 1))
    T[:, :3, 3] = t[:2]
    assert conversions.transform_msgs_from_matrices(T) == [
        Transform(translation=reference(Vector3, r)) for r in t[:2].tolist()]
    assert conversions.pose_msgs_from_matrices(T) == [
        Pose(position=reference(Point, r)) for r in t[:2].tolist()]
    response = ConvertRotation.Response(quaternions=conversions.msgs_from_quaternions(q))
    assert deserialize_message(serialize_message(response), ConvertRotation.Response) == \
        ConvertRotation.Response(quaternions=[reference(Quaternion, r) for r in q.tolist()])


@pytest.mark.parametrize('check_fields', (False, True))
def test_bool_sequences_from_lists_and_arrays(check_fields):
    for values in ([True, False, True], np.array([1, 0, 1], dtype=bool), []):
        response = ConvertRotation.Response(check_fields=check_fields)
        ros_conversions.set_bool_sequence(response, 'gimbal_lock', values)
        # Bytes where the message takes them, else the list (a checking message refuses bytes).
        if len(values):
            assert type(response.gimbal_lock) is (list if check_fields else bytes)
        back = deserialize_message(serialize_message(response), ConvertRotation.Response)
        assert list(back.gimbal_lock) == list(np.asarray(values, dtype=bool).tolist())
