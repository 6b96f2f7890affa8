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
End-to-end tests of TF as tf2 users expect it: moving links on /tf, the rest on /tf_static.

Real node processes (dh_pose_publisher with the panda preset and with a custom table,
camera_projector) run for a few seconds before this process subscribes to ``/tf_static``
the way a tf2 listener does (transient local): the static transforms must still arrive, with
exact frame names and values computed here from the DH formulas and scipy. Joint states are
published from this process; each ``/tf`` message must carry exactly the moving hops, and
the hops of both topics must compose to ``end_effector_pose``.
"""

import math

from geometry_msgs.msg import PoseStamped
import numpy as np
from pose_tools import core
from pose_tools.nodes.dh_pose_publisher import moving_hops, relative_frames, static_hops
from pose_tools_interfaces.srv import ComputeForwardKinematics, ProjectPoints
import pytest
from rcl_interfaces.srv import SetParameters
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from ros_harness import pose_matrix, serving, Subscription, transform_matrix
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import JointState
from tf2_msgs.msg import TFMessage

#: What a tf2 listener asks of /tf_static (tf2_ros StaticListenerQoS, depth aside).
LATE_QOS = QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)
UPDATES_QOS = QoSProfile(depth=10, history=HistoryPolicy.KEEP_LAST,
                         reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
#: How long a node runs before the late subscriber appears (s).
UP_BEFORE_SUBSCRIBING = 3.0
#: How long to wait for a message that must not come (s).
QUIET = 2.0
# A custom standard-DH table: fixed first link (its hop carries the base transform), a fixed
# link in the middle, a prismatic joint, non-trivial base and tool transforms, own frames.
CUSTOM = {
    'robot_model': '', 'dh_convention': 'standard', 'joint_names': ['j1', 'j2', 'j3'],
    'joint_types': ['fixed', 'revolute', 'fixed', 'prismatic', 'revolute'],
    'a': [0.1, 0.3, 0.05, 0.0, 0.2], 'alpha': [0.0, math.pi / 2, -0.3, 0.0, 0.7],
    'd': [0.4, 0.0, 0.12, 0.2, 0.05], 'theta': [0.25, 0.0, -0.6, 0.1, 0.0],
    'base_transform': [0.5, -0.2, 0.1, 0.1, 0.2, 0.3, 0.9],
    'tool_transform': [0.0, 0.01, 0.15, 0.0, 0.0, 0.3826834323650898, 0.9238795325112867],
    'base_frame': 'table', 'link_frame_prefix': 'seg', 'end_effector_frame': 'gripper'}
CAMERA_POSE = [1.0, -2.0, 3.0, 0.2, -0.4, 0.1, 1.5]   # quaternion not unit on purpose


def dh_matrix(convention, a, alpha, d, theta):
    """Return A_i of one DH row: standard Rz Tz Tx Rx, modified Rx Tx Rz Tz."""
    def rz(angle):
        T = np.eye(4)
        T[:3, :3] = Rotation.from_euler('z', angle).as_matrix()
        return T

    def rx(angle):
        T = np.eye(4)
        T[:3, :3] = Rotation.from_euler('x', angle).as_matrix()
        return T

    tz, tx = np.eye(4), np.eye(4)
    tz[2, 3], tx[0, 3] = d, a
    if convention == 'standard':
        return rz(theta) @ tz @ tx @ rx(alpha)
    return rx(alpha) @ tx @ rz(theta) @ tz


def pose7_matrix(values):
    """Return the 4x4 matrix of ``x y z qx qy qz qw`` (scipy normalizes the quaternion)."""
    T = np.eye(4)
    T[:3, :3] = Rotation.from_quat(values[3:]).as_matrix()
    T[:3, 3] = values[:3]
    return T


def table_of(model):
    """Return the table and frame parameters of a preset or of CUSTOM."""
    if model == 'custom':
        return dict(CUSTOM)
    return {**core.load_preset(model), 'base_frame': 'base_link',
            'link_frame_prefix': 'dh_link', 'end_effector_frame': 'tool0'}


def chain_frames(values):
    """Return the TF frames of a table: base_frame, <prefix>1 ... <prefix>n, end effector."""
    n = len(values['a'])
    return ([values['base_frame']] + [f'{values["link_frame_prefix"]}{i}'
                                      for i in range(1, n + 1)] + [values['end_effector_frame']])


def expected_static(values):
    """Return {(parent, child): T} of the hops that do not move: fixed links and the tool."""
    frames = chain_frames(values)
    expected = {}
    for k, kind in enumerate(values['joint_types']):
        if kind == 'fixed':
            A = dh_matrix(values['dh_convention'], values['a'][k], values['alpha'][k],
                          values['d'][k], values['theta'][k])
            if k == 0:
                A = pose7_matrix(values['base_transform']) @ A
            expected[(frames[k], frames[k + 1])] = A
    expected[(frames[-2], frames[-1])] = pose7_matrix(values['tool_transform'])
    return expected


def hops(message):
    """Return {(parent, child): 4x4} of a TFMessage, checking that no hop repeats."""
    result = {(t.header.frame_id, t.child_frame_id): transform_matrix(t.transform)
              for t in message.transforms}
    assert len(result) == len(message.transforms), message
    return result


def late_static(client, frames, count=1):
    """Subscribe /tf_static now, as a late tf2 listener; return the messages naming ``frames``."""
    late = Subscription(client, TFMessage, '/tf_static', LATE_QOS)
    mine = lambda: [m for m in late.messages  # noqa: E731
                    if {t.header.frame_id for t in m.transforms} & set(frames)]
    assert client.spin_until(lambda: len(mine()) >= count, 10.0), late.messages
    client.spin_for(0.3)
    return mine()


def set_parameters(client, node, parameters):
    """Set parameters of the node's only node; return the results."""
    name = node.name(f'{node.executable}/set_parameters')
    return client.call(SetParameters, name, SetParameters.Request(
        parameters=[Parameter(k, value=v).to_parameter_msg() for k, v in parameters.items()]
    )).results


