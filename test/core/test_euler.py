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
Tests of pose_tools.core.rotations.euler against hand values, scipy and properties.

Every sequence and spelling, roll-pitch-yaw, both solutions and gimbal lock;
Euler angles are compared through their matrices.
"""

import math

from hypothesis import example, given
from hypothesis import strategies as st
import numpy as np
from pose_tools.core import rotations as rot
import pytest
from rotation_samples import (
    assert_matrix_equal, assert_quat_equal, assert_so3, EULER_GRID, FEW, is_tait_bryan,
    sample_matrices, scipy_euler, singular_middle_angles, SPELLING_IDS, SPELLINGS,
    wrapped_difference,
)
from scipy.spatial.transform import Rotation
from strategies.values import EULER_ANGLE_BATCHES


# ------------------------------------------------------------------ roll-pitch-yaw

def test_rpy_is_rep103_fixed_xyz():
    """REP 103: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    roll, pitch, yaw = 0.3, -0.7, 2.1
    expected = rot.matrix_about_z(yaw) @ rot.matrix_about_y(pitch) @ rot.matrix_about_x(roll)
    q = rot.quaternion_from_rpy(roll, pitch, yaw)
    assert_matrix_equal(rot.matrix_from_quaternion(q), expected)
    assert_matrix_equal(rot.matrix_from_euler([roll, pitch, yaw], 'xyz'), expected)
    assert_matrix_equal(rot.matrix_from_euler([yaw, pitch, roll], 'ZYX'), expected)
    np.testing.assert_allclose(rot.rpy_from_quaternion(q), (roll, pitch, yaw), atol=1e-14)


def test_rpy_batches_broadcast():
    rolls = np.array([0.1, -0.2, 0.3])
    q = rot.quaternion_from_rpy(rolls, 0.5, -1.0)
    assert q.shape == (3, 4)
    assert_quat_equal(q, Rotation.from_euler(
        'xyz', np.stack([rolls, np.full(3, 0.5), np.full(3, -1.0)], axis=1)).as_quat())
    roll, pitch, yaw = rot.rpy_from_quaternion(q)
    np.testing.assert_allclose(roll, rolls, atol=1e-14)
    np.testing.assert_allclose(pitch, 0.5, atol=1e-14)
    np.testing.assert_allclose(yaw, -1.0, atol=1e-14)


# ------------------------------------------------------------------ sequences

@pytest.mark.parametrize('spelling, scipy_seq', SPELLINGS, ids=SPELLING_IDS)
def test_parse_euler_sequence_all_spellings(spelling, scipy_seq):
    axes, intrinsic = rot.parse_euler_sequence(spelling)
    assert axes == scipy_seq.lower()
    assert intrinsic == scipy_seq.isupper()


@pytest.mark.parametrize('seq', ['xYz', 'Xyz', 'xxy', 'xyy', 'XXY', 'xy', 'xyzx', '', 'abc',
                                 'sXYZ', 'Sxyz', 'rxxz', 'txyz', 'sxy', None, 3, b'xyz'])
def test_unknown_euler_sequence_lists_valid_forms(seq):
    with pytest.raises(ValueError, match='unknown Euler sequence') as info:
        rot.parse_euler_sequence(seq)
    message = str(info.value)
    for form in ('lowercase', 'uppercase', 'extrinsic', 'intrinsic', 'sxyz', 'rzyz',
                 'xyz, xzy, yxz, yzx, zxy, zyx, xyx, xzx, yxy, yzy, zxz, zyz'):
        assert form in message
    with pytest.raises(ValueError, match='unknown Euler sequence'):
        rot.matrix_from_euler([0, 0, 0], seq)
    with pytest.raises(ValueError, match='unknown Euler sequence'):
        rot.euler_from_quaternion([0, 0, 0, 1], seq)


def test_describe_euler_sequence_text():
    assert rot.describe_euler_sequence('xyz') == (
        'xyz: extrinsic (fixed axes) x, then y, then z; R = Rz(a3) Ry(a2) Rx(a1)')
    assert rot.describe_euler_sequence('ZYZ') == (
        "ZYZ: intrinsic (rotating axes) z, then y', then z''; R = Rz(a1) Ry(a2) Rz(a3)")
    assert rot.describe_euler_sequence('rzyz').startswith('rzyz (= ZYZ): intrinsic')
    assert rot.describe_euler_sequence('sxyz').startswith('sxyz (= xyz): extrinsic')


