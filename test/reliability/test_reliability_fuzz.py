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
Reliability: hypothesis-generated requests from this process against the real node processes.

Every service gets the requests of test/strategies/messages.py: random fields, NaN and inf,
empty, bulk (1000s of items) and wrong-length arrays, unknown strings and random CameraInfo and
pose overrides; one test per service sends 10^5-element requests. Every answer must satisfy the
properties of test/strategies/properties.py (the ones ``make fuzz`` checks too): a correct
result by round trips and scipy, or ``success=false`` with a message that names the refused
field; the node must never crash, hang (call timeout) or log a Traceback, and it must answer a
valid request correctly afterwards. The joint_states topic and the parameter services are
fuzzed the same way.

Examples are derandomized (the same requests in every run) and not shrunk: a crashed node
cannot answer the shrinking attempts, and the generated request is reported as it was. Each
test prints a ``reliability: ...`` count line, also under ``pytest -q``.
"""

import collections
import math
import os
import re

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point, Pose, PoseStamped, Quaternion, Transform, Vector3
from hypothesis import example, given, HealthCheck, Phase, settings
from hypothesis import strategies as st
import numpy as np
from pose_tools import core
from pose_tools_interfaces.srv import (BackprojectPixels, CalibrateHandEye, ComposeTransforms,
                                       ComputeForwardKinematics, ComputeInverseKinematics,
                                       ConvertRotation, GetCameraModel, ProjectPoints)
import pytest
from rcl_interfaces.msg import Parameter, ParameterType
from rcl_interfaces.srv import GetParameters, SetParameters
from ros_harness import (NodeProcess, params_file, pose_matrix, report, running, Subscription,
                         UR5E)
from sensor_msgs.msg import CameraInfo, JointState
from strategies import messages as msgs
from strategies import tolerances as tol
from strategies.properties import (check_answer, check_reason, check_rejection, pose_from_values,
                                   Setup)

CALL_TIMEOUT = 30.0
HUGE = 100_000
#: Requests of rotations and transforms at rotation_converter's default max_items (20,000):
#: rclpy needs microseconds per nested message to read them.
ROTATION_HUGE = 20_000
# A custom chain with two prismatic joints (which can overflow to inf), a base and a tool
# transform; given by parameters instead of a preset.
SLIDER = ['slide1', 'turn2', 'slide3']
SLIDER_TABLE = {
    'dh_convention': 'standard', 'joint_names': SLIDER,
    'joint_types': ['prismatic', 'revolute', 'prismatic'],
    'a': [0.1, 0.3, 0.0], 'alpha': [0.0, 0.0, 0.0], 'd': [0.2, 0.0, 0.05],
    'theta': [0.0, 0.5, 0.0], 'base_transform': [0.1, -0.2, 0.3, 0.0, 0.0, 0.3826834323650898,
                                                 0.9238795325112867],
    'tool_transform': [0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 1.0],
    'lower_limits': [-1.0, -3.0, 0.0], 'upper_limits': [1.0, 3.0, 0.5]}
# config/camera.yaml
NODE_CAMERA = core.camera_from_intrinsics(525.0, 525.0, 319.5, 239.5, 640, 480)
SPECIAL = (0.0, -0.0, 1.0, -1.0, 0.5, 1e-300, -1e-300, 5e-324, 1e300, -1e300,
           1.7976931348623157e308, -1.7976931348623157e308, math.nan, math.inf, -math.inf)
FUZZ_SETTINGS = {'deadline': None, 'derandomize': True, 'database': None,
                 'phases': (Phase.explicit, Phase.generate), 'print_blob': False,
                 'suppress_health_check': list(HealthCheck)}
# The configuration of each node process (config/*.yaml and the slider table above).
SETUPS = {
    'rotation_converter': Setup(),
    'ur5e': Setup(UR5E, core.chain_from_preset('ur5e'), 'base'),
    'slider': Setup(SLIDER, core.chain_from_parameters(SLIDER_TABLE), 'base_link'),
    'camera': Setup(camera=core.camera_from_intrinsics(525.0, 525.0, 319.5, 239.5, 640, 480),
                    camera_pose=pose_from_values([2.0, 0.0, 0.5, -0.5, -0.5, 0.5, 0.5])),
}


def slider_yaml():
    lines = ['/**:', '  ros__parameters:', "    robot_model: ''"]
    for key, value in SLIDER_TABLE.items():
        lines.append(f'    {key}: {value!r}'.replace("'", '"') if isinstance(value, list)
                     else f'    {key}: {value}')
    return '\n'.join(lines) + '\n'


SERVICES = {
    'convert_rotation': ('rotation_converter', ConvertRotation),
    'compose_transforms': ('rotation_converter', ComposeTransforms),
    'compute_fk': ('ur5e', ComputeForwardKinematics),
    'compute_ik': ('ur5e', ComputeInverseKinematics),
    'project_points': ('camera', ProjectPoints),
    'backproject_pixels': ('camera', BackprojectPixels),
    'get_camera_model': ('camera', GetCameraModel),
    'calibrate_hand_eye': ('camera', CalibrateHandEye),
}


@pytest.fixture(scope='module')
def ros(domain_id, tmp_path_factory):
    params = tmp_path_factory.mktemp('fuzz') / 'slider.yaml'
    params.write_text(slider_yaml())
    nodes = {
        'rotation_converter': NodeProcess('rotation_converter', domain_id),
        'ur5e': NodeProcess('dh_pose_publisher', domain_id, ros_args=params_file('ur5e.yaml')),
        'slider': NodeProcess('dh_pose_publisher', domain_id, ros_args=[
            '--params-file', str(params)]),
        'camera': NodeProcess('camera_projector', domain_id,
                              ros_args=params_file('camera.yaml')),
    }
    services = [(srv_type, nodes[key].name(service))
                for service, (key, srv_type) in SERVICES.items()]
    services.append((ComputeForwardKinematics, nodes['slider'].name('compute_fk')))
    services.append((ComputeInverseKinematics, nodes['slider'].name('compute_ik')))
    with running(domain_id, nodes, services, 'reliability_fuzz_client') as ros:
        yield ros


class Fuzz:
    """Send requests to one service of one node; count answers and check node health."""

    def __init__(self, ros, service, key=None, srv_type=None):
        default_key, default_type = SERVICES.get(service, (None, None))
        self.key = key or default_key
        self.srv_type = srv_type or default_type
        self.node = ros.nodes[self.key]
        self.client = ros.client
        self.service = service
        self.requests = 0
        self.rejected = 0
        self.failures = 0
        self.reasons = collections.Counter()

    def alive(self):
        self.node.assert_alive(f' ({self.key}) during {self.service} fuzzing')

    def call(self, request, timeout=CALL_TIMEOUT):
        """Return the answer to request; fail on a dead node, a hang or an empty rejection."""
        self.alive()
        try:
            response = self.client.call(self.srv_type, self.node.name(self.service), request,
                                        timeout=timeout)
        except TimeoutError:
            self.alive()
            raise AssertionError(f'{self.service} hung: no answer within {timeout} s') from None
        self.requests += 1
        if hasattr(response, 'success') and not response.success:
            self.rejected += 1
            check_rejection(request, response.message)
            self.reasons[re.sub(r'[-+\d.e]+|\(.*', '#', response.message)[:60]] += 1
        return response

    def healthy(self):
        """Fail if the node died or logged a Traceback."""
        self.alive()
        self.node.assert_clean_log()

    def check(self, request, response):
        """Check an answer by the shared properties (test/strategies/properties.py)."""
        check_answer(self.srv_type, SETUPS[self.key], request, response)

    def valid(self, request):
        """Send a valid request: it must succeed and pass the properties; return the answer."""
        response = self.call(request)
        assert response.success, response.message
        self.check(request, response)
        return response

    def report(self, capsys, what=None):
        lines = [f'fuzzed {self.requests} {what or "requests"} to {self.service} ({self.key}), '
                 f'{self.rejected} answered success=false, {self.failures} failures']
        if os.environ.get('RELIABILITY_DEBUG'):
            lines += [f'    {count:5d}  {reason}'
                      for reason, count in self.reasons.most_common(12)]
        report(capsys, '\n'.join(lines))


def run(fuzz, capsys, test, valid, what=None):
    """Run the hypothesis test, then check health and a valid request; always report."""
    try:
        try:
            test()
        except BaseException:
            fuzz.failures += 1
            raise
        fuzz.healthy()
        valid()
        fuzz.healthy()
    finally:
        fuzz.report(capsys, what)


def fuzz_service(fuzz, capsys, requests, valid, max_examples, examples=()):
    """Send the examples and max_examples generated requests; check every answer."""
    def one(req):
        fuzz.check(req, fuzz.call(req))

    test = given(requests)(one)
    for request in reversed(examples):  # the first example runs first
        test = example(request)(test)
    run(fuzz, capsys, settings(max_examples=max_examples, **FUZZ_SETTINGS)(test),
        lambda: valid(fuzz))


def reachable(key, q):
    """Return the Pose of the configuration q of a node's chain."""
    return msgs.pose_msg(core.forward_kinematics(SETUPS[key].chain, q))


