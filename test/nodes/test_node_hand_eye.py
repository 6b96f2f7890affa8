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
camera_projector's calibrate_hand_eye end to end: a real node process, a real rclpy client.

Synthetic samples of a known camera pose: the answer, each refusal (the node serving on),
the result adopted as the node's camera pose (its /tf_static transform and its projections)
and written as a parameter file that a new node loads at start-up.
"""

import math

from camera_node import call, camera_projector, CAMERA_YAML
from geometry_msgs.msg import Point, Pose, Quaternion
import numpy as np
from pose_tools_interfaces.srv import CalibrateHandEye, GetCameraModel
import pytest
from rclpy.qos import DurabilityPolicy, QoSProfile
from ros_harness import Subscription
from scipy.spatial.transform import Rotation
from tf2_msgs.msg import TFMessage
import yaml

METHODS = ('tsai', 'park', 'horaud', 'andreff', 'daniilidis', 'shah', 'li', 'refined')
# The truth of the samples: the camera on the gripper, the target in the base frame.
T_GRIPPER_CAMERA = np.eye(4)
T_GRIPPER_CAMERA[:3, :3] = Rotation.from_rotvec([0.3, -0.2, 1.1]).as_matrix()
T_GRIPPER_CAMERA[:3, 3] = [0.05, -0.03, 0.12]
T_BASE_TARGET = np.eye(4)
T_BASE_TARGET[:3, :3] = Rotation.from_rotvec([2.8, 0.4, -0.3]).as_matrix()
T_BASE_TARGET[:3, 3] = [0.6, 0.1, 0.02]


@pytest.fixture(scope='module')
def ros(domain_id):
    with camera_projector(domain_id) as node_and_client:
        yield node_and_client


def matrix(pose):
    """Return the 4x4 transform of a geometry_msgs/Pose."""
    T = np.eye(4)
    o, p = pose.orientation, pose.position
    T[:3, :3] = Rotation.from_quat([o.x, o.y, o.z, o.w]).as_matrix()
    T[:3, 3] = [p.x, p.y, p.z]
    return T


def pose(T):
    """Return the geometry_msgs/Pose of a 4x4 transform."""
    x, y, z, w = Rotation.from_matrix(T[:3, :3]).as_quat()
    return Pose(position=Point(x=T[0, 3], y=T[1, 3], z=T[2, 3]),
                orientation=Quaternion(x=x, y=y, z=z, w=w))


def gripper_poses(count, seed=3, spread=0.6):
    """Return count T_base_gripper with rotations spread about every axis (noise free)."""
    rng = np.random.default_rng(seed)
    poses = []
    for _ in range(count):
        T = np.eye(4)
        T[:3, :3] = Rotation.from_rotvec(rng.normal(0.0, spread, 3)).as_matrix() @ \
            Rotation.from_rotvec([math.pi, 0.0, 0.0]).as_matrix()
        T[:3, 3] = [0.5, 0.0, 0.5] + rng.uniform(-0.15, 0.15, 3)
        poses.append(T)
    return poses


def eye_in_hand_request(count=10, spread=0.6, **fields):
    """Return a request of noise-free eye_in_hand samples of the truth above."""
    grippers = gripper_poses(count, spread=spread)
    # T_base_gripper T_gripper_camera T_camera_target = T_base_target
    targets = [np.linalg.inv(G @ T_GRIPPER_CAMERA) @ T_BASE_TARGET for G in grippers]
    return CalibrateHandEye.Request(setup='eye_in_hand', gripper_poses=[pose(G) for G in grippers],
                                    target_poses=[pose(T) for T in targets], **fields)


def assert_transform(msg, expected, atol):
    T = matrix(msg)
    np.testing.assert_allclose(T, expected, rtol=0, atol=atol)


@pytest.mark.parametrize('method', METHODS + ('',))
def test_eye_in_hand_samples_give_the_truth(ros, method):
    answer = call(ros, CalibrateHandEye, 'calibrate_hand_eye',
                  **_fields(eye_in_hand_request(method=method)))
    assert answer.success, answer.message
    assert answer.method == (method or 'refined')
    assert_transform(answer.camera_pose, T_GRIPPER_CAMERA, 1e-9)
    assert_transform(answer.target_pose, T_BASE_TARGET, 1e-9)
    assert len(answer.rotation_residuals) == len(answer.translation_residuals) == 10
    assert max(answer.rotation_residuals) < 1e-12
    assert max(answer.translation_residuals) < 1e-12
    assert 0.0 <= answer.spread_rotation < 1e-9 and 0.0 <= answer.spread_translation < 1e-9
    assert answer.verdict and answer.verdict in answer.message


def test_eye_to_hand_samples_give_the_truth(ros):
    # The camera fixed in the base frame, the target on the gripper.
    T_base_camera, T_gripper_target = T_BASE_TARGET, T_GRIPPER_CAMERA
    grippers = gripper_poses(12, seed=5)
    targets = [np.linalg.inv(T_base_camera) @ G @ T_gripper_target for G in grippers]
    answer = call(ros, CalibrateHandEye, 'calibrate_hand_eye', setup='eye_to_hand',
                  gripper_poses=[pose(G) for G in grippers],
                  target_poses=[pose(T) for T in targets])
    assert answer.success, answer.message
    assert_transform(answer.camera_pose, T_base_camera, 1e-9)
    assert_transform(answer.target_pose, T_gripper_target, 1e-9)
    assert max(answer.translation_residuals) < 1e-12


def _fields(request):
    return {name: getattr(request, name) for name in request.get_fields_and_field_types()}


def _bad_requests():
    good = eye_in_hand_request()
    zero = eye_in_hand_request()
    zero.gripper_poses[2].orientation = Quaternion(x=0.0, y=0.0, z=0.0, w=0.0)
    far = eye_in_hand_request()
    far.target_poses[1].position.x = math.inf
    nan = eye_in_hand_request()
    nan.target_poses[4].orientation.y = math.nan
    inverted = eye_in_hand_request()
    inverted.target_poses = [pose(np.linalg.inv(matrix(p))) for p in inverted.target_poses]
    inverted_gripper = eye_in_hand_request()
    inverted_gripper.gripper_poses = [pose(np.linalg.inv(matrix(p)))
                                      for p in inverted_gripper.gripper_poses]
    about_z = eye_in_hand_request()
    for p in about_z.gripper_poses:   # every gripper rotation about the base's z only
        p.orientation = Quaternion(x=0.0, y=0.0, z=math.sin(p.position.x), w=math.cos(
            p.position.x))
    yield 'setup', dict(_fields(good), setup='camera_on_arm'), (
        'setup', 'camera_on_arm', 'eye_in_hand', 'eye_to_hand')
    yield 'method', dict(_fields(good), method='svd'), ('method', 'svd', 'tsai', 'refined')
    yield 'two', dict(_fields(good), gripper_poses=good.gripper_poses[:2],
                      target_poses=good.target_poses[:2]), ('at least 3', '2')
    yield 'too many', _fields(eye_in_hand_request(count=101)), (
        'gripper_poses: 101 samples; at most 100',)
    yield 'lengths', dict(_fields(good), target_poses=good.target_poses[:-1]), (
        'gripper_poses', 'target_poses', '10', '9')
    yield 'zero quaternion', _fields(zero), ('gripper_poses[2].orientation', 'zero')
    yield 'infinite position', _fields(far), ('target_poses[1].position',)
    yield 'NaN quaternion', _fields(nan), ('target_poses[4].orientation', 'finite')
    yield 'inverted targets', _fields(inverted), (
        'target_poses: looks inverted', 'T_target_camera given instead of T_camera_target',
        'inverting target_poses fits')
    yield 'inverted grippers', _fields(inverted_gripper), (
        'gripper_poses: looks inverted', 'T_gripper_base given instead of T_base_gripper',
        'inverting gripper_poses fits')
    yield 'small rotations', _fields(eye_in_hand_request(spread=0.004)), (
        'gripper_poses', 'too small', 'add samples rotated by at least 5 deg')
    yield 'parallel axes', _fields(about_z), ('gripper_poses', 'nearly one axis',
                                              'rotate the gripper about an axis')
    yield 'eye_in_hand apply without parent', dict(_fields(good), apply=True), (
        'parent_frame', 'gripper')
    yield 'unwritable', dict(_fields(good), parent_frame='tool0',
                             output_file='/nonexistent/dir/calibration.yaml'), (
        'output_file', 'cannot write', '/nonexistent/dir/calibration.yaml')


@pytest.mark.parametrize('case', [case for case, _, _ in _bad_requests()])
def test_bad_requests_are_refused_with_the_reason_and_the_node_serves_on(ros, case):
    fields, needles = next((f, n) for c, f, n in _bad_requests() if c == case)
    answer = call(ros, CalibrateHandEye, 'calibrate_hand_eye', **fields)
    assert not answer.success
    for needle in needles:
        assert needle in answer.message, (needle, answer.message)
    assert list(answer.rotation_residuals) == []
    good = call(ros, CalibrateHandEye, 'calibrate_hand_eye', **_fields(eye_in_hand_request()))
    assert good.success, good.message


def test_apply_makes_it_the_camera_pose_on_tf_static_and_in_projections(domain_id):
    with camera_projector(domain_id) as (node, client):
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        static = Subscription(client, TFMessage, '/tf_static', latched)
        request = eye_in_hand_request(parent_frame='tool0', camera_frame='hand_camera',
                                      apply=True)
        answer = client.call(CalibrateHandEye, node.name('calibrate_hand_eye'), request)
        assert answer.success, answer.message
        assert 'applied' in answer.message and 'tool0 -> hand_camera' in answer.message

        def latest_is_ours():
            last = static.messages[-1].transforms[0] if static.messages else None
            return last is not None and (last.header.frame_id, last.child_frame_id) == (
                'tool0', 'hand_camera')
        assert client.spin_until(latest_is_ours, 10.0)
        t = static.messages[-1].transforms[0].transform
        T = matrix(Pose(position=Point(x=t.translation.x, y=t.translation.y,
                                       z=t.translation.z), orientation=t.rotation))
        np.testing.assert_allclose(T, T_GRIPPER_CAMERA, rtol=0, atol=1e-9)
        model = client.call(GetCameraModel, node.name('get_camera_model'),
                            GetCameraModel.Request())
        np.testing.assert_allclose(np.reshape(model.world_to_camera, (4, 4)),
                                   np.linalg.inv(T_GRIPPER_CAMERA), rtol=0, atol=1e-9)


def test_output_file_is_a_parameter_file_a_new_node_starts_with(domain_id, tmp_path):
    path = tmp_path / 'hand_eye.yaml'
    with camera_projector(domain_id) as ros:
        answer = call(ros, CalibrateHandEye, 'calibrate_hand_eye', **_fields(
            eye_in_hand_request(parent_frame='tool0', output_file=str(path))))
        assert answer.success, answer.message
        assert f'written to {path}' in answer.message
        # Without apply the node's own camera pose stays the bundled one.
        model = call(ros, GetCameraModel, 'get_camera_model')
        assert np.abs(np.reshape(model.world_to_camera, (4, 4)) -
                      np.linalg.inv(T_GRIPPER_CAMERA)).max() > 0.1
    text = path.read_text()
    assert text.startswith('# pose_tools hand-eye calibration (eye_in_hand, method refined, '
                           '10 samples)')
    values = yaml.safe_load(text)['/**']['ros__parameters']
    assert values['world_frame'] == 'tool0' and values['camera_frame'] == \
        yaml.safe_load(CAMERA_YAML.read_text())['/**']['ros__parameters']['camera_frame']
    written = np.eye(4)
    written[:3, :3] = Rotation.from_quat(values['camera_pose'][3:]).as_matrix()
    written[:3, 3] = values['camera_pose'][:3]
    np.testing.assert_allclose(written, T_GRIPPER_CAMERA, rtol=0, atol=1e-9)
    # The bundled camera file, then the calibration (the launch files' order).
    with camera_projector(domain_id, params_file=CAMERA_YAML,
                          extra_params_files=[path]) as ros:
        model = call(ros, GetCameraModel, 'get_camera_model')
        np.testing.assert_allclose(np.reshape(model.world_to_camera, (4, 4)),
                                   np.linalg.inv(T_GRIPPER_CAMERA), rtol=0, atol=1e-9)
