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
End-to-end tests of dh_pose_publisher with a URDF robot (``robot_model: urdf``).

Real node processes read the vendored URDFs of test/data/urdf (panda with a mimic finger,
pr2, xarm7, z1, a double pendulum) from the ``robot_description`` parameter or from the
transient-local topic (published by this process before or after the node starts). Every
pose and transform is checked against the core: ``parse_urdf(...).chain(...)`` and
``URDFModel.joint_transforms``.
"""

import math
import pathlib
import re

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseArray, PoseStamped
import numpy as np
from pose_tools import core
from pose_tools_interfaces.srv import ComputeForwardKinematics, ComputeInverseKinematics
import pytest
from rcl_interfaces.srv import SetParameters
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from ros_harness import (Client, NodeProcess, pose_matrix, running, Subscription,
                         transform_matrix)
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage
import yaml

ROOT = pathlib.Path(__file__).resolve().parents[2]
URDF_DIR = ROOT / 'test' / 'data' / 'urdf'
#: robot_state_publisher's robot_description QoS, and a tf2 listener's /tf_static.
LATCHED = QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST,
                     reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
PANDA_TIP = 'panda_hand_tcp'
PANDA_PREFIX = 'arm/'
SERVICES = ((ComputeForwardKinematics, 'compute_fk'), (ComputeInverseKinematics, 'compute_ik'),
            (SetParameters, 'dh_pose_publisher/set_parameters'))
BROKEN = '<robot name="broken"><link name="a"/><joint name="j1" type="revolute">' \
         '<parent link="a"/><child link="b"/><limit lower="-1" upper="1"/></joint></robot>'


def urdf_text(name):
    return (URDF_DIR / f'{name}.urdf').read_text()


def model_of(name):
    return core.parse_urdf(urdf_text(name))


def params_file(path, **values):
    """Write a parameter file of a URDF robot; return its ros arguments."""
    path.write_text(yaml.safe_dump(
        {'/**': {'ros__parameters': {'robot_model': 'urdf', **values}}}))
    return ['--params-file', str(path)]


def start(domain_id, path, **values):
    """Start a URDF dh_pose_publisher; return running(...) with its services."""
    node = NodeProcess('dh_pose_publisher', domain_id, ros_args=params_file(path, **values))
    return running(domain_id, {'node': node},
                   [(srv, node.name(name)) for srv, name in SERVICES])


def compute_fk(ros, names, positions, **flags):
    node = ros.nodes['node']
    request = ComputeForwardKinematics.Request(**flags)
    request.joint_state.name = list(names)
    request.joint_state.position = [float(v) for v in positions]
    return ros.client.call(ComputeForwardKinematics, node.name('compute_fk'), request)


def compute_ik(ros, target, frame_id, seed_names=(), seed=(), **fields):
    node = ros.nodes['node']
    request = ComputeInverseKinematics.Request(**fields)
    request.target = PoseStamped()
    request.target.header.frame_id = frame_id
    p, q = target[:3, 3], core.quaternion_from_matrix(target[:3, :3])
    request.target.pose.position.x, request.target.pose.position.y, \
        request.target.pose.position.z = p.tolist()
    o = request.target.pose.orientation
    o.x, o.y, o.z, o.w = q.tolist()
    request.seed = JointState(name=list(seed_names), position=[float(v) for v in seed])
    return ros.client.call(ComputeInverseKinematics, node.name('compute_ik'), request,
                           timeout=30.0)


def set_parameters(ros, **values):
    node = ros.nodes['node']
    return ros.client.call(SetParameters, node.name('dh_pose_publisher/set_parameters'),
                           SetParameters.Request(parameters=[
                               Parameter(k, value=v).to_parameter_msg()
                               for k, v in values.items()])).results


def inside_limits(chain, rng):
    """Return a random configuration inside the chain's limits (continuous: +-pi)."""
    low = np.maximum(chain.lower_limits, -math.pi)
    high = np.minimum(chain.upper_limits, math.pi)
    return low + (high - low) * rng.uniform(0.1, 0.9, chain.n_joints)


