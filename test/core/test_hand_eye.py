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
Tests of pose_tools.core.calibration: hand-eye and robot-world calibration.

Synthetic samples close the loop exactly (then every method returns the truth), or carry
pose noise (then the closed forms equal OpenCV's and the default is at least as accurate as
OpenCV's best). OpenCV and scipy are test-only references.
"""

import math

import cv2
from hypothesis import given, settings, strategies as st
import numpy as np
from pose_tools import core
from pose_tools.core import calibrate_hand_eye, calibrate_robot_world, invert_transform
import pytest
from scipy.spatial.transform import Rotation

SETUPS = ('eye_in_hand', 'eye_to_hand')
CLOSED_FORMS = ('tsai', 'park', 'horaud', 'andreff', 'daniilidis')
METHODS = ('', 'refined') + CLOSED_FORMS + ('shah', 'li')
OPENCV_HAND_EYE = {'tsai': cv2.CALIB_HAND_EYE_TSAI, 'park': cv2.CALIB_HAND_EYE_PARK,
                   'horaud': cv2.CALIB_HAND_EYE_HORAUD, 'andreff': cv2.CALIB_HAND_EYE_ANDREFF,
                   'daniilidis': cv2.CALIB_HAND_EYE_DANIILIDIS}
OPENCV_ROBOT_WORLD = {'shah': cv2.CALIB_ROBOT_WORLD_HAND_EYE_SHAH,
                      'li': cv2.CALIB_ROBOT_WORLD_HAND_EYE_LI}
NOISE_ROTATION = math.radians(0.1)  # rad, per axis, on every pose
NOISE_TRANSLATION = 0.001  # m, per axis


# --------------------------------------------------------------------------- samples

def transform(rotation, translation):
    """Return the (4, 4) transform of a scipy Rotation (or matrix) and a translation."""
    T = np.eye(4)
    T[:3, :3] = rotation.as_matrix() if isinstance(rotation, Rotation) else rotation
    T[:3, 3] = translation
    return T


def gripper_rotations(rng, count, low=20.0, high=110.0):
    """
    Return count rotations within 55 deg of a random one, every pair low..high deg apart.

    Inside 17..116 deg every OpenCV release uses every pair in Tsai and gets the sign of
    every quaternion right (see hand_eye_closed_forms).
    """
    center = Rotation.random(random_state=rng)
    chosen = np.zeros((0, 4))
    while len(chosen) < count:  # greedy over a batch of candidates, as many batches as needed
        axes = rng.normal(size=(64, 3))
        rotvecs = axes / np.linalg.norm(axes, axis=1, keepdims=True) * np.radians(
            rng.uniform(0.0, 55.0, (64, 1)))
        for q in (center * Rotation.from_rotvec(rotvecs)).as_quat():
            angles = np.degrees(2.0 * np.arccos(np.minimum(np.abs(chosen @ q), 1.0)))
            if len(chosen) < count and np.all((low <= angles) & (angles <= high)):
                chosen = np.concatenate([chosen, [q]])
    return Rotation.from_quat(chosen).as_matrix()


def noisy(rng, poses, rotation_noise, translation_noise):
    """Return poses with ``R exp(n_r)`` and ``t + n_t``, normal noise per axis."""
    out = poses.copy()
    rotations = Rotation.from_rotvec(rng.normal(0.0, 1.0, (len(poses), 3)) * rotation_noise)
    out[:, :3, :3] = poses[:, :3, :3] @ rotations.as_matrix()
    out[:, :3, 3] += rng.normal(0.0, 1.0, (len(poses), 3)) * translation_noise
    return out


def samples(rng, setup='eye_in_hand', count=15, rotation_noise=0.0, translation_noise=0.0):
    """
    Return (gripper_poses, target_poses, camera_pose, target_pose) of random true poses.

    The camera (eye-in-hand) or the target (eye-to-hand) is within 0.1 m of the gripper,
    the other up to 1 m per axis from the base; target poses close the loop exactly, then
    both lists get the noise.
    """
    near = transform(Rotation.random(random_state=rng), rng.uniform(-0.1, 0.1, 3))
    far = transform(Rotation.random(random_state=rng), rng.uniform(-1.0, 1.0, 3))
    X, Y = (near, far) if setup == 'eye_in_hand' else (far, near)
    gripper = np.array([transform(R, rng.uniform(-0.5, 0.5, 3))
                        for R in gripper_rotations(rng, count)])
    A = gripper if setup == 'eye_in_hand' else invert_transform(gripper)
    target = invert_transform(X) @ invert_transform(A) @ Y
    return (noisy(rng, gripper, rotation_noise, translation_noise),
            noisy(rng, target, rotation_noise, translation_noise), X, Y)


def opencv_hand_eye(gripper, target, setup, method):
    """Return cv2.calibrateHandEye's X, given T_gripper_base for eye-to-hand as OpenCV says."""
    A = gripper if setup == 'eye_in_hand' else invert_transform(gripper)
    R, t = cv2.calibrateHandEye(list(A[:, :3, :3]), list(A[:, :3, 3:]),
                                list(target[:, :3, :3]), list(target[:, :3, 3:]),
                                method=OPENCV_HAND_EYE[method])
    return transform(R, t.ravel())


def opencv_robot_world(camera_world, gripper_base, method):
    """Return cv2.calibrateRobotWorldHandEye's (T_world_base, T_camera_gripper)."""
    R_x, t_x, R_z, t_z = cv2.calibrateRobotWorldHandEye(
        list(camera_world[:, :3, :3]), list(camera_world[:, :3, 3:]),
        list(gripper_base[:, :3, :3]), list(gripper_base[:, :3, 3:]),
        method=OPENCV_ROBOT_WORLD[method])
    return transform(R_x, t_x.ravel()), transform(R_z, t_z.ravel())


def pose_errors(T, truth):
    """Return (rotation angle rad by scipy, translation distance m) between two transforms."""
    angle = (Rotation.from_matrix(T[:3, :3]).inv() * Rotation.from_matrix(truth[:3, :3]))
    return float(angle.magnitude()), float(np.linalg.norm(T[:3, 3] - truth[:3, 3]))


def medians_text(result):
    """Return the '<mm> mm / <deg> deg' of a result's median residuals, as messages give it."""
    translation = 1000.0 * float(np.median(result.translation_residuals))
    rotation = math.degrees(float(np.median(result.rotation_residuals)))
    return f'{translation:.3g} mm / {rotation:.3g} deg'


# --------------------------------------------------------------------------- exact samples

@pytest.mark.parametrize('setup', SETUPS)
@pytest.mark.parametrize('method', METHODS)
def test_exact_samples_give_the_truth(setup, method):
    gripper, target, X, Y = samples(np.random.default_rng(11), setup)
    result = calibrate_hand_eye(gripper, target, setup=setup, method=method)
    assert result.method == (method or 'refined') and result.setup == setup
    np.testing.assert_allclose(result.camera_pose, X, rtol=0.0, atol=1e-9)
    np.testing.assert_allclose(result.target_pose, Y, rtol=0.0, atol=1e-9)
    assert result.rotation_residuals.shape == result.translation_residuals.shape == (15,)
    assert result.rotation_residuals.max() < 1e-12
    assert result.translation_residuals.max() < 1e-12
    assert sorted(result.closed_forms) == sorted(CLOSED_FORMS)
    for name, camera_pose in result.closed_forms.items():
        np.testing.assert_allclose(camera_pose, X, rtol=0.0, atol=1e-9, err_msg=name)
    assert result.spread_rotation < 1e-9 and result.spread_translation < 1e-9
    if method in CLOSED_FORMS + ('shah', 'li'):
        assert result.iterations == 0
    assert result.verdict.startswith('good: 15 samples, rotation axes spread ')


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), setup=st.sampled_from(SETUPS),
       count=st.integers(3, 12))
