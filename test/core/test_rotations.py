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
Tests of pose_tools.core.rotations against hand values, scipy and properties.

scipy.spatial.transform.Rotation is the oracle (quaternions scalar last, as here).
Quaternions are compared up to sign, Euler angles through their matrices.
"""

import math
import warnings

from hypothesis import given
from hypothesis import strategies as st
import numpy as np
from pose_tools.core import _arrays as ar
from pose_tools.core import rotations as rot
import pytest
from rotation_samples import (
    assert_matrix_equal, assert_quat_equal, assert_so3, AXIS_BATCHES, DIRECTIONS,
    EULER_ANGLE_BATCHES, EULER_GRID, FEW, HALF_TURN_ROTVECS, is_tait_bryan, NEAR_HALF_TURN_ROTVECS,
    QUATERNION_BATCHES, rng, ROTVEC_BATCHES, sample_matrices, sample_rotations, SETTINGS,
    singular_middle_angles, SPELLING_IDS, SPELLINGS, TINY_ANGLES, TINY_ROTVECS,
    wrapped_difference,
)
from scipy.spatial.transform import Rotation

S2 = math.sqrt(0.5)


def scipy_euler(R, scipy_seq):
    """Return scipy's Euler angles, without its gimbal-lock warning."""
    with warnings.catch_warnings():
        warnings.simplefilter('ignore', UserWarning)
        return Rotation.from_matrix(R).as_euler(scipy_seq)


# ------------------------------------------------------------------ reference values

def test_quaternion_of_90_deg_about_z():
    """90 deg about z is [0, 0, 0.7071068, 0.7071068] (scipy Rotation docs, from_rotvec)."""
    expected = [0.0, 0.0, 0.7071068, 0.7071068]
    np.testing.assert_allclose(rot.quaternion_from_axis_angle([0, 0, 1], 90, degrees=True),
                               expected, atol=1e-7)
    np.testing.assert_allclose(rot.quaternion_from_rotation_vector([0, 0, math.pi / 2]),
                               expected, atol=1e-7)
    np.testing.assert_allclose(rot.quaternion_from_euler([0, 0, 90], 'xyz', degrees=True),
                               expected, atol=1e-7)
    np.testing.assert_allclose(rot.quaternion_from_rpy(0.0, 0.0, math.pi / 2), expected,
                               atol=1e-7)
    np.testing.assert_allclose(rot.quaternion_from_matrix([[0, -1, 0], [1, 0, 0], [0, 0, 1]]),
                               expected, atol=1e-7)


def test_180_deg_about_x_maps_123_to_1_m2_m3():
    """180 deg about x takes (1, 2, 3) to (1, -2, -3) (tf2_geometry_msgs test values)."""
    expected = [1.0, -2.0, -3.0]
    np.testing.assert_allclose(rot.rotate_vectors([1, 0, 0, 0], [1, 2, 3]), expected,
                               atol=1e-15)
    np.testing.assert_allclose(rot.matrix_about_x(math.pi) @ [1, 2, 3], expected, atol=1e-15)
    np.testing.assert_allclose(rot.matrix_from_axis_angle([2, 0, 0], 180, degrees=True)
                               @ [1, 2, 3], expected, atol=1e-15)


def test_elementary_matrices_match_textbook_form():
    """Rz, Ry, Rx as in the notes' equations (2)-(4), checked at 30 degrees."""
    c, s = math.cos(math.pi / 6), 0.5
    assert_matrix_equal(rot.matrix_about_z(math.pi / 6), [[c, -s, 0], [s, c, 0], [0, 0, 1]],
                        atol=1e-15)
    assert_matrix_equal(rot.matrix_about_y(math.pi / 6), [[c, 0, s], [0, 1, 0], [-s, 0, c]],
                        atol=1e-15)
    assert_matrix_equal(rot.matrix_about_x(math.pi / 6), [[1, 0, 0], [0, c, -s], [0, s, c]],
                        atol=1e-15)


@pytest.mark.parametrize('func, letter', [(rot.matrix_about_x, 'x'),
                                          (rot.matrix_about_y, 'y'),
                                          (rot.matrix_about_z, 'z')])
def test_elementary_matrices_match_scipy_in_batches(func, letter):
    angles = rng().uniform(-7, 7, size=20)
    batch = func(angles)
    assert batch.shape == (20, 3, 3)
    assert_matrix_equal(batch, Rotation.from_euler(letter, angles[:, None]).as_matrix(),
                        atol=1e-15)
    assert_matrix_equal(func(angles[3]), batch[3], atol=0)


def test_hamilton_units():
    """Check i j = k, j i = -k, i^2 = j^2 = k^2 = ijk = -1 (ERRATA 2.3.2)."""
    i, j, k, one = [1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]
    mul = rot.quaternion_multiply
    np.testing.assert_array_equal(mul(i, j), k)
    np.testing.assert_array_equal(mul(j, i), [0, 0, -1, 0])
    for unit in (i, j, k):
        np.testing.assert_array_equal(mul(unit, unit), [0, 0, 0, -1])
    np.testing.assert_array_equal(mul(mul(i, j), k), [0, 0, 0, -1])
    np.testing.assert_array_equal(mul(one, [1, 2, 3, 4]), [1, 2, 3, 4])


def test_hamilton_scalar_part_has_all_minus_signs():
    """ERRATA 2.3.2: w = w1 w2 - x1 x2 - y1 y2 - z1 z2."""
    product = rot.quaternion_multiply([1, 2, 3, 4], [5, 6, 7, 8])
    assert product[3] == 4 * 8 - 1 * 5 - 2 * 6 - 3 * 7
    # Vector part: w1 v2 + w2 v1 + v1 x v2.
    np.testing.assert_array_equal(
        product[:3], 4 * np.array([5, 6, 7]) + 8 * np.array([1, 2, 3])
        + np.cross([1, 2, 3], [5, 6, 7]))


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