@pytest.mark.parametrize('spelling, scipy_seq', SPELLINGS, ids=SPELLING_IDS)
def test_described_product_is_the_matrix(spelling, scipy_seq):
    """The 'R = ...' formula of describe_euler_sequence is what matrix_from_euler computes."""
    formula = rot.describe_euler_sequence(spelling).split('R = ')[1]
    angles = np.array([0.4, -1.1, 2.5])
    factors = {'x': rot.matrix_about_x, 'y': rot.matrix_about_y, 'z': rot.matrix_about_z}
    product = np.eye(3)
    for factor in formula.split():
        product = product @ factors[factor[1]](angles[int(factor[4]) - 1])
    assert_matrix_equal(rot.matrix_from_euler(angles, spelling), product, atol=1e-14)


def test_public_names():
    for name in rot.__all__:
        assert callable(getattr(rot, name)) or name in ('EULER_SEQUENCES', 'GIMBAL_LOCK_TOLERANCE')
    assert set(rot.EULER_SEQUENCES) == {seq for seq, _ in SPELLINGS[:12]}


# ------------------------------------------------------------------ angles -> rotations

@pytest.mark.parametrize('spelling, scipy_seq', SPELLINGS, ids=SPELLING_IDS)
@FEW
@given(angles=EULER_ANGLE_BATCHES, degrees=st.booleans())
def test_euler_to_matrix_and_quaternion_match_scipy(spelling, scipy_seq, angles, degrees):
    given_angles = np.rad2deg(angles) if degrees else angles
    R = rot.matrix_from_euler(given_angles, spelling, degrees=degrees)
    assert_so3(R, atol=1e-14)
    assert_matrix_equal(R, Rotation.from_euler(scipy_seq, angles).as_matrix(), atol=1e-13)
    q = rot.quaternion_from_euler(given_angles, spelling, degrees=degrees)
    assert_quat_equal(q, Rotation.from_euler(scipy_seq, angles).as_quat(), atol=1e-13)
    assert (q[:, 3] >= 0).all()
    assert_matrix_equal(rot.matrix_from_quaternion(q), R, atol=1e-14)


# ------------------------------------------------------------------ rotations -> angles

# Within this distance of the gimbal-lock threshold rounding decides the flag (the matrix and
# the quaternion of the same angles can fall on its two sides, by ~1e-24 at 1e-7): the
# properties leave such flags alone, test_gimbal_lock_threshold_on_both_routes checks the band.
THRESHOLD_BAND = 1e-12


def _at_lock_threshold(middle, scipy_seq):
    """Tell which middle angles lie within THRESHOLD_BAND of the gimbal-lock threshold."""
    middle = np.asarray(middle)
    if is_tait_bryan(scipy_seq):
        distance = np.abs(math.pi / 2 - np.abs(middle))
    else:
        distance = np.minimum(middle, math.pi - middle)
    return np.abs(distance - rot.GIMBAL_LOCK_TOLERANCE) <= THRESHOLD_BAND


