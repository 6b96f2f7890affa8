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
Tests of pose_tools.core.rotations.axis_angle against hand values, scipy and properties.

Axis-angle and rotation vectors, tiny angles and half turns.
"""

import math
import warnings

from hypothesis import given
from hypothesis import strategies as st
import numpy as np
from pose_tools.core import rotations as rot
import pytest
from rotation_samples import (
    assert_matrix_equal, assert_quat_equal, assert_so3, DIRECTIONS, HALF_TURN_ROTVECS,
    NEAR_HALF_TURN_ROTVECS, SETTINGS, TINY_ANGLES, TINY_ROTVECS,
)
from scipy.spatial.transform import Rotation
from strategies.values import AXIS_BATCHES, ROTVEC_BATCHES


# ------------------------------------------------------------------ axis-angle

S2 = math.sqrt(0.5)


@SETTINGS
@given(AXIS_BATCHES, st.one_of(st.floats(-7, 7), st.sampled_from(TINY_ANGLES + (math.pi,))),
       st.booleans())
def test_axis_angle_matches_scipy_and_round_trips(axes, angle, degrees):
    unit = axes / np.linalg.norm(axes, axis=1)[:, None]
    oracle = Rotation.from_rotvec(unit * angle)
    given_angle = math.degrees(angle) if degrees else angle
    R = rot.matrix_from_axis_angle(axes, given_angle, degrees=degrees)
    assert_so3(R, atol=1e-14)
    assert_matrix_equal(R, oracle.as_matrix(), atol=1e-14)
    q = rot.quaternion_from_axis_angle(axes, given_angle, degrees=degrees)
    assert_quat_equal(q, oracle.as_quat(), atol=1e-14)
    axis_out, angle_out = rot.axis_angle_from_matrix(R, degrees=degrees)
    if degrees:
        angle_out = np.deg2rad(angle_out)
    assert ((angle_out >= 0) & (angle_out <= math.pi)).all()
    np.testing.assert_allclose(np.linalg.norm(axis_out, axis=1), 1.0, atol=1e-15)
    assert_matrix_equal(rot.matrix_from_axis_angle(axis_out, angle_out), R, atol=1e-13)
    np.testing.assert_allclose(angle_out, oracle.magnitude(), atol=1e-12)
    axis_q, angle_q = rot.axis_angle_from_quaternion(q * 2.0)
    np.testing.assert_allclose(angle_q, oracle.magnitude(), atol=1e-12)
    assert_matrix_equal(rot.matrix_from_axis_angle(axis_q, angle_q), R, atol=1e-13)


def test_axis_angle_at_zero_is_z_axis():
    axis, angle = rot.axis_angle_from_matrix(np.eye(3))
    np.testing.assert_array_equal(axis, [0, 0, 1])
    assert angle == 0.0
    axis, angle = rot.axis_angle_from_quaternion([0, 0, 0, -2.0])
    np.testing.assert_array_equal(axis, [0, 0, 1])
    assert angle == 0.0


@pytest.mark.parametrize('angle', TINY_ANGLES)
def test_axis_angle_tiny_angles_keep_relative_accuracy(angle):
    axis = DIRECTIONS[16]
    R = Rotation.from_rotvec(axis * angle).as_matrix()
    axis_out, angle_out = rot.axis_angle_from_matrix(R)
    assert angle_out == pytest.approx(angle, rel=1e-9)
    np.testing.assert_allclose(axis_out, axis, atol=1e-9)
    axis_q, angle_q = rot.axis_angle_from_quaternion(rot.quaternion_from_axis_angle(axis, angle))
    assert angle_q == pytest.approx(angle, rel=1e-14)
    np.testing.assert_allclose(axis_q, axis, atol=1e-14)


def test_axis_angle_degrees_and_broadcasting():
    q = rot.quaternion_from_axis_angle([0, 0, 5], [90, 180, -90], degrees=True)
    assert_quat_equal(q, [[0, 0, S2, S2], [0, 0, 1, 0], [0, 0, -S2, S2]], atol=1e-15)
    q = rot.quaternion_from_axis_angle(np.eye(3), math.pi)
    np.testing.assert_allclose(q, np.column_stack([np.eye(3), np.zeros(3)]), atol=1e-15)
    axis, angle = rot.axis_angle_from_quaternion([0, 0, S2, S2], degrees=True)
    assert angle == pytest.approx(90.0, abs=1e-12)
    np.testing.assert_allclose(axis, [0, 0, 1], atol=1e-15)


def test_tiny_angles_keep_a_unit_axis():
    """|vec|^2 underflows below ~1e-154: the axis is still the unit direction of vec."""
    q = np.array([[1e-170, 0.0, 0.0, 1.0], [0.0, -3e-200, 4e-200, -1.0], [0.1, 0.2, 0.3, 0.9]])
    axes, angles = rot.axis_angle_from_quaternion(q)
    np.testing.assert_array_equal(axes[:2], [[1.0, 0.0, 0.0], [0.0, 0.6, -0.8]])
    np.testing.assert_allclose(angles[:2], [2e-170, 1e-199], rtol=1e-15)
    for index in range(3):
        axis, angle = rot.axis_angle_from_quaternion(q[index])
        np.testing.assert_array_equal(axis, axes[index])
        assert angle == angles[index]


# ------------------------------------------------------------------ rotation vectors

@SETTINGS
@given(ROTVEC_BATCHES)
def test_rotation_vectors_match_scipy(rotvecs):
    oracle = Rotation.from_rotvec(rotvecs)
    R = rot.matrix_from_rotation_vector(rotvecs)
    assert_so3(R, atol=1e-14)
    assert_matrix_equal(R, oracle.as_matrix(), atol=1e-14)
    q = rot.quaternion_from_rotation_vector(rotvecs)
    assert_quat_equal(q, oracle.as_quat(), atol=1e-15)
    back = rot.rotation_vector_from_matrix(R)
    norms = np.linalg.norm(back, axis=1)
    assert (norms <= math.pi * (1 + 1e-15)).all()
    assert_matrix_equal(rot.matrix_from_rotation_vector(back), R, atol=1e-13)
    expected = oracle.as_rotvec()
    free = oracle.magnitude() < math.pi - 1e-6  # at pi both signs are right
    np.testing.assert_allclose(back[free], expected[free], atol=1e-12)
    np.testing.assert_allclose(rot.rotation_vector_from_quaternion(-7.0 * q)[free],
                               expected[free], atol=1e-12)


def test_rotation_vector_from_matrix_is_exact_on_both_sides_of_its_switch():
    """
    The antisymmetric part below 120 degrees, Shepperd's quaternion above: within 4e-15 rad.

    Angles at the switch (2 pi / 3, cos = -1/2) and near pi, where the antisymmetric part
    vanishes (taking the axis from it there is off by ~1e-16 / sin(angle): ~1e-9 at 1e-7 rad
    from pi). Each matrix is ``Q Rz(angle) Q^T`` with Q a random rotation, rounded entry by
    entry (the rotation vector is ``angle`` times Q's z axis); single and batch answers are
    equal bit for bit.
    """
    switch = 2.0 * math.pi / 3.0
    angles = np.array([0.3, 1.0, switch - 1e-9, switch, switch + 1e-9, 2.9,
                       math.pi - 1e-5, math.pi - 1e-7, math.pi - 1e-9])
    Q = Rotation.random(16, random_state=5).as_matrix()
    c, s = np.cos(angles), np.sin(angles)
    Rz = np.zeros((len(angles), 3, 3))
    Rz[:, 0, 0], Rz[:, 0, 1], Rz[:, 1, 0], Rz[:, 1, 1], Rz[:, 2, 2] = c, -s, s, c, 1.0
    R = np.einsum('qij,ajk,qlk->qail', Q, Rz, Q).reshape(-1, 3, 3)
    rotvecs = (angles[None, :, None] * Q[:, None, :, 2]).reshape(-1, 3)
    batch = rot.rotation_vector_from_matrix(R)
    np.testing.assert_allclose(batch, rotvecs, rtol=0, atol=4e-15)
    for k in range(len(R)):
        np.testing.assert_array_equal(rot.rotation_vector_from_matrix(R[k]), batch[k])


def test_rotation_vectors_tiny_angles_are_relatively_exact():
    """Series/atan2 forms keep full relative accuracy at 1e-12 and 1e-8 rad."""
    for rotvec in TINY_ROTVECS:
        q = rot.quaternion_from_rotation_vector(rotvec)
        angle = np.linalg.norm(rotvec)
        np.testing.assert_allclose(q[:3], rotvec * (math.sin(angle / 2) / angle), rtol=1e-15)
        assert q[3] == pytest.approx(math.cos(angle / 2), rel=1e-16)
        np.testing.assert_allclose(rot.rotation_vector_from_quaternion(q), rotvec, rtol=1e-14)
        R = rot.matrix_from_rotation_vector(rotvec)
        np.testing.assert_allclose(rot.rotation_vector_from_matrix(R), rotvec, rtol=1e-9)
    for angle in (1e-3, 0.05, 0.5):  # near the switch between series and closed form
        rotvec = angle * DIRECTIONS[16]
        q = rot.quaternion_from_rotation_vector(rotvec)
        np.testing.assert_allclose(q[:3], rotvec * (math.sin(angle / 2) / angle), rtol=1e-15)
        np.testing.assert_allclose(rot.rotation_vector_from_quaternion(q), rotvec, rtol=1e-14)
    np.testing.assert_array_equal(rot.rotation_vector_from_matrix(np.eye(3)), [0, 0, 0])
    np.testing.assert_array_equal(rot.quaternion_from_rotation_vector([0, 0, 0]),
                                  [0, 0, 0, 1])


def test_rotation_vector_norm_is_at_most_pi():
    rotvecs = np.concatenate([HALF_TURN_ROTVECS, NEAR_HALF_TURN_ROTVECS,
                              3.5 * DIRECTIONS, 2 * math.pi * DIRECTIONS])
    back = rot.rotation_vector_from_quaternion(rot.quaternion_from_rotation_vector(rotvecs))
    norms = np.linalg.norm(back, axis=1)
    assert (norms <= math.pi * (1 + 1e-15)).all()  # [0, pi] up to the rounding of the norm
    assert_matrix_equal(rot.matrix_from_rotation_vector(back),
                        Rotation.from_rotvec(rotvecs).as_matrix(), atol=1e-14)
    np.testing.assert_allclose(norms[-len(DIRECTIONS):], 0, atol=1e-15)


def test_huge_rotation_vectors_give_their_rotation():
    """|v|^2 overflows above ~1e154; the angle is still |v| (reduced by the C library)."""
    from pose_tools.core.rotations import axis_angle
    v = np.array([[1e200, 0.0, 0.0], [1e160, 1e160, 0.0], [0.3, 0.2, 0.1]])
    with warnings.catch_warnings():
        warnings.simplefilter('error')
        q = axis_angle.quaternion_from_rotation_vector(v)
    for row, (vector, quaternion) in enumerate(zip(v, q)):
        angle = math.hypot(*vector)
        s, c = math.sin(angle / 2.0), math.cos(angle / 2.0)
        expected = np.append(vector / angle * s, c) * (1.0 if c >= 0.0 else -1.0)
        np.testing.assert_allclose(quaternion, expected, atol=1e-15, err_msg=f'row {row}')


# ------------------------------------------------------------------ errors

@pytest.mark.parametrize('call, pattern', [
    (lambda: rot.axis_angle_from_quaternion([0, 0, 0, 0]), 'zero'),
    (lambda: rot.rotation_vector_from_quaternion([0, 0, 0, 0]), 'zero'),
    (lambda: rot.matrix_from_axis_angle([0, 0, 0], 1.0), 'axis is zero'),
    (lambda: rot.quaternion_from_axis_angle([0, 0, 0], 1.0), 'axis is zero'),
    (lambda: rot.quaternion_from_axis_angle([0, np.nan, 1], 1.0), 'axis is not finite'),
    (lambda: rot.quaternion_from_axis_angle([0, 0, 1], np.inf), 'angle is not finite'),
    (lambda: rot.matrix_from_rotation_vector([np.nan, 0, 0]), 'rotvec is not finite'),
    (lambda: rot.axis_angle_from_matrix(np.diag([-1.0, 1, 1])), 'reflection'),
    (lambda: rot.rotation_vector_from_matrix(1.5 * np.eye(3)), 'not orthonormal'),
    (lambda: rot.quaternion_from_axis_angle([0, 0, 1], [[1.0]]), 'angle: expected shape'),
    (lambda: rot.quaternion_from_axis_angle(np.ones((2, 3)), [1.0, 2.0, 3.0]),
     'batch lengths do not match'),
])
def test_invalid_input_raises_value_error(call, pattern):
    with pytest.raises(ValueError, match=pattern):
        call()