def test_quaternion_from_matrix_180_deg():
    """
    Half turns: the sgn(r32 - r23) formula of the notes loses the axis (ERRATA 2.3.2).

    diag(1, -1, -1) is 180 deg about x, so q = (1, 0, 0, 0) exactly.
    """
    np.testing.assert_array_equal(rot.quaternion_from_matrix(np.diag([1.0, -1, -1])),
                                  [1, 0, 0, 0])
    np.testing.assert_array_equal(rot.quaternion_from_matrix(np.diag([-1.0, 1, -1])),
                                  [0, 1, 0, 0])
    np.testing.assert_array_equal(rot.quaternion_from_matrix(np.diag([-1.0, -1, 1])),
                                  [0, 0, 1, 0])
    # 180 deg about (1, 1, 0)/sqrt(2): R = 2 n n^T - I.
    q = rot.quaternion_from_matrix([[0, 1, 0], [1, 0, 0], [0, 0, -1]])
    np.testing.assert_allclose(q, [S2, S2, 0, 0], atol=1e-15)
    # 180 deg about (1, -1, 0)/sqrt(2): canonical sign makes x (the first nonzero) positive.
    q = rot.quaternion_from_matrix([[0, -1, 0], [-1, 0, 0], [0, 0, -1]])
    np.testing.assert_allclose(q, [S2, -S2, 0, 0], atol=1e-15)


@pytest.mark.parametrize('rotvec', HALF_TURN_ROTVECS.tolist())
def test_half_turns_about_axes_and_diagonals(rotvec):
    n = np.asarray(rotvec) / math.pi
    R = 2.0 * np.outer(n, n) - np.eye(3)  # exactly symmetric, as a half turn is
    q = rot.quaternion_from_matrix(R)
    assert_quat_equal(q, np.append(n, 0.0), atol=1e-15)
    assert q[3] == 0.0
    assert q[np.flatnonzero(q[:3])[0]] > 0  # the canonical sign rule for w == 0
    axis, angle = rot.axis_angle_from_matrix(R)
    assert angle == math.pi
    np.testing.assert_allclose(axis, q[:3], atol=1e-15)
    rotvec_out = rot.rotation_vector_from_matrix(R)
    np.testing.assert_allclose(rotvec_out, math.pi * q[:3], atol=1e-14)
    np.testing.assert_allclose(np.abs(rotvec_out), np.abs(rotvec), atol=1e-14)
    assert_matrix_equal(rot.matrix_from_rotation_vector(rotvec_out), R, atol=1e-15)
    # scipy's (not exactly symmetric) half-turn matrices give the same rotation.
    scipy_R = Rotation.from_rotvec(rotvec).as_matrix()
    assert_quat_equal(rot.quaternion_from_matrix(scipy_R), q, atol=1e-15)


# ------------------------------------------------------------------ matrices

def test_is_rotation_matrix():
    good = Rotation.from_quat(rng().normal(size=(4, 4))).as_matrix()
    assert rot.is_rotation_matrix(good[0]) is True
    assert rot.is_rotation_matrix(np.diag([1.0, 1.0, -1.0])) is False
    assert rot.is_rotation_matrix(2 * np.eye(3)) is False
    assert rot.is_rotation_matrix(np.full((3, 3), np.nan)) is False
    batch = good.copy()
    batch[1, 0, 0] += 1e-3
    batch[2] = -batch[2]
    batch[3, 1, 1] = np.inf
    np.testing.assert_array_equal(rot.is_rotation_matrix(batch), [True, False, False, False])


def test_rotation_tolerance_boundary():
    """A matrix is a rotation when max|R^T R - I| <= tolerance (CONVENTIONS)."""
    R = np.eye(3)
    R[0, 0] = 1.0 + 4e-7  # (R^T R - I)[0, 0] = 8e-7 + 1.6e-13
    assert rot.is_rotation_matrix(R) is True
    assert rot.is_rotation_matrix(R, tolerance=5e-7) is False
    rot.check_rotation_matrix(R)
    with pytest.raises(ValueError, match=r'max\|R\^T R - I\| = 8e-07 exceeds the tolerance '
                                         r'5e-07'):
        rot.check_rotation_matrix(R, tolerance=5e-7)
    with pytest.raises(ValueError, match='tolerance'):
        rot.check_rotation_matrix(R, tolerance=-1.0)


def test_check_rotation_matrix_returns_float_copy():
    R = np.eye(3, dtype=int)
    out = rot.check_rotation_matrix(R)
    assert out.dtype == np.float64 and out.shape == (3, 3)
    assert not np.shares_memory(out, R)
    batch = sample_matrices()[:5]
    np.testing.assert_array_equal(rot.check_rotation_matrix(batch), batch)


def test_check_rotation_matrix_messages():
    with pytest.raises(ValueError, match=r'matrix is a reflection.*det = -1'):
        rot.check_rotation_matrix(np.diag([1.0, -1, 1]))
    with pytest.raises(ValueError, match=r'^R is singular.*det = 0'):
        rot.check_rotation_matrix(np.zeros((3, 3)), name='R')
    with pytest.raises(ValueError, match='not orthonormal'):
        rot.check_rotation_matrix(1.1 * np.eye(3))
    with pytest.raises(ValueError, match='not finite'):
        rot.check_rotation_matrix([[1, 0, 0], [0, 1, 0], [0, 0, np.nan]])
    with pytest.raises(ValueError, match=r'expected shape \(3, 3\)'):
        rot.check_rotation_matrix(np.eye(4))
    batch = np.stack([np.eye(3)] * 4)
    batch[2] = np.diag([-1.0, -1, -1])
    with pytest.raises(ValueError, match='^item 2: matrix is a reflection'):
        rot.check_rotation_matrix(batch)


def test_nearest_rotation_matrix_of_noisy_matrix():
    generator = rng()
    R = Rotation.from_quat(generator.normal(size=(50, 4))).as_matrix()
    noisy = R + generator.normal(scale=1e-3, size=R.shape)
    nearest = rot.nearest_rotation_matrix(noisy)
    assert_so3(nearest)
    assert np.abs(nearest - R).max() < 1e-2
    # Frobenius optimality: small rotations of the result are never closer to the input.
    base = np.linalg.norm(noisy - nearest, axis=(1, 2))
    for rotvec in 1e-4 * DIRECTIONS:
        other = nearest @ Rotation.from_rotvec(rotvec).as_matrix()
        assert (np.linalg.norm(noisy - other, axis=(1, 2)) >= base).all()


def test_nearest_rotation_matrix_polar_factor():
    """For M = R P with P symmetric positive definite the nearest rotation is R."""
    R = Rotation.from_rotvec([0.3, -1.2, 2.0]).as_matrix()
    P = np.array([[2.0, 0.3, 0.1], [0.3, 1.5, -0.2], [0.1, -0.2, 0.7]])
    assert_matrix_equal(rot.nearest_rotation_matrix(R @ P), R, atol=1e-14)
    assert_matrix_equal(rot.nearest_rotation_matrix(R), R, atol=1e-15)


