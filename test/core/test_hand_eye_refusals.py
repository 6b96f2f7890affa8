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

"""Tests of the refusals of hand-eye calibration: each names its field and the fix."""

import math
import re

import numpy as np
from pose_tools.core import (calibrate_hand_eye, calibrate_robot_world, InputError,
                             invert_transform, MAX_SAMPLES)
import pytest
from scipy.spatial.transform import Rotation
from test_hand_eye import (medians_text, NOISE_ROTATION, NOISE_TRANSLATION, samples, SETUPS,
                           transform)

METHODS = ("'', 'refined', 'tsai', 'park', 'horaud', 'andreff', 'daniilidis', 'shah', 'li'")


def refusal(*args, **kwargs):
    """Return the InputError that calibrate_hand_eye raises for the arguments."""
    with pytest.raises(InputError) as info:
        calibrate_hand_eye(*args, **kwargs)
    return info.value


@pytest.fixture(scope='module')
def data():
    """Return noisy eye-in-hand samples: (gripper_poses, target_poses)."""
    gripper, target, _, _ = samples(np.random.default_rng(61),
                                    rotation_noise=NOISE_ROTATION,
                                    translation_noise=NOISE_TRANSLATION)
    return gripper, target


def test_unknown_setup_method_and_weight(data):
    error = refusal(*data, setup='eye_on_hand')
    assert (error.field, str(error)) == (
        'setup', "setup: unknown setup 'eye_on_hand'; expected one of 'eye_in_hand', "
        "'eye_to_hand'")
    error = refusal(*data, method='TSAI')
    assert (error.field, str(error)) == (
        'method', f"method: unknown method 'TSAI'; expected one of {METHODS}")
    for weight, shown in ((0.0, '0.0'), (-1.0, '-1.0'), (math.nan, 'nan'), ('a', "'a'")):
        assert str(refusal(*data, rotation_weight=weight)) == (
            'rotation_weight: must be a finite number > 0 (metres per radian), got ' + shown)
    with pytest.raises(InputError, match=r"^method: unknown method 'tsai'; expected one of "
                       r"'shah', 'li'$"):
        calibrate_robot_world(data[1], invert_transform(data[0]), method='tsai')


def test_counts_and_lengths(data):
    gripper, target = data
    error = refusal(gripper[:2], target[:2])
    assert (error.field, str(error)) == ('gripper_poses',
                                         'gripper_poses: needs at least 3 samples, got 2')
    error = refusal(gripper, target[:14])
    assert (error.field, str(error)) == (
        'target_poses', 'target_poses: has 14 poses but gripper_poses has 15; give one pose of '
        'each per sample, in the same order')
    assert str(refusal(gripper[0], target[0])) == (
        'gripper_poses: expected shape (N, 4, 4), got shape (4, 4)')
    assert str(refusal(gripper, target[:, :3])) == (
        'target_poses: expected shape (N, 4, 4), got shape (15, 3, 4)')
    assert str(refusal(gripper, [['a']])).startswith('target_poses: cannot be read as numbers (')
    with pytest.raises(InputError, match='^T_camera_world: needs at least 3 samples, got 2$'):
        calibrate_robot_world(target[:2], gripper[:2])
    rng = np.random.default_rng(8)
    X, Y = (transform(Rotation.random(random_state=rng), rng.uniform(-1.0, 1.0, 3))
            for _ in range(2))
    many_grippers = np.array([transform(Rotation.random(random_state=rng),
                                        rng.uniform(-0.5, 0.5, 3))
                              for _ in range(MAX_SAMPLES + 1)])
    many_targets = invert_transform(many_grippers @ X) @ Y
    assert str(refusal(many_grippers, many_targets)) == (
        'gripper_poses: 101 samples; at most 100 (the closed forms use the motion of every '
        'pair of samples)')
    found = calibrate_hand_eye(many_grippers[:MAX_SAMPLES], many_targets[:MAX_SAMPLES])
    np.testing.assert_allclose(found.camera_pose, X, rtol=0, atol=1e-9)


@pytest.mark.parametrize('setup', SETUPS)
def test_invalid_poses_name_list_and_item(data, setup):
    gripper, target = data
    bad = gripper.copy()
    bad[4, 1, 2] = np.nan
    error = refusal(bad, target, setup=setup)
    assert (error.field, error.index) == ('gripper_poses', 4)
    assert str(error).startswith('item 4: gripper_poses is not finite ([')
    bad = target.copy()
    bad[2, 3] = [0.0, 0.0, 0.1, 1.0]
    assert str(refusal(gripper, bad, setup=setup)) == (
        'item 2: target_poses bottom row must be [0, 0, 0, 1] (within 1e-06), got [0, 0, 0.1, 1]')
    bad = target.copy()
    bad[7, :3, :3] *= 1.01
    assert str(refusal(gripper, bad, setup=setup)).startswith(
        'item 7: target_poses rotation block is not orthonormal: max|R^T R - I| = 0.0201 '
        'exceeds the tolerance 1e-06')
    bad = gripper.copy()
    bad[0, :3, 0] *= -1.0
    assert str(refusal(bad, target, setup=setup)).startswith(
        'item 0: gripper_poses rotation block is a reflection, not a rotation: det = -1')