def until_answer(ros, request, accept, timeout=20.0):
    """Call compute_fk (names, positions) until ``accept(response)``; return the response."""
    response = None
    for _ in range(int(timeout / 0.1)):
        response = compute_fk(ros, *request)
        if accept(response):
            return response
        ros.client.spin_for(0.1)
    raise AssertionError(f'no accepted compute_fk answer: {response.message}')


def status_of(ros, diagnostics):
    """Return the latest joint-states status of the node as a dict (None before any)."""
    name = ros.nodes['node'].namespace + '/dh_pose_publisher: joint states'
    mine = [s for m in diagnostics.messages for s in m.status if s.name == name]
    if not mine:
        return None
    return {'message': mine[-1].message, 'level': mine[-1].level,
            **{kv.key: kv.value for kv in mine[-1].values}}


def joint_state_publisher(ros):
    node, client = ros.nodes['node'], ros.client
    publisher = client.node.create_publisher(JointState, node.name('joint_states'), 10)
    assert client.spin_until(lambda: publisher.get_subscription_count() > 0, 20.0)
    return publisher


def joint_state(names, positions, stamp):
    msg = JointState(name=list(names), position=[float(v) for v in positions])
    msg.header.stamp.sec, msg.header.stamp.nanosec = stamp
    return msg


def stamped(messages, stamp):
    """Return the TFMessages of ``messages`` stamped ``stamp`` (sec, nanosec)."""
    return [m for m in messages if m.transforms and
            (m.transforms[0].header.stamp.sec, m.transforms[0].header.stamp.nanosec) == stamp]


def expected_tf(model, positions, prefix):
    """Return [(parent, child, 4x4)] of robot_state_publisher's /tf for these positions."""
    return [(prefix + joint.parent, prefix + joint.child, T)
            for joint, T in model.joint_transforms(positions)]


def assert_tf(message, expected):
    got = [(t.header.frame_id, t.child_frame_id) for t in message.transforms]
    assert got == [(parent, child) for parent, child, _ in expected]
    for t, (parent, child, T) in zip(message.transforms, expected):
        np.testing.assert_allclose(transform_matrix(t.transform), T, rtol=0, atol=1e-12,
                                   err_msg=f'{parent} -> {child}')


# -- without ROS: the per-robot structures --------------------------------------------------

@pytest.mark.parametrize('name', ['panda', 'pr2', 'kinova'])
def test_joint_motions_equal_the_models_joint_transforms(name):
    from pose_tools.nodes.robot_description import parse_description
    from pose_tools.nodes.robot_frames import urdf_robot
    from pose_tools.nodes.robot_parameters import URDF_DEFAULTS
    values = {**URDF_DEFAULTS, 'robot_model': 'urdf', 'frame_prefix': 'p/',
              'end_effector_frame': model_of(name).leaves[-1]}
    description = parse_description(urdf_text(name), 'parameter', values)
    robot = urdf_robot(values, description)
    rng = np.random.default_rng(2)
    for _ in range(10):
        positions = rng.uniform(-3.0, 3.0, len(robot.state_names))
        values_, has = robot.joint_values(positions)
        assert has is None
        quaternions, translations = robot.motions.poses(values_)
        expected = expected_tf(description.model, dict(zip(robot.state_names, positions)),
                               'p/')
        assert robot.tf_pairs() == [(parent, child) for parent, child, _ in expected]
        for q, t, (_, _, T) in zip(quaternions, translations, expected):
            assert q[3] >= 0.0 and abs(math.hypot(*q) - 1.0) < 1e-15
            got = np.eye(4)
            got[:3, :3], got[:3, 3] = core.matrix_from_quaternion(q), t
            np.testing.assert_allclose(got, T, rtol=0, atol=1e-14)


def test_urdf_yaml_has_the_defaults_of_a_urdf_robot():
    from pose_tools.nodes import inverse_kinematics
    from pose_tools.nodes.robot_parameters import URDF_DEFAULTS
    values = yaml.safe_load((ROOT / 'config' / 'urdf.yaml').read_text())['/**'][
        'ros__parameters']
    assert values.pop('robot_model') == 'urdf'
    assert values == {name: URDF_DEFAULTS[name] for name in values}
    assert {name: values[name] for name in inverse_kinematics.DEFAULTS} == \
        inverse_kinematics.DEFAULTS