def test_nearest_rotation_matrix_rejects_reflections_and_nan():
    with pytest.raises(ValueError, match=r'reflection \(det = -1\)'):
        rot.nearest_rotation_matrix(np.diag([1.0, 1, -1]))
    with pytest.raises(ValueError, match='singular'):
        rot.nearest_rotation_matrix(np.diag([1.0, 1, 0]))
    with pytest.raises(ValueError, match='not finite'):
        rot.nearest_rotation_matrix(np.full((3, 3), np.inf))
    batch = np.stack([np.eye(3)] * 3)
    batch[2, 0, 0] = -1.0
    with pytest.raises(ValueError, match='^item 2: M is a reflection'):
        rot.nearest_rotation_matrix(batch)
    with pytest.raises(ValueError, match=r'reflection \(det = -8e-06\)'):
        rot.nearest_rotation_matrix(np.diag([0.02, 0.02, -0.02]))  # the input's det


def test_nearest_rotation_matrix_of_huge_and_tiny_matrices():
    """Scale does not matter: det M neither overflows nor underflows into 'singular'."""
    R = rot.matrix_about_x(0.3) @ rot.matrix_about_z(1.1)
    noisy = R + 1e-3 * rng().normal(size=(3, 3))
    expected = rot.nearest_rotation_matrix(noisy)
    for scale in (1e200, 1e-200, 1e-300):
        np.testing.assert_allclose(rot.nearest_rotation_matrix(noisy * scale), expected,
                                   atol=1e-15)
    with pytest.raises(ValueError, match='reflection'):
        rot.nearest_rotation_matrix(np.diag([1e200, 1e200, -1e200]))


# ------------------------------------------------------------------ quaternions

@SETTINGS
@given(QUATERNION_BATCHES, QUATERNION_BATCHES)
def test_quaternion_multiply_matches_matrix_product_and_scipy(q1, q2):
    n = min(len(q1), len(q2))
    q1, q2 = q1[:n], q2[:n]
    product = rot.quaternion_multiply(q1, q2)
    assert product.shape == (n, 4)
    np.testing.assert_allclose(np.linalg.norm(product, axis=1),
                               np.linalg.norm(q1, axis=1) * np.linalg.norm(q2, axis=1),
                               rtol=1e-12)
    assert_matrix_equal(rot.matrix_from_quaternion(product),
                        rot.matrix_from_quaternion(q1) @ rot.matrix_from_quaternion(q2),
                        atol=1e-13)
    scipy_product = (Rotation.from_quat(q1) * Rotation.from_quat(q2)).as_quat()
    assert_quat_equal(product / np.linalg.norm(product, axis=1)[:, None], scipy_product,
                      atol=1e-13)
    # One quaternion times N.
    np.testing.assert_allclose(rot.quaternion_multiply(q1[0], q2),
                               rot.quaternion_multiply(np.repeat(q1[:1], n, axis=0), q2),
                               rtol=0, atol=0)


@SETTINGS
@given(QUATERNION_BATCHES)
def test_conjugate_inverse_norm_normalize(q):
    norms = rot.quaternion_norm(q)
    np.testing.assert_allclose(norms, np.linalg.norm(q, axis=1), rtol=1e-15)
    conj = rot.quaternion_conjugate(q)
    np.testing.assert_array_equal(conj, q * [-1, -1, -1, 1])
    inverse = rot.quaternion_inverse(q)
    identity = np.tile([0.0, 0.0, 0.0, 1.0], (len(q), 1))
    np.testing.assert_allclose(rot.quaternion_multiply(q, inverse), identity, atol=1e-14)
    np.testing.assert_allclose(rot.quaternion_multiply(inverse, q), identity, atol=1e-14)
    unit = rot.quaternion_normalize(q)
    np.testing.assert_allclose(np.linalg.norm(unit, axis=1), 1.0, atol=1e-15)
    np.testing.assert_allclose(unit * norms[:, None], q, rtol=1e-14, atol=1e-300)
    assert (np.sign(unit) == np.sign(q)).all()  # the sign is kept


def test_norm_and_normalize_avoid_overflow_and_underflow():
    assert rot.quaternion_norm([3e200, 0, 0, 4e200]) == pytest.approx(5e200, rel=1e-15)
    assert rot.quaternion_norm([0, 3e-200, 4e-200, 0]) == pytest.approx(5e-200, rel=1e-15)
    np.testing.assert_allclose(rot.quaternion_normalize([1e-200, 0, 0, 1e-200]),
                               [S2, 0, 0, S2], atol=1e-15)
    assert_matrix_equal(rot.matrix_from_quaternion([0, 0, 1e300, 1e300]),
                        rot.matrix_about_z(math.pi / 2), atol=1e-15)


def test_a_row_does_not_depend_on_its_neighbours():
    """Huge and tiny items in a batch leave the bits of the ordinary items unchanged."""
    from pose_tools.core import transforms
    from pose_tools.core.rotations import axis_angle
    generator = rng()
    q, other = generator.normal(size=(2, 6, 4))
    q[1] *= 1e200  # rescaled on its own
    q[3] *= 1e-200
    v = generator.normal(size=(6, 3))
    w = v.copy()
    w[1] *= 1e200
    w[3] *= 1e-200
    scales = np.array([1.0, 1e200, 1.0, 1e-200, 1.0, 1.0])
    noisy = rot.matrix_from_quaternion(other) + 1e-3 * generator.normal(size=(6, 3, 3))
    calls = [lambda s: rot.quaternion_norm(q[s]), lambda s: rot.quaternion_normalize(q[s]),
             lambda s: rot.quaternion_inverse(q[s]), lambda s: rot.quaternion_canonical(q[s]),
             lambda s: rot.rotate_vectors(q[s], v[s]),
             lambda s: rot.quaternion_angular_distance(q[s], other[s]),
             lambda s: rot.quaternion_multiply(q[s], other[s]),
             lambda s: axis_angle.axis_angle_from_quaternion(q[s]),
             lambda s: axis_angle.quaternion_from_axis_angle(q[s, :3], q[s, 3]),
             lambda s: transforms.transform_from_quaternion(q[s], v[s]),
             lambda s: rot.matrix_from_quaternion(q[s]),
             lambda s: rot.euler_from_quaternion(q[s], 'zxz'),
             lambda s: axis_angle.rotation_vector_from_quaternion(q[s]),
             lambda s: axis_angle.quaternion_from_rotation_vector(w[s]),
             lambda s: rot.quaternion_from_euler(v[s], 'ZYX'),
             lambda s: rot.nearest_rotation_matrix(scales[s, None, None] * noisy[s])]
    for call in calls:
        whole = call(slice(None))
        for index in (0, 2, 4, 5):
            alone = call(slice(index, index + 1))
            for mine, rows in zip(alone if isinstance(alone, tuple) else (alone,),
                                  whole if isinstance(whole, tuple) else (whole,)):
                np.testing.assert_array_equal(mine[0], rows[index])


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