# -- rotation_converter --------------------------------------------------------------------------

def valid_conversion(fuzz):
    fuzz.valid(ConvertRotation.Request(input_type='euler', euler_angles=[0.3, -0.2, 0.1],
                                       euler_sequence='ZYX'))


def test_fuzz_convert_rotation(ros, capsys):
    fuzz = Fuzz(ros, 'convert_rotation')
    examples = [
        ConvertRotation.Request(input_type='matrix', matrices=[0.0] * 9, orthonormalize=True),
        ConvertRotation.Request(input_type='matrix', matrices=[1e300] * 9, orthonormalize=True),
        ConvertRotation.Request(input_type='euler', euler_angles=[1e308, -1e308, 5e-324],
                                degrees=True),
        ConvertRotation.Request(input_type='axis_angle', axes=[Vector3(x=1e-300)],
                                angles=[1.0]),
        ConvertRotation.Request(input_type='quaternion', quaternions=[
            Quaternion(x=1e300, y=1e300, z=1e300, w=1e300)]),
    ]
    fuzz_service(fuzz, capsys, msgs.rotation_requests(), valid_conversion, 500, examples)


def valid_composition(fuzz):
    a = Transform(translation=Vector3(x=1.0), rotation=Quaternion(z=1.0, w=1.0))
    res = fuzz.call(ComposeTransforms.Request(transforms=[a, a], invert=[False, True]))
    assert res.success, res.message
    np.testing.assert_allclose(np.reshape(res.matrix, (4, 4)), np.eye(4), atol=tol.EXACT)