def parallel_samples(setup, axis, angles_deg):
    """Return exact samples whose gripper rotates about one axis (gripper or base frame)."""
    rng = np.random.default_rng(62)
    X = transform(Rotation.random(random_state=rng), [0.05, -0.02, 0.1])
    Y = transform(Rotation.random(random_state=rng), [0.8, 0.1, -0.3])
    center = Rotation.random(random_state=rng)
    turns = [Rotation.from_rotvec(np.multiply(axis, math.radians(a))) for a in angles_deg]
    # Eye-in-hand relative motions are in the gripper frame, eye-to-hand in the base frame.
    rotations = [center * turn if setup == 'eye_in_hand' else turn * center for turn in turns]
    gripper = np.array([transform(R, rng.uniform(-0.5, 0.5, 3)) for R in rotations])
    A = gripper if setup == 'eye_in_hand' else invert_transform(gripper)
    return gripper, invert_transform(X) @ invert_transform(A) @ Y


@pytest.mark.parametrize('setup, frame', [('eye_in_hand', 'gripper'), ('eye_to_hand', 'base')])
def test_rotations_about_one_axis(setup, frame):
    gripper, target = parallel_samples(setup, [0.0, 0.6, 0.8], [0.0, 30.0, 60.0, 100.0, -40.0])
    error = refusal(gripper, target, setup=setup)
    assert (error.field, str(error)) == (
        'gripper_poses', 'gripper_poses: the rotations between samples all turn about nearly '
        f'one axis, [0, 0.6, 0.8] in the {frame} frame (within 0.0 deg), which leaves the '
        'rotation about it and the position along it undetermined; rotate the gripper about '
        'an axis at least ~30 deg away from [0, 0.6, 0.8]')
    with pytest.raises(InputError, match='^T_gripper_base: the rotations between samples all '
                       'turn about nearly one axis'):
        A = gripper if setup == 'eye_in_hand' else invert_transform(gripper)
        calibrate_robot_world(target, invert_transform(A))


def test_rotations_too_small():
    rng = np.random.default_rng(63)
    X = transform(Rotation.random(random_state=rng), [0.05, -0.02, 0.1])
    Y = transform(Rotation.random(random_state=rng), [0.8, 0.1, -0.3])
    rotvecs = np.radians([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 0.5]])
    gripper = np.array([transform(Rotation.from_rotvec(v), rng.uniform(-0.5, 0.5, 3))
                        for v in rotvecs])
    target = invert_transform(X) @ invert_transform(gripper) @ Y
    angle = math.degrees((Rotation.from_rotvec(rotvecs[1]).inv()
                          * Rotation.from_rotvec(rotvecs[2])).magnitude())
    assert f'{angle:.3g}' == '2.24'
    error = refusal(gripper, target)
    assert (error.field, str(error)) == (
        'gripper_poses', 'gripper_poses: the rotations between samples are too small to '
        'determine the camera pose: the largest, between samples 1 and 2, is 2.24 deg; add '
        'samples rotated by at least 5 deg from the others, about different axes')


INVERTED = re.compile(
    r'^(?P<field>\w+): looks inverted \((?P<hint>[^?]+)\?\): the loop residuals have median '
    r'(?P<mm>[0-9.e+]+) mm / (?P<deg>[0-9.e+]+) deg, far above plausible \(50 mm / 5 deg\), '
    r'while inverting (?P=field) fits with median (?P<fit>[^;]+); pass the inverse of each '
    r'pose \(inverting (?P<other>\w+) instead fits as well, but puts the (?P<near>\w+) '
    r'(?P<far>[0-9.]+) m from the gripper\)$')

HINTS = {
    ('gripper_poses', 'eye_in_hand'): 'T_gripper_base given instead of T_base_gripper, or the '
                                      "setup is 'eye_to_hand'",
    ('gripper_poses', 'eye_to_hand'): 'T_gripper_base given instead of T_base_gripper, or the '
                                      "setup is 'eye_in_hand'",
    ('target_poses', 'eye_in_hand'): 'T_target_camera given instead of T_camera_target',
    ('target_poses', 'eye_to_hand'): 'T_target_camera given instead of T_camera_target',
}


@pytest.mark.parametrize('setup', SETUPS)
@pytest.mark.parametrize('inverted', ['gripper_poses', 'target_poses'])
@pytest.mark.parametrize('method', ['', 'tsai', 'li'])
def test_a_list_in_the_wrong_direction(setup, inverted, method):
    gripper, target, X, Y = samples(np.random.default_rng(64), setup,
                                    rotation_noise=NOISE_ROTATION,
                                    translation_noise=NOISE_TRANSLATION)
    right = calibrate_hand_eye(gripper, target, setup=setup)
    given = {'gripper_poses': gripper, 'target_poses': target}
    given[inverted] = invert_transform(given[inverted])
    error = refusal(given['gripper_poses'], given['target_poses'], setup=setup, method=method)
    match = INVERTED.match(str(error))
    assert match, str(error)
    assert error.field == match['field'] == inverted
    assert match['hint'] == HINTS[inverted, setup]
    assert float(match['mm']) > 50.0 or float(match['deg']) > 5.0
    assert match['fit'] == medians_text(right)
    # Inverting both lists swaps X and Y: the other inversion fits too, with the far link.
    assert match['other'] == ({'gripper_poses', 'target_poses'} - {inverted}).pop()
    assert match['near'] == ('camera' if setup == 'eye_in_hand' else 'target')
    far = Y if setup == 'eye_in_hand' else X
    assert float(match['far']) == pytest.approx(np.linalg.norm(far[:3, 3]), rel=0.01)


def test_large_noise_is_no_inversion():
    gripper, target, _, _ = samples(np.random.default_rng(65), rotation_noise=math.radians(3.0),
                                    translation_noise=0.03)
    result = calibrate_hand_eye(gripper, target)
    assert result.verdict.startswith('warning (')
    assert 'residuals large' in result.verdict
