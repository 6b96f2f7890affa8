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

"""Tests of pose_tools.core.camera.pose: extrinsics, camera poses, quaternions of any scale."""

from camera_samples import HEIGHT, random_camera, random_camera_points, random_pose, WIDTH
import numpy as np
from pose_tools import core
from pose_tools.core import camera as cam
from pose_tools.core import InputError
import pytest


def test_extrinsics_helpers():
    rng = np.random.default_rng(61)
    T_world_camera = random_pose(rng)
    T_camera_world = cam.extrinsics_from_camera_pose(T_world_camera)
    np.testing.assert_allclose(T_camera_world @ T_world_camera, np.eye(4), atol=1e-12)
    np.testing.assert_allclose(cam.camera_pose_from_extrinsics(T_camera_world), T_world_camera,
                               atol=1e-12)
    rotation, translation = cam.rotation_translation_from_extrinsics(T_camera_world)
    np.testing.assert_array_equal(cam.extrinsics_from_rotation_translation(rotation,
                                                                           translation),
                                  T_camera_world)
    # The camera centre maps to the camera origin.
    centre = T_world_camera[:3, 3]
    np.testing.assert_allclose(rotation @ centre + translation, 0.0, atol=1e-12)
    # (R, t) pairs and 3 x 4 matrices give the same projection as the 4 x 4 matrix.
    camera = random_camera(rng, 'plumb_bob')
    points = random_camera_points(rng, 20) @ T_world_camera[:3, :3].T + centre
    uv = cam.project_points(camera, points, T_camera_world)[0]
    np.testing.assert_array_equal(cam.project_points(camera, points,
                                                     (rotation, translation))[0], uv)
    np.testing.assert_array_equal(cam.project_points(camera, points,
                                                     T_camera_world[:3])[0], uv)


def test_optical_frame_quaternion_hand_value():
    # The usual camera_link -> camera_optical_frame rotation, rpy (-pi/2, 0, -pi/2):
    # q_xyzw = (-0.5, 0.5, -0.5, 0.5); optical z is body x, optical x is body -y.
    T_body_optical = cam.camera_pose_from_translation_quat([0.1, 0.0, 0.2],
                                                           [-0.5, 0.5, -0.5, 0.5])
    np.testing.assert_allclose(T_body_optical[:3, :3], cam.R_BODY_OPTICAL, atol=1e-15)
    np.testing.assert_array_equal(T_body_optical[:3, 3], [0.1, 0.0, 0.2])
    # Not normalized on input: scaled quaternions give the same rotation.
    scaled = cam.camera_pose_from_translation_quat([0, 0, 0], [-1.0, 1.0, -1.0, 1.0])
    np.testing.assert_allclose(scaled[:3, :3], cam.R_BODY_OPTICAL, atol=1e-15)
    with pytest.raises(ValueError, match='q_xyzw'):
        cam.camera_pose_from_translation_quat([0, 0, 0], [0, 0, 0, 0])
    # A point 2 m ahead of a camera_link at the origin lands on the principal point.
    camera = cam.camera_from_intrinsics(500, 500, 320, 240, WIDTH, HEIGHT)
    uv, depth, _, _ = cam.project_points(camera, [2.1, 0.0, 0.2],
                                         cam.extrinsics_from_camera_pose(T_body_optical))
    np.testing.assert_allclose(uv, [320.0, 240.0], atol=1e-12)
    assert depth == pytest.approx(2.0)


# Quaternions of any scale, through matrix_from_quaternion ---------------------------------


@pytest.mark.parametrize('q_xyzw', [
    [0.0, 0.0, 0.0, 1e-170], [0.0, 0.0, 0.0, 1e200], [0.0, 0.0, 0.0, 5e-324],
    [-1e-170, 1e-170, -1e-170, 1e-170], [-3e200, 3e200, -3e200, 3e200],
    [0.1, -0.2, 0.3, 0.9], [1e308, 1e308, 0.0, 0.0],
])
def test_quaternion_any_scale_matches_matrix_from_quaternion(q_xyzw):
    T_world_camera = cam.camera_pose_from_translation_quat([1.0, 2.0, 3.0], q_xyzw)
    np.testing.assert_array_equal(T_world_camera[:3, :3], core.matrix_from_quaternion(q_xyzw))
    np.testing.assert_array_equal(T_world_camera[:3, 3], [1.0, 2.0, 3.0])
    np.testing.assert_array_equal(T_world_camera[3], [0.0, 0.0, 0.0, 1.0])
    if q_xyzw[:3] == [0.0, 0.0, 0.0]:
        np.testing.assert_array_equal(T_world_camera[:3, :3], np.eye(3))  # exactly
    if q_xyzw[0] == -q_xyzw[1] != 0.0:
        np.testing.assert_allclose(T_world_camera[:3, :3], cam.R_BODY_OPTICAL, atol=1e-15)