def test_exact_samples_of_any_seed_give_the_truth(seed, setup, count):
    gripper, target, X, Y = samples(np.random.default_rng(seed), setup, count)
    result = calibrate_hand_eye(gripper, target, setup=setup)
    np.testing.assert_allclose(result.camera_pose, X, rtol=0.0, atol=1e-9)
    np.testing.assert_allclose(result.target_pose, Y, rtol=0.0, atol=1e-9)
    assert result.rotation_residuals.max() < 1e-12
    assert result.translation_residuals.max() < 1e-12


def test_residuals_are_the_loop_discrepancies():
    gripper, target, X, Y = samples(np.random.default_rng(12), rotation_noise=NOISE_ROTATION,
                                    translation_noise=NOISE_TRANSLATION)
    result = calibrate_hand_eye(gripper, target)
    assert result.method == 'refined' and result.iterations >= 1
    loops = gripper @ result.camera_pose @ target
    for i, loop in enumerate(loops):
        rotation, translation = pose_errors(loop, result.target_pose)
        assert result.rotation_residuals[i] == pytest.approx(rotation, abs=1e-14)
        assert result.translation_residuals[i] == pytest.approx(translation, abs=1e-14)
    expected = (f'good: 15 samples, rotation axes spread {math.degrees(result.axis_spread):.0f}'
                f' deg, residuals median {medians_text(result)}')
    assert result.verdict == expected