def test_fuzz_compose_transforms(ros, capsys):
    fuzz = Fuzz(ros, 'compose_transforms')
    examples = [
        ComposeTransforms.Request(transforms=[
            Transform(translation=Vector3(x=1.7976931348623157e308),
                      rotation=Quaternion(w=1.0))] * 2),
        ComposeTransforms.Request(transforms=[
            Transform(translation=Vector3(x=1e300),
                      rotation=Quaternion(z=1.0, w=1e-300))] * 3),
    ]
    fuzz_service(fuzz, capsys, msgs.compose_requests(), valid_composition, 300, examples)


# -- dh_pose_publisher ---------------------------------------------------------------------------

def valid_fk(fuzz, key):
    setup = SETUPS[key]
    q = np.linspace(-0.4, 0.3, len(setup.joints))
    fuzz.valid(ComputeForwardKinematics.Request(joint_state=JointState(name=setup.joints,
                                                                       position=q.tolist())))


@pytest.mark.parametrize('key, examples', [('ur5e', 300), ('slider', 200)])
def test_fuzz_compute_fk(ros, capsys, key, examples):
    fuzz = Fuzz(ros, 'compute_fk', key=key, srv_type=ComputeForwardKinematics)
    joints = SETUPS[key].joints
    overflow = ComputeForwardKinematics.Request(joint_state=JointState(
        name=joints, position=[1.7976931348623157e308] * len(joints)), include_jacobian=True)
    fuzz_service(fuzz, capsys, msgs.fk_requests(joints), lambda fuzz: valid_fk(fuzz, key),
                 examples, [overflow])


def valid_ik(fuzz, key):
    q = np.linspace(-0.4, 0.3, len(SETUPS[key].joints))
    req = ComputeInverseKinematics.Request(timeout=5.0)
    req.target.pose = reachable(key, q)
    req.seed = JointState(position=(q + 0.05).tolist())
    fuzz.valid(req)