# -- a panda from the robot_description parameter -------------------------------------------

@pytest.fixture(scope='module')
def panda(domain_id, tmp_path_factory):
    path = tmp_path_factory.mktemp('panda') / 'panda.yaml'
    with start(domain_id, path, robot_description=urdf_text('panda'),
               end_effector_frame=PANDA_TIP, frame_prefix=PANDA_PREFIX) as ros:
        yield ros


PANDA = model_of('panda')
PANDA_CHAIN = PANDA.chain(None, PANDA_TIP)


def test_compute_fk_equals_the_core_fk_of_the_chain(panda):
    rng = np.random.default_rng(3)
    q = inside_limits(PANDA_CHAIN, rng)
    names = list(PANDA_CHAIN.joint_names)
    assert names == [f'panda_joint{i}' for i in range(1, 8)]
    # Every joint of the tree, as /joint_states carries them (the fingers, the mimic one
    # too), shuffled: the ones off the chain are neither needed nor unknown.
    tree = names + ['panda_finger_joint1', 'panda_finger_joint2']
    values = dict(zip(names, q), panda_finger_joint1=0.02, panda_finger_joint2=0.02)
    order = rng.permutation(len(tree))
    response = compute_fk(panda, [tree[i] for i in order], [values[tree[i]] for i in order],
                          include_link_poses=True, include_jacobian=True)
    assert response.success, response.message
    assert response.message == 'ok'
    np.testing.assert_allclose(np.reshape(response.matrix, (4, 4)),
                               core.forward_kinematics(PANDA_CHAIN, q), rtol=0, atol=1e-12)
    frames = core.link_transforms(PANDA_CHAIN, q)
    assert len(response.link_poses) == len(PANDA_CHAIN.frames) + 1 == len(frames)
    for pose, frame in zip(response.link_poses, frames):
        assert pose.header.frame_id == PANDA_PREFIX + 'panda_link0'
        np.testing.assert_allclose(pose_matrix(pose.pose), frame, rtol=0, atol=1e-9)
    np.testing.assert_allclose(np.reshape(response.jacobian, (6, 7)),
                               core.jacobian(PANDA_CHAIN, q), rtol=0, atol=1e-12)
    assert list(response.joint_names) == names
    assert response.end_effector_pose.header.frame_id == 'arm/panda_link0'
    assert list(response.out_of_limits) == [False] * 7


def test_compute_fk_needs_every_chain_joint_and_names_unknown_ones(panda):
    names = [f'panda_joint{i}' for i in range(1, 8)]
    response = compute_fk(panda, names[:3] + names[4:] + ['panda_finger_joint1'], [0.1] * 7)
    assert not response.success
    assert response.message == 'joint_state.name: missing joint(s) panda_joint4'
    q = inside_limits(PANDA_CHAIN, np.random.default_rng(5)).tolist()
    response = compute_fk(panda, names + ['gripper_x'], q + [0.0])
    assert response.success, response.message
    assert response.message == 'ignored unknown joint(s): gripper_x'
    # Joint limits are the URDF's: panda_joint4 lies in [-3.0718, -0.0698].
    response = compute_fk(panda, names, [0.0] * 7)
    assert response.success and response.out_of_limits[3], response.message
    assert 'out of limits: panda_joint4' in response.message


