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
Tests of pose_tools.core.rotations.quaternions against hand values, scipy and properties.

Quaternion algebra, quaternion <-> matrix, rotating vectors, angular
distances and the scalar-first/last helpers. Quaternions are compared up to sign.
"""

import math
import warnings

from hypothesis import given
from hypothesis import strategies as st
import numpy as np
from pose_tools.core import rotations as rot
import pytest
from rotation_samples import (
    assert_matrix_equal, assert_quat_equal, assert_so3, DIRECTIONS, HALF_TURN_ROTVECS, rng,
    sample_rotations, scipy_euler, SETTINGS, TINY_ANGLES,
)
from scipy.spatial.transform import Rotation
from strategies.values import QUATERNION_BATCHES


# ------------------------------------------------------------------ reference values

S2 = math.sqrt(0.5)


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


# ------------------------------------------------------------------ algebra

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
    # A norm beyond the float range is inf, alone and in a batch, and warns of nothing.
    with warnings.catch_warnings():
        warnings.simplefilter('error')
        assert rot.quaternion_norm([1e308] * 4) == np.inf
        np.testing.assert_array_equal(rot.quaternion_norm([[1e308] * 4, [1e308, 0, 0, 0]]),
                                      [np.inf, 1e308])
    np.testing.assert_allclose(rot.quaternion_normalize([1e-200, 0, 0, 1e-200]),
                               [S2, 0, 0, S2], atol=1e-15)
    assert_matrix_equal(rot.matrix_from_quaternion([0, 0, 1e300, 1e300]),
                        rot.matrix_about_z(math.pi / 2), atol=1e-15)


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


# ------------------------------------------------------------------ quaternion <-> matrix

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


# ------------------------------------------------------------------ rotating vectors and distances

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


# ------------------------------------------------------------------ order helpers

@SETTINGS
@given(QUATERNION_BATCHES)
def test_wxyz_helpers_match_scipy_scalar_first(q):
    wxyz = rot.quaternion_wxyz_from_xyzw(q)
    np.testing.assert_array_equal(wxyz[:, 0], q[:, 3])
    # scipy's own (x, y, z, w), reordered here: as_quat(scalar_first=) needs scipy >= 1.14.
    scipy_wxyz = Rotation.from_quat(q).as_quat(canonical=False)[:, [3, 0, 1, 2]]
    np.testing.assert_allclose(wxyz / np.linalg.norm(q, axis=1)[:, None], scipy_wxyz,
                               atol=1e-15)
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
    (lambda: rot.quaternion_from_matrix(np.diag([1.0, 1, -1])), 'R is a reflection'),
    (lambda: rot.quaternion_from_matrix(np.eye(3) + 1e-3), 'not orthonormal'),
    (lambda: rot.matrix_from_quaternion([0, 0, 1]), r'expected shape \(4,\) or \(N, 4\)'),
    (lambda: rot.quaternion_from_matrix(np.eye(4)), r'expected shape \(3, 3\)'),
    (lambda: rot.rotate_vectors([0, 0, 0, 1], [1, 2]), 'v: expected shape'),
    (lambda: rot.quaternion_multiply(np.ones((2, 4)), np.ones((3, 4))),
     'batch lengths do not match'),
])
def test_invalid_input_raises_value_error(call, pattern):
    with pytest.raises(ValueError, match=pattern):
        call()


def test_single_quaternion_edge_inputs():
    """A negative tolerance is refused; integers take the general path and give the same values."""
    with pytest.raises(ValueError, match='tolerance must be'):
        rot.quaternion_from_matrix(np.eye(3), tolerance=-1.0)
    np.testing.assert_array_equal(rot.matrix_from_quaternion([0, 0, 1, 1]),
                                  rot.matrix_from_quaternion([0.0, 0.0, 1.0, 1.0]))