@pytest.mark.parametrize('key, examples', [('ur5e', 200), ('slider', 120)])
def test_fuzz_compute_ik(ros, capsys, key, examples):
    fuzz = Fuzz(ros, 'compute_ik', key=key, srv_type=ComputeInverseKinematics)
    setup = SETUPS[key]
    overflow = ComputeInverseKinematics.Request(seed=JointState(
        name=setup.joints, position=[1.7976931348623157e308] * len(setup.joints)),
        timeout=0.05)
    far = ComputeInverseKinematics.Request(timeout=math.inf, max_restarts=2)
    far.target.pose.position.x = 1e4
    fuzz_service(fuzz, capsys, msgs.ik_requests(setup.joints, setup.chain, setup.base_frame),
                 lambda fuzz: valid_ik(fuzz, key), examples, [overflow, far])


# -- camera_projector ----------------------------------------------------------------------------

def valid_projection(fuzz):
    res = fuzz.call(ProjectPoints.Request(points=[Point(x=1.0, y=0.0, z=0.5)]))
    assert res.success, res.message
    np.testing.assert_allclose([res.u[0], res.v[0], res.depth[0]], [319.5, 239.5, 1.0],
                               atol=tol.EXACT)


def test_fuzz_project_points(ros, capsys):
    fuzz = Fuzz(ros, 'project_points')
    examples = [
        ProjectPoints.Request(points=[Point(x=1e300, y=-1e300, z=1e-300)],
                              points_frame='camera'),
        ProjectPoints.Request(points=[Point(x=1.7976931348623157e308, z=1.0)],
                              use_camera_pose=True, camera_pose=Pose(
                                  position=Point(x=-1.7976931348623157e308),
                                  orientation=Quaternion(w=1.0))),
    ]
    fuzz_service(fuzz, capsys, msgs.project_requests(), valid_projection, 400, examples)


def valid_backprojection(fuzz):
    res = fuzz.call(BackprojectPixels.Request(u=[319.5], v=[239.5], depth=[2.0]))
    assert res.success, res.message
    p = res.points[0]
    np.testing.assert_allclose([p.x, p.y, p.z], [0.0, 0.0, 2.0], atol=tol.EXACT)


def test_fuzz_backproject_pixels(ros, capsys):
    fuzz = Fuzz(ros, 'backproject_pixels')
    examples = [
        BackprojectPixels.Request(u=[1e300], v=[-1e300], depth=[1e300], depth_type='range',
                                  output_frame='world'),
        BackprojectPixels.Request(u=[5e-324], v=[0.0], depth=[5e-324]),
    ]
    fuzz_service(fuzz, capsys, msgs.backproject_requests(), valid_backprojection, 400,
                 examples)


def valid_camera_model(fuzz):
    res = fuzz.valid(GetCameraModel.Request())
    assert (res.width, res.height) == (640, 480)


def test_fuzz_get_camera_model(ros, capsys):
    fuzz = Fuzz(ros, 'get_camera_model')
    examples = [
        GetCameraModel.Request(use_camera_info=True, camera_info=CameraInfo(
            k=[1e300, 0.0, 0.0, 0.0, 5e-324, 0.0, 0.0, 0.0, 1.0], width=2 ** 32 - 1,
            height=1)),
        GetCameraModel.Request(pixel_pitch_x=1e300, pixel_pitch_y=5e-324),
    ]
    fuzz_service(fuzz, capsys, msgs.camera_model_requests(), valid_camera_model, 300, examples)


def valid_hand_eye(fuzz):
    grippers, targets = msgs.hand_eye_samples(1, 8, 1e-3)
    fuzz.valid(CalibrateHandEye.Request(setup='eye_in_hand', gripper_poses=grippers,
                                        target_poses=targets))


def test_fuzz_calibrate_hand_eye(ros, capsys):
    fuzz = Fuzz(ros, 'calibrate_hand_eye')
    grippers, targets = msgs.hand_eye_samples(2, 5, 0.0)
    flat = [Pose(position=g.position, orientation=Quaternion(z=math.sin(0.1 * k),
                                                             w=math.cos(0.1 * k)))
            for k, g in enumerate(grippers)]
    examples = [
        CalibrateHandEye.Request(setup='eye_in_hand', gripper_poses=grippers[:2],
                                 target_poses=targets[:2]),
        CalibrateHandEye.Request(setup='eye_in_hand', gripper_poses=flat, target_poses=targets),
        CalibrateHandEye.Request(setup='eye_to_hand', method='daniilidis',
                                 gripper_poses=[Pose()] * 4, target_poses=[Pose()] * 4),
    ]
    fuzz_service(fuzz, capsys, msgs.hand_eye_requests(), valid_hand_eye, 150, examples)