def test_quaternion_canonical_rule():
    """Canonical: w >= 0; for w == 0 the first nonzero of x, y, z is positive; norm kept."""
    q = rot.quaternion_canonical([[1, 2, 3, -4], [0, -1, 2, 0], [0, 0, -3, 0], [-5, 1, 0, 0],
                                  [0.5, 0, 0, 0.5], [0, 0, 0, 0], [-0.0, 0.0, -0.0, 1.0]])
    np.testing.assert_array_equal(q, [[-1, -2, -3, 4], [0, 1, -2, 0], [0, 0, 3, 0],
                                      [5, -1, 0, 0], [0.5, 0, 0, 0.5], [0, 0, 0, 0],
                                      [0, 0, 0, 1]])
    assert not np.signbit(q[q == 0]).any()  # no stray -0.0 in results


def test_quaternion_conversions_are_canonical():
    rotations = sample_rotations()
    outputs = [
        rot.quaternion_from_matrix(rotations.as_matrix()),
        rot.quaternion_from_rotation_vector(rotations.as_rotvec()),
        rot.quaternion_from_rotation_vector(4.0 * DIRECTIONS),  # beyond pi: w < 0 uncorrected
        rot.quaternion_from_euler(scipy_euler(rotations.as_matrix(), 'zyx'), 'zyx'),
        rot.quaternion_from_axis_angle(DIRECTIONS, 4.0),
    ]
    for q in outputs:
        assert (q[:, 3] >= 0).all()
        np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-15)
        zero_w = q[:, 3] == 0
        for row in q[zero_w]:
            assert row[np.flatnonzero(row[:3])[0]] > 0


@SETTINGS
@given(QUATERNION_BATCHES, st.booleans())
def test_matrix_quaternion_round_trip_and_scipy(q, single):
    if single:
        q = q[0]
    R = rot.matrix_from_quaternion(q)
    assert R.shape == np.shape(q)[:-1] + (3, 3)
    assert_so3(R, atol=1e-14)
    assert_matrix_equal(R, Rotation.from_quat(q).as_matrix(), atol=1e-14)
    q_back = rot.quaternion_from_matrix(R)
    assert q_back.shape == np.shape(q)
    assert_quat_equal(q_back, np.asarray(q) / np.linalg.norm(q, axis=-1, keepdims=True),
                      atol=1e-14)
    assert_quat_equal(q_back, Rotation.from_matrix(R).as_quat(), atol=1e-14)
    assert (np.atleast_2d(q_back)[:, 3] >= 0).all()


def test_quaternion_from_matrix_on_adversarial_samples():
    rotations = sample_rotations()
    q = rot.quaternion_from_matrix(rotations.as_matrix())
    assert_quat_equal(q, rotations.as_quat(), atol=1e-15)


def test_quaternion_from_matrix_accepts_matrices_within_tolerance():
    R = Rotation.from_rotvec([0.4, 0.1, -0.3]).as_matrix()
    noisy = R + 2e-7 * np.array([[1, -1, 0], [0, 1, 1], [-1, 0, 1]])
    assert_quat_equal(rot.quaternion_from_matrix(noisy),
                      Rotation.from_matrix(R).as_quat(), atol=1e-6)
    with pytest.raises(ValueError, match='not orthonormal'):
        rot.quaternion_from_matrix(noisy, tolerance=1e-8)


@SETTINGS
@given(QUATERNION_BATCHES, st.integers(1, 6))
def test_rotate_vectors_matches_scipy_with_broadcasting(q, n_vectors):
    generator = np.random.default_rng(len(q) * 10 + n_vectors)
    vectors = generator.normal(size=(n_vectors, 3)) * 10
    oracle = Rotation.from_quat(q)
    # One quaternion, N vectors.
    np.testing.assert_allclose(rot.rotate_vectors(q[0], vectors), oracle[0].apply(vectors),
                               atol=1e-12)
    # N quaternions, one vector; N quaternions, N vectors.
    np.testing.assert_allclose(rot.rotate_vectors(q, vectors[0]), oracle.apply(vectors[0]),
                               atol=1e-12)
    many = generator.normal(size=(len(q), 3))
    np.testing.assert_allclose(rot.rotate_vectors(q, many), oracle.apply(many), atol=1e-12)
    assert rot.rotate_vectors(q[0], vectors[0]).shape == (3,)
    if len(q) > 1 and n_vectors > 1 and len(q) != n_vectors:
        with pytest.raises(ValueError, match='batch lengths do not match'):
            rot.rotate_vectors(q, vectors)


@SETTINGS
@given(QUATERNION_BATCHES, QUATERNION_BATCHES)
def test_angular_distances_match_scipy(q1, q2):
    n = min(len(q1), len(q2))
    q1, q2 = q1[:n], q2[:n]
    expected = (Rotation.from_quat(q1).inv() * Rotation.from_quat(q2)).magnitude()
    angles = rot.quaternion_angular_distance(q1, q2)
    np.testing.assert_allclose(angles, expected, atol=1e-12)
    assert ((angles >= 0) & (angles <= math.pi)).all()
    np.testing.assert_allclose(rot.quaternion_angular_distance(q1, -q2), angles, atol=1e-15)
    R1, R2 = Rotation.from_quat(q1).as_matrix(), Rotation.from_quat(q2).as_matrix()
    np.testing.assert_allclose(rot.matrix_angular_distance(R1, R2), expected, atol=1e-12)


def test_angular_distance_is_accurate_near_zero_and_pi():
    for angle in TINY_ANGLES + (math.pi, math.pi - 1e-9):
        q = Rotation.from_rotvec([0, angle, 0]).as_quat()
        assert rot.quaternion_angular_distance([0, 0, 0, 1], q) == pytest.approx(
            angle, rel=1e-14)
        R = rot.matrix_about_y(angle)
        assert rot.matrix_angular_distance(np.eye(3), R) == pytest.approx(angle, rel=1e-12)
    assert rot.matrix_angular_distance(np.eye(3), np.eye(3)) == 0.0


# ------------------------------------------------------------------ Euler angles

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