def test_poses_tf_and_tf_static_of_the_tree(panda):
    node, client = panda.nodes['node'], panda.client
    poses = Subscription(client, PoseStamped, node.name('end_effector_pose'))
    links = Subscription(client, PoseArray, node.name('link_poses'))
    tf = Subscription(client, TFMessage, '/tf')
    tf_static = Subscription(client, TFMessage, '/tf_static', LATCHED)
    publisher = joint_state_publisher(panda)
    q = inside_limits(PANDA_CHAIN, np.random.default_rng(8))
    names = list(PANDA_CHAIN.joint_names) + ['panda_finger_joint1']
    positions = dict(zip(names, list(q) + [0.03]))
    msg = joint_state(names, positions.values(), (501, 7))
    assert client.spin_until(lambda: publisher.publish(msg) or (
        bool(stamped(tf.messages, (501, 7))) and bool(poses.messages)
        and bool(links.messages)), 10.0)
    pose = poses.messages[-1]
    assert pose.header.frame_id == 'arm/panda_link0'
    assert (pose.header.stamp.sec, pose.header.stamp.nanosec) == (501, 7)
    expected = core.forward_kinematics(PANDA_CHAIN, q)
    np.testing.assert_allclose(pose_matrix(pose.pose), expected, rtol=0, atol=1e-12)
    frames = core.link_transforms(PANDA_CHAIN, q)
    assert len(links.messages[-1].poses) == len(frames)
    for got, frame in zip(links.messages[-1].poses, frames):
        np.testing.assert_allclose(pose_matrix(got), frame, rtol=0, atol=1e-12)
    # /tf: every movable joint, the mimic finger computed from its parent, link to link.
    message = stamped(tf.messages, (501, 7))[-1]
    assert len(message.transforms) == 9
    assert_tf(message, expected_tf(PANDA, positions, PANDA_PREFIX))
    finger = message.transforms[-1]
    assert finger.child_frame_id == 'arm/panda_rightfinger'
    assert finger.transform.translation.y == pytest.approx(-0.03)
    # /tf_static: every fixed joint in one message, the joint origins.
    assert client.spin_until(lambda: any(
        m.transforms[0].header.frame_id.startswith(PANDA_PREFIX) for m in tf_static.messages),
        10.0)
    (static,) = [m for m in tf_static.messages
                 if m.transforms[0].header.frame_id.startswith(PANDA_PREFIX)]
    fixed = PANDA.fixed_transforms()
    assert [(t.header.frame_id, t.child_frame_id) for t in static.transforms] == [
        (PANDA_PREFIX + j.parent, PANDA_PREFIX + j.child) for j, _ in fixed]
    for t, (joint, T) in zip(static.transforms, fixed):
        np.testing.assert_allclose(transform_matrix(t.transform), T, rtol=0, atol=1e-15)
    # The chain of /tf and /tf_static hops composes to the end-effector pose.
    hops = {t.child_frame_id: transform_matrix(t.transform)
            for t in message.transforms + static.transforms}
    composed = np.eye(4)
    for joint in PANDA_CHAIN.joints:
        composed = composed @ hops[PANDA_PREFIX + joint.child]
    np.testing.assert_allclose(composed, expected, rtol=0, atol=1e-12)


def test_bad_joint_states_are_dropped_with_the_reason(panda):
    client = panda.client
    diagnostics = Subscription(client, DiagnosticArray, '/diagnostics')
    poses = Subscription(client, PoseStamped, panda.nodes['node'].name('end_effector_pose'))
    publisher = joint_state_publisher(panda)
    # An off-chain joint (the finger) out of its range: the message is dropped, named.
    bad = joint_state(['panda_joint1', 'panda_finger_joint1'], [0.1, 2e4], (600, 0))
    assert client.spin_until(lambda: publisher.publish(bad) or (
        (status_of(panda, diagnostics) or {}).get('last_drop_reason', '').startswith(
            'position: joint panda_finger_joint1 = 20000 is outside')), 10.0), \
        status_of(panda, diagnostics)
    assert all(m.header.stamp.sec != 600 for m in poses.messages)
    good = joint_state(['panda_joint1'], [0.2], (601, 0))
    assert client.spin_until(lambda: publisher.publish(good) or any(
        m.header.stamp.sec == 601 for m in poses.messages), 10.0)