def dh_params(tmp_path, values):
    """Write a parameter file of ``values`` for dh_pose_publisher; return its ros arguments."""
    lines = ['/**:', '  ros__parameters:']
    for key, value in values.items():
        if key in ('lower_limits', 'upper_limits', 'description'):
            continue
        lines.append(f'    {key}: {value!r}' if not isinstance(value, str)
                     else f'    {key}: "{value}"')
    path = tmp_path / 'dh.yaml'
    path.write_text('\n'.join(lines).replace("'", '"') + '\n')
    return ['--params-file', str(path)]


def dh_services():
    return [(ComputeForwardKinematics, 'compute_fk'),
            (SetParameters, 'dh_pose_publisher/set_parameters')]


@pytest.mark.parametrize('convention', ['standard', 'modified'])
def test_static_hops_are_the_hops_of_the_chain_frames(convention):
    """Without ROS: the hops computed from their rows equal the chain's frames' relatives."""
    rng = np.random.default_rng(7)
    n = 6
    table = {'dh_convention': convention, 'joint_names': ['j1', 'j2'],
             'joint_types': ['fixed', 'revolute', 'fixed', 'fixed', 'prismatic', 'fixed'],
             'a': rng.uniform(-1, 1, n).tolist(), 'alpha': rng.uniform(-3, 3, n).tolist(),
             'd': rng.uniform(-1, 1, n).tolist(), 'theta': rng.uniform(-3, 3, n).tolist(),
             'base_transform': [0.1, 0.2, 0.3, 0.1, 0.2, 0.3, 0.9],
             'tool_transform': [0.3, -0.2, 0.1, 0.5, 0.2, -0.3, 0.9],
             'lower_limits': [], 'upper_limits': []}
    chain = core.chain_from_parameters(table)
    assert moving_hops(chain).tolist() == [1, 4]
    fixed = [0, 2, 3, 5, 6]
    relative = relative_frames(chain.link_transforms(rng.uniform(-1, 1, 2)))
    np.testing.assert_allclose(static_hops(chain, fixed), relative[fixed], rtol=0, atol=1e-14)
    values = {**table, 'base_frame': 'b', 'link_frame_prefix': 'l', 'end_effector_frame': 'e'}
    expected = expected_static(values)
    np.testing.assert_allclose(static_hops(chain, fixed), list(expected.values()), rtol=0,
                               atol=1e-15)
    # The tool hop is the tool transform itself, bit for bit.
    assert (static_hops(chain, fixed)[-1] == chain.tool_transform).all()