def _check_euler_solution(R, spelling, scipy_seq, angles, alternative, lock):
    """Check ranges, validity of both solutions and the gimbal-lock rules."""
    angles, alternative = np.atleast_2d(angles), np.atleast_2d(alternative)
    lock = np.atleast_1d(lock)
    R = np.asarray(R).reshape(-1, 3, 3)
    middle = angles[:, 1]
    if is_tait_bryan(scipy_seq):
        assert ((middle >= -math.pi / 2) & (middle <= math.pi / 2)).all()
        expected_lock = np.abs(math.pi / 2 - np.abs(middle)) <= 1e-7
    else:
        assert ((middle >= 0) & (middle <= math.pi)).all()
        expected_lock = (middle <= 1e-7) | (middle >= math.pi - 1e-7)
    np.testing.assert_array_equal(lock, expected_lock)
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
def test_euler_round_trip_and_scipy_agreement(spelling, scipy_seq, angles):
    R = Rotation.from_euler(scipy_seq, angles).as_matrix()
    solution = rot.euler_from_matrix(R, spelling)
    _check_euler_solution(R, spelling, scipy_seq, *solution)
    # The quaternion path gives the same result.
    q = Rotation.from_euler(scipy_seq, angles).as_quat() * 3.0
    angles, alternative, lock = rot.euler_from_quaternion(q, spelling)
    np.testing.assert_array_equal(lock, solution[2])
    for mine, other in ((solution[0], angles), (solution[1], alternative)):
        np.testing.assert_allclose(wrapped_difference(mine, other), 0, atol=1e-6)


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


def test_euler_grid_round_trip_all_sequences():
    """Round trip euler -> matrix -> euler -> matrix over the pi/2 grid (transforms3d style)."""
    for spelling, scipy_seq in SPELLINGS:
        R = rot.matrix_from_euler(EULER_GRID, spelling)
        assert_matrix_equal(R, Rotation.from_euler(scipy_seq, EULER_GRID).as_matrix(),
                            atol=1e-14)
        angles, alternative, _ = rot.euler_from_matrix(R, spelling)
        assert_matrix_equal(rot.matrix_from_euler(angles, spelling), R, atol=1e-13)
        assert_matrix_equal(rot.matrix_from_euler(alternative, spelling), R, atol=1e-13)


# ------------------------------------------------------------------ axis-angle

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


# ------------------------------------------------------------------ order helpers

@SETTINGS
@given(QUATERNION_BATCHES)
def test_wxyz_helpers_match_scipy_scalar_first(q):
    wxyz = rot.quaternion_wxyz_from_xyzw(q)
    np.testing.assert_array_equal(wxyz[:, 0], q[:, 3])
    np.testing.assert_allclose(wxyz / np.linalg.norm(q, axis=1)[:, None],
                               Rotation.from_quat(q).as_quat(scalar_first=True,
                                                             canonical=False), atol=1e-15)
    np.testing.assert_array_equal(rot.quaternion_xyzw_from_wxyz(wxyz), q)


# ------------------------------------------------------------------ errors

NAN_Q = [0.0, np.nan, 0.0, 1.0]
INF_Q = [0.0, 0.0, np.inf, 1.0]


@pytest.mark.parametrize('call, pattern', [
    (lambda: rot.matrix_from_quaternion(NAN_Q), 'q_xyzw is not finite'),
    (lambda: rot.matrix_from_quaternion(INF_Q), 'q_xyzw is not finite'),
    (lambda: rot.matrix_from_quaternion([0, 0, 0, 0]), 'q_xyzw is zero'),
    (lambda: rot.quaternion_normalize([0, 0, 0, 0]), 'zero'),
    (lambda: rot.quaternion_inverse([0, 0, 0, 0]), 'zero'),
    (lambda: rot.rotate_vectors([0, 0, 0, 0], [1, 2, 3]), 'zero'),
    (lambda: rot.rotate_vectors([0, 0, 0, 1], [1, np.nan, 3]), 'v is not finite'),
    (lambda: rot.quaternion_angular_distance([0, 0, 0, 1], [0, 0, 0, 0]), 'q2_xyzw is zero'),
    (lambda: rot.euler_from_quaternion([0, 0, 0, 0], 'xyz'), 'zero'),
    (lambda: rot.rpy_from_quaternion([0, 0, 0, 0]), 'zero'),
    (lambda: rot.axis_angle_from_quaternion([0, 0, 0, 0]), 'zero'),
    (lambda: rot.rotation_vector_from_quaternion([0, 0, 0, 0]), 'zero'),
    (lambda: rot.matrix_from_axis_angle([0, 0, 0], 1.0), 'axis is zero'),
    (lambda: rot.quaternion_from_axis_angle([0, 0, 0], 1.0), 'axis is zero'),
    (lambda: rot.quaternion_from_axis_angle([0, np.nan, 1], 1.0), 'axis is not finite'),
    (lambda: rot.quaternion_from_axis_angle([0, 0, 1], np.inf), 'angle is not finite'),
    (lambda: rot.matrix_from_rotation_vector([np.nan, 0, 0]), 'rotvec is not finite'),
    (lambda: rot.matrix_from_euler([0, np.nan, 0], 'xyz'), 'angles is not finite'),
    (lambda: rot.quaternion_from_rpy(0.0, np.inf, 0.0), 'pitch is not finite'),
    (lambda: rot.matrix_about_z(np.nan), 'angle is not finite'),
    (lambda: rot.quaternion_from_matrix(np.diag([1.0, 1, -1])), 'R is a reflection'),
    (lambda: rot.euler_from_matrix(-np.eye(3), 'xyz'), 'reflection'),
    (lambda: rot.axis_angle_from_matrix(np.diag([-1.0, 1, 1])), 'reflection'),
    (lambda: rot.rotation_vector_from_matrix(1.5 * np.eye(3)), 'not orthonormal'),
    (lambda: rot.matrix_angular_distance(np.eye(3), 2 * np.eye(3)), 'R2 is not orthonormal'),
    (lambda: rot.quaternion_from_matrix(np.eye(3) + 1e-3), 'not orthonormal'),
    (lambda: rot.matrix_from_quaternion([0, 0, 1]), r'expected shape \(4,\) or \(N, 4\)'),
    (lambda: rot.quaternion_from_matrix(np.eye(4)), r'expected shape \(3, 3\)'),
    (lambda: rot.matrix_from_euler([0, 0], 'xyz'), r'expected shape \(3,\)'),
    (lambda: rot.matrix_from_euler(np.zeros((2, 2, 3)), 'xyz'), 'got shape'),
    (lambda: rot.rotate_vectors([0, 0, 0, 1], [1, 2]), 'v: expected shape'),
    (lambda: rot.quaternion_from_axis_angle([0, 0, 1], [[1.0]]), 'angle: expected shape'),
    (lambda: rot.matrix_about_x('a'), 'cannot be read as numbers'),
    (lambda: rot.quaternion_multiply(np.ones((2, 4)), np.ones((3, 4))),
     'batch lengths do not match'),
    (lambda: rot.quaternion_from_axis_angle(np.ones((2, 3)), [1.0, 2.0, 3.0]),
     'batch lengths do not match'),
])
def test_invalid_input_raises_value_error(call, pattern):
    with pytest.raises(ValueError, match=pattern):
        call()