# -- 10^5-element requests -----------------------------------------------------------------------

def huge_cases():
    """Yield (service, node key, request, expect success) with 10^5-element arrays."""
    rng = np.random.default_rng(2026)
    quats = rng.normal(size=(ROTATION_HUGE, 4))
    zero_last = quats.copy()
    zero_last[-1] = 0.0
    rotation = 'convert_rotation', 'rotation_converter'
    yield rotation + (ConvertRotation.Request(
        input_type='quaternion', quaternions=msgs.quaternion_msgs(quats)), True)
    yield rotation + (ConvertRotation.Request(
        input_type='quaternion', quaternions=msgs.quaternion_msgs(zero_last)), False)
    yield rotation + (ConvertRotation.Request(
        input_type='euler', euler_angles=rng.uniform(-4, 4, 3 * ROTATION_HUGE).tolist()), True)
    yield rotation + (ConvertRotation.Request(
        input_type='matrix', matrices=[0.0] * (9 * ROTATION_HUGE + 1)), False)
    yield rotation + (ConvertRotation.Request(
        input_type='axis_angle', axes=msgs.vector_msgs(rng.normal(size=(ROTATION_HUGE, 3))),
        angles=[1.0] * (ROTATION_HUGE - 1)), False)
    transforms = [Transform(translation=Vector3(x=t[0], y=t[1], z=t[2]),
                            rotation=Quaternion(x=r[0], y=r[1], z=r[2], w=r[3]))
                  for t, r in zip(rng.normal(0, 1e-3, (ROTATION_HUGE, 3)).tolist(),
                                  rng.normal(size=(ROTATION_HUGE, 4)).tolist())]
    compose = 'compose_transforms', 'rotation_converter'
    yield compose + (ComposeTransforms.Request(transforms=transforms), True)
    yield compose + (ComposeTransforms.Request(transforms=transforms,
                                               invert=[True] * (ROTATION_HUGE - 1)), False)
    names = UR5E + [f'unknown_{i}' for i in range(HUGE - len(UR5E))]   # max_items names
    yield ('compute_fk', 'ur5e', ComputeForwardKinematics.Request(joint_state=JointState(
        name=names, position=rng.uniform(-3, 3, len(names)).tolist()), include_jacobian=True),
        True)
    yield ('compute_fk', 'ur5e', ComputeForwardKinematics.Request(joint_state=JointState(
        position=[0.1] * HUGE)), False)
    yield ('compute_ik', 'ur5e', ComputeInverseKinematics.Request(seed=JointState(
        name=names, position=[0.1] * len(names))), False)   # unknown names refused
    points = msgs.vector_msgs(rng.uniform(-1, 1, (HUGE, 3)) + [0.0, 0.0, 1.0], Point)
    yield ('project_points', 'camera',
           ProjectPoints.Request(points=points, points_frame='camera'), True)
    info = CameraInfo(k=[500.0, 0.0, 320.0, 0.0, 500.0, 240.0, 0.0, 0.0, 1.0], width=640,
                      height=480, distortion_model='plumb_bob', d=[-0.2, 0.05, 0.001, 0.0, 0.0])
    yield ('project_points', 'camera',
           ProjectPoints.Request(points=points, use_camera_info=True, camera_info=info), True)
    u, v = rng.uniform(0, 640, HUGE).tolist(), rng.uniform(0, 480, HUGE).tolist()
    yield ('backproject_pixels', 'camera',
           BackprojectPixels.Request(u=u, v=v, depth=[1.5] * HUGE, use_camera_info=True,
                                     camera_info=info), True)
    yield ('backproject_pixels', 'camera', BackprojectPixels.Request(u=u, v=v[:-1]), False)
    yield ('get_camera_model', 'camera', GetCameraModel.Request(
        use_camera_info=True, camera_info=CameraInfo(k=info.k, width=640, height=480,
                                                     distortion_model='plumb_bob',
                                                     d=[0.0] * HUGE)), False)