def test_compute_ik_on_the_urdf_arm(panda):
    rng = np.random.default_rng(21)
    q_target = inside_limits(PANDA_CHAIN, rng)
    target = core.forward_kinematics(PANDA_CHAIN, q_target)
    seed = np.clip(q_target + rng.uniform(-0.2, 0.2, 7), PANDA_CHAIN.lower_limits,
                   PANDA_CHAIN.upper_limits)
    response = compute_ik(panda, target, 'arm/panda_link0', PANDA_CHAIN.joint_names, seed,
                          timeout=5.0)
    assert response.success, response.message
    assert list(response.solution.name) == list(PANDA_CHAIN.joint_names)
    assert response.solution.header.frame_id == 'arm/panda_link0'
    reached = core.forward_kinematics(PANDA_CHAIN, np.array(response.solution.position))
    np.testing.assert_allclose(reached, target, rtol=0, atol=1e-8)
    assert not any(core.out_of_limits(PANDA_CHAIN, np.array(response.solution.position)))
    wrong = compute_ik(panda, target, 'panda_link0')
    assert not wrong.success
    assert wrong.message.startswith("target.header.frame_id: frame 'panda_link0' is not the "
                                    "node's base_frame 'arm/panda_link0'"), wrong.message


def test_run_time_changes_of_the_chain_and_a_refused_description(panda):
    names = [f'panda_joint{i}' for i in range(1, 8)]
    (result,) = set_parameters(panda, end_effector_frame='panda_link8')
    assert result.successful, result.reason
    q = inside_limits(PANDA_CHAIN, np.random.default_rng(4))
    response = compute_fk(panda, names, q)
    np.testing.assert_allclose(np.reshape(response.matrix, (4, 4)), core.forward_kinematics(
        PANDA.chain(None, 'panda_link8'), q), rtol=0, atol=1e-12)
    (result,) = set_parameters(panda, end_effector_frame='panda_link9')
    assert not result.successful
    assert result.reason.startswith("end_effector_frame: no link 'panda_link9' in robot "
                                    "'panda' (did you mean"), result.reason
    diagnostics = Subscription(panda.client, DiagnosticArray, '/diagnostics')
    (result,) = set_parameters(panda, robot_description=BROKEN)
    assert not result.successful
    assert result.reason == "robot_description: joint 'j1': unknown child link 'b'"
    assert panda.client.spin_until(lambda: (status_of(panda, diagnostics) or {}).get(
        'last_description_error') == result.reason, 5.0), status_of(panda, diagnostics)
    status = status_of(panda, diagnostics)
    assert 'robot_description refused' in status['message']
    assert status['robot_description'].startswith("parameter: robot 'panda', 13 links")
    # The robot stays: the same answer as before the refusal.
    again = compute_fk(panda, names, q)
    assert again.success and list(again.matrix) == list(response.matrix)
    (result,) = set_parameters(panda, end_effector_frame=PANDA_TIP)
    assert result.successful, result.reason


# -- the robot_description topic ------------------------------------------------------------

def description_publisher(domain_id, namespace):
    """Return a Client and its transient-local robot_description publisher."""
    client = Client(domain_id, name='description_publisher')
    return client, client.node.create_publisher(String, f'{namespace}/robot_description',
                                                LATCHED)