@pytest.mark.parametrize('model', ['panda', 'custom'])
def test_late_subscriber_gets_the_static_hops_and_tf_the_moving_ones(domain_id, tmp_path,
                                                                     model):
    values = table_of(model)
    frames = chain_frames(values)
    expected = expected_static(values)
    with serving(domain_id, 'dh_pose_publisher', dh_services(),
                 ros_args=dh_params(tmp_path, values)) as (node, client):
        client.spin_for(UP_BEFORE_SUBSCRIBING)
        (static,) = late_static(client, frames)
        got = hops(static)
        # All static hops in one message, exactly the fixed links and the tool.
        assert list(got) == list(expected)
        for pair, T in expected.items():
            np.testing.assert_allclose(got[pair], T, rtol=0, atol=1e-12, err_msg=str(pair))
        assert static.transforms[0].header.stamp.sec > 0   # the time of publication

        poses = Subscription(client, PoseStamped, node.name('end_effector_pose'))
        tf = Subscription(client, TFMessage, '/tf')
        publisher = client.node.create_publisher(JointState, node.name('joint_states'), 10)
        assert client.spin_until(lambda: publisher.get_subscription_count() > 0, 20.0)
        q = np.random.default_rng(5).uniform(-1.2, 1.2, len(values['joint_names']))
        msg = JointState(name=values['joint_names'], position=q.tolist())
        msg.header.stamp.sec, msg.header.stamp.nanosec = 1234, 5678
        assert client.spin_until(
            lambda: publisher.publish(msg) or (bool(poses.messages) and bool(tf.messages)),
            10.0)
        client.spin_for(0.3)
        moving = [k for k, kind in enumerate(values['joint_types']) if kind != 'fixed']
        for message in tf.messages:
            assert [(t.header.frame_id, t.child_frame_id) for t in message.transforms] == \
                [(frames[k], frames[k + 1]) for k in moving]
            assert {(t.header.stamp.sec, t.header.stamp.nanosec)
                    for t in message.transforms} == {(1234, 5678)}
        # Each hop is on exactly one of the topics; together they reach the end effector.
        dynamic = hops(tf.messages[-1])
        assert not set(dynamic) & set(got)
        assert set(dynamic) | set(got) == set(zip(frames, frames[1:]))
        composed = np.eye(4)
        for pair in zip(frames, frames[1:]):
            composed = composed @ (dynamic[pair] if pair in dynamic else got[pair])
        np.testing.assert_allclose(composed, pose_matrix(poses.messages[-1].pose), rtol=0,
                                   atol=1e-12)
        table = {key: values[key] for key in core.PARAMETER_KEYS if key in values}
        np.testing.assert_allclose(
            composed, core.forward_kinematics(core.chain_from_parameters(table), q), rtol=0,
            atol=1e-12)


def test_dh_static_hops_follow_parameter_changes(domain_id, tmp_path):
    values = table_of('custom')
    frames = chain_frames(values)
    with serving(domain_id, 'dh_pose_publisher', dh_services(),
                 ros_args=dh_params(tmp_path, values)) as (node, client):
        updates = Subscription(client, TFMessage, '/tf_static', UPDATES_QOS)
        assert client.spin_until(lambda: len(updates.messages) == 1, 10.0)
        # A new tool transform: one new message, all static hops, the tool's new value.
        tool = [0.1, 0.2, 0.3, 0.0, 0.0, 0.0, 1.0]
        assert set_parameters(client, node, {'tool_transform': tool})[0].successful
        assert client.spin_until(lambda: len(updates.messages) == 2, 10.0)
        values['tool_transform'] = tool
        got = hops(updates.messages[-1])
        assert list(got) == list(expected_static(values))
        for pair, T in expected_static(values).items():
            np.testing.assert_allclose(got[pair], T, rtol=0, atol=1e-12)
        # A rejected update, and one that leaves the static hops as they are, send nothing.
        result = set_parameters(client, node, {'tool_transform': [0.0] * 7})[0]
        assert not result.successful and result.reason.startswith('tool_transform'), \
            result.reason
        d = list(values['d'])
        d[1] = 0.33   # the revolute link 2 (its hop is on /tf)
        assert all(r.successful for r in set_parameters(
            client, node, {'d': d, 'markers_max_rate': 5.0}))
        client.spin_for(QUIET)
        assert len(updates.messages) == 2
        # A fixed link's new offset, and a new prefix, reach /tf_static.
        d[2] = 0.5
        assert set_parameters(client, node, {'d': d})[0].successful
        assert client.spin_until(lambda: len(updates.messages) == 3, 10.0)
        values['d'] = d
        got = hops(updates.messages[-1])
        np.testing.assert_allclose(got[('seg2', 'seg3')],
                                   expected_static(values)[('seg2', 'seg3')], atol=1e-12)
        assert set_parameters(client, node, {'link_frame_prefix': 'part'})[0].successful
        assert client.spin_until(lambda: len(updates.messages) == 4, 10.0)
        assert list(hops(updates.messages[-1])) == [('table', 'part1'), ('part2', 'part3'),
                                                    ('part5', 'gripper')]
        # publish_tf off: nothing; on again: the hops once more.
        assert set_parameters(client, node, {'publish_tf': False})[0].successful
        assert set_parameters(client, node, {'link_frame_prefix': 'seg'})[0].successful
        client.spin_for(QUIET)
        assert len(updates.messages) == 4
        assert set_parameters(client, node, {'publish_tf': True})[0].successful
        assert client.spin_until(lambda: len(updates.messages) == 5, 10.0)
        assert list(hops(updates.messages[-1])) == list(expected_static(values))
        assert frames[1] == 'seg1'