def test_huge_requests(ros, capsys):
    counts = collections.Counter()
    failures = 0
    try:
        for service, key, req, succeed in huge_cases():
            fuzz = Fuzz(ros, service, key=key, srv_type=SERVICES[service][1])
            try:
                res = fuzz.call(req, timeout=120.0)
                assert res.success == succeed, (service, res.message[:500])
                fuzz.check(req, res)
            except BaseException:
                failures += 1
                raise
            counts[service] += 1
            fuzz.healthy()
        valid_conversion(Fuzz(ros, 'convert_rotation'))
        valid_fk(Fuzz(ros, 'compute_fk'), 'ur5e')
        valid_ik(Fuzz(ros, 'compute_ik'), 'ur5e')
        valid_projection(Fuzz(ros, 'project_points'))
    finally:
        report(capsys, f'sent {sum(counts.values())} requests with {HUGE} elements '
                       f'({", ".join(f"{n} to {s}" for s, n in counts.items())}), '
                       f'{failures} failures')


# -- the joint_states topic ----------------------------------------------------------------------

def test_fuzz_joint_states_topic(ros, capsys):
    node = ros.nodes['slider']
    client = ros.client
    fuzz = Fuzz(ros, 'joint_states', key='slider', srv_type=ComputeForwardKinematics)
    poses_seen = Subscription(client, PoseStamped, node.name('end_effector_pose'))
    publisher = client.node.create_publisher(JointState, node.name('joint_states'), 100)
    assert client.spin_until(lambda: publisher.get_subscription_count() > 0, 20.0)
    biggest = 1.7976931348623157e308

    @settings(max_examples=400, **FUZZ_SETTINGS)
    @given(msgs.joint_states(SLIDER))
    @example(JointState(name=SLIDER, position=[biggest, 0.0, biggest]))
    @example(JointState(name=SLIDER, position=[-biggest, 1e300, -biggest]))
    def one(msg):
        fuzz.alive()
        publisher.publish(msg)
        fuzz.requests += 1
        client.executor.spin_once(timeout_sec=0.0)

    def valid():
        q = [0.25, -0.7, 0.125]
        final = JointState(name=SLIDER, position=q)
        final.header.stamp = Time(sec=4242, nanosec=1)

        def arrived():
            return any(m.header.stamp.sec == 4242 for m in poses_seen.messages)

        publisher.publish(final)
        assert client.spin_until(arrived, 20.0), (
            'no pose for the final joint state; node alive: '
            f'{node.process.poll() is None}\n{node.log()[-3000:]}')
        last = [m for m in poses_seen.messages if m.header.stamp.sec == 4242][-1]
        np.testing.assert_allclose(pose_matrix(last.pose), core.forward_kinematics(
            SETUPS['slider'].chain, q), atol=tol.EXACT)
        valid_fk(fuzz_fk, 'slider')

    fuzz_fk = Fuzz(ros, 'compute_fk', key='slider', srv_type=ComputeForwardKinematics)
    try:
        run(fuzz, capsys, one, valid, what='joint_states messages')
    finally:
        client.node.destroy_publisher(publisher)


# -- run-time parameter updates ------------------------------------------------------------------

PARAMETER_NODES = {
    'rotation_converter': ('rotation_converter', ['default_euler_sequence']),
    'slider': ('dh_pose_publisher', ['robot_model', 'dh_convention', 'joint_names',
                                     'joint_types', 'a', 'alpha', 'd', 'theta',
                                     'base_transform', 'tool_transform', 'lower_limits',
                                     'upper_limits', 'base_frame', 'end_effector_frame',
                                     'link_frame_prefix', 'publish_link_poses',
                                     'publish_markers', 'publish_tf', 'markers_max_rate',
                                     'stale_timeout', 'ik_timeout', 'ik_max_timeout',
                                     'ik_max_restarts', 'ik_tolerance']),
    'camera': ('camera_projector', ['fx', 'fy', 'cx', 'cy', 'skew', 'width', 'height',
                                    'distortion_model', 'distortion_coefficients',
                                    'camera_pose', 'camera_frame', 'world_frame', 'publish_tf']),
}


def parameter_state(client, node, executable, names):
    res = client.call(GetParameters, node.name(f'{executable}/get_parameters'),
                      GetParameters.Request(names=names))
    return dict(zip(names, res.values))


def parameter_table(state, names):
    """Return {name: value} of GetParameters values (lists for arrays)."""
    table = {name: getattr(state[name], msgs.VALUE_FIELDS[state[name].type]) for name in names}
    return {k: (v if isinstance(v, (str, bool, int, float)) else list(v))
            for k, v in table.items()}