def test_eye_to_hand_is_eye_in_hand_of_the_inverse_gripper_poses():
    gripper, target, _, _ = samples(np.random.default_rng(13), 'eye_to_hand',
                                    rotation_noise=NOISE_ROTATION,
                                    translation_noise=NOISE_TRANSLATION)
    to_hand = calibrate_hand_eye(gripper, target, setup='eye_to_hand')
    in_hand = calibrate_hand_eye(invert_transform(gripper), target, setup='eye_in_hand')
    np.testing.assert_allclose(to_hand.camera_pose, in_hand.camera_pose, atol=1e-12)
    np.testing.assert_allclose(to_hand.target_pose, in_hand.target_pose, atol=1e-12)


# --------------------------------------------------------------------------- OpenCV

@pytest.mark.parametrize('seed', [21, 22, 23])
@pytest.mark.parametrize('setup', SETUPS)
def test_closed_forms_equal_opencv(seed, setup):
    gripper, target, _, _ = samples(np.random.default_rng(seed), setup,
                                    rotation_noise=NOISE_ROTATION,
                                    translation_noise=NOISE_TRANSLATION)
    result = calibrate_hand_eye(gripper, target, setup=setup)
    for method in CLOSED_FORMS:
        expected = opencv_hand_eye(gripper, target, setup, method)
        np.testing.assert_allclose(result.closed_forms[method], expected, rtol=0.0, atol=1e-6,
                                   err_msg=method)
        chosen = calibrate_hand_eye(gripper, target, setup=setup, method=method)
        np.testing.assert_array_equal(chosen.camera_pose, result.closed_forms[method])
    # The noise moves the closed forms apart, and the spread is their largest difference.
    poses = list(result.closed_forms.values())
    translation = max(np.linalg.norm(a[:3, 3] - b[:3, 3]) for a in poses for b in poses)
    rotation = max(pose_errors(a, b)[0] for a in poses for b in poses)
    assert result.spread_translation == pytest.approx(translation, abs=1e-15)
    assert result.spread_rotation == pytest.approx(rotation, abs=1e-12)
    assert 0.0 < result.spread_translation < 0.01 and 0.0 < result.spread_rotation


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), setup=st.sampled_from(SETUPS),
       count=st.integers(4, 20))
def test_closed_forms_of_any_seed_equal_opencv(seed, setup, count):
    gripper, target, _, _ = samples(np.random.default_rng(seed), setup, count,
                                    rotation_noise=NOISE_ROTATION,
                                    translation_noise=NOISE_TRANSLATION)
    result = calibrate_hand_eye(gripper, target, setup=setup)
    for method in CLOSED_FORMS:
        np.testing.assert_allclose(result.closed_forms[method],
                                   opencv_hand_eye(gripper, target, setup, method),
                                   rtol=0.0, atol=1e-6, err_msg=method)
    A = gripper if setup == 'eye_in_hand' else invert_transform(gripper)
    for method in ('shah', 'li'):
        world_base, camera_gripper = opencv_robot_world(target, invert_transform(A), method)
        chosen = calibrate_hand_eye(gripper, target, setup=setup, method=method)
        np.testing.assert_allclose(chosen.camera_pose, invert_transform(camera_gripper),
                                   rtol=0.0, atol=1e-6, err_msg=method)
        np.testing.assert_allclose(chosen.target_pose, invert_transform(world_base),
                                   rtol=0.0, atol=1e-6, err_msg=method)


@pytest.mark.parametrize('seed', [31, 32])
@pytest.mark.parametrize('method', ['shah', 'li'])
def test_robot_world_equals_opencv(seed, method):
    gripper, target, _, _ = samples(np.random.default_rng(seed),
                                    rotation_noise=NOISE_ROTATION,
                                    translation_noise=NOISE_TRANSLATION)
    gripper_base = invert_transform(gripper)
    world_base, camera_gripper = opencv_robot_world(target, gripper_base, method)
    result = calibrate_robot_world(target, gripper_base, method=method)
    assert result.method == method
    np.testing.assert_allclose(result.T_world_base, world_base, rtol=0.0, atol=1e-6)
    np.testing.assert_allclose(result.T_camera_gripper, camera_gripper, rtol=0.0, atol=1e-6)
    loops = invert_transform(target) @ result.T_camera_gripper @ gripper_base
    rotation, translation = zip(*(pose_errors(loop, result.T_world_base) for loop in loops))
    np.testing.assert_allclose(result.rotation_residuals, rotation, atol=1e-14)
    np.testing.assert_allclose(result.translation_residuals, translation, atol=1e-14)
    hand_eye = calibrate_hand_eye(gripper, target, method=method)
    np.testing.assert_allclose(hand_eye.camera_pose, invert_transform(camera_gripper),
                               rtol=0.0, atol=1e-6)
    np.testing.assert_allclose(hand_eye.target_pose, invert_transform(world_base),
                               rtol=0.0, atol=1e-6)


