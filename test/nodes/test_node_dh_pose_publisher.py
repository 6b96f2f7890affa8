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
End-to-end tests of dh_pose_publisher: real node process, publisher processes, echo in pytest.

The node runs the UR5e preset from config/ur5e.yaml. Joint states come from separate
publisher processes (shuffled, split over two publishers, bad messages mixed in); this test
process subscribes to every output and calls compute_fk.
"""

import json
import math
import pathlib
import re

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseArray, PoseStamped
import numpy as np
from pose_tools import core
from pose_tools_interfaces.srv import ComputeForwardKinematics
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, SetParameters
from rclpy.qos import DurabilityPolicy, QoSProfile
from ros_harness import NodeProcess, ScriptProcess, serving, Subscription, unique_namespace
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import JointState
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import MarkerArray

ROOT = pathlib.Path(__file__).resolve().parents[2]
UR5E_PARAMS = ['--params-file', str(ROOT / 'config' / 'ur5e.yaml')]
UR5E = ['shoulder_pan_joint', 'shoulder_lift_joint', 'elbow_joint', 'wrist_1_joint',
        'wrist_2_joint', 'wrist_3_joint']
# UR5e tool0 at q = 0 from the published DH table (standard DH):
# x = a2 + a3, y = -(d4 + d6), z = d1 - d5.
UR5E_HOME = (-0.425 - 0.3922, -(0.1333 + 0.0996), 0.1625 - 0.0997)
#: A tf2 listener's /tf_static subscription: it gets what was sent before it started.
TF_STATIC_QOS = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)


def matrix_of(pose):
    T = np.eye(4)
    o = pose.orientation
    T[:3, :3] = Rotation.from_quat([o.x, o.y, o.z, o.w]).as_matrix()
    T[:3, 3] = [pose.position.x, pose.position.y, pose.position.z]
    return T


@pytest.fixture(scope='module')
def ros(domain_id):
    with serving(domain_id, 'dh_pose_publisher', [(ComputeForwardKinematics, 'compute_fk')],
                 ros_args=UR5E_PARAMS) as node_and_client:
        yield node_and_client


def compute_fk(ros, names, positions, **flags):
    node, client = ros
    request = ComputeForwardKinematics.Request(**flags)
    request.joint_state.name = list(names)
    request.joint_state.position = [float(v) for v in positions]
    return client.call(ComputeForwardKinematics, node.name('compute_fk'), request)


def publish(ros, tmp_path, messages, name='plan', linger=1.0):
    """Start a publisher process for ``messages``; return it (call finish())."""
    node, _ = ros
    plan = tmp_path / f'{name}.json'
    plan.write_text(json.dumps({'messages': messages, 'linger': linger}))
    return ScriptProcess('publish_joint_states.py', node_domain(ros),
                         [plan, node.name('joint_states')])


def node_domain(ros):
    return ros[1].context.get_domain_id()


def state(names, positions, stamp=(0, 0), sleep=0.0):
    return {'name': list(names), 'position': list(positions), 'stamp': list(stamp),
            'sleep': sleep}


def test_home_pose_matches_published_table(ros):
    response = compute_fk(ros, UR5E, [0.0] * 6)
    assert response.success, response.message
    p = response.end_effector_pose.pose.position
    np.testing.assert_allclose([p.x, p.y, p.z], UR5E_HOME, atol=1e-12)
    assert response.end_effector_pose.header.frame_id == 'base'
    stamp = response.end_effector_pose.header.stamp
    assert stamp.sec > 0, 'a zero request stamp is replaced by now()'
    np.testing.assert_allclose(np.reshape(response.matrix, (4, 4))[:3, 3], UR5E_HOME,
                               atol=1e-12)


def test_compute_fk_shuffled_names_links_jacobian(ros):
    rng = np.random.default_rng(5)
    q = rng.uniform(-2, 2, 6)
    order = rng.permutation(6)
    chain = core.chain_from_preset('ur5e')
    response = compute_fk(ros, [UR5E[i] for i in order], q[order], include_link_poses=True,
                          include_jacobian=True)
    assert response.success, response.message
    np.testing.assert_allclose(np.reshape(response.matrix, (4, 4)),
                               core.forward_kinematics(chain, q), atol=1e-12)
    assert len(response.link_poses) == 7
    frames = core.link_transforms(chain, q)
    for pose, frame in zip(response.link_poses, frames):
        assert pose.header.frame_id == 'base'
        np.testing.assert_allclose(matrix_of(pose.pose), frame, atol=1e-9)
    np.testing.assert_allclose(np.reshape(response.jacobian, (6, 6)), core.jacobian(chain, q),
                               atol=1e-12)
    assert list(response.joint_names) == UR5E
    assert list(response.out_of_limits) == [False] * 6
    unnamed = compute_fk(ros, [], q)
    assert unnamed.success, unnamed.message
    np.testing.assert_allclose(unnamed.matrix, response.matrix, atol=1e-15)


def test_compute_fk_limits_and_unknown_names(ros):
    response = compute_fk(ros, UR5E + ['gripper_joint'], [0, 0, 4.0, 0, 0, 0, 0.02])
    assert response.success, response.message
    assert list(response.out_of_limits) == [False, False, True, False, False, False]
    assert 'out of limits: elbow_joint' in response.message
    assert 'gripper_joint' in response.message


@pytest.mark.parametrize('names, positions, needle', [
    (UR5E[:5], [0.0] * 5, r'^joint_state\.name: missing joint\(s\) wrist_3_joint$'),
    (UR5E, [0, 0, math.nan, 0, 0, 0],
     r'^joint_state\.position\[2\] \(joint elbow_joint\) is not finite \(nan\)$'),
    (UR5E, [0, 0, 0, math.inf, 0, 0],
     r'^joint_state\.position\[3\] \(joint wrist_1_joint\) is not finite \(inf\)$'),
    (UR5E, [0.0] * 5, r'^joint_state\.position: 6 names but 5 positions$'),
    ([], [0.0] * 4, r'^joint_state\.position has 4 values; expected 6 \(configured order: '
                    r'shoulder_pan_joint, .*, wrist_3_joint\) or give names$'),
])
def test_compute_fk_bad_requests(ros, names, positions, needle):
    response = compute_fk(ros, names, positions)
    assert not response.success
    assert re.search(needle, response.message), response.message
    assert compute_fk(ros, UR5E, [0.0] * 6).success


def test_topics_from_split_publishers_with_bad_messages(ros, tmp_path):
    node, client = ros
    poses = Subscription(client, PoseStamped, node.name('end_effector_pose'))
    links = Subscription(client, PoseArray, node.name('link_poses'))
    markers = Subscription(client, MarkerArray, node.name('robot_markers'))
    tf = Subscription(client, TFMessage, '/tf')
    tf_static = Subscription(client, TFMessage, '/tf_static', TF_STATIC_QOS)
    diagnostics = Subscription(client, DiagnosticArray, '/diagnostics')
    client.spin_for(0.5)
    rng = np.random.default_rng(11)
    targets = rng.uniform(-1.5, 1.5, (5, 6))
    arm, wrist = [0, 2, 1], [5, 3, 4]   # shuffled halves
    first = [state([UR5E[i] for i in arm], targets[0][arm], (100, 0), 0.05)]
    # Bad messages between good ones: NaN, mismatched lengths, no names.
    bad = [state(UR5E[:2], [0.1, math.nan], (100, 1)), state(UR5E, [0.0] * 5, (100, 2)),
           state([], [], (100, 3))]
    good_arm = [state([UR5E[i] for i in arm], targets[k][arm], (101 + k, 0), 0.05)
                for k in range(1, 5)]
    good_wrist = [state([UR5E[i] for i in wrist] + ['gripper_joint'],
                        list(targets[k][wrist]) + [0.0], (101 + k, 500), 0.05)
                  for k in range(0, 5)]
    publisher_a = publish(ros, tmp_path, first + bad + good_arm, 'arm')
    publisher_b = publish(ros, tmp_path, good_wrist, 'wrist')
    assert publisher_a.finish() == 0, publisher_a.log()
    assert publisher_b.finish() == 0, publisher_b.log()
    assert poses.wait_for_count(client, 1)
    client.spin_for(1.0)
    chain = core.chain_from_preset('ur5e')
    expected = core.forward_kinematics(chain, targets[4])
    last = poses.messages[-1]
    np.testing.assert_allclose(matrix_of(last.pose), expected, atol=1e-9)
    assert last.header.frame_id == 'base'
    # Every published pose carries the stamp of the joint state that produced it.
    stamps = {(m.header.stamp.sec, m.header.stamp.nanosec) for m in poses.messages}
    allowed = {(100, 0)} | {(101 + k, 0) for k in range(1, 5)} | \
        {(101 + k, 500) for k in range(5)}
    assert stamps <= allowed, stamps
    assert (100, 1) not in stamps and (100, 2) not in stamps
    np.testing.assert_allclose(matrix_of(links.messages[-1].poses[-1]), expected, atol=1e-9)
    assert len(links.messages[-1].poses) == 7
    assert markers.messages, 'robot_markers published'
    strip = markers.messages[-1].markers[0]
    assert len(strip.points) == 8
    # The chain base -> dh_link1 ... dh_link6 -> tool0 composes to the end-effector pose: the
    # six joints on /tf, the tool transform on /tf_static.
    latest = {}
    names = ['base'] + [f'dh_link{i}' for i in range(1, 7)] + ['tool0']
    for message in tf.messages:
        assert [t.child_frame_id for t in message.transforms] == names[1:-1]
        for t in message.transforms:
            latest[(t.header.frame_id, t.child_frame_id)] = t
    assert [(t.header.frame_id, t.child_frame_id) for t in tf_static.messages[-1].transforms] \
        == [('dh_link6', 'tool0')]
    latest[('dh_link6', 'tool0')] = tf_static.messages[-1].transforms[0]
    composed = np.eye(4)
    for parent, child in zip(names, names[1:]):
        t = latest[(parent, child)].transform
        T = np.eye(4)
        T[:3, :3] = Rotation.from_quat([t.rotation.x, t.rotation.y, t.rotation.z,
                                        t.rotation.w]).as_matrix()
        T[:3, 3] = [t.translation.x, t.translation.y, t.translation.z]
        composed = composed @ T
    np.testing.assert_allclose(composed, expected, atol=1e-9)
    # Diagnostics count the three dropped messages and name the unknown joint.
    assert diagnostics.wait_for_count(client, 1, timeout=3.0)
    client.spin_for(1.2)
    mine = [s for m in diagnostics.messages for s in m.status
            if s.name.startswith(node.namespace + '/dh_pose_publisher')]
    values = {kv.key: kv.value for kv in mine[-1].values}
    assert values['dropped'] == '3', values
    assert values['unknown_joints'] == 'gripper_joint'
    assert values['missing_joints'] == ''


def test_bad_runtime_update_refused_good_one_applied(ros):
    node, client = ros
    set_name = node.name('dh_pose_publisher/set_parameters')
    get_name = node.name('dh_pose_publisher/get_parameters')
    client.wait_for_service(SetParameters, set_name)
    bad_a = Parameter(name='a', value=ParameterValue(
        type=ParameterType.PARAMETER_DOUBLE_ARRAY, double_array_value=[0.0, 1.0]))
    result = client.call(SetParameters, set_name, SetParameters.Request(parameters=[bad_a]))
    assert not result.results[0].successful
    assert 'a has 2' in result.results[0].reason or 'a:' in result.results[0].reason, \
        result.results[0].reason
    kept = client.call(GetParameters, get_name, GetParameters.Request(names=['a']))
    np.testing.assert_allclose(kept.values[0].double_array_value,
                               [0.0, -0.425, -0.3922, 0.0, 0.0, 0.0])
    assert compute_fk(ros, UR5E, [0.0] * 6).success
    read_only = Parameter(name='robot_model', value=ParameterValue(
        type=ParameterType.PARAMETER_STRING, string_value='panda'))
    result = client.call(SetParameters, set_name, SetParameters.Request(parameters=[read_only]))
    assert not result.results[0].successful
    tool = Parameter(name='tool_transform', value=ParameterValue(
        type=ParameterType.PARAMETER_DOUBLE_ARRAY,
        double_array_value=[0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 1.0]))
    result = client.call(SetParameters, set_name, SetParameters.Request(parameters=[tool]))
    assert result.results[0].successful, result.results[0].reason
    response = compute_fk(ros, UR5E, [0.0] * 6)
    expected = core.forward_kinematics(core.chain_from_preset(
        'ur5e', tool_transform=[0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 1.0]), np.zeros(6))
    np.testing.assert_allclose(np.reshape(response.matrix, (4, 4)), expected, atol=1e-12)
    identity = Parameter(name='tool_transform', value=ParameterValue(
        type=ParameterType.PARAMETER_DOUBLE_ARRAY,
        double_array_value=[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]))
    client.call(SetParameters, set_name, SetParameters.Request(parameters=[identity]))


@pytest.mark.parametrize('params_file, needle', [
    ('bad_dh_convention.yaml', 'dh_convention'),
    ('bad_link_count.yaml', r'\ba\b.*2|has 2'),
    ('bad_robot_model.yaml', 'robot_model.*ur10x'),
    ('bad_tool_transform.yaml', 'tool_transform'),
    ('bad_stale_timeout.yaml', 'stale_timeout'),
])
def test_bad_parameter_file_fails_start_up(domain_id, params_file, needle):
    node = NodeProcess('dh_pose_publisher', domain_id,
                       ros_args=['--params-file', str(ROOT / 'test' / 'params' / params_file)])
    code = node.wait(timeout=20)
    log = node.log()
    node.stop()
    assert code not in (None, 0), log
    assert re.search(needle, log), log
    assert 'Traceback' not in log, log


def test_qos_override_accepts_best_effort_publisher(domain_id, tmp_path):
    """Check that the standard qos_overrides parameters reach the joint_states subscription."""
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    namespace = unique_namespace('qos')
    params = tmp_path / 'qos.yaml'
    params.write_text('/**:\n  ros__parameters:\n    qos_overrides:\n'
                      f'      {namespace}/joint_states:\n        subscription:\n'
                      '          reliability: best_effort\n')
    with serving(domain_id, 'dh_pose_publisher', namespace=namespace,
                 ros_args=['--params-file', str(params)]) as (node, client):
        poses = Subscription(client, PoseStamped, node.name('end_effector_pose'))
        publisher = client.node.create_publisher(
            JointState, node.name('joint_states'),
            QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT))
        assert client.spin_until(lambda: publisher.get_subscription_count() > 0, 20.0)
        msg = JointState(name=['joint1', 'joint2', 'joint3'], position=[0.0, 0.0, 0.0])
        assert client.spin_until(lambda: publisher.publish(msg) or bool(poses.messages), 10.0)
        p = poses.messages[-1].pose.position
        # three_link preset at q = 0: x = l2 + l3, z = l1.
        np.testing.assert_allclose([p.x, p.y, p.z], [0.7, 0.0, 0.5], atol=1e-12)


def test_diagnostics_report_limits_stale_and_missing(domain_id, tmp_path):
    """Check /diagnostics: missing joints first, then out-of-limit, then stale joints."""
    from diagnostic_msgs.msg import DiagnosticStatus
    with serving(domain_id, 'dh_pose_publisher', [(ComputeForwardKinematics, 'compute_fk')],
                 ros_args=UR5E_PARAMS + ['-p', 'stale_timeout:=0.5']) as (node, client):
        diagnostics = Subscription(client, DiagnosticArray, '/diagnostics')

        def latest():
            mine = [s for m in diagnostics.messages for s in m.status
                    if s.name == node.namespace + '/dh_pose_publisher: joint states']
            return mine[-1] if mine else None

        assert client.spin_until(lambda: latest() is not None, 5.0)
        status = latest()
        values = {kv.key: kv.value for kv in status.values}
        assert status.level == DiagnosticStatus.WARN
        assert values['missing_joints'] == ', '.join(UR5E)
        plan = tmp_path / 'limits.json'
        messages = [state(UR5E, [0.0, 0.0, 4.0, 0.0, 0.0, 0.0], (1, 0), 0.05)
                    for _ in range(10)]
        plan.write_text(json.dumps({'messages': messages, 'linger': 0.2}))
        publisher = ScriptProcess('publish_joint_states.py', domain_id,
                                  [plan, node.name('joint_states')])
        seen = []

        def limits_seen():
            status = latest()
            if status is not None:
                seen.append({kv.key: kv.value for kv in status.values})
            return bool(seen) and seen[-1]['out_of_limits_joints'] == 'elbow_joint'

        assert client.spin_until(limits_seen, 10.0), seen[-1:]
        assert publisher.finish() == 0, publisher.log()
        assert latest().level == DiagnosticStatus.WARN
        assert 'joints out of limits' in latest().message
        # No updates for longer than stale_timeout: every joint is reported stale.
        assert client.spin_until(
            lambda: {kv.key: kv.value for kv in latest().values}['stale_joints'] ==
            ', '.join(UR5E), 5.0)
        assert 'stale joints' in latest().message


def test_frame_parameters_apply_to_topics_at_run_time(domain_id):
    """Check that a new base_frame reaches end_effector_pose and /tf at run time."""
    with serving(domain_id, 'dh_pose_publisher', [
            (ComputeForwardKinematics, 'compute_fk'),
            (SetParameters, 'dh_pose_publisher/set_parameters')]) as (node, client):
        set_name = node.name('dh_pose_publisher/set_parameters')
        result = client.call(SetParameters, set_name, SetParameters.Request(parameters=[
            Parameter(name='base_frame', value=ParameterValue(
                type=ParameterType.PARAMETER_STRING, string_value='world'))]))
        assert result.results[0].successful, result.results[0].reason
        poses = Subscription(client, PoseStamped, node.name('end_effector_pose'))
        tf = Subscription(client, TFMessage, '/tf')
        tf_static = Subscription(client, TFMessage, '/tf_static', TF_STATIC_QOS)
        publisher = client.node.create_publisher(JointState, node.name('joint_states'), 10)
        assert client.spin_until(lambda: publisher.get_subscription_count() > 0, 20.0)
        msg = JointState(name=['joint1', 'joint2', 'joint3'], position=[0.1, 0.2, 0.3])
        assert client.spin_until(lambda: publisher.publish(msg) or bool(poses.messages), 10.0)
        assert poses.messages[-1].header.frame_id == 'world'
        assert client.spin_until(lambda: bool(tf.messages), 5.0)
        parents = [t.header.frame_id for t in tf.messages[-1].transforms]
        children = [t.child_frame_id for t in tf.messages[-1].transforms]
        assert parents == ['world', 'dh_link1', 'dh_link2']
        assert children == ['dh_link1', 'dh_link2', 'dh_link3']
        # The tool transform is static: on /tf_static (where the module's UR5e node sends
        # its own message too).
        static = lambda: [[(t.header.frame_id, t.child_frame_id)  # noqa: E731
                           for t in m.transforms] for m in tf_static.messages]
        assert client.spin_until(lambda: [('dh_link3', 'tool0')] in static(), 5.0), static()
