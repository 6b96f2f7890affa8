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
End-to-end tests of compute_ik (issue #13): real dh_pose_publisher processes, a real client.

Two nodes run, each in a namespace of its own: the default three-link arm and the UR5e of
config/ur5e.yaml. Targets come from compute_fk (or from the core's forward kinematics) and
every solution is checked by forward kinematics again, through the node and through the core.
"""

import math
import re

from geometry_msgs.msg import Point, Pose, PoseStamped, Quaternion
import numpy as np
from pose_tools import core
from pose_tools_interfaces.srv import ComputeForwardKinematics, ComputeInverseKinematics
import pytest
from rcl_interfaces.srv import SetParameters
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile
from ros_harness import NodeProcess, params_file, pose_matrix, running, Subscription, UR5E
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import JointState

THREE_LINK = ['joint1', 'joint2', 'joint3']
CHAINS = {'three_link': core.chain_from_preset('three_link'),
          'ur5e': core.chain_from_preset('ur5e')}
NAMES = {'three_link': THREE_LINK, 'ur5e': UR5E}
BASE = {'three_link': 'base_link', 'ur5e': 'base'}
#: A UR5e configuration away from singularities (rad).
Q_UR5E = [0.4, -1.2, 1.5, -0.9, 1.1, 0.3]
CALL_TIMEOUT = 60.0


@pytest.fixture(scope='module')
def ros(domain_id):
    nodes = {'three_link': NodeProcess('dh_pose_publisher', domain_id),
             'ur5e': NodeProcess('dh_pose_publisher', domain_id,
                                 ros_args=params_file('ur5e.yaml'))}
    services = [(srv_type, node.name(name)) for node in nodes.values()
                for srv_type, name in ((ComputeInverseKinematics, 'compute_ik'),
                                       (ComputeForwardKinematics, 'compute_fk'))]
    with running(domain_id, nodes, services, 'ik_test_client') as ros:
        for key in nodes:  # a first, quick answer per client (see ros_harness.Client.call)
            assert compute_fk(ros, key, [0.0] * len(NAMES[key])).success
            assert compute_ik(ros, key, fk_pose(key, [0.1] * len(NAMES[key])),
                              position_only=True).success
        yield ros


def compute_fk(ros, key, q):
    node = ros.nodes[key]
    request = ComputeForwardKinematics.Request(joint_state=JointState(
        name=NAMES[key], position=[float(v) for v in q]))
    return ros.client.call(ComputeForwardKinematics, node.name('compute_fk'), request)


def compute_ik(ros, key, target, frame_id=None, seed=None, seed_names=None, **fields):
    """Call compute_ik of node ``key`` with a Pose target (frame_id: the node's base frame)."""
    node = ros.nodes[key]
    request = ComputeInverseKinematics.Request(**fields)
    request.target = PoseStamped(pose=target)
    request.target.header.frame_id = BASE[key] if frame_id is None else frame_id
    if seed is not None:
        request.seed = JointState(name=NAMES[key] if seed_names is None else seed_names,
                                  position=[float(v) for v in seed])
    return ros.client.call(ComputeInverseKinematics, node.name('compute_ik'), request,
                           timeout=CALL_TIMEOUT)


def pose_of(T):
    """Return the geometry_msgs Pose of a 4x4 matrix (through scipy)."""
    x, y, z, w = Rotation.from_matrix(T[:3, :3]).as_quat().tolist()
    return Pose(position=Point(x=float(T[0, 3]), y=float(T[1, 3]), z=float(T[2, 3])),
                orientation=Quaternion(x=x, y=y, z=z, w=w))


def fk_pose(key, q):
    """Return the Pose of the end effector at q, from the core's forward kinematics."""
    return pose_of(core.forward_kinematics(CHAINS[key], np.asarray(q, dtype=float)))


def errors(key, q, target):
    """Return (position error m, orientation error rad) of q against a Pose target (core FK)."""
    T = core.forward_kinematics(CHAINS[key], np.asarray(q, dtype=float))
    goal = pose_matrix(target)
    angle = Rotation.from_matrix(goal[:3, :3] @ T[:3, :3].T).magnitude()
    return float(np.linalg.norm(goal[:3, 3] - T[:3, 3])), float(angle)


def wrapped(a, b):
    """Return the joint differences a - b with revolute angles wrapped into [-pi, pi)."""
    d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    return (d + math.pi) % (2.0 * math.pi) - math.pi


def check_solution(ros, key, response, target, position_only=False, atol=1e-9):
    """Check a successful answer's form and, by FK through the node and the core, its pose."""
    assert response.success, response.message
    solution = response.solution
    assert list(solution.name) == NAMES[key]
    assert solution.header.frame_id == BASE[key]
    assert solution.header.stamp.sec > 0, 'stamped now'
    q = np.array(solution.position)
    position, angle = errors(key, q, target)
    assert position <= atol, position
    assert response.position_error == pytest.approx(position, abs=1e-12)
    if not position_only:
        assert angle <= atol, angle
    fk = compute_fk(ros, key, q)
    assert fk.success, fk.message
    np.testing.assert_allclose(np.reshape(fk.matrix, (4, 4))[:3, 3], [
        target.position.x, target.position.y, target.position.z], atol=atol)
    if not position_only:
        np.testing.assert_allclose(np.reshape(fk.matrix, (4, 4)), pose_matrix(target), atol=atol)
    return q


# -- the default arm (three_link): position_only -------------------------------------------

def test_three_link_position_only_from_compute_fk(ros):
    q = [0.3, 0.5, -0.4]
    fk = compute_fk(ros, 'three_link', q)
    assert fk.success, fk.message
    target = Pose(position=fk.end_effector_pose.pose.position)  # identity orientation
    response = compute_ik(ros, 'three_link', target, frame_id='', position_only=True)
    check_solution(ros, 'three_link', response, target, position_only=True)
    assert response.message.startswith('solved: '), response.message
    assert 'seed: ' in response.message
    assert response.iterations > 0


def test_three_link_full_pose_it_can_take_is_met(ros):
    """An orientation the arm can take at that position (an FK pose) is met with 3 joints."""
    q = [-0.7, 0.4, 0.9]
    target = fk_pose('three_link', q)
    response = compute_ik(ros, 'three_link', target, seed=[-0.6, 0.3, 0.8])
    solved = check_solution(ros, 'three_link', response, target)
    np.testing.assert_allclose(wrapped(solved, q), 0.0, atol=1e-6)


def test_three_link_full_pose_it_cannot_take_says_so(ros):
    q = [0.2, 0.6, -0.5]
    T = core.forward_kinematics(CHAINS['three_link'], np.array(q))
    T[:3, :3] = T[:3, :3] @ Rotation.from_rotvec([0.8, 0.0, 0.0]).as_matrix()  # roll the tool
    target = pose_of(T)
    response = compute_ik(ros, 'three_link', target, timeout=2.0)
    assert not response.success
    assert 'target not met' in response.message, response.message
    assert 'fewer than 6' in response.message and 'position_only' in response.message
    assert 'out of reach' not in response.message
    assert list(response.solution.name) == THREE_LINK
    position, angle = errors('three_link', response.solution.position, target)
    assert response.position_error == pytest.approx(position, abs=1e-9)
    assert response.orientation_error == pytest.approx(angle, abs=1e-9)
    assert response.orientation_error > 1e-3
    # The same position alone is reachable.
    reached = compute_ik(ros, 'three_link', target, position_only=True)
    check_solution(ros, 'three_link', reached, target, position_only=True)


# -- ur5e: full poses ----------------------------------------------------------------------

def test_ur5e_pose_from_compute_fk_is_solved_back(ros):
    fk = compute_fk(ros, 'ur5e', Q_UR5E)
    assert fk.success, fk.message
    target = fk.end_effector_pose.pose
    response = compute_ik(ros, 'ur5e', target, seed=np.add(Q_UR5E, 0.2))
    solved = check_solution(ros, 'ur5e', response, target)
    np.testing.assert_allclose(wrapped(solved, Q_UR5E), 0.0, atol=1e-6)
    assert response.position_error <= 1e-9 and response.orientation_error <= 1e-9
    assert len(response.solutions) == 0, 'solutions only with all_solutions'


def test_ur5e_random_poses_solved_to_1e9(ros):
    rng = np.random.default_rng(13)
    for q in rng.uniform(-2.5, 2.5, (4, 6)):
        target = fk_pose('ur5e', q)
        response = compute_ik(ros, 'ur5e', target, seed=[0.0] * 6, timeout=5.0)
        check_solution(ros, 'ur5e', response, target)


def test_seed_names_in_any_order(ros):
    target = fk_pose('ur5e', Q_UR5E)
    order = [3, 1, 5, 0, 2, 4]
    response = compute_ik(ros, 'ur5e', target, seed=np.add(Q_UR5E, 0.1)[order],
                          seed_names=[UR5E[i] for i in order])
    solved = check_solution(ros, 'ur5e', response, target)
    np.testing.assert_allclose(wrapped(solved, Q_UR5E), 0.0, atol=1e-6)
    unnamed = compute_ik(ros, 'ur5e', target, seed=np.add(Q_UR5E, 0.1), seed_names=[])
    np.testing.assert_allclose(unnamed.solution.position, solved, atol=1e-12)
    # a whole robot's joint state (a gripper joint too) seeds as well, as compute_fk reads it
    with_gripper = compute_ik(ros, 'ur5e', target, seed=[*np.add(Q_UR5E, 0.1)[order], 0.04],
                              seed_names=[*(UR5E[i] for i in order), 'gripper_joint'])
    np.testing.assert_array_equal(with_gripper.solution.position, solved)
    assert 'seed: from the request; ignored unknown joint(s): gripper_joint' in \
        with_gripper.message, with_gripper.message


def test_all_solutions_are_distinct_and_each_satisfies_fk(ros):
    target = fk_pose('ur5e', Q_UR5E)
    seed = np.add(Q_UR5E, 0.05)
    response = compute_ik(ros, 'ur5e', target, seed=seed, all_solutions=True, max_restarts=200,
                          timeout=20.0)
    assert response.success, response.message
    solutions = [np.array(s.position) for s in response.solutions]
    assert len(solutions) >= 4, (len(solutions), response.message)
    assert f'{len(solutions)} distinct solution(s)' in response.message
    np.testing.assert_allclose(solutions[0], response.solution.position, atol=0.0)
    for index, (message, q) in enumerate(zip(response.solutions, solutions)):
        assert list(message.name) == UR5E and message.header.frame_id == 'base'
        position, angle = errors('ur5e', q, target)
        assert position <= 1e-9 and angle <= 1e-9, (index, position, angle)
        for other in solutions[:index]:
            assert np.abs(wrapped(q, other)).max() > 1e-6, 'distinct'
    distances = [np.linalg.norm(q - seed) for q in solutions]
    assert distances == sorted(distances), 'nearest to the seed first'
    # Different arm configurations: shoulder, elbow or wrist flipped.
    assert len({tuple(np.sign(np.round(wrapped(q, 0.0)[[2, 4]], 9))) for q in solutions}) >= 2


def test_readme_ur5e_example_has_at_most_the_eight_solutions(ros):
    """The README's pose (tool down, wrist_3 at pi on some branches): no solution twice."""
    target = Pose(position=Point(x=-0.4919, y=-0.1333, z=0.4879),
                  orientation=Quaternion(x=0.7071068, y=0.7071068, z=0.0, w=0.0))
    response = compute_ik(ros, 'ur5e', target, seed=[0.0, -1.5, 1.5, -1.5, -1.5, 0.0],
                          all_solutions=True)
    assert response.success, response.message
    assert response.solver == 'closed form (UR-type)', response.message
    solutions = [np.array(s.position) for s in response.solutions]
    # A UR arm has at most 8 solutions modulo whole turns (an analytic count): here all 8.
    assert len(solutions) == 8, [np.round(wrapped(q, 0.0), 4) for q in solutions]
    for index, q in enumerate(solutions):
        for other in solutions[:index]:
            assert np.abs(wrapped(q, other)).max() > 1e-6, (q, other)
    np.testing.assert_allclose(wrapped(response.solution.position,
                                       [0.0, -math.pi / 2, math.pi / 2, -math.pi / 2,
                                        -math.pi / 2, 0.0]), 0.0, atol=1e-6)


def test_ur5e_is_answered_from_the_closed_form_with_every_branch(ros):
    target = fk_pose('ur5e', Q_UR5E)
    response = compute_ik(ros, 'ur5e', target, seed=np.add(Q_UR5E, 0.05), all_solutions=True)
    assert response.solver == 'closed form (UR-type)' and response.iterations == 0
    assert 'closed form (UR-type)' in response.message and 'restart' not in response.message
    solutions = [np.array(s.position) for s in response.solutions]
    expected = core.closed_form_solutions(CHAINS['ur5e'], pose_matrix(target),
                                          np.add(Q_UR5E, 0.05)).q
    np.testing.assert_allclose(solutions, expected, atol=1e-12)  # (the pose's last bits)
    assert len(solutions) == 8
    unreachable = compute_ik(ros, 'ur5e', Pose(position=Point(x=3.0)), max_restarts=1,
                             timeout=1.0)
    assert not unreachable.success and unreachable.solver == 'numerical'
    position_only = compute_ik(ros, 'ur5e', target, position_only=True)
    assert position_only.success and position_only.solver == 'numerical'


def test_nearest_searches_until_the_timeout(ros):
    target = fk_pose('three_link', [0.7, -0.4, 1.1])
    first = compute_ik(ros, 'three_link', target, position_only=True, seed=[0.0, 0.0, 0.0],
                       max_restarts=1)
    nearest = compute_ik(ros, 'three_link', target, position_only=True, seed=[0.0, 0.0, 0.0],
                         max_restarts=1, nearest=True, timeout=0.3)
    assert first.success and nearest.success and nearest.solver == 'numerical'
    assert restarts(nearest) > 1, nearest.message  # the timeout ended it, not max_restarts
    assert np.linalg.norm(nearest.solution.position) <= np.linalg.norm(
        first.solution.position) + 1e-12


class JointStates:
    """Publish joint states to one node and wait until its pose of each is published."""

    def __init__(self, ros, key):
        node, self.client = ros.nodes[key], ros.client
        self.names = NAMES[key]
        self.poses = Subscription(self.client, PoseStamped, node.name('end_effector_pose'))
        self.pub = self.client.node.create_publisher(JointState, node.name('joint_states'),
                                                     QoSProfile(depth=10))
        assert self.client.spin_until(lambda: self.pub.get_subscription_count() > 0, 10.0)

    def publish(self, q, sec):
        msg = JointState(name=self.names, position=[float(v) for v in q])
        msg.header.stamp.sec = sec
        self.pub.publish(msg)
        assert self.client.spin_until(
            lambda: any(m.header.stamp.sec == sec for m in self.poses.messages), 10.0), \
            'the node took the joint state'

    def close(self):
        self.client.node.destroy_publisher(self.pub)


def test_empty_seed_uses_the_latest_joint_state(ros):
    """A target with several solutions: the answer is the one nearest the last joint state."""
    chain = CHAINS['ur5e']
    T = core.forward_kinematics(chain, np.array(Q_UR5E))
    target = pose_of(T)
    every = core.inverse_kinematics(chain, T, np.array(Q_UR5E), all_solutions=True,
                                    max_restarts=200, timeout=20.0)
    branches = every.solutions
    assert len(branches) >= 4
    states = JointStates(ros, 'ur5e')
    try:
        for sec, branch in enumerate(branches[:4], start=700):
            near = np.asarray(branch) + 0.05  # the last joint state: near this branch
            states.publish(near, sec)
            response = compute_ik(ros, 'ur5e', target)   # empty seed
            solved = check_solution(ros, 'ur5e', response, target)
            assert 'seed: the latest joint state' in response.message, response.message
            distances = [np.abs(wrapped(solved, s)).max() for s in branches]
            assert int(np.argmin(distances)) == sec - 700, distances
            assert np.abs(solved - near).max() < 0.2, (solved, near)
            # An explicit seed wins over the joint state.
            other = branches[(sec - 700 + 1) % 4]
            explicit = compute_ik(ros, 'ur5e', target, seed=other)
            np.testing.assert_allclose(wrapped(explicit.solution.position, other), 0.0,
                                       atol=1e-6)
    finally:
        states.close()


def test_empty_seed_without_joint_states_is_zeros(ros, domain_id):
    node = NodeProcess('dh_pose_publisher', domain_id, ros_args=params_file('ur5e.yaml'))
    with running(domain_id, {'fresh': node},
                 [(ComputeInverseKinematics, node.name('compute_ik'))], 'ik_fresh') as fresh:
        request = ComputeInverseKinematics.Request(target=PoseStamped(pose=fk_pose(
            'ur5e', [0.1, -0.2, 0.3, 0.1, 0.2, 0.1])))
        response = fresh.client.call(ComputeInverseKinematics, node.name('compute_ik'), request,
                                     timeout=CALL_TIMEOUT)
        assert response.success, response.message
        assert 'seed: zeros (no joint state received yet)' in response.message


# -- unmet, refused, timed ----------------------------------------------------------------

def test_unreachable_target_returns_the_closest_configuration(ros):
    target = Pose(position=Point(x=3.0, y=0.0, z=0.2))
    response = compute_ik(ros, 'ur5e', target, position_only=True, timeout=3.0)
    assert not response.success
    assert 'target not met' in response.message and 'out of reach' in response.message, \
        response.message
    assert len(response.solution.position) == 6
    position, _ = errors('ur5e', response.solution.position, target)
    assert response.position_error == pytest.approx(position, abs=1e-9)
    # The UR5e reaches about 1 m: the closest point is on the far side of its workspace.
    assert 1.5 < response.position_error < 2.5, response.position_error
    assert response.iterations > 0


def test_wrong_frame_names_both_frames(ros):
    response = compute_ik(ros, 'ur5e', fk_pose('ur5e', Q_UR5E), frame_id='map')
    assert not response.success
    assert response.message.startswith('target.header.frame_id:'), response.message
    assert "'map'" in response.message and "'base'" in response.message
    assert len(response.solution.position) == 0


NAN, INF = math.nan, math.inf


@pytest.mark.parametrize('change, needle', [
    ({'x': NAN}, r'^target\.pose\.position\.x is not finite \(nan\)$'),
    ({'z': -INF}, r'^target\.pose\.position\.z is not finite \(-inf\)$'),
    ({'y': 2e4}, r'^target\.pose\.position\.y = 20000 is outside \[-10000, 10000\] m$'),
    ({'q': [0.0, 0.0, 0.0, 0.0]}, r'^target\.pose\.orientation'),
    ({'q': [NAN, 0.0, 0.0, 1.0]}, r'^target\.pose\.orientation'),
    ({'tolerance': -1e-9}, r'^tolerance: must be in \[0, 1\]'),
    ({'tolerance': NAN}, r'^tolerance: must be in \[0, 1\].*nan$'),
    ({'tolerance': 2.0}, r'^tolerance: must be in \[0, 1\]'),
    ({'timeout': -0.5}, r'^timeout: must be >= 0 s .*-0\.5$'),
    ({'timeout': NAN}, r'^timeout: must be >= 0 s .*nan$'),
    ({'seed': ([0.0] * 5, UR5E[:5])}, r'^seed\.name: missing joint\(s\) wrist_3_joint$'),
    ({'seed': ([0.0] * 5, [])}, r'^seed\.position has 5 values; expected 6'),
    ({'seed': ([0.0, NAN, 0.0, 0.0, 0.0, 0.0], UR5E)},
     r'^seed\.position\[1\] \(joint shoulder_lift_joint\) is not finite \(nan\)$'),
    ({'seed': ([0.0, 0.0, 2e6, 0.0, 0.0, 0.0], UR5E)},
     r'^seed\.position\[2\] \(joint elbow_joint\) = 2e\+06 is outside'),
    ({'seed': ([0.0] * 6, ['j' * 300] + UR5E[1:])},
     r'^seed\.name\[0\]: 300 characters exceed the limit of 256 \(parameter '
     r'max_string_length raises it\)$'),
    ({'frame': 'f' * 300}, r'^target\.header\.frame_id: 300 characters exceed the limit'),
    ({'frame': ' base'}, r"^target\.header\.frame_id: frame ' base' is not the node's "
                         r"base_frame 'base'"),
])
def test_bad_requests_name_the_field(ros, change, needle):
    target = fk_pose('ur5e', Q_UR5E)
    p = target.position
    for axis in 'xyz':
        if axis in change:
            setattr(p, axis, change[axis])
    if 'q' in change:
        target.orientation = Quaternion(x=change['q'][0], y=change['q'][1], z=change['q'][2],
                                        w=change['q'][3])
    fields = {k: change[k] for k in ('tolerance', 'timeout') if k in change}
    seed, names = change.get('seed', (None, None))
    response = compute_ik(ros, 'ur5e', target, frame_id=change.get('frame'), seed=seed,
                          seed_names=names, **fields)
    assert not response.success
    assert re.search(needle, response.message), response.message
    assert response.solver == '' and not response.solution.position  # refused: nothing solved
    # The refusal came from the executor's thread (the closed form's path): the node goes on.
    good = compute_ik(ros, 'ur5e', fk_pose('ur5e', Q_UR5E))
    assert good.success and good.solver == 'closed form (UR-type)', good.message
    assert len(response.solution.position) == 0 and len(response.solutions) == 0
    assert compute_ik(ros, 'ur5e', fk_pose('ur5e', Q_UR5E), seed=Q_UR5E).success


def test_quaternion_of_any_scale_is_normalized(ros):
    target = fk_pose('ur5e', Q_UR5E)
    o = target.orientation
    for scale in (1e-3, 7.0, 1e200):
        scaled = Pose(position=target.position, orientation=Quaternion(
            x=o.x * scale, y=o.y * scale, z=o.z * scale, w=o.w * scale))
        response = compute_ik(ros, 'ur5e', scaled, seed=Q_UR5E)
        check_solution(ros, 'ur5e', response, target)


def test_tolerance_and_restarts_are_used(ros):
    target = fk_pose('ur5e', Q_UR5E)
    loose = compute_ik(ros, 'ur5e', target, seed=np.add(Q_UR5E, 0.3), tolerance=1e-3)
    assert loose.success and loose.position_error <= 1e-3 and loose.orientation_error <= 1e-3
    tight = compute_ik(ros, 'ur5e', target, seed=np.add(Q_UR5E, 0.3))
    assert tight.success and tight.iterations >= loose.iterations
    # One restart only: an unreachable target ends after 2 runs, long before the timeout.
    far = Pose(position=Point(x=5.0))
    one = compute_ik(ros, 'ur5e', far, position_only=True, max_restarts=1, timeout=30.0)
    assert not one.success and restarts(one) == 1 and one.iterations > 0, one.message
    assert 'the timeout ended the search' not in one.message, one.message


def restarts(response):
    """Return the restarts a compute_ik answer reports (its message: 'N restart(s)')."""
    counts = re.findall(r'(\d+) restart\(s\)', response.message)
    assert len(counts) == 1, response.message
    return int(counts[0])


def set_parameters(ros, key, **values):
    node = ros.nodes[key]
    request = SetParameters.Request(parameters=[
        Parameter(name, value=value).to_parameter_msg() for name, value in values.items()])
    return ros.client.call(SetParameters, node.name('dh_pose_publisher/set_parameters'),
                           request).results


def test_a_search_holds_neither_the_poses_nor_the_other_services(ros):
    """compute_ik runs on a worker thread: joint states and compute_fk are served meanwhile."""
    request = ComputeInverseKinematics.Request(max_restarts=1_000_000, timeout=4.0)
    request.target = PoseStamped(pose=Pose(position=Point(x=5.0, y=1.0)))
    request.target.header.frame_id = BASE['ur5e']
    search = ros.client.client(ComputeInverseKinematics,
                               ros.nodes['ur5e'].name('compute_ik')).call_async(request)
    states = JointStates(ros, 'ur5e')
    try:
        for sec in range(900, 905):   # each waits for the node's pose of it
            states.publish(np.add(Q_UR5E, 0.01 * (sec - 900)), sec)
        fk = compute_fk(ros, 'ur5e', Q_UR5E)
        assert fk.success, fk.message
        assert not search.done(), 'the search ended before the poses and compute_fk'
        assert ros.client.spin_until(search.done, CALL_TIMEOUT)
        response = search.result()
        assert not response.success
        assert 'the timeout ended the search' in response.message, response.message
    finally:
        states.close()


def test_timeout_is_honoured_and_capped(ros):
    """The timeout, not the restarts, ends a search (how long it takes: bench/bench_ik.py)."""
    far = Pose(position=Point(x=5.0, y=1.0))
    response = compute_ik(ros, 'ur5e', far, max_restarts=1_000_000, timeout=0.5)
    assert not response.success
    assert 'the timeout ended the search' in response.message, response.message
    assert 0 < restarts(response) < 1_000_000 and response.iterations > 0, response.message
    # A huge (or infinite) timeout is capped to ik_max_timeout, which the node says.
    result, = set_parameters(ros, 'ur5e', ik_max_timeout=1.0)
    assert result.successful, result.reason
    try:
        for huge in (1e9, INF):
            response = compute_ik(ros, 'ur5e', far, max_restarts=1_000_000, timeout=huge)
            assert not response.success
            assert 'capped to ik_max_timeout = 1 s' in response.message, response.message
            assert 'the timeout ended the search' in response.message, response.message
            assert restarts(response) < 1_000_000, response.message
        solved = compute_ik(ros, 'ur5e', fk_pose('ur5e', Q_UR5E), seed=Q_UR5E, timeout=1e9)
        assert solved.success and 'capped to ik_max_timeout = 1 s' in solved.message
    finally:
        result, = set_parameters(ros, 'ur5e', ik_max_timeout=10.0)
        assert result.successful, result.reason


@pytest.mark.parametrize('values, needle', [
    ({'ik_timeout': 20.0}, 'ik_timeout: 20 s is more than ik_max_timeout = 10 s'),
    ({'ik_tolerance': 0.0}, 'ik_tolerance out of range'),
    ({'ik_max_timeout': 1e6}, 'ik_max_timeout out of range'),
    ({'ik_max_restarts': -1}, 'ik_max_restarts out of range'),
])
def test_ik_parameters_are_checked(ros, values, needle):
    result, = set_parameters(ros, 'ur5e', **values)
    assert not result.successful
    assert needle in result.reason, result.reason


def test_ik_default_parameters_apply(ros):
    results = set_parameters(ros, 'three_link', ik_tolerance=1e-4, ik_max_restarts=3)
    assert all(r.successful for r in results), [r.reason for r in results]
    try:
        target = Pose(position=Point(x=0.3, y=0.2, z=0.6))
        response = compute_ik(ros, 'three_link', target, position_only=True)
        assert response.success and response.position_error <= 1e-4, response.message
        far = compute_ik(ros, 'three_link', Pose(position=Point(x=3.0)), position_only=True)
        assert not far.success and '3 restart(s)' in far.message, far.message
    finally:
        set_parameters(ros, 'three_link', ik_tolerance=1e-10, ik_max_restarts=20)