def test_description_topic_before_any_then_replaced_and_refused(domain_id, tmp_path):
    xarm, z1 = model_of('xarm7').chain(), model_of('z1').chain()
    with start(domain_id, tmp_path / 'p.yaml') as ros:
        node, client = ros.nodes['node'], ros.client
        diagnostics = Subscription(client, DiagnosticArray, '/diagnostics')
        # No description yet: every service says so, joint states are dropped saying so.
        waiting = re.compile(r'^robot_description: no robot yet: robot_model is urdf and no '
                             r'valid robot_description has arrived .* topic '
                             + re.escape(node.name('robot_description')) + r'\)$')
        response = compute_fk(ros, [], [])
        assert not response.success and waiting.match(response.message), response.message
        response = compute_ik(ros, np.eye(4), '')
        assert not response.success and waiting.match(response.message), response.message
        publisher = joint_state_publisher(ros)
        msg = joint_state(['joint1'], [0.0], (1, 0))
        assert client.spin_until(lambda: publisher.publish(msg) or (
            (status_of(ros, diagnostics) or {}).get('dropped', '0') != '0'), 10.0)
        status = status_of(ros, diagnostics)
        assert waiting.match('robot_description: ' + status['last_drop_reason']), status
        assert 'waiting for robot_description' in status['message']
        assert status['robot_description'] == 'none yet'
        # The description comes: the node takes it (root link to the only leaf).
        description = client.node.create_publisher(String, node.name('robot_description'),
                                                   LATCHED)
        description.publish(String(data=urdf_text('xarm7')))
        q = inside_limits(xarm, np.random.default_rng(1))
        response = until_answer(ros, (xarm.joint_names, q), lambda r: r.success)
        np.testing.assert_allclose(np.reshape(response.matrix, (4, 4)),
                                   core.forward_kinematics(xarm, q), rtol=0, atol=1e-12)
        assert response.end_effector_pose.header.frame_id == 'world'
        # A new description replaces the robot whole.
        description.publish(String(data=urdf_text('z1')))
        q = inside_limits(z1, np.random.default_rng(2))
        response = until_answer(ros, (z1.joint_names, q), lambda r: r.success)
        np.testing.assert_allclose(np.reshape(response.matrix, (4, 4)),
                                   core.forward_kinematics(z1, q), rtol=0, atol=1e-12)
        # Invalid ones are refused with the reason; the last good robot stays.
        for text, reason in ((BROKEN, "joint 'j1': unknown child link 'b'"),
                             ('<robot name="x"><link name="a"></robot>',
                              'malformed XML at line 1, column 34: mismatched tag'),
                             (urdf_text('pr2'), 'line 1776: more than max_links = 50 joints')):
            if 'pr2' in text:
                assert set_parameters(ros, max_links=50)[0].successful
            description.publish(String(data=text))
            expected = f'robot_description (topic) refused: robot_description: {reason}'
            assert client.spin_until(lambda: (status_of(ros, diagnostics) or {}).get(
                'last_description_error', '').startswith(expected), 10.0), \
                status_of(ros, diagnostics)
            again = compute_fk(ros, z1.joint_names, q)
            assert again.success and list(again.matrix) == list(response.matrix)
        assert 'parameter max_links raises it' in status_of(ros, diagnostics)[
            'last_description_error']
        assert status_of(ros, diagnostics)['robot_description'].startswith(
            "topic: robot 'z1_description'")


def test_description_published_before_the_node_starts(domain_id, tmp_path):
    pendulum = model_of('double_pendulum_continuous').chain()
    namespace = '/urdf_latched_before'
    client, publisher = description_publisher(domain_id, namespace)
    try:
        publisher.publish(String(data=urdf_text('double_pendulum_continuous')))
        node = NodeProcess('dh_pose_publisher', domain_id, namespace=namespace,
                           ros_args=params_file(tmp_path / 'p.yaml', publish_tf=False))
        with running(domain_id, {'node': node}, [
                (ComputeForwardKinematics, node.name('compute_fk'))]) as ros:
            q = [0.3, -2.5]
            response = until_answer(ros, (pendulum.joint_names, q), lambda r: r.success)
            np.testing.assert_allclose(np.reshape(response.matrix, (4, 4)),
                                       core.forward_kinematics(pendulum, q), rtol=0,
                                       atol=1e-12)
            # Continuous joints are unlimited.
            response = compute_fk(ros, pendulum.joint_names, [50.0, -70.0])
            assert response.success and not any(response.out_of_limits), response.message
    finally:
        client.close()


# -- start-up errors ------------------------------------------------------------------------