def _check_euler_solution(R, spelling, scipy_seq, angles, alternative, lock):
    """Check ranges, validity of both solutions and the gimbal-lock rules."""
    angles, alternative = np.atleast_2d(angles), np.atleast_2d(alternative)
    lock = np.atleast_1d(lock)
    R = np.asarray(R).reshape(-1, 3, 3)
    middle = angles[:, 1]
    tolerance = rot.GIMBAL_LOCK_TOLERANCE
    if is_tait_bryan(scipy_seq):
        assert ((middle >= -math.pi / 2) & (middle <= math.pi / 2)).all()
        expected_lock = np.abs(math.pi / 2 - np.abs(middle)) <= tolerance
    else:
        assert ((middle >= 0) & (middle <= math.pi)).all()
        expected_lock = (middle <= tolerance) | (middle >= math.pi - tolerance)
    decided = ~_at_lock_threshold(middle, scipy_seq)
    np.testing.assert_array_equal(lock[decided], expected_lock[decided])
    outer = angles[:, [0, 2]]
    assert ((outer > -math.pi) & (outer <= math.pi)).all()
    assert ((alternative > -math.pi) & (alternative <= math.pi)).all()
    # Both solutions reproduce the matrix (looser at lock: the third angle is forced to 0).
    atol = np.where(lock, 1e-6, 1e-8)[:, None, None]
    for solution in (angles, alternative):
        error = np.abs(rot.matrix_from_euler(solution, spelling) - R)
        assert (error <= atol).all(), error.max()
    # Locked: third angle 0, alternative == principal. Otherwise the alternative differs.
    assert (angles[lock, 2] == 0).all()
    np.testing.assert_array_equal(alternative[lock], angles[lock])
    free = ~lock
    np.testing.assert_allclose(np.abs(wrapped_difference(alternative[free][:, [0, 2]],
                                                         angles[free][:, [0, 2]])),
                               math.pi, atol=1e-12)
    if is_tait_bryan(scipy_seq):
        np.testing.assert_allclose(
            wrapped_difference(alternative[free, 1], math.pi - angles[free, 1]), 0, atol=1e-12)
    else:
        np.testing.assert_allclose(alternative[free, 1], -angles[free, 1], atol=0)
    # scipy's own solution describes the same rotation.
    scipy_angles = scipy_euler(R, scipy_seq)
    assert_matrix_equal(Rotation.from_euler(scipy_seq, scipy_angles).as_matrix(),
                        rot.matrix_from_euler(angles, spelling), atol=1e-6)


@pytest.mark.parametrize('spelling, scipy_seq', SPELLINGS, ids=SPELLING_IDS)
@FEW
@given(angles=EULER_ANGLE_BATCHES)
# On the threshold (hypothesis found it); the Tait-Bryan threshold too.
@example(angles=np.array([[1e-7, 1e-7, 1e-7], [0.3, math.pi - 1e-7, -1.2]]))
@example(angles=np.array([[0.3, math.pi / 2 - 1e-7, -1.2], [1e-7, -math.pi / 2 + 1e-7, 2.0]]))
def test_euler_round_trip_and_scipy_agreement(spelling, scipy_seq, angles):
    R = Rotation.from_euler(scipy_seq, angles).as_matrix()
    solution = rot.euler_from_matrix(R, spelling)
    _check_euler_solution(R, spelling, scipy_seq, *solution)
    # The quaternion path is as valid, and gives the same result wherever rounding cannot
    # put the two inputs on two sides of the lock threshold.
    q = Rotation.from_euler(scipy_seq, angles).as_quat() * 3.0
    angles, alternative, lock = rot.euler_from_quaternion(q, spelling)
    _check_euler_solution(R, spelling, scipy_seq, angles, alternative, lock)
    decided = ~(_at_lock_threshold(solution[0][:, 1], scipy_seq)
                | _at_lock_threshold(angles[:, 1], scipy_seq))
    np.testing.assert_array_equal(lock[decided], solution[2][decided])
    for mine, other in ((solution[0], angles), (solution[1], alternative)):
        np.testing.assert_allclose(wrapped_difference(mine, other)[decided], 0, atol=1e-6)


@pytest.mark.parametrize('spelling, scipy_seq', SPELLINGS, ids=SPELLING_IDS)
def test_gimbal_lock_threshold_on_both_routes(spelling, scipy_seq):
    """A middle angle just inside the threshold locks on both routes, just outside neither."""
    tolerance = rot.GIMBAL_LOCK_TOLERANCE
    outer = np.array([[0.3, -1.1], [2.5, 0.7], [-3.0, 3.0], [0.0, 0.0]])
    for singular in singular_middle_angles(scipy_seq):
        # 1e-4 of the tolerance (1e-11 rad) is far beyond rounding (~1e-16 rad).
        for factor, locked in ((0.5, True), (1 - 1e-4, True), (1 + 1e-4, False), (2.0, False)):
            for offset in (factor * tolerance, -factor * tolerance):
                angles_in = np.column_stack([outer[:, 0], np.full(len(outer), singular + offset),
                                             outer[:, 1]])
                rotation = Rotation.from_euler(scipy_seq, angles_in)
                for solution in (rot.euler_from_matrix(rotation.as_matrix(), spelling),
                                 rot.euler_from_quaternion(rotation.as_quat() * 3.0, spelling)):
                    angles, _, lock = solution
                    assert (lock == locked).all(), (singular + offset, lock)
                    assert not _at_lock_threshold(angles[:, 1], scipy_seq).any()
                    _check_euler_solution(rotation.as_matrix(), spelling, scipy_seq, *solution)