def valid_parameters(ros, key, state, names):
    """Check that the node answers by the parameters it accepted."""
    if key == 'rotation_converter':
        valid_conversion(Fuzz(ros, 'convert_rotation'))
        return
    value = parameter_table(state, names)
    if key == 'camera':
        info = CameraInfo(k=[500.0, 0.0, 320.0, 0.0, 500.0, 240.0, 0.0, 0.0, 1.0],
                          width=640, height=480)
        res = Fuzz(ros, 'project_points').call(ProjectPoints.Request(
            points=[Point(x=0.0, y=0.0, z=2.0)], points_frame='camera',
            use_camera_info=True, camera_info=info))
        assert res.success, res.message
        np.testing.assert_allclose([res.u[0], res.v[0]], [320.0, 240.0], atol=tol.EXACT)
        # The accepted parameters are the ones in use.
        model = Fuzz(ros, 'get_camera_model').call(GetCameraModel.Request())
        assert model.success, model.message
        np.testing.assert_allclose(model.k, [value['fx'], value['skew'], value['cx'], 0.0,
                                             value['fy'], value['cy'], 0.0, 0.0, 1.0])
        assert (model.width, model.height) == (value['width'], value['height'])
        np.testing.assert_allclose(np.reshape(model.world_to_camera, (4, 4)), np.linalg.inv(
            pose_from_values(value['camera_pose'])), rtol=tol.RTOL, atol=tol.CHAINED)
        return
    chain = core.chain_from_parameters({name: value[name] for name in SLIDER_TABLE})
    q = np.full(chain.n_joints, 0.1)
    res = Fuzz(ros, 'compute_fk', key='slider', srv_type=ComputeForwardKinematics).call(
        ComputeForwardKinematics.Request(joint_state=JointState(position=q.tolist())))
    assert res.success, res.message
    np.testing.assert_allclose(np.reshape(res.matrix, (4, 4)), core.forward_kinematics(chain, q),
                               atol=tol.EXACT)
    # compute_ik with the fuzzed table and compute_ik parameters: the pose of q, from q, within
    # an explicit tolerance, is met at once (inside the limits) without a restart.
    request = ComputeInverseKinematics.Request(seed=JointState(position=q.tolist()),
                                               tolerance=1e-9, timeout=2.0, max_restarts=1)
    request.target.pose = res.end_effector_pose.pose
    ik = Fuzz(ros, 'compute_ik', key='slider', srv_type=ComputeInverseKinematics).call(request)
    if not chain.out_of_limits(q).any():
        assert ik.success and ik.position_error <= 1e-9, ik.message


@pytest.mark.parametrize('key', list(PARAMETER_NODES))
def test_fuzz_parameter_updates(ros, capsys, key):
    """Run last: accepted updates change the node, the check below accounts for that."""
    executable, names = PARAMETER_NODES[key]
    node, client = ros.nodes[key], ros.client
    fuzz = Fuzz(ros, f'{executable}/set_parameters', key=key, srv_type=SetParameters)
    changed = []

    @settings(max_examples=120, **FUZZ_SETTINGS)
    @given(st.data())
    def one(data):
        name = data.draw(st.sampled_from(names + ['not_declared', 'use_sim_time']))
        before = parameter_state(client, node, executable, names)
        value = data.draw(msgs.parameter_values(before.get(name)))
        res = fuzz.call(SetParameters.Request(parameters=[Parameter(name=name, value=value)]))
        assert len(res.results) == 1
        after = parameter_state(client, node, executable, names)
        if res.results[0].successful:
            changed.append(name)
            if name in after and value.type != ParameterType.PARAMETER_NOT_SET:
                assert msgs.same_value(after[name], msgs.as_sent(value)), \
                    (name, value, after[name])
        else:
            fuzz.rejected += 1
            check_reason(name, res.results[0].reason)
            for other in names:
                assert msgs.same_value(before[other], after[other]), (other, 'changed on reject')

    def valid():
        valid_parameters(ros, key, parameter_state(client, node, executable, names), names)

    try:
        run(fuzz, capsys, one, valid, what='parameter updates')
    finally:
        report(capsys, f'{len(changed)} updates to {key} accepted '
                       f'({", ".join(sorted(set(changed))) or "none"})')