@pytest.mark.parametrize('values, needle', [
    ({'robot_description': BROKEN},
     r"invalid configuration: robot_description: joint 'j1': unknown child link 'b'"),
    ({'robot_description': urdf_text('panda')},
     r"end_effector_frame: robot 'panda' has 3 leaf links below 'panda_link0', so the tip "
     r"must be given: 'panda_hand_tcp', 'panda_leftfinger', 'panda_rightfinger'"),
    ({'robot_description': urdf_text('panda'), 'end_effector_frame': PANDA_TIP,
      'max_description_bytes': 1000},
     r'robot_description: \d+ characters is larger than max_description_bytes = 1000 '
     r'\(parameter max_description_bytes raises it\)'),
    ({'frame_prefix': '/robot'}, r'frame_prefix: frame name .* starts with "/"'),
])
def test_invalid_parameters_at_start_up_exit_2(domain_id, tmp_path, values, needle):
    node = NodeProcess('dh_pose_publisher', domain_id,
                       ros_args=params_file(tmp_path / 'bad.yaml', **values))
    code = node.wait(timeout=20)
    log = node.log()
    node.stop()
    assert code == 2, log
    assert re.search(needle, log), log
    assert 'Traceback' not in log, log


# -- a large tree: pr2 ----------------------------------------------------------------------

def test_pr2_tree_partial_and_full_joint_states(domain_id, tmp_path):
    pr2 = model_of('pr2')
    chain = pr2.chain('torso_lift_link', 'r_gripper_palm_link')
    with start(domain_id, tmp_path / 'pr2.yaml', robot_description=urdf_text('pr2'),
               base_frame='torso_lift_link', end_effector_frame='r_gripper_palm_link',
               frame_prefix='pr2/') as ros:
        client = ros.client
        poses = Subscription(client, PoseStamped, ros.nodes['node'].name('end_effector_pose'))
        tf = Subscription(client, TFMessage, '/tf')
        tf_static = Subscription(client, TFMessage, '/tf_static', LATCHED)
        publisher = joint_state_publisher(ros)
        rng = np.random.default_rng(6)
        q = inside_limits(chain, rng)
        # The arm and the gripper's driving joint only: the pose, and /tf of the joints with
        # a value (the gripper's mimic joints computed).
        positions = dict(zip(chain.joint_names, q), r_gripper_l_finger_joint=0.3)
        msg = joint_state(positions, positions.values(), (700, 1))
        assert client.spin_until(lambda: publisher.publish(msg) or (
            bool(stamped(tf.messages, (700, 1))) and any(
                m.header.stamp.sec == 700 for m in poses.messages)), 10.0)
        partial = expected_tf(pr2, positions, 'pr2/')
        assert len(partial) == len(chain.joint_names) + 6   # the finger and 5 mimics
        assert_tf(stamped(tf.messages, (700, 1))[-1], partial)
        pose = [m for m in poses.messages if m.header.stamp.sec == 700][-1]
        assert pose.header.frame_id == 'pr2/torso_lift_link'
        np.testing.assert_allclose(pose_matrix(pose.pose), core.forward_kinematics(chain, q),
                                   rtol=0, atol=1e-12)
        # Every joint: all 30 movable joints on /tf; every fixed joint on /tf_static.
        everything = {name: 0.1 * (i % 5) for i, name in enumerate(pr2.movable_joint_names)}
        msg = joint_state(everything, everything.values(), (701, 2))
        assert client.spin_until(lambda: publisher.publish(msg) or bool(
            stamped(tf.messages, (701, 2))), 10.0)
        full = expected_tf(pr2, everything, 'pr2/')
        assert len(full) == 30
        assert_tf(stamped(tf.messages, (701, 2))[-1], full)
        assert client.spin_until(lambda: any(
            m.transforms[0].header.frame_id.startswith('pr2/') for m in tf_static.messages),
            10.0)
        (static,) = [m for m in tf_static.messages
                     if m.transforms[0].header.frame_id.startswith('pr2/')]
        assert len(static.transforms) == 51
        assert {t.child_frame_id for t in static.transforms} == {
            'pr2/' + j.child for j, _ in pr2.fixed_transforms()}


# -- a DH robot publishes its URDF ----------------------------------------------------------