def test_batch_errors_name_the_item():
    q = np.tile([0.0, 0.0, 0.0, 1.0], (4, 1))
    q[2] = 0.0
    with pytest.raises(ValueError, match='^item 2: q_xyzw is zero'):
        rot.matrix_from_quaternion(q)
    q[2] = [0.0, np.nan, 0.0, 1.0]
    with pytest.raises(ValueError, match='^item 2: q_xyzw is not finite'):
        rot.euler_from_quaternion(q, 'zyz')
    R = np.stack([np.eye(3)] * 3)
    R[2, 1, 1] = 1.01
    with pytest.raises(ValueError, match='^item 2: R is not orthonormal'):
        rot.euler_from_matrix(R, 'XYZ')
    axes = np.eye(3)
    axes[2] = 0.0
    with pytest.raises(ValueError, match='^item 2: axis is zero'):
        rot.matrix_from_axis_angle(axes, 0.1)
    angles = np.zeros((3, 3))
    angles[2, 0] = np.inf
    with pytest.raises(ValueError, match='^item 2: angles is not finite'):
        rot.quaternion_from_euler(angles, 'sxyz')


# ------------------------------------------------------------------ batches and inputs

def test_empty_batches_give_empty_results():
    empty_q, empty_R = np.zeros((0, 4)), np.zeros((0, 3, 3))
    assert rot.matrix_from_quaternion(empty_q).shape == (0, 3, 3)
    assert rot.quaternion_from_matrix(empty_R).shape == (0, 4)
    angles, alternative, lock = rot.euler_from_matrix(empty_R, 'xyz')
    assert angles.shape == alternative.shape == (0, 3) and lock.shape == (0,)
    assert rot.matrix_from_euler(np.zeros((0, 3)), 'ZYZ').shape == (0, 3, 3)
    assert rot.rotation_vector_from_matrix(empty_R).shape == (0, 3)
    assert rot.nearest_rotation_matrix(empty_R).shape == (0, 3, 3)
    assert rot.is_rotation_matrix(empty_R).shape == (0,)
    assert rot.quaternion_canonical(empty_q).shape == (0, 4)
    assert rot.rotate_vectors(empty_q, np.zeros((0, 3))).shape == (0, 3)


def test_single_items_equal_batch_rows():
    rotations = sample_rotations()[:6]
    R, q = rotations.as_matrix(), rotations.as_quat()
    pairs = [
        (rot.quaternion_from_matrix, R),
        (rot.matrix_from_quaternion, q),
        (rot.rotation_vector_from_matrix, R),
        (rot.quaternion_canonical, q),
        (lambda x: rot.euler_from_matrix(x, 'zxz')[0], R),
        (lambda x: rot.euler_from_quaternion(x, 'YXZ')[1], q),
        (lambda x: rot.axis_angle_from_quaternion(x)[0], q),
    ]
    for func, batch in pairs:
        out = func(batch)
        for index in range(len(batch)):
            np.testing.assert_array_equal(func(batch[index]), out[index])


def _array_calls():
    generator = rng()
    q = generator.normal(size=(5, 4)) * 3.0
    q[:, 3] = -np.abs(q[:, 3])  # negative w: canonicalization would flip these in place
    q[2, 3] = 0.0
    R = Rotation.from_quat(q).as_matrix()
    noisy = R + 1e-4
    angles = generator.uniform(-3, 3, size=(5, 3))
    angles[1, 1] = math.pi / 2
    vectors = generator.normal(size=(5, 3)) * 2.0
    scalars = generator.uniform(-3, 3, size=5)
    return [
        (rot.matrix_about_x, (scalars,)), (rot.matrix_about_y, (scalars,)),
        (rot.matrix_about_z, (scalars,)), (rot.is_rotation_matrix, (noisy,)),
        (rot.check_rotation_matrix, (R,)), (rot.nearest_rotation_matrix, (noisy,)),
        (rot.quaternion_multiply, (q, q[::-1].copy())), (rot.quaternion_conjugate, (q,)),
        (rot.quaternion_norm, (q,)), (rot.quaternion_inverse, (q,)),
        (rot.quaternion_normalize, (q,)), (rot.quaternion_canonical, (q,)),
        (rot.rotate_vectors, (q, vectors)), (rot.quaternion_angular_distance, (q, q[::-1].copy())),
        (rot.matrix_angular_distance, (R, R[::-1].copy())), (rot.matrix_from_quaternion, (q,)),
        (rot.quaternion_from_matrix, (R,)), (rot.matrix_from_euler, (angles, 'xyz', True)),
        (rot.quaternion_from_euler, (angles, 'ZYZ', True)),
        (rot.euler_from_matrix, (R, 'xyz', True)), (rot.euler_from_quaternion, (q, 'rzyx')),
        (rot.quaternion_from_rpy, (scalars, scalars[::-1].copy(), scalars + 1)),
        (rot.rpy_from_quaternion, (q,)),
        (rot.matrix_from_axis_angle, (vectors, scalars * 50, True)),
        (rot.axis_angle_from_matrix, (R, True)),
        (rot.quaternion_from_axis_angle, (vectors, scalars * 50, True)),
        (rot.axis_angle_from_quaternion, (q, True)),
        (rot.matrix_from_rotation_vector, (vectors,)), (rot.rotation_vector_from_matrix, (R,)),
        (rot.quaternion_from_rotation_vector, (vectors,)),
        (rot.rotation_vector_from_quaternion, (q,)),
        (rot.quaternion_wxyz_from_xyzw, (q,)), (rot.quaternion_xyzw_from_wxyz, (q,)),
    ]


@pytest.mark.parametrize('func, args', _array_calls(),
                         ids=[func.__name__ for func, _ in _array_calls()])