def assert_camera_message(message, pose, world='world', camera='cam_optical'):
    """Check the one transform of a camera_projector /tf_static message, values exact."""
    (t,) = message.transforms
    assert (t.header.frame_id, t.child_frame_id) == (world, camera)
    p, r = t.transform.translation, t.transform.rotation
    assert [p.x, p.y, p.z] == pose[:3]
    # The normalized parameter quaternion, its sign kept.
    np.testing.assert_allclose([r.x, r.y, r.z, r.w], Rotation.from_quat(pose[3:]).as_quat(),
                               rtol=0, atol=1e-15)
    assert math.isclose(math.hypot(r.x, r.y, r.z, r.w), 1.0, abs_tol=1e-15)


def test_camera_pose_on_tf_static_late_and_after_every_change(domain_id):
    with serving(domain_id, 'camera_projector', [
            (ProjectPoints, 'project_points'),
            (SetParameters, 'camera_projector/set_parameters')],
            ros_args=['-p', 'world_frame:=world', '-p', 'camera_frame:=cam_optical',
                      '-p', f'camera_pose:={CAMERA_POSE}']) as (node, client):
        client.spin_for(UP_BEFORE_SUBSCRIBING)
        (static,) = late_static(client, ['world'])
        assert_camera_message(static, CAMERA_POSE)
        first_stamp = static.transforms[0].header.stamp
        assert first_stamp.sec > 0

        updates = Subscription(client, TFMessage, '/tf_static', UPDATES_QOS)
        assert client.spin_until(lambda: len(updates.messages) == 1, 10.0)
        new_pose = [0.5, 0.25, -1.0, 0.0, 0.0, -3.0, 4.0]
        assert set_parameters(client, node, {'camera_pose': new_pose})[0].successful
        assert client.spin_until(lambda: len(updates.messages) == 2, 10.0)
        assert_camera_message(updates.messages[-1], new_pose)
        stamp = updates.messages[-1].transforms[0].header.stamp
        assert (stamp.sec, stamp.nanosec) >= (first_stamp.sec, first_stamp.nanosec)
        assert set_parameters(client, node, {'camera_frame': 'cam2'})[0].successful
        assert client.spin_until(lambda: len(updates.messages) == 3, 10.0)
        assert_camera_message(updates.messages[-1], new_pose, camera='cam2')
        assert set_parameters(client, node, {'world_frame': 'map'})[0].successful
        assert client.spin_until(lambda: len(updates.messages) == 4, 10.0)
        assert_camera_message(updates.messages[-1], new_pose, 'map', 'cam2')
        # Rejected updates (a zero quaternion, the camera frame equal to the world frame) and
        # changes of the intrinsics publish nothing new.
        for bad in ({'camera_pose': [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]},
                    {'camera_frame': 'map'}):
            result = set_parameters(client, node, bad)[0]
            assert not result.successful and result.reason.startswith(next(iter(bad))), \
                result.reason
        assert set_parameters(client, node, {'fx': 600.0})[0].successful
        client.spin_for(QUIET)
        assert len(updates.messages) == 4
        # publish_tf off: a new pose is not sent; on again: it is.
        assert set_parameters(client, node, {'publish_tf': False})[0].successful
        assert set_parameters(client, node, {'camera_pose': CAMERA_POSE})[0].successful
        client.spin_for(QUIET)
        assert len(updates.messages) == 4
        assert set_parameters(client, node, {'publish_tf': True})[0].successful
        assert client.spin_until(lambda: len(updates.messages) == 5, 10.0)
        assert_camera_message(updates.messages[-1], CAMERA_POSE, 'map', 'cam2')
        # A listener starting now gets only the latest message (depth 1).
        (latest,) = late_static(client, ['map'])
        assert_camera_message(latest, CAMERA_POSE, 'map', 'cam2')


def test_camera_publish_tf_false_sends_nothing(domain_id):
    with serving(domain_id, 'camera_projector', [(ProjectPoints, 'project_points')],
                 ros_args=['-p', 'publish_tf:=false']) as (node, client):
        client.spin_for(UP_BEFORE_SUBSCRIBING)
        late = Subscription(client, TFMessage, '/tf_static', LATE_QOS)
        client.spin_for(QUIET)
        assert late.messages == []