@pytest.mark.parametrize('spelling, scipy_seq', SPELLINGS, ids=SPELLING_IDS)
def test_euler_on_sample_grid(spelling, scipy_seq):
    """Random rotations, half turns, tiny angles and the pi/2 grid, all sequences."""
    R = sample_matrices()
    solution = rot.euler_from_matrix(R, spelling)
    _check_euler_solution(R, spelling, scipy_seq, *solution)
    # Away from gimbal lock the principal solution is scipy's.
    angles, _, lock = solution
    scipy_angles = scipy_euler(R, scipy_seq)
    free = ~lock & ~np.isclose(np.abs(angles[:, 1]), math.pi / 2, atol=1e-5)
    np.testing.assert_allclose(wrapped_difference(angles[free], scipy_angles[free]), 0,
                               atol=1e-9)


@pytest.mark.parametrize('spelling, scipy_seq', SPELLINGS, ids=SPELLING_IDS)
def test_gimbal_lock(spelling, scipy_seq):
    """At and within 1e-7 of the singular middle angle: flag, third angle 0, one solution."""
    outer = np.array([[0.3, -1.1], [2.5, 0.7], [-3.0, 3.0], [0.0, 0.0], [math.pi, 1.0]])
    for singular in singular_middle_angles(scipy_seq):
        for offset, locked in ((0.0, True), (1e-9, True), (-1e-9, True), (5e-8, True),
                               (1e-6, False), (-1e-6, False), (1e-3, False)):
            middle = singular + offset
            if not is_tait_bryan(scipy_seq) and not 0 <= middle <= math.pi:
                middle = singular - offset
            angles_in = np.column_stack([outer[:, 0], np.full(len(outer), middle),
                                         outer[:, 1]])
            R = Rotation.from_euler(scipy_seq, angles_in).as_matrix()
            angles, alternative, lock = rot.euler_from_matrix(R, spelling)
            assert (lock == locked).all(), (middle, lock)
            _check_euler_solution(R, spelling, scipy_seq, angles, alternative, lock)
            if locked:
                assert (angles[:, 2] == 0).all()
                np.testing.assert_allclose(angles[:, 1], middle, atol=1e-8)
                assert_matrix_equal(rot.matrix_from_euler(angles, spelling), R,
                                    atol=2.1 * abs(offset) + 1e-14)


def test_gimbal_lock_single_item_flag_and_degrees():
    R = Rotation.from_euler('xyz', [10, 90, 20], degrees=True).as_matrix()
    angles, alternative, lock = rot.euler_from_matrix(R, 'xyz', degrees=True)
    # Rz(c) Ry(90) Rx(a) = Ry(90) Rx(a - c): only a - c = -10 is determined.
    assert lock is True
    assert angles[2] == 0
    np.testing.assert_allclose(angles, [-10, 90, 0], atol=1e-9)
    np.testing.assert_array_equal(alternative, angles)
    # The same rotation as intrinsic ZYX is (20, 90, 10): the first angle carries 20 - 10.
    angles, alternative, lock = rot.euler_from_matrix(R, 'ZYX', degrees=True)
    assert lock is True and angles[2] == 0
    np.testing.assert_allclose(angles, [10, 90, 0], atol=1e-9)
    assert_matrix_equal(rot.matrix_from_euler(angles, 'ZYX', degrees=True), R, atol=1e-14)


