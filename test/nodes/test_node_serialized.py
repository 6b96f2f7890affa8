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
The serialized messages dh_pose_publisher publishes are the bytes of the messages it means.

No node runs here: the messages are built as the node builds them (and fuzzed: frame names,
sizes, poses, stamps), rewritten, and compared with ``serialize_message`` of the same message
filled field by field, byte for byte but for the alignment padding Fast CDR leaves
uninitialized, and decoded. The end-to-end tests of the node check what subscribers receive.
"""

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Pose, PoseArray, PoseStamped, TransformStamped
from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
from pose_tools import core
from pose_tools.nodes import serialized
from pose_tools.nodes.dh_pose_publisher import moving_hops, Outputs, relative_frames
from pose_tools.nodes.serialized import SerializedMessage
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from std_msgs.msg import Header
from tf2_msgs.msg import TFMessage

VALUES = {'base_frame': 'base_link', 'link_frame_prefix': 'dh_link',
          'end_effector_frame': 'tool0'}
floats = st.floats(allow_nan=False, width=64)
stamps = st.tuples(st.integers(-2**31, 2**31 - 1), st.integers(0, 2**32 - 1))


def padding(msg):
    """
    Return the offsets of the alignment padding in the CDR bytes of ``msg`` and their length.

    For the three types the node publishes (PoseStamped, PoseArray, TFMessage): CDR aligns
    each value to its size, counted from the end of the 4-byte encapsulation header.
    """
    gaps, at = set(), 4

    def take(size, align=4):
        nonlocal at
        while (at - 4) % align:
            gaps.add(at)
            at += 1
        at += size

    def text(value):
        take(4 + len(value.encode()) + 1)

    def header(h):
        take(8)
        text(h.frame_id)
    if isinstance(msg, PoseStamped):
        header(msg.header)
        take(56, 8)
    elif isinstance(msg, PoseArray):
        header(msg.header)
        take(4)
        for _ in msg.poses:
            take(56, 8)
    else:
        take(4)
        for transform in msg.transforms:
            header(transform.header)
            text(transform.child_frame_id)
            take(56, 8)
    return gaps, at


def assert_same_bytes(data, msg):
    """Assert that ``data`` is ``serialize_message(msg)`` but for alignment padding."""
    expected = serialize_message(msg)
    gaps, end = padding(msg)
    assert len(data) == len(expected) and end <= len(data)
    gaps |= set(range(end, len(data)))   # Fast CDR pads the end to 4 bytes
    differ = [k for k in range(len(data)) if data[k] != expected[k] and k not in gaps]
    assert not differ, differ


names = st.text(st.characters(blacklist_categories=('Cs',), blacklist_characters='\x00'),
                max_size=12)
any_floats = st.floats(width=64)
seven = st.lists(any_floats, min_size=7, max_size=7)


@settings(max_examples=150, deadline=None)
@given(st.sampled_from(['pose', 'links', 'tf']),
       st.lists(st.tuples(names, names, seven), min_size=1, max_size=9), stamps)
def test_rewritten_bytes_are_those_of_serialize_message_on_fuzzed_messages(kind, items, stamp):
    stamp = Time(sec=stamp[0], nanosec=stamp[1])
    frames = [(parent, child) for parent, child, _ in items]
    if kind == 'tf':
        def build():
            tf = TFMessage(transforms=[TransformStamped(header=Header(frame_id=p),
                                                        child_frame_id=c) for p, c in frames])
            return (tf, [t.header.stamp for t in tf.transforms],
                    [t.transform for t in tf.transforms])
    elif kind == 'links':
        def build():
            links = PoseArray(header=Header(frame_id=frames[0][0]),
                              poses=[Pose() for _ in items])
            return links, [links.header.stamp], links.poses
    else:
        items = items[:1]

        def build():
            pose = PoseStamped(header=Header(frame_id=frames[0][0]))
            return pose, [pose.header.stamp], [pose.pose]
    quaternions = [values[3:] for _, _, values in items]
    translations = [values[:3] for _, _, values in items]
    rewritten = SerializedMessage(*build())
    assert rewritten.serialized
    data = rewritten.write(stamp, quaternions, translations)
    plain = SerializedMessage(*build(), serialize=False)
    msg = plain.write(stamp, quaternions, translations)
    assert not plain.serialized and msg is plain._msg
    assert_same_bytes(data, msg)


def fill(messages, poses, stamp):
    """Rewrite every slot of the messages (poses reused cyclically); return them."""
    for message in messages:
        message.set_stamps(stamp)
        for index in range(len(message._poses)):
            values = poses[index % len(poses)]
            message.set_pose(index, values[3:], values[:3])
    return messages


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 9), st.lists(st.lists(floats, min_size=7, max_size=7), min_size=1,
                                   max_size=9), stamps)
def test_rewritten_bytes_equal_serialize_message(n_frames, poses, stamp_values):
    stamp = Time(sec=stamp_values[0], nanosec=stamp_values[1])
    outputs = Outputs(VALUES, n_frames)
    mine = fill([outputs.pose, outputs.links, outputs.tf], poses, stamp)
    # The same messages, built again and filled field by field (the fallback path).
    again = Outputs(VALUES, n_frames)
    plain = fill([SerializedMessage(m._msg, m._stamps, m._poses, serialize=False)
                  for m in (again.pose, again.links, again.tf)], poses, stamp)
    for rewritten, field_by_field in zip(mine, plain):
        assert rewritten.serialized and not field_by_field.serialized
        assert field_by_field.data() is field_by_field._msg
        data = rewritten.data()
        assert_same_bytes(data, field_by_field.data())
        assert deserialize_message(data, type(field_by_field._msg)) == field_by_field._msg


def test_subscribers_read_the_poses_and_stamps_written():
    chain = core.chain_from_preset('ur5e')
    frames = chain.link_transforms([0.1, -0.5, 0.6, 0.2, 0.3, 0.4])
    outputs = Outputs(VALUES, len(frames))
    stamp = Time(sec=1797074701, nanosec=659148713)
    outputs.links.set_stamps(stamp)
    q, t = core.quaternion_from_matrix(frames[:, :3, :3]), frames[:, :3, 3]
    for index in range(len(frames)):
        outputs.links.set_pose(index, q[index].tolist(), t[index].tolist())
    received = deserialize_message(outputs.links.data(), PoseArray)
    assert received.header.frame_id == 'base_link'
    assert (received.header.stamp.sec, received.header.stamp.nanosec) == (1797074701, 659148713)
    got = np.array([[p.position.x, p.position.y, p.position.z, p.orientation.x,
                     p.orientation.y, p.orientation.z, p.orientation.w]
                    for p in received.poses])
    np.testing.assert_array_equal(got, np.hstack([t, q]))
    tf = deserialize_message(outputs.tf.data(), TFMessage)
    names = ['base_link'] + [f'dh_link{i}' for i in range(1, 7)] + ['tool0']
    assert [x.header.frame_id for x in tf.transforms] == names[:-1]
    assert [x.child_frame_id for x in tf.transforms] == names[1:]
    # The node's /tf message holds the moving hops only: the six joints, not the tool.
    moving = Outputs(VALUES, len(frames), moving_hops(chain))
    tf = deserialize_message(moving.tf.data(), TFMessage)
    assert [x.child_frame_id for x in tf.transforms] == names[1:-1]


def test_relative_frames_are_the_parent_inverse_times_the_child():
    chain = core.chain_from_preset('panda')
    frames = chain.link_transforms(np.random.default_rng(3).uniform(-2, 2, 7))
    relative = relative_frames(frames)
    parents = np.concatenate([np.eye(4)[np.newaxis], frames[:-1]])
    np.testing.assert_allclose(relative, core.invert_transform(parents) @ frames, atol=1e-15)
    composed = np.eye(4)
    for index, frame in enumerate(relative):
        composed = composed @ frame
        np.testing.assert_allclose(composed, frames[index], atol=1e-14)
    assert (relative[:, 3] == [0.0, 0.0, 0.0, 1.0]).all()
    hops = [0, 3, 7]
    np.testing.assert_array_equal(relative_frames(frames, hops), relative[hops])


def test_twenty_thousand_poses_and_transforms_round_trip_exactly():
    count = 20_000
    values = np.random.default_rng(11).uniform(-1e3, 1e3, (count, 7))
    stamp = Time(sec=1797074701, nanosec=659148713)
    built = []
    for serialize in (True, False):
        links = PoseArray(header=Header(frame_id='base_link'),
                          poses=[Pose() for _ in range(count)])
        tf = TFMessage(transforms=[
            TransformStamped(header=Header(frame_id=f'f{i}'), child_frame_id=f'f{i + 1}')
            for i in range(count)])
        messages = [
            SerializedMessage(links, [links.header.stamp], links.poses, serialize=serialize),
            SerializedMessage(tf, [t.header.stamp for t in tf.transforms],
                              [t.transform for t in tf.transforms], serialize=serialize)]
        built.append(fill(messages, values.tolist(), stamp))
    for rewritten, field_by_field in zip(*built):
        assert rewritten.serialized and not field_by_field.serialized
        assert (deserialize_message(rewritten.data(), type(field_by_field._msg))
                == field_by_field._msg)
    received = deserialize_message(built[0][1].data(), TFMessage)
    t = received.transforms[-1]
    assert (t.header.frame_id, t.child_frame_id) == (f'f{count - 1}', f'f{count}')
    assert t.header.stamp == stamp
    assert [t.transform.translation.x, t.transform.rotation.w] == values[-1, [0, 6]].tolist()


def _marked_by_hand(pose, index):
    """Write the marker doubles of pose slot ``index`` into ``pose`` (a second occurrence)."""
    values = [serialized._marker_double(7 * index + k) for k in range(7)]
    pose.position.x, pose.position.y, pose.position.z = values[:3]
    (pose.orientation.x, pose.orientation.y, pose.orientation.z,
     pose.orientation.w) = values[3:]


@pytest.mark.parametrize('twice', [0, 2])
def test_a_pose_marker_occurring_twice_falls_back_to_the_message(twice):
    links = PoseArray(poses=[Pose() for _ in range(4)])
    # Slots are the first three poses; the fourth holds what it is given when serialized.
    assert SerializedMessage(links, [links.header.stamp], links.poses[:3]).serialized
    _marked_by_hand(links.poses[3], twice)
    message = SerializedMessage(links, [links.header.stamp], links.poses[:3])
    assert not message.serialized
    message.set_stamps(Time(sec=5, nanosec=6))
    message.set_pose(2, [0.0, 0.0, 0.0, 1.0], [1.0, 2.0, 3.0])
    assert message.data() is links
    assert links.header.stamp.sec == 5 and links.poses[2].position.y == 2.0


def test_a_stamp_marker_occurring_twice_falls_back_to_the_message():
    tf = TFMessage(transforms=[TransformStamped() for _ in range(3)])
    slots = [t.header.stamp for t in tf.transforms[:2]]
    poses = [t.transform for t in tf.transforms]
    assert SerializedMessage(tf, slots, poses).serialized
    tf.transforms[2].header.stamp.sec, tf.transforms[2].header.stamp.nanosec = (
        serialized._marker_stamp(1))
    assert not SerializedMessage(tf, slots, poses).serialized
    assert isinstance(SerializedMessage(tf, slots, poses).data(), TFMessage)


def test_locate_all_returns_every_offset_and_rejects_a_copied_marker():
    links = PoseArray(poses=[Pose() for _ in range(2)])
    links.header.frame_id = 'x' * 3
    message = SerializedMessage(links, [links.header.stamp], links.poses)
    assert message.serialized
    data = bytes(message.buffer)
    offset = message._pose_offsets[1]
    doubled = data[:offset] + data[offset:offset + 56] + data[offset:]
    with pytest.raises(ValueError):
        serialized._locate_all(doubled, serialized._POSE_MARKERS, serialized._pose_index, 2)
    assert serialized._locate_all(data, serialized._POSE_MARKERS, serialized._pose_index,
                                  2) == message._pose_offsets