def test_input_unchanged_and_not_aliased(func, args):
    """Regression guard: transforms3d PR #48 and ros/geometry#238 modified inputs in place."""
    copies = [arg.copy() if isinstance(arg, np.ndarray) else arg for arg in args]
    result = func(*args)
    for arg, copy in zip(args, copies):
        if isinstance(arg, np.ndarray):
            np.testing.assert_array_equal(arg, copy)
    outputs = result if isinstance(result, tuple) else (result,)
    for out in outputs:
        for arg in args:
            if isinstance(out, np.ndarray) and isinstance(arg, np.ndarray):
                assert not np.shares_memory(out, arg)


def test_public_names():
    for name in rot.__all__:
        assert callable(getattr(rot, name)) or name in ('EULER_SEQUENCES', 'GIMBAL_LOCK_TOLERANCE')
    assert set(rot.EULER_SEQUENCES) == {seq for seq, _ in SPELLINGS[:12]}


# ------------------------------------------------------------------ fast paths and blocks

def _fast_path_calls():
    return [
        (rot.matrix_from_quaternion, 'q'),
        (rot.quaternion_from_matrix, 'R'),
        (lambda q: rot.euler_from_quaternion(q, 'xyz'), 'q'),
        (lambda q: rot.euler_from_quaternion(q, 'rzyz', degrees=True), 'q'),
        (lambda q: rot.euler_from_quaternion(q, 'XZY'), 'q'),
        (lambda angles: rot.quaternion_from_euler(angles, 'ZYX'), 'angles'),
        (lambda angles: rot.quaternion_from_euler(angles, 'xzx', degrees=True), 'angles'),
        (rot.axis_angle_from_quaternion, 'q'),
        (lambda q: rot.axis_angle_from_quaternion(q, degrees=True), 'q'),
        (rot.rotation_vector_from_quaternion, 'q'),
        (rot.quaternion_from_rotation_vector, 'rotvec'),
        (rot.matrix_from_rotation_vector, 'rotvec'),
        (lambda axis: rot.quaternion_from_axis_angle(axis, 0.7), 'rotvec'),
        (lambda axis: rot.matrix_from_axis_angle(axis, -250.0, degrees=True), 'rotvec'),
        (lambda angles: rot.matrix_from_euler(angles, 'zyx'), 'angles'),
        (lambda angles: rot.matrix_from_euler(angles, 'XZX', degrees=True), 'angles'),
        (lambda q: rot.quaternion_multiply(q, [0.3, -0.1, 0.2, -0.9]), 'q'),
        (lambda q: rot.quaternion_multiply([0.3, -0.1, 0.2, -0.9], q), 'q'),
        (rot.quaternion_inverse, 'q'),
        (rot.quaternion_normalize, 'q'),
        (rot.quaternion_canonical, 'q'),
        (rot.quaternion_norm, 'q'),
        (lambda q: rot.quaternion_angular_distance(q, [0.3, -0.1, 0.2, -0.9]), 'q'),
        (lambda q: rot.quaternion_angular_distance([0.3, -0.1, 0.2, -0.9], q), 'q'),
        (rot.is_rotation_matrix, 'R'),
        (lambda R: rot.is_rotation_matrix(np.multiply(R, 1.0 + 1e-6)), 'R'),
        (rot.check_rotation_matrix, 'R'),
        (lambda q: rot.rotate_vectors(q, [0.5, -2.0, 1.5]), 'q'),
        (lambda angles: rot.quaternion_from_rpy(*(np.asarray(angles).T if np.ndim(angles) == 2
                                                  else map(float, angles))), 'angles'),
        (lambda R: rot.euler_from_matrix(R, 'xyz'), 'R'),
        (lambda R: rot.euler_from_matrix(R, 'rzxz', degrees=True), 'R'),
        (rot.axis_angle_from_matrix, 'R'),
        (lambda R: rot.axis_angle_from_matrix(R, degrees=True), 'R'),
        (rot.rotation_vector_from_matrix, 'R'),
    ]


def test_float_fast_paths_equal_batch_rows_for_arrays_lists_and_tuples():
    """One item as a float64 array, list or tuple gives its batch row bit for bit."""
    generator = rng()
    q = generator.normal(size=(40, 4))
    q[:4, 3] = 0.0  # w == 0: the canonical sign rule
    q[4:8] *= 1e-3  # not unit
    q[8], q[9] = [0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, -2.0]  # angle 0: the z axis
    q[10] = [1e-170, 0.0, 0.0, 1.0]  # a tiny angle
    R = Rotation.from_quat(q).as_matrix()
    angles = generator.uniform(-4, 4, size=(40, 3))
    rotvec = generator.uniform(-7, 7, size=(40, 3))
    rotvec[0], rotvec[1], rotvec[2] = [3e-5, 0.0, 0.0], [1e-170, 0.0, 0.0], [0.0, 0.0, 1e-5]
    inputs = {'q': q, 'R': R, 'angles': angles, 'rotvec': rotvec}
    for func, kind in _fast_path_calls():
        batch = inputs[kind]
        out = func(batch)
        for index in range(len(batch)):
            item = batch[index]
            for form in (item, item.tolist(), tuple(map(tuple, item)) if item.ndim == 2
                         else tuple(item.tolist())):
                single = func(form)
                for mine, row in zip(single if isinstance(single, tuple) else (single,),
                                     out if isinstance(out, tuple) else (out,)):
                    np.testing.assert_array_equal(mine, row[index])


def test_batches_do_not_depend_on_block_boundaries():
    q = rng().normal(size=(20000, 4))
    for func in (rot.matrix_from_quaternion, lambda x: rot.euler_from_quaternion(x, 'zyz')[1],
                 rot.rotation_vector_from_quaternion):
        whole = func(q)
        np.testing.assert_array_equal(np.concatenate([func(q[:8191]), func(q[8191:])]), whole)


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


def test_small_batches_equal_the_block_loop_rows():
    """Batches of 1..16 items run item by item; they give the block loop's rows bit for bit."""
    generator = rng()
    q = generator.normal(size=(40, 4))
    q[:3, 3] = 0.0  # w == 0: the canonical sign rule
    q[3:6] *= 1e-3  # not unit
    q[6] *= 1e200  # rescaled by the block loop
    whole_m = rot.matrix_from_quaternion(q)
    unit = q / np.abs(q).max(axis=1, keepdims=True)  # scipy overflows at 1e200
    np.testing.assert_allclose(whole_m, Rotation.from_quat(unit).as_matrix(), atol=1e-15)
    R = whole_m
    whole_q = rot.quaternion_from_matrix(R)
    assert len(q) > ar.SMALL_BATCH  # the reference runs the block loop
    for start, stop in ((0, 1), (0, 2), (0, 16), (3, 10), (6, 7), (24, 40)):
        small_m = rot.matrix_from_quaternion(q[start:stop])
        small_q = rot.quaternion_from_matrix(R[start:stop])
        assert small_m.shape == (stop - start, 3, 3) and small_q.shape == (stop - start, 4)
        np.testing.assert_array_equal(small_m, whole_m[start:stop])
        np.testing.assert_array_equal(small_q, whole_q[start:stop])
        assert small_m.flags.writeable and small_q.flags.writeable