def test_euler_degrees_flag_round_trip():
    R = Rotation.from_euler('zyz', [30, 40, -150], degrees=True).as_matrix()
    angles, alternative, lock = rot.euler_from_matrix(R, 'zyz', degrees=True)
    assert lock is False
    np.testing.assert_allclose(angles, [30, 40, -150], atol=1e-12)
    np.testing.assert_allclose(alternative, [-150, -40, 30], atol=1e-12)
    radians, _, _ = rot.euler_from_matrix(R, 'zyz')
    np.testing.assert_allclose(np.deg2rad(angles), radians, atol=1e-15)
    q = Rotation.from_matrix(R).as_quat()
    angles, _, _ = rot.euler_from_quaternion(q, 'szyz', degrees=True)
    np.testing.assert_allclose(angles, [30, 40, -150], atol=1e-12)
    # Intrinsic ZYZ of the same rotation takes the angles in reverse order.
    angles, _, _ = rot.euler_from_quaternion(q, 'rzyz', degrees=True)
    np.testing.assert_allclose(angles, [-150, 40, 30], atol=1e-12)


def test_euler_principal_and_alternative_example():
    """Tait-Bryan alternative (a + pi, pi - b, c + pi), wrapped to (-pi, pi]."""
    angles_in = [0.5, 0.3, -2.0]
    R = rot.matrix_from_euler(angles_in, 'XYZ')
    angles, alternative, lock = rot.euler_from_matrix(R, 'XYZ')
    assert lock is False
    np.testing.assert_allclose(angles, angles_in, atol=1e-14)
    np.testing.assert_allclose(alternative, [0.5 + math.pi - 2 * math.pi, math.pi - 0.3,
                                             -2.0 + math.pi], atol=1e-14)


def test_euler_outer_angles_never_minus_pi():
    """atan2 returns -pi for (-0.0, negative): the outer angles must still be in (-pi, pi]."""
    R = np.diag([-1.0, -1.0, 1.0])  # 180 deg about z
    for seq in ('xyz', 'ZYX', 'zyz', 'XZX'):
        angles, alternative, _ = rot.euler_from_matrix(R, seq)
        assert (angles > -math.pi).all() and (alternative > -math.pi).all()
        assert_matrix_equal(rot.matrix_from_euler(angles, seq), R, atol=1e-15)


def test_outer_angles_that_round_to_minus_pi_are_wrapped():
    """arctan2(-tiny, -1) rounds to -pi; both solutions must stay in (-pi, pi]."""
    for angles in ([2.3e-46, 2.3e-46, 2.3e-46], [-math.pi, 1e-30, -1e-30]):
        q = rot.quaternion_from_euler(angles, 'xyz')
        single = rot.euler_from_quaternion(q, 'xyz')
        batch = rot.euler_from_quaternion(np.stack([q, q]), 'xyz')
        for solution, rows in zip(single[:2], batch[:2]):
            assert ((solution > -math.pi) & (solution <= math.pi)).all(), solution
            np.testing.assert_array_equal(rows[0], solution)


def test_euler_grid_round_trip_all_sequences():
    """Round trip euler -> matrix -> euler -> matrix over the pi/2 grid (transforms3d style)."""
    for spelling, scipy_seq in SPELLINGS:
        R = rot.matrix_from_euler(EULER_GRID, spelling)
        assert_matrix_equal(R, Rotation.from_euler(scipy_seq, EULER_GRID).as_matrix(),
                            atol=1e-14)
        angles, alternative, _ = rot.euler_from_matrix(R, spelling)
        assert_matrix_equal(rot.matrix_from_euler(angles, spelling), R, atol=1e-13)
        assert_matrix_equal(rot.matrix_from_euler(alternative, spelling), R, atol=1e-13)


# ------------------------------------------------------------------ errors

@pytest.mark.parametrize('call, pattern', [
    (lambda: rot.euler_from_quaternion([0, 0, 0, 0], 'xyz'), 'zero'),
    (lambda: rot.rpy_from_quaternion([0, 0, 0, 0]), 'zero'),
    (lambda: rot.matrix_from_euler([0, np.nan, 0], 'xyz'), 'angles is not finite'),
    (lambda: rot.quaternion_from_rpy(0.0, np.inf, 0.0), 'pitch is not finite'),
    (lambda: rot.euler_from_matrix(-np.eye(3), 'xyz'), 'reflection'),
    (lambda: rot.matrix_from_euler([0, 0], 'xyz'), r'expected shape \(3,\)'),
    (lambda: rot.matrix_from_euler(np.zeros((2, 2, 3)), 'xyz'), 'got shape'),
])
def test_invalid_input_raises_value_error(call, pattern):
    with pytest.raises(ValueError, match=pattern):
        call()