def test_default_is_at_least_as_accurate_as_the_best_opencv_method():
    rng = np.random.default_rng(41)
    errors = {method: [] for method in ('',) + CLOSED_FORMS}
    for _ in range(200):
        gripper, target, X, _ = samples(rng, rotation_noise=NOISE_ROTATION,
                                        translation_noise=NOISE_TRANSLATION)
        errors[''].append(pose_errors(calibrate_hand_eye(gripper, target).camera_pose, X))
        for method in CLOSED_FORMS:
            camera_pose = opencv_hand_eye(gripper, target, 'eye_in_hand', method)
            errors[method].append(pose_errors(camera_pose, X))
    means = {method: np.mean(values, axis=0) for method, values in errors.items()}
    best_rotation = min(means[method][0] for method in CLOSED_FORMS)
    best_translation = min(means[method][1] for method in CLOSED_FORMS)
    assert means[''][0] <= best_rotation, means
    assert means[''][1] <= best_translation, means


# --------------------------------------------------------------------------- verdicts

def test_verdict_warns_of_few_samples_and_large_residuals():
    gripper, target, _, _ = samples(np.random.default_rng(51), count=5,
                                    rotation_noise=math.radians(1.0), translation_noise=0.01)
    result = calibrate_hand_eye(gripper, target)
    problems = []
    if result.spread_translation > 0.01 or result.spread_rotation > math.radians(1.0):
        problems.append(f'closed forms disagree by {1000.0 * result.spread_translation:.3g} mm'
                        f' / {math.degrees(result.spread_rotation):.3g} deg')
    problems += ['residuals large', 'few samples (aim for 10 or more)']
    assert np.median(result.translation_residuals) > 0.005
    expected = (f'warning ({", ".join(problems)}): 5 samples, rotation axes spread '
                f'{math.degrees(result.axis_spread):.0f} deg, residuals median '
                f'{medians_text(result)}')
    assert result.verdict == expected


def test_verdict_warns_of_few_distinct_axes():
    rng = np.random.default_rng(52)
    X = transform(Rotation.random(random_state=rng), [0.05, -0.02, 0.1])
    Y = transform(Rotation.random(random_state=rng), [0.8, 0.1, -0.3])
    # About z, then about an axis 10 deg from z: the spread is 10 deg.
    tilted = [math.sin(math.radians(10.0)), 0.0, math.cos(math.radians(10.0))]
    rotvecs = [[0.0, 0.0, 0.0]] + [[0.0, 0.0, math.radians(a)] for a in (30.0, 60.0, 90.0)]
    rotvecs += [np.multiply(tilted, math.radians(a)) for a in (-40.0, -80.0)]
    gripper = np.array([transform(Rotation.from_rotvec(v), rng.uniform(-0.5, 0.5, 3))
                        for v in rotvecs])
    target = invert_transform(X) @ invert_transform(gripper) @ Y
    result = calibrate_hand_eye(gripper, target)
    np.testing.assert_allclose(result.camera_pose, X, atol=1e-9)
    assert core.MIN_AXIS_SPREAD < result.axis_spread < core.GOOD_AXIS_SPREAD
    assert result.verdict.startswith(
        'warning (few distinct rotation axes (aim for a spread of 30 deg), few samples (aim '
        'for 10 or more)): 6 samples, rotation axes spread ')


def test_public_names():
    for name in ('calibrate_hand_eye', 'calibrate_robot_world', 'HandEyeCalibration',
                 'RobotWorldCalibration', 'ROTATION_WEIGHT', 'HAND_EYE_METHODS'):
        assert name in core.__all__ and name in core.calibration.__all__
    assert core.HAND_EYE_METHODS == METHODS
    assert core.ROTATION_WEIGHT == pytest.approx(0.001 / math.radians(0.1))
    assert core.HandEyeCalibration._fields[:5] == (
        'camera_pose', 'target_pose', 'rotation_residuals', 'translation_residuals', 'method')