def test_small_batches_raise_the_block_loop_errors():
    q = rng().normal(size=(5, 4))
    R = rot.matrix_from_quaternion(q)
    q[3] = [0.0, float('nan'), 0.0, 1.0]
    with pytest.raises(ValueError, match='^item 3: q_xyzw is not finite'):
        rot.matrix_from_quaternion(q)
    q[3] = 0.0
    with pytest.raises(ValueError, match='^item 3: q_xyzw is zero'):
        rot.matrix_from_quaternion(q)
    R[2, 2] *= -1.0
    with pytest.raises(ValueError, match='^item 2: R'):
        rot.quaternion_from_matrix(R)
    R[2] = np.eye(3) * 1.001
    with pytest.raises(ValueError, match='^item 2: R'):
        rot.quaternion_from_matrix(R)
    with pytest.raises(ValueError, match='^item 2: R'):
        rot.quaternion_from_matrix(R, tolerance=1e-9)
    assert rot.quaternion_from_matrix(R, tolerance=0.01).shape == (5, 4)


def test_huge_and_tiny_quaternions_in_a_batch():
    """Rescaled by powers of two, they give the rotation of their direction, silently."""
    unit = rng().normal(size=(3, 4))
    unit /= np.linalg.norm(unit, axis=1)[:, None]
    q = np.concatenate([unit, unit * 1e200, unit * 1e-200])
    with warnings.catch_warnings():
        warnings.simplefilter('error')
        R = rot.matrix_from_quaternion(q)
        angles = rot.euler_from_quaternion(q, 'xyz')[0]
        rotvecs = rot.rotation_vector_from_quaternion(q)
    for block in (R, angles, rotvecs):
        np.testing.assert_allclose(block[3:6], block[:3], atol=1e-15)
        np.testing.assert_allclose(block[6:], block[:3], atol=1e-15)
    np.testing.assert_array_equal(rot.matrix_from_quaternion(q[4]), R[4])


def test_outer_angles_that_round_to_minus_pi_are_wrapped():
    """arctan2(-tiny, -1) rounds to -pi; both solutions must stay in (-pi, pi]."""
    for angles in ([2.3e-46, 2.3e-46, 2.3e-46], [-math.pi, 1e-30, -1e-30]):
        q = rot.quaternion_from_euler(angles, 'xyz')
        single = rot.euler_from_quaternion(q, 'xyz')
        batch = rot.euler_from_quaternion(np.stack([q, q]), 'xyz')
        for solution, rows in zip(single[:2], batch[:2]):
            assert ((solution > -math.pi) & (solution <= math.pi)).all(), solution
            np.testing.assert_array_equal(rows[0], solution)


def test_new_float_paths_raise_the_batch_errors():
    """Bad single items leave the float paths and raise what the batch path raises."""
    nan_q, zero_q = [0.0, float('nan'), 0.0, 1.0], [0.0, 0.0, 0.0, 0.0]
    reflection = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]]
    cases = [(lambda q: rot.quaternion_multiply(q, [0.0, 0.0, 0.0, 1.0]), nan_q, 'not finite'),
             (rot.quaternion_inverse, zero_q, 'is zero'),
             (lambda q: rot.rotate_vectors(q, [1.0, 0.0, 0.0]), zero_q, 'is zero'),
             (lambda v: rot.rotate_vectors([0.0, 0.0, 0.0, 1.0], v), [1.0, float('inf'), 0.0],
              'not finite'),
             (rot.quaternion_from_rotation_vector, [float('nan'), 0.0, 0.0], 'not finite'),
             (lambda axis: rot.quaternion_from_axis_angle(axis, 0.5), [0.0, 0.0, 0.0],
              'is zero'),
             (lambda angle: rot.matrix_from_axis_angle([1.0, 0.0, 0.0], angle), float('inf'),
              'not finite'),
             (lambda roll: rot.quaternion_from_rpy(roll, 0.0, 0.0), float('nan'), 'not finite'),
             (lambda R: rot.euler_from_matrix(R, 'xyz'), reflection, 'reflection'),
             (rot.axis_angle_from_matrix, reflection, 'reflection'),
             (rot.rotation_vector_from_matrix, reflection, 'reflection'),
             (rot.check_rotation_matrix, reflection, 'reflection'),
             (rot.quaternion_normalize, zero_q, 'is zero'),
             (rot.quaternion_canonical, nan_q, 'not finite'),
             (rot.quaternion_norm, nan_q, 'not finite'),
             (lambda q: rot.quaternion_angular_distance(q, [0.0, 0.0, 0.0, 1.0]), zero_q,
              'is zero')]
    for func, bad, words in cases:
        with pytest.raises(ValueError, match=words) as single:
            func(bad)
        with pytest.raises(ValueError) as batch:
            func(np.asarray([bad]) if np.ndim(bad) else np.asarray(bad))
        assert str(single.value) == str(batch.value)


def test_fast_path_errors_are_the_batch_errors():
    for bad, pattern in (([0.0, float('nan'), 0.0, 1.0], 'q_xyzw is not finite'),
                         ([0.0, 0.0, 0.0, 0.0], 'q_xyzw is zero'),
                         ((0.0, 0.0, 0.0, 1e-300), None)):
        for func in (rot.matrix_from_quaternion, lambda x: rot.euler_from_quaternion(x, 'xyz')):
            if pattern is None:
                func(bad)  # tiny but valid
                continue
            with pytest.raises(ValueError, match=f'^{pattern}'):
                func(bad)
    with pytest.raises(ValueError, match='^R is a reflection'):
        rot.quaternion_from_matrix([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]])
    with pytest.raises(ValueError, match='tolerance must be'):
        rot.quaternion_from_matrix(np.eye(3), tolerance=-1.0)
    # Integer input takes the general path and gives the same values.
    np.testing.assert_array_equal(rot.matrix_from_quaternion([0, 0, 1, 1]),
                                  rot.matrix_from_quaternion([0.0, 0.0, 1.0, 1.0]))