@pytest.mark.parametrize('preset', ['ur5e', 'panda'])
def test_dh_robot_publishes_a_urdf_with_the_same_kinematics(domain_id, preset):
    values = core.load_preset(preset)
    dh = core.chain_from_preset(preset)
    frames = {'ur5e': ('base', 'tool0'), 'panda': ('panda_link0', 'panda_link8')}[preset]
    node = NodeProcess('dh_pose_publisher', domain_id, ros_args=[
        '--params-file', str(ROOT / 'config' / f'{preset}.yaml')])
    with running(domain_id, {'node': node}, [(ComputeForwardKinematics,
                                              node.name('compute_fk'))]) as ros:
        client = ros.client
        descriptions = Subscription(client, String, node.name('robot_description'), LATCHED)
        assert descriptions.wait_for_count(client, 1)
        model = core.parse_urdf(descriptions.messages[-1].data)
        chain = model.chain(*frames)
        assert chain.joint_names == tuple(values['joint_names'])
        rng = np.random.default_rng(9)
        for q in rng.uniform(-2, 2, (5, dh.n_joints)):
            np.testing.assert_allclose(core.forward_kinematics(chain, q), dh.forward_kinematics(q),
                                       rtol=0, atol=1e-12)
        # The node's frames are links of the URDF, where the DH chain puts them.
        q = rng.uniform(-2, 2, dh.n_joints)
        links = core.link_transforms(dh, q)
        for i, frame in enumerate(links[:-1], start=1):
            link_chain = model.chain(frames[0], f'dh_link{i}')   # the joints up to link i
            np.testing.assert_allclose(core.forward_kinematics(
                link_chain, q[:link_chain.n_joints]), frame, rtol=0, atol=1e-12)
        # While the URDF has a reader (here), /tf carries its intermediate links too.
        tf = Subscription(client, TFMessage, '/tf')
        publisher = joint_state_publisher(ros)
        msg = joint_state(values['joint_names'], q, (800, 3))
        moving = [(f'dh_link{k}' if k else frames[0], f'dh_link{k + 1}')
                  for k in dh.joint_link_indices.tolist()]
        leaves = [(j.parent, j.child) for j in model.joints
                  if j.child.endswith('_motion')] if preset == 'ur5e' else []
        assert len(leaves) == (6 if preset == 'ur5e' else 0)

        def latest():
            mine = stamped(tf.messages, (800, 3))
            return mine[-1] if mine else None
        assert client.spin_until(lambda: publisher.publish(msg) or (
            latest() is not None and len(latest().transforms) == len(moving) + len(leaves)),
            10.0), latest()
        got = [(t.header.frame_id, t.child_frame_id) for t in latest().transforms]
        assert got == moving + leaves
        poses = {frames[0]: np.eye(4), **{f'dh_link{i}': f for i, f in
                                          enumerate(links[:-1], start=1)}}
        for t, (parent, child) in zip(latest().transforms[len(moving):], leaves):
            leaf_chain = model.chain(frames[0], child)
            np.testing.assert_allclose(poses[parent] @ transform_matrix(t.transform),
                                       core.forward_kinematics(
                                           leaf_chain, q[:leaf_chain.n_joints]),
                                       rtol=0, atol=1e-12)


def test_publish_robot_description_false_removes_the_publisher(domain_id):
    node = NodeProcess('dh_pose_publisher', domain_id)
    with running(domain_id, {'node': node}, [
            (SetParameters, node.name('dh_pose_publisher/set_parameters'))]) as ros:
        client = ros.client
        topic = node.name('robot_description')
        assert client.spin_until(lambda: client.node.count_publishers(topic) == 1, 10.0)
        (result,) = set_parameters(ros, publish_robot_description=False)
        assert result.successful, result.reason
        assert client.spin_until(lambda: client.node.count_publishers(topic) == 0, 10.0)
        results = set_parameters(ros, publish_robot_description=True, a=[0.0, 0.5, 0.3])
        assert all(r.successful for r in results), results
        descriptions = Subscription(client, String, topic, LATCHED)
        assert descriptions.wait_for_count(client, 1)
        model = core.parse_urdf(descriptions.messages[-1].data)
        chain = model.chain('base_link', 'tool0')
        table = core.chain_from_preset('three_link', a=[0.0, 0.5, 0.3])
        np.testing.assert_allclose(core.forward_kinematics(chain, [0.1, 0.2, 0.3]),
                                   table.forward_kinematics([0.1, 0.2, 0.3]), rtol=0,
                                   atol=1e-12)