@pytest.mark.parametrize('q_xyzw, match', [
    ([0.0, 0.0, 0.0, 0.0], r'^q_xyzw is zero \(\[0, 0, 0, 0\]\)'),
    ([0.0, -0.0, 0.0, -0.0], '^q_xyzw is zero'),
    ([np.nan, 0.0, 0.0, 1.0], r'^q_xyzw is not finite \(\[nan, 0, 0, 1\]\)'),
    ([0.0, 0.0, np.inf, 1.0], '^q_xyzw is not finite'),
    ([0.0, 0.0, 1.0], r'^q_xyzw: expected shape \(4,\)'),
    ([[0.0, 0.0, 0.0, 1.0]] * 2, '^q_xyzw: expected one quaternion, got a batch of 2'),
])
def test_bad_quaternions_name_the_field(q_xyzw, match):
    with pytest.raises(InputError, match=match) as err:
        cam.camera_pose_from_translation_quat([0.0, 0.0, 0.0], q_xyzw)
    assert err.value.field == 'q_xyzw' and err.value.index is None


@pytest.mark.parametrize('translation, match', [
    ([np.nan, 0.0, 0.0], r'^translation is not finite \(\[nan, 0, 0\]\)'),
    ([1.0, 2.0], r'^translation: expected shape \(3,\)'),
    ([[1.0, 2.0, 3.0]] * 2, '^translation: expected one translation'),
])
def test_bad_translations_name_the_field(translation, match):
    with pytest.raises(InputError, match=match) as err:
        cam.camera_pose_from_translation_quat(translation, [0.0, 0.0, 0.0, 1.0])
    assert err.value.field == 'translation'


# Accepted transforms and the tolerance of transforms.check_transform -----------------------


def test_transform_forms_agree_with_transforms_module():
    T_world_camera = random_pose(np.random.default_rng(62))
    expected = core.invert_transform(T_world_camera)
    rotation, translation = T_world_camera[:3, :3], T_world_camera[:3, 3]
    for form in (T_world_camera, T_world_camera[:3], T_world_camera.tolist(),
                 (rotation, translation), [rotation.tolist(), translation.tolist()]):
        np.testing.assert_array_equal(cam.extrinsics_from_camera_pose(form), expected)
    np.testing.assert_array_equal(cam.extrinsics_from_rotation_translation(rotation, translation),
                                  core.transform_from(rotation, translation))


@pytest.mark.parametrize('deviation, ok', [(9e-7, True), (2e-6, False)])
def test_tolerance_is_check_transforms(deviation, ok):
    # One tolerance, 1e-6, for the rotation block and the bottom row (as check_transform).
    rotation_off = np.eye(4)
    rotation_off[0, 0] += deviation / 2.0  # (R^T R - I)[0][0] = 2 d + d^2
    bottom_off = np.eye(4)
    bottom_off[3, 2] = deviation
    for T, match in ((rotation_off, '^T_camera_world rotation block is not orthonormal'),
                     (bottom_off, r'^T_camera_world bottom row must be \[0, 0, 0, 1\]')):
        if ok:
            np.testing.assert_array_equal(cam.camera_pose_from_extrinsics(T),
                                          core.invert_transform(T))
        else:
            with pytest.raises(InputError, match=match) as err:
                cam.camera_pose_from_extrinsics(T)
            assert err.value.field == 'T_camera_world'


@pytest.mark.parametrize('transform, field, match', [
    (np.diag([1.0, 1.0, -1.0, 1.0]), 'T_world_camera', 'rotation block is a reflection'),
    (np.ones((2, 2)), 'T_world_camera', r': expected a \(4, 4\) or \(3, 4\) matrix'),
    (np.full((4, 4), np.nan), 'T_world_camera', ' is not finite'),
    ([['a', 'b', 'c']], 'T_world_camera', ': cannot be read as numbers'),
    (np.stack([np.eye(4)] * 2), 'T_world_camera', r'expected a \(4, 4\)'),
    ((2.0 * np.eye(3), np.zeros(3)), 'T_world_camera rotation', ' is not orthonormal'),
    ((np.eye(3), [0.0, np.inf, 0.0]), 'T_world_camera translation', ' is not finite'),
    ((np.eye(3), np.zeros((2, 3))), 'T_world_camera', ': expected one transform, got a batch'),
])
def test_bad_transforms_name_the_argument(transform, field, match):
    with pytest.raises(InputError, match=match) as err:
        cam.extrinsics_from_camera_pose(transform)
    assert err.value.field == field
