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
Reliability under hostile load (issue #11): every finding of the report, through real processes.

The suite (all three nodes in one process) runs in a namespace of its own; this process
publishes, subscribes and calls its services over loopback DDS. Each test names the finding
it reproduces: a crash, lost answers, blocking without limits, unbounded memory and logs,
silent wrong or stale output, unreported loss.
"""


from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Point, PoseStamped, Quaternion
import numpy as np
from pose_tools_interfaces.srv import (ComputeForwardKinematics, ComputeInverseKinematics,
                                       ConvertRotation, GetCameraModel, ProjectPoints)
import pytest
from rcl_interfaces.srv import GetParameters, SetParameters, SetParametersAtomically
from rclpy.parameter import Parameter, parameter_value_to_python
from rclpy.qos import QoSProfile
from ros_harness import NodeProcess, running, ScriptProcess
from sensor_msgs.msg import CameraInfo, JointState

JOINTS = ['joint1', 'joint2', 'joint3']
SERVICES = [(ConvertRotation, 'convert_rotation'), (ComputeForwardKinematics, 'compute_fk'),
            (ComputeInverseKinematics, 'compute_ik'), (ProjectPoints, 'project_points')]


@pytest.fixture(scope='module')
def suite(domain_id):
    node = NodeProcess('pose_tools_suite', domain_id)
    with running(domain_id, {'suite': node},
                 [(t, node.name(n)) for t, n in SERVICES]) as ros:
        yield ros.nodes['suite'], ros.client


def set_parameters(suite, node_name, **values):
    """Set parameters of one node of the suite one by one; return the SetParametersResults."""
    node, client = suite
    request = SetParameters.Request(parameters=[
        Parameter(name, value=value).to_parameter_msg() for name, value in values.items()])
    return client.call(SetParameters, node.name(f'{node_name}/set_parameters'), request).results


def get_parameter(suite, node_name, name):
    node, client = suite
    response = client.call(GetParameters, node.name(f'{node_name}/get_parameters'),
                           GetParameters.Request(names=[name]))
    return parameter_value_to_python(response.values[0]) if response.values else None


def diagnostics_of(suite, node_name, timeout=5.0):
    """Return the next /diagnostics status of one node of the suite, as a dict, and its size."""
    node, client = suite
    seen = []
    sub = client.node.create_subscription(DiagnosticArray, '/diagnostics', seen.append, 10)
    try:
        mine = lambda: [s for m in seen for s in m.status  # noqa: E731
                        if s.name.startswith(f'{node.namespace}/{node_name}:')]
        assert client.spin_until(lambda: mine(), timeout), f'no diagnostics of {node_name}'
        status = mine()[-1]
        size = len(status.message) + sum(len(kv.key) + len(kv.value) for kv in status.values)
        return {kv.key: kv.value for kv in status.values}, status, size
    finally:
        client.node.destroy_subscription(sub)


def diagnostics_when(suite, node_name, condition, timeout=30.0):
    """Return diagnostics_of(suite, node_name) once its values meet condition (or the last)."""
    _, client = suite
    end = client.node.get_clock().now().nanoseconds + int(timeout * 1e9)
    values = diagnostics_of(suite, node_name)
    while not condition(values[0]) and client.node.get_clock().now().nanoseconds < end:
        values = diagnostics_of(suite, node_name)
    return values


def fk_request(positions, names=JOINTS):
    return ComputeForwardKinematics.Request(joint_state=JointState(name=names,
                                                                   position=positions))


def ik_request(x, y, z, **fields):
    """Return a position_only compute_ik request of the three-link arm."""
    request = ComputeInverseKinematics.Request(position_only=True, **fields)
    request.target.pose.position = Point(x=x, y=y, z=z)
    return request


def assert_suite_answers(suite):
    """Every node of the suite still answers a valid request."""
    node, client = suite
    node.assert_alive()
    assert client.call(ConvertRotation, node.name('convert_rotation'), ConvertRotation.Request(
        input_type='quaternion', quaternions=[Quaternion(w=1.0)])).success
    assert client.call(ComputeForwardKinematics, node.name('compute_fk'),
                       fk_request([0.1, 0.2, 0.3])).success
    assert client.call(ComputeInverseKinematics, node.name('compute_ik'),
                       ik_request(0.4, 0.2, 0.7, timeout=5.0)).success
    assert client.call(ProjectPoints, node.name('project_points'), ProjectPoints.Request(
        points=[Point(z=1.0)], points_frame='camera')).success


class Poses:
    """The end_effector_pose messages of the suite, and a joint_states publisher."""

    def __init__(self, suite):
        node, client = suite
        self.client = client
        self.messages = []
        self.sub = client.node.create_subscription(
            PoseStamped, node.name('end_effector_pose'), self.messages.append, 100)
        self.pub = client.node.create_publisher(JointState, node.name('joint_states'),
                                                QoSProfile(depth=100))
        assert client.spin_until(lambda: self.pub.get_subscription_count() > 0, 10.0)

    def publish(self, names, positions, sec, frame_id=''):
        msg = JointState(name=names, position=positions)
        msg.header.stamp.sec = sec
        msg.header.frame_id = frame_id
        self.pub.publish(msg)

    def stamps(self):
        return [m.header.stamp.sec for m in self.messages]

    def close(self):
        self.client.node.destroy_subscription(self.sub)
        self.client.node.destroy_publisher(self.pub)


# -- 1. crash --------------------------------------------------------------------------------

def test_huge_joint_value_is_dropped_and_the_suite_lives(suite):
    """Finding 1: joint1 = 1e308 killed dh_pose_publisher and the suite with it."""
    node, client = suite
    poses = Poses(suite)
    try:
        poses.publish(JOINTS, [1e308, 0.0, 0.0], sec=11)
        poses.publish(JOINTS, [0.1, 0.2, 0.3], sec=12)
        assert client.spin_until(lambda: 12 in poses.stamps(), 10.0), poses.stamps()
        assert 11 not in poses.stamps()
    finally:
        poses.close()
    values, _, _ = diagnostics_of(suite, 'dh_pose_publisher')
    assert 'position' in values['last_drop_reason'] and '1e+308' in values['last_drop_reason']
    response = client.call(ComputeForwardKinematics, node.name('compute_fk'),
                           fk_request([1e308, 0.0, 0.0]))
    assert not response.success
    assert response.message.startswith('joint_state.position[0]'), response.message
    assert 'math domain error' not in response.message
    assert_suite_answers(suite)


def test_huge_table_values_are_refused_naming_the_parameter(suite):
    """Finding 1: theta = [1e308, 0, 0] was accepted, and every joint state then failed."""
    for name, value in (('theta', [1e308, 0.0, 0.0]), ('d', [0.0, 1e308, 0.0]),
                        ('a', [0.0, 0.0, -1e300]), ('alpha', [90.0, 0.0, 0.0])):
        result, = set_parameters(suite, 'dh_pose_publisher', **{name: value})
        assert not result.successful and result.reason.startswith(f'{name}['), result.reason
        assert get_parameter(suite, 'dh_pose_publisher', name) != value
    assert_suite_answers(suite)


# -- 2. lost answers -------------------------------------------------------------------------

def test_small_calls_during_a_big_one_are_all_answered(suite):
    """Finding 2: small calls every 10 ms beside a big call lost hundreds of answers."""
    node, client = suite
    quaternions = [Quaternion(x=0.1, y=0.2, z=0.3, w=0.9)] * 20_000   # max_items
    service = client.client(ConvertRotation, node.name('convert_rotation'))
    request = ConvertRotation.Request(input_type='euler', euler_angles=[0.1, 0.2, 0.3])
    # The client is matched with the service first (a long-lived client's state): the first
    # answer of a brand-new client can be lost to DDS discovery, which is not this test's
    # subject. The big call goes first, so the small ones queue behind it in the node.
    assert client.call(ConvertRotation, node.name('convert_rotation'), request).success
    big = service.call_async(
        ConvertRotation.Request(input_type='quaternion', quaternions=quaternions))
    futures = []
    for _ in range(300):
        futures.append(service.call_async(request))
        client.spin_for(0.01)
    assert client.spin_until(lambda: big.done() and all(f.done() for f in futures), 120.0), \
        (f'{sum(not f.done() for f in futures)} of {len(futures)} small calls unanswered, '
         f'big call answered: {big.done()}')
    assert all(f.result().success for f in futures)
    assert big.result().success and len(big.result().quaternions) == 20_000


def test_calls_during_a_long_compute_ik_search_are_all_answered(suite):
    """An unmet compute_ik search holds the suite's executor until its timeout, no longer."""
    node, client = suite
    fk = client.client(ComputeForwardKinematics, node.name('compute_fk'))
    ik = client.client(ComputeInverseKinematics, node.name('compute_ik'))
    assert client.call(ComputeInverseKinematics, node.name('compute_ik'),
                       ik_request(0.4, 0.2, 0.7)).success   # matched first (see above)
    search = ik.call_async(ik_request(5.0, 0.0, 0.0, timeout=2.0, max_restarts=2 ** 32 - 1))
    futures = []
    for _ in range(100):
        futures.append(fk.call_async(fk_request([0.1, 0.2, 0.3])))
        client.spin_for(0.01)
    assert client.spin_until(lambda: search.done() and all(f.done() for f in futures), 60.0), \
        f'{sum(not f.done() for f in futures)} of {len(futures)} compute_fk calls unanswered'
    answer = search.result()
    assert not answer.success and 'the timeout ended the search' in answer.message, \
        answer.message
    assert 'out of reach' in answer.message and len(answer.solution.position) == 3
    assert all(f.result().success for f in futures)
    assert_suite_answers(suite)


# -- 3. limits -------------------------------------------------------------------------------

@pytest.mark.parametrize('service, srv_type, node_name, request_of', [
    ('convert_rotation', ConvertRotation, 'rotation_converter', lambda n: ConvertRotation.Request(
        input_type='matrix', matrices=[1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0] * n)),
    ('project_points', ProjectPoints, 'camera_projector', lambda n: ProjectPoints.Request(
        points=[Point(z=1.0)] * n, points_frame='camera')),
    ('compute_fk', ComputeForwardKinematics, 'dh_pose_publisher', lambda n: fk_request(
        [0.0] * (n + 3), JOINTS + [f'extra{i}' for i in range(n)])),
])
def test_requests_over_max_items_are_refused_naming_the_limit(suite, service, srv_type,
                                                              node_name, request_of):
    """Finding 3: any request size was taken; a request over max_items names the limit."""
    node, client = suite
    default = get_parameter(suite, node_name, 'max_items')
    result, = set_parameters(suite, node_name, max_items=20)
    assert result.successful, result.reason
    try:
        within = client.call(srv_type, node.name(service), request_of(17))
        assert within.success, within.message
        over = client.call(srv_type, node.name(service), request_of(21))
        assert not over.success
        assert 'exceed the limit of 20 items (parameter max_items raises it)' in over.message
    finally:
        set_parameters(suite, node_name, max_items=default)
    assert client.call(srv_type, node.name(service), request_of(21)).success


def test_compute_ik_requests_over_the_limits_are_refused_naming_them(suite):
    """The request limits apply to compute_ik's seed and target as to every request."""
    node, client = suite
    service = node.name('compute_ik')
    default = get_parameter(suite, 'dh_pose_publisher', 'max_items')
    result, = set_parameters(suite, 'dh_pose_publisher', max_items=20)
    assert result.successful, result.reason
    try:
        seed = JointState(name=JOINTS + [f'extra{i}' for i in range(18)], position=[0.0] * 21)
        over = client.call(ComputeInverseKinematics, service, ik_request(0.4, 0.2, 0.7,
                                                                         seed=seed))
        assert not over.success
        assert over.message == ('seed.name: 21 items exceed the limit of 20 items (parameter '
                                'max_items raises it)'), over.message
        within = client.call(ComputeInverseKinematics, service, ik_request(
            0.4, 0.2, 0.7, seed=JointState(name=JOINTS, position=[0.1, 0.2, 0.3])))
        assert within.success, within.message
    finally:
        set_parameters(suite, 'dh_pose_publisher', max_items=default)
    before = len(node.log())
    request = ik_request(0.4, 0.2, 0.7)
    request.target.header.frame_id = 'm' * 5_000_000
    response = client.call(ComputeInverseKinematics, service, request, timeout=30.0)
    assert not response.success
    assert response.message == ('target.header.frame_id: 5000000 characters exceed the limit of '
                                '256 (parameter max_string_length raises it)')
    request.target.header.frame_id = 'map ' * 60   # within the limit, not the base frame
    response = client.call(ComputeInverseKinematics, service, request)
    assert not response.success and len(response.message) < 1000, response.message
    client.spin_for(0.5)
    assert len(node.log()) - before < 2000, node.log()[before:][:3000]
    assert_suite_answers(suite)


def test_a_huge_point_request_is_refused_at_once(suite):
    """Finding 3: one project_points call of 10^6 points held the suite for 7.4 s."""
    node, client = suite
    points = [Point(x=0.1, y=0.2, z=1.0)] * 300_000
    response = client.call(ProjectPoints, node.name('project_points'), ProjectPoints.Request(
        points=points, points_frame='camera'), timeout=60.0)
    assert not response.success
    assert response.message == ('points: 300000 items exceed the limit of 100000 items '
                                '(parameter max_items raises it)')
    assert len(response.u) == 0
    assert_suite_answers(suite)


def test_long_strings_are_refused_naming_the_limit(suite):
    """Finding 4: a 10 MB euler_sequence was echoed whole into the answer and the logs."""
    node, client = suite
    before = len(node.log())
    response = client.call(ConvertRotation, node.name('convert_rotation'), ConvertRotation.Request(
        input_type='euler', euler_angles=[0.0, 0.0, 0.0], euler_sequence='x' * 10_000_000),
        timeout=30.0)
    assert not response.success
    assert response.message == ('euler_sequence: 10000000 characters exceed the limit of 256 '
                                '(parameter max_string_length raises it)')
    response = client.call(ConvertRotation, node.name('convert_rotation'), ConvertRotation.Request(
        input_type='euler', euler_angles=[0.0, 0.0, 0.0], euler_sequence='q' * 200))
    assert not response.success and len(response.message) < 1000, response.message
    client.spin_for(0.5)
    assert len(node.log()) - before < 2000, node.log()[before:][:3000]


def test_big_tables_are_refused_and_updates_stay_linear(suite):
    """Finding 3: a 10^4-link table update blocked the node for 40 s."""
    node, client = suite
    table = lambda n: {  # noqa: E731
        'a': [0.01] * n, 'alpha': [0.0] * n, 'd': [0.0] * n, 'theta': [0.0] * n,
        'joint_types': ['revolute'] * n, 'joint_names': [f'j{i}' for i in range(n)],
        'lower_limits': [], 'upper_limits': []}
    request = lambda values: SetParameters.Request(parameters=[  # noqa: E731
        (Parameter(k, value=v) if len(v) else Parameter(k, Parameter.Type.DOUBLE_ARRAY, v))
        .to_parameter_msg() for k, v in values.items()])
    atomic = node.name('dh_pose_publisher/set_parameters_atomically')
    original = {name: get_parameter(suite, 'dh_pose_publisher', name) for name in table(1)}
    original = {name: value for name, value in original.items() if value is not None}
    over = client.call(SetParametersAtomically, atomic, SetParametersAtomically.Request(
        parameters=request(table(1001)).parameters), timeout=30.0)
    assert not over.result.successful
    assert over.result.reason == ('a: 1001 links exceed the limit of 1000 (parameter max_links '
                                  'raises it)')
    done = client.call(SetParametersAtomically, atomic, SetParametersAtomically.Request(
        parameters=request(table(1000)).parameters), timeout=30.0)
    assert done.result.successful, done.result.reason
    poses = Poses(suite)
    try:
        poses.publish([f'j{i}' for i in range(1000)], [0.001] * 1000, sec=31)
        assert client.spin_until(lambda: 31 in poses.stamps(), 20.0)
        pose = poses.messages[-1].pose
        # 1000 links of 0.01 m about z turning 0.001 rad each: an arc of radius ~ 10 m.
        angles = 0.001 * np.arange(1, 1001)
        assert pose.position.x == pytest.approx(0.01 * np.cos(angles).sum(), abs=1e-9)
        assert pose.position.y == pytest.approx(0.01 * np.sin(angles).sum(), abs=1e-9)
    finally:
        poses.close()
        client.call(SetParametersAtomically, atomic, SetParametersAtomically.Request(
            parameters=request(original).parameters))
    assert_suite_answers(suite)


# -- 4. memory -------------------------------------------------------------------------------

def test_oversized_joint_state_strings_are_dropped_with_bounded_diagnostics(suite):
    """Finding 4: 2 MB frame ids and 1 MB unknown names were kept and echoed at 1 Hz."""
    node, client = suite
    poses = Poses(suite)
    try:
        poses.publish(JOINTS, [0.1, 0.2, 0.3], sec=41, frame_id='f' * 2_000_000)
        poses.publish(JOINTS + ['n' * 1_000_000], [0.1, 0.2, 0.3, 0.0], sec=42)
        poses.publish(JOINTS, [0.1, 0.2, 0.3], sec=43)
        assert client.spin_until(lambda: 43 in poses.stamps(), 10.0)
        assert not {41, 42} & set(poses.stamps())
    finally:
        poses.close()
    values, _, size = diagnostics_of(suite, 'dh_pose_publisher')
    assert size < 5000, size
    assert 'max_string_length' in values['last_drop_reason'], values
    assert 'nnnnnnnnnn' not in values['unknown_joints']


def rss(pid):
    """Return the resident set size of a process in MB."""
    for line in open(f'/proc/{pid}/status'):
        if line.startswith('VmRSS:'):
            return int(line.split()[1]) / 1024
    raise AssertionError(f'no VmRSS for {pid}')


def test_flood_of_oversized_joint_states_stays_bounded(suite):
    """Finding 4: a flood with 2 MB frame ids left the node at 2.1 GB (a 1000-deep queue)."""
    node, client = suite
    before, _, _ = diagnostics_of(suite, 'dh_pose_publisher')
    start = rss(node.process.pid)
    poses = Poses(suite)
    try:
        for sec in range(1000, 1300):
            poses.publish(JOINTS, [0.1, 0.2, 0.3], sec=sec, frame_id='f' * 2_000_000)
        poses.publish(JOINTS, [0.1, 0.2, 0.3], sec=1300)
        assert client.spin_until(lambda: 1300 in poses.stamps(), 60.0)
        assert not set(range(1000, 1300)) & set(poses.stamps())
    finally:
        poses.close()
    grown = rss(node.process.pid) - start
    after, _, _ = diagnostics_of(suite, 'dh_pose_publisher')
    dropped = int(after['dropped']) - int(before['dropped'])
    received = int(after['received']) - int(before['received'])
    print(f'\nreliability: 300 joint states of 2 MB: VmRSS grew {grown:.0f} MB, {received} '
          f'received, {dropped} dropped')
    # The queue holds at most 100 messages (200 MB of these); 1000 held 2 GB.
    assert grown < 350, f'VmRSS grew {grown:.0f} MB'
    assert dropped == received - 1 and received >= 100


# -- 5. silent wrong or stale output ---------------------------------------------------------

@pytest.mark.parametrize('node_name, values, needle', [
    ('dh_pose_publisher', {'end_effector_frame': 'base_link'}, 'end_effector_frame'),
    ('dh_pose_publisher', {'base_frame': 'dh_link2'}, 'base_frame'),
    ('dh_pose_publisher', {'base_frame': 'base link'}, 'base_frame'),
    ('dh_pose_publisher', {'base_frame': 'b' * 1_000_000}, 'base_frame'),
    ('dh_pose_publisher', {'link_frame_prefix': 'dh link'}, 'link_frame_prefix'),
    ('camera_projector', {'camera_frame': 'base_link'}, 'camera_frame'),
    ('camera_projector', {'world_frame': ' base_link'}, 'world_frame'),
    ('camera_projector', {'fx': 1e-300}, 'fx'),
    ('rotation_converter', {'default_euler_sequence': 'x' * 5000},
     'default_euler_sequence: 5000 characters exceed the limit of 256'),
    ('dh_pose_publisher', {'dh_convention': 'ab ' * 2000}, 'dh_convention: 6000 characters'),
    ('camera_projector', {'distortion_model': 'é' * 3000}, 'distortion_model: 3000 characters'),
    ('camera_projector', {'distortion_coefficients': [0.5, -1e308, -1e308, 0.0, 0.0]},
     'distortion_coefficients'),
])
def test_bad_frames_and_ranges_are_refused(suite, node_name, values, needle):
    """Finding 5: TF loops, frame names with spaces or of 1 MB, absurd camera values."""
    result, = set_parameters(suite, node_name, **values)
    assert not result.successful
    assert needle in result.reason and len(result.reason) <= 1100, result.reason[:2000]
    name, value = next(iter(values.items()))
    assert get_parameter(suite, node_name, name) != value


def test_dh_convention_case_is_one_rule(domain_id, suite):
    """Finding 5: dh_convention:=Standard failed at start-up but was accepted at run time."""
    result, = set_parameters(suite, 'dh_pose_publisher', dh_convention='Standard')
    node = NodeProcess('dh_pose_publisher', domain_id,
                       ros_args=['-p', 'dh_convention:=Standard'])
    _, client = suite
    serving = client.client(ComputeForwardKinematics, node.name('compute_fk'))
    try:  # until it exits (a refused parameter) or serves (started)
        assert client.spin_until(lambda: node.process.poll() is not None or
                                 serving.service_is_ready(), 60.0), node.log()
        started = node.process.poll() is None
    finally:
        node.stop()
    assert started == result.successful, (result.reason, node.log())
    set_parameters(suite, 'dh_pose_publisher', dh_convention='standard')


def test_joint_state_without_configured_joints_is_not_republished(suite):
    """Finding 5: a joint state of unknown joints republished the last pose, new stamp."""
    node, client = suite
    poses = Poses(suite)
    try:
        poses.publish(JOINTS, [0.1, 0.2, 0.3], sec=51)
        assert client.spin_until(lambda: 51 in poses.stamps(), 10.0)
        before, _, _ = diagnostics_of(suite, 'dh_pose_publisher')
        for sec in range(52, 62):
            poses.publish(['gripper'], [0.5], sec=sec)
        poses.publish(JOINTS, [0.1, 0.2, 0.3], sec=62)
        assert client.spin_until(lambda: 62 in poses.stamps(), 10.0)
        assert not set(range(52, 62)) & set(poses.stamps()), poses.stamps()
    finally:
        poses.close()
    after, _, _ = diagnostics_of(suite, 'dh_pose_publisher')
    assert int(after['without_configured_joints']) - int(
        before['without_configured_joints']) == 10


@pytest.mark.parametrize('info, needle', [
    ({'k': [1e-300, 0, 320, 0, 500, 240, 0, 0, 1]}, 'k[0] (fx) = 1e-300 is outside'),
    ({'width': 2 ** 32 - 1}, 'width = 4294967295 is outside [1, 65536]'),
    ({'d': [1e300, 0, 0, 0, 0]}, 'd[0] (k1) = 1e+300 is outside'),
    ({'distortion_model': 'p' * 100_000}, 'max_string_length'),
])
def test_camera_info_is_checked_as_the_parameters_are(suite, info, needle):
    """Finding 5: camera_info accepted what the parameters reject (fx = 1e-300, ...)."""
    node, client = suite
    fields = {'k': [500.0, 0, 320, 0, 500, 240, 0, 0, 1], 'width': 640, 'height': 480,
              'distortion_model': 'plumb_bob', 'd': [0.0] * 5}
    fields.update(info)
    msg = CameraInfo(**fields)
    response = client.call(GetCameraModel, node.name('get_camera_model'),
                           GetCameraModel.Request(use_camera_info=True, camera_info=msg))
    assert not response.success and needle in response.message, response.message
    pub = client.node.create_publisher(CameraInfo, node.name('camera_info'), 10)
    try:
        before, _, _ = diagnostics_of(suite, 'camera_projector')
        dropped = lambda d: (int(d.get('camera_info_dropped', 0))  # noqa: E731
                             - int(before.get('camera_info_dropped', 0)))
        assert client.spin_until(lambda: pub.get_subscription_count() > 0, 10.0)
        pub.publish(msg)
        after, _, _ = diagnostics_when(suite, 'camera_projector', lambda d: dropped(d) > 0)
    finally:
        client.node.destroy_publisher(pub)
    assert dropped(after) == 1 and needle in after['last_camera_info_dropped_reason'], after
    assert after['camera_source'] == 'parameters'


def test_pixel_pitch_is_checked_against_its_range(suite):
    """Fuzzing: a pixel pitch of 1e308 mm answered focal_length_mm = inf."""
    node, client = suite
    for pitch in (1e308, 10.5, -1.0):
        response = client.call(GetCameraModel, node.name('get_camera_model'),
                               GetCameraModel.Request(pixel_pitch_x=0.0014, pixel_pitch_y=pitch))
        assert not response.success
        assert response.message.startswith('pixel_pitch_y: must be a finite pixel size in mm '
                                           'from 0 (unknown) to 10'), response.message
    response = client.call(GetCameraModel, node.name('get_camera_model'),
                           GetCameraModel.Request(pixel_pitch_x=0.0014, pixel_pitch_y=10.0))
    assert response.success and response.focal_length_mm_y == 525.0 * 10.0


# -- 6. unreported loss ----------------------------------------------------------------------

def test_flood_loss_is_reported(suite, domain_id):
    """Finding 6: a flood lost most messages in the queue and diagnostics said nothing."""
    node, client = suite
    before, _, _ = diagnostics_of(suite, 'dh_pose_publisher')
    count = 5000
    flood = ScriptProcess('flood_joint_states.py', domain_id, [
        node.name('joint_states'), count, 70_000, ','.join(JOINTS), '0.1,0.2,0.3',
        '--handshake'])
    assert flood.finish(timeout=120.0) == 0, flood.log_path.read_text()
    counted = lambda d: sum(int(d[k]) - int(before[k])  # noqa: E731
                            for k in ('received', 'lost_before_callback'))
    after, status, _ = diagnostics_when(suite, 'dh_pose_publisher', lambda d: counted(d) >= count)
    received = int(after['received']) - int(before['received'])
    lost = int(after['lost_before_callback']) - int(before['lost_before_callback'])
    print(f'\nreliability: flood of {count}: {received} received, {lost} reported lost')
    assert received + lost == count, after
    if lost:
        assert 'lost before the callback' in status.message
